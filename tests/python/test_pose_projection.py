"""The one pose error (natmotion.pose_error, pose.hpp) and the one projection onto a tool pose
(natmotion.project_to_pose, pose_projection.hpp) that the studies and the trials use: the error
against closed forms down to 1e-8 rad, the projection against the Newton loops it replaced (kept
below as references) on the studies' start poses and the trials' start postures, and its options."""

import natmotion
import numpy as np
import pytest
from natmotion import (
    JointLimitHandling,
    PoseConstraint,
    PoseProjectionOptions,
    PoseProjectionStatus,
    pose_error,
    project_to_pose,
)
from natmotion.studies import self_motion
from natmotion.studies.config import StudyConfig
from natmotion.studies.optimize import sample_start_configurations
from natmotion.trials import simulate


def rotation(axis, angle):
    """Rodrigues' formula: the closed form of a rotation by ``angle`` [rad] about ``axis``."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def pose(r=None, p=(0.0, 0.0, 0.0)):
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = np.eye(3) if r is None else r, p
    return t


# --- the loops project_to_pose replaced, as they were (references of the old behaviour) -------------


def old_rotation_vector(r):
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    twice_sine = np.linalg.norm(axis)
    angle = np.arctan2(0.5 * twice_sine, 0.5 * (np.trace(r) - 1.0))
    return 0.5 * axis if twice_sine < 1e-300 else axis * (angle / twice_sine)


def old_pose_error(target, current):
    return np.concatenate([target[:3, 3] - current[:3, 3], old_rotation_vector(target[:3, :3] @ current[:3, :3].T)])


def old_correct(robot, target, q, iterations=30):  # studies/self_motion.py
    for _ in range(iterations):
        e = old_pose_error(target, robot.forward_kinematics(q))
        if np.linalg.norm(e) < 1e-12:
            return q
        j = robot.jacobian(q)
        q = q + j.T @ np.linalg.solve(j @ j.T, e)
    return q if np.linalg.norm(old_pose_error(target, robot.forward_kinematics(q))) < 1e-9 else None


def old_inverse_kinematics(robot, target, q_seed, iterations=200):  # trials/simulate.py
    q = np.array(q_seed, dtype=float)
    for _ in range(iterations):
        e = old_pose_error(target, robot.forward_kinematics(q))
        if np.linalg.norm(e) < 1e-12:
            break
        j = robot.jacobian(q)
        q += j.T @ np.linalg.solve(j @ j.T + 1e-8 * np.eye(6), e)
        q = np.clip(q, robot.lower_limits, robot.upper_limits)
    assert np.linalg.norm(old_pose_error(target, robot.forward_kinematics(q))) <= 1e-8
    return q


def old_moved(robot, q, start, end, steps=20):  # trials/simulate.py, the tool axis only
    q = np.array(q, dtype=float)
    for s in np.linspace(0.0, 1.0, steps + 1)[1:]:
        target = start + s * (end - start)
        for _ in range(50):
            current = robot.forward_kinematics(q)
            axis = current[:3, 2]
            error = np.concatenate([target - current[:3, 3], np.cross(axis, simulate.TOOL_NORMAL)])
            if np.linalg.norm(error) < 1e-12:
                break
            j = robot.jacobian(q)
            rows = np.vstack([j[:3], (np.eye(3) - np.outer(axis, axis)) @ j[3:]])
            q += np.linalg.lstsq(rows, error, rcond=1e-10)[0]
        assert np.linalg.norm(error) <= 1e-9
    return q


@pytest.fixture(scope="module")
def lwr():
    return natmotion.models.lwr4plus()


@pytest.fixture(scope="module")
def study_starts():
    """The first start poses of every study (StudyConfig() seed 0)."""
    return sample_start_configurations(StudyConfig(), 20, np.random.default_rng(0))


# --- pose error ------------------------------------------------------------------------------------


@pytest.mark.parametrize("angle", [1e-8, 1e-10, 1e-6, 1e-3, 0.5, 2.0, np.pi - 1e-6])
def test_pose_error_reads_the_rotation_angle_exactly(angle):
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    start = pose(rotation([1.0, 2.0, 3.0], 0.7), [0.1, -0.2, 0.3])
    end = pose(rotation(axis, angle) @ start[:3, :3], start[:3, 3] + [1e-9, 0.0, -2e-9])
    e = pose_error(start, end)
    assert e.shape == (6,)
    # angle * axis, the closed form; abs: the rounding of composing the test's rotations (1e-16)
    assert e[3:] == pytest.approx(angle * axis, rel=1e-6, abs=1e-15)
    assert e[:3] == pytest.approx([1e-9, 0.0, -2e-9], rel=1e-6, abs=1e-20)
    # What it replaced in the studies would read 0 at 1e-8 rad: (trace - 1) / 2 = cos(1e-8) rounds to 1.
    if angle <= 1e-8:
        assert np.arccos(np.clip(0.5 * (np.trace(rotation(axis, angle)) - 1.0), -1.0, 1.0)) < angle / 10


def test_pose_error_checks_its_arguments():
    with pytest.raises(ValueError, match="from_pose must be a 4x4"):
        pose_error(np.eye(3), np.eye(4))
    with pytest.raises(ValueError, match="to_pose"):
        pose_error(np.eye(4), np.full((4, 4), np.nan))


# --- projection: the old behaviour on the studies' and the trials' starts ---------------------------


def test_the_self_motion_correction_is_unchanged_on_the_study_starts(lwr, study_starts):
    rng = np.random.default_rng(1)
    for q in study_starts:
        target = lwr.forward_kinematics(q)
        seed = q + 0.02 * rng.standard_normal(7)
        old, new = old_correct(lwr, target, seed), self_motion._correct(lwr, target, seed)
        assert (old is None) == (new is None)
        if old is not None:
            assert np.max(np.abs(new - old)) < 1e-10
            assert np.linalg.norm(pose_error(lwr.forward_kinematics(new), target)) < 1e-9


def test_the_full_pose_inverse_kinematics_is_unchanged_on_the_study_starts(lwr, study_starts):
    rng = np.random.default_rng(2)
    for q in study_starts:
        target = lwr.forward_kinematics(q)
        seed = np.clip(q + 0.05 * rng.standard_normal(7), lwr.lower_limits, lwr.upper_limits)
        new = simulate.inverse_kinematics(lwr, target, seed)
        assert np.max(np.abs(new - old_inverse_kinematics(lwr, target, seed))) < 1e-10
        assert np.linalg.norm(pose_error(lwr.forward_kinematics(new), target)) < 1e-8


def test_the_trials_centre_posture_has_its_tool_axis_on_the_normal(lwr):
    """The old rotation vector read a rotation by pi as none (R symmetric: no axis from R - R^T), and
    NOMINAL_POSTURE's tool frame is turned by pi about the tool axis from tool_pose_target's: the old
    full-pose inverse kinematics stopped with the tool axis 0.042 rad off the normal. The centre
    posture now reaches the position and the axis (the rotation about it free, as for the hand)."""
    centre = simulate.tool_pose_target(simulate.TARGET_CENTRE)
    nominal = lwr.forward_kinematics(simulate.NOMINAL_POSTURE)
    assert np.linalg.norm(pose_error(nominal, centre)[3:]) == pytest.approx(np.pi, abs=1e-6)
    assert np.linalg.norm(old_pose_error(centre, nominal)[3:]) == 0.0  # the old reading of that pi
    old = lwr.forward_kinematics(old_inverse_kinematics(lwr, centre, simulate.NOMINAL_POSTURE))
    assert np.arccos(-old[2, 2]) == pytest.approx(0.0416, abs=1e-3)
    q_centre = simulate.inverse_kinematics(lwr, centre, simulate.NOMINAL_POSTURE, tool_axis_only=True)
    reached = lwr.forward_kinematics(q_centre)
    assert reached[:3, 3] == pytest.approx(simulate.TARGET_CENTRE, abs=1e-11)
    assert reached[:3, 2] == pytest.approx(simulate.TOOL_NORMAL, abs=1e-11)
    assert q_centre[[0, 2, 4, 6]] == pytest.approx(np.zeros(4), abs=1e-12)  # on the nominal posture's branch


def test_the_trials_moves_to_the_reference_points_are_unchanged(lwr):
    q_centre = simulate.inverse_kinematics(
        lwr, simulate.tool_pose_target(simulate.TARGET_CENTRE), simulate.NOMINAL_POSTURE, tool_axis_only=True
    )
    for point in simulate.reference_points():
        new = simulate._moved(lwr, q_centre, simulate.TARGET_CENTRE, point)
        assert np.max(np.abs(new - old_moved(lwr, q_centre, simulate.TARGET_CENTRE, point))) < 1e-9
        reached = lwr.forward_kinematics(new)
        assert reached[:3, 3] == pytest.approx(point, abs=1e-11)
        assert reached[:3, 2] == pytest.approx(simulate.TOOL_NORMAL, abs=1e-11)


def test_the_self_motion_sweep_is_unchanged(lwr, study_starts):
    q0 = study_starts[0]
    target = lwr.forward_kinematics(q0)
    new = self_motion.sweep(lwr, q0, 2, samples=50)
    original = self_motion._correct
    try:
        self_motion._correct = old_correct
        old = self_motion.sweep(lwr, q0, 2, samples=50)
    finally:
        self_motion._correct = original
    assert new["closed"] == old["closed"] and len(new["q"]) == len(old["q"])
    assert np.max(np.abs(np.subtract(new["q"], old["q"]))) < 1e-8
    assert max(np.linalg.norm(pose_error(lwr.forward_kinematics(q), target)) for q in new["q"]) < 1e-9


# --- projection: options and statuses --------------------------------------------------------------


def test_statuses_of_the_projection(lwr, study_starts):
    q0 = study_starts[3]
    target = lwr.forward_kinematics(q0)
    result = project_to_pose(lwr, target, q0 + 0.05)
    assert result.status == PoseProjectionStatus.converged and result.converged
    assert result.position_error < 1e-12 and result.rotation_error < 1e-12 and result.iterations >= 2
    one = project_to_pose(lwr, target, q0 + 0.05, PoseProjectionOptions(max_iterations=1))
    assert one.status == PoseProjectionStatus.not_converged and not one.converged and one.iterations == 1
    beyond = np.array(q0)
    beyond[2] = lwr.upper_limits[2] + 0.05
    outside = project_to_pose(
        lwr,
        lwr.forward_kinematics(beyond),
        beyond + 1e-3,
        PoseProjectionOptions(joint_limits=JointLimitHandling.reject),
    )
    assert outside.status == PoseProjectionStatus.outside_joint_limits
    clamped = project_to_pose(
        lwr,
        lwr.forward_kinematics(beyond),
        beyond + 1e-3,
        PoseProjectionOptions(joint_limits=JointLimitHandling.clamp, damping=1e-8, max_iterations=200),
    )
    assert clamped.converged and np.all(clamped.q <= lwr.upper_limits) and np.all(clamped.q >= lwr.lower_limits)


def test_the_tool_axis_projection_leaves_the_rotation_about_the_axis_free(lwr, study_starts):
    q0 = study_starts[5]
    here = lwr.forward_kinematics(q0)
    turned = here.copy()
    turned[:3, :3] = here[:3, :3] @ rotation([0, 0, 1], 0.8)
    options = PoseProjectionOptions(constraint=PoseConstraint.tool_axis)
    assert project_to_pose(lwr, turned, q0, options).iterations == 0
    assert project_to_pose(lwr, turned, q0).iterations > 0  # the full pose is 0.8 rad away


def test_options_are_validated_by_the_core_naming_the_field(lwr):
    q = np.zeros(7)
    target = lwr.forward_kinematics(q)
    for field, value, bound in (
        ("tolerance", 0.0, "> 0"),
        ("acceptance", 1e-13, ">= tolerance"),
        ("damping", -1.0, ">= 0"),
        ("max_iterations", 0, ">= 1"),
        ("limit_tolerance", float("nan"), ">= 0"),
    ):
        options = PoseProjectionOptions(**{field: value})
        with pytest.raises(ValueError, match=f"PoseProjectionOptions.{field} must be .*{bound}"):
            options.validate()
        with pytest.raises(ValueError, match=f"PoseProjectionOptions.{field}"):
            project_to_pose(lwr, target, q, options)
    with pytest.raises(TypeError, match="no field 'tolerence'"):
        PoseProjectionOptions(tolerence=1e-9)
    with pytest.raises(ValueError, match="q0 must have 7"):
        project_to_pose(lwr, target, np.zeros(3))
    assert "tool_axis" in repr(PoseProjectionOptions(constraint=PoseConstraint.tool_axis))
