"""Type stubs of natmotion._core, the C++ core of natmotion (pybind11). Units are SI throughout."""

from __future__ import annotations

import os
from typing import Dict, List, Mapping, Optional, Sequence, Tuple, Union, overload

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
    """Operational-space quantities of the tool point at one q (method.md eqs. 2-5); every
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
    ) -> Robot:
        """Load a robot from URDF text (ModelError, ValueError)."""
    @property
    def dof(self) -> int:
        """Number of movable joints on the chain (n)."""
    @property
    def name(self) -> str:
        """The URDF robot name."""
    @property
    def joint_names(self) -> List[str]:
        """Names of the chain's movable joints, base to tip (the order of q)."""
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
