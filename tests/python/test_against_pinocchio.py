"""Independent check of the core's kinematics and dynamics against Pinocchio.

On 20 random configurations of (a) our KUKA LWR 4+ URDF and (b) the Franka Panda URDF of
example-robot-data: the tool pose, J(q) (Pinocchio's frame Jacobian, LOCAL_WORLD_ALIGNED, at the
tip frame), A(q) (crba), g(q) (computeGeneralizedGravity) and b(q, qd) = rnea(q, qd, 0) - g(q).
Pinocchio builds the model from the URDF itself; the joints off our chain (the Panda's two
finger joints, one a mimic joint) are locked at 0 with buildReducedModel, so Pinocchio merges
their inertias into the hand independently of natmotion's lumping. Joints are matched by name.
"""

import importlib.metadata
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import natmotion
from helpers import assert_close, random_configurations

RTOL = 1e-9
CONFIGURATIONS = 20


def panda_urdf():
    """robots/panda_description/urdf/panda.urdf of the example-robot-data distribution."""
    try:  # older releases ship a Python module
        import example_robot_data

        path = Path(example_robot_data.getModelPath("panda_description/urdf/panda.urdf")) / \
            "panda_description/urdf/panda.urdf"
        if path.is_file():
            return path
    except Exception:  # no such module in example-robot-data >= 5: use its file list
        pass
    suffix = "robots/panda_description/urdf/panda.urdf"
    for f in importlib.metadata.files("example-robot-data") or []:
        if str(f).replace("\\", "/").endswith(suffix):
            return Path(f.locate())
    raise AssertionError("example-robot-data does not ship " + suffix)


def lwr_urdf():
    source_tree = Path(__file__).resolve().parents[2] / "models" / "kuka_lwr4plus.urdf"
    return source_tree if source_tree.is_file() else natmotion.models.lwr4plus_urdf_path()


class Reference:
    """Pinocchio's model of the same URDF, reduced to our chain's joints, in our joint order."""

    def __init__(self, urdf, robot, tool=None):
        full = pin.buildModelFromUrdf(str(urdf))
        self.names = list(full.names)[1:]
        for name in robot.joint_names:
            assert full.existJointName(name), name
        self.locked = [n for n in self.names if n not in robot.joint_names]
        locked_ids = [full.getJointId(n) for n in self.locked]
        self.model = pin.buildReducedModel(full, locked_ids, pin.neutral(full)) if locked_ids else full
        assert self.model.nq == self.model.nv == robot.dof
        self.index = []
        for name in robot.joint_names:
            joint = self.model.joints[self.model.getJointId(name)]
            assert joint.nq == 1 and joint.nv == 1, name
            self.index.append(joint.idx_q)
        assert sorted(self.index) == list(range(robot.dof))
        self.frame = self.model.getFrameId(robot.tip_link)
        assert self.frame < len(self.model.frames), robot.tip_link
        if tool is not None:
            tip = self.model.frames[self.frame]
            placement = tip.placement * pin.SE3(tool[:3, :3], tool[:3, 3])
            self.frame = self.model.addFrame(pin.Frame("natmotion_tool", tip.parentJoint, self.frame, placement,
                                                       pin.FrameType.OP_FRAME))
        self.data = self.model.createData()

    def vector(self, ours):
        out = np.zeros(self.model.nq)
        out[self.index] = ours
        return out

    def evaluate(self, q, qd):
        qp, vp = self.vector(q), self.vector(qd)
        m, d, ix = self.model, self.data, self.index
        pin.forwardKinematics(m, d, qp)
        pin.updateFramePlacements(m, d)
        pose = d.oMf[self.frame].homogeneous.copy()
        jacobian = pin.computeFrameJacobian(m, d, qp, self.frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, ix]
        a = pin.crba(m, d, qp).copy()
        a = np.triu(a) + np.triu(a, 1).T  # crba fills the upper triangle
        a = a[np.ix_(ix, ix)]
        g = pin.computeGeneralizedGravity(m, d, qp).copy()
        b = pin.rnea(m, d, qp, vp, np.zeros(m.nv)).copy() - g
        return {"pose": pose, "jacobian": jacobian, "mass_matrix": a, "gravity": g[ix], "coriolis": b[ix]}


def compare(robot, reference, seed):
    rng = np.random.default_rng(seed)
    for i, q in enumerate(random_configurations(robot, CONFIGURATIONS, seed=seed, margin=0.0)):
        qd = rng.uniform(-1.0, 1.0, robot.dof) * np.minimum(robot.velocity_limits, 3.0)
        expected = reference.evaluate(q, qd)
        assert_close(robot.forward_kinematics(q), expected["pose"], rtol=RTOL, what=f"pose #{i}")
        assert_close(robot.jacobian(q), expected["jacobian"], rtol=RTOL, what=f"J #{i}")
        assert_close(robot.mass_matrix(q), expected["mass_matrix"], rtol=RTOL, what=f"A #{i}")
        assert_close(robot.gravity_torque(q), expected["gravity"], rtol=RTOL, what=f"g #{i}")
        assert_close(robot.coriolis(q, qd), expected["coriolis"], rtol=RTOL, what=f"b #{i}")


def test_pinocchio_gravity_is_ours():
    assert_close(pin.Model().gravity.linear, [0.0, 0.0, -9.81], rtol=0)


def test_lwr4plus_against_pinocchio():
    robot = natmotion.Robot.from_urdf(lwr_urdf())
    reference = Reference(lwr_urdf(), robot)
    assert reference.locked == []
    compare(robot, reference, seed=101)
    assert robot.moving_mass == pytest.approx(sum(i.mass for i in reference.model.inertias[1:]), rel=1e-12)


@pytest.mark.parametrize("tip", ["panda_hand_tcp", "panda_link8"])
def test_panda_against_pinocchio(tip):
    urdf = panda_urdf()
    robot = natmotion.Robot.from_urdf(urdf, tip=tip)
    assert robot.dof == 7
    assert robot.joint_names == [f"panda_joint{i}" for i in range(1, 8)]
    off_chain = {"panda_hand_tcp": {"panda_leftfinger", "panda_rightfinger"},
                 "panda_link8": {"panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"}}
    assert set(robot.lumped_links) == off_chain[tip]
    reference = Reference(urdf, robot)
    assert sorted(reference.locked) == ["panda_finger_joint1", "panda_finger_joint2"]
    compare(robot, reference, seed=202)
    # Lumping: the hand and both fingers are carried by joint 7, as in Pinocchio's reduced model.
    assert robot.moving_mass == pytest.approx(sum(i.mass for i in reference.model.inertias[1:]), rel=1e-12)


def test_panda_needs_an_explicit_tip():
    with pytest.raises(natmotion.ModelError, match="ambiguous"):
        natmotion.Robot.from_urdf(panda_urdf())


def test_tool_transform_against_pinocchio():
    angle = 0.4
    tool = np.eye(4)
    tool[:3, :3] = [[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]]
    tool[:3, 3] = [0.01, 0.02, 0.12]
    robot = natmotion.Robot.from_urdf(lwr_urdf(), tool=tool)
    compare(robot, Reference(lwr_urdf(), robot, tool=tool), seed=303)


def test_locked_finger_position_against_pinocchio():
    """Fingers opened to 3 cm: natmotion's lumping at a non-zero locked position vs Pinocchio's."""
    urdf = panda_urdf()
    robot = natmotion.Robot.from_urdf(urdf, tip="panda_link8",
                                      locked={"panda_finger_joint1": 0.03, "panda_finger_joint2": 0.03})
    full = pin.buildModelFromUrdf(str(urdf))
    q_ref = pin.neutral(full)
    for name in ("panda_finger_joint1", "panda_finger_joint2"):
        q_ref[full.joints[full.getJointId(name)].idx_q] = 0.03
    reference = Reference.__new__(Reference)
    reference.model = pin.buildReducedModel(
        full, [full.getJointId("panda_finger_joint1"), full.getJointId("panda_finger_joint2")], q_ref)
    reference.index = [reference.model.joints[reference.model.getJointId(n)].idx_q for n in robot.joint_names]
    reference.frame = reference.model.getFrameId("panda_link8")
    reference.data = reference.model.createData()
    compare(robot, reference, seed=404)
