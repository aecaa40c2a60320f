"""Helpers shared by the Python tests (importable because pytest puts tests/python on sys.path)."""

import numpy as np


def random_configurations(robot, count, seed=0, margin=0.1):
    """`count` configurations uniform within the joint limits shrunk by `margin` rad."""
    rng = np.random.default_rng(seed)
    lo = robot.lower_limits + margin
    hi = robot.upper_limits - margin
    return [rng.uniform(lo, hi) for _ in range(count)]


def central_difference(f, q, h=1e-5):
    """d f / d q_k for each k by the 4th-order central difference; f returns an array or a float.
    Result: array with a leading axis k."""
    q = np.asarray(q, dtype=float)
    out = []
    for k in range(q.size):
        def at(s, k=k):
            x = q.copy()
            x[k] += s * h
            return np.asarray(f(x), dtype=float)
        out.append((8.0 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12.0 * h))
    return np.array(out)


def assert_close(actual, expected, rtol=1e-9, atol=0.0, what=""):
    """max |actual - expected| <= rtol * max(1, max |expected|) + atol, with a readable message."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    if expected.ndim == 0:
        expected = np.broadcast_to(expected, actual.shape)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} != {expected.shape}"
    error = float(np.max(np.abs(actual - expected))) if actual.size else 0.0
    bound = rtol * max(1.0, float(np.max(np.abs(expected))) if expected.size else 1.0) + atol
    assert error <= bound, f"{what}: max error {error:.3e} > {bound:.3e}"
