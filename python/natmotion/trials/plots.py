"""The trial figures of Petersen et al. 2015: Fig. 9 (cumulative work of one trial per controller)
and Fig. 10 (box plots of the per-subject relative work and orthogonal torque), and the sensitivity
map. PNG files drawn through natmotion.plots (Agg figures, no pyplot); each plot_* function writes
``out_png`` (str or os.PathLike) and returns its Path.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Optional

import numpy as np
import pandas as pd

from ..plots import PathLike, new_figure, save
from .work import cumulative_work, order_controllers


def plot_cumulative_work(
    trials: pd.DataFrame,
    out_png: PathLike,
    subject: Optional[Any] = None,
    path: Optional[int] = None,
    repetition: Optional[int] = None,
) -> Path:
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
            raise ValueError(
                "plot_cumulative_work: no trial with " + ", ".join(f"{k}={v!r}" for k, v in chosen.items())
            )
    figure = new_figure(12.0, 4.5)
    axes = figure.add_subplot(1, 2, 1)
    top = figure.add_subplot(1, 2, 2)
    order = order_controllers(selected["controller"])
    by_trial = [trial for _, trial in selected.groupby("trial", sort=False)]
    for trial in sorted(by_trial, key=lambda t: order.index(str(t["controller"].iloc[0]))):
        time, work = cumulative_work(trial)
        label = str(trial["controller"].iloc[0])
        axes.plot(time - time[0], work, label=label)
        top.plot(1000 * trial["px"].to_numpy(), 1000 * trial["py"].to_numpy(), label=label, linewidth=1.0)
    axes.set_xlabel("time since the start of the trial [s]")
    axes.set_ylabel("cumulative absolute work of the hand on the tool [J]")
    axes.set_title(
        f"(a) Cumulative work per controller: subject {chosen['subject']}, path {chosen['path']}, "
        f"repetition {chosen['repetition']}",
        fontsize=10,
    )
    axes.grid(True, alpha=0.3)
    axes.legend(title="controller")
    top.set_xlabel("tool x [mm]")
    top.set_ylabel("tool y [mm]")
    top.set_aspect("equal", adjustable="datalim")
    top.set_title("(b) tool path from above, one hand reference for all", fontsize=10)
    top.grid(True, alpha=0.3)
    return save(figure, out_png)


def plot_boxplots(table: pd.DataFrame, out_png: PathLike) -> Path:
    """Fig. 10: two panels of box plots per controller (boxes: median and interquartile range;
    whiskers: the furthest values within 1.5 IQR; circles: values beyond), (a) relative_work and
    (b) relative_orthogonal_torque of ``table`` (from normalize_per_subject), one value per trial.
    Returns the PNG path."""
    missing = [c for c in ("controller", "relative_work", "relative_orthogonal_torque") if c not in table.columns]
    if missing:
        raise ValueError(f"plot_boxplots: missing columns {', '.join(missing)} (use normalize_per_subject)")
    controllers = order_controllers(table["controller"])
    panels = (
        (
            "relative_work",
            "(a) length-normalised work / subject's\nhighest controller mean (eq. 24)",
            "relative work [-]",
        ),
        (
            "relative_orthogonal_torque",
            "(b) mean torque orthogonal to the motion /\nsubject's highest controller mean",
            "relative orthogonal torque [-]",
        ),
    )
    figure = new_figure(10.0, 4.8)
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
            axes.text(0.5, 0.5, "undefined (zero in every trial)", ha="center", va="center", transform=axes.transAxes)
        axes.set_xticks(positions, [f"{c}\n(n={s.size})" for c, s in zip(controllers, samples)])
        axes.set_xlim(0.5, len(controllers) + 0.5)
        axes.set_title(title, fontsize=10)
        axes.set_ylabel(label)
        axes.grid(True, axis="y", alpha=0.3)
    figure.suptitle(
        "Per-subject relative work and orthogonal torque of every trial, by controller; "
        "box: median and IQR, whiskers: 1.5 IQR, circles: outliers",
        fontsize=10,
    )
    return save(figure, out_png)


def plot_sensitivity(result: Dict[str, Any], out_png: PathLike) -> Path:
    """The sensitivity map (trials/sensitivity.py): one heatmap per beta (rows) and other controller
    (columns) of active's paired work ratio over the self-motion speed bound (y) x the null-space
    damping ratio (x); the value in each cell, '*' where the paper's Table I pattern holds.
    Colour: below 1 (active needs less work) blue, above 1 red."""
    from matplotlib.colors import TwoSlopeNorm

    speeds = result["grid"]["self_motion_speed"]
    zetas = result["grid"]["null_damping_ratio"]
    betas = result["grid"]["beta"]
    others = ("fixed_posture", "elbow_up", "damped")
    cells = {(c["self_motion_speed"], c["null_damping_ratio"], c["beta"]): c for c in result["cells"]}
    values = [v for c in result["cells"] for v in c["active_over"].values() if v is not None]
    spread = max([abs(v - 1.0) for v in values] + [0.05])
    norm = TwoSlopeNorm(vcenter=1.0, vmin=1.0 - spread, vmax=1.0 + spread)
    figure = new_figure(4.0 * len(others), 3.2 * len(betas) + 0.6)
    image = None
    for row, beta in enumerate(betas):
        for col, other in enumerate(others):
            axes = figure.add_subplot(len(betas), len(others), row * len(others) + col + 1)
            grid = np.full((len(speeds), len(zetas)), np.nan)
            for i, speed in enumerate(speeds):
                for j, zeta in enumerate(zetas):
                    cell = cells.get((speed, zeta, beta))
                    if cell and cell["active_over"][other] is not None:
                        grid[i, j] = cell["active_over"][other]
                        mark = "*" if cell["pattern_holds"] else ""
                        axes.text(j, i, f"{grid[i, j]:.2f}{mark}", ha="center", va="center", fontsize=9)
            image = axes.imshow(grid, origin="lower", cmap="RdBu_r", norm=norm, aspect="auto")
            axes.set_xticks(range(len(zetas)), [f"{z:g}" for z in zetas])
            axes.set_yticks(range(len(speeds)), [f"{v:g}" for v in speeds])
            axes.set_xlabel("null-space damping ratio")
            axes.set_ylabel("self-motion speed bound [rad/s]")
            axes.set_title(f"active / {other}, beta {beta:g} s/rad", fontsize=10)
    figure.subplots_adjust(hspace=0.45, wspace=0.4, right=0.82)
    if image is not None:
        figure.colorbar(image, ax=figure.axes, shrink=0.8, label="paired work ratio (active / other)")
    p = result["protocol_per_cell"]
    figure.suptitle(
        f"Work of active against the others per cell ({p['trials']} paired trials each); "
        "* = the paper's Table I pattern holds",
        fontsize=10,
    )
    return save(figure, out_png, tight_layout=False)  # subplots_adjust above leaves room for the colour bar
