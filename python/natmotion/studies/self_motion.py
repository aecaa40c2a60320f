"""The self-motion of one tool pose (Fig. 5b), traced along the null space of J with pose correction."""

from __future__ import annotations

from typing import Dict, List

import numpy as np


def sweep(robot, q0: np.ndarray, joint: int, samples: int = 361, step: float = 0.02) -> Dict[str, List[float]]:
    """Trace the whole self-motion of the tool pose of q0 by predictor-corrector continuation: steps of
    ``step`` [rad] along the null space of J, each put back on the pose by Newton steps (halving the
    step where they fail), until the loop closes. Where a branch cannot go on (a singularity), the other
    direction from q0 is traced as well and the two joined, so the path always passes q0. Joint limits
    are ignored here, to show the whole loop; ``joint`` is the parameter of the plot (Fig. 5b: joint
    3), ``samples`` the points kept (evenly spaced in arc length). A fold of the loop in ``joint``
    shows as two branches."""
    pose = robot.forward_kinematics(q0)
    q0 = np.array(q0, dtype=float)
    forward, closed = _trace(robot, pose, q0, None, step)
    path = forward
    if not closed:
        first = forward[1] - q0 if len(forward) > 1 else None
        backward, _ = _trace(robot, pose, q0, None if first is None else -first, step)
        path = backward[::-1] + forward[1:]
    keep = np.linspace(0, len(path) - 1, min(samples, len(path))).round().astype(int)
    kept = [path[i] for i in keep]
    return {"joint_value": [float(p[joint]) for p in kept], "q": [p.tolist() for p in kept], "closed": closed}


def _trace(robot, pose: np.ndarray, q0: np.ndarray, direction, step: float, max_steps: int = 20000):
    """One branch of the continuation from q0: (path, whether it came back to q0 modulo 2 pi)."""
    q = q0.copy()
    path = [q.copy()]
    for k in range(max_steps):
        null = np.linalg.svd(robot.jacobian(q))[2][-1]
        if direction is not None and null @ direction < 0:
            null = -null
        corrected, length = None, step
        while corrected is None and length >= step / 16:
            corrected = _correct(robot, pose, q + length * null)
            length *= 0.5
        if corrected is None:
            return path, False
        direction = corrected - q
        q = corrected
        path.append(q.copy())
        if k > 10 and np.linalg.norm(_wrapped(q - q0)) < 0.75 * step:  # back at the start (modulo 2 pi)
            return path, True
    return path, False


def _wrapped(d: np.ndarray) -> np.ndarray:
    """Angle differences in (-pi, pi]: a revolute joint that turned by 2 pi is back where it was."""
    return (d + np.pi) % (2 * np.pi) - np.pi


def _correct(robot, pose: np.ndarray, q: np.ndarray):
    """q put back on ``pose`` by exact Newton steps (project_to_pose: 1e-12, or 1e-9 after 30
    steps, limits ignored); None where that fails (a singularity)."""
    from .._core import PoseProjectionOptions, project_to_pose

    result = project_to_pose(robot, pose, q, PoseProjectionOptions(tolerance=1e-12, acceptance=1e-9, max_iterations=30))
    return np.asarray(result.q) if result.converged else None


def wrap_angle(angle: float) -> float:
    """An angle in (-pi, pi] [rad]."""
    wrapped = float(np.mod(angle + np.pi, 2 * np.pi) - np.pi)
    return np.pi if wrapped == -np.pi else wrapped
