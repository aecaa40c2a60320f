"""The results runs, as data: one registry that ``make results`` runs (``python -m natmotion.runs``) and that
``natmotion report`` reads (each section's title, the command it names, and the kind of result it renders).

Standard library only: the registry is read before any study runs.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

#: the drive-inertia scales S of the workspace study with the drives' reflected inertia (studies/drives.py)
DRIVE_SCALES = (0.0, 0.1, 0.3, 1.0)

#: natmotion's command line, as a program of this interpreter
CLI = "import sys; from natmotion.cli import main; sys.exit(main(sys.argv[1:]))"

#: what a run's folder holds, and so which file the report reads and how it renders it
KINDS = ("workspace", "tradeoff", "uncertainty", "trials", "sensitivity", "drives")


@dataclass(frozen=True)
class Run:
    """One results folder: ``natmotion <args> --out <results>/<folder>`` makes it."""

    folder: str
    title: str  # the report's section heading ("" for runs another section shows)
    args: Tuple[str, ...]
    kind: str

    @property
    def command(self) -> str:
        """The command as the report prints it (results/ as the results folder)."""
        return " ".join(("natmotion", *self.args, "--out", f"results/{self.folder}"))

    @property
    def input_file(self) -> str:
        """The file of the folder the report reads."""
        return {"trials": "analysis.json", "sensitivity": "sensitivity.json"}.get(self.kind, "summary.json")

    @property
    def has_section(self) -> bool:
        """False for the drive-inertia runs: the report's drive-inertia section shows them together."""
        return self.kind != "drives"


def drive_folder(scale: float) -> str:
    """The results folder of the workspace run at drive-inertia scale ``scale``."""
    return f"workspace_drives_{scale:g}"


def _workspace(folder: str, title: str, *args: str) -> Run:
    return Run(folder, title, ("study", "workspace", *args), "workspace")


def _trials(folder: str, title: str, *args: str) -> Run:
    return Run(folder, title, ("trials", "run", *args), "trials")


RUNS: Tuple[Run, ...] = (
    _workspace(
        "workspace",
        "Workspace study (Fig. 2), the paper's controller (22) in simulation, joint limits respected",
        "--compare-methods",
    ),
    _workspace(
        "workspace_kinematic", "Workspace study, kinematic path, joint limits respected", "--method", "kinematic"
    ),
    _workspace(
        "workspace_ignore_limits",
        "Workspace study, kinematic path, joint limits ignored after the start pose",
        *("--method", "kinematic", "--joint-limits", "ignore"),
    ),
    _workspace(
        "workspace_beta_small",
        "Workspace study, kinematic path, near-viscous friction beta = 0.01 s/rad",
        *("--method", "kinematic", "--beta", "0.01"),
    ),
    _workspace(
        "workspace_ignore_limits_beta_small",
        "Workspace study, kinematic path, joint limits ignored after the start pose, beta = 0.01 s/rad",
        *("--method", "kinematic", "--joint-limits", "ignore", "--beta", "0.01"),
    ),
    *(
        Run(
            drive_folder(s),
            "",
            ("study", "workspace", "--method", "kinematic", "--drive-inertia-scale", f"{s:g}"),
            "drives",
        )
        for s in DRIVE_SCALES
    ),
    Run(
        "tradeoff",
        "Trade-off study (Figs. 3-5), kinematic path",
        ("study", "tradeoff", "--method", "kinematic"),
        "tradeoff",
    ),
    Run(
        "tradeoff_beta_small",
        "Trade-off study (Figs. 3-5), kinematic path, beta = 0.01 s/rad",
        ("study", "tradeoff", "--method", "kinematic", "--beta", "0.01"),
        "tradeoff",
    ),
    Run("uncertainty", "Model uncertainty (Fig. 6), kinematic path", ("study", "uncertainty"), "uncertainty"),
    Run(
        "uncertainty_inertia_single_pose",
        "Inertia uncertainty, the earlier work's design: one pose, 1000 estimates",
        ("study", "uncertainty", "--kinds", "inertia", "--poses", "1", "--trials", "1000"),
        "uncertainty",
    ),
    _trials("trials", "Simulated hands-on trials (Figs. 9-10, Table I)"),
    _trials(
        "trials_controller_links",
        "The same trials with the robot's torque law on the link model (the drives' inertia unknown to it)",
        *("--controller-drives", "without"),
    ),
    _trials(
        "trials_damping_0.7",
        "Sensitivity: the same trials with null-space damping ratio 0.7 instead of the paper's 0.1",
        *("--null-damping-ratio", "0.7"),
    ),
    _trials(
        "trials_paper_gains",
        "The same trials with the paper's unbounded descent (k_p = 50, w_max = 10 rad/s, no "
        "self-motion bounds): what the self-motion policy changes",
        *("--time-constant", "0", "--self-motion-speed", "inf", "--link-speed", "inf"),
        *("--self-motion-acceleration", "inf"),
    ),
    Run(
        "trials_sensitivity",
        "Sensitivity map: active against the other three over self-motion speed bound x null-space "
        "damping ratio x beta",
        ("trials", "sensitivity"),
        "sensitivity",
    ),
    _trials("trials_mujoco", "The same trials on the MuJoCo plant (docs/mujoco.md)", "--plant", "mujoco"),
    _trials(
        "trials_mujoco_controller_links",
        "The same trials on the MuJoCo plant with the robot's torque law on the link model",
        *("--plant", "mujoco", "--controller-drives", "without"),
    ),
)


def run(runs: Sequence[Run], results: str) -> int:
    """Run each of ``runs`` in turn into ``results``; the first that fails stops the rest (its exit status)."""
    for number, entry in enumerate(runs, start=1):
        out = os.path.join(results, entry.folder)
        print(f"natmotion.runs: [{number}/{len(runs)}] {entry.command}", flush=True)
        started = time.monotonic()
        # Each run in a process of its own (this interpreter, natmotion's command line): a run's memory and
        # worker pools end with it, and the registry stays below the command line in the imports.
        status = subprocess.run([sys.executable, "-c", CLI, *entry.args, "--out", out]).returncode
        if status:
            print(f"natmotion.runs: {entry.folder} failed (exit {status}); later runs not started", file=sys.stderr)
            return status
        print(f"natmotion.runs: {entry.folder} done in {time.monotonic() - started:.0f} s", flush=True)
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m natmotion.runs",
        description="Every study and trial run of docs/results.md (make results), in order; then run "
        "`natmotion report`.",
    )
    parser.add_argument("--results", default="results", metavar="DIR", help="results folders (default results)")
    parser.add_argument("--only", nargs="+", metavar="FOLDER", help="only these runs (their folder names)")
    parser.add_argument("--list", action="store_true", help="print the commands and exit")
    args = parser.parse_args(argv)
    chosen = RUNS
    if args.only:
        known = {entry.folder for entry in RUNS}
        unknown = [name for name in args.only if name not in known]
        if unknown:
            parser.error(f"--only: no run named {', '.join(unknown)} (known: {', '.join(sorted(known))})")
        chosen = tuple(entry for entry in RUNS if entry.folder in args.only)
    if args.list:
        for entry in chosen:
            print(entry.command)
        return 0
    return run(chosen, args.results)


if __name__ == "__main__":
    sys.exit(main())
