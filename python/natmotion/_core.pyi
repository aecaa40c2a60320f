"""
natmotion._core: the C++ core of natmotion (null-space mass and friction optimization after
Petersen, Bowyer, Rodriguez y Baena, IEEE T-RO 2015), bound with pybind11.

Units are SI throughout: lengths in m, angles in rad, masses in kg, inertias in kg m^2, joint
speeds in rad/s, torques in Nm, forces in N. Array arguments accept any array-like of real
numbers (lists, integer arrays, any memory order); results are fresh C-ordered float64 arrays.
Wrong sizes and non-finite entries raise ValueError naming the argument.
"""
from __future__ import annotations
import collections.abc
import numpy
import os
import numpy.typing
import typing
__all__: list[str] = ['ActiveStepOptions', 'ActiveStrategy', 'AtanFriction', 'CoulombViscousFriction', 'DEFAULT_TORQUE_LAW', 'DampedStrategy', 'DescentCalibration', 'DescentTiming', 'ElbowUpStrategy', 'EnergyTank', 'FixedPostureStrategy', 'FrictionModel', 'GradientTiming', 'HandImpedance', 'HandsOnRecord', 'HandsOnSimulation', 'JointLimitHandling', 'Measure', 'MeasureTerm', 'ModelError', 'NullSpaceController', 'NullSpaceImpedance', 'OperationalSpace', 'PoseConstraint', 'PoseProjectionOptions', 'PoseProjectionResult', 'PoseProjectionStatus', 'PostureOptimizationMethod', 'PostureOptimizationOptions', 'PostureOptimizationResult', 'PostureOptimizationStatus', 'PostureTask', 'RealtimeStep', 'RedundancyStrategy', 'Robot', 'RobotTorqueController', 'SelfMotionLimits', 'SentisGains', 'Simulation', 'StepOptions', 'StepStatus', 'TORQUE_LAWS', 'Task', 'ToolTask', 'calibrate_descent', 'calibrate_elbow_descent', 'optimize_posture', 'pose_error', 'project_to_pose']
class ModelError(ValueError):
    """
    A problem with a robot description or with the options used to load it (malformed URDF, unknown or ambiguous links, ...). A subclass of ValueError.
    """
class Robot:
    """
    A serial chain loaded from a URDF (base link to tip link, with an optional tool transform), with
    its own preallocated workspace. Create one with Robot.from_urdf or Robot.from_urdf_string (or
    natmotion.models.lwr4plus()).
    
    Every method takes the joint configuration q (dof entries, in [rad], or [m] for prismatic joints).
    Threads may share a Robot: each evaluation on it (its methods, those of every Measure made for it)
    uses a workspace of its own, one per evaluation running at once. operational_space(), the
    derivatives, Measure.value_and_gradient() / gradient() and optimize_posture() release the GIL while
    they compute, so such calls from several threads run in parallel.
    """
    FELT_ARMATURE_SCALE: typing.ClassVar[float] = 0.0
    @staticmethod
    def from_urdf(path: str | os.PathLike[str], base: str | None = None, tip: str | None = None, tool: numpy.typing.ArrayLike | None = None, gravity: numpy.typing.ArrayLike | None = None, locked: collections.abc.Mapping[str, typing.SupportsFloat | typing.SupportsIndex] | None = None, strict: bool = True, armature: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] | None = None, armature_scale: typing.SupportsFloat | typing.SupportsIndex | None = None) -> Robot:
        """
        Load a robot from a URDF file.
        
        path: the URDF file (str or os.PathLike).
        
        base: base link of the chain; None: the URDF's root link.
        tip: tip link of the chain; None: the single leaf below the base (ModelError when the tree
            below the base has several leaves).
        tool: 4x4 homogeneous transform of the tool centre point in the tip link frame (position in m);
            None: identity. Must be finite with a proper orthonormal rotation block.
        gravity: gravity acceleration in the base frame, 3 entries in m/s^2; None: [0, 0, -9.81].
        locked: positions (rad or m) by joint name of movable joints off the chain (fingers, ...), which
            are then lumped at that position, or of chain joints, which are then removed from the chain.
            Off-chain joints not named are locked at 0. A mimic joint on the chain whose leader is a chain
            joint moves with it (q_f = multiplier q_leader + offset, coupled: not one of the coordinates q);
            every other mimic joint is locked at multiplier * (its leader's locked position) + offset.
        strict: False skips the inertia checks some real files fail: the triangle inequality of the
            principal moments, positive semi-definiteness, no inertia without mass. Every other check stays.
        armature: the reflected drive inertia B of each coordinate (dof values, joint_names order) in
            [kg m^2]; None: the URDF's transmissions (rotor inertia x gear ratio^2, 0 without one).
        armature_scale: the fraction s of B the dynamics include, A(q) + s diag(B), in [0, 1]; None:
            Robot.FELT_ARMATURE_SCALE, what the hand feels through the LWR's torque loop (docs/robot-model.md
            6). 1: the physical arm, as a plant (MuJoCo, Pinocchio) integrates it.
        
        Off-chain bodies are lumped into the chain link that carries them.
        Raises ModelError (a ValueError) for unknown or ambiguous links, a malformed URDF or bad
        options, ValueError for malformed tool/gravity arrays, FileNotFoundError when the file does not exist.
        """
    @staticmethod
    def from_urdf_string(xml: str, base: str | None = None, tip: str | None = None, tool: numpy.typing.ArrayLike | None = None, gravity: numpy.typing.ArrayLike | None = None, locked: collections.abc.Mapping[str, typing.SupportsFloat | typing.SupportsIndex] | None = None, strict: bool = True, armature: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] | None = None, armature_scale: typing.SupportsFloat | typing.SupportsIndex | None = None) -> Robot:
        """
        Load a robot from URDF text.
        
        xml: the URDF document.
        
        base: base link of the chain; None: the URDF's root link.
        tip: tip link of the chain; None: the single leaf below the base (ModelError when the tree
            below the base has several leaves).
        tool: 4x4 homogeneous transform of the tool centre point in the tip link frame (position in m);
            None: identity. Must be finite with a proper orthonormal rotation block.
        gravity: gravity acceleration in the base frame, 3 entries in m/s^2; None: [0, 0, -9.81].
        locked: positions (rad or m) by joint name of movable joints off the chain (fingers, ...), which
            are then lumped at that position, or of chain joints, which are then removed from the chain.
            Off-chain joints not named are locked at 0. A mimic joint on the chain whose leader is a chain
            joint moves with it (q_f = multiplier q_leader + offset, coupled: not one of the coordinates q);
            every other mimic joint is locked at multiplier * (its leader's locked position) + offset.
        strict: False skips the inertia checks some real files fail: the triangle inequality of the
            principal moments, positive semi-definiteness, no inertia without mass. Every other check stays.
        armature: the reflected drive inertia B of each coordinate (dof values, joint_names order) in
            [kg m^2]; None: the URDF's transmissions (rotor inertia x gear ratio^2, 0 without one).
        armature_scale: the fraction s of B the dynamics include, A(q) + s diag(B), in [0, 1]; None:
            Robot.FELT_ARMATURE_SCALE, what the hand feels through the LWR's torque loop (docs/robot-model.md
            6). 1: the physical arm, as a plant (MuJoCo, Pinocchio) integrates it.
        
        Off-chain bodies are lumped into the chain link that carries them.
        Raises ModelError (a ValueError) for unknown or ambiguous links, a malformed URDF or bad
        options, ValueError for malformed tool/gravity arrays.
        """
    def __repr__(self) -> str:
        ...
    def body_positions(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Base origin, the origin of each moving body's frame and the tool point at q, (len(chain_joint_names) + 2, 3) in [m] (for stick drawings).
        """
    def check_configuration(self, q: numpy.typing.ArrayLike, name: str = 'q') -> numpy.typing.NDArray[numpy.float64]:
        """
        q as a float array (dof,) in [rad] or [m], finite and within the joint limits; ValueError naming name[i], the value and the limits otherwise.
        """
    def coriolis(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Coriolis and centrifugal torques b(q, qd) = C(q, qd) qd (n,), in [Nm]; qd in [rad/s].
        """
    def forward_dynamics(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike, tau: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint accelerations qdd = A(q)^-1 (tau - b(q, qd) - g(q)) of the frictionless arm (n,), in [rad/s^2], by the articulated-body algorithm (A with the drives' armature_scale x armature); tau in [Nm].
        """
    def forward_kinematics(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tool frame in the base frame at q: 4x4 homogeneous transform (position in [m]).
        """
    def gravity_torque(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Gravity torques g(q) (n,), in [Nm]: the torques that hold the arm still against gravity.
        """
    def jacobian(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Geometric Jacobian J = [Jv; Jw] of the tool point at q (6, n), linear rows first, in the base frame: [v; w] = J qd with v in [m/s], w in [rad/s].
        """
    def jacobian_derivatives(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Analytic partial derivatives of the tool Jacobian: array (n, 6, n) with [k] = dJ/dq_k. Releases the GIL while it computes.
        """
    def mass_matrix(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint-space mass matrix A(q) (n, n), in [kg m^2] for revolute joints.
        """
    def mass_matrix_derivatives(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Analytic partial derivatives of A(q): array (n, n, n) with [k] = dA/dq_k, in [kg m^2/rad]. Releases the GIL while it computes.
        """
    def operational_space(self, q: numpy.typing.ArrayLike) -> OperationalSpace:
        """
        Every operational-space quantity of the tool point at q (docs/method.md eqs. 2-5), as an OperationalSpace. Releases the GIL while it computes (threads may share the Robot).
        """
    @property
    def armature(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Reflected drive inertia B per coordinate (n,), in [kg m^2]: rotor inertia x gear ratio^2 of the URDF's transmissions, or the armature given at load; a coupled mimic joint adds multiplier^2 * its own. The physical value: the dynamics include armature_scale * armature.
        """
    @property
    def armature_scale(self) -> float:
        """
        The fraction of armature the dynamics include: A(q) + armature_scale diag(armature) (1: the physical arm; FELT_ARMATURE_SCALE: the arm as the hand feels it).
        """
    @property
    def base_link(self) -> str:
        """
        Base link of the chain (the frame of every Cartesian quantity).
        """
    @property
    def block_singular_threshold(self) -> float:
        """
        Eigenvalue of Lambda_v^-1 [1/kg] and of Lambda_w^-1 [1/(kg m^2)] below which Lambda_v and Lambda_w are damped (default 1e-3: an effective mass of 1000 kg, an inertia of 1000 kg m^2). Applies to everything evaluated on this Robot.
        """
    @block_singular_threshold.setter
    def block_singular_threshold(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def chain_coordinates(self) -> list[int]:
        """
        For each chain joint (chain_joint_names), the index in q of the coordinate it moves with: q_chain = multiplier * q[index] + offset.
        """
    @property
    def chain_joint_names(self) -> list[str]:
        """
        Names of every movable chain joint, base to tip: the coordinates and the mimic joints coupled to them (docs/robot-model.md 5.3).
        """
    @property
    def dof(self) -> int:
        """
        Number of coordinates (n): the movable chain joints that follow no other joint.
        """
    @property
    def effort_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Effort limits (n,), in [Nm]; +inf where the URDF gives none.
        """
    @property
    def full_singular_threshold(self) -> float:
        """
        Eigenvalue of the full 6x6 Lambda^-1 (SI units, mixed) below which Lambda, J_bar and N are damped (default 1e-6). Applies to everything evaluated on this Robot.
        """
    @full_singular_threshold.setter
    def full_singular_threshold(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Gravity acceleration in the base frame (3,), in [m/s^2].
        """
    @property
    def joint_names(self) -> list[str]:
        """
        Names of the coordinates' joints, base to tip (the order of q).
        """
    @property
    def load_warnings(self) -> list[str]:
        """
        What the load read by a rule the file may not mean, one line each (a velocity or effort limit of 0 read as none); the command line prints them.
        """
    @property
    def lower_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Lower position limits (n,), in [rad] ([m] for prismatic); -inf for continuous joints. Coupled mimic joints' limits are translated to their leader and intersected.
        """
    @property
    def lumped_links(self) -> list[str]:
        """
        Names of the off-chain links lumped into a chain link.
        """
    @property
    def moving_mass(self) -> float:
        """
        Total mass moved by the joints (lumped bodies included), in [kg].
        """
    @property
    def name(self) -> str:
        """
        The URDF robot name.
        """
    @property
    def tip_link(self) -> str:
        """
        Tip link of the chain (the tool transform follows it).
        """
    @property
    def tool(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tool transform after the tip link, 4x4 homogeneous (position in [m]).
        """
    @property
    def uncoupled_followers(self) -> list[str]:
        """
        Mimic joints off the chain whose leader is a coordinate: locked at their offset (the leader at 0), they do not move with it (a branch the chain cannot carry).
        """
    @property
    def upper_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Upper position limits (n,), in [rad] ([m] for prismatic); +inf for continuous joints.
        """
    @property
    def urdf_damping(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        URDF <dynamics damping> per coordinate (viscous), in [Nm s/rad]; 0 where absent. A coupled mimic joint adds multiplier^2 * its damping.
        """
    @property
    def urdf_friction(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        URDF <dynamics friction> per coordinate (Coulomb), in [Nm]; 0 where absent. A coupled mimic joint adds |multiplier| * its friction.
        """
    @property
    def velocity_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Velocity limits (n,), in [rad/s]; +inf where the URDF gives none. A coupled mimic joint's limit / |multiplier| where smaller.
        """
class OperationalSpace:
    """
    Operational-space quantities of the tool point at one configuration q (docs/method.md eqs. 2-5), as
    returned by Robot.operational_space(q). Each attribute returns a fresh copy.
    
    Lambda^-1 = J A^-1 J^T is always exact. Lambda = (Lambda^-1)^-1 is computed eigenvalue by
    eigenvalue and damped below a threshold (Robot.block_singular_threshold, default 1e-3 in SI units,
    for Lambda_v and Lambda_w; Robot.full_singular_threshold, default 1e-6, for the full 6x6 Lambda),
    so Lambda, the dynamically consistent inverses and the null-space projector stay finite at
    singularities; there J J_bar = I and J N = 0 hold only on the non-singular directions (see the
    damped flags).
    """
    def __repr__(self) -> str:
        ...
    def as_dict(self) -> dict:
        """
        All arrays as a dict keyed by attribute name.
        """
    @property
    def damped(self) -> bool:
        """
        True when the full Lambda is damped (the configuration is at or near a singularity).
        """
    @property
    def damped_v(self) -> bool:
        """
        True when Lambda_v is damped (an eigenvalue of lambda_v_inv is below the singular threshold).
        """
    @property
    def damped_w(self) -> bool:
        """
        True when Lambda_w is damped.
        """
    @property
    def j_bar(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Dynamically consistent inverse of the full task J_bar = A^-1 J^T Lambda (n, 6).
        """
    @property
    def jacobian(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        J = [Jv; Jw] of the tool point in the base frame (6, n); Jv in [m/rad], Jw in [1].
        """
    @property
    def jv_bar(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Dynamically consistent inverse Jv_bar = A^-1 Jv^T Lambda_v (n, 3), in [rad/m].
        """
    @property
    def jw_bar(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Dynamically consistent inverse Jw_bar = A^-1 Jw^T Lambda_w (n, 3).
        """
    @property
    def lambda_(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Full 6x6 operational-space inertia Lambda (singularity-damped inverse of lambda_inv).
        """
    @property
    def lambda_inv(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Full Lambda^-1 = J A^-1 J^T (6, 6), linear block first.
        """
    @property
    def lambda_v(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tool mass matrix Lambda_v (3, 3), in [kg] (singularity-damped inverse of lambda_v_inv).
        """
    @property
    def lambda_v_inv(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Lambda_v^-1 = Jv A^-1 Jv^T (3, 3), in [1/kg].
        """
    @property
    def lambda_w(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tool rotational inertia Lambda_w (3, 3), in [kg m^2] (singularity-damped).
        """
    @property
    def lambda_w_inv(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Lambda_w^-1 = Jw A^-1 Jw^T (3, 3), in [1/(kg m^2)].
        """
    @property
    def mass_matrix(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint-space mass matrix A(q) (n, n), in [kg m^2].
        """
    @property
    def nullspace(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Dynamically consistent null-space projector N = I - J_bar J (n, n).
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Configuration q, in [rad] (n,).
        """
    @property
    def tool_pose(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tool frame in the base frame, 4x4 homogeneous transform (position in [m]).
        """
class PoseConstraint:
    """
    Which part of the target pose project_to_pose reaches.
    
    Members:
    
      full_pose : tool position and orientation (6 rows)
    
      tool_axis : tool position and the direction of the tool z axis; the rotation about it is free (5 rows)
    """
    __members__: typing.ClassVar[dict[str, PoseConstraint]]
    full_pose: typing.ClassVar[PoseConstraint]
    tool_axis: typing.ClassVar[PoseConstraint]
    @typing.overload
    def __eq__(self, other: PoseConstraint) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PoseConstraint) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class JointLimitHandling:
    """
    What project_to_pose does with the joint limits.
    
    Members:
    
      ignore : the limits play no part
    
      clamp : q is clamped into the limits after every Newton step
    
      reject : a result beyond a limit by more than limit_tolerance has status outside_joint_limits
    """
    __members__: typing.ClassVar[dict[str, JointLimitHandling]]
    clamp: typing.ClassVar[JointLimitHandling]
    ignore: typing.ClassVar[JointLimitHandling]
    reject: typing.ClassVar[JointLimitHandling]
    @typing.overload
    def __eq__(self, other: JointLimitHandling) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: JointLimitHandling) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PoseProjectionStatus:
    """
    How project_to_pose ended.
    
    Members:
    
      converged : on the target (within tolerance, or acceptance after max_iterations)
    
      not_converged : max_iterations done, still off the target
    
      singular : J J^T could not be factored or a step was not finite
    
      outside_joint_limits : on the target but beyond a joint limit (JointLimitHandling.reject)
    """
    __members__: typing.ClassVar[dict[str, PoseProjectionStatus]]
    converged: typing.ClassVar[PoseProjectionStatus]
    not_converged: typing.ClassVar[PoseProjectionStatus]
    outside_joint_limits: typing.ClassVar[PoseProjectionStatus]
    singular: typing.ClassVar[PoseProjectionStatus]
    @typing.overload
    def __eq__(self, other: PoseProjectionStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PoseProjectionStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PoseProjectionOptions:
    """
    Options of project_to_pose(), given as keywords; project_to_pose() validates them (ValueError
    naming the field, its value and the bound), and so does validate().
    
    constraint: PoseConstraint (default full_pose).
    joint_limits: JointLimitHandling (default ignore).
    limit_tolerance: with reject, how far beyond a limit still counts as within, in [rad] (default 0).
    damping: added to the diagonal of J J^T (Levenberg-Marquardt), >= 0 (default 0: exact Newton).
    tolerance: stop once |e| ([m] and [rad] stacked) is below this, > 0 (default 1e-12).
    acceptance: after max_iterations, |e| below this still counts as converged, >= tolerance (default 1e-9).
    max_iterations: Newton steps at most, >= 1 (default 30).
    """
    def __init__(self, **kwargs) -> None:
        """
        PoseProjectionOptions(**fields): see the class documentation for the fields and defaults.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        ValueError naming the field, its value and the bound when an option is out of range.
        """
    @property
    def acceptance(self) -> float:
        """
        After max_iterations, |e| below this still counts as converged (>= tolerance).
        """
    @acceptance.setter
    def acceptance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def constraint(self) -> PoseConstraint:
        """
        PoseConstraint.
        """
    @constraint.setter
    def constraint(self, arg0: PoseConstraint) -> None:
        ...
    @property
    def damping(self) -> float:
        """
        Added to the diagonal of J J^T (>= 0; 0: the exact minimum-norm Newton step).
        """
    @damping.setter
    def damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def joint_limits(self) -> JointLimitHandling:
        """
        JointLimitHandling.
        """
    @joint_limits.setter
    def joint_limits(self, arg0: JointLimitHandling) -> None:
        ...
    @property
    def limit_tolerance(self) -> float:
        """
        With reject: how far beyond a limit still counts as within, in [rad] (>= 0).
        """
    @limit_tolerance.setter
    def limit_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Newton steps at most (>= 1).
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        Stop once |e| ([m] and [rad] stacked) is below this (> 0).
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PoseProjectionResult:
    """
    Result of project_to_pose().
    """
    def __repr__(self) -> str:
        ...
    @property
    def converged(self) -> bool:
        """
        status == converged.
        """
    @property
    def iterations(self) -> int:
        """
        Newton steps taken.
        """
    @property
    def position_error(self) -> float:
        """
        |p_target - p(q)|, in [m].
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The projected configuration (n,), in [rad] (the last iterate when not converged).
        """
    @property
    def rotation_error(self) -> float:
        """
        Rotation angle left, in [rad] (tool_axis: the angle between the tool z axes).
        """
    @property
    def status(self) -> PoseProjectionStatus:
        """
        PoseProjectionStatus.
        """
class FrictionModel:
    """
    Joint friction law tau_f(qd), per joint (base class; use AtanFriction or CoulombViscousFriction).
    A friction model is a parameter of the friction measures, never a constant.
    """
    def __repr__(self) -> str:
        ...
    def describe(self) -> str:
        """
        One-line description with the parameters and units.
        """
    def slope(self, qd: numpy.typing.ArrayLike, joint: typing.SupportsInt | typing.SupportsIndex | None = None) -> float | numpy.typing.NDArray[numpy.float64]:
        """
        d torque / d qd in [Nm s/rad] at joint speeds qd in [rad/s]; shapes as for torque().
        """
    def torque(self, qd: numpy.typing.ArrayLike, joint: typing.SupportsInt | typing.SupportsIndex | None = None) -> float | numpy.typing.NDArray[numpy.float64]:
        """
        Friction torque in [Nm] at joint speeds qd in [rad/s] (same sign as qd).
        
        joint None: qd has dof entries along its last axis (shape (..., dof)), entry j uses joint j's law.
        joint j: qd has any shape and every entry uses joint j's law (a float for a scalar qd).
        """
    @property
    def dof(self) -> int:
        """
        Number of joints the model has parameters for.
        """
class AtanFriction(FrictionModel):
    """
    Smoothed Coulomb friction, docs/method.md eq. (23): tau = tau_max (2/pi) atan(beta qd), per joint.
    
    Defaults: tau_max = 1.5 Nm, the nominal sliding torque of the LWR 4+ joint impedance (Petersen
    et al. 2015), and beta = 100 s/rad, a choice (the paper gives none) made from physics: the law is
    then within 7 % of Coulomb friction at 0.1 rad/s, the joint speed a 5 cm/s tool speed gives on a
    0.5 m lever, and within 1 % above 0.64 rad/s. Small beta (<= 0.01 s/rad) gives a near-viscous
    law with slope tau_max (2/pi) beta.
    
    AtanFriction(dof, tau_max=1.5, beta=100.0): dof joints; tau_max [Nm] and beta [s/rad] are scalars
        or arrays of dof entries.
    AtanFriction(tau_max, beta=100.0): per-joint arrays; dof is their length.
    tau_max must be finite and >= 0, beta finite and > 0.
    """
    DEFAULT_BETA: typing.ClassVar[float] = 100.0
    DEFAULT_TAU_MAX: typing.ClassVar[float] = 1.5
    @typing.overload
    def __init__(self, dof: typing.SupportsInt | typing.SupportsIndex, tau_max: numpy.typing.ArrayLike = 1.5, beta: numpy.typing.ArrayLike = 100.0) -> None:
        """
        dof joints; tau_max [Nm] and beta [s/rad]: scalars or arrays of dof entries.
        """
    @typing.overload
    def __init__(self, tau_max: numpy.typing.ArrayLike, beta: numpy.typing.ArrayLike = 100.0) -> None:
        """
        Per-joint tau_max [Nm] (array); beta [s/rad]: scalar or array of the same length.
        """
    @property
    def beta(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Slope parameter per joint, in [s/rad].
        """
    @property
    def tau_max(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Sliding torque per joint, in [Nm].
        """
class CoulombViscousFriction(FrictionModel):
    """
    Coulomb plus viscous friction: tau = coulomb * s(qd) + viscous * qd, per joint, with
    s = tanh(qd / smoothing).
    
    coulomb: Coulomb torque per joint, in [Nm] (finite, >= 0).
    viscous: viscous coefficient per joint, in [Nm s/rad] (finite, >= 0).
        Either may be a scalar broadcast to the other's length, or to dof when dof is given.
    smoothing: smoothing speed in [rad/s] (finite, >= 0); 0 gives the sign function, whose slope
        is taken as 0.
    """
    @staticmethod
    def from_robot(robot: Robot, smoothing: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> CoulombViscousFriction:
        """
        The friction the robot's URDF states: coulomb = robot.urdf_friction, viscous = robot.urdf_damping.
        """
    def __init__(self, coulomb: numpy.typing.ArrayLike, viscous: numpy.typing.ArrayLike, smoothing: typing.SupportsFloat | typing.SupportsIndex = 0.001, *, dof: typing.SupportsInt | typing.SupportsIndex | None = None) -> None:
        """
        Per-joint coulomb [Nm] and viscous [Nm s/rad] (arrays, or scalars with dof), smoothing [rad/s].
        """
    @property
    def coulomb(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Coulomb torque per joint, in [Nm].
        """
    @property
    def smoothing(self) -> float:
        """
        Smoothing speed of the Coulomb part, in [rad/s] (0: sign function).
        """
    @property
    def viscous(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Viscous coefficient per joint, in [Nm s/rad].
        """
class MeasureTerm:
    """
    One term of a posture measure (docs/method.md eqs. 8-18); create it with a static factory. A Measure
    sums weight * value / scale over its terms; every measure is to be minimised. Term values (SI):
    
      mass: -det(Lambda_v^-1) (8), [kg^-3]
      inertia: -det(Lambda_w^-1) (8), [(kg m^2)^-3]
      directional_mass: (u^T Lambda_v^-1 u)^e: e = +1 the inverse mass 1/m_u, e = -1 the effective mass m_u along u (10)-(12), [1/kg or kg]
      directional_inertia: (u^T Lambda_w^-1 u)^e: e = +1 the inverse inertia 1/I_u, e = -1 the inertia I_u about u (10)-(12), [1/(kg m^2) or kg m^2]
      friction_force: friction force felt at the tool, sum over the base axes e_i of ||Jv_bar^T tau_f(Jv_bar s e_i)||^2 (15), [N^2]
      friction_torque: friction torque felt at the tool, sum over the base axes e_i of ||Jw_bar^T tau_f(Jw_bar s e_i)||^2 (16), [(Nm)^2]
      directional_friction_force: ||Jv_bar^T tau_f(Jv_bar s u)||^2 (13)-(14), [N^2]
      directional_friction_torque: ||Jw_bar^T tau_f(Jw_bar s u)||^2 (13)-(14), [(Nm)^2]
      joint_limits: joint-limit barrier, sum_i ((m_i - d_i)/m_i)^3 over the joints whose distance d_i to a limit is below m_i = margin * (upper_i - lower_i), zero elsewhere (twice continuously differentiable; joints without finite limits skipped), [1]
    
    (9) is mass + inertia with weights; (11) is directional_mass(u, exponent=1, weight=-1); (17) is
    friction_force + friction_torque; (18) any weighted sum (see Measure.normalize_at). Directions u are
    unit 3-vectors in the base frame. MeasureTerm.KINDS describes every kind: its parameters and their bounds.
    """
    DEFAULT_ANGULAR_SPEED: typing.ClassVar[float] = 0.05
    DEFAULT_LINEAR_SPEED: typing.ClassVar[float] = 0.05
    KINDS: typing.ClassVar[tuple] = ({'name': 'mass', 'value': '-det(Lambda_v^-1)', 'equation': '(8)', 'value_unit': 'kg^-3', 'block': 'linear', 'uses_friction': False, 'parameters': {}}, {'name': 'inertia', 'value': '-det(Lambda_w^-1)', 'equation': '(8)', 'value_unit': '(kg m^2)^-3', 'block': 'angular', 'uses_friction': False, 'parameters': {}}, {'name': 'directional_mass', 'value': '(u^T Lambda_v^-1 u)^e: e = +1 the inverse mass 1/m_u, e = -1 the effective mass m_u along u', 'equation': '(10)-(12)', 'value_unit': '1/kg or kg', 'block': 'linear', 'uses_friction': False, 'parameters': {'u': {'tolerance': 1e-09, 'unit': '1'}, 'exponent': {'default': 1, 'values': (1, -1)}}}, {'name': 'directional_inertia', 'value': '(u^T Lambda_w^-1 u)^e: e = +1 the inverse inertia 1/I_u, e = -1 the inertia I_u about u', 'equation': '(10)-(12)', 'value_unit': '1/(kg m^2) or kg m^2', 'block': 'angular', 'uses_friction': False, 'parameters': {'u': {'tolerance': 1e-09, 'unit': '1'}, 'exponent': {'default': 1, 'values': (1, -1)}}}, {'name': 'friction_force', 'value': 'friction force felt at the tool, sum over the base axes e_i of ||Jv_bar^T tau_f(Jv_bar s e_i)||^2', 'equation': '(15)', 'value_unit': 'N^2', 'block': 'linear', 'uses_friction': True, 'parameters': {'speed': {'default': 0.05, 'lower': 0.0, 'upper': 10000.0, 'unit': 'm/s'}}}, {'name': 'friction_torque', 'value': 'friction torque felt at the tool, sum over the base axes e_i of ||Jw_bar^T tau_f(Jw_bar s e_i)||^2', 'equation': '(16)', 'value_unit': '(Nm)^2', 'block': 'angular', 'uses_friction': True, 'parameters': {'speed': {'default': 0.05, 'lower': 0.0, 'upper': 10000.0, 'unit': 'rad/s'}}}, {'name': 'directional_friction_force', 'value': '||Jv_bar^T tau_f(Jv_bar s u)||^2', 'equation': '(13)-(14)', 'value_unit': 'N^2', 'block': 'linear', 'uses_friction': True, 'parameters': {'u': {'tolerance': 1e-09, 'unit': '1'}, 'speed': {'default': 0.05, 'lower': 0.0, 'upper': 10000.0, 'unit': 'm/s'}}}, {'name': 'directional_friction_torque', 'value': '||Jw_bar^T tau_f(Jw_bar s u)||^2', 'equation': '(13)-(14)', 'value_unit': '(Nm)^2', 'block': 'angular', 'uses_friction': True, 'parameters': {'u': {'tolerance': 1e-09, 'unit': '1'}, 'speed': {'default': 0.05, 'lower': 0.0, 'upper': 10000.0, 'unit': 'rad/s'}}}, {'name': 'joint_limits', 'value': 'joint-limit barrier, sum_i ((m_i - d_i)/m_i)^3 over the joints whose distance d_i to a limit is below m_i = margin * (upper_i - lower_i), zero elsewhere (twice continuously differentiable; joints without finite limits skipped)', 'equation': '', 'value_unit': '1', 'block': None, 'uses_friction': False, 'parameters': {'margin': {'default': 0.1, 'lower': 0.0, 'upper': 0.5, 'unit': "(fraction of the joint's range)"}}})
    MAX_SPEED: typing.ClassVar[float] = 10000.0
    @staticmethod
    def directional_friction_force(u: numpy.typing.ArrayLike, speed: typing.SupportsFloat | typing.SupportsIndex = 0.05, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        ||Jv_bar^T tau_f(Jv_bar s u)||^2, eq. (13)-(14), in [N^2]. u: unit direction in the base frame. speed s in (0, 10000] m/s, default 0.05.
        """
    @staticmethod
    def directional_friction_torque(u: numpy.typing.ArrayLike, speed: typing.SupportsFloat | typing.SupportsIndex = 0.05, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        ||Jw_bar^T tau_f(Jw_bar s u)||^2, eq. (13)-(14), in [(Nm)^2]. u: unit direction in the base frame. speed s in (0, 10000] rad/s, default 0.05.
        """
    @staticmethod
    def directional_inertia(u: numpy.typing.ArrayLike, exponent: typing.SupportsInt | typing.SupportsIndex = 1, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        (u^T Lambda_w^-1 u)^e: e = +1 the inverse inertia 1/I_u, e = -1 the inertia I_u about u, eq. (10)-(12), in [1/(kg m^2) or kg m^2]. u: unit direction in the base frame. exponent: +1 or -1.
        """
    @staticmethod
    def directional_mass(u: numpy.typing.ArrayLike, exponent: typing.SupportsInt | typing.SupportsIndex = 1, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        (u^T Lambda_v^-1 u)^e: e = +1 the inverse mass 1/m_u, e = -1 the effective mass m_u along u, eq. (10)-(12), in [1/kg or kg]. u: unit direction in the base frame. exponent: +1 or -1.
        """
    @staticmethod
    def friction_force(speed: typing.SupportsFloat | typing.SupportsIndex = 0.05, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        friction force felt at the tool, sum over the base axes e_i of ||Jv_bar^T tau_f(Jv_bar s e_i)||^2, eq. (15), in [N^2]. speed s in (0, 10000] m/s, default 0.05.
        """
    @staticmethod
    def friction_torque(speed: typing.SupportsFloat | typing.SupportsIndex = 0.05, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        friction torque felt at the tool, sum over the base axes e_i of ||Jw_bar^T tau_f(Jw_bar s e_i)||^2, eq. (16), in [(Nm)^2]. speed s in (0, 10000] rad/s, default 0.05.
        """
    @staticmethod
    def inertia(weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        -det(Lambda_w^-1), eq. (8), in [(kg m^2)^-3].
        """
    @staticmethod
    def joint_limits(margin: typing.SupportsFloat | typing.SupportsIndex = 0.1, weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        joint-limit barrier, sum_i ((m_i - d_i)/m_i)^3 over the joints whose distance d_i to a limit is below m_i = margin * (upper_i - lower_i), zero elsewhere (twice continuously differentiable; joints without finite limits skipped), in [1]. margin in (0, 0.5] (fraction of the joint's range), default 0.1.
        """
    @staticmethod
    def mass(weight: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> MeasureTerm:
        """
        -det(Lambda_v^-1), eq. (8), in [kg^-3].
        """
    def __repr__(self) -> str:
        ...
    @property
    def direction(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Unit direction u in the base frame (3,) (directional kinds; x otherwise).
        """
    @property
    def exponent(self) -> int:
        """
        +1 or -1 (directional mass/inertia).
        """
    @property
    def kind(self) -> str:
        """
        The term's kind: the name of its entry in MeasureTerm.KINDS.
        """
    @property
    def margin(self) -> float:
        """
        joint_limits: margin as a fraction of each joint's range.
        """
    @property
    def name(self) -> str:
        """
        Same as kind.
        """
    @property
    def scale(self) -> float:
        """
        The term enters as weight * value / scale (1 unless set by Measure.normalize_at).
        """
    @property
    def speed(self) -> float:
        """
        Potential speed of the friction kinds, in [m/s] (force) or [rad/s] (torque).
        """
    @property
    def uses_friction(self) -> bool:
        """
        True for the friction kinds (they need a FrictionModel).
        """
    @property
    def weight(self) -> float:
        """
        Weight of the term in the measure.
        """
class Measure:
    """
    A posture measure c(q) = sum_t weight_t * value_t(q) / scale_t (docs/method.md eq. 18), to be
    minimised, with its exact gradient dc/dq.
    
    Measure(robot, terms, friction=None)
    robot: the Robot the measure is evaluated on (kept alive by the measure; each evaluation uses a
        workspace of the robot's, see Robot).
    terms: a MeasureTerm or a sequence of MeasureTerm (at least one).
    friction: a FrictionModel with robot.dof joints; required when a friction term is present.
    Raises ValueError for an empty or invalid term list or a missing or mis-sized friction model.
    """
    def __init__(self, robot: Robot, terms: MeasureTerm | collections.abc.Sequence[MeasureTerm], friction: FrictionModel | None = None) -> None:
        """
        Measure(robot, terms, friction=None); see the class documentation.
        """
    def __repr__(self) -> str:
        ...
    def gradient(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        dc/dq (n,), the exact analytic gradient. Releases the GIL while it computes.
        """
    def normalize_at(self, q: numpy.typing.ArrayLike) -> None:
        """
        Set every term's scale to |value_t(q)| (1 where that is zero or not finite; joint_limits keeps 1), so each normalised term starts at +-1 and the weights state relative importance at q.
        """
    def term_values(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        The raw value of each term at q (unweighted, unscaled; SI units as in MeasureTerm).
        """
    def value(self, q: numpy.typing.ArrayLike) -> float:
        """
        c(q), in the units of the terms divided by their scales.
        """
    def value_and_gradient(self, q: numpy.typing.ArrayLike) -> tuple[float, numpy.typing.NDArray[numpy.float64]]:
        """
        (c(q), dc/dq) with the exact analytic gradient (n,) per [rad]. Releases the GIL while it computes.
        """
    @property
    def friction(self) -> FrictionModel:
        """
        The FrictionModel, or None.
        """
    @property
    def robot(self) -> Robot:
        """
        The Robot the measure evaluates on.
        """
    @property
    def terms(self) -> list[MeasureTerm]:
        """
        Copies of the terms, with their current scales.
        """
class SentisGains:
    """
    Gains of Sentis' velocity-saturated gradient descent, docs/method.md eq. (20):
        w_des = -(kp / kd) grad c,   v = min(1, w_max / |w_des|),   F_p = -kd (qd - v w_des).
    
    kp: spring gain, multiplies the measure gradient (finite, > 0; default 50, Petersen 2015).
    kd: damping gain, in [Nm s/rad] (finite, > 0; default 10).
    w_max: largest desired joint speed |w_des|, in [rad/s] (> 0, inf: no saturation; default 10).
    Every field is validated on construction and assignment (ValueError naming the field).
    """
    def __init__(self, kp: typing.SupportsFloat | typing.SupportsIndex = 50.0, kd: typing.SupportsFloat | typing.SupportsIndex = 10.0, w_max: typing.SupportsFloat | typing.SupportsIndex = 10.0) -> None:
        """
        SentisGains(kp=50, kd=10 [Nm s/rad], w_max=10 [rad/s]).
        """
    def __repr__(self) -> str:
        ...
    @property
    def kd(self) -> float:
        """
        Damping gain, in [Nm s/rad] (> 0).
        """
    @kd.setter
    def kd(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp(self) -> float:
        """
        Spring gain on the measure gradient (> 0).
        """
    @kp.setter
    def kp(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w_max(self) -> float:
        """
        Largest desired joint speed, in [rad/s] (> 0; inf: no saturation).
        """
    @w_max.setter
    def w_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GradientTiming:
    """
    When the active strategy evaluates the measure gradient within one control period.
    
    zero_order_hold: once at the start of the period, held for every integrator stage (as a 1 kHz
        controller does; the default).
    every_stage: at every integrator stage (the paper's continuous-time controller).
    
    
    Members:
    
      zero_order_hold : Once per control period, held for every integrator stage.
    
      every_stage : At every integrator stage.
    """
    __members__: typing.ClassVar[dict[str, GradientTiming]]
    every_stage: typing.ClassVar[GradientTiming]
    zero_order_hold: typing.ClassVar[GradientTiming]
    @typing.overload
    def __eq__(self, other: GradientTiming) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: GradientTiming) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RedundancyStrategy:
    """
    Base class of the redundancy strategies: the joint torque F_p, in [Nm], of the posture task
    before the controller projects it into the null space of the tool (docs/method.md eqs. 20-22).
    Use ActiveStrategy, FixedPostureStrategy, ElbowUpStrategy or DampedStrategy; a strategy may be
    shared by several controllers.
    """
    def __repr__(self) -> str:
        ...
    @property
    def name(self) -> str:
        """
        'active', 'fixed_posture', 'elbow_up' or 'damped'.
        """
class ActiveStrategy(RedundancyStrategy):
    """
    The 'active' strategy: gradient descent (20) on a posture measure c(q) (any weighted
    combination, eq. 18), F_p = -kd (qd - v w_des), w_des = -(kp/kd) grad c, v = min(1, w_max/|w_des|).
    
    ActiveStrategy(robot, measure, gains=SentisGains(), timing=GradientTiming.zero_order_hold)
    robot: the Robot the strategy evaluates on (it has its own workspace; the robot's is not used).
    measure: a Measure for a robot with the same number of joints. The strategy keeps a copy: later
        changes to the Measure (normalize_at) do not reach it.
    gains: SentisGains. timing: GradientTiming.
    """
    def __init__(self, robot: Robot, measure: Measure, gains: SentisGains = ..., timing: GradientTiming = GradientTiming.zero_order_hold) -> None:
        """
        ActiveStrategy(robot, measure, gains=SentisGains(), timing=GradientTiming.zero_order_hold).
        """
    @property
    def gains(self) -> SentisGains:
        """
        The SentisGains (a copy).
        """
    @property
    def last_gradient(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Measure gradient dc/dq (n,) at the last evaluation, per [rad] (zeros before any).
        """
    @property
    def last_value(self) -> float:
        """
        Measure value c(q) at the last gradient evaluation (0 before any).
        """
    @property
    def measure(self) -> Measure:
        """
        A copy of the measure the strategy descends (evaluated on the robot's workspace).
        """
    @property
    def robot(self) -> Robot:
        """
        The Robot the strategy was made for.
        """
    @property
    def timing(self) -> GradientTiming:
        """
        The GradientTiming.
        """
class FixedPostureStrategy(RedundancyStrategy):
    """
    The 'fixed_posture' strategy: a null-space joint PD towards q*,
    F_p = K (q* - q) - D qd with D_i = 2 zeta sqrt(K A_ii(q)).
    
    FixedPostureStrategy(target, stiffness=100, damping_ratio=0.1)
    target: q*, one entry per joint, in [rad] (finite); its length is the strategy's dof.
    stiffness: K in [Nm/rad] (finite, > 0; default 100, the paper's null-space joint impedance).
    damping_ratio: zeta (finite, >= 0; default 0.1).
    """
    def __init__(self, target: numpy.typing.ArrayLike, stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, damping_ratio: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> None:
        """
        FixedPostureStrategy(target [rad], stiffness=100 [Nm/rad], damping_ratio=0.1).
        """
    @property
    def target(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The posture q* (n,), in [rad].
        """
class ElbowUpStrategy(RedundancyStrategy):
    """
    The 'elbow_up' strategy: keeps the elbow away from a work area below it by gradient descent (20)
    on c = -z_elbow(q), the negated height in [m] of the origin of the link frame after joint
    elbow_joint.
    
    ElbowUpStrategy(robot, gains=SentisGains(), elbow_joint=-1)
    elbow_joint: index of the elbow joint in [0, dof), or -1 for the middle joint (dof // 2: A3 on
        the LWR 4+).
    """
    def __init__(self, robot: Robot, gains: SentisGains = ..., elbow_joint: typing.SupportsInt | typing.SupportsIndex = -1) -> None:
        """
        ElbowUpStrategy(robot, gains=SentisGains(), elbow_joint=-1).
        """
    @property
    def elbow_height(self) -> float:
        """
        Height of the elbow above the base origin at the last evaluation, in [m].
        """
    @property
    def elbow_joint(self) -> int:
        """
        Index of the elbow joint.
        """
class DampedStrategy(RedundancyStrategy):
    """
    The 'damped' strategy: gravity compensation plus damping of the redundancy (KUKA's default
    hand-guiding behaviour), F_p = -D qd with D_i = 2 zeta sqrt(K A_ii(q)).
    
    DampedStrategy(reference_stiffness=100, damping_ratio=0.7)
    reference_stiffness: K in [Nm/rad] (finite, > 0). damping_ratio: zeta (finite, > 0).
    """
    def __init__(self, reference_stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, damping_ratio: typing.SupportsFloat | typing.SupportsIndex = 0.7) -> None:
        """
        DampedStrategy(reference_stiffness=100 [Nm/rad], damping_ratio=0.7).
        """
class Task:
    """
    Base class of the tasks of a NullSpaceController (docs/method.md eqs. 21-22): ToolTask or PostureTask.
    """
    def __repr__(self) -> str:
        ...
    @property
    def dimension(self) -> int:
        """
        Rows of the task Jacobian.
        """
    @property
    def name(self) -> str:
        """
        'tool' or 'posture:<strategy name>'.
        """
class ToolTask(Task):
    """
    Task 1 of the controller (22): dynamic compensation at the tool point, F = u_t + p_t with
    u_t = J_bar^T b - Lambda dJ/dt qd and p_t = J_bar^T g, so the tool moves as a free body of mass
    Lambda under the user's wrench. An optional impedance (off by default, as in the paper) adds
    Lambda (Kp e + Kd (xd_target - xd)) towards a target pose and twist.
    """
    def __init__(self) -> None:
        """
        ToolTask(): no impedance.
        """
    def set_impedance(self, stiffness: typing.SupportsFloat | typing.SupportsIndex, damping: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Impedance gains Kp in [1/s^2] and Kd in [1/s] (they multiply Lambda; finite, >= 0; 0 and 0 turn it off).
        """
    def set_target(self, pose: numpy.typing.ArrayLike, twist: numpy.typing.ArrayLike | None = None) -> None:
        """
        Impedance target: pose, a 4x4 homogeneous transform in the base frame (position in [m]), and twist [v; w] in [m/s; rad/s] (6 entries; None: zero).
        """
class PostureTask(Task):
    """
    Task 2 of the controller (22): a joint-space posture (J_p = I), F = F_p + b + g with F_p from a
    redundancy strategy.
    
    PostureTask(dof, strategy): dof joints (the robot's); strategy: a RedundancyStrategy for dof joints.
    """
    def __init__(self, dof: typing.SupportsInt | typing.SupportsIndex, strategy: RedundancyStrategy) -> None:
        """
        PostureTask(dof, strategy).
        """
    @property
    def posture_force(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        F_p of the last evaluation, before projection (n,), in [Nm].
        """
    @property
    def strategy(self) -> RedundancyStrategy:
        """
        The RedundancyStrategy.
        """
class NullSpaceController:
    """
    Recursive dynamically consistent null-space control (Sentis), docs/method.md eqs. (21)-(22):
        Gamma = sum_k J_{k|prec(k)}^T F_{k|prec(k)},  J_{k|prec(k)} = J_k N_prec(k),
    for an ordered list of tasks, highest priority first. The paper's controller (22) is
    NullSpaceController.two_task(robot, strategy) = [ToolTask(), PostureTask(dof, strategy)]:
        Gamma = J_t^T (u_t + p_t) + N_t^T (F_p + b + g).
    
    NullSpaceController(robot, tasks, singular_threshold=1e-6)
    robot: the Robot. tasks: a sequence of Task (at least one; a PostureTask must have robot.dof).
    singular_threshold: eigenvalue of each task's Lambda^-1 below which its Lambda is damped (> 0).
    compute() evaluates into the controller's own workspace; the quantities of the last evaluation
    (torque, task_torque, nullspace_after) are shared with any Simulation that runs the controller.
    """
    @staticmethod
    def two_task(robot: Robot, strategy: RedundancyStrategy) -> NullSpaceController:
        """
        The paper's controller (22): [ToolTask(), PostureTask(robot.dof, strategy)], singular_threshold 1e-6.
        """
    def __init__(self, robot: Robot, tasks: collections.abc.Sequence[Task], singular_threshold: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> None:
        """
        NullSpaceController(robot, tasks, singular_threshold=1e-6).
        """
    def __repr__(self) -> str:
        ...
    def begin_step(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike) -> None:
        """
        Start a control period at (q, qd): forwards to the tasks (zero-order-hold gradients).
        """
    def compute(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike, begin_step: bool = True) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint torque Gamma(q, qd) (n,), in [Nm]; q in [rad], qd in [rad/s]. begin_step=True first starts a control period at (q, qd) (a zero-order-hold gradient is taken at q); False reuses the held one.
        """
    def nullspace_after(self, k: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        N_prec after task k (n, n): the null space left to the tasks below it, from the last evaluation.
        """
    def task_torque(self, k: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Projected torque of task k alone, J_{k|prec}^T F_{k|prec} (n,), in [Nm], from the last evaluation (without its b + g share after a Simulation step, see torque).
        """
    @property
    def dof(self) -> int:
        """
        Number of joints (n).
        """
    @property
    def robot(self) -> Robot:
        """
        The Robot the controller was made for.
        """
    @property
    def tasks(self) -> list[Task]:
        """
        The tasks, highest priority first.
        """
    @property
    def torque(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Gamma of the last evaluation (n,), in [Nm]. After a Simulation step of the controller's own model this is Gamma - (b + g): the simulation lets b + g cancel and does not compute them (call compute() for Gamma itself).
        """
class Simulation:
    """
    Forward simulation of the arm under a null-space controller (docs/method.md "Simulation (IV)"):
        A(q) qdd + b(q, qd) + g(q) + tau_f(qd) = Gamma(q, qd) + J^T w_tool,
    integrated with the six stages of Dormand-Prince 5 at a fixed step. One step() is one control
    period of dt seconds (substeps integrator steps).
    
    Simulation(robot, controller, friction=None, dt=1e-3, substeps=1)
    robot: the simulated Robot (the plant). controller: a NullSpaceController for robot.dof joints; its robot may
    be another model of the arm (an estimate): the controller then computes its torque from its own model, and
    the plant moves by the robot's own dynamics.
    friction: joint friction of the simulated arm (a FrictionModel with robot.dof joints), or None.
    dt: control period in [s] (finite, > 0). substeps: integrator steps per period (>= 1).
    The state starts at q = 0, qd = 0, time 0; use reset().
    """
    def __init__(self, robot: Robot, controller: NullSpaceController, friction: FrictionModel | None = None, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001, substeps: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        """
        Simulation(robot, controller, friction=None, dt=1e-3 [s], substeps=1).
        """
    def reset(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike | None = None) -> None:
        """
        Set the state: q in [rad], qd in [rad/s] (None: at rest); time restarts at 0.
        """
    def run(self, steps: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Advance `steps` control periods in one C++ loop (returns nothing; read q, qd, time after). Releases the GIL while it runs: meanwhile no other thread may use this Simulation, its controller or their strategies.
        """
    def set_tool_wrench(self, wrench: numpy.typing.ArrayLike) -> None:
        """
        External wrench on the tool point in the base frame, [N; Nm] (6 entries), held until changed.
        """
    def step(self) -> None:
        """
        Advance one control period (dt seconds).
        """
    @property
    def controller(self) -> NullSpaceController:
        """
        The NullSpaceController.
        """
    @property
    def dt(self) -> float:
        """
        Control period, in [s].
        """
    @property
    def evaluations(self) -> int:
        """
        Number of right-hand-side (controller) evaluations so far.
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint angles (n,), in [rad].
        """
    @property
    def qd(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint speeds (n,), in [rad/s].
        """
    @property
    def substeps(self) -> int:
        """
        Integrator steps per control period.
        """
    @property
    def time(self) -> float:
        """
        Simulated time since reset(), in [s].
        """
class SelfMotionLimits:
    """
    Bounds on the self-motion a RealtimeStep commands (its velocity qd_s in the null space of the
    tool); see step.hpp for the reasons of the defaults (ISO 10218-1 reduced speed, ISO/TS 15066).
    
    joint_speed: |qd_s|, Euclidean norm over the joints, in [rad/s] (default 0.5).
    link_speed: speed of every link frame origin due to qd_s, in [m/s] (default 0.25).
    joint_acceleration: |change of qd_s| per second, in [rad/s^2] (default 2).
    Every field > 0; float("inf") switches a bound off. SelfMotionLimits.unbounded(): all off.
    """
    @staticmethod
    def unbounded() -> SelfMotionLimits:
        """
        Every bound off (the paper's descent).
        """
    def __init__(self, *, joint_speed: typing.SupportsFloat | typing.SupportsIndex = 0.5, link_speed: typing.SupportsFloat | typing.SupportsIndex = 0.25, joint_acceleration: typing.SupportsFloat | typing.SupportsIndex = 2.0) -> None:
        """
        SelfMotionLimits(*, joint_speed=0.5 [rad/s], link_speed=0.25 [m/s], joint_acceleration=2 [rad/s^2]).
        """
    def __repr__(self) -> str:
        ...
    @property
    def joint_acceleration(self) -> float:
        """
        Bound (> 0, inf: off).
        """
    @joint_acceleration.setter
    def joint_acceleration(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def joint_speed(self) -> float:
        """
        Bound (> 0, inf: off).
        """
    @joint_speed.setter
    def joint_speed(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def link_speed(self) -> float:
        """
        Bound (> 0, inf: off).
        """
    @link_speed.setter
    def link_speed(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class StepOptions:
    """
    Options of the real-time step (RealtimeStep); every field is validated on construction and
    assignment (ValueError naming the field).
    
    max_position_jump: largest accepted tool displacement in one step, in [m] (> 0; default 0.005).
    max_rotation_jump: largest accepted tool rotation in one step, in [rad] (> 0; default 0.05).
    quaternion_tolerance: accepted | |quaternion| - 1 |, inside which it is renormalised (in (0, 1);
        default 1e-3).
    limit_tolerance: a measured q may exceed a joint limit by this much, in [rad] (>= 0; default 1e-6).
    projection_iterations: Newton steps onto the measured pose at most (>= 1; default 4).
    projection_tolerance: stop when the pose error is below this, in [m] and [rad] (> 0; default 1e-10).
    resync_tolerance: a measured q whose tool pose is within this of the measured pose may resync
        the simulation, in [m] and [rad] (> 0; default 1e-3).
    """
    def __init__(self, *, max_position_jump: typing.SupportsFloat | typing.SupportsIndex = 0.005, max_rotation_jump: typing.SupportsFloat | typing.SupportsIndex = 0.05, quaternion_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, limit_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-06, projection_iterations: typing.SupportsInt | typing.SupportsIndex = 4, projection_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-10, resync_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, self_motion: SelfMotionLimits | None = None) -> None:
        """
        StepOptions(*, max_position_jump=0.005 [m], max_rotation_jump=0.05 [rad], quaternion_tolerance=1e-3, limit_tolerance=1e-6 [rad], projection_iterations=4, projection_tolerance=1e-10, resync_tolerance=1e-3, self_motion=None (SelfMotionLimits())).
        """
    def __repr__(self) -> str:
        ...
    @property
    def limit_tolerance(self) -> float:
        """
        A measured q may exceed a joint limit by this much, in [rad] (>= 0).
        """
    @limit_tolerance.setter
    def limit_tolerance(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_position_jump(self) -> float:
        """
        Largest accepted tool displacement in one step, in [m] (> 0).
        """
    @max_position_jump.setter
    def max_position_jump(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_rotation_jump(self) -> float:
        """
        Largest accepted tool rotation in one step, in [rad] (> 0).
        """
    @max_rotation_jump.setter
    def max_rotation_jump(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def projection_iterations(self) -> int:
        """
        Newton steps onto the measured pose at most (>= 1).
        """
    @projection_iterations.setter
    def projection_iterations(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def projection_tolerance(self) -> float:
        """
        Projection stops when the pose error is below this, in [m] and [rad] (> 0).
        """
    @projection_tolerance.setter
    def projection_tolerance(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def quaternion_tolerance(self) -> float:
        """
        Accepted | |quaternion| - 1 |, in (0, 1); inside it the quaternion is renormalised.
        """
    @quaternion_tolerance.setter
    def quaternion_tolerance(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resync_tolerance(self) -> float:
        """
        A measured q whose tool pose is within this of the measured pose may resync the simulation, in [m] and [rad] (> 0).
        """
    @resync_tolerance.setter
    def resync_tolerance(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def self_motion(self) -> SelfMotionLimits:
        """
        SelfMotionLimits: the bounds on the commanded self-motion (edited in place).
        """
    @self_motion.setter
    def self_motion(self, arg1: SelfMotionLimits) -> None:
        ...
class StepStatus:
    """
    Result of RealtimeStep.step(). Every value but ok means the input was rejected: q_desired keeps
    its last valid value (never NaN), and good input afterwards resumes. str(status) is its name.
    
    
    Members:
    
      ok : The step was taken; q_desired is new.
    
      not_initialized : No reset() yet and no usable measured q.
    
      invalid_pose : NaN or inf in the position or quaternion.
    
      non_unit_quaternion : Quaternion norm off 1 by more than quaternion_tolerance.
    
      pose_jump : The pose moved more than max_position_jump / max_rotation_jump since the last accepted one.
    
      invalid_configuration : NaN or inf in the measured q.
    
      configuration_out_of_limits : Measured q outside the joint limits (by more than limit_tolerance).
    
      projection_failed : The simulated tool could not be brought onto the pose (singular).
    
      simulation_diverged : The simulation produced a non-finite state (rolled back).
    
      joint_limit_reached : Following the pose would take a joint past its limit.
    
      velocity_limit : q_desired would move a joint faster than its velocity limit (RealtimeStep.velocity_limited_joint).
    """
    __members__: typing.ClassVar[dict[str, StepStatus]]
    configuration_out_of_limits: typing.ClassVar[StepStatus]
    invalid_configuration: typing.ClassVar[StepStatus]
    invalid_pose: typing.ClassVar[StepStatus]
    joint_limit_reached: typing.ClassVar[StepStatus]
    non_unit_quaternion: typing.ClassVar[StepStatus]
    not_initialized: typing.ClassVar[StepStatus]
    ok: typing.ClassVar[StepStatus]
    pose_jump: typing.ClassVar[StepStatus]
    projection_failed: typing.ClassVar[StepStatus]
    simulation_diverged: typing.ClassVar[StepStatus]
    velocity_limit: typing.ClassVar[StepStatus]
    @typing.overload
    def __eq__(self, other: StepStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: StepStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RealtimeStep:
    """
    The 1 ms step of Fig. 7 (docs/method.md "Real-time implementation on the robot"): each control
    period the measured tool pose x_EE becomes the tool pose of the simulated arm, the simulation
    advances one period under the null-space controller (22), and its joint angles q_desired are the
    target of the robot's null-space joint impedance. q_desired never leaves the joint limits.
    
    RealtimeStep(simulation, options=StepOptions()); then reset(q0).
    step() never raises on bad values (NaN or inf, a non-unit quaternion, a pose jump, a bad
    measured q): it returns a StepStatus and keeps the last valid q_desired. Only wrong array sizes
    or types raise (ValueError / TypeError).
    """
    @staticmethod
    def brake_speed(distance: typing.SupportsFloat | typing.SupportsIndex, deceleration: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        The largest speed [rad/s] at which a joint distance [rad] from its limit still stops before it at deceleration [rad/s^2] in steps of dt [s] (v^2 + a dt v = 2 a d).
        """
    def __init__(self, simulation: Simulation, options: StepOptions = ...) -> None:
        """
        RealtimeStep(simulation, options=StepOptions()).
        """
    def reset(self, q: numpy.typing.ArrayLike) -> None:
        """
        Start (or restart) at q in [rad], at rest: q_desired = q. ValueError for a bad q (size, NaN, limits).
        """
    def step(self, position: numpy.typing.ArrayLike, quaternion_wxyz: numpy.typing.ArrayLike, measured_q: numpy.typing.ArrayLike | None = None) -> StepStatus:
        """
        One control period. position: measured tool position in the base frame, in [m] (3 entries); quaternion_wxyz: its orientation (w, x, y, z) (4 entries); measured_q: optional measured joint angles in [rad] (dof entries), validated, and used to start or resync the simulation when none is running or the last input was rejected. Returns a StepStatus; never raises on bad values, only on wrong sizes.
        """
    @property
    def acceleration_infeasible(self) -> bool:
        """
        True when the last step could not keep |qd_s(k) - qd_s(k-1)| within joint_acceleration * dt: the null space turned too fast, or a joint limit came closer than the braking distance (near a singularity, or the hand pushing a joint towards its limit).
        """
    @property
    def dof(self) -> int:
        """
        Number of joints (n).
        """
    @property
    def initialized(self) -> bool:
        """
        True once reset() or a usable measured q has started the simulation.
        """
    @property
    def limited(self) -> bool:
        """
        True when the last step's self-motion was dropped at a joint limit.
        """
    @property
    def options(self) -> StepOptions:
        """
        The StepOptions (a copy).
        """
    @property
    def position_error(self) -> float:
        """
        Distance of the simulated tool from the pose after the last accepted step, in [m].
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Simulated joint angles (n,), in [rad].
        """
    @property
    def q_desired(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint target for the robot's null-space impedance: the last valid simulated q (n,), in [rad].
        """
    @property
    def qd(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Simulated joint speeds (n,), in [rad/s].
        """
    @property
    def rotation_error(self) -> float:
        """
        Rotation of the simulated tool from the pose after the last accepted step, in [rad].
        """
    @property
    def self_motion_bounded(self) -> bool:
        """
        True when the last step's self-motion was scaled down by a bound.
        """
    @property
    def self_motion_link_speed(self) -> float:
        """
        Largest speed of a link frame origin due to the last step's self-motion, in [m/s].
        """
    @property
    def self_motion_velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Self-motion velocity qd_s = N qd of the last accepted step, after the bounds (n,), in [rad/s].
        """
    @property
    def simulation(self) -> Simulation:
        """
        The Simulation.
        """
    @property
    def velocity_limited_joint(self) -> int:
        """
        The joint whose velocity limit the last step's q_desired would have exceeded (status velocity_limit), else -1.
        """
class ActiveStepOptions:
    """
    What the default 'active' step is made of (C++: natmotion::make_active_step); the defaults are
    defined once, in C++, and natmotion.controllers.make_step reads them from here. The measure is
    mass_weight * mass (8) + friction_weight * friction_force(speed) (15), each divided by its magnitude
    at q0, plus joint_limits(joint_limit_margin, joint_limit_weight); the friction (23) has tau_max [Nm]
    and beta [s/rad]; speed is in [m/s]. Values are checked where they are used (Measure, AtanFriction).
    """
    def __init__(self) -> None:
        """
        ActiveStepOptions() with the defaults.
        """
    def terms(self) -> list[MeasureTerm]:
        """
        The MeasureTerms of the default measure (scales 1; Measure.normalize_at(q0) sets them).
        """
    @property
    def beta(self) -> float:
        """
        Friction (23) slope, in [s/rad].
        """
    @beta.setter
    def beta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction_weight(self) -> float:
        """
        Weight of the friction force term (15).
        """
    @friction_weight.setter
    def friction_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gains(self) -> SentisGains:
        """
        SentisGains of the descent (20).
        """
    @gains.setter
    def gains(self, arg0: SentisGains) -> None:
        ...
    @property
    def joint_limit_margin(self) -> float:
        """
        The barrier starts this fraction of each joint's range from a limit.
        """
    @joint_limit_margin.setter
    def joint_limit_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def joint_limit_weight(self) -> float:
        """
        Weight of the joint-limit barrier (not normalised).
        """
    @joint_limit_weight.setter
    def joint_limit_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass_weight(self) -> float:
        """
        Weight of the mass term (8).
        """
    @mass_weight.setter
    def mass_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed(self) -> float:
        """
        Potential tool speed s of (15), in [m/s].
        """
    @speed.setter
    def speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step(self) -> StepOptions:
        """
        StepOptions of the RealtimeStep.
        """
    @step.setter
    def step(self, arg0: StepOptions) -> None:
        ...
    @property
    def tau_max(self) -> float:
        """
        Friction (23) sliding torque, in [Nm].
        """
    @tau_max.setter
    def tau_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_constant(self) -> float:
        """
        Time constant tau of the descent, in [s]: > 0 sets kp from it and w_max = inf (descent_timing.hpp); 0: the gains as given.
        """
    @time_constant.setter
    def time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def timing(self) -> GradientTiming:
        """
        GradientTiming of the gradient.
        """
    @timing.setter
    def timing(self, arg0: GradientTiming) -> None:
        ...
class DescentTiming:
    """
    How calibrate_descent() chooses the spring gain kp of the descent (20): kp = kd / (tau kappa), kappa
    the curvature of the cost along the self-motion at its optimum, so that the self-motion settles onto
    the optimum with time constant tau (descent_timing.hpp).
    
    time_constant: tau, in [s] (default 2). probe_step: arc length of the curvature probes, in [rad]
    (default 0.02). search_step: first step of the search for the optimum, in [rad] (default 0.05).
    max_search_steps: steps of the search at most (default 400).
    """
    def __init__(self, *, time_constant: typing.SupportsFloat | typing.SupportsIndex = 2.0, probe_step: typing.SupportsFloat | typing.SupportsIndex = 0.02, search_step: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_search_steps: typing.SupportsInt | typing.SupportsIndex = 400) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def max_search_steps(self) -> int:
        ...
    @property
    def probe_step(self) -> float:
        """
        In [rad] (> 0).
        """
    @probe_step.setter
    def probe_step(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def search_step(self) -> float:
        """
        In [rad] (> 0).
        """
    @search_step.setter
    def search_step(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_constant(self) -> float:
        """
        tau, in [s] (> 0).
        """
    @time_constant.setter
    def time_constant(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DescentCalibration:
    """
    Result of calibrate_descent().
    """
    @property
    def at_joint_limit(self) -> bool:
        """
        q* at a joint limit (kappa from the secant through q0 and q*).
        """
    @property
    def curvature(self) -> float:
        """
        kappa = d^2 c / ds^2 at q*, in [units of c / rad^2].
        """
    @property
    def distance(self) -> float:
        """
        Arc length from q0 to q*, in [rad].
        """
    @property
    def kp(self) -> float:
        """
        kd / (tau kappa).
        """
    @property
    def q_optimum(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Local optimum q* along the self-motion from q0 (n,), in [rad].
        """
class PostureOptimizationMethod:
    """
    How optimize_posture() reaches the local optimum: simulation (the paper's controller (22) with
    Sentis' descent (20), held on the pose by the real-time step) or kinematic (steepest descent along
    the self-motion with pose correction; fast).
    
    
    Members:
    
      simulation
    
      kinematic
    """
    __members__: typing.ClassVar[dict[str, PostureOptimizationMethod]]
    kinematic: typing.ClassVar[PostureOptimizationMethod]
    simulation: typing.ClassVar[PostureOptimizationMethod]
    @typing.overload
    def __eq__(self, other: PostureOptimizationMethod) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PostureOptimizationMethod) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PostureOptimizationOptions:
    """
    Options of optimize_posture(), given as keywords; validated (ValueError naming the field, its value
    and the bound) when constructed and by optimize_posture(), not on assignment: the relations between
    fields (min_step <= initial_step <= max_step) would depend on the order of assignment.
    
    method: PostureOptimizationMethod (default simulation).
    respect_joint_limits: stop at a joint limit (default True) or ignore the limits after q0.
    limit_margin: a joint this close to a limit counts as stopped at the limit, in [rad] (default 1e-3).
    Simulation method:
      gains: SentisGains of the active strategy (paper: kp 50, kd 10, w_max 10 rad/s).
      timing: GradientTiming (default zero_order_hold).
      dt: control period, in [s] (default 1e-3).
      max_time: give up after this much simulated time, in [s] (default 30).
      speed_tolerance: at rest when |N qd| stays below this, in [rad/s] (default 1e-6) ...
      settle_time: ... for this long, in [s] (default 0.05) ...
      rest_gradient_tolerance: ... and converged when |N grad c| also stays below this meanwhile, in [units
        of c per rad] (default inf: no gradient test, status stationary). speed_tolerance * kd / kp matches
        speed_tolerance: in the overdamped end of the descent kd qd = -kp N grad c.
      stop_when_blocked: joint_limit on the second step in a row that a joint limit stops (default True): that
        step starts from rest and ends where it began, so every later step repeats it; False waits settle_time.
    Kinematic method:
      initial_step, max_step, min_step: step lengths along the projected gradient, in [rad]
        (defaults 0.05, 0.2, 1e-9; no decrease at min_step: status no_descent).
      gradient_tolerance: converged when |N grad c| is below this, in [units of c per rad] (default 1e-9).
      max_iterations: descent steps tried before giving up (default 10000).
    """
    def __init__(self, **kwargs) -> None:
        """
        PostureOptimizationOptions(**fields): see the class documentation for the fields and defaults.
        """
    def __repr__(self) -> str:
        ...
    @property
    def dt(self) -> float:
        """
        See the class documentation.
        """
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gains(self) -> SentisGains:
        """
        SentisGains of the active strategy (edited in place).
        """
    @gains.setter
    def gains(self, arg1: SentisGains) -> None:
        ...
    @property
    def gradient_tolerance(self) -> float:
        """
        See the class documentation.
        """
    @gradient_tolerance.setter
    def gradient_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_step(self) -> float:
        """
        See the class documentation.
        """
    @initial_step.setter
    def initial_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def limit_margin(self) -> float:
        """
        See the class documentation.
        """
    @limit_margin.setter
    def limit_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Kinematic method: descent steps tried before giving up (>= 1).
        """
    @max_iterations.setter
    def max_iterations(self, arg1: int) -> None:
        ...
    @property
    def max_step(self) -> float:
        """
        See the class documentation.
        """
    @max_step.setter
    def max_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_time(self) -> float:
        """
        See the class documentation.
        """
    @max_time.setter
    def max_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def method(self) -> PostureOptimizationMethod:
        """
        PostureOptimizationMethod.
        """
    @method.setter
    def method(self, arg1: PostureOptimizationMethod) -> None:
        ...
    @property
    def min_step(self) -> float:
        """
        See the class documentation.
        """
    @min_step.setter
    def min_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def respect_joint_limits(self) -> bool:
        """
        Stop at a joint limit (True) or ignore the limits after q0.
        """
    @respect_joint_limits.setter
    def respect_joint_limits(self, arg1: bool) -> None:
        ...
    @property
    def rest_gradient_tolerance(self) -> float:
        """
        See the class documentation.
        """
    @rest_gradient_tolerance.setter
    def rest_gradient_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_time(self) -> float:
        """
        See the class documentation.
        """
    @settle_time.setter
    def settle_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_tolerance(self) -> float:
        """
        See the class documentation.
        """
    @speed_tolerance.setter
    def speed_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_when_blocked(self) -> bool:
        """
        Simulation: joint_limit on the second step in a row that a joint limit stops (True) or after settle_time.
        """
    @stop_when_blocked.setter
    def stop_when_blocked(self, arg1: bool) -> None:
        ...
    @property
    def timing(self) -> GradientTiming:
        """
        GradientTiming.
        """
    @timing.setter
    def timing(self, arg1: GradientTiming) -> None:
        ...
class PostureOptimizationStatus:
    """
    Why optimize_posture() stopped (N: the kinematic null-space projector of the tool at q).
    converged: at a stationary point (simulation: |N qd| < speed_tolerance and |N grad c| <
        rest_gradient_tolerance for settle_time; kinematic: |N grad c| < gradient_tolerance).
    stationary: simulation without the gradient test: at rest for settle_time.
    no_descent: kinematic: no step longer than min_step decreases c.
    joint_limit: stopped against a joint limit that blocks the descent (respect_joint_limits).
    step_rejected: simulation: the real-time step rejected a step (result.step_status says why).
    time_limit: simulation: still moving after max_time.
    iteration_limit: kinematic: max_iterations steps tried.
    not_finite: kinematic: the measure or its gradient is not finite.
    str(status) is its name.
    
    
    Members:
    
      converged
    
      stationary
    
      no_descent
    
      joint_limit
    
      step_rejected
    
      time_limit
    
      iteration_limit
    
      not_finite
    """
    __members__: typing.ClassVar[dict[str, PostureOptimizationStatus]]
    converged: typing.ClassVar[PostureOptimizationStatus]
    iteration_limit: typing.ClassVar[PostureOptimizationStatus]
    joint_limit: typing.ClassVar[PostureOptimizationStatus]
    no_descent: typing.ClassVar[PostureOptimizationStatus]
    not_finite: typing.ClassVar[PostureOptimizationStatus]
    stationary: typing.ClassVar[PostureOptimizationStatus]
    step_rejected: typing.ClassVar[PostureOptimizationStatus]
    time_limit: typing.ClassVar[PostureOptimizationStatus]
    @typing.overload
    def __eq__(self, other: PostureOptimizationStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: object) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PostureOptimizationStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PostureOptimizationResult:
    """
    Result of optimize_posture(): the local optimum of the measure for the tool pose of q0, and why the
    optimization stopped (status).
    """
    def __repr__(self) -> str:
        ...
    @property
    def at_joint_limit(self) -> bool:
        """
        Some joint ended within limit_margin of a limit.
        """
    @property
    def converged(self) -> bool:
        """
        Ended at rest (status converged, stationary, no_descent or joint_limit), not at a limit on time or steps nor at a rejected step.
        """
    @property
    def gradient_norm(self) -> float:
        """
        |N grad c| at q, in [units of c per rad].
        """
    @property
    def initial_value(self) -> float:
        """
        Measure at q0.
        """
    @property
    def iterations(self) -> int:
        """
        Control steps (simulation) or descent steps tried (kinematic).
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Final configuration (n,), in [rad].
        """
    @property
    def status(self) -> PostureOptimizationStatus:
        """
        PostureOptimizationStatus.
        """
    @property
    def step_status(self) -> StepStatus:
        """
        The StepStatus of the rejected step when status is step_rejected (ok otherwise).
        """
    @property
    def time(self) -> float:
        """
        Simulated time used, in [s].
        """
    @property
    def tool_position_error(self) -> float:
        """
        Final distance of the tool from the pose of q0, in [m].
        """
    @property
    def tool_rotation_error(self) -> float:
        """
        Final rotation of the tool from the pose of q0, in [rad].
        """
    @property
    def value(self) -> float:
        """
        Measure at q.
        """
class HandsOnRecord:
    """
    What a hands-on run records: the samples (one row per recorded period) and the run's figures (C++ natmotion::HandsOnRecord, which documents each).
    """
    SAMPLE_COLUMNS: typing.ClassVar[dict] = {'time': (0, 1), 'tool_position': (1, 4), 'tool_quaternion_wxyz': (4, 8), 'hand_force': (8, 11), 'hand_torque': (11, 14)}
    def __copy__(self) -> HandsOnRecord:
        ...
    def __deepcopy__(self, memo: dict) -> HandsOnRecord:
        ...
    def __getstate__(self) -> tuple:
        ...
    def __init__(self) -> None:
        """
        An empty record (a plant written in Python fills one).
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def friction_power(self) -> float:
        """
        Mean tau_f . qd [W].
        """
    @friction_power.setter
    def friction_power(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction_work(self) -> float:
        """
        [J].
        """
    @friction_work.setter
    def friction_work(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hand_force(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M, 3) [N].
        """
    @property
    def hand_torque(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M, 3) [Nm].
        """
    @property
    def hand_work(self) -> float:
        """
        The plant's energy balance [J]: the hand's work.
        """
    @hand_work.setter
    def hand_work(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kinetic_energy_change(self) -> float:
        """
        [J].
        """
    @kinetic_energy_change.setter
    def kinetic_energy_change(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def limited_steps(self) -> int:
        """
        Steps whose self-motion was dropped at a limit.
        """
    @limited_steps.setter
    def limited_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_commanded_self_motion_acceleration(self) -> float:
        """
        The largest |qd_s(k) - qd_s(k-1)| / dt of the step's [rad/s^2].
        """
    @max_commanded_self_motion_acceleration.setter
    def max_commanded_self_motion_acceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_commanded_self_motion_speed(self) -> float:
        """
        [rad/s].
        """
    @max_commanded_self_motion_speed.setter
    def max_commanded_self_motion_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_joint_speed(self) -> float:
        """
        The largest |qd_i| [rad/s].
        """
    @max_joint_speed.setter
    def max_joint_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_self_motion_speed(self) -> float:
        """
        [rad/s].
        """
    @max_self_motion_speed.setter
    def max_self_motion_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_tool_speed(self) -> float:
        """
        [m/s].
        """
    @max_tool_speed.setter
    def max_tool_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mean_commanded_self_motion_speed(self) -> float:
        """
        The step's commanded self-motion, mean [rad/s].
        """
    @mean_commanded_self_motion_speed.setter
    def mean_commanded_self_motion_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mean_joint_speed(self) -> float:
        """
        Mean |qd| [rad/s].
        """
    @mean_joint_speed.setter
    def mean_joint_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mean_self_motion_speed(self) -> float:
        """
        Mean |N qd| [rad/s].
        """
    @mean_self_motion_speed.setter
    def mean_self_motion_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rejected_steps(self) -> int:
        """
        RealtimeStep statuses other than ok.
        """
    @rejected_steps.setter
    def rejected_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def robot_work(self) -> float:
        """
        The torque law's work beyond gravity compensation [J].
        """
    @robot_work.setter
    def robot_work(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def samples(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M, 14): t [s], tool point p (3) [m], quaternion w x y z, the hand's force (3) [N] and torque (3) [Nm] on the tool (base frame, tool point); the parts by name: SAMPLE_COLUMNS and the properties below. Each read is a fresh copy: change the record by assigning the whole array.
        """
    @samples.setter
    def samples(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def self_motion_friction_power(self) -> float:
        """
        Mean tau_f . N qd [W].
        """
    @self_motion_friction_power.setter
    def self_motion_friction_power(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_joint(self) -> int:
        """
        The joint-speed stop's joint (-1: none).
        """
    @stop_joint.setter
    def stop_joint(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_time(self) -> float:
        """
        The joint-speed stop's time [s] (nan: none).
        """
    @stop_time.setter
    def stop_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tank(self) -> dict:
        """
        The passive law's energy tank over the run [J], a dict of RobotTorqueController.tank's keys (a fresh copy on each read: assign a whole dict to change it).
        """
    @tank.setter
    def tank(self, arg1: dict) -> None:
        ...
    @property
    def time(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M,) t [s].
        """
    @property
    def tool_friction_work(self) -> float:
        """
        The friction felt at the tool [J].
        """
    @tool_friction_work.setter
    def tool_friction_work(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tool_kinetic_energy_change(self) -> float:
        """
        Of 1/2 v^T Lambda v, v = J qd [J].
        """
    @tool_kinetic_energy_change.setter
    def tool_kinetic_energy_change(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tool_kinetic_energy_swing(self) -> float:
        """
        Sum of the absolute changes of the tool's kinetic energy [J].
        """
    @tool_kinetic_energy_swing.setter
    def tool_kinetic_energy_swing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tool_position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M, 3) [m].
        """
    @property
    def tool_quaternion_wxyz(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M, 4) w x y z.
        """
class EnergyTank:
    """
    The passive torque law's energy tank (robot_torque.hpp): the energy the null-space spring (and any
    torque compensation) may still give the arm. Each period the work those torques did is taken from it,
    the damping's dissipation and the robot friction model's dissipation estimate are put back. Its
    capacity is the kinetic energy of the self-motion at `speed` (1/2 lambda_max(Lambda_nu) speed^2, the
    step's self-motion speed bound by default); above it the rest is spilled. It starts full; the spring
    is scaled down so that the level stays above reserve * capacity.
    """
    def __init__(self, speed: typing.SupportsFloat | typing.SupportsIndex = 0.5, reserve: typing.SupportsFloat | typing.SupportsIndex = 0.01, friction_refill: bool = True) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def friction_refill(self) -> bool:
        """
        Refill by the robot's friction model's dissipation estimate.
        """
    @friction_refill.setter
    def friction_refill(self, arg1: bool) -> None:
        ...
    @property
    def reserve(self) -> float:
        """
        The level the spring leaves unused, as a fraction of the capacity.
        """
    @reserve.setter
    def reserve(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed(self) -> float:
        """
        The self-motion speed whose kinetic energy is the capacity, in [rad/s].
        """
    @speed.setter
    def speed(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class NullSpaceImpedance:
    """
    The robot's null-space joint impedance (robot_torque.hpp): stiffness K [Nm/rad] towards q_D, damping
    ratio zeta of every null-space mode, K_d [Nm/rad] of the damping law (= K unless K = 0). The paper's
    values are the defaults; RobotTorqueController, HandsOnSimulation and the trials read them from here.
    """
    def __init__(self, stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, damping_ratio: typing.SupportsFloat | typing.SupportsIndex = 0.1, damping_stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def damping_ratio(self) -> float:
        """
        zeta.
        """
    @damping_ratio.setter
    def damping_ratio(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def damping_stiffness(self) -> float:
        """
        K_d of the damping law, in [Nm/rad].
        """
    @damping_stiffness.setter
    def damping_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stiffness(self) -> float:
        """
        K, in [Nm/rad].
        """
    @stiffness.setter
    def stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HandsOnSimulation:
    """
    A hands-on trial in simulation: the "real" arm (rigid-body dynamics + joint friction), its torque
    controller (RobotTorqueController: torque_law "passive", gravity compensated, every null-space mode
    damped with ratio zeta, the null-space spring K (q_D - q) paid from an energy tank; or "paper",
    b + g compensated and N^T (K (q_D - q) - D qd) with D_i = 2 zeta sqrt(K_d A_ii); both with zero
    Cartesian stiffness and damping), a redundancy controller producing q_D (a RealtimeStep fed the
    measured tool pose each period, or a fixed target) and a hand pulling the tool through a
    spring-damper (translational K_h, D_h; tilt K_r, D_r, rotation about the tool axis free).
    
    HandsOnSimulation(robot, *, friction=None, step=None, fixed_target=None, null_stiffness=100 [Nm/rad],
    null_damping_ratio=0.1, null_damping_stiffness=100 [Nm/rad], hand_stiffness=300 [N/m],
    hand_damping=15 [N s/m], hand_tilt_stiffness=2 [Nm/rad], hand_tilt_damping=0.1 [Nm s/rad],
    dt=1e-3 [s], substeps=2, record_every=10, tool_axis=(0, 0, 1), self_motion_friction="off",
    tool_acceleration_compensation=False, stop_at_speed_limit=True, torque_law="passive", tank=EnergyTank(),
    plant_armature=None).
    self_motion_friction: the robot supplies the friction the arm's self-motion adds, its friction model
    being the plant's: "measured" (N qd), "commanded" (the step's self-motion velocity) or "off";
    tool_acceleration_compensation: it adds J^T (-Lambda dJ/dt qd) (robot_torque.hpp).
    stop_at_speed_limit: the robot's joint-speed monitor, as a real arm's safety stop: run() stops at the
    first period whose measured |qd_i| exceeds the robot's velocity limit of joint i (its 'stop_time').
    plant_armature: the drives' reflected inertia the plant carries, (n,) in [kg m^2]; None: the robot's
    own dynamics_armature (armature_scale x armature), the plant the controller assumes. A robot with
    armature_scale 0 and plant_armature=robot.armature is a controller that ignores the drives it turns.
    """
    DEFAULT_DT: typing.ClassVar[float] = 0.001
    DEFAULT_RECORD_EVERY: typing.ClassVar[int] = 10
    DEFAULT_TOOL_AXIS: typing.ClassVar[tuple] = (0.0, 0.0, 1.0)
    def __init__(self, robot: Robot, *, friction: FrictionModel | None = None, step: RealtimeStep | None = None, fixed_target: numpy.typing.ArrayLike | None = None, null_stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, null_damping_ratio: typing.SupportsFloat | typing.SupportsIndex = 0.1, null_damping_stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, hand_stiffness: typing.SupportsFloat | typing.SupportsIndex = 300.0, hand_damping: typing.SupportsFloat | typing.SupportsIndex = 15.0, hand_tilt_stiffness: typing.SupportsFloat | typing.SupportsIndex = 2.0, hand_tilt_damping: typing.SupportsFloat | typing.SupportsIndex = 0.1, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001, substeps: typing.SupportsInt | typing.SupportsIndex = 2, record_every: typing.SupportsInt | typing.SupportsIndex = 10, tool_axis: numpy.typing.ArrayLike = (0.0, 0.0, 1.0), self_motion_friction: str = 'off', tool_acceleration_compensation: bool = False, stop_at_speed_limit: bool = True, torque_law: str = 'passive', tank: EnergyTank = ..., plant_armature: numpy.typing.ArrayLike | None = None) -> None:
        ...
    def reset(self, q: numpy.typing.ArrayLike) -> None:
        """
        The arm at rest at q [rad] (the step reset there).
        """
    def run(self, hand_position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], hand_velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], normal: numpy.typing.ArrayLike) -> HandsOnRecord:
        """
        Moves the hand along the reference (one row per period, (N, 3) in [m] and [m/s]) keeping the tool axis along normal (unit, base frame). Returns a HandsOnRecord: its samples (the tool's pose and the hand's wrench per recorded period), the self-motion's speeds, the joint friction's power, the joint-speed stop, the energy tank and the plant's energy balance. Releases the GIL while it runs: meanwhile no other thread may use this HandsOnSimulation or its step.
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Arm q [rad].
        """
    @property
    def q_desired(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Last null-space target q_D [rad].
        """
    @property
    def qd(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Arm qd [rad/s].
        """
class RobotTorqueController:
    """
    The robot's own 1 kHz joint-torque law (zero Cartesian stiffness and damping, a joint impedance
    towards q_D in the dynamically consistent null space N of the tool), from the robot's model:
     - torque_law="passive": tau_cmd = g - Zbar^T D_nu Zbar qd + alpha N^T K (q_D - q): gravity
       compensated, every null-space mode damped with ratio zeta (D_nu = 2 zeta sqrt(K_d) Lambda_nu^1/2),
       the spring paid from an energy tank (EnergyTank; alpha in [0, 1]); it cannot add energy to the arm
       beyond the tank's.
     - torque_law="paper": tau_cmd = b + g + N^T (K (q_D - q) - D qd), D_i = 2 zeta sqrt(K_d A_ii).
    The torque is meant to be held for one control period (period [s], the tank's prediction); call
    torque() once per period. The same law drives HandsOnSimulation's arm.
    
    RobotTorqueController(robot, *, stiffness=100 [Nm/rad], damping_ratio=0.1, damping_stiffness=100 [Nm/rad],
    friction=None, self_motion_friction="off", tool_acceleration=False, torque_law="passive",
    tank=EnergyTank(), period=1e-3 [s]).
    """
    def __init__(self, robot: Robot, *, stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, damping_ratio: typing.SupportsFloat | typing.SupportsIndex = 0.1, damping_stiffness: typing.SupportsFloat | typing.SupportsIndex = 100.0, friction: FrictionModel | None = None, self_motion_friction: str = 'off', tool_acceleration: bool = False, torque_law: str = 'passive', tank: EnergyTank = ..., period: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> None:
        """
        friction: the robot's model of its joint friction (None: none) for self_motion_friction: tau += tau_f(qd_h + qd_s) - tau_f(qd_h), qd_s the measured ('measured') or the step's ('commanded') self-motion velocity, or 'off'; tool_acceleration: tau += J^T (-Lambda dJ/dt qd) (robot_torque.hpp).
        """
    def __repr__(self) -> str:
        ...
    def reset_tank(self) -> None:
        """
        The tank at its initial level, no previous period (where the arm starts).
        """
    def torque(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike, q_desired: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        tau_cmd (n,) in [Nm] at the measured q [rad], qd [rad/s] towards the null-space target q_desired [rad].
        """
    def torque_from_step(self, step: RealtimeStep, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], StepStatus]:
        """
        One control period as on the robot: the tool pose measured by the robot's model at q feeds the RealtimeStep (q as its measured q), whose q_desired is the target of tau_cmd. Returns (tau_cmd (n,) in [Nm], StepStatus).
        """
    @property
    def damping_ratio(self) -> float:
        """
        zeta.
        """
    @property
    def damping_stiffness(self) -> float:
        """
        K_d of the damping law, in [Nm/rad].
        """
    @property
    def damping_torque(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The passive law's damping torque -Zbar^T D_nu Zbar qd of the last torque() [Nm] (zero for the paper's).
        """
    @property
    def dof(self) -> int:
        """
        Number of joints (n).
        """
    @property
    def stiffness(self) -> float:
        """
        K, in [Nm/rad].
        """
    @property
    def tank(self) -> dict:
        """
        The passive law's energy tank since reset_tank(): {'initial_level', 'level', 'min_level', 'capacity' (at the last q), 'supplied' (net work of the spring and compensation on the arm), 'refilled_damping', 'refilled_friction', 'spilled' [J], 'scale' (alpha of the last period), 'scaled_periods'}.
        """
    @property
    def torque_law(self) -> str:
        """
        'passive' or 'paper'.
        """
class HandImpedance:
    """
    The simulated hand holding the tool: a spring-damper from the hand's reference to the tool point,
    w = [K_h (x_h - x) + D_h (v_h - v);  K_r (a x n) - D_r (w - (w.a) a)] with a the tool axis and n the
    target normal it is kept along (rotation about the tool axis is free). HandsOnSimulation's hand.
    
    HandImpedance(stiffness=300 [N/m], damping=15 [N s/m], tilt_stiffness=2 [Nm/rad], tilt_damping=0.1 [Nm s/rad]).
    """
    def __init__(self, stiffness: typing.SupportsFloat | typing.SupportsIndex = 300.0, damping: typing.SupportsFloat | typing.SupportsIndex = 15.0, tilt_stiffness: typing.SupportsFloat | typing.SupportsIndex = 2.0, tilt_damping: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def wrench(self, tool_position: numpy.typing.ArrayLike, tool_axis: numpy.typing.ArrayLike, tool_twist: numpy.typing.ArrayLike, hand_position: numpy.typing.ArrayLike, hand_velocity: numpy.typing.ArrayLike, normal: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        The hand's wrench on the tool point (6,) [N; Nm], base frame, from the tool position [m], its unit axis, its twist [m/s; rad/s], the hand's reference position [m] and velocity [m/s] and the target normal (unit).
        """
    @property
    def damping(self) -> float:
        """
        D_h, in [N s/m].
        """
    @damping.setter
    def damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stiffness(self) -> float:
        """
        K_h, in [N/m].
        """
    @stiffness.setter
    def stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tilt_damping(self) -> float:
        """
        D_r, in [Nm s/rad].
        """
    @tilt_damping.setter
    def tilt_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tilt_stiffness(self) -> float:
        """
        K_r, in [Nm/rad].
        """
    @tilt_stiffness.setter
    def tilt_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
def calibrate_descent(robot: Robot, measure: Measure, q0: numpy.typing.ArrayLike, kd: typing.SupportsFloat | typing.SupportsIndex = 10.0, timing: DescentTiming = ...) -> DescentCalibration:
    """
    Optimum of the measure along the self-motion from q0, its curvature there and kp = kd / (tau kappa). ValueError when there is no local minimum with curvature > 0.
    """
def calibrate_elbow_descent(robot: Robot, q0: numpy.typing.ArrayLike, elbow_joint: typing.SupportsInt | typing.SupportsIndex = -1, kd: typing.SupportsFloat | typing.SupportsIndex = 10.0, timing: DescentTiming = ...) -> DescentCalibration:
    """
    calibrate_descent() for ElbowUpStrategy's cost -z_elbow [m].
    """
def optimize_posture(robot: Robot, measure: Measure, q0: numpy.typing.ArrayLike, options: PostureOptimizationOptions = ...) -> PostureOptimizationResult:
    """
    Local optimum of the measure for the tool pose of q0 (docs/method.md eqs. 19-20). method simulation: the arm is simulated under the controller (22) with the active strategy while the real-time step holds the tool at the pose of q0, until it comes to rest (or max_time); method kinematic: steepest descent along the self-motion with pose correction. q0 in [rad], within the joint limits. Returns a PostureOptimizationResult. Releases the GIL while it runs: threads may optimise on one Robot and Measure in parallel.
    """
def pose_error(from_pose: numpy.typing.ArrayLike, to_pose: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The twist that carries from_pose onto to_pose (both 4x4 homogeneous transforms in the base frame)
    in unit time: (6,) = [p_to - p_from; rotation vector of R_to R_from^T], in [m] and [rad]. Exact
    down to rounding at any angle (the rotation angle by atan2 of sine and cosine, through the
    quaternion): a 1e-8 rad rotation reads 1e-8 rad, where an arccos of the trace reads 0.
    """
def project_to_pose(robot: Robot, target: numpy.typing.ArrayLike, q0: numpy.typing.ArrayLike, options: PoseProjectionOptions = ...) -> PoseProjectionResult:
    """
    q0 carried onto the tool pose `target` (4x4 homogeneous transform, base frame) by Newton steps
    along the (damped) minimum-norm inverse of the tool Jacobian: dq = J^T (J J^T + damping I)^-1 e,
    e = pose_error(tool pose, target) (with PoseConstraint.tool_axis, the position and the tool z axis
    only). q0 (dof entries, in [rad]) may lie outside the joint limits. Returns a PoseProjectionResult
    (its status says whether the pose was reached); ValueError for invalid options.
    """
DEFAULT_TORQUE_LAW: str = 'passive'
TORQUE_LAWS: tuple = ('passive', 'paper')
__version__: str = '0.1.0'
