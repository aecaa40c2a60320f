"""natmotion: null-space mass and friction optimization for natural hands-on motion of a
redundant torque-controlled arm (Petersen, Bowyer, Rodriguez y Baena, IEEE T-RO 2015).

The core (natmotion._core, C++) is re-exported here; natmotion.models loads the robots shipped
with the package, natmotion.measures builds the paper's standard measures, natmotion.controllers
builds the real-time step of the paper's controller (make_step), and natmotion.cli is the
``natmotion`` command line. Units are SI throughout. Equation numbers such as (8) or (22), here and
in every docstring, are the paper's, stated in the repository's docs/method.md.

The names below are loaded on first use (PEP 562), so that ``import natmotion`` and the command
line's start (``natmotion --help``) load only what they touch.
"""

from __future__ import annotations

import importlib
from typing import Any, Dict, List

#: Every public name and the module it comes from (relative to this package; "" for a submodule).
_EXPORTS: Dict[str, str] = {
    "ActiveStepOptions": "._core",
    "ActiveStrategy": "._core",
    "AtanFriction": "._core",
    "CoulombViscousFriction": "._core",
    "DampedStrategy": "._core",
    "ElbowUpStrategy": "._core",
    "FixedPostureStrategy": "._core",
    "FrictionModel": "._core",
    "GradientTiming": "._core",
    "Measure": "._core",
    "MeasureTerm": "._core",
    "ModelError": "._core",
    "NullSpaceController": "._core",
    "OperationalSpace": "._core",
    "HandsOnRecord": "._core",
    "HandsOnSimulation": "._core",
    "PostureOptimizationMethod": "._core",
    "PostureOptimizationOptions": "._core",
    "PostureOptimizationResult": "._core",
    "PostureOptimizationStatus": "._core",
    "PostureTask": "._core",
    "RealtimeStep": "._core",
    "RedundancyStrategy": "._core",
    "Robot": "._core",
    "SentisGains": "._core",
    "Simulation": "._core",
    "StepOptions": "._core",
    "StepStatus": "._core",
    "Task": "._core",
    "ToolTask": "._core",
    "DescentCalibration": "._core",
    "DescentTiming": "._core",
    "HandImpedance": "._core",
    "EnergyTank": "._core",
    "RobotTorqueController": "._core",
    "DEFAULT_TORQUE_LAW": "._core",
    "TORQUE_LAWS": "._core",
    "SelfMotionLimits": "._core",
    "calibrate_descent": "._core",
    "calibrate_elbow_descent": "._core",
    "__version__": "._core",
    "optimize_posture": "._core",
    "JointLimitHandling": "._core",
    "PoseConstraint": "._core",
    "PoseProjectionOptions": "._core",
    "PoseProjectionResult": "._core",
    "PoseProjectionStatus": "._core",
    "pose_error": "._core",
    "project_to_pose": "._core",
    "controllers": "",
    "measures": "",
    "models": "",
    "make_step": ".controllers",
    "pose_to_step_input": ".controllers",
    "standard_measures": ".measures",
    "by_name": ".models",
    "lwr4plus": ".models",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'natmotion' has no attribute {name!r}")
    source = _EXPORTS[name]
    value = importlib.import_module("." + name if source == "" else source, __name__)
    if source != "":
        value = getattr(value, name)
    globals()[name] = value  # later look-ups do not come here
    return value


def __dir__() -> List[str]:
    return sorted(set(globals()) | set(_EXPORTS))
