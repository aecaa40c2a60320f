"""The paper's simulation studies (docs/method.md, Simulation IV): workspace (Fig. 2), trade-off (Figs. 3-5)
and model uncertainty (Fig. 6). Each ``run_*`` takes a StudyConfig and any
concurrent.futures.Executor and returns a StudyResult (summary, one row per trial, figures on write).
"""

from .config import METHODS, RobotSpec, StudyConfig
from .result import StudyResult
from .runner import executor_for, run_jobs
from .tradeoff import run_tradeoff
from .uncertainty import perturb_inertials, run_uncertainty
from .workspace import run_workspace

STUDIES = ("workspace", "tradeoff", "uncertainty")

__all__ = [
    "METHODS",
    "STUDIES",
    "RobotSpec",
    "StudyConfig",
    "StudyResult",
    "executor_for",
    "perturb_inertials",
    "run_jobs",
    "run_tradeoff",
    "run_uncertainty",
    "run_workspace",
]
