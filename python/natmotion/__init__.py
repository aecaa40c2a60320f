"""natmotion: null-space mass and friction optimization for natural hands-on motion of a
redundant torque-controlled arm (Petersen, Bowyer, Rodriguez y Baena, IEEE T-RO 2015).

The core (natmotion._core, C++) is re-exported here; natmotion.models loads the robots shipped
with the package, natmotion.measures builds the paper's standard measures, and natmotion.cli is
the ``natmotion`` command line. Units are SI throughout.
"""

from ._core import (
    AtanFriction,
    CoulombViscousFriction,
    FrictionModel,
    Measure,
    MeasureTerm,
    ModelError,
    OperationalSpace,
    Robot,
    __version__,
)
from . import measures, models
from .measures import standard_measures
from .models import by_name, lwr4plus

__all__ = [
    "AtanFriction",
    "CoulombViscousFriction",
    "FrictionModel",
    "Measure",
    "MeasureTerm",
    "ModelError",
    "OperationalSpace",
    "Robot",
    "__version__",
    "by_name",
    "lwr4plus",
    "measures",
    "models",
    "standard_measures",
]
