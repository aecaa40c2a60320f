"""Type stubs of natmotion._core, the C++ core of natmotion (pybind11). Units are SI throughout."""

from __future__ import annotations

import os
from typing import Any, ClassVar, Dict, List, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

#: Any array-like of real numbers (list, tuple, numpy array of any real dtype and memory order).
_ArrayLike = npt.ArrayLike
_FloatArray = npt.NDArray[np.float64]

class ModelError(ValueError):
    """A problem with a robot description or with the options used to load it (malformed URDF,
    unknown or ambiguous links, ...)."""

class OperationalSpace:
    """Operational-space quantities of the tool point at one q (docs/method.md eqs. 2-5); every
    attribute returns a fresh copy."""

    @property
    def q(self) -> _FloatArray:
        """Configuration q, in [rad] (n,)."""
    @property
    def tool_pose(self) -> _FloatArray:
        """Tool frame in the base frame, 4x4 homogeneous transform (position in [m])."""
    @property
    def jacobian(self) -> _FloatArray:
        """J = [Jv; Jw] of the tool point in the base frame (6, n)."""
    @property
    def mass_matrix(self) -> _FloatArray:
        """A(q) (n, n), in [kg m^2]."""
    @property
    def lambda_v_inv(self) -> _FloatArray:
        """Lambda_v^-1 = Jv A^-1 Jv^T (3, 3), in [1/kg]."""
    @property
    def lambda_w_inv(self) -> _FloatArray:
        """Lambda_w^-1 = Jw A^-1 Jw^T (3, 3), in [1/(kg m^2)]."""
    @property
    def lambda_v(self) -> _FloatArray:
        """Tool mass matrix Lambda_v (3, 3), in [kg] (singularity-damped)."""
    @property
    def lambda_w(self) -> _FloatArray:
        """Tool rotational inertia Lambda_w (3, 3), in [kg m^2] (singularity-damped)."""
    @property
    def lambda_inv(self) -> _FloatArray:
        """Full Lambda^-1 = J A^-1 J^T (6, 6)."""
    @property
    def lambda_(self) -> _FloatArray:
        """Full 6x6 Lambda (singularity-damped)."""
    @property
    def jv_bar(self) -> _FloatArray:
        """Jv_bar = A^-1 Jv^T Lambda_v (n, 3)."""
    @property
    def jw_bar(self) -> _FloatArray:
        """Jw_bar = A^-1 Jw^T Lambda_w (n, 3)."""
    @property
    def j_bar(self) -> _FloatArray:
        """J_bar = A^-1 J^T Lambda (n, 6)."""
    @property
    def nullspace(self) -> _FloatArray:
        """N = I - J_bar J (n, n)."""
    @property
    def damped_v(self) -> bool:
        """True when Lambda_v is damped (near a singularity)."""
    @property
    def damped_w(self) -> bool:
        """True when Lambda_w is damped."""
    @property
    def damped(self) -> bool:
        """True when the full Lambda is damped."""
    def as_dict(self) -> Dict[str, _FloatArray]:
        """All arrays as a dict keyed by attribute name."""

class Robot:
    """A serial chain loaded from a URDF, with its own preallocated workspace (not thread-safe)."""

    @staticmethod
    def from_urdf(
        path: Union[str, bytes, os.PathLike[str]],
        base: Optional[str] = None,
        tip: Optional[str] = None,
        tool: Optional[_ArrayLike] = None,
        gravity: Optional[_ArrayLike] = None,
        locked: Optional[Mapping[str, float]] = None,
        strict: bool = True,
    ) -> Robot:
        """Load a robot from a URDF file (FileNotFoundError, ModelError, ValueError)."""
    @staticmethod
    def from_urdf_string(
        xml: str,
        base: Optional[str] = None,
        tip: Optional[str] = None,
        tool: Optional[_ArrayLike] = None,
        gravity: Optional[_ArrayLike] = None,
        locked: Optional[Mapping[str, float]] = None,
        strict: bool = True,
    ) -> Robot:
        """Load a robot from URDF text (ModelError, ValueError)."""
    @property
    def dof(self) -> int:
        """Number of coordinates (n): the movable chain joints that follow no other joint."""
    @property
    def name(self) -> str:
        """The URDF robot name."""
    @property
    def joint_names(self) -> List[str]:
        """Names of the coordinates' joints, base to tip (the order of q)."""
    @property
    def chain_joint_names(self) -> List[str]:
        """Every movable chain joint, base to tip: the coordinates and the mimic joints coupled to them."""
    @property
    def chain_coordinates(self) -> List[int]:
        """For each chain joint, the index in q of the coordinate it moves with."""
    @property
    def uncoupled_followers(self) -> List[str]:
        """Mimic joints off the chain whose leader is a coordinate: locked at their offset."""
    @property
    def base_link(self) -> str:
        """Base link of the chain."""
    @property
    def tip_link(self) -> str:
        """Tip link of the chain."""
    @property
    def lower_limits(self) -> _FloatArray:
        """Lower position limits (n,), in [rad]; -inf for continuous joints."""
    @property
    def upper_limits(self) -> _FloatArray:
        """Upper position limits (n,), in [rad]; +inf for continuous joints."""
    @property
    def velocity_limits(self) -> _FloatArray:
        """Velocity limits (n,), in [rad/s]; +inf where the URDF gives none."""
    @property
    def effort_limits(self) -> _FloatArray:
        """Effort limits (n,), in [Nm]; +inf where the URDF gives none."""
    @property
    def urdf_friction(self) -> _FloatArray:
        """URDF <dynamics friction> per joint, in [Nm]."""
    @property
    def urdf_damping(self) -> _FloatArray:
        """URDF <dynamics damping> per joint, in [Nm s/rad]."""
    @property
    def gravity(self) -> _FloatArray:
        """Gravity acceleration in the base frame (3,), in [m/s^2]."""
    @property
    def tool(self) -> _FloatArray:
        """Tool transform after the tip link, 4x4."""
    @property
    def moving_mass(self) -> float:
        """Total mass moved by the joints, in [kg]."""
    @property
    def lumped_links(self) -> List[str]:
        """Names of the off-chain links lumped into a chain link."""
    @property
    def block_singular_threshold(self) -> float:
        """Eigenvalue of Lambda_v^-1 / Lambda_w^-1 below which Lambda_v / Lambda_w are damped (default 1e-3)."""
    @block_singular_threshold.setter
    def block_singular_threshold(self, value: float) -> None: ...
    @property
    def full_singular_threshold(self) -> float:
        """Eigenvalue of the 6x6 Lambda^-1 below which Lambda, J_bar and N are damped (default 1e-6)."""
    @full_singular_threshold.setter
    def full_singular_threshold(self, value: float) -> None: ...
    def forward_kinematics(self, q: _ArrayLike) -> _FloatArray:
        """Tool frame in the base frame at q, 4x4."""
    def body_positions(self, q: _ArrayLike) -> _FloatArray:
        """Base origin, each moving body's frame origin and the tool point at q, (len(chain_joint_names) + 2, 3) in [m]."""
    def jacobian(self, q: _ArrayLike) -> _FloatArray:
        """J = [Jv; Jw] (6, n), linear rows first, base frame."""
    def mass_matrix(self, q: _ArrayLike) -> _FloatArray:
        """A(q) (n, n), in [kg m^2]."""
    def coriolis(self, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray:
        """b(q, qd) = C(q, qd) qd (n,), in [Nm]."""
    def gravity_torque(self, q: _ArrayLike) -> _FloatArray:
        """g(q) (n,), in [Nm]."""
    def operational_space(self, q: _ArrayLike) -> OperationalSpace:
        """Every operational-space quantity at q."""
    def mass_matrix_derivatives(self, q: _ArrayLike) -> _FloatArray:
        """(n, n, n) with [k] = dA/dq_k."""
    def jacobian_derivatives(self, q: _ArrayLike) -> _FloatArray:
        """(n, 6, n) with [k] = dJ/dq_k."""

class FrictionModel:
    """Joint friction law tau_f(qd), per joint (base class)."""

    @property
    def dof(self) -> int:
        """Number of joints the model has parameters for."""
    @overload
    def torque(self, qd: float, joint: int) -> float:
        """Friction torque in [Nm] at joint speeds qd in [rad/s]: qd of shape (..., dof), or any
        shape with joint=j (a float for a scalar qd)."""
    @overload
    def torque(self, qd: _ArrayLike, joint: Optional[int] = None) -> _FloatArray: ...
    @overload
    def slope(self, qd: float, joint: int) -> float:
        """d torque / d qd in [Nm s/rad]; shapes as for torque()."""
    @overload
    def slope(self, qd: _ArrayLike, joint: Optional[int] = None) -> _FloatArray: ...
    def describe(self) -> str:
        """One-line description with the parameters and units."""

class AtanFriction(FrictionModel):
    """tau = tau_max (2/pi) atan(beta qd); defaults tau_max = 1.5 Nm, beta = 100 s/rad."""

    DEFAULT_TAU_MAX: float
    DEFAULT_BETA: float
    @overload
    def __init__(self, dof: int, tau_max: _ArrayLike = 1.5, beta: _ArrayLike = 100.0) -> None: ...
    @overload
    def __init__(self, tau_max: _ArrayLike, beta: _ArrayLike = 100.0) -> None: ...
    @property
    def tau_max(self) -> _FloatArray:
        """Sliding torque per joint, in [Nm]."""
    @property
    def beta(self) -> _FloatArray:
        """Slope parameter per joint, in [s/rad]."""

class CoulombViscousFriction(FrictionModel):
    """tau = coulomb tanh(qd / smoothing) + viscous qd."""

    def __init__(
        self, coulomb: _ArrayLike, viscous: _ArrayLike, smoothing: float = 1e-3, *, dof: Optional[int] = None
    ) -> None: ...
    @staticmethod
    def from_robot(robot: Robot, smoothing: float = 1e-3) -> CoulombViscousFriction:
        """coulomb = robot.urdf_friction, viscous = robot.urdf_damping."""
    @property
    def coulomb(self) -> _FloatArray:
        """Coulomb torque per joint, in [Nm]."""
    @property
    def viscous(self) -> _FloatArray:
        """Viscous coefficient per joint, in [Nm s/rad]."""
    @property
    def smoothing(self) -> float:
        """Smoothing speed, in [rad/s]."""

class MeasureTerm:
    """One term of a posture measure; create it with a static factory."""

    DEFAULT_LINEAR_SPEED: float
    DEFAULT_ANGULAR_SPEED: float
    MAX_SPEED: float
    KINDS: Tuple[Dict[str, Any], ...]
    """Every kind, in Kind order: name, value, equation, value_unit, block ('linear', 'angular' or None),
    uses_friction, parameters (name -> default, lower, upper, unit)."""
    @staticmethod
    def mass(weight: float = 1.0) -> MeasureTerm:
        """-det(Lambda_v^-1), eq. (8), in [kg^-3]."""
    @staticmethod
    def inertia(weight: float = 1.0) -> MeasureTerm:
        """-det(Lambda_w^-1), eq. (8) on Lambda_w, in [(kg m^2)^-3]."""
    @staticmethod
    def directional_mass(u: _ArrayLike, exponent: int = 1, weight: float = 1.0) -> MeasureTerm:
        """(u^T Lambda_v^-1 u)^exponent, eqs. (10)-(12)."""
    @staticmethod
    def directional_inertia(u: _ArrayLike, exponent: int = 1, weight: float = 1.0) -> MeasureTerm:
        """(u^T Lambda_w^-1 u)^exponent, eqs. (10)-(12)."""
    @staticmethod
    def friction_force(speed: float = 0.05, weight: float = 1.0) -> MeasureTerm:
        """Eq. (15), in [N^2]; speed in [m/s]."""
    @staticmethod
    def friction_torque(speed: float = 0.05, weight: float = 1.0) -> MeasureTerm:
        """Eq. (16), in [(Nm)^2]; speed in [rad/s]."""
    @staticmethod
    def directional_friction_force(u: _ArrayLike, speed: float = 0.05, weight: float = 1.0) -> MeasureTerm:
        """Eqs. (13)-(14), in [N^2]; speed in [m/s]."""
    @staticmethod
    def directional_friction_torque(u: _ArrayLike, speed: float = 0.05, weight: float = 1.0) -> MeasureTerm:
        """Eqs. (13)-(14), in [(Nm)^2]; speed in [rad/s]."""
    @staticmethod
    def joint_limits(margin: float = 0.1, weight: float = 1.0) -> MeasureTerm:
        """Joint-limit barrier (dimensionless); margin is a fraction of each range, in (0, 0.5]."""
    @property
    def kind(self) -> str:
        """The term's kind (the factory's name)."""
    @property
    def name(self) -> str:
        """Same as kind."""
    @property
    def weight(self) -> float: ...
    @property
    def scale(self) -> float: ...
    @property
    def direction(self) -> _FloatArray: ...
    @property
    def exponent(self) -> int: ...
    @property
    def speed(self) -> float: ...
    @property
    def margin(self) -> float: ...
    @property
    def uses_friction(self) -> bool: ...

class Measure:
    """c(q) = sum_t weight_t * value_t(q) / scale_t, to be minimised, with its exact gradient."""

    def __init__(
        self,
        robot: Robot,
        terms: Union[MeasureTerm, Sequence[MeasureTerm]],
        friction: Optional[FrictionModel] = None,
    ) -> None: ...
    def value(self, q: _ArrayLike) -> float:
        """c(q)."""
    def value_and_gradient(self, q: _ArrayLike) -> Tuple[float, _FloatArray]:
        """(c(q), dc/dq)."""
    def gradient(self, q: _ArrayLike) -> _FloatArray:
        """dc/dq (n,)."""
    def term_values(self, q: _ArrayLike) -> _FloatArray:
        """Raw value of each term at q."""
    def normalize_at(self, q: _ArrayLike) -> None:
        """Set every term's scale to |value_t(q)|."""
    @property
    def terms(self) -> List[MeasureTerm]:
        """Copies of the terms, with their current scales."""
    @property
    def friction(self) -> Optional[FrictionModel]:
        """The FrictionModel, or None."""
    @property
    def robot(self) -> Robot:
        """The Robot the measure evaluates on."""

# --- control: strategies, tasks, controller, simulation, the 1 ms step ---------------------------

class SentisGains:
    """Gains of Sentis' velocity-saturated gradient descent, eq. (20); validated on assignment."""

    def __init__(self, kp: float = 50.0, kd: float = 10.0, w_max: float = 10.0) -> None: ...
    @property
    def kp(self) -> float:
        """Spring gain on the measure gradient (> 0)."""
    @kp.setter
    def kp(self, value: float) -> None: ...
    @property
    def kd(self) -> float:
        """Damping gain, in [Nm s/rad] (> 0)."""
    @kd.setter
    def kd(self, value: float) -> None: ...
    @property
    def w_max(self) -> float:
        """Largest desired joint speed, in [rad/s] (> 0)."""
    @w_max.setter
    def w_max(self, value: float) -> None: ...

class GradientTiming:
    """When the active strategy evaluates the measure gradient within one control period."""

    zero_order_hold: ClassVar[GradientTiming]
    every_stage: ClassVar[GradientTiming]
    __members__: ClassVar[Dict[str, GradientTiming]]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class RedundancyStrategy:
    """Base class of the redundancy strategies (the posture torque F_p, eqs. 20-22)."""

    @property
    def name(self) -> str:
        """'active', 'fixed_posture', 'elbow_up' or 'damped'."""

class ActiveStrategy(RedundancyStrategy):
    """Gradient descent (20) on a posture measure; keeps a copy of the measure."""

    def __init__(
        self,
        robot: Robot,
        measure: Measure,
        gains: SentisGains = ...,
        timing: GradientTiming = GradientTiming.zero_order_hold,
    ) -> None: ...
    @property
    def measure(self) -> Measure:
        """A copy of the measure the strategy descends."""
    @property
    def robot(self) -> Robot:
        """The Robot the strategy was made for."""
    @property
    def gains(self) -> SentisGains:
        """The SentisGains (a copy)."""
    @property
    def timing(self) -> GradientTiming: ...
    @property
    def last_value(self) -> float:
        """Measure value at the last gradient evaluation."""
    @property
    def last_gradient(self) -> _FloatArray:
        """Measure gradient (n,) at the last evaluation, per [rad]."""

class FixedPostureStrategy(RedundancyStrategy):
    """Null-space joint PD towards q*: F_p = K (q* - q) - D qd, D_i = 2 zeta sqrt(K A_ii)."""

    def __init__(self, target: _ArrayLike, stiffness: float = 100.0, damping_ratio: float = 0.1) -> None: ...
    @property
    def target(self) -> _FloatArray:
        """The posture q* (n,), in [rad]."""

class ElbowUpStrategy(RedundancyStrategy):
    """Gradient descent (20) on c = -z_elbow(q): keeps the elbow high."""

    def __init__(self, robot: Robot, gains: SentisGains = ..., elbow_joint: int = -1) -> None: ...
    @property
    def elbow_joint(self) -> int:
        """Index of the elbow joint."""
    @property
    def elbow_height(self) -> float:
        """Height of the elbow above the base origin at the last evaluation, in [m]."""

class DampedStrategy(RedundancyStrategy):
    """Damping of the redundancy: F_p = -D qd, D_i = 2 zeta sqrt(K A_ii)."""

    def __init__(self, reference_stiffness: float = 100.0, damping_ratio: float = 0.7) -> None: ...

class Task:
    """Base class of the tasks of a NullSpaceController."""

    @property
    def dimension(self) -> int:
        """Rows of the task Jacobian."""
    @property
    def name(self) -> str:
        """'tool' or 'posture:<strategy name>'."""

class ToolTask(Task):
    """Task 1 of (22): dynamic compensation at the tool point, optional impedance (off by default)."""

    def __init__(self) -> None: ...
    def set_impedance(self, stiffness: float, damping: float) -> None:
        """Gains Kp in [1/s^2] and Kd in [1/s] (>= 0; they multiply Lambda)."""
    def set_target(self, pose: _ArrayLike, twist: Optional[_ArrayLike] = None) -> None:
        """Impedance target: 4x4 pose in the base frame, twist [v; w] in [m/s; rad/s] (None: zero)."""

class PostureTask(Task):
    """Task 2 of (22): joint-space posture, F = F_p + b + g with F_p from a strategy."""

    def __init__(self, dof: int, strategy: RedundancyStrategy) -> None: ...
    @property
    def strategy(self) -> RedundancyStrategy: ...
    @property
    def posture_force(self) -> _FloatArray:
        """F_p of the last evaluation, before projection (n,), in [Nm]."""

class NullSpaceController:
    """Recursive dynamically consistent null-space control, eqs. (21)-(22)."""

    def __init__(self, robot: Robot, tasks: Sequence[Task], singular_threshold: float = 1e-6) -> None: ...
    @staticmethod
    def two_task(robot: Robot, strategy: RedundancyStrategy) -> NullSpaceController:
        """The paper's controller (22): [ToolTask(), PostureTask(robot.dof, strategy)]."""
    def compute(self, q: _ArrayLike, qd: _ArrayLike, begin_step: bool = True) -> _FloatArray:
        """Joint torque Gamma(q, qd) (n,), in [Nm]."""
    def begin_step(self, q: _ArrayLike, qd: _ArrayLike) -> None:
        """Start a control period at (q, qd) (zero-order-hold gradients)."""
    @property
    def torque(self) -> _FloatArray:
        """Gamma of the last evaluation (n,), in [Nm]."""
    def task_torque(self, k: int) -> _FloatArray:
        """Projected torque of task k alone (n,), in [Nm]."""
    def nullspace_after(self, k: int) -> _FloatArray:
        """N_prec after task k (n, n)."""
    @property
    def tasks(self) -> List[Task]:
        """The tasks, highest priority first."""
    @property
    def robot(self) -> Robot: ...
    @property
    def dof(self) -> int: ...

class Simulation:
    """Forward simulation of the arm under a null-space controller (Dormand-Prince 5, fixed step)."""

    def __init__(
        self,
        robot: Robot,
        controller: NullSpaceController,
        friction: Optional[FrictionModel] = None,
        dt: float = 1e-3,
        substeps: int = 1,
    ) -> None: ...
    def reset(self, q: _ArrayLike, qd: Optional[_ArrayLike] = None) -> None:
        """Set the state (qd None: at rest); time restarts at 0."""
    def step(self) -> None:
        """Advance one control period."""
    def run(self, steps: int) -> None:
        """Advance `steps` control periods in one C++ loop."""
    def set_tool_wrench(self, wrench: _ArrayLike) -> None:
        """External wrench on the tool point, base frame, [N; Nm] (6,)."""
    @property
    def q(self) -> _FloatArray:
        """Joint angles (n,), in [rad]."""
    @property
    def qd(self) -> _FloatArray:
        """Joint speeds (n,), in [rad/s]."""
    @property
    def time(self) -> float:
        """Simulated time since reset(), in [s]."""
    @property
    def evaluations(self) -> int:
        """Number of right-hand-side evaluations so far."""
    @property
    def dt(self) -> float:
        """Control period, in [s]."""
    @property
    def substeps(self) -> int: ...
    @property
    def controller(self) -> NullSpaceController: ...

class SelfMotionLimits:
    """Bounds on the self-motion a RealtimeStep commands; > 0 each, inf switches one off."""

    def __init__(self, *, joint_speed: float = 0.5, link_speed: float = 0.25, joint_acceleration: float = 2.0) -> None: ...
    joint_speed: float
    """|qd_s| (Euclidean norm over the joints), in [rad/s]."""
    link_speed: float
    """Speed of every link frame origin due to qd_s, in [m/s]."""
    joint_acceleration: float
    """Change of qd_s per second, in [rad/s^2]."""
    @staticmethod
    def unbounded() -> SelfMotionLimits: ...

class DescentTiming:
    """How calibrate_descent() sets kp = kd / (tau kappa)."""

    def __init__(
        self, *, time_constant: float = 2.0, probe_step: float = 0.02, search_step: float = 0.05, max_search_steps: int = 400
    ) -> None: ...
    time_constant: float
    """tau, in [s]."""
    probe_step: float
    search_step: float
    @property
    def max_search_steps(self) -> int: ...

class DescentCalibration:
    """Result of calibrate_descent()."""

    @property
    def q_optimum(self) -> npt.NDArray[np.float64]: ...
    @property
    def distance(self) -> float: ...
    @property
    def curvature(self) -> float: ...
    @property
    def kp(self) -> float: ...
    @property
    def at_joint_limit(self) -> bool: ...

def calibrate_descent(
    robot: Robot, measure: Measure, q0: npt.ArrayLike, kd: float = 10.0, timing: DescentTiming = ...
) -> DescentCalibration: ...
def calibrate_elbow_descent(
    robot: Robot, q0: npt.ArrayLike, elbow_joint: int = -1, kd: float = 10.0, timing: DescentTiming = ...
) -> DescentCalibration: ...

class StepOptions:
    """Options of the real-time step; validated on construction and assignment."""

    def __init__(
        self,
        *,
        max_position_jump: float = 0.005,
        max_rotation_jump: float = 0.05,
        quaternion_tolerance: float = 1e-3,
        limit_tolerance: float = 1e-6,
        projection_iterations: int = 4,
        projection_tolerance: float = 1e-10,
        resync_tolerance: float = 1e-3,
        self_motion: Optional[SelfMotionLimits] = None,
    ) -> None: ...
    max_position_jump: float
    """Largest accepted tool displacement in one step, in [m]."""
    max_rotation_jump: float
    """Largest accepted tool rotation in one step, in [rad]."""
    quaternion_tolerance: float
    """Accepted | |quaternion| - 1 |, in (0, 1)."""
    limit_tolerance: float
    """A measured q may exceed a joint limit by this much, in [rad]."""
    projection_iterations: int
    """Newton steps onto the measured pose at most."""
    projection_tolerance: float
    """Projection stops below this pose error, in [m] and [rad]."""
    resync_tolerance: float
    """Pose agreement needed for a measured q to resync, in [m] and [rad]."""
    self_motion: SelfMotionLimits
    """Bounds on the commanded self-motion (edited in place)."""

class ActiveStepOptions:
    """What the default 'active' step is made of; the defaults are defined once in C++
    (natmotion/make_step.hpp) and read by natmotion.controllers.make_step."""

    def __init__(self) -> None: ...
    mass_weight: float
    """Weight of the mass term (8) (default 0.5)."""
    friction_weight: float
    """Weight of the friction force term (15) (default 0.5)."""
    speed: float
    """Potential tool speed s of (15), in [m/s] (default 0.05)."""
    tau_max: float
    """Friction (23) sliding torque, in [Nm] (default 1.5)."""
    beta: float
    """Friction (23) slope, in [s/rad] (default 100)."""
    joint_limit_margin: float
    """The barrier starts this fraction of each joint's range from a limit (default 0.1)."""
    joint_limit_weight: float
    """Weight of the joint-limit barrier (default 1)."""
    gains: SentisGains
    """SentisGains of the descent (20)."""
    timing: GradientTiming
    """GradientTiming of the gradient (default zero_order_hold)."""
    step: StepOptions
    """StepOptions of the RealtimeStep."""
    time_constant: float
    """Time constant tau of the descent, in [s] (default 2): > 0 sets kp from it and w_max = inf; 0: the gains as given."""
    def terms(self) -> List[MeasureTerm]:
        """The MeasureTerms of the default measure (scales 1; Measure.normalize_at(q0) sets them)."""

class StepStatus:
    """Result of RealtimeStep.step(); str(status) is its name."""

    ok: ClassVar[StepStatus]
    not_initialized: ClassVar[StepStatus]
    invalid_pose: ClassVar[StepStatus]
    non_unit_quaternion: ClassVar[StepStatus]
    pose_jump: ClassVar[StepStatus]
    invalid_configuration: ClassVar[StepStatus]
    configuration_out_of_limits: ClassVar[StepStatus]
    projection_failed: ClassVar[StepStatus]
    simulation_diverged: ClassVar[StepStatus]
    joint_limit_reached: ClassVar[StepStatus]
    __members__: ClassVar[Dict[str, StepStatus]]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class RealtimeStep:
    """The 1 ms step of Fig. 7; step() reports bad input by its StepStatus and never raises on values."""

    def __init__(self, simulation: Simulation, options: StepOptions = ...) -> None: ...
    def reset(self, q: _ArrayLike) -> None:
        """Start (or restart) at q in [rad], at rest."""
    def step(
        self, position: _ArrayLike, quaternion_wxyz: _ArrayLike, measured_q: Optional[_ArrayLike] = None
    ) -> StepStatus:
        """One control period: measured tool position [m] (3,), quaternion (w, x, y, z) (4,),
        optional measured q [rad] (n,)."""
    @property
    def q_desired(self) -> _FloatArray:
        """Joint target (n,), in [rad]: the last valid simulated q."""
    @property
    def q(self) -> _FloatArray:
        """Simulated joint angles (n,), in [rad]."""
    @property
    def qd(self) -> _FloatArray:
        """Simulated joint speeds (n,), in [rad/s]."""
    @property
    def position_error(self) -> float:
        """Simulated tool distance from the pose after the last accepted step, in [m]."""
    @property
    def rotation_error(self) -> float:
        """Simulated tool rotation from the pose after the last accepted step, in [rad]."""
    @property
    def limited(self) -> bool:
        """True when the last step's self-motion was dropped at a joint limit."""
    @property
    def self_motion_velocity(self) -> npt.NDArray[np.float64]:
        """Self-motion velocity qd_s of the last accepted step, after the bounds, in [rad/s]."""
    @property
    def self_motion_link_speed(self) -> float:
        """Largest link frame origin speed due to the last step's self-motion, in [m/s]."""
    @property
    def self_motion_bounded(self) -> bool:
        """True when the last step's self-motion was scaled down by a bound."""
    @property
    def initialized(self) -> bool: ...
    @property
    def simulation(self) -> Simulation: ...
    @property
    def options(self) -> StepOptions:
        """The StepOptions (a copy)."""
    @property
    def dof(self) -> int: ...

class PostureOptimizationMethod:
    """simulation (controller (22) in simulation) or kinematic (projected gradient with pose correction)."""

    simulation: ClassVar[PostureOptimizationMethod]
    kinematic: ClassVar[PostureOptimizationMethod]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class PostureOptimizationStatus:
    """Why optimize_posture() stopped; str(status) is its name."""

    converged: ClassVar[PostureOptimizationStatus]
    stationary: ClassVar[PostureOptimizationStatus]
    no_descent: ClassVar[PostureOptimizationStatus]
    joint_limit: ClassVar[PostureOptimizationStatus]
    step_rejected: ClassVar[PostureOptimizationStatus]
    time_limit: ClassVar[PostureOptimizationStatus]
    iteration_limit: ClassVar[PostureOptimizationStatus]
    not_finite: ClassVar[PostureOptimizationStatus]
    __members__: ClassVar[Dict[str, PostureOptimizationStatus]]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class PostureOptimizationOptions:
    """Options of optimize_posture(), as keywords; validated on construction and by optimize_posture()."""

    def __init__(self, **fields: Any) -> None: ...
    method: PostureOptimizationMethod
    respect_joint_limits: bool
    limit_margin: float
    """A joint this close to a limit counts as stopped at it, in [rad]."""
    gains: SentisGains
    timing: GradientTiming
    dt: float
    """Control period, in [s]."""
    max_time: float
    """Give up after this much simulated time, in [s]."""
    speed_tolerance: float
    """At rest when |N qd| stays below this, in [rad/s] ..."""
    settle_time: float
    """... for this long, in [s] ..."""
    rest_gradient_tolerance: float
    """... and converged when |N grad c| also stays below this, in [units of c per rad] (inf: no test)."""
    initial_step: float
    """Kinematic method: first step length, in [rad]."""
    max_step: float
    """Kinematic method: longest step, in [rad]."""
    min_step: float
    """Kinematic method: no decrease at this step length: status no_descent, in [rad]."""
    gradient_tolerance: float
    """Kinematic method: converged when |N grad c| is below this."""
    max_iterations: int
    """Kinematic method: descent steps tried before giving up."""

class PostureOptimizationResult:
    """Result of optimize_posture(), and why it stopped (status)."""

    @property
    def status(self) -> PostureOptimizationStatus: ...
    @property
    def step_status(self) -> StepStatus:
        """The StepStatus of the rejected step when status is step_rejected (ok otherwise)."""
    @property
    def gradient_norm(self) -> float:
        """|N grad c| at q, in [units of c per rad]."""
    @property
    def q(self) -> _FloatArray:
        """Final configuration (n,), in [rad]."""
    @property
    def value(self) -> float: ...
    @property
    def initial_value(self) -> float: ...
    @property
    def time(self) -> float:
        """Simulated time used, in [s]."""
    @property
    def iterations(self) -> int:
        """Control steps (simulation) or descent steps tried (kinematic)."""
    @property
    def converged(self) -> bool:
        """Ended at rest (converged, stationary, no_descent or joint_limit)."""
    @property
    def at_joint_limit(self) -> bool: ...
    @property
    def tool_position_error(self) -> float:
        """In [m]."""
    @property
    def tool_rotation_error(self) -> float:
        """In [rad]."""

def optimize_posture(
    robot: Robot, measure: Measure, q0: _ArrayLike, options: PostureOptimizationOptions = ...
) -> PostureOptimizationResult:
    """Local optimum of the measure for the tool pose of q0 (eqs. 19-20)."""

def pose_error(from_pose: _ArrayLike, to_pose: _ArrayLike) -> _FloatArray:
    """The twist carrying from_pose onto to_pose (4x4, base frame) in unit time, (6,): [p_to - p_from;
    rotation vector of R_to R_from^T], in [m] and [rad]; exact down to rounding at any angle."""

class PoseConstraint:
    """Which part of the target pose project_to_pose reaches: full_pose, or tool_axis (position and
    the tool z axis; the rotation about it free)."""

    full_pose: ClassVar[PoseConstraint]
    tool_axis: ClassVar[PoseConstraint]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class JointLimitHandling:
    """What project_to_pose does with the joint limits: ignore, clamp (after every step) or reject."""

    ignore: ClassVar[JointLimitHandling]
    clamp: ClassVar[JointLimitHandling]
    reject: ClassVar[JointLimitHandling]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class PoseProjectionStatus:
    """How project_to_pose ended."""

    converged: ClassVar[PoseProjectionStatus]
    not_converged: ClassVar[PoseProjectionStatus]
    singular: ClassVar[PoseProjectionStatus]
    outside_joint_limits: ClassVar[PoseProjectionStatus]
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class PoseProjectionOptions:
    """Options of project_to_pose(), as keywords; validated by the core (validate())."""

    def __init__(self, **fields: Any) -> None: ...
    constraint: PoseConstraint
    joint_limits: JointLimitHandling
    limit_tolerance: float
    damping: float
    tolerance: float
    acceptance: float
    max_iterations: int
    def validate(self) -> None:
        """ValueError naming the field, its value and the bound when an option is out of range."""

class PoseProjectionResult:
    """Result of project_to_pose()."""

    @property
    def status(self) -> PoseProjectionStatus: ...
    @property
    def converged(self) -> bool: ...
    @property
    def q(self) -> _FloatArray:
        """The projected configuration (n,), in [rad]."""
    @property
    def position_error(self) -> float:
        """In [m]."""
    @property
    def rotation_error(self) -> float:
        """In [rad]."""
    @property
    def iterations(self) -> int: ...

def project_to_pose(
    robot: Robot, target: _ArrayLike, q0: _ArrayLike, options: PoseProjectionOptions = ...
) -> PoseProjectionResult:
    """q0 carried onto the tool pose target (4x4, base frame) by Newton steps along the (damped)
    minimum-norm inverse of the tool Jacobian."""

class HandsOnSimulation:
    """A hands-on trial in simulation: arm, torque controller, redundancy controller, hand."""

    def __init__(
        self,
        robot: Robot,
        *,
        friction: Optional[FrictionModel] = None,
        step: Optional[RealtimeStep] = None,
        fixed_target: Optional[_ArrayLike] = None,
        null_stiffness: float = 100.0,
        null_damping_ratio: float = 0.1,
        null_damping_stiffness: float = 100.0,
        hand_stiffness: float = 300.0,
        hand_damping: float = 15.0,
        hand_tilt_stiffness: float = 2.0,
        hand_tilt_damping: float = 0.1,
        dt: float = 1e-3,
        substeps: int = 2,
        record_every: int = 10,
        tool_axis: _ArrayLike = (0.0, 0.0, 1.0),
        self_motion_friction: str = "off",
        tool_acceleration_compensation: bool = False,
    ) -> None: ...
    def reset(self, q: _ArrayLike) -> None: ...
    def run(self, hand_position: _ArrayLike, hand_velocity: _ArrayLike, normal: _ArrayLike) -> Dict[str, Any]:
        """samples (M, 14): t, p(3), quaternion wxyz, force(3), torque(3); rejected_steps; limited_steps; max_tool_speed [m/s]; mean_joint_speed [rad/s]."""
    @property
    def q(self) -> _FloatArray: ...
    @property
    def qd(self) -> _FloatArray: ...
    @property
    def q_desired(self) -> _FloatArray: ...

class RobotTorqueController:
    """The robot's 1 kHz torque law tau_cmd = b + g + N^T (K (q_D - q) - D qd), D_i = 2 zeta sqrt(K_d A_ii)."""

    def __init__(
        self,
        robot: Robot,
        *,
        stiffness: float = 100.0,
        damping_ratio: float = 0.1,
        damping_stiffness: float = 100.0,
        friction: Optional[FrictionModel] = None,
        self_motion_friction: str = "off",
        tool_acceleration: bool = False,
    ) -> None: ...
    def torque(self, q: _ArrayLike, qd: _ArrayLike, q_desired: _ArrayLike) -> _FloatArray:
        """tau_cmd (n,) [Nm] at the measured q [rad], qd [rad/s] towards q_desired [rad]."""
    def torque_from_step(self, step: RealtimeStep, q: _ArrayLike, qd: _ArrayLike) -> Tuple[_FloatArray, StepStatus]:
        """One period: the pose of the robot's model at q feeds step; returns (tau_cmd towards its q_desired, status)."""
    @property
    def stiffness(self) -> float: ...
    @property
    def damping_ratio(self) -> float: ...
    @property
    def damping_stiffness(self) -> float: ...
    @property
    def dof(self) -> int: ...

class HandImpedance:
    """The simulated hand: a spring-damper from its reference to the tool point (tilt about the tool axis free)."""

    stiffness: float
    damping: float
    tilt_stiffness: float
    tilt_damping: float
    def __init__(
        self, stiffness: float = 300.0, damping: float = 15.0, tilt_stiffness: float = 2.0, tilt_damping: float = 0.1
    ) -> None: ...
    def wrench(
        self,
        tool_position: _ArrayLike,
        tool_axis: _ArrayLike,
        tool_twist: _ArrayLike,
        hand_position: _ArrayLike,
        hand_velocity: _ArrayLike,
        normal: _ArrayLike,
    ) -> _FloatArray:
        """The hand's wrench on the tool point (6,) [N; Nm], base frame."""
