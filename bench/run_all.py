#!/usr/bin/env python3
"""Run every natmotion benchmark and merge the figures into bench/results/latest.json.

1. the C++ micro-benchmarks: <build-dir>/bench/natmotion_bench --json <tmp>
2. the Python ones (only when `import natmotion` works): pytest bench/test_bench_python.py --benchmark-json <tmp>

latest.json is one flat object: every key but "machine" is an entry
{"p50_us", "p99_us", "p999_us", "max_us", "calls", "source", ...}. Entries already in the file that
this run does not produce (for instance step_* entries written by other executables) are kept.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
ROOT = BENCH_DIR.parent
DEFAULT_OUTPUT = BENCH_DIR / "results" / "latest.json"
FIGURES = ("p50_us", "p99_us", "p999_us", "max_us")

# Guide figures (plain KDL on this machine class) and goals, p50 in us, shown next to the results.
REFERENCE = {
    "jacobian": ("guide", 1.4),
    "mass_matrix": ("guide", 2.0),
    "kdl_jnt_to_mass": ("guide", 2.0),
    "lambda_v_inv": ("guide", 3.7),
    "grad_c_mass_central_difference": ("guide", 49.0),
    "grad_c_mass_analytic": ("goal", 10.0),
    "grad_combined_analytic": ("goal", 20.0),
}


def percentile(sorted_values: list, p: float) -> float:
    """Nearest-rank percentile (as in natmotion_bench)."""
    rank = math.ceil(p * len(sorted_values))
    return sorted_values[min(len(sorted_values) - 1, max(rank, 1) - 1)]


def machine_block() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    return {
        "cpu_model": cpu,
        "nproc": usable,
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "kernel": platform.release(),
        "python": platform.python_version(),
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
    }


def run_cpp(build_dir: Path, extra_args: list[str]) -> dict:
    exe = build_dir / "bench" / "natmotion_bench"
    if not exe.exists():
        print(f"run_all: {exe} not found (build with `make cpp`)", file=sys.stderr)
        return {}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cpp.json"
        cmd = [str(exe), "--json", str(out), *extra_args]
        print("$", " ".join(cmd), flush=True)
        result = subprocess.run(cmd)
        if result.returncode != 0 or not out.exists():
            print(f"run_all: natmotion_bench failed (exit {result.returncode})", file=sys.stderr)
            return {}
        raw = json.loads(out.read_text())
    entries = {}
    for name, entry in raw.items():
        entry = dict(entry)
        entry["source"] = "cpp"
        entries[name] = entry
    return entries


def python_available() -> bool:
    probe = subprocess.run([sys.executable, "-c", "import natmotion, pytest_benchmark"], capture_output=True, text=True)
    if probe.returncode != 0:
        last = (probe.stderr.strip().splitlines() or ["?"])[-1]
        print(f"run_all: skipping the Python benchmarks ({last})", file=sys.stderr)
        return False
    return True


def run_python(rounds: int | None) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "python.json"
        cmd = [sys.executable, "-m", "pytest", str(BENCH_DIR / "test_bench_python.py"), "-q", "-p", "no:cacheprovider",
               "--benchmark-only", "--benchmark-sort=name", f"--benchmark-json={out}"]
        env = dict(os.environ)
        if rounds:
            env["NATMOTION_BENCH_ROUNDS"] = str(rounds)
        print("$", " ".join(cmd), flush=True)
        result = subprocess.run(cmd, cwd=ROOT, env=env)
        if not out.exists():
            print(f"run_all: the Python benchmarks wrote no results (pytest exit {result.returncode})", file=sys.stderr)
            return {}
        if result.returncode != 0:
            print(f"run_all: pytest exit {result.returncode}; keeping the benchmarks that ran", file=sys.stderr)
        raw = json.loads(out.read_text())
    entries = {}
    for bench in raw.get("benchmarks", []):
        extra = bench.get("extra_info", {})
        stats = bench.get("stats", {})
        name = extra.get("entry") or "py_" + bench["name"].removeprefix("test_")
        entry = {key: extra[key] for key in FIGURES if key in extra}
        data = sorted(stats.get("data") or [])
        if data and len(entry) < len(FIGURES):  # per-round raw times (--benchmark-json includes them)
            for key, p in (("p50_us", 0.50), ("p99_us", 0.99), ("p999_us", 0.999), ("max_us", 1.0)):
                entry.setdefault(key, percentile(data, p) * 1e6)
        entry.setdefault("p50_us", stats.get("median", 0.0) * 1e6)
        if "max_us" not in entry and "max" in stats:
            entry["max_us"] = stats["max"] * 1e6
        entry["mean_us"] = stats.get("mean", 0.0) * 1e6
        entry["calls"] = extra.get("calls", stats.get("rounds"))
        entry["source"] = "python"
        if "description" in extra:
            entry["description"] = extra["description"]
        entries[name] = entry
    return entries


def merge(output: Path, entries: dict, machine: dict) -> dict:
    merged: dict = {}
    if output.exists():
        try:
            merged = json.loads(output.read_text())
            if not isinstance(merged, dict):
                merged = {}
        except json.JSONDecodeError:
            print(f"run_all: {output} is not valid JSON, starting afresh", file=sys.stderr)
            merged = {}
    for entry in entries.values():
        entry["date"] = machine["date"]
    merged.update(entries)
    merged["machine"] = machine
    ordered = {"machine": merged.pop("machine")}
    ordered.update(dict(sorted(merged.items())))
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp = output.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(ordered, indent=2) + "\n")
    tmp.replace(output)
    return ordered


def fmt(value) -> str:
    return f"{value:10.3f}" if isinstance(value, (int, float)) else f"{'-':>10}"


def print_table(entries: dict, title: str) -> None:
    print(f"\n{title}")
    print(f"{'name':<48}{'p50 us':>10}{'p99 us':>10}{'p99.9 us':>10}{'max us':>10}  note")
    for name, e in entries.items():
        note = ""
        base = name.removeprefix("py_")
        if base in REFERENCE and e.get("source") == "cpp":
            kind, value = REFERENCE[base]
            p50 = e.get("p50_us", 0.0)
            if kind == "goal":
                note = f"goal < {value:g}: {'met' if p50 < value else 'MISSED'}"
            else:
                note = f"guide {value:g} (x{p50 / value:.2f})"
        print(f"{name:<48}{fmt(e.get('p50_us'))}{fmt(e.get('p99_us'))}{fmt(e.get('p999_us'))}{fmt(e.get('max_us'))}  {note}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", type=Path, default=ROOT / "build" / "cpp", help="CMake build directory")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help="merged results file")
    parser.add_argument("--calls", type=int, help="calls per C++ entry (natmotion_bench --calls)")
    parser.add_argument("--rounds", type=int, help="timed calls per Python benchmark (default 20000)")
    parser.add_argument("--cpu", type=int, help="pin natmotion_bench to this CPU")
    parser.add_argument("--skip-cpp", action="store_true")
    parser.add_argument("--skip-python", action="store_true")
    args = parser.parse_args()

    build_dir = args.build_dir if args.build_dir.is_absolute() else (Path.cwd() / args.build_dir)
    machine = machine_block()
    entries: dict = {}
    ok = True
    if not args.skip_cpp:
        extra = []
        if args.calls:
            extra += ["--calls", str(args.calls)]
        if args.cpu is not None:
            extra += ["--cpu", str(args.cpu)]
        cpp = run_cpp(build_dir, extra)
        ok = ok and bool(cpp)
        entries.update(cpp)
    if not args.skip_python and python_available():
        py = run_python(args.rounds)
        ok = ok and bool(py)
        entries.update(py)

    merged = merge(args.output, entries, machine)
    print_table({k: v for k, v in entries.items()}, "this run (per call):")
    others = {k: v for k, v in merged.items() if k != "machine" and k not in entries}
    if others:
        print_table(others, f"kept from earlier runs in {args.output.name}:")
    print(f"\nmachine: {machine['cpu_model']}, {machine['nproc']} CPUs, {machine['date']}")
    print(f"wrote {args.output}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
