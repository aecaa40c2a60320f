"""Per-call latency of natmotion called from Python, on the KUKA LWR 4+ (pytest-benchmark).

Every benchmark times single calls (pytest-benchmark pedantic mode, one call per round, rounds =
NATMOTION_BENCH_ROUNDS, default 20000) on a fixed pre-drawn set of random configurations within
the joint limits, handed to the call by an untimed setup. The percentiles of the per-call times
(p50, p99, p99.9, max) go into each benchmark's extra_info and are printed at the end of the run
(bench/conftest.py). Entry names are those of natmotion_bench (bench_core.cpp) with a py_ prefix,
so the two can be compared line by line: the difference is the cost of the binding (argument
conversion, result arrays, the GIL).

Run: .venv/bin/python -m pytest bench/test_bench_python.py --benchmark-only  (or bench/run_all.py)
"""

from __future__ import annotations

import itertools
import math
import os

import pytest

pytest.importorskip("pytest_benchmark")
np = pytest.importorskip("numpy")
natmotion = pytest.importorskip("natmotion")

ROUNDS = int(os.environ.get("NATMOTION_BENCH_ROUNDS", "20000"))
WARMUP = max(100, ROUNDS // 10)
CONFIGS = 1024
SEED = 12345
U = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])


def percentile(sorted_values, p):
    """Nearest-rank percentile (as in natmotion_bench)."""
    rank = math.ceil(p * len(sorted_values))
    return sorted_values[min(len(sorted_values) - 1, max(rank, 1) - 1)]


def make_robot():
    models = getattr(natmotion, "models", None)
    if models is not None and hasattr(models, "lwr4plus"):
        return models.lwr4plus()
    pytest.skip("natmotion.models.lwr4plus() is not available")


@pytest.fixture(scope="module")
def robot():
    return make_robot()


@pytest.fixture(scope="module")
def configurations(robot):
    rng = np.random.default_rng(SEED)
    lo = np.asarray(robot.lower_limits, dtype=float)
    hi = np.asarray(robot.upper_limits, dtype=float)
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    qs = [rng.uniform(lo, hi) for _ in range(CONFIGS)]
    qds = [rng.uniform(-1.0, 1.0, robot.dof) for _ in range(CONFIGS)]
    return qs, qds


def run(benchmark, entry, description, target, configurations, with_qd=False, report=None):
    """Time `target(q)` (or `target(q, qd)`) once per round and record per-call percentiles."""
    qs, qds = configurations
    cycle = itertools.cycle(range(len(qs)))

    def setup():
        i = next(cycle)
        return ((qs[i], qds[i]) if with_qd else (qs[i],)), {}

    benchmark.pedantic(target, setup=setup, rounds=ROUNDS, warmup_rounds=WARMUP, iterations=1)
    us = sorted(d * 1e6 for d in benchmark.stats.stats.data)
    figures = dict(
        calls=len(us),
        p50_us=percentile(us, 0.50),
        p99_us=percentile(us, 0.99),
        p999_us=percentile(us, 0.999),
        max_us=us[-1],
    )
    benchmark.extra_info.update(entry=entry, description=description, **figures)
    if report is not None:
        report.append((entry, figures))


@pytest.fixture
def timed(benchmark, configurations, per_call_report):
    """timed(entry, description, target, with_qd=False): benchmark single calls of target."""

    def timed_run(entry, description, target, with_qd=False):
        run(benchmark, entry, description, target, configurations, with_qd=with_qd, report=per_call_report)

    return timed_run


# --- baseline, kinematics, dynamics ------------------------------------------------------------


def test_timer_overhead(timed):
    timed("py_timer_overhead", "a Python no-op taking q (floor of every figure)", lambda q: None)


def test_jacobian(timed, robot):
    timed("py_jacobian", "Robot.jacobian(q): compute_kinematics + 6 x n array", robot.jacobian)


def test_mass_matrix(timed, robot):
    timed("py_mass_matrix", "Robot.mass_matrix(q): A(q) + Cholesky + A^-1, n x n array", robot.mass_matrix)


def test_coriolis(timed, robot):
    timed("py_coriolis", "Robot.coriolis(q, qd)", robot.coriolis, with_qd=True)


def test_gravity(timed, robot):
    timed("py_gravity", "Robot.gravity_torque(q)", robot.gravity_torque)


def test_operational_space(timed, robot):
    timed(
        "py_operational_space",
        "Robot.operational_space(q): compute_operational_space + copies",
        robot.operational_space,
    )


def test_lambda_v_inv(timed, robot):
    timed(
        "py_lambda_v_inv",
        "Robot.operational_space(q).lambda_v_inv (3 x 3 array)",
        lambda q: robot.operational_space(q).lambda_v_inv,
    )


def test_mass_matrix_derivatives(timed, robot):
    timed(
        "py_mass_matrix_derivatives",
        "Robot.mass_matrix_derivatives(q): compute_derivatives + (n, n, n)",
        robot.mass_matrix_derivatives,
    )


def test_jacobian_derivatives(timed, robot):
    timed(
        "py_jacobian_derivatives",
        "Robot.jacobian_derivatives(q): compute_derivatives + (n, 6, n)",
        robot.jacobian_derivatives,
    )


# --- measures ----------------------------------------------------------------------------------

SINGLE_TERMS = {
    "c_mass": lambda T: T.mass(),
    "c_inertia": lambda T: T.inertia(),
    "c_directional_mass": lambda T: T.directional_mass(U, 1),
    "c_directional_mass_effective": lambda T: T.directional_mass(U, -1),
    "c_directional_inertia": lambda T: T.directional_inertia(U, 1),
    "c_friction_force": lambda T: T.friction_force(),
    "c_friction_torque": lambda T: T.friction_torque(),
    "c_directional_friction_force": lambda T: T.directional_friction_force(U),
    "c_directional_friction_torque": lambda T: T.directional_friction_torque(U),
    "c_joint_limits": lambda T: T.joint_limits(),
}


def friction_model(robot):
    return natmotion.AtanFriction(robot.dof, 1.5, 100.0)


def single_measure(robot, key):
    return natmotion.Measure(robot, [SINGLE_TERMS[key](natmotion.MeasureTerm)], friction_model(robot))


def combined_measure(robot, q0):
    T = natmotion.MeasureTerm
    measure = natmotion.Measure(robot, [T.mass(weight=0.5), T.friction_force(weight=0.5)], friction_model(robot))
    measure.normalize_at(q0)
    return measure


def central_difference(measure, n, h=1e-6):
    """14-evaluation (2 per joint) central-difference gradient, written in Python."""

    def gradient(q):
        g = np.empty(n)
        x = np.array(q, dtype=float)
        for k in range(n):
            x[k] = q[k] + h
            plus = measure.value(x)
            x[k] = q[k] - h
            minus = measure.value(x)
            x[k] = q[k]
            g[k] = (plus - minus) / (2.0 * h)
        return g

    return gradient


@pytest.mark.parametrize("key", list(SINGLE_TERMS))
def test_value(timed, robot, key):
    measure = single_measure(robot, key)
    timed(f"py_value_{key}", f"Measure.value(q), {key}", measure.value)


@pytest.mark.parametrize("key", list(SINGLE_TERMS))
def test_grad_analytic(timed, robot, key):
    measure = single_measure(robot, key)
    timed(f"py_grad_{key}_analytic", f"Measure.value_and_gradient(q), {key}", measure.value_and_gradient)


def test_value_combined(timed, robot, configurations):
    measure = combined_measure(robot, configurations[0][0])
    timed("py_value_combined", "Measure.value(q), 50/50 normalised mass + friction_force", measure.value)


def test_grad_combined_analytic(timed, robot, configurations):
    measure = combined_measure(robot, configurations[0][0])
    timed(
        "py_grad_combined_analytic",
        "Measure.value_and_gradient(q), 50/50 normalised mass + friction",
        measure.value_and_gradient,
    )


def test_grad_c_mass_central_difference(timed, robot):
    measure = single_measure(robot, "c_mass")
    timed(
        "py_grad_c_mass_central_difference",
        "14 Measure.value calls from a Python loop, c_mass",
        central_difference(measure, robot.dof),
    )


def test_grad_combined_central_difference(timed, robot, configurations):
    measure = combined_measure(robot, configurations[0][0])
    timed(
        "py_grad_combined_central_difference",
        "14 Measure.value calls from a Python loop, combined",
        central_difference(measure, robot.dof),
    )
