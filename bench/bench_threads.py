"""Do the calls that release the GIL run in parallel on one shared Robot? Prints a table, writes
bench/results/threads.json.

For each call, the same total work (calls x configurations) is timed once in one thread and once
split over `--threads` threads sharing one Robot (and one Measure). speedup = single-thread wall
time / threaded wall time: about the number of free cores when the call runs without the GIL, about
1 when it holds it (or when no second core is free: a machine shared by other jobs). "py thread" is
the rate of a pure-Python counting thread while the calls run in another, over its rate alone: the
GIL-free share of the calls, independent of the cores. tests/python/test_threads.py checks that the threaded results are right.

    python bench/bench_threads.py [--threads 2] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import os
import threading
import time
from pathlib import Path

import natmotion
import numpy as np
from natmotion import PostureOptimizationMethod, PostureOptimizationOptions, optimize_posture

OUT = Path(__file__).resolve().parent / "results" / "threads.json"


def configurations(robot, count, seed=3):
    rng = np.random.default_rng(seed)
    lower, upper = robot.lower_limits, robot.upper_limits
    return [(lower + upper) / 2 + 0.4 * (upper - lower) * rng.uniform(-1.0, 1.0, robot.dof) for _ in range(count)]


def wall_time(work, threads: int) -> float:
    """Wall time of work(k) in `threads` threads started together."""
    barrier = threading.Barrier(threads + 1)

    def target(k):
        barrier.wait()
        work(k)

    pool = [threading.Thread(target=target, args=(k,)) for k in range(threads)]
    for t in pool:
        t.start()
    barrier.wait()
    t0 = time.perf_counter()
    for t in pool:
        t.join()
    return time.perf_counter() - t0


def python_progress(work) -> float:
    """Ticks per second of a pure-Python counting thread while work() runs in this one."""
    state = {"stop": False, "ticks": 0}

    def count():
        while not state["stop"]:
            state["ticks"] += 1

    counter = threading.Thread(target=count)
    counter.start()
    t0 = time.perf_counter()
    work()
    elapsed = time.perf_counter() - t0
    state["stop"] = True
    counter.join()
    return state["ticks"] / elapsed


def measure(name, call, items, threads: int, repeat: int, alone: float) -> dict:
    """Best of `repeat` wall times of every item in one thread and split over `threads` threads."""

    def serial(_):
        for x in items:
            call(x)

    def share(k):
        for x in items[k::threads]:
            call(x)

    single = min(wall_time(serial, 1) for _ in range(repeat))
    threaded = min(wall_time(share, threads) for _ in range(repeat))
    progress = python_progress(lambda: serial(0)) / alone
    return {
        "call": name,
        "calls": len(items),
        "threads": threads,
        "single_thread_s": single,
        "threaded_s": threaded,
        "speedup": single / threaded,
        "python_thread_progress": progress,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()

    robot = natmotion.models.lwr4plus()
    measures = natmotion.standard_measures(robot)
    kinematic = PostureOptimizationOptions(method=PostureOptimizationMethod.kinematic)
    simulated = PostureOptimizationOptions(method=PostureOptimizationMethod.simulation, max_time=1.0)
    qs = configurations(robot, 64)
    cases = [  # each about 0.3-1 s of work in one thread
        (
            "optimize_posture (simulation 1 s, c_mass)",
            lambda q: optimize_posture(robot, measures["c_mass"], q, simulated),
            qs[:16],
        ),
        (
            "optimize_posture (kinematic, c_mass)",
            lambda q: optimize_posture(robot, measures["c_mass"], q, kinematic),
            qs * 10,
        ),
        ("Robot.operational_space", robot.operational_space, qs * 1000),
        ("Measure.value_and_gradient (c_friction_force)", measures["c_friction_force"].value_and_gradient, qs * 300),
        ("Robot.forward_kinematics (holds the GIL)", robot.forward_kinematics, qs * 1000),
    ]
    alone = python_progress(lambda: time.sleep(0.5))
    rows = [measure(name, call, items, args.threads, args.repeat, alone) for name, call, items in cases]
    result = {"cpus": os.cpu_count(), "threads": args.threads, "rows": rows}

    load = os.getloadavg()[0]
    result["load_average"] = load
    print(
        f"one shared Robot, {args.threads} threads, {os.cpu_count()} CPUs, load average {load:.1f} (best of {args.repeat})"
    )
    print(f"{'call':48s} {'calls':>6s} {'1 thread [s]':>13s} {'threads [s]':>12s} {'speedup':>8s} {'py thread':>9s}")
    for r in rows:
        print(
            f"{r['call']:48s} {r['calls']:6d} {r['single_thread_s']:13.3f} {r['threaded_s']:12.3f} {r['speedup']:8.2f} "
            f"{r['python_thread_progress']:9.2f}"
        )
    print(
        "py thread: a counting Python thread's rate while the calls run, over its rate alone (GIL released during "
        "long calls: near 1 even on one free core; held: low)"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"written to {args.out}")


if __name__ == "__main__":
    main()
