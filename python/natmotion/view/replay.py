"""``natmotion view --replay PATH``: a recorded trial, or one row of a study, in the browser.

- A trial CSV (natmotion.trials.format): the file holds the tool pose over time but not the joint
  angles, so the arm is re-simulated: the start posture is the inverse kinematics of the first
  pose from the simulated trials' nominal posture (for 7 joints; else the viewer's default start),
  and the recorded poses, interpolated to the 1 ms period (linear in position, slerp in
  orientation), are fed to the real RealtimeStep of the trial's controller (make_step with its
  defaults, as the simulated trials use it; "active" for a controller name make_step does not
  know). The re-simulated arm is the step's q_D, not the recorded robot's q (a trial file has
  none). The GUI has a time slider and a play switch; the tool path is drawn.
- A study's trials.csv (one row per start pose, natmotion.studies): the postures of one row
  (``--row``, counted from 0) side by side, 1.3 m apart along the base y axis: the start q0 and
  every optimum the row holds (columns ``<label>_q``: mass_min, mass_max, friction_min, ...), each
  with its mass ellipsoid and friction force vectors, its label and its largest mass and friction
  magnitude.
"""

from __future__ import annotations

import csv
import threading
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from .._core import AtanFriction, MeasureTerm, Robot, StepStatus
from ..controllers import STRATEGIES, make_step
from .scene import ArmDrawing, readout, wxyz_rotation
from .server import default_start, new_server, slerp

#: Distance between the postures of a study row, along the base y axis, in [m].
SIDE_BY_SIDE_SPACING = 1.3
#: The step's control period, in [s].
DT = 1e-3


def replay_kind(path: Path) -> str:
    """'trial' for a trial file, 'study' for a study's trials.csv (a ``q0`` column); ValueError else."""
    from ..trials.format import TRIAL_COLUMNS

    with open(path, newline="") as f:
        header = next(csv.reader(f), [])
    header = [h.strip() for h in header]
    if "q0" in header:
        return "study"
    if all(c in header for c in TRIAL_COLUMNS):
        return "trial"
    raise ValueError(
        f"{path}: neither a trial file (columns {', '.join(TRIAL_COLUMNS[:8])}, ...) "
        f"nor a study's trials.csv (a q0 column)"
    )


def study_postures(path: Path, row: int, dof: int) -> List[Tuple[str, np.ndarray]]:
    """(label, q) of row ``row`` of a study's trials.csv: ('start', q0) and every '<label>_q' column."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not 0 <= row < len(rows):
        raise ValueError(f"--row: {path} has rows 0 to {len(rows) - 1}, got {row}")
    postures = []
    for column, text in rows[row].items():
        if column != "q0" and not column.endswith("_q"):
            continue
        try:
            q = np.array([float(x) for x in text.split(";")])
        except ValueError:
            raise ValueError(f"{path}: row {row}, column '{column}': not ';'-separated numbers") from None
        if q.size != dof:
            raise ValueError(f"{path}: row {row}, column '{column}': {q.size} joint values, the robot has {dof}")
        postures.append(("start" if column == "q0" else column[:-2], q))
    return postures


def resimulate_trial(robot: Robot, frame: Any) -> Dict[str, Any]:
    """Joint angles at every sample of a trial (read_trial's DataFrame), re-simulated with the real
    step of the trial's controller at 1 ms: {'time', 'q' (M, n), 'positions' (M, 3), 'strategy',
    'rejected' (steps the step did not accept)}."""
    from ..trials.simulate import NOMINAL_POSTURE, inverse_kinematics

    times = frame["time"].to_numpy(dtype=float)
    positions = frame[["px", "py", "pz"]].to_numpy(dtype=float)
    quaternions = frame[["qw", "qx", "qy", "qz"]].to_numpy(dtype=float)
    quaternions = quaternions / np.linalg.norm(quaternions, axis=1, keepdims=True)
    first = np.eye(4)
    first[:3, 3] = positions[0]
    first[:3, :3] = wxyz_rotation(quaternions[0])
    # the simulated trials' arm starts on the branch of their nominal posture
    seed = NOMINAL_POSTURE if robot.dof == NOMINAL_POSTURE.size else default_start(robot)
    q_start = inverse_kinematics(robot, first, seed)
    controller = str(frame["controller"].iloc[0])
    strategy = controller if controller in STRATEGIES else "active"
    step = make_step(robot, strategy, q0=q_start)
    q = np.empty((times.size, robot.dof))
    q[0] = q_start
    rejected = 0
    for k in range(1, times.size):
        steps = max(1, int(round((times[k] - times[k - 1]) / DT)))
        for j in range(1, steps + 1):
            s = j / steps
            p = positions[k - 1] + s * (positions[k] - positions[k - 1])
            status = step.step(p, slerp(quaternions[k - 1], quaternions[k], s))
            rejected += status != StepStatus.ok
        q[k] = np.asarray(step.q_desired)
    return {"time": times - times[0], "q": q, "positions": positions, "strategy": strategy, "rejected": rejected}


class ReplayViewer:
    """A viser server showing a replay (no step thread for a study row; a play thread for a trial)."""

    def __init__(
        self,
        load_robot: Callable[[], Robot],
        path: Path,
        row: int = 0,
        host: str = "127.0.0.1",
        port: Optional[int] = None,
        progress: Optional[Callable[[str], None]] = None,
    ) -> None:
        self._robot = load_robot()
        self._friction = AtanFriction(self._robot.dof)
        self._speed = MeasureTerm.DEFAULT_LINEAR_SPEED
        self.kind = replay_kind(path)
        self.host = host
        say = progress or (lambda _: None)
        if self.kind == "trial":
            from ..trials.format import read_trial

            say(f"re-simulating {path} with the real step ...")
            self.trial = resimulate_trial(self._robot, read_trial(path))
            say(
                f"{self.trial['time'][-1]:.1f} s, strategy {self.trial['strategy']}, "
                f"{self.trial['rejected']} rejected steps"
            )
        else:
            self.postures = study_postures(path, row, self._robot.dof)
        if self.kind == "trial":
            self.server = new_server(host, port)
        else:
            width = SIDE_BY_SIDE_SPACING * len(self.postures) + 1.0
            self.server = new_server(
                host, port, (0.0, SIDE_BY_SIDE_SPACING * (len(self.postures) - 1) / 2, 0.0), (2.0, width)
            )
        self.port = int(self.server.get_port())
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        if self.kind == "trial":
            self._build_trial()
        else:
            self._build_study()

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}/"

    def start(self) -> "ReplayViewer":
        if self._thread is not None:
            self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread.is_alive():
            self._thread.join(timeout=5.0)
        self.server.stop()

    def __enter__(self) -> "ReplayViewer":
        return self.start()

    def __exit__(self, *exc: Any) -> None:
        self.stop()

    def _readout(self, q: np.ndarray) -> Any:
        return readout(self._robot, self._friction, self._speed, q)

    def _build_study(self) -> None:
        scene, gui = self.server.scene, self.server.gui
        with gui.add_folder("Postures"):
            for k, (label, q) in enumerate(self.postures):
                offset = (0.0, SIDE_BY_SIDE_SPACING * k, 0.0)
                r = self._readout(q)
                ArmDrawing(scene, f"/{label}", r, offset=offset)
                scene.add_label(f"/{label}_label", label, position=np.asarray(offset) + [0.0, 0.0, 1.25])
                gui.add_markdown(
                    f"**{label}**: largest mass {r.largest_mass:.3f} kg, friction {r.friction_magnitude:.3f} N"
                )

    def _build_trial(self) -> None:
        scene, gui = self.server.scene, self.server.gui
        trial = self.trial
        path = trial["positions"]
        scene.add_line_segments(
            "/tool_path",
            points=np.stack([path[:-1], path[1:]], axis=1).astype(np.float32),
            colors=(90, 90, 90),
            thickness=0.003,
        )
        arm = ArmDrawing(scene, "/arm", self._readout(trial["q"][0]))
        duration = float(trial["time"][-1])
        with gui.add_folder("Replay"):
            slider = gui.add_slider("time [s]", 0.0, duration, 0.01, 0.0)
            playing = gui.add_checkbox("play", True)
            mass = gui.add_number("largest mass [kg]", 0.0, step=0.001, disabled=True)
            friction = gui.add_number("friction magnitude [N]", 0.0, step=0.001, disabled=True)

        def show(t: float) -> None:
            k = int(np.clip(np.searchsorted(trial["time"], t), 0, len(trial["time"]) - 1))
            r = self._readout(trial["q"][k])
            arm.update(r)
            mass.value, friction.value = round(r.largest_mass, 3), round(r.friction_magnitude, 3)

        lock = threading.Lock()

        def on_slider(_: Any) -> None:
            with lock:
                show(float(slider.value))

        slider.on_update(on_slider)

        def play() -> None:
            wall = time.perf_counter()
            while not self._stop.wait(0.04):
                now = time.perf_counter()
                if playing.value:
                    t = float(slider.value) + (now - wall)
                    slider.value = t if t <= duration else 0.0  # calls on_slider
                wall = now

        self._thread = threading.Thread(target=play, name="natmotion-replay", daemon=True)
