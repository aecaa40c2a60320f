"""Latency of the 1 ms real-time step called from Python (pytest-benchmark), on the KUKA LWR 4+.

One RealtimeStep.step() call per round (pytest-benchmark pedantic mode, iterations=1), 20,000
rounds (NATMOTION_BENCH_STEP_ROUNDS) after 2,000 warm-up rounds, holding the tool pose of a fixed
start configuration with the default active strategy (natmotion.make_step: mass 0.5 + friction
force 0.5 normalised at q0, plus the joint-limit barrier; zero-order-hold gradient). Each call is
a whole control period as a robot would run it: argument conversion, the simulated period (six
Dormand-Prince stages of the controller (22)), the projection onto the pose, and the status.

Prints p50 / p99 / max in microseconds, asserts the paper's budget (p99 < 800 us, the share of the
1 ms period left to the step), and writes {"step_python": {...}} to bench/results/step_python.json.

Run: .venv/bin/python -m pytest bench/test_bench_step_python.py -s
"""

from __future__ import annotations

import json
import math
import os
import platform
import time
from pathlib import Path

import pytest

pytest.importorskip("pytest_benchmark")
np = pytest.importorskip("numpy")
natmotion = pytest.importorskip("natmotion")

ROUNDS = int(os.environ.get("NATMOTION_BENCH_STEP_ROUNDS", "20000"))
WARMUP = 2000
from natmotion.paper import PAPER  # noqa: E402 (after the skips)

BUDGET_P99_US = PAPER["step_worst_case_us"]  # the paper's worst case, where the paper's numbers live
#: The demo configuration of the Makefile, in [rad].
Q0 = np.array([0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1])
RESULT = Path(__file__).resolve().parent / "results" / "step_python.json"


def percentile(sorted_values, p):
    """Nearest-rank percentile (as in natmotion_bench and bench/run_all.py)."""
    rank = math.ceil(p * len(sorted_values))
    return sorted_values[min(len(sorted_values) - 1, max(rank, 1) - 1)]


def own_timing(call, rounds, warmup):
    """Per-call times in [s] by perf_counter, when pytest-benchmark does not collect them."""
    for _ in range(warmup):
        call()
    times = []
    clock = time.perf_counter
    for _ in range(rounds):
        start = clock()
        call()
        times.append(clock() - start)
    return times


def test_step_python(benchmark):
    robot = natmotion.models.lwr4plus()
    step = natmotion.make_step(robot, "active", Q0)
    target = robot.forward_kinematics(Q0)
    position, quaternion = natmotion.pose_to_step_input(target)
    statuses = []

    def call():
        statuses.append(step.step(position, quaternion))

    benchmark.pedantic(call, rounds=ROUNDS, warmup_rounds=WARMUP, iterations=1)
    stats = getattr(benchmark, "stats", None)
    if stats is not None and len(stats.stats.data) >= ROUNDS:
        seconds = list(stats.stats.data)
    else:  # --benchmark-disable: pedantic ran once; time the calls here
        seconds = own_timing(call, ROUNDS, WARMUP)
    assert all(s == natmotion.StepStatus.ok for s in statuses)
    position_error, rotation_error = step.position_error, step.rotation_error
    assert position_error < 1e-4 and rotation_error < 1e-3

    us = sorted(s * 1e6 for s in seconds)
    figures = {
        "p50_us": percentile(us, 0.50),
        "p99_us": percentile(us, 0.99),
        "p999_us": percentile(us, 0.999),
        "max_us": us[-1],
        "mean_us": sum(us) / len(us),
        "calls": len(us),
        "source": "python",
        "description": "RealtimeStep.step() from Python, LWR 4+ holding a pose, default active strategy "
        "(make_step), one call per sample",
    }
    benchmark.extra_info.update(entry="step_python", **figures)
    print(
        f"\nstep_python ({len(us)} calls, {platform.python_implementation()} {platform.python_version()}): "
        f"p50 {figures['p50_us']:.1f} us, p99 {figures['p99_us']:.1f} us, p99.9 {figures['p999_us']:.1f} us, "
        f"max {figures['max_us']:.1f} us (budget p99 < {BUDGET_P99_US:.0f} us)"
    )

    RESULT.parent.mkdir(parents=True, exist_ok=True)
    RESULT.write_text(json.dumps({"step_python": figures}, indent=2) + "\n")
    assert figures["p99_us"] < BUDGET_P99_US
