"""The robot's 1 kHz torque law (RobotTorqueController) and the simulated hand (HandImpedance) from Python."""

import natmotion
import numpy as np
import pytest


def test_torque_law_matches_its_formula(lwr):
    rng = np.random.default_rng(3)
    controller = natmotion.RobotTorqueController(lwr, stiffness=80.0, damping_ratio=0.3, damping_stiffness=120.0)
    for _ in range(10):
        q = rng.uniform(0.8 * lwr.lower_limits, 0.8 * lwr.upper_limits)
        qd, target = rng.normal(0, 1, 7), q + rng.normal(0, 0.1, 7)
        os = lwr.operational_space(q)
        a = lwr.mass_matrix(q)
        joint = 80.0 * (target - q) - 2 * 0.3 * np.sqrt(120.0 * np.diag(a)) * qd
        expected = lwr.coriolis(q, qd) + lwr.gravity_torque(q) + os.nullspace.T @ joint
        assert np.allclose(controller.torque(q, qd, target), expected, atol=1e-9 * np.abs(expected).max())
        assert np.allclose(controller.torque(q, np.zeros(7), q), lwr.gravity_torque(q), atol=1e-9)


def test_torque_from_step_is_the_step_then_the_law(lwr):
    q0 = np.array([0.1, 0.5, 0.0, -1.2, 0.2, 0.7, 0.0])
    step, reference = (natmotion.make_step(lwr, "active", q0) for _ in range(2))
    controller = natmotion.RobotTorqueController(lwr)
    qd = np.full(7, 0.05)
    torque, status = controller.torque_from_step(step, q0, qd)
    assert status == natmotion.StepStatus.ok
    reference.step(*natmotion.pose_to_step_input(lwr.forward_kinematics(q0)), q0)
    assert np.allclose(step.q_desired, reference.q_desired, atol=1e-12)
    assert np.allclose(torque, controller.torque(q0, qd, step.q_desired), atol=1e-12)


def test_hand_wrench_formula():
    hand = natmotion.HandImpedance(stiffness=400.0, damping=10.0, tilt_stiffness=3.0, tilt_damping=0.2)
    axis = np.array([0.0, 0.6, 0.8])
    twist = np.array([0.1, 0.0, -0.2, 0.5, -1.0, 2.0])
    normal = np.array([0.0, 0.0, 1.0])
    w = hand.wrench([0.5, 0.0, 0.3], axis, twist, [0.51, 0.0, 0.3], [0.0, 0.1, 0.0], normal)
    assert np.allclose(w[:3], 400.0 * np.array([0.01, 0.0, 0.0]) + 10.0 * (np.array([0.0, 0.1, 0.0]) - twist[:3]))
    orthogonal = np.eye(3) - np.outer(axis, axis)
    assert np.allclose(w[3:], 3.0 * np.cross(axis, normal) - 0.2 * orthogonal @ twist[3:])
    assert abs(w[3:] @ axis) < 1e-12 + 0.2 * abs(axis @ orthogonal @ twist[3:])  # nothing about the tool axis


def test_bad_parameters_name_the_field(lwr):
    with pytest.raises(ValueError, match="damping_ratio"):
        natmotion.RobotTorqueController(lwr, damping_ratio=-0.1)
    with pytest.raises(ValueError, match="tilt_damping"):
        natmotion.HandImpedance(tilt_damping=float("nan"))
    controller = natmotion.RobotTorqueController(lwr)
    with pytest.raises(ValueError, match="q_desired"):
        controller.torque(np.zeros(7), np.zeros(7), np.zeros(6))
    with pytest.raises(ValueError, match="qd"):
        controller.torque(np.zeros(7), [0, 0, 0, np.inf, 0, 0, 0], np.zeros(7))
