"""The robot's 1 kHz torque law (RobotTorqueController) and the simulated hand (HandImpedance) from Python."""

import natmotion
import numpy as np
import pytest


def test_the_papers_torque_law_matches_its_formula(lwr):
    rng = np.random.default_rng(3)
    controller = natmotion.RobotTorqueController(
        lwr, stiffness=80.0, damping_ratio=0.3, damping_stiffness=120.0, torque_law="paper"
    )
    for _ in range(10):
        q = rng.uniform(0.8 * lwr.lower_limits, 0.8 * lwr.upper_limits)
        qd, target = rng.normal(0, 1, 7), q + rng.normal(0, 0.1, 7)
        os = lwr.operational_space(q)
        a = lwr.mass_matrix(q)
        joint = 80.0 * (target - q) - 2 * 0.3 * np.sqrt(120.0 * np.diag(a)) * qd
        expected = lwr.coriolis(q, qd) + lwr.gravity_torque(q) + os.nullspace.T @ joint
        assert np.allclose(controller.torque(q, qd, target), expected, atol=1e-9 * np.abs(expected).max())
        assert np.allclose(controller.torque(q, np.zeros(7), q), lwr.gravity_torque(q), atol=1e-9)


def test_the_passive_law_damps_every_null_space_mode_and_adds_nothing_but_gravity_outside_it(lwr):
    """tau - g lies in the dynamically consistent null space (J A^-1 (tau - g) = 0); on a motion qd = z nu along
    null(J) (z from an SVD) the damping force is -2 zeta sqrt(K_d Lambda_nu) nu, Lambda_nu = z^T A z: the
    mode's damping ratio is zeta; the damping never does positive work."""
    rng = np.random.default_rng(4)
    zeta, k_d = 0.3, 120.0
    controller = natmotion.RobotTorqueController(lwr, stiffness=80.0, damping_ratio=zeta, damping_stiffness=k_d)
    assert controller.torque_law == natmotion.DEFAULT_TORQUE_LAW == "passive"
    for _ in range(10):
        q = rng.uniform(0.8 * lwr.lower_limits, 0.8 * lwr.upper_limits)
        qd, target = rng.normal(0, 1, 7), q + rng.normal(0, 0.1, 7)
        controller.reset_tank()
        tau = controller.torque(q, qd, target)
        a, jacobian = lwr.mass_matrix(q), lwr.jacobian(q)
        beyond_gravity = tau - lwr.gravity_torque(q)
        tool_per_torque = jacobian @ np.linalg.inv(a)  # [m/s^2 / Nm; ...]: its norm is 1e4 (the light wrist)
        tool = tool_per_torque @ beyond_gravity
        assert np.linalg.norm(tool) < 1e-9 * np.linalg.norm(tool_per_torque) * np.linalg.norm(beyond_gravity)
        assert controller.damping_torque @ qd <= 1e-12
        z = np.linalg.svd(jacobian)[2][-1]
        controller.torque(q, 0.7 * z, q)
        expected = -2 * zeta * np.sqrt(k_d * (z @ a @ z)) * 0.7
        assert z @ controller.damping_torque == pytest.approx(expected, rel=1e-9)
        assert np.allclose(controller.torque(q, np.zeros(7), q), lwr.gravity_torque(q), atol=1e-9)


def test_the_tank_books_the_springs_work_and_never_runs_dry(lwr):
    """The tank starts at the self-motion's kinetic energy at 0.5 rad/s; on a frictionless arm without a hand,
    pulled far from its posture, the spring is scaled down (the tank limits it) and the level never falls below
    zero, while the spring did work."""
    controller = natmotion.RobotTorqueController(lwr)
    q = np.array([0.1, 0.5, 0.0, -1.2, 0.2, 0.7, 0.0])
    controller.torque(q, np.zeros(7), q + 0.5)
    tank = controller.tank
    assert set(tank) >= {"initial_level", "level", "min_level", "capacity", "supplied", "spilled", "scale"}
    z = np.linalg.svd(lwr.jacobian(q))[2][-1]
    assert tank["capacity"] == pytest.approx(0.5 * (z @ lwr.mass_matrix(q) @ z) * natmotion.EnergyTank().speed ** 2)
    assert tank["level"] == tank["initial_level"] == tank["capacity"]
    none = dict(hand_stiffness=0.0, hand_damping=0.0, hand_tilt_stiffness=0.0, hand_tilt_damping=0.0)
    p = lwr.forward_kinematics(q)[:3, 3]
    hand = (np.repeat(p[None, :], 2000, axis=0), np.zeros((2000, 3)), [0.0, 0.0, 1.0])
    runs = {}
    for law in natmotion.TORQUE_LAWS:  # a target 1 rad along the self-motion
        sim = natmotion.HandsOnSimulation(lwr, fixed_target=q + z, stop_at_speed_limit=False, torque_law=law, **none)
        sim.reset(q)
        runs[law] = sim.run(*hand)
    tank = runs["passive"].tank
    assert tank["scaled_periods"] > 0 and tank["min_level"] >= 0.0
    assert tank["supplied"] > 10 * tank["initial_level"]  # refilled by the damping and paid out again
    assert runs["passive"].max_joint_speed < float(np.min(lwr.velocity_limits))
    assert not runs["paper"].max_joint_speed < float(np.max(lwr.velocity_limits))  # runs away (or NaN)
    with pytest.raises(ValueError, match="EnergyTank.speed"):
        natmotion.EnergyTank(speed=0.0)
    with pytest.raises(ValueError, match="torque_law"):
        natmotion.RobotTorqueController(lwr, torque_law="active")


def test_torque_from_step_is_the_step_then_the_law(lwr):
    q0 = np.array([0.1, 0.5, 0.0, -1.2, 0.2, 0.7, 0.0])
    step, reference = (natmotion.make_step(lwr, "active", q0) for _ in range(2))
    controller = natmotion.RobotTorqueController(lwr)
    qd = np.full(7, 0.05)
    torque, status = controller.torque_from_step(step, q0, qd)
    assert status == natmotion.StepStatus.ok
    reference.step(*natmotion.pose_to_step_input(lwr.forward_kinematics(q0)), q0)
    assert np.allclose(step.q_desired, reference.q_desired, atol=1e-12)
    controller.reset_tank()  # the same period again, from the same tank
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
