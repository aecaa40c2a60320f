"""Hands-on user trials (Petersen et al. 2015, V-B and V-C): the trial file format (format), the
work, orthogonal torque and statistics of the trials (analysis) and their figures (plots)."""

from .analysis import (
    CONTROLLER_ORDER,
    analyze,
    cumulative_work,
    describe,
    format_table,
    metrics_table,
    normalize_per_subject,
    order_controllers,
    statistics,
    trial_metrics,
)
from .format import TRIAL_COLUMNS, read_trial, read_trials, trial_name, validate_trial, write_trial

__all__ = [
    "CONTROLLER_ORDER",
    "TRIAL_COLUMNS",
    "analyze",
    "cumulative_work",
    "describe",
    "format_table",
    "metrics_table",
    "normalize_per_subject",
    "order_controllers",
    "read_trial",
    "read_trials",
    "statistics",
    "trial_metrics",
    "trial_name",
    "validate_trial",
    "write_trial",
]
