"""PNG figures of the studies, in the spirit of the paper's Figs. 1-6 (matplotlib, Agg backend).

Every axis says exactly what it shows, with units; curves of per-trial values are sorted, as in the
paper's Fig. 2.
"""

from __future__ import annotations

import os
from typing import List, Sequence

import numpy as np


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        raise ValueError("plots: matplotlib is not installed (pip install 'natmotion[plots]')") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: str) -> str:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _pyplot().close(fig)
    return path


def sorted_curves(path: str, curves: Sequence[tuple], ylabel: str, title: str, xlabel: str = "trial (sorted)") -> str:
    """One sorted curve per (label, values)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for label, values in curves:
        v = np.sort(np.asarray([x for x in values if np.isfinite(x)], dtype=float))
        ax.plot(np.arange(1, v.size + 1), v, label=f"{label} (mean {v.mean():.1f}, median {np.median(v):.1f})"
                if v.size else label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def stick_drawing(path: str, robot, postures: Sequence[tuple], title: str) -> str:
    """3-D stick drawing of the arm in each (label, q) posture: base, joint frames and tool point."""
    plt = _pyplot()
    fig = plt.figure(figsize=(6.0, 5.5))
    ax = fig.add_subplot(projection="3d")
    points = []
    for (label, q), color in zip(postures, ("0.5", "tab:blue", "tab:red", "tab:green", "tab:orange")):
        p = np.asarray(robot.body_positions(q))
        points.append(p)
        ax.plot(p[:, 0], p[:, 1], p[:, 2], "-o", color=color, markersize=3, linewidth=2, label=label)
    tool = points[0][-1]
    ax.scatter([tool[0]], [tool[1]], [tool[2]], color="k", s=40, marker="*", label="tool point (fixed)")
    allp = np.vstack(points)
    centre, half = allp.mean(axis=0), max(np.ptp(allp, axis=0).max() / 2, 0.1)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(max(centre[2] - half, min(0.0, allp[:, 2].min())), centre[2] + half)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    return _save(fig, path)


def sweep_plot(path: str, sweep, joint_name: str, speed: float, beta: float) -> str:
    """Fig. 5b: both measures along the self-motion, parametrised by one joint."""
    plt = _pyplot()
    fig, ax1 = plt.subplots(figsize=(6.4, 4.0))
    x = np.degrees(sweep["joint_value"])
    ax1.plot(x, sweep["c_friction"], ".", color="tab:red", markersize=3)
    ax1.set_ylabel(f"friction measure c_f (15) [N^2] (s = {speed * 100:g} cm/s, beta = {beta:g} s/rad)",
                   color="tab:red", fontsize=8)
    ax1.set_xlabel(f"{joint_name} [deg], unwrapped along the self-motion loop of one tool pose")
    ax2 = ax1.twinx()
    ax2.plot(x, sweep["largest_mass"], ".", color="tab:blue", markersize=3)
    ax2.set_ylabel("largest principal EE mass, max eig(Lambda_v) [kg]", color="tab:blue", fontsize=8)
    ax1.axvline(np.degrees(sweep["start_joint_value"]), color="0.6", linestyle=":", label="start pose")
    ax1.grid(True, alpha=0.3)
    ax1.set_title("Measures along the whole self-motion loop of one pose (Fig. 5b); joint limits not applied", fontsize=9)
    return _save(fig, path)


def study_figures(result, out_dir: str) -> List[str]:
    """The figures of one StudyResult (workspace, tradeoff or uncertainty)."""
    rows, name = result.rows, result.name
    join = lambda f: os.path.join(out_dir, f)  # noqa: E731
    config = result.config
    limits = "limits respected" if config.respect_joint_limits else "limits ignored"
    written: List[str] = []
    if name == "workspace":
        written.append(sorted_curves(
            join("workspace_reductions.png"),
            [("largest principal EE mass", [r["mass_reduction_pct"] for r in rows]),
             ("friction force magnitude", [r["friction_reduction_pct"] for r in rows])],
            "reduction from local max to local min posture [%]",
            f"Workspace study, {len(rows)} poses ({config.method}, {limits}) (Fig. 2)"))
        robot = config.robot.load()
        r0 = rows[0]
        written.append(stick_drawing(join("workspace_postures.png"), robot,
                                     [("start", r0["q0"]), ("mass minimum", r0["mass_min_q"]),
                                      ("mass maximum", r0["mass_max_q"])],
                                     f"Pose 0: minimum and maximum mass postures, same tool pose (Fig. 1)\n"
                                     f"largest mass {r0['mass_min_largest_mass']:.2f} kg vs {r0['mass_max_largest_mass']:.2f} kg"))
    elif name == "tradeoff":
        labels = result.extra["objectives"]

        written.append(sorted_curves(
            join("tradeoff_mass.png"),
            [(label.replace("_", " / "), [r[f"{label}_mass_increase_pct"] for r in rows]) for label in labels[1:]],
            "largest principal mass over the pure mass optimum [%]", "Trade-off: mass (Fig. 4a)"))
        written.append(sorted_curves(
            join("tradeoff_friction.png"),
            [(label.replace("_", " / "), [r[f"{label}_friction_increase_pct"] for r in rows]) for label in labels[:-1]],
            "friction magnitude over the pure friction optimum [%]", "Trade-off: friction (Fig. 4b)"))
        written.append(sorted_curves(
            join("tradeoff_distance.png"), [("|q_mass_opt - q_friction_opt|", [r["mass_friction_joint_distance"] for r in rows])],
            "L2 joint distance [rad]", "Distance between mass and friction optima (Fig. 5a)"))
        sweep = result.extra["sweep"]
        robot = config.robot.load()
        written.append(sweep_plot(join("tradeoff_sweep.png"), sweep, robot.joint_names[result.summary["sweep"]["joint"]],
                                  config.speed, config.beta))
        o0 = result.raw[0]
        written.append(stick_drawing(join("tradeoff_postures.png"), robot,
                                     [("start", o0["q0"]), ("mass optimum", o0[labels[0]]["q"]),
                                      ("friction optimum", o0[labels[-1]]["q"])],
                                     "Pose 0: mass and friction optima, same tool pose (Fig. 3)"))
    elif name == "uncertainty":
        for kind, what in (("friction", "true friction magnitude"), ("inertia", "true largest principal mass")):
            values = [r["increase_pct"] for r in rows if r["kind"] == kind]
            if values:
                written.append(sorted_curves(
                    join(f"uncertainty_{kind}.png"),
                    [(f"{kind} estimate, {100 * result.summary['relative_std']:g} % std", values)],
                    "increase over the true-model optimum [%]",
                    f"Optimizing with an estimated {kind} model, {len(values)} trials (Fig. 6)\n"
                    f"y: {what}, estimate's vs true-model optimum"))
    return written
