"""The self-motion of one tool pose (Fig. 5b), traced along the null space of J with pose correction."""

from __future__ import annotations

from typing import Dict, List

import numpy as np


def _pose_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """[p_target - p; rotation vector of R_target R^T] (base frame)."""
    r = target[:3, :3] @ current[:3, :3].T
    angle = np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    s = np.linalg.norm(axis)
    w = np.zeros(3) if s < 1e-15 else axis / s * angle
    return np.concatenate([target[:3, 3] - current[:3, 3], w])


def sweep(robot, q0: np.ndarray, joint: int, samples: int = 361, step: float = 0.02) -> Dict[str, List[float]]:
    """Trace the whole self-motion of the tool pose of q0 by predictor-corrector continuation: steps of
    ``step`` [rad] along the null space of J, each put back on the pose by Newton steps, until the loop
    closes (or 20 000 steps). Joint limits are ignored here, to show the whole loop; ``joint`` is the
    parameter of the plot (Fig. 5b: joint 3), ``samples`` the points kept (evenly spaced in arc length).
    A fold of the loop in ``joint`` shows as two branches."""
    pose = robot.forward_kinematics(q0)
    q = np.array(q0, dtype=float)
    direction = None
    path = [q.copy()]
    for k in range(20000):
        null = np.linalg.svd(robot.jacobian(q))[2][-1]
        if direction is not None and null @ direction < 0:
            null = -null
        direction = null
        trial = q + step * null
        corrected = _correct(robot, pose, trial)
        if corrected is None:
            break
        q = corrected
        path.append(q.copy())
        if k > 10 and np.linalg.norm(_wrapped(q - q0)) < 0.75 * step:  # back at the start (modulo 2 pi)
            break
    keep = np.linspace(0, len(path) - 1, min(samples, len(path))).round().astype(int)
    kept = [path[i] for i in keep]
    return {"joint_value": [float(p[joint]) for p in kept], "q": [p.tolist() for p in kept],
            "closed": bool(len(path) > 12 and np.linalg.norm(_wrapped(path[-1] - q0)) < step)}


def _wrapped(d: np.ndarray) -> np.ndarray:
    """Angle differences in (-pi, pi]: a revolute joint that turned by 2 pi is back where it was."""
    return (d + np.pi) % (2 * np.pi) - np.pi


def _correct(robot, pose: np.ndarray, q: np.ndarray, iterations: int = 30):
    for _ in range(iterations):
        e = _pose_error(pose, robot.forward_kinematics(q))
        if np.linalg.norm(e) < 1e-12:
            return q
        j = robot.jacobian(q)
        q = q + j.T @ np.linalg.solve(j @ j.T, e)
    return q if np.linalg.norm(_pose_error(pose, robot.forward_kinematics(q))) < 1e-9 else None
