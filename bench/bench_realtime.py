"""The 1 kHz example loop (cpp/examples/realtime_loop.cpp) idle and under load from stress-ng:
step latency, wake-up latency and missed deadlines per condition. ``make bench-realtime``.

Conditions (each --seconds long): idle; stress-ng --cpu 2 --vm 1 --vm-bytes 1G (the load of the
issue); the same load with the loop pinned to the last CPU (taskset). The loop asks for SCHED_FIFO
priority 80 and mlockall itself; whether it got them is recorded (root is needed, and a container
may refuse). Results: a JSON file and a short table on stdout. Uses only the standard library.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

STRESS = ["stress-ng", "--cpu", "2", "--vm", "1", "--vm-bytes", "1G", "--quiet"]
LINE = {
    "step": re.compile(r"step latency \[us\]: p50 ([\d.]+)\s+p99 ([\d.]+)\s+p99\.9 ([\d.]+)\s+max ([\d.]+)"),
    "wakeup": re.compile(r"wake-up latency \[us\]: p50 ([\d.-]+)\s+p99 ([\d.-]+)\s+p99\.9 ([\d.-]+)\s+max ([\d.-]+)"),
    "missed": re.compile(r"missed deadlines: (\d+)\s+rejected inputs: (\d+)"),
}


def run_loop(loop: str, seconds: float, pin: bool) -> dict:
    command = [loop, "--seconds", str(seconds)]
    if pin:
        command = ["taskset", "-c", str(os.cpu_count() - 1)] + command
    result = subprocess.run(command, capture_output=True, text=True, timeout=seconds * 5 + 60)
    out = result.stdout
    record = {
        "command": " ".join(command),
        "exit_status": result.returncode,
        "sched_fifo": "SCHED_FIFO not permitted" not in result.stderr,
        "mlockall": "mlockall failed" not in result.stderr,
    }
    for key, pattern in LINE.items():
        match = pattern.search(out)
        if not match:
            raise RuntimeError(f"unexpected output of {' '.join(command)}:\n{out}\n{result.stderr}")
        values = [float(v) for v in match.groups()]
        if key == "missed":
            record["missed_deadlines"], record["rejected_inputs"] = int(values[0]), int(values[1])
        else:
            record[key + "_us"] = dict(zip(("p50", "p99", "p99.9", "max"), values))
    record["steps"] = int(round(seconds * 1000))
    return record


def condition(name: str, loop: str, seconds: float, stress: bool, pin: bool) -> dict:
    print(f"  {name} ({seconds:g} s) ...", flush=True)
    load = subprocess.Popen(STRESS, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) if stress else None
    try:
        if load:
            time.sleep(2.0)  # let the load start
        record = run_loop(loop, seconds, pin)
    finally:
        if load:
            load.terminate()
            load.wait(timeout=30)
    record["condition"] = name
    return record


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loop", required=True, help="the natmotion_realtime_loop executable")
    parser.add_argument("--seconds", type=float, default=20.0, help="duration of each condition (default 20)")
    parser.add_argument("--out", default="bench/results/realtime.json", help="JSON output")
    args = parser.parse_args()
    if shutil.which("stress-ng") is None:
        print("bench_realtime: stress-ng is not installed (make bench-realtime installs it)", file=sys.stderr)
        return 2
    print(
        f"realtime loop idle and under stress-ng on {platform.node()} ({os.cpu_count()} CPUs, "
        f"kernel {platform.release()}):",
        flush=True,
    )
    records = [
        condition("idle", args.loop, args.seconds, stress=False, pin=False),
        condition("stress-ng", args.loop, args.seconds, stress=True, pin=False),
        condition("stress-ng, pinned", args.loop, args.seconds, stress=True, pin=True),
    ]
    load_average = os.getloadavg()
    report = {
        "kernel": platform.release(),
        "cpus": os.cpu_count(),
        "load_average_after": load_average,
        "stress": " ".join(STRESS),
        "conditions": records,
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(report, indent=2) + "\n")
    print(
        f"{'condition':20s} {'step p99.9':>10s} {'step max':>9s} {'wake p99.9':>10s} {'wake max':>9s} "
        f"{'missed':>7s} {'FIFO':>5s}"
    )
    for r in records:
        print(
            f"{r['condition']:20s} {r['step_us']['p99.9']:10.1f} {r['step_us']['max']:9.1f} "
            f"{r['wakeup_us']['p99.9']:10.1f} {r['wakeup_us']['max']:9.1f} {r['missed_deadlines']:7d} "
            f"{'yes' if r['sched_fifo'] else 'no':>5s}"
        )
    print(f"(latencies in us over {records[0]['steps']} steps each; results: {args.out})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
