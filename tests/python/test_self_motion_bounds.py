"""Property test: the step's self-motion bounds (SelfMotionLimits) hold over random starts and
random tool motions, for the descent strategies (active with the paper's gains, elbow_up)."""

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
import natmotion  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st
from natmotion.controllers import make_step, pose_to_step_input  # noqa: E402

LIMITS = natmotion.SelfMotionLimits()


@settings(max_examples=8, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    strategy=st.sampled_from(["active", "elbow_up"]),
    speed=st.floats(0.0, 0.08),
    spin=st.floats(-0.3, 0.3),
)
def test_self_motion_bounds_hold(seed, strategy, speed, spin):
    lwr = natmotion.models.lwr4plus()
    rng = np.random.default_rng(seed)
    lower, upper = lwr.lower_limits, lwr.upper_limits
    q0 = lower + (upper - lower) * (0.3 + 0.4 * rng.random(lwr.dof))
    # the paper's gains (time_constant=None): without the bounds this self-motion exceeds them
    step = make_step(lwr, strategy, q0, time_constant=None)
    start = lwr.forward_kinematics(q0)
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    previous, q_previous = np.zeros(lwr.dof), q0
    worst_speed = worst_change = 0.0
    for k in range(1, 1501):
        t = 1e-3 * k
        pose = start.copy()
        pose[:3, 3] += direction * speed * np.sin(t)
        angle = spin * np.sin(t)
        c, s = np.cos(angle), np.sin(angle)
        skew = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        pose[:3, :3] = (np.eye(3) + s * skew + (1 - c) * skew @ skew) @ start[:3, :3]
        status = step.step(*pose_to_step_input(pose))
        if status != natmotion.StepStatus.ok:
            assert str(status) in ("joint_limit_reached", "projection_failed")
            break
        v = step.self_motion_velocity
        assert np.all(np.isfinite(step.q_desired))
        assert np.all(step.q_desired >= lower) and np.all(step.q_desired <= upper)
        worst_speed = max(worst_speed, np.linalg.norm(v))
        assert step.self_motion_link_speed <= LIMITS.link_speed * (1 + 1e-9)
        if not step.limited and np.linalg.norm(v) < LIMITS.joint_speed * (1 - 1e-9):
            # the change from the last qd_s carried into this step's null space (N at its start)
            carried = lwr.operational_space(q_previous).nullspace @ previous
            worst_change = max(worst_change, np.linalg.norm(v - carried) / 1e-3)
        previous, q_previous = v, step.q_desired
        assert step.position_error < step.options.resync_tolerance  # accepted: the tool on the pose
    assert worst_speed <= LIMITS.joint_speed * (1 + 1e-9)
    assert worst_change <= LIMITS.joint_acceleration * (1 + 1e-6)
