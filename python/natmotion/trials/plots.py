"""The trial figures of Petersen et al. 2015: Fig. 9 (cumulative work of one trial per controller)
and Fig. 10 (box plots of the per-subject relative work and orthogonal torque). PNG files drawn
with matplotlib's Agg canvas (no display, no global pyplot state); matplotlib is imported only
when a figure is drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional, Union

import numpy as np
import pandas as pd

from .analysis import cumulative_work, order_controllers


def _figure(width: float, height: float) -> Any:
    """A matplotlib Figure attached to an Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), dpi=120)
    FigureCanvasAgg(figure)
    return figure


def plot_cumulative_work(trials: pd.DataFrame, out_png: Union[str, Path], subject: Optional[Any] = None,
                         path: Optional[int] = None, repetition: Optional[int] = None) -> Path:
    """Fig. 9: cumulative absolute work [J] of the hand on the tool over the time since the trial's
    first sample [s], one line per trial of the chosen subject, path and repetition (one per
    controller). ``trials`` as read_trials returns. Unset choices take the smallest value present
    (subject, compared as text, first; then path among that subject's trials; then repetition).
    Returns the PNG path; ValueError if no trial matches."""
    if trials.empty:
        raise ValueError("plot_cumulative_work: no trials")
    selected = trials
    chosen = {}
    for column, value in (("subject", subject), ("path", path), ("repetition", repetition)):
        keys = selected[column].astype(str) if column == "subject" else selected[column].astype(int)
        chosen[column] = keys.min() if value is None else (str(value) if column == "subject" else int(value))
        selected = selected[keys == chosen[column]]
        if selected.empty:
            raise ValueError("plot_cumulative_work: no trial with "
                             + ", ".join(f"{k}={v!r}" for k, v in chosen.items()))
    figure = _figure(7.0, 4.5)
    axes = figure.add_subplot()
    order = order_controllers(selected["controller"])
    by_trial = [trial for _, trial in selected.groupby("trial", sort=False)]
    for trial in sorted(by_trial, key=lambda t: order.index(str(t["controller"].iloc[0]))):
        time, work = cumulative_work(trial)
        axes.plot(time - time[0], work, label=str(trial["controller"].iloc[0]))
    axes.set_xlabel("time since the start of the trial [s]")
    axes.set_ylabel("cumulative absolute work of the hand on the tool [J]")
    axes.set_title(f"Cumulative work per controller: subject {chosen['subject']}, path {chosen['path']}, "
                   f"repetition {chosen['repetition']}", fontsize=10)
    axes.grid(True, alpha=0.3)
    axes.legend(title="controller")
    figure.tight_layout()
    out_png = Path(out_png)
    figure.savefig(out_png)
    return out_png


def plot_boxplots(table: pd.DataFrame, out_png: Union[str, Path]) -> Path:
    """Fig. 10: two panels of box plots per controller (boxes: median and interquartile range;
    whiskers: the furthest values within 1.5 IQR; circles: values beyond), (a) relative_work and
    (b) relative_orthogonal_torque of ``table`` (from normalize_per_subject), one value per trial.
    Returns the PNG path."""
    missing = [c for c in ("controller", "relative_work", "relative_orthogonal_torque") if c not in table.columns]
    if missing:
        raise ValueError(f"plot_boxplots: missing columns {', '.join(missing)} (use normalize_per_subject)")
    controllers = order_controllers(table["controller"])
    panels = (
        ("relative_work", "(a) length-normalised work / subject's\nhighest controller mean (eq. 24)",
         "relative work [-]"),
        ("relative_orthogonal_torque", "(b) mean torque orthogonal to the motion /\nsubject's highest "
         "controller mean", "relative orthogonal torque [-]"),
    )
    figure = _figure(10.0, 4.8)
    for index, (column, title, label) in enumerate(panels):
        axes = figure.add_subplot(1, 2, index + 1)
        samples = []
        for controller in controllers:
            values = table.loc[table["controller"] == controller, column].to_numpy(dtype=float)
            samples.append(values[np.isfinite(values)])
        positions = np.arange(1, len(controllers) + 1)
        if any(s.size for s in samples):
            axes.boxplot(samples, positions=positions, widths=0.5)
        else:
            axes.text(0.5, 0.5, "undefined (zero in every trial)", ha="center", va="center",
                      transform=axes.transAxes)
        axes.set_xticks(positions, [f"{c}\n(n={s.size})" for c, s in zip(controllers, samples)])
        axes.set_xlim(0.5, len(controllers) + 0.5)
        axes.set_title(title, fontsize=10)
        axes.set_ylabel(label)
        axes.grid(True, axis="y", alpha=0.3)
    figure.suptitle("Per-subject relative work and orthogonal torque of every trial, by controller; "
                    "box: median and IQR, whiskers: 1.5 IQR, circles: outliers",
                    fontsize=10)
    figure.tight_layout()
    out_png = Path(out_png)
    figure.savefig(out_png)
    return out_png
