"""Ready-made real-time steps (Fig. 7 of Petersen et al. 2015): make_step() builds the measure,
the redundancy strategy, the paper's two-task null-space controller (22), the simulation and the
1 ms RealtimeStep for a robot, as the C++ tests do. pose_to_step_input() turns a 4x4 tool pose
into the (position, quaternion_wxyz) pair that RealtimeStep.step() takes. Units are SI.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._core import (
    ActiveStepOptions,
    ActiveStrategy,
    AtanFriction,
    DampedStrategy,
    DescentTiming,
    ElbowUpStrategy,
    FixedPostureStrategy,
    GradientTiming,
    Measure,
    NullSpaceController,
    PostureOptimizationOptions,
    RealtimeStep,
    RedundancyStrategy,
    Robot,
    SelfMotionLimits,
    SentisGains,
    Simulation,
    StepOptions,
    calibrate_descent,
    calibrate_elbow_descent,
    optimize_posture,
)

#: Names accepted by make_step(strategy=...).
STRATEGIES = ("active", "fixed_posture", "elbow_up", "damped")
#: The descent strategies, whose spring gain kp make_step() sets from a time constant.
DESCENT_STRATEGIES = ("active", "elbow_up")
_STEP_FIELDS = (
    "max_position_jump",
    "max_rotation_jump",
    "quaternion_tolerance",
    "limit_tolerance",
    "projection_iterations",
    "projection_tolerance",
    "resync_tolerance",
)
#: Default time constant of the descent, in [s] (C++ DescentTiming; reasons in descent_timing.hpp).
DEFAULT_TIME_CONSTANT = ActiveStepOptions().time_constant  # the C++ factory's default (make_step.hpp)

#: The defaults of the active step, defined once in C++ (natmotion/control/make_step.hpp, make_active_step).
DEFAULTS = ActiveStepOptions()
DEFAULT_WEIGHTS = (DEFAULTS.mass_weight, DEFAULTS.friction_weight)

_TIMINGS = {
    "zoh": GradientTiming.zero_order_hold,
    "zero_order_hold": GradientTiming.zero_order_hold,
    "every_stage": GradientTiming.every_stage,
}


def gradient_timing(timing: Union[str, GradientTiming]) -> GradientTiming:
    """GradientTiming from "zoh" (or "zero_order_hold"), "every_stage", or a GradientTiming."""
    if isinstance(timing, GradientTiming):
        return timing
    if isinstance(timing, str) and timing in _TIMINGS:
        return _TIMINGS[timing]
    raise ValueError(f"timing must be 'zoh', 'zero_order_hold' or 'every_stage', got {timing!r}")


def default_active_measure(
    robot: Robot,
    q0: npt.ArrayLike,
    weights: Sequence[float] = DEFAULT_WEIGHTS,
    beta: float = DEFAULTS.beta,
    tau_max: float = DEFAULTS.tau_max,
    speed: float = DEFAULTS.speed,
) -> Measure:
    """The default measure of the active strategy (C++: natmotion::default_active_measure):
    weights[0] * mass (8) + weights[1] * friction_force(speed) (15), each normalised at q0
    (Measure.normalize_at), plus the joint-limit barrier (ActiveStepOptions: margin 0.1, weight 1).

    The friction is the smoothed Coulomb law (23) on every joint, tau_max in [Nm] and beta in
    [s/rad]; speed is the potential tool speed in [m/s] (docs/method.md).
    """
    w = _weights(weights)
    q0 = _configuration(robot, q0, "q0")
    options = ActiveStepOptions()
    options.mass_weight, options.friction_weight, options.speed = w[0], w[1], speed
    measure = Measure(robot, options.terms(), AtanFriction(robot.dof, tau_max=tau_max, beta=beta))
    measure.normalize_at(q0)
    return measure


def make_strategy(
    robot: Robot,
    strategy: str,
    q0: npt.ArrayLike,
    weights: Sequence[float] = DEFAULT_WEIGHTS,
    beta: float = DEFAULTS.beta,
    tau_max: float = DEFAULTS.tau_max,
    speed: float = DEFAULTS.speed,
    target: Optional[npt.ArrayLike] = None,
    timing: Union[str, GradientTiming] = "zoh",
    gains: Optional[SentisGains] = None,
    time_constant: Optional[float] = DEFAULT_TIME_CONSTANT,
) -> RedundancyStrategy:
    """The redundancy strategy `strategy` (one of STRATEGIES) for make_step(); see there."""
    q0 = _configuration(robot, q0, "q0")
    if not isinstance(strategy, str) or strategy not in STRATEGIES:
        raise ValueError(f"strategy must be one of {', '.join(STRATEGIES)} (or a RedundancyStrategy), got {strategy!r}")
    if target is not None and strategy != "fixed_posture":
        raise ValueError(f"target is only used by the fixed_posture strategy, not by {strategy}")
    calibrate = time_constant is not None and gains is None  # explicit gains are used as they are
    gains = SentisGains() if gains is None else gains
    how = gradient_timing(timing)
    if strategy == "damped":
        return DampedStrategy()
    if strategy == "elbow_up":
        if calibrate:
            gains = descent_gains(robot, "elbow_up", q0, time_constant, gains)
        return ElbowUpStrategy(robot, gains)
    if strategy == "active":
        measure = default_active_measure(robot, q0, weights, beta, tau_max, speed)
        if calibrate:
            gains = descent_gains(robot, measure, q0, time_constant, gains)
        return ActiveStrategy(robot, measure, gains, how)
    # fixed_posture: q* given, or the local optimum of the active measure for the tool pose of q0.
    if target is None:
        measure = default_active_measure(robot, q0, weights, beta, tau_max, speed)
        target = optimize_posture(robot, measure, q0, PostureOptimizationOptions(gains=gains, timing=how)).q
    return FixedPostureStrategy(target)


def descent_gains(
    robot: Robot,
    cost: Union[Measure, str],
    q0: npt.ArrayLike,
    time_constant: float = DEFAULT_TIME_CONSTANT,
    gains: Optional[SentisGains] = None,
) -> SentisGains:
    """``gains`` (default SentisGains()) with the kp for which the descent on ``cost`` (a Measure, or
    "elbow_up" for ElbowUpStrategy's -z_elbow) from q0 settles onto the optimum along the self-motion
    with time constant tau = ``time_constant`` [s] (calibrate_descent), and w_max = inf: no saturation
    of the unprojected w_des (20), whose range-space part would slow the descent; the step's
    SelfMotionLimits bound the self-motion instead."""
    if (
        isinstance(time_constant, bool)
        or not isinstance(time_constant, (int, float))
        or not (math.isfinite(time_constant) and time_constant > 0)
    ):
        raise ValueError(f"time_constant must be a finite number > 0 (in s), got {time_constant!r}")
    base = SentisGains() if gains is None else gains
    timing = DescentTiming(time_constant=float(time_constant))
    if isinstance(cost, str):
        if cost != "elbow_up":
            raise ValueError(f"cost must be a Measure or 'elbow_up', got {cost!r}")
        calibration = calibrate_elbow_descent(robot, q0, kd=base.kd, timing=timing)
    else:
        calibration = calibrate_descent(robot, cost, q0, kd=base.kd, timing=timing)
    # No saturation of the unprojected w_des: the step's SelfMotionLimits bound the self-motion itself.
    return SentisGains(kp=calibration.kp, kd=base.kd, w_max=math.inf)


def make_step(
    robot: Robot,
    strategy: Union[str, RedundancyStrategy] = "active",
    q0: Optional[npt.ArrayLike] = None,
    weights: Sequence[float] = DEFAULT_WEIGHTS,
    beta: float = DEFAULTS.beta,
    tau_max: float = DEFAULTS.tau_max,
    speed: float = DEFAULTS.speed,
    target: Optional[npt.ArrayLike] = None,
    timing: Union[str, GradientTiming] = "zoh",
    *,
    gains: Optional[SentisGains] = None,
    options: Optional[StepOptions] = None,
    time_constant: Optional[float] = DEFAULT_TIME_CONSTANT,
    self_motion: Optional[SelfMotionLimits] = None,
) -> RealtimeStep:
    """A RealtimeStep for `robot`, reset at q0 (required, in [rad], within the joint limits).

    strategy:
      - "active": gradient descent (20) on the default measure: weights[0] * mass +
        weights[1] * friction_force(speed), normalised at q0, plus joint_limits(0.1, 1.0), with the
        friction tau = tau_max (2/pi) atan(beta qd) (tau_max [Nm], beta [s/rad], speed [m/s]);
      - "fixed_posture": joint PD towards `target` (q*, in [rad]); target None: q* is the local
        optimum of the default active measure for the tool pose of q0 (optimize_posture);
      - "elbow_up": keeps the elbow high (ElbowUpStrategy);
      - "damped": damping of the redundancy (DampedStrategy);
      - or any RedundancyStrategy.
    timing: "zoh" (zero-order-hold gradient, default) or "every_stage" (or a GradientTiming).
    gains: SentisGains of the gradient strategies, used as given (default: from time_constant).
    time_constant: without `gains`, for "active" and "elbow_up", the gains are SentisGains() with kp
      set so that the self-motion settles onto the optimum along the self-motion from q0 with this
      time constant tau in [s], and w_max = inf (descent_gains(); default DescentTiming().time_constant
      = 2 s). None: the paper's SentisGains() (kp = 50, w_max = 10 rad/s).
    options: StepOptions of the step (default StepOptions()).
    self_motion: SelfMotionLimits of the step's self-motion (default: the one of `options`, whose
      default is SelfMotionLimits(): 0.5 rad/s, 0.25 m/s at every link origin, 2 rad/s^2).

    The controller is NullSpaceController.two_task(robot, strategy), simulated without friction
    at dt = 1 ms. The objects are reachable from the result: step.simulation,
    step.simulation.controller, step.simulation.controller.tasks[1].strategy (and its .measure).
    """
    if q0 is None:
        raise TypeError("make_step() needs q0, the start configuration in [rad]")
    q0 = _configuration(robot, q0, "q0")
    if isinstance(strategy, RedundancyStrategy):
        if target is not None:
            raise ValueError("target is only used by the fixed_posture strategy name, not with a RedundancyStrategy")
        chosen = strategy
    else:
        chosen = make_strategy(robot, strategy, q0, weights, beta, tau_max, speed, target, timing, gains, time_constant)
    controller = NullSpaceController.two_task(robot, chosen)
    options = StepOptions() if options is None else options
    if self_motion is not None:
        if not isinstance(self_motion, SelfMotionLimits):
            raise TypeError(f"self_motion must be a SelfMotionLimits, got {type(self_motion).__name__}")
        options = StepOptions(**{name: getattr(options, name) for name in _STEP_FIELDS}, self_motion=self_motion)
    step = RealtimeStep(Simulation(robot, controller), options)
    step.reset(q0)
    return step


def pose_to_step_input(pose: npt.ArrayLike) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(position (3,) in [m], unit quaternion (w, x, y, z) (4,)) of a 4x4 homogeneous transform,
    as RealtimeStep.step() takes them. The quaternion has w >= 0."""
    t = np.asarray(pose, dtype=float)
    if t.shape != (4, 4):
        raise ValueError(f"pose must be a 4x4 homogeneous transform, got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("pose must be finite")
    r = t[:3, :3]
    # Shepperd's method: divide by the largest of the four candidate diagonals.
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    candidates = (trace, r[0, 0], r[1, 1], r[2, 2])
    k = int(np.argmax(candidates))
    if k == 0:
        s = 2.0 * math.sqrt(max(1.0 + trace, 0.0))
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif k == 1:
        s = 2.0 * math.sqrt(max(1.0 + r[0, 0] - r[1, 1] - r[2, 2], 0.0))
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif k == 2:
        s = 2.0 * math.sqrt(max(1.0 - r[0, 0] + r[1, 1] - r[2, 2], 0.0))
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(max(1.0 - r[0, 0] - r[1, 1] + r[2, 2], 0.0))
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    quaternion = np.array(q, dtype=float)
    quaternion /= np.linalg.norm(quaternion)
    if quaternion[0] < 0.0:
        quaternion = -quaternion
    return t[:3, 3].copy(), quaternion


def _weights(weights: Sequence[float]) -> Tuple[float, float]:
    try:
        w = [float(x) for x in weights]
    except (TypeError, ValueError):
        raise TypeError(f"weights must be a pair of numbers (mass, friction), got {weights!r}") from None
    if len(w) != 2:
        raise ValueError(f"weights must have 2 entries (mass, friction), got {len(w)}")
    for name, x in zip(("weights[0]", "weights[1]"), w):
        if not math.isfinite(x):
            raise ValueError(f"{name} must be finite, got {x}")
    return w[0], w[1]


def _configuration(robot: Robot, q: npt.ArrayLike, name: str) -> npt.NDArray[np.float64]:
    """q as a float array of robot.dof finite entries within the joint limits (ValueError naming `name`)."""
    return robot.check_configuration(q, name)
