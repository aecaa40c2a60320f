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


# A chain with a mimic joint coupled to a chain joint: coordinates j1 and j3, the follower
# j2 = -0.7 j1 + 0.2 between them (in [-1, 1.5], so j1 in [-1.857, 1.714]), a rotated tool frame.
MIMIC_PROBE = """<?xml version="1.0"?>
<robot name="mimic_probe">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <link name="l1"><inertial><origin xyz="0.1 0 0.05"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.015" ixy="0.001" ixz="0" iyz="0"/></inertial></link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0.2 0 0.1" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1.5" effort="5" velocity="1.5"/>
    <mimic joint="j1" multiplier="-0.7" offset="0.2"/>
  </joint>
  <link name="l2"><inertial><origin xyz="0.15 0.01 0"/><mass value="0.8"/>
    <inertia ixx="0.004" iyy="0.006" izz="0.005" ixy="0" ixz="0.0005" iyz="0"/></inertial></link>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0" rpy="0 0.2 0"/><axis xyz="1 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="3"/>
  </joint>
  <link name="l3"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.5"/>
    <inertia ixx="0.002" iyy="0.002" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="tcp" type="fixed">
    <parent link="l3"/><child link="tool"/><origin xyz="0.05 0 0.02" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="tool"/>
</robot>
"""
