"""``natmotion report``: docs/results.md from the results folders, each figure next to the paper's number.

The runs that produce each folder are natmotion.runs.RUNS (each section names its command); ``make results``
runs them.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
from typing import Any, Dict, List, Optional

from .paper import PAPER
from .runs import RUNS
from .studies.optimize import describe_figure_pose
from .studies.result import describe_status, describe_timing, near_limit

#: The workspace readings (summary key, column head): the paper's text reads its numbers both as a
#: magnitude and as a squared magnitude (see studies/workspace.py).
MASS_READINGS = (("mass_reduction_pct", "largest eigenvalue m [kg]"), ("mass_sqrt_reduction_pct", "sqrt(m) [kg^0.5]"))
FRICTION_READINGS = (("friction_reduction_pct", "F = sqrt(c_f) [N]"), ("friction_measure_reduction_pct", "c_f [N^2]"))

#: What the paper shows in each figure and what ours shows (caption under the figure, by file name).
CAPTIONS = {
    "workspace_reductions.png": "Paper: Fig. 2, both sorted curves for its 1000 poses (mean 44.23 % mass, 41.44 % friction). Ours: the "
    "largest principal mass and the friction magnitude F of this run; the other readings are in the readings "
    "table.",
    "workspace_postures.png": "Paper: Fig. 1, the local minimum (green) and maximum (red) mass postures over the initial posture (white), "
    "a pose of its choosing, one 3-D view. Ours: the trial with the median mass reduction, start grey, front "
    "and top views with equal axis scales.",
    "tradeoff_mass.png": "Paper: Fig. 4a, its axis -40 to 80 %. Ours: the same three mixes in the convention 100 (x_w - x_opt) / x_w: "
    'Fig. 2\'s "percent change between" two postures (relative to the local maximum) with the weighted solution '
    "in the maximum's place. 100 (x_w / x_opt - 1) cannot go below -100 %, so it cannot give Fig. 4b's -150 %; "
    "the sign-flipped 100 (x_opt - x_w) / x_opt could, but would call a worse trade-off negative, unlike Fig. 2. "
    "The y range holds the central 98 % of the values, the count outside is on the plot.",
    "tradeoff_friction.png": "Paper: Fig. 4b, its axis -150 to 50 %. Ours: as Fig. 4a, with the friction magnitude F.",
    "tradeoff_distance.png": "Paper: Fig. 5a. Ours: the same distance for this run's poses.",
    "tradeoff_sweep.png": "Paper: Fig. 5b, one pose where friction was lower at the mass optimum; a mass measure of about 2 to 7 "
    "(units not given), the friction measure between 1.0e-3 and 3.5e-3 (N^2), joint 3 from -3 to 3 rad; "
    "friction optima at 0.4557 rad (local) and -0.8445 rad (global), the mass optimum at -0.8599 rad. Ours: "
    "det(Lambda_v) [kg^3] (the optima of (8)) and c_f [N^2] along the loop, the pose chosen by the paper's "
    "rule, the joint range shaded, the study's own descents circled.",
    "tradeoff_postures.png": "Paper: Fig. 3, the optimal mass (red), optimal friction (green) and 50/50 (blue) postures of one pose. Ours: "
    "the same colours for the trial with the median distance between the optima, front and top views.",
    "uncertainty_friction.png": "Paper: Fig. 6, 10,000 estimates sorted (worst 5.298 %, mean 0.0631 %, std 0.361 %). Ours: all estimates "
    "(left) and those that stayed in the true optimum's basin (right).",
    "uncertainty_inertia.png": "Paper: no figure; its earlier work found small effects of 10 % inertial errors (one pose, 1000 "
    "estimates). Ours: all estimates (left) and those in the true optimum's basin (right).",
}

#: the measured notes of docs/method.md's "Notes on the results" a section links to (folder -> heading)
NOTES = {
    "workspace": "Workspace study: why the numbers differ from the paper's",
    "trials": "Trials: the self-motion policy, and the compensations left off",
    "trials_controller_links": "Trials with the torque law on the link model",
    "tradeoff": "Trade-off study: Fig. 5b's mass axis",
}
NOTES_DOC = os.path.basename("docs/method.md")  # linked from docs/results.md, beside it


def _load(path: str) -> Optional[Dict[str, Any]]:
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)


def _stat(s: Optional[Dict[str, Any]], digits: int = 2) -> str:
    if not s or s.get("mean") is None:
        return "-"
    return f"{s['mean']:.{digits}f} (std {s['std']:.{digits}f}, median {s['median']:.{digits}f})"


def _figures(results: str, folder: str, docs: str, names: List[str]) -> List[str]:
    lines = []
    fig_dir = os.path.join(docs, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    for name in names:
        source = os.path.join(results, folder, name)
        if os.path.isfile(source):
            target = f"{folder}_{name}"
            shutil.copyfile(source, os.path.join(fig_dir, target))
            lines.append(f"![{folder} {name}](figures/{target})")
    return lines


def _workspace(s: Dict[str, Any]) -> List[str]:
    p = s["parameters"]
    lines = [
        f"{s['trials']} poses, method {p['method']}, beta {p['beta']:g} s/rad, s {p['speed']:g} m/s, "
        f"gains kp {p['kp']:g} kd {p['kd']:g} w_max {p['w_max']:g}, seed {p['seed']}.",
        "",
        "| quantity | natmotion: mean (std, median) | paper: mean (std) |",
        "|---|---|---|",
        f"| largest principal mass reduction [%] | {_stat(s['mass_reduction_pct'])} | "
        f"{PAPER['mass_reduction_pct'][0]} ({PAPER['mass_reduction_pct'][1]}) |",
        f"| friction magnitude reduction [%] | {_stat(s['friction_reduction_pct'])} | "
        f"{PAPER['friction_reduction_pct'][0]} ({PAPER['friction_reduction_pct'][1]}) |",
        f"| friction measure c_f reduction [%] | {_stat(s.get('friction_measure_reduction_pct'))} | |",
        f"| sqrt(largest principal mass) reduction [%] | {_stat(s.get('mass_sqrt_reduction_pct'))} | |",
        f"| mass, poses with no run at a joint limit [%] | {_stat(s['mass_reduction_pct_no_limit'])} | |",
        f"| friction, poses with no run at a joint limit [%] | {_stat(s['friction_reduction_pct_no_limit'])} | |",
        "",
        (
            f"Runs that {near_limit()} (those the limit stopped have the status joint_limit; one that came to "
            "rest there counts as converged): "
            if p["respect_joint_limits"]
            else "Runs that ended at or beyond a joint limit (limits ignored): "
        )
        + ", ".join(f"{k} {v}" for k, v in s["at_joint_limit"].items())
        + ". Not converged: "
        + ", ".join(f"{k} {v}" for k, v in s["not_converged"].items())
        + f". Invariant violations (c_min <= c_start <= c_max): {s['invariant_violations']}. Worst tool drift "
        f"{s['worst_tool_position_error_m']:.1e} m / {s['worst_tool_rotation_error_rad']:.1e} rad.",
    ]
    if "method_agreement" in s:
        a = s["method_agreement"]
        lines.append(
            f"Same optimum with the {a['methods'][1]} method (|dq| < {a['same_optimum_tolerance_rad']:g} rad): "
            + ", ".join(f"{k} {100 * v:.1f} %" for k, v in a["same_optimum_fraction"].items())
            + "."
        )
    t = s["timing"]
    lines.append(describe_timing(t) + ".")
    for method, counts in s["status"].items():
        lines.append(f"How the runs ended ({method}): {describe_status(counts)}.")
    if "figure_pose" in s:
        lines.append(f"Postures figure: {describe_figure_pose(s['figure_pose'])}.")
    return lines


def _tradeoff(s: Dict[str, Any]) -> List[str]:
    p = s["parameters"]
    lines = [
        f"{s['trials']} poses, method {p['method']}, beta {p['beta']:g} s/rad, joint limits "
        f"{'respected' if p['respect_joint_limits'] else 'ignored'}, seed {p['seed']}.",
        "",
        "| weighting | mass over pure mass optimum [%] | friction over pure friction optimum [%] | "
        "Fig. 4a: mass change [%] | Fig. 4b: friction change [%] |",
        "|---|---|---|---|---|",
    ]
    for label, w in s["weightings"].items():
        lines.append(
            f"| {label} | {_stat(w['mass_increase_pct'])} | {_stat(w['friction_increase_pct'])} | "
            f"{_stat(w.get('mass_change_pct'))} | {_stat(w.get('friction_change_pct'))} |"
        )
    d = s["mass_friction_joint_distance_rad"]
    lines += [
        "",
        "Increase: 100 (x_w / x_opt - 1); Fig. 4's change: 100 (x_w - x_opt) / x_w (x the largest principal "
        "mass or the friction magnitude F, w the weighted solution, opt the pure optimum).",
        f"L2 joint distance between the mass and friction optima (Fig. 5a): {_stat(d, 3)} rad.",
    ]
    lines += _sweep(s["sweep"])
    if "postures_figure" in s:
        f = s["postures_figure"]
        lines.append(
            f"Postures figure (Fig. 3): trial {f['pose_trial']}, {f['choice']} "
            f"({f['mass_friction_joint_distance_rad']:.3f} rad); trade-off posture {f['balanced_weighting']}."
        )
    return lines


def _sweep(w: Dict[str, Any], listed: int = 8) -> List[str]:
    """Fig. 5b's pose and the optima along its loop, against the paper's."""
    if "mass_minima" not in w:
        return []
    name = f"joint {w['joint'] + 1} ({w['joint_name']})"
    lines = [
        "",
        f"Fig. 5b: trial {w['pose_trial']}, {w['pose_choice']}; the loop "
        f"{'closes' if w['closed_loop'] else 'does not close'} ({w['samples']} samples), start at {name} = "
        f"{w['start_angle_rad']:.4f} rad, joint range [{w['joint_range_rad'][0]:.4f}, "
        f"{w['joint_range_rad'][1]:.4f}] rad. Paper: friction optima at "
        f"{PAPER['sweep']['friction_local']} rad (local) and {PAPER['sweep']['friction_global']} rad (global), "
        f"mass optimum at {PAPER['sweep']['mass']} rad.",
    ]
    if "det_lambda_v_range" in w:
        (m0, m1), (f0, f1) = w["det_lambda_v_range"], w["c_friction_range"]
        lines[-1] += (
            f" Along the loop det(Lambda_v) runs from {m0:.3g} to {m1:.3g} kg^3 (the paper's mass axis: about "
            f"2 to 7) and c_f from {f0:.3g} to {f1:.3g} N^2 (the paper's: 1.0e-3 to 3.5e-3)."
        )
    lines += [
        "",
        f"| measure | local minima along the loop, {name} [rad]: value (the global one in bold) |",
        "|---|---|",
    ]
    for key, label, unit in (("mass_minima", "det(Lambda_v)", "kg^3"), ("friction_minima", "c_f", "N^2")):
        minima = w[key]
        shown = sorted(minima, key=lambda m: m["value"])[:listed]
        cells = "; ".join(
            (
                f"**{m['angle_rad']:.4f}: {m['value']:.4g}**"
                if m["global"]
                else f"{m['angle_rad']:.4f}: {m['value']:.4g}"
            )
            for m in sorted(shown, key=lambda m: m["angle_rad"])
        )
        more = f" (the {listed} lowest of {len(minima)})" if len(minima) > listed else ""
        lines.append(f"| {label} [{unit}]{more} | {cells} |")
    best = {key: next((m for m in w[key] if m["global"]), None) for key in ("mass_minima", "friction_minima")}
    if best["mass_minima"] and best["friction_minima"]:
        gap = abs(math.remainder(best["friction_minima"]["angle_rad"] - best["mass_minima"]["angle_rad"], 2 * math.pi))
        paper_gap = abs(PAPER["sweep"]["friction_global"] - PAPER["sweep"]["mass"])
        lines.append(
            f"| global optima | c_f has {len(w['friction_minima'])} local minima along the loop, det(Lambda_v) "
            f"{len(w['mass_minima'])}; the global friction optimum lies {gap:.4f} rad from the global mass "
            f"optimum (paper: a local and a global friction optimum, the global one {paper_gap:.4f} rad from the mass "
            "optimum) |"
        )
    for name_, d in w.get("descents", {}).items():
        lines.append(
            f"| the study's {name_.replace('_', ' ')} (its descent{', at a joint limit' if d['at_joint_limit'] else ''})"
            f" | {d['angle_rad']:.4f}: det(Lambda_v) {d['det_lambda_v']:.4g} kg^3, c_f {d['c_friction']:.4g} N^2 |"
        )
    return lines + [""]


def _uncertainty_note(s: Dict[str, Any]) -> List[str]:
    lines = []
    for kind in ("friction", "inertia"):
        k = s.get(f"{kind}_increase_pct")
        if k:
            line = (
                f"{kind}: {100 * s[f'{kind}_within_1pct_fraction']:.1f} % of the estimates end within 1 % of the "
                f"true-model optimum and {100 * (1 - s[f'{kind}_moved_optimum_fraction']):.0f} % within 0.01 rad of it "
                f"(median increase {k['median']:.4f} %); {s[f'{kind}_at_joint_limit']} of the {k['count']} pairs "
                "involve a run ending at a joint limit."
            )
            if f"{kind}_other_basin_fraction" in s:
                same = s[f"{kind}_increase_pct_same_basin"]
                other = s[f"{kind}_increase_pct_other_basin"]
                line += (
                    f" {100 * s[f'{kind}_other_basin_fraction']:.1f} % of the estimates end in another basin (their "
                    "optimum and the true-model optimum are not one local optimum: a descent of either measure from "
                    "the other's optimum does not return to its own)"
                )
                line += f", from {_signed(other['min'])} % to {_signed(other['max'])} %." if other.get("count") else "."
                line += (
                    f" In the true optimum's basin: worst {_signed(same.get('max'))} %, mean "
                    f"{_signed(same.get('mean'), 4)} %, std {_plain(same.get('std'), 4)} %."
                )
                if other.get("count") and same.get("count"):
                    line += (
                        " The worst case is "
                        + (
                            "another basin's"
                            if other["max"] >= same["max"]
                            else "in the same basin (the estimate shifts the optimum itself)"
                        )
                        + "."
                    )
            lines.append(line)
    worst = s.get("friction_increase_pct", {}).get("worst")
    if worst is not None:
        paper = PAPER["friction_uncertainty"]["worst"]
        line = (
            f"Our friction worst case ({worst:+.1f} %) is {'above' if worst > paper else 'within'} the paper's "
            f"(+{paper} %)."
        )
        same = s.get("friction_increase_pct_same_basin") or {}
        if same.get("max") is not None:
            line += (
                f" Within the true optimum's basin, where only the estimation error acts, it is {same['max']:+.2f} % "
                f"({'above' if same['max'] > paper else 'within'} the paper's); the rest compares different local "
                "optima."
            )
        lines.append(
            line + " The paper's model (KUKA's dynamics) and beta are not public, so we cannot tell whether "
            "its descents met competing optima and joint limits as often as ours; we report what comes out and "
            "do not tune towards it."
        )
    return lines


def _signed(value: Optional[float], digits: int = 2) -> str:
    return "-" if value is None else f"{value:+.{digits}f}"


def _plain(value: Optional[float], digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _uncertainty(s: Dict[str, Any]) -> List[str]:
    p = s["parameters"]
    lines = [
        f"{s['poses']} pose(s) x {s['trials']} estimates, {100 * s['relative_std']:g} % std, method {p['method']}, "
        f"beta {p['beta']:g} s/rad, joint limits {'respected' if p['respect_joint_limits'] else 'ignored'}.",
        "",
        "| model error | estimates | worst [%] | mean [%] | std [%] | other basin [%] | same basin: worst / mean / "
        "std [%] | paper worst / mean / std [%] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for kind in ("friction", "inertia"):
        k = s.get(f"{kind}_increase_pct")
        if k:
            paper = PAPER["friction_uncertainty"] if kind == "friction" else None
            ref = (
                f"{paper['worst']} / {paper['mean']} / {paper['std']}" if paper else "small (earlier work, no numbers)"
            )
            same = s.get(f"{kind}_increase_pct_same_basin") or {}
            other = s.get(f"{kind}_other_basin_fraction")
            lines.append(
                f"| {kind} | {k['count']} | {k['worst']:.4f} | {k['mean']:.4f} | {k['std']:.4f} | "
                f"{_plain(None if other is None else 100 * other)} | {_plain(same.get('max'), 4)} / "
                f"{_plain(same.get('mean'), 4)} / {_plain(same.get('std'), 4)} | {ref} |"
            )
    return lines


def _trials_note(a: Dict[str, Any], protocol: Optional[Dict[str, Any]]) -> List[str]:
    """What the statistics say against the paper's Table I, from this run's numbers."""
    work = a["statistics"]["relative_work"]
    medians = {c: g["median"] for c, g in work["groups"].items()}
    significant = work.get("dunn_sidak", {}).get("significant", {})
    pairs = sorted({tuple(sorted((r, c))) for r, row in significant.items() for c, v in row.items() if v})
    lines = [
        "The paper (Table I): active and fixed differ from damped and elbow-up at 0.01, not from each other.",
        f"Here: highest median relative work {max(medians, key=medians.get)}, lowest {min(medians, key=medians.get)}; "
        f"Kruskal-Wallis p = {work['kruskal_wallis']['pvalue']:.3g}; pairs that differ at {work['alpha']:g}: "
        + (", ".join(f"{x}-{y}" for x, y in pairs) if pairs else "none")
        + ".",
    ]
    paired = (a.get("paired_path_length") or {}).get("active", {}).get("median")
    simulation = (a.get("simulation") or {}).get("active")
    limits = (protocol or {}).get("self_motion_limits")
    if paired is not None:
        lines.append(
            f"The active controller's tool path is {paired:.3f} times fixed_posture's on the same hand "
            f"reference (median over the paired trials; {'within' if abs(paired - 1) <= 0.1 else 'outside'} "
            "10 %)."
        )
    if (
        simulation
        and limits
        and limits.get("joint_speed")
        and simulation["mean_self_motion_speed"]["median"] is not None
    ):
        mean = simulation["mean_self_motion_speed"]["median"]
        lines.append(
            f"Its arm's mean self-motion speed |N qd| is {mean:.3f} rad/s (median over the trials; the bound "
            f"of the commanded self-motion is {limits['joint_speed']:g} rad/s: "
            f"{'below' if mean < limits['joint_speed'] else 'not below'} it)."
        )
    speeds = (protocol or {}).get("mean_joint_speed_per_controller", {})
    others = [v for c, v in speeds.items() if c != "active"]
    if "active" in speeds and others and speeds["active"] > 2 * max(others):
        lines.append(
            f"The active controller's arm moves its joints at {speeds['active']:.2f} rad/s on average against at most "
            f"{max(others):.2f} rad/s for the others (null-space damping ratio "
            f"{protocol['parameters']['null_damping_ratio']:g} in this run; at the paper's 0.1 the arm visibly rings "
            "around the moving q_D). The Coulomb friction of that self-motion is not dynamically consistent with the "
            "null space: it pushes on the tool and the hand, and costs work the measure does not see."
        )
    lines.append(
        "The simulated surgeon is a spring-damper on a minimum-jerk reference, not a person who adapts (a real "
        "hand damps such motion, a real user slows down where the tool feels heavy); read these results as "
        "what this model of the task gives, not as a replication of the user study."
    )
    return lines


def _trials(a: Dict[str, Any], protocol: Optional[Dict[str, Any]]) -> List[str]:
    from .trials.analysis import format_table

    lines = ["```", format_table(a), "```", ""] + _self_motion_table(a, protocol)
    if protocol:
        p = protocol["parameters"]
        lines.append(
            f"{protocol['trials']} trials, {protocol['simulated_s']:.0f} s simulated; null-space impedance "
            f"{p['null_stiffness']:g} Nm/rad, damping ratio {p['null_damping_ratio']:g}; real time factor per "
            "core (worker processes sharing the cores; one core alone: bench/bench_studies_trials.py): "
            + ", ".join(f"{c} {f:.1f}x" for c, f in protocol.get("real_time_factor_per_controller", {}).items())
            + "."
        )
        stopped = {c: n for c, n in protocol.get("stopped_trials_per_controller", {}).items() if n}
        if stopped:
            lines.append(
                "Stopped by the robot's joint-speed monitor (a joint beyond its velocity limit, the real arm's "
                "safety stop; these trials are not in the statistics above, only in the simulation figures, up to "
                "the stop): "
                + ", ".join(
                    f"{c} {n} of {protocol['trials'] // len(protocol['controllers'])}" for c, n in stopped.items()
                )
                + "; at joint "
                + ", ".join(f"A{int(j) + 1} {n}" for j, n in protocol.get("stop_joints", {}).items())
                + " (A1 at the base), {:.2f} to {:.2f} s into the trial".format(*protocol["stop_time_range_s"])
                + " (simulation_metrics.csv has each)."
            )
    return lines


def _self_motion_table(a: Dict[str, Any], protocol: Optional[Dict[str, Any]]) -> List[str]:
    """The tool's disturbance and the self-motion per controller (medians over the trials)."""
    simulation = a.get("simulation")
    if not simulation:
        return []
    paired = a.get("paired_path_length") or {}
    lines = [
        r"| controller | tool path / hand path | tool path / fixed_posture's (paired) | max hand-tool lag [mm] | "
        r"mean \|qd\| [rad/s] | mean self-motion \|N qd\| [rad/s] | max \|N qd\| [rad/s] | "
        r"commanded \|qd_s\| [rad/s] | friction power [W] | friction power of the self-motion [W] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    from .trials.analysis import format_number

    for c, row in simulation.items():
        m = {k: v["median"] for k, v in row.items()}
        ratio = paired.get(c, {}).get("median")
        lines.append(
            f"| {c} | {format_number(m['tool_path_ratio'], 3)} | {format_number(ratio, 3)} | {format_number(m['max_hand_lag'], 1, 1000)} | "
            f"{format_number(m['mean_joint_speed'], 3)} | {format_number(m['mean_self_motion_speed'], 3)} | "
            f"{format_number(m['max_self_motion_speed'], 3)} | {format_number(m['mean_commanded_self_motion_speed'], 3)} | "
            f"{format_number(m['friction_power'], 3)} | {format_number(m['self_motion_friction_power'], 4)} |"
        )
    lines += [
        "",
        "Medians over the trials of each controller. The friction power of the self-motion is the "
        "mean of tau_f(qd) . N qd: the joint friction's power along the arm's self-motion.",
    ]
    lines += _work_shares_table(simulation)
    if protocol and protocol.get("self_motion_limits"):
        limits, tau = protocol["self_motion_limits"], protocol.get("time_constant")
        gains = protocol.get("descent_gains", {})
        kp = ", ".join(f"{c} {min(g[0] for g in v):.3g}-{max(g[0] for g in v):.3g}" for c, v in gains.items())
        bound = {k: "inf" if v is None else f"{v:g}" for k, v in limits.items()}  # JSON has no infinity
        lines += [
            "",
            "Self-motion policy of active and elbow_up in this run: |qd_s| <= "
            f"{bound['joint_speed']} rad/s, every link origin <= {bound['link_speed']} m/s, "
            f"|d qd_s/dt| <= {bound['joint_acceleration']} rad/s^2; "
            + (
                f"descent time constant {tau:g} s, giving k_p {kp} over the six start postures."
                if tau
                else "the paper's k_p = 50, w_max = 10 rad/s."
            ),
        ]
    return lines


def _work_shares_table(simulation: Dict[str, Any]) -> List[str]:
    """Where the hand's signed work goes per controller (trial_figures.py), when the run has the shares."""
    from .trials.analysis import format_number

    rows = [(c, row) for c, row in simulation.items() if (row.get("work_share_friction") or {}).get("n")]
    if not rows:
        return []
    lines = [
        "",
        "| controller | felt mass (tool's kinetic energy) | friction felt at the tool | other (self-motion, torque "
        "law) | largest abs(sum - 1) | felt mass, both ways | largest tool tilt [deg] |",
        "|---|---|---|---|---|---|---|",
    ]
    for c, row in rows:
        m = {k: (v or {}).get("median") for k, v in row.items()}
        tilt = row.get("max_tool_tilt_deg") or {}
        lines.append(
            f"| {c} | {format_number(m['work_share_felt_mass'], 3)} | {format_number(m['work_share_friction'], 3)} | "
            f"{format_number(m['work_share_other'], 3)} | {format_number(row['work_share_closure'].get('max'), 3)} | "
            f"{format_number(m.get('work_share_felt_mass_swing'), 3)} | {format_number(tilt.get('median'), 1)} |"
        )
    return lines + [
        "",
        "Where the hand's signed work goes, as shares of it (medians over the trials): the change of the tool's "
        "kinetic energy 1/2 v^T Lambda v, the joint friction along the tool's motion, and the rest (the "
        "self-motion's kinetic energy and friction, and what the torque law takes out beyond gravity); a trial goes "
        "from rest to rest, so the felt mass's signed share is about 0 however heavy the arm, and 'both ways' sums "
        "the absolute changes of the tool's kinetic energy (over the same work; not part of the sum). The three "
        "come from separate flows of the plant's energy balance; abs(sum - 1) is that balance's error (its "
        "largest over the trials). The tilt is the median "
        "of the trials' largest angles between the tool axis and the target normal.",
    ]


def _sensitivity(results: str, folder: str, docs: str) -> List[str]:
    from .trials.sensitivity import format_sensitivity

    s = _load(os.path.join(results, folder, "sensitivity.json"))
    if s is None:
        return ["Not run yet.", ""]
    p = s["protocol_per_cell"]
    holds = [c for c in s["cells"] if c["pattern_holds"]]
    lines = [
        f"Reduced protocol per cell: {p['subjects']} subjects x {p['orders']} orders x {p['repetitions']} "
        f"repetition(s) x {p['controllers']} controllers = {p['trials']} paired trials (seed {p['seed']}); "
        f"{len(s['cells'])} cells in {s['wall_s']:.0f} s. Value: the median over paired trials of active's "
        "length-normalised work divided by the other controller's (below 1: active needs less work); "
        "* marks the cells where the paper's Table I pattern holds (the same Dunn-Sidak 0/1 matrix at "
        f"{s['alpha']:g} and active and fixed_posture below damped and elbow_up).",
        "",
        "```",
        format_sensitivity(s),
        "```",
        "",
    ]
    lines += _figures(results, folder, docs, ["sensitivity.png"])
    lines += [
        "",
        f"The paper's pattern holds in {len(holds)} of {len(s['cells'])} cells"
        + (": " + ", ".join(c["cell"] for c in holds) if holds else "")
        + ".",
    ]
    # Where the robot's joint-speed monitor stopped trials, say which and why.
    stopped = [
        f"{controller} {count} of {c['trials'] // p['controllers']} in {c['cell']}"
        for c in s["cells"]
        for controller, count in c.get("stopped", {}).items()
        if count
    ]
    if stopped:
        lines += [
            "",
            "Trials stopped by the robot's joint-speed monitor (a joint beyond its velocity limit, as the real "
            "arm's safety stop; left out of the ratios): "
            + "; ".join(stopped)
            + ". With beta = 0.01 s/rad the joint friction, the arm's only damping besides zeta, almost "
            "vanishes, and the null-space impedance N^T (K (q* - q) - D qd) is not passive (N changes with q, "
            "and qd^T N^T D qd can be negative): a self-motion can then gain energy instead of losing it, the "
            "most where the fixed posture pulls towards a q* far from the start postures "
            '(docs/method.md, "Choices of this project", has the measurement without the monitor).',
        ]
    return lines


def _joint_speeds(results: str, folder: str) -> str:
    protocol = _load(os.path.join(results, folder, "protocol.json"))
    speeds = (protocol or {}).get("mean_joint_speed_per_controller")
    if not speeds:
        return ""
    return (
        "Mean joint speed |qd| of the arm during the trials: "
        + ", ".join(f"{c} {v:.2f} rad/s" for c, v in speeds.items())
        + "."
    )


#: A section whose results are missing (and have never been reported).
NOT_RUN = "Not run yet."
#: Marks a section copied from the previous report because its results folder was missing.
CARRIED_OVER = "_Carried over from the previous report: {path} was not found when this report was written._"


def _previous_sections(path: str) -> Dict[str, List[str]]:
    """The sections of an existing report by heading (without the heading and any carried-over mark)."""
    if not os.path.isfile(path):
        return {}
    sections: Dict[str, List[str]] = {}
    current: Optional[List[str]] = None
    with open(path) as f:
        for line in f.read().splitlines():
            if line.startswith("## "):
                current = sections.setdefault(line[3:], [])
            elif line.startswith(CARRIED_OVER.split(":")[0]):  # drop the mark and the blank line before it
                if current and not current[-1].strip():
                    current.pop()
            elif current is not None:
                current.append(line)
    return sections


def _carry_over(body: List[str], path: str) -> List[str]:
    """The previous section's body, marked as carried over after its command line."""
    out = list(body)
    while out and not out[-1].strip():
        out.pop()
    at = next((i + 1 for i, line in enumerate(out) if line.startswith("`")), 0)
    return out[:at] + ["", CARRIED_OVER.format(path=path)] + out[at:]


def write_report(
    results: str = "results",
    out: str = os.path.join("docs", "results.md"),
    bench: str = os.path.join("bench", "results", "latest.json"),
    carry_over: bool = True,
) -> str:
    """docs/results.md from the results folders and the benchmark figures in ``bench``. With carry_over,
    a section whose results folder is missing is copied from the existing report (and marked so)
    instead of reading "Not run yet."."""
    docs = os.path.dirname(out) or "."
    os.makedirs(docs, exist_ok=True)
    previous = _previous_sections(out) if carry_over else {}
    lines = [
        "# Results",
        "",
        "Written by `natmotion report` from the results folders; each section names the command that made it. "
        "Paper: Petersen, Bowyer, Rodriguez y Baena, IEEE T-RO 2015 (numbers from docs/method.md).",
        "",
    ]
    for run in (entry for entry in RUNS if entry.has_section):
        folder, title = run.folder, run.title
        input_file = os.path.join(results, folder, run.input_file)
        if not os.path.isfile(input_file) and NOT_RUN not in previous.get(title, [NOT_RUN]):
            lines += [f"## {title}"] + _carry_over(previous[title], input_file) + [""]
            continue
        lines += [f"## {title}", "", f"`{run.command}`", ""]
        if run.kind == "sensitivity":
            lines += _sensitivity(results, folder, docs)
        elif run.kind == "trials":
            a = _load(os.path.join(results, folder, "analysis.json"))
            if a is None:
                lines += [NOT_RUN, ""]
                continue
            lines += _trials(a, _load(os.path.join(results, folder, "protocol.json")))
            lines += [""] + _figures(results, folder, docs, ["cumulative_work.png", "boxplots.png"])
            if protocol_speeds := _joint_speeds(results, folder):
                lines += ["", protocol_speeds]
            lines += [""] + _trials_note(a, _load(os.path.join(results, folder, "protocol.json")))
        else:
            s = _load(os.path.join(results, folder, "summary.json"))
            if s is None:
                lines += [NOT_RUN, ""]
                continue
            lines += {"workspace": _workspace, "tradeoff": _tradeoff, "uncertainty": _uncertainty}[run.kind](s)
            lines += [""] + _captioned_figures(results, folder, docs, s.get("figures", []))
            if s["study"] == "uncertainty":
                lines += [""] + _uncertainty_note(s)
        if folder in NOTES:
            lines += ["", _note_link(NOTES[folder])]
        lines.append("")
    lines += _drive_inertia(results, docs, previous)
    lines += _readings(results)
    lines += _realtime(bench)
    lines += plant_comparison(results)
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    return out


def _note_link(heading: str) -> str:
    """The line that points a section to its measured note in docs/method.md (GitHub's heading anchor)."""
    anchor = re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")
    return f"Notes: [{heading}]({NOTES_DOC}#{anchor}) (docs/method.md, Notes on the results)."


DRIVE_INERTIA_TITLE = "Drive inertia: the workspace study with the drives' reflected inertia (docs/robot-model.md 6)"


def _drive_inertia(results: str, docs: str, previous: Dict[str, List[str]]) -> List[str]:
    """The drive-inertia table and figure (studies/drives.py); carried over while its runs are missing."""
    from .studies import drives

    body = drives.report_lines(results, docs)
    if body:
        return [f"## {DRIVE_INERTIA_TITLE}", "", *body]
    if DRIVE_INERTIA_TITLE in previous:
        missing = os.path.join(results, drives.folder(drives.SCALES[0]), "summary.json")
        return [f"## {DRIVE_INERTIA_TITLE}", *_carry_over(previous[DRIVE_INERTIA_TITLE], missing), ""]
    return []


def plant_comparison(results: str) -> List[str]:
    """The trials on the native and the MuJoCo plant side by side (trials/plants.py); empty until both ran."""
    from .trials.plants import comparison_lines

    table = comparison_lines(results)
    return ["## The trials on both plants", "", *table, ""] if table else []


def _captioned_figures(results: str, folder: str, docs: str, names: List[str]) -> List[str]:
    """Each figure with a caption saying what the paper shows and what ours shows."""
    lines = []
    for name in names:
        images = _figures(results, folder, docs, [name])
        if not images:
            continue
        lines += images + [""]
        if name in CAPTIONS:
            lines += [f"*{CAPTIONS[name]}*", ""]
    return lines[:-1] if lines else lines


def _run_label(p: Dict[str, Any]) -> str:
    method = "controller (22) in simulation" if p["method"] == "simulation" else p["method"]
    return f"{method}, limits {'respected' if p['respect_joint_limits'] else 'ignored'}, beta {p['beta']:g} s/rad"


def _readings(results: str) -> List[str]:
    """Every reading of the paper's workspace numbers (joint limits, beta, F or c_f, m or sqrt(m)) side
    by side, and the one nearest the paper's mean and std."""
    runs = []
    for run in RUNS:
        s = _load(os.path.join(results, run.folder, "summary.json")) if run.kind == "workspace" else None
        if s and s.get("study") == "workspace":
            runs.append((_run_label(s["parameters"]), s))
    if not runs:
        return []
    readings = MASS_READINGS + FRICTION_READINGS
    (pm, ps), (pf, pfs) = PAPER["mass_reduction_pct"], PAPER["friction_reduction_pct"]
    cell = lambda x: "-" if not x or x.get("mean") is None else f"{x['mean']:.2f} ({x['std']:.2f})"  # noqa: E731
    lines = [
        "## Readings of the paper's workspace numbers",
        "",
        'The paper reports the friction result as a "magnitude" of the friction force vectors but optimizes '
        'their squared magnitude c_f (15) ("Friction Force Measure", N^2), and the mass result as the largest '
        "principal component of the mass ellipsoid; it does not say whether the joint limits bound the descents, "
        "nor which beta it used. Every reading from the same optimizations, percent reduction from the local "
        "maximum to the local minimum posture, mean (std):",
        "",
        "| run | "
        + " | ".join(f"{'mass' if key.startswith('mass') else 'friction'}: {head}" for key, head in readings)
        + " |",
        "|---|" + "---|" * len(readings),
        f"| paper (reading not stated) | {pm} ({ps}) | {pm} ({ps}) | {pf} ({pfs}) | {pf} ({pfs}) |",
    ]
    for label, s in runs:
        lines.append(f"| {label} | " + " | ".join(cell(s.get(key)) for key, _ in readings) + " |")
    lines.append("")
    for what, keys, (mean, std) in (("mass", MASS_READINGS, (pm, ps)), ("friction", FRICTION_READINGS, (pf, pfs))):
        candidates = [
            (math.hypot(s[key]["mean"] - mean, s[key]["std"] - std), label, head, s[key])
            for label, s in runs
            for key, head in keys
            if s.get(key) and s[key].get("mean") is not None
        ]
        if candidates:
            distance, _, head, best = min(candidates, key=lambda c: c[0])
            tied = " and ".join(c[1] for c in candidates if c[2] == head and abs(c[0] - distance) < 1e-9)
            lines.append(
                f"Nearest the paper's {what} figure ({mean} % (std {std})) in mean and std together: {tied}, "
                f"{head}: {best['mean']:.2f} % (std {best['std']:.2f}, distance {distance:.2f} points)."
            )
    lines += [
        "The mass columns do not depend on beta (the mass optimizations do not see the friction). The defaults "
        "were not changed to match: `natmotion study workspace` keeps beta = 100 s/rad, respects the joint limits "
        "and reports F and the largest eigenvalue as its headline numbers; the other readings sit beside them in "
        "summary.json (friction_measure_reduction_pct, mass_sqrt_reduction_pct) and trials.csv.",
        "",
    ]
    return lines


#: The real-time step entries of bench/results/latest.json the report shows, with what each is.
STEP_ENTRIES = (
    ("step_active_zoh", "default step: RealtimeStep::step, active 50/50 strategy, zero-order-hold gradient"),
    ("step_dynamics_only", "reference: one 1 ms DP5 step of the arm's dynamics alone"),
    ("step_dynamics_only_kdl", "reference with KDL's ChainDynParam::JntToMass for A"),
)
STEP_FIGURES = (("p50_us", "p50"), ("p99_us", "p99"), ("p999_us", "p99.9"), ("max_us", "max"))


def _realtime(bench: str) -> List[str]:
    """The 1 ms step from the benchmark figures, against the paper's worst case of 0.8 ms."""
    budget = PAPER["step_worst_case_us"]
    lines = [
        "## Real-time step (Fig. 7, V-A) against the paper's 0.8 ms",
        "",
        f"`make bench` (bench/run_all.py, C++ natmotion_bench_step), read from `{bench}`.",
        "",
    ]
    data = _load(bench)
    if data is None:
        return lines + [
            f"{bench} was not found: the benchmark figures are not committed (bench/results/*.json is "
            "git-ignored). Run `make bench` on a quiet machine, then `natmotion report`. The paper: worst "
            f"case {budget / 1000:g} ms per 1 ms step (i7-3770 @ 3.40 GHz, Xenomai, RTnet, OROCOS).",
            "",
        ]
    m = data.get("machine", {})
    load = m.get("load_average")
    lines.append(
        f"Machine: {m.get('cpu_model', 'not stated')}, {m.get('nproc', '?')} usable core(s), kernel "
        f"{m.get('kernel', '?')}, run started {m.get('date', 'at an unstated date')}"
        + (f", load average {', '.join(f'{x:.2f}' for x in load)} at the start" if load else "")
        + "."
    )
    lines += [
        "",
        "| entry | what | " + " | ".join(f"{h} [us]" for _, h in STEP_FIGURES) + " | calls | source |",
        "|---|---|" + "---|" * (len(STEP_FIGURES) + 2),
    ]
    missing = []
    for name, what in STEP_ENTRIES:
        e = data.get(name)
        if not isinstance(e, dict):
            missing.append(f"{name} (the whole entry)")
            continue
        missing += [f"{name}.{key}" for key, _ in STEP_FIGURES if e.get(key) is None]
        lines.append(
            f"| {name} | {what} | "
            + " | ".join(_plain(e.get(key), 1) for key, _ in STEP_FIGURES)
            + f" | {e.get('calls', '-')} | {e.get('source', '-')}, {e.get('date', m.get('date', 'undated'))} |"
        )
    lines.append("")
    step = data.get("step_active_zoh")
    if isinstance(step, dict):
        worst = step.get("max_us")
        verdicts = [
            f"{label} {step[key]:.1f} us ({'within' if step[key] < budget else 'over'} the paper's {budget:g} us)"
            for key, label in (("p99_us", "p99"), ("max_us", "max"))
            if step.get(key) is not None
        ]
        if verdicts:
            lines.append("The default step: " + "; ".join(verdicts) + ".")
        if worst is not None:
            lines.append(
                "The maximum is the worst case the paper's 0.8 ms is read against; on a shared, non-real-time "
                "Linux machine it measures the scheduler as much as the code (see bench/README.md)."
            )
    if missing:
        lines.append("Not in the file: " + ", ".join(missing) + ".")
    lines.append("")
    return lines + _against_peer(data.get("step_against_peer"))


def _against_peer(runs) -> List[str]:
    """The step and the dynamics-only step against the faster Pinocchio peer: medians of bench/run_all.py's
    back-to-back runs, quiet and beside a cache-polluting neighbour (bench/README.md)."""
    if not isinstance(runs, dict) or not runs.get("quiet"):
        return []
    lines = [
        f"Against the peer (Pinocchio's ABA in the same DP5 step, the faster of its two conventions), "
        f"{len(runs['quiet'])} back-to-back runs of {runs.get('steps', '?')} steps each, median:",
        "",
        "| condition | step p50 [us] | step / peer (p50) | dynamics-only / peer (p50) | runs (step / peer) |",
        "|---|---|---|---|---|",
    ]
    for key, label in (("quiet", "quiet"), ("neighbour_runs", f"beside {runs.get('neighbour') or 'a neighbour'}")):
        median = runs.get(key + "_median")
        if not median:
            lines.append(f"| {label} | not measured | | | |")
            continue
        each = ", ".join(f"{r['step_ratio']:.2f}" for r in runs.get(key, []))
        lines.append(
            f"| {label} | {median['step_p50_us']:.1f} | {median['step_ratio']:.2f} | "
            f"{median['dynamics_ratio']:.2f} | {each} |"
        )
    return lines + [""]


def setup(parser: argparse.ArgumentParser):
    parser.description = (
        "docs/results.md from the results folders that 'make results' writes: each study's and the "
        "trials' figures next to the paper's numbers, with the command that made them."
    )
    parser.add_argument("--results", default="results", metavar="DIR", help="results folders")
    parser.add_argument(
        "--out",
        default=os.path.join("docs", "results.md"),
        metavar="FILE",
        help="report file (default docs/results.md); figures go to FILE's folder/figures",
    )
    parser.add_argument(
        "--bench",
        default=os.path.join("bench", "results", "latest.json"),
        metavar="FILE",
        help="benchmark figures for the real-time section (default bench/results/latest.json)",
    )
    parser.add_argument(
        "--no-carry-over",
        action="store_true",
        help="write 'Not run yet.' for a missing results folder instead of keeping the section of the existing report",
    )
    return _run


def _run(args: argparse.Namespace) -> int:
    path = write_report(args.results, args.out, args.bench, carry_over=not args.no_carry_over)
    print(f"wrote {path}")
    return 0
