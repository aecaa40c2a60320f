"""One Robot shared by threads: the calls that release the GIL (optimize_posture, operational_space,
the derivatives, Measure.value_and_gradient) give from four threads at once exactly what they give
from one. A model or workspace shared unsafely between threads (KDL's cached joint poses, one Data
for every evaluation) makes some of these calls return wrong values, which the comparison catches.
How much the threads gain in wall time is measured by bench/bench_threads.py, not asserted here.
"""

import threading

import natmotion
import numpy as np
from natmotion import PostureOptimizationMethod, PostureOptimizationOptions, optimize_posture

THREADS = 4
CONFIGURATIONS = 6
OPTIMIZATION_ROUNDS = 2  # per optimising thread, each over every configuration
#: The paper's simulated descent for 1 s (1000 control periods, each evaluating the model many times:
#: a long run of GIL-free C++ exposed to any unsafe sharing); it need not converge to be compared.
SIMULATED_SECONDS = 1.0


def configurations(robot, count, seed=11):
    """Configurations uniform within 80 % of each joint's range (away from the limits)."""
    rng = np.random.default_rng(seed)
    lower, upper = robot.lower_limits, robot.upper_limits
    middle, half = (lower + upper) / 2, 0.4 * (upper - lower)
    return [middle + half * rng.uniform(-1.0, 1.0, robot.dof) for _ in range(count)]


def evaluations(robot, measure, q):
    """Every GIL-releasing evaluation on the robot at q, as a flat list of arrays."""
    os = robot.operational_space(q)
    value, gradient = measure.value_and_gradient(q)
    return [
        os.lambda_v_inv,
        os.lambda_w_inv,
        os.nullspace,
        os.jacobian,
        os.mass_matrix,
        np.array([value]),
        gradient,
        robot.mass_matrix_derivatives(q),
    ]


def optimum(robot, measure, q, options):
    result = optimize_posture(robot, measure, q, options)
    return [result.q, np.array([result.value, result.iterations])]


def run_in_threads(work):
    """work(k) in THREADS threads started together; the exceptions they raised, re-raised here."""
    barrier = threading.Barrier(THREADS)
    errors = []

    def target(k):
        try:
            barrier.wait()
            work(k)
        except BaseException as error:  # noqa: BLE001 - handed to the main thread
            errors.append(error)

    threads = [threading.Thread(target=target, args=(k,)) for k in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]


def test_a_shared_robot_gives_the_single_thread_results():
    robot = natmotion.models.lwr4plus()
    measures = natmotion.standard_measures(robot)
    friction, mass = measures["c_friction_force"], measures["c_mass"]
    qs = configurations(robot, CONFIGURATIONS)
    options = PostureOptimizationOptions(method=PostureOptimizationMethod.simulation, max_time=SIMULATED_SECONDS)
    expected_evaluations = [evaluations(robot, friction, q) for q in qs]
    expected_optima = [optimum(robot, mass, q, options) for q in qs]
    wrong = {"evaluations": 0, "optima": 0}
    calls = {"evaluations": 0, "optima": 0}
    lock = threading.Lock()
    optimizers_running = [THREADS // 2]

    def count(kind, got, expected):
        bad = not all(np.array_equal(a, b) for a, b in zip(got, expected))
        with lock:
            calls[kind] += 1
            wrong[kind] += bad

    def work(k):
        # Two threads optimise while two evaluate, all on the one robot (and its measures), until
        # the optimisers are done.
        if k % 2 == 0:
            try:
                for i in range(OPTIMIZATION_ROUNDS * len(qs)):
                    j = (i + k) % len(qs)
                    count("optima", optimum(robot, mass, qs[j], options), expected_optima[j])
            finally:
                with lock:
                    optimizers_running[0] -= 1
        else:
            while optimizers_running[0] > 0:
                for j, q in enumerate(qs):
                    count("evaluations", evaluations(robot, friction, q), expected_evaluations[j])

    run_in_threads(work)
    assert calls["optima"] == THREADS // 2 * OPTIMIZATION_ROUNDS * CONFIGURATIONS and calls["evaluations"] > 0
    assert wrong == {"evaluations": 0, "optima": 0}, f"{wrong} of {calls} calls differ from one thread's results"


def test_errors_raised_without_the_gil_reach_python_in_their_thread():
    """A bad q0 found by the core while the GIL is released is a ValueError in the calling thread."""
    robot = natmotion.models.lwr4plus()
    measure = natmotion.standard_measures(robot)["c_mass"]
    outside = (robot.lower_limits + robot.upper_limits) / 2
    outside[0] = robot.upper_limits[0] + 0.1
    messages = []

    def work(k):
        try:
            optimize_posture(robot, measure, outside)
        except ValueError as error:
            messages.append(str(error))

    run_in_threads(work)
    assert len(messages) == THREADS
    assert all(m.startswith("q0[0] = ") and "outside the joint limits [" in m for m in messages), messages
