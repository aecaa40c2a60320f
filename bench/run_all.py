"""Run every natmotion benchmark and merge the figures into bench/results/latest.json.

1. the C++ micro-benchmarks: <build-dir>/bench/natmotion_bench --json <tmp>
2. the C++ real-time step benchmark: <build-dir>/bench/natmotion_bench_step --json <tmp>
   (step_* entries, step_split_* for the cost split of the default step, and, when `make bench` built
   it, the peer: peer_pinocchio_dopri5_dynamics_only[_world], the same DP5 step with Pinocchio's ABA;
   our step and dynamics-only are printed as ratios to the faster peer entry of the same run)
3. the Python ones (only when `import natmotion` works): pytest bench/test_bench_python.py --benchmark-json <tmp>,
   and pytest bench/test_bench_step_python.py, which writes bench/results/step_python.json (merged too)

latest.json is one flat object: every key but "machine" and "step_against_peer" is an entry
{"p50_us", "p99_us", "p999_us", "max_us", "calls", "source", ...}; "step_against_peer" holds the step's
back-to-back runs against the peer, quiet and beside a neighbour (bench/README.md). Entries already in the
file that this run does not produce are kept (and marked in the tables).
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
ROOT = BENCH_DIR.parent
DEFAULT_OUTPUT = BENCH_DIR / "results" / "latest.json"
STEP_PYTHON_RESULT = BENCH_DIR / "results" / "step_python.json"
STEP_PYTHON_TEST = BENCH_DIR / "test_bench_step_python.py"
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

# Goals of the real-time step (default strategy, step_active_zoh): natmotion_bench_step's own (bench_step.cpp's
# constants, in its JSON's "goals": p50_us, p999_us, paper_p99_us, and against the peer of the same run peer_p50,
# peer_p999, peer_dynamics), filled by run_cpp().
STEP_GOALS: dict = {}
PEER_PREFIX = "peer_pinocchio_dopri5_dynamics_only"
# Python entries and the C++ entry each is compared with.
PYTHON_COUNTERPART = {"step_python": "step_active_zoh_hold"}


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


def run_cpp(build_dir: Path, extra_args: list[str], executable: str = "natmotion_bench", quiet: bool = False) -> dict:
    exe = build_dir / "bench" / executable
    if not exe.exists():
        print(f"run_all: {exe} not found (build with `make cpp`)", file=sys.stderr)
        return {}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cpp.json"
        cmd = [str(exe), "--json", str(out), *extra_args]
        print("$", " ".join(cmd), flush=True)
        result = subprocess.run(cmd, stdout=subprocess.DEVNULL if quiet else None)
        if not out.exists():
            print(f"run_all: {executable} failed (exit {result.returncode})", file=sys.stderr)
            return {}
        if result.returncode != 0:  # e.g. natmotion_bench_step with rejected steps: its entries say which failed
            print(
                f"run_all: {executable} exit {result.returncode}; its failed entries are recorded as such",
                file=sys.stderr,
            )
        raw = json.loads(out.read_text())
    STEP_GOALS.update(raw.pop("goals", {}))
    entries = {}
    for name, entry in raw.items():
        entry = dict(entry)
        entry["source"] = "cpp"
        entries[name] = entry
    return entries


#: latest.json's key for the step against the peer over back-to-back runs, quiet and beside a neighbour
PEER_RUNS_KEY = "step_against_peer"
#: the largest relative difference of the peer's qdd from ours for its times to count (bench/README.md)
PEER_AGREEMENT = 1e-9
#: the cache-polluting neighbour of those runs (issue: a robot's real-time PC runs other processes too)
NEIGHBOUR = ["stress-ng", "--cache", "1", "--quiet"]


def step_ratios(entries: dict) -> dict | None:
    """One natmotion_bench_step run's p50s and the ratios to its faster peer entry, or None without a peer (or
    one whose dynamics disagree with ours: natmotion_bench_step prints no ratios then either)."""
    peer_name, peer = fastest_peer(entries)
    step, dynamics = entries.get("step_active_zoh", {}), entries.get("step_dynamics_only", {})
    if peer is None or step.get("failed") or not isinstance(step.get("p50_us"), (int, float)):
        return None
    if not peer.get("max_relative_difference_from_ours", 1.0) <= PEER_AGREEMENT:
        return None
    return {
        "step_p50_us": step["p50_us"],
        "dynamics_p50_us": dynamics.get("p50_us"),
        "peer": peer_name,
        "peer_p50_us": peer["p50_us"],
        "step_ratio": step["p50_us"] / peer["p50_us"],
        "dynamics_ratio": dynamics["p50_us"] / peer["p50_us"] if dynamics.get("p50_us") else None,
    }


def run_against_peer(build_dir: Path, runs: int, steps: int, cpu: int | None) -> dict:
    """`runs` back-to-back runs of natmotion_bench_step --filter dynamics_only, alternating a quiet machine with
    the neighbour (stress-ng --cache 1) pinned to another CPU than the benchmark's; the median of each."""
    usable = sorted(os.sched_getaffinity(0))
    bench_cpu = cpu if cpu is not None else usable[-1]
    other = [c for c in usable if c != bench_cpu]
    extra = ["--steps", str(steps), "--filter", "dynamics_only", "--cpu", str(bench_cpu)]
    have_neighbour = bool(other) and shutil.which(NEIGHBOUR[0]) is not None
    neighbour_text = (
        f"{' '.join(NEIGHBOUR[:3])} pinned to CPU {other[0]}"
        if have_neighbour
        else f"{' '.join(NEIGHBOUR[:3])} (not run: " + ("stress-ng is not installed)" if other else "one usable CPU)")
    )
    result: dict = {
        "steps": steps,
        "bench_cpu": bench_cpu,
        "neighbour": neighbour_text,
        "quiet": [],
        "neighbour_runs": [],
    }
    for i in range(runs):
        for condition in ("quiet", "neighbour_runs"):
            if condition == "neighbour_runs" and not have_neighbour:
                continue
            print(f"run_all: step against the peer, run {i + 1} of {runs}, {condition.split('_')[0]}", flush=True)
            process = None
            if condition == "neighbour_runs":
                process = subprocess.Popen(["taskset", "-c", str(other[0]), *NEIGHBOUR], stdout=subprocess.DEVNULL)
            try:
                ratios = step_ratios(run_cpp(build_dir, extra, "natmotion_bench_step", quiet=True))
            finally:
                if process is not None:
                    process.terminate()
                    process.wait()
            if ratios is not None:
                result[condition].append(ratios)
    for condition in ("quiet", "neighbour_runs"):
        rows = result[condition]
        result[condition + "_median"] = (
            {key: statistics.median(r[key] for r in rows) for key in ("step_ratio", "dynamics_ratio", "step_p50_us")}
            if rows and all(r["dynamics_ratio"] is not None for r in rows)
            else None
        )
    if not have_neighbour:
        print(
            "run_all: no neighbour runs: " + ("stress-ng is not installed" if other else "only one usable CPU"),
            file=sys.stderr,
        )
    return result


def print_against_peer(result: dict, fresh: bool) -> None:
    if not result.get("quiet"):
        return
    g = STEP_GOALS
    kept = "" if fresh else f"  (* kept from the run of {result.get('date', 'an earlier date')})"
    print(
        f"\nthe step against the faster peer, {len(result['quiet'])} back-to-back runs of {result['steps']} steps{kept}"
    )
    print(f"{'condition':<46}{'step p50 us':>12}{'step/peer':>11}{'dyn/peer':>10}  goals (median)")
    for condition, label in (("quiet", "quiet"), ("neighbour_runs", f"beside {result.get('neighbour')}")):
        median = result.get(condition + "_median")
        if not median:
            print(f"{label:<46}  not measured")
            continue
        verdicts = ""
        if g:
            verdicts = (
                f"step <= x{g['peer_p50']:g} {verdict(median['step_ratio'] <= g['peer_p50'])}, "
                f"dynamics <= x{g['peer_dynamics']:g} {verdict(median['dynamics_ratio'] <= g['peer_dynamics'])}"
            )
        runs = ", ".join(f"{r['step_ratio']:.2f}" for r in result[condition])
        print(
            f"{label:<46}{median['step_p50_us']:12.2f}{median['step_ratio']:11.2f}{median['dynamics_ratio']:10.2f}"
            f"  {verdicts} (runs: {runs})"
        )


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
        cmd = [
            sys.executable,
            "-m",
            "pytest",
            str(BENCH_DIR / "test_bench_python.py"),
            "-q",
            "-p",
            "no:cacheprovider",
            "--benchmark-only",
            "--benchmark-sort=name",
            f"--benchmark-json={out}",
        ]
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
        entry = {k: round(v, 4) if isinstance(v, float) else v for k, v in entry.items()}
        entry["source"] = "python"
        if "description" in extra:
            entry["description"] = extra["description"]
        entries[name] = entry
    return entries


def run_step_python(rounds: int | None) -> dict:
    """Run bench/test_bench_step_python.py (it writes step_python.json) and read that file."""
    if STEP_PYTHON_TEST.exists():
        before = STEP_PYTHON_RESULT.stat().st_mtime if STEP_PYTHON_RESULT.exists() else None
        cmd = [sys.executable, "-m", "pytest", str(STEP_PYTHON_TEST), "-q", "-p", "no:cacheprovider"]
        env = dict(os.environ)
        if rounds:
            env["NATMOTION_BENCH_STEP_ROUNDS"] = str(rounds)
        print("$", " ".join(cmd), flush=True)
        result = subprocess.run(cmd, cwd=ROOT, env=env)
        if result.returncode != 0:
            print(f"run_all: {STEP_PYTHON_TEST.name}: pytest exit {result.returncode}", file=sys.stderr)
        after = STEP_PYTHON_RESULT.stat().st_mtime if STEP_PYTHON_RESULT.exists() else None
        if after is not None and after == before:
            print(f"run_all: {STEP_PYTHON_RESULT.name} was not rewritten; merging the earlier figures", file=sys.stderr)
    return read_step_python()


def read_step_python() -> dict:
    if not STEP_PYTHON_RESULT.exists():
        return {}
    try:
        raw = json.loads(STEP_PYTHON_RESULT.read_text())
    except json.JSONDecodeError:
        print(f"run_all: {STEP_PYTHON_RESULT} is not valid JSON", file=sys.stderr)
        return {}
    mtime = STEP_PYTHON_RESULT.stat().st_mtime
    written = datetime.datetime.fromtimestamp(mtime).astimezone().isoformat(timespec="seconds")
    entries = {}
    for name, entry in raw.items() if isinstance(raw, dict) else ():
        if name == "machine" or not isinstance(entry, dict) or "p50_us" not in entry:
            continue
        entry = {k: round(v, 4) if isinstance(v, float) else v for k, v in entry.items()}
        entry.setdefault("source", "python")
        entry.setdefault("date", written)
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
        entry.setdefault("date", machine["date"])
    merged.update(entries)
    merged["machine"] = machine
    ordered = {"machine": merged.pop("machine")}
    ordered.update(dict(sorted(merged.items())))
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp = output.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(ordered, indent=2) + "\n")
    tmp.replace(output)
    return ordered


def fmt(value, width: int = 10, digits: int = 2) -> str:
    return f"{value:{width}.{digits}f}" if isinstance(value, (int, float)) else f"{'-':>{width}}"


def is_step(name: str) -> bool:
    return (
        name.startswith("step_") or name.startswith("py_step") or name.startswith("peer_") or name in PYTHON_COUNTERPART
    )


def fastest_peer(entries: dict) -> tuple:
    """(name, entry) of the faster peer entry (p50), or (None, None) when the run had no peer."""
    peers = [
        (n, e) for n, e in entries.items() if n.startswith(PEER_PREFIX) and isinstance(e.get("p50_us"), (int, float))
    ]
    return min(peers, key=lambda item: item[1]["p50_us"]) if peers else (None, None)


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def failed_note(e: dict) -> str:
    return f"FAILED: {e.get('rejected')} steps rejected (first: {e.get('first_rejection', '?')}); not timed"


def core_note(name: str, e: dict) -> str:
    if name not in REFERENCE:
        return ""
    kind, value = REFERENCE[name]
    p50 = e.get("p50_us", 0.0)
    if kind == "goal":
        return f"goal < {value:g}: {'met' if p50 < value else 'MISSED'}"
    return f"guide {value:g} (x{p50 / value:.2f})"


def print_core(entries: dict, fresh: set) -> None:
    """One row per algorithm: the C++ entry and its py_ counterpart side by side."""
    names = sorted({n.removeprefix("py_") for n in entries if not is_step(n) and n != PEER_RUNS_KEY})
    if not names:
        return
    print("\ncore algorithms, per call in us  (* = kept from an earlier run)")
    print(f"{'name':<44}{'C++ p50':>9}{'p99':>9}{'p99.9':>9}{'max':>10}{'Py p50':>9}{'Py p99':>9}  note")
    for name in names:
        c, py = entries.get(name, {}), entries.get("py_" + name, {})
        kept = [key for key in (name, "py_" + name) if key in entries and key not in fresh]
        mark = "*" if kept else ""
        print(
            f"{name + mark:<44}{fmt(c.get('p50_us'), 9)}{fmt(c.get('p99_us'), 9)}{fmt(c.get('p999_us'), 9)}"
            f"{fmt(c.get('max_us'), 10)}{fmt(py.get('p50_us'), 9)}{fmt(py.get('p99_us'), 9)}  {core_note(name, c)}"
        )


def print_step(entries: dict, fresh: set) -> None:
    rows = [n for n in entries if is_step(n) and not n.startswith("step_split_") and n != PEER_RUNS_KEY]
    if not rows:
        return
    order = [
        "step_active_zoh",
        "step_active_every_stage",
        "step_active_zoh_hold",
        "step_dynamics_only",
        "step_dynamics_only_crba",
        "step_dynamics_only_kdl",
        PEER_PREFIX,
        PEER_PREFIX + "_world",
    ]
    rows.sort(key=lambda n: (order.index(n) if n in order else len(order), n))
    print("\nreal-time step (one 1 ms control period), per call in us  (* = kept from an earlier run)")
    print(f"{'name':<44}{'p50':>9}{'p99':>9}{'p99.9':>9}{'max':>10}  note")
    dynamics = entries.get("step_dynamics_only", {}).get("p50_us")
    peer_name, peer = fastest_peer(entries)
    for name in rows:
        e = entries[name]
        note = ""
        if e.get("failed"):
            note = failed_note(e)
        elif peer and name.startswith("step_") and isinstance(e.get("p50_us"), (int, float)):
            note = f"x{e['p50_us'] / peer['p50_us']:.2f} of the peer (p50)"
            if name == "step_active_zoh":
                note = "the default step; " + note
        elif name.startswith(PEER_PREFIX):
            note = f"Pinocchio ABA; qdd within {e.get('max_relative_difference_from_ours', float('nan')):.1e} of ours"
        elif name in PYTHON_COUNTERPART and PYTHON_COUNTERPART[name] in entries:
            base = entries[PYTHON_COUNTERPART[name]].get("p50_us")
            if base:
                note = f"Python; x{e.get('p50_us', 0.0) / base:.2f} of {PYTHON_COUNTERPART[name]}"
        elif name.startswith("step_active") and dynamics and name != "step_active_zoh":
            note = f"x{e.get('p50_us', 0.0) / dynamics:.2f} of step_dynamics_only"
        elif name == "step_active_zoh":
            note = "the default step; goals below"
        elif name == "step_dynamics_only_kdl":
            note = "plain-KDL reference: 24 us p50, 50 us p99 when first measured"
        mark = "*" if name not in fresh else ""
        print(
            f"{name + mark:<44}{fmt(e.get('p50_us'), 9)}{fmt(e.get('p99_us'), 9)}{fmt(e.get('p999_us'), 9)}"
            f"{fmt(e.get('max_us'), 10)}  {note}"
        )
    default = entries.get("step_active_zoh")
    if default and default.get("failed"):
        print("goals (step_active_zoh): none judged, " + failed_note(default))
    elif default and not STEP_GOALS:
        print("goals (step_active_zoh): not judged, natmotion_bench_step wrote no goals (rebuild it)")
    elif default:
        g = STEP_GOALS
        p50, p99, p999 = default.get("p50_us"), default.get("p99_us"), default.get("p999_us")
        goals = [
            f"p50 {p50:.1f} < {g['p50_us']:g} {verdict(p50 < g['p50_us'])}",
            f"p99.9 {p999:.1f} < {g['p999_us']:g} {verdict(p999 < g['p999_us'])}",
        ]
        if dynamics:
            ratio = p50 / dynamics
            goals.append(f"x{ratio:.2f} of dynamics-only (a figure)")
        goals.append(f"paper p99 {p99:.1f} < {g['paper_p99_us']:g} {verdict(p99 < g['paper_p99_us'])}")
        print("goals (step_active_zoh): " + " | ".join(goals))
    if peer and default and not default.get("failed") and STEP_GOALS:
        g = STEP_GOALS
        p50, p999 = default["p50_us"] / peer["p50_us"], default["p999_us"] / peer["p999_us"]
        goals = [
            f"step p50 x{p50:.2f} <= x{g['peer_p50']:g} {verdict(p50 <= g['peer_p50'])}",
            f"step p99.9 x{p999:.2f} <= x{g['peer_p999']:g} {verdict(p999 <= g['peer_p999'])}",
        ]
        if dynamics:
            ratio = dynamics / peer["p50_us"]
            goals.append(
                f"dynamics-only p50 x{ratio:.2f} <= x{g['peer_dynamics']:g} {verdict(ratio <= g['peer_dynamics'])}"
            )
        print(f"goals against the peer ({peer_name}, same run): " + " | ".join(goals))


def print_split(entries: dict) -> None:
    reference = entries.get("step_split_step")
    if not reference:
        return
    parts = [
        ("measure gradient (ZOH, once)", "step_split_measure_gradient"),
        ("controller dynamics (6 stages)", "step_split_controller_dynamics"),
        ("controller recursion + rhs glue (6 stages)", "step_split_controller_recursion"),
        ("odeint DP5 stepper", "step_split_odeint_overhead"),
        ("RealtimeStep velocity setting + projection", "step_split_realtime_projection"),
        ("unattributed", "step_split_unattributed"),
    ]
    print(f"\ncost split of the default step (step_split_step p50 {reference.get('p50_us', 0.0):.2f} us, same run)")
    print(f"{'part':<44}{'x/step':>9}{'p50':>9}{'us/step':>9}{'share':>10}")
    for label, name in parts:
        e = entries.get(name)
        if not e:
            continue
        per_step = e.get("per_step", 1.0)
        p50 = e.get("p50_us")
        total = per_step * p50 if isinstance(p50, (int, float)) else None
        share = e.get("share_pct")
        print(f"{label:<44}{fmt(per_step, 9)}{fmt(p50, 9)}{fmt(total, 9)}{fmt(share, 9, 1)}%")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", type=Path, default=ROOT / "build" / "cpp", help="CMake build directory")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help="merged results file")
    parser.add_argument("--calls", type=int, help="calls per C++ entry (natmotion_bench --calls)")
    parser.add_argument("--rounds", type=int, help="timed calls per Python benchmark (default 20000)")
    parser.add_argument("--steps", type=int, help="steps per step entry (natmotion_bench_step --steps, default 100000)")
    parser.add_argument("--cpu", type=int, help="pin natmotion_bench and natmotion_bench_step to this CPU")
    parser.add_argument("--skip-cpp", action="store_true", help="skip natmotion_bench")
    parser.add_argument("--skip-step", action="store_true", help="skip natmotion_bench_step")
    parser.add_argument("--skip-python", action="store_true")
    parser.add_argument(
        "--peer-runs",
        type=int,
        default=3,
        help="back-to-back runs of the step against the peer, quiet and beside stress-ng --cache 1 (default 3; 0: none)",
    )
    parser.add_argument("--peer-steps", type=int, default=50000, help="steps per entry of those runs (default 50000)")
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
    if not args.skip_step:
        extra = []
        if args.steps:
            extra += ["--steps", str(args.steps)]
        if args.cpu is not None:
            extra += ["--cpu", str(args.cpu)]
        step = run_cpp(build_dir, extra, "natmotion_bench_step")
        ok = ok and bool(step)
        entries.update(step)
        if args.peer_runs > 0 and fastest_peer(step)[1] is not None:
            against = run_against_peer(build_dir, args.peer_runs, args.peer_steps, args.cpu)
            against["source"] = "cpp"
            entries[PEER_RUNS_KEY] = against
    if not args.skip_python and python_available():
        py = run_python(args.rounds)
        ok = ok and bool(py)
        entries.update(py)
        entries.update(run_step_python(args.rounds))
    carried = {}
    if args.skip_python or "step_python" not in entries:
        carried = read_step_python()  # written by an earlier (or standalone) run of test_bench_step_python.py

    merged = merge(args.output, {**carried, **entries}, machine)
    shown = {k: v for k, v in merged.items() if k != "machine"}
    fresh = set(entries)
    print_core(shown, fresh)
    print_step(shown, fresh)
    print_split({k: v for k, v in shown.items() if k in fresh})
    if PEER_RUNS_KEY in shown:
        print_against_peer(shown[PEER_RUNS_KEY], PEER_RUNS_KEY in fresh)
    load = machine.get("load_average")
    load_text = f", load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}" if load else ""
    print(f"\nmachine: {machine['cpu_model']}, {machine['nproc']} CPUs, {machine['date']}{load_text}")
    print(f"wrote {args.output}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
