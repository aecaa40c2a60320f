"""What the viewer draws, computed from the model (numpy only), and how it is drawn (viser).

``readout()`` gathers, at one configuration, everything the scene and the GUI numbers show:

- the joint frame origins and the tool point (``Robot.body_positions``), joined by capsules;
- the tool pose;
- the principal effective masses of Lambda_v at the tool (eigenvalues, [kg]) and their axes
  (eigenvectors, base frame): the mass ellipsoid, semi-axis ``MASS_SCALE`` [m/kg] times the mass;
- the three friction force vectors of eq. (15): F_i = Jv_bar^T tau_f(Jv_bar s e_i), the force the
  hand feels at the tool when it starts to move it at the potential speed s [m/s] along base axis
  e_i ([N]); the friction magnitude is sqrt(sum_i |F_i|^2) = sqrt(c_f), the quantity the workspace
  study reports;
- the joint speed of the self-motion |N qd| (2-norm over the joints, [rad/s]), N = I - J_bar J the
  dynamically consistent null-space projector: the part of the joint motion that leaves the tool
  where it is;
- each joint's distance to its nearest limit as a fraction of half its range (1 = mid-range,
  0 = at a limit), which colours the joint.

``ArmDrawing`` draws one such readout into a viser scene under a name prefix; several drawings
(the live arm, the ghost of the local optimum, the postures of a study row) share the code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Tuple

import numpy as np

from ..controllers import pose_to_step_input

#: Semi-axis length of the mass ellipsoid per kilogram of effective mass, in [m/kg].
MASS_SCALE = 0.05
#: Masses above this are drawn at this size (near a singularity the largest mass grows without
#: bound), in [kg]; the GUI still shows the true number.
MASS_DRAW_CAP = 20.0
#: Length of the scale bar next to the ellipsoid, in [kg].
MASS_BAR = 2.0
#: Length of a friction force arrow per newton, in [m/N].
FRICTION_SCALE = 0.01
#: Radius of the link capsules and of the joint spheres, in [m].
LINK_RADIUS = 0.035
JOINT_RADIUS = 0.045
#: Colours (RGB 0-255).
LINK_COLOR = (235, 120, 30)
ELLIPSOID_COLOR = (60, 140, 230)
GHOST_COLOR = (80, 100, 150)
AXIS_COLORS = ((220, 50, 50), (40, 170, 60), (50, 90, 220))


@dataclass
class Readout:
    """Everything drawn and reported at one configuration (units in the module docstring)."""

    q: np.ndarray
    body_positions: np.ndarray  #: (chain joints + 2, 3) base origin, joint frame origins, tool point [m]
    tool_pose: np.ndarray  #: 4x4
    masses: np.ndarray  #: (3,) principal effective masses, largest first [kg]
    mass_axes: np.ndarray  #: (3, 3) columns: the principal axes, right-handed
    friction_forces: np.ndarray  #: (3, 3) rows: F_i of eq. (15) [N]
    self_motion_speed: float  #: |N qd| [rad/s]
    #: per chain joint (a coupled mimic joint: its coordinate's), distance to the nearest limit / half range, in [0, 1]
    limit_fraction: np.ndarray

    @property
    def largest_mass(self) -> float:
        return float(self.masses[0])

    @property
    def friction_magnitude(self) -> float:
        return float(np.sqrt(np.sum(self.friction_forces**2)))


def principal_masses(lambda_v_inv: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Principal effective masses (1 / eigenvalues of Lambda_v^-1, largest first, inf where an
    eigenvalue is not positive) and the axes as the columns of a proper rotation matrix."""
    eigenvalues, axes = np.linalg.eigh(0.5 * (lambda_v_inv + lambda_v_inv.T))
    with np.errstate(divide="ignore"):
        masses = np.where(eigenvalues > 0.0, 1.0 / np.maximum(eigenvalues, 1e-300), math.inf)
    order = np.argsort(-masses)
    masses, axes = masses[order], axes[:, order]
    if np.linalg.det(axes) < 0.0:
        axes[:, 2] = -axes[:, 2]
    return masses, axes


def friction_forces(ops: Any, friction: Any, speed: float) -> np.ndarray:
    """Rows F_i = Jv_bar^T tau_f(Jv_bar s e_i), i = x, y, z of the base frame (eq. 15), in [N]."""
    jv_bar = np.asarray(ops.jv_bar)
    potential_joint_speeds = jv_bar * speed  # column i: Jv_bar s e_i, [rad/s]
    torques = np.asarray(friction.torque(potential_joint_speeds.T))  # (3, n), [Nm]
    return torques @ jv_bar


def limit_fraction(robot: Any, q: np.ndarray) -> np.ndarray:
    """min(q - lower, upper - q) / (half the range), clipped to [0, 1]; 1 for continuous joints."""
    lower, upper = np.asarray(robot.lower_limits), np.asarray(robot.upper_limits)
    half = 0.5 * (upper - lower)
    distance = np.minimum(q - lower, upper - q)
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where(np.isfinite(half), distance / half, 1.0)
    return np.clip(fraction, 0.0, 1.0)


def readout(
    robot: Any, friction: Any, speed: float, q: Sequence[float], qd: Optional[Sequence[float]] = None
) -> Readout:
    """The Readout of ``robot`` at q (and joint speed qd, zero if None); friction a FrictionModel,
    speed the potential tool speed of eq. (15) in [m/s]."""
    q = np.asarray(q, dtype=float)
    qd = np.zeros_like(q) if qd is None else np.asarray(qd, dtype=float)
    ops = robot.operational_space(q)
    masses, axes = principal_masses(np.asarray(ops.lambda_v_inv))
    return Readout(
        q=q,
        body_positions=np.asarray(robot.body_positions(q)),
        tool_pose=np.asarray(ops.tool_pose),
        masses=masses,
        mass_axes=axes,
        friction_forces=friction_forces(ops, friction, speed),
        self_motion_speed=float(np.linalg.norm(np.asarray(ops.nullspace) @ qd)),
        limit_fraction=limit_fraction(robot, q)[np.asarray(robot.chain_coordinates, dtype=int)],
    )


def rotation_wxyz(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a 3x3 rotation matrix."""
    pose = np.eye(4)
    pose[:3, :3] = rotation
    return pose_to_step_input(pose)[1]


def wxyz_rotation(wxyz: Sequence[float]) -> np.ndarray:
    """3x3 rotation matrix of a quaternion (w, x, y, z) (normalised first)."""
    w, x, y, z = np.asarray(wxyz, dtype=float) / np.linalg.norm(wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def segment_placement(a: np.ndarray, b: np.ndarray) -> Tuple[np.ndarray, np.ndarray, float]:
    """Centre, orientation (wxyz) taking z onto b - a, and length of the segment a -> b."""
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    length = float(np.linalg.norm(d))
    z = d / length if length > 0 else np.array([0.0, 0.0, 1.0])
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return 0.5 * (np.asarray(a) + np.asarray(b)), rotation_wxyz(np.column_stack([x, y, z])), length


def limit_color(fraction: float) -> Tuple[int, int, int]:
    """Green at mid-range through yellow to red at a limit."""
    f = float(np.clip(fraction, 0.0, 1.0))
    if f >= 0.5:
        t = (f - 0.5) / 0.5
        return (int(round(230 * (1 - t) + 40 * t)), int(round(200 * (1 - t) + 180 * t)), 40)
    t = f / 0.5
    return (220, int(round(30 * (1 - t) + 200 * t)), 30)


def _ellipse_rings(axes: np.ndarray, semi: np.ndarray, samples: int = 48) -> np.ndarray:
    """Line segments (3 * samples, 2, 3) of the three principal ellipses (the belts), about the origin."""
    angles = np.linspace(0.0, 2.0 * math.pi, samples + 1)
    segments = []
    for i, j in ((0, 1), (1, 2), (0, 2)):
        ring = np.outer(np.cos(angles), axes[:, i] * semi[i]) + np.outer(np.sin(angles), axes[:, j] * semi[j])
        segments.append(np.stack([ring[:-1], ring[1:]], axis=1))
    return np.concatenate(segments)


class ArmDrawing:
    """A Readout drawn into a viser scene under ``prefix``: capsules for the links, spheres for the
    joints (coloured by limit distance), the tool frame, and optionally the mass ellipsoid with its
    belts and scale bar and the friction force arrows. ``ghost`` draws translucent grey links only.
    Every node is created already in place, so a page that loads mid-way shows a consistent arm."""

    def __init__(
        self,
        scene: Any,
        prefix: str,
        first: Readout,
        ghost: bool = False,
        decorations: bool = True,
        offset: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        self._ghost = ghost
        self._decorations = decorations and not ghost
        self._offset = np.asarray(offset, dtype=float)
        points = first.body_positions
        self._segments = [
            (i, i + 1) for i in range(len(points) - 1) if np.linalg.norm(points[i + 1] - points[i]) > 1e-6
        ]
        g = self._geometry(first)
        look = dict(
            opacity=0.45 if ghost else None,
            color=GHOST_COLOR if ghost else LINK_COLOR,
            cast_shadow=False,
            receive_shadow=False,
        )
        self._links = [
            scene.add_cylinder(
                f"{prefix}/link{i}", radius=LINK_RADIUS, height=length, position=centre, wxyz=wxyz, **look
            )
            for (i, _), (centre, wxyz, length) in zip(self._segments, g["links"])
        ]
        # a sphere on every point: the base origin, each joint frame origin and the tool point
        self._joints = [
            scene.add_icosphere(
                f"{prefix}/joint{k}",
                radius=JOINT_RADIUS,
                subdivisions=2,
                position=p,
                **dict(look, color=g["joint_colors"][k] if not ghost else look["color"]),
            )
            for k, p in enumerate(g["points"])
        ]
        self._tool = (
            None
            if ghost
            else scene.add_frame(
                f"{prefix}/tool", axes_length=0.12, axes_radius=0.006, position=g["tool_point"], wxyz=g["tool_wxyz"]
            )
        )
        if self._decorations:
            self._ellipsoid = scene.add_icosphere(
                f"{prefix}/mass_ellipsoid",
                radius=1.0,
                color=ELLIPSOID_COLOR,
                opacity=0.35,
                subdivisions=3,
                cast_shadow=False,
                receive_shadow=False,
                scale=g["semi"],
                position=g["tool_point"],
                wxyz=g["mass_wxyz"],
            )
            self._belts = scene.add_line_segments(
                f"{prefix}/mass_belts", points=g["belts"], colors=ELLIPSOID_COLOR, thickness=0.004
            )
            bar = np.array([[[0.0, 0.0, 0.0], [MASS_SCALE * MASS_BAR, 0.0, 0.0]]], dtype=np.float32)
            self._bar = scene.add_line_segments(
                f"{prefix}/mass_bar", points=bar, colors=(20, 20, 20), thickness=0.006, position=g["bar_start"]
            )
            self._bar_label = scene.add_label(f"{prefix}/mass_bar_label", f"{MASS_BAR:g} kg", position=g["bar_end"])
            self._arrows = scene.add_arrows(
                f"{prefix}/friction",
                points=g["arrows"],
                colors=np.array(AXIS_COLORS, dtype=np.uint8),
                shaft_radius=0.006,
                head_radius=0.014,
                head_length=0.03,
            )

    def _geometry(self, r: Readout) -> dict:
        points = r.body_positions + self._offset
        tool_point = r.tool_pose[:3, 3] + self._offset
        g = {
            "points": points,
            "links": [segment_placement(points[i], points[j]) for i, j in self._segments],
            "joint_colors": [LINK_COLOR] + [limit_color(f) for f in r.limit_fraction] + [LINK_COLOR],
            "tool_point": tool_point,
            "tool_wxyz": rotation_wxyz(r.tool_pose[:3, :3]),
        }
        if self._decorations:
            semi = MASS_SCALE * np.minimum(r.masses, MASS_DRAW_CAP)
            bar_start = tool_point + np.array([0.0, 0.0, float(semi[0]) + 0.05])
            ends = tool_point + FRICTION_SCALE * r.friction_forces
            g.update(
                semi=tuple(float(x) for x in semi),
                mass_wxyz=rotation_wxyz(r.mass_axes),
                belts=(_ellipse_rings(r.mass_axes, semi) + tool_point).astype(np.float32),
                bar_start=bar_start,
                bar_end=bar_start + np.array([MASS_SCALE * MASS_BAR, 0.0, 0.0]),
                arrows=np.stack([np.repeat(tool_point[None, :], 3, axis=0), ends], axis=1).astype(np.float32),
            )
        return g

    def update(self, r: Readout) -> None:
        g = self._geometry(r)
        for handle, (centre, wxyz, _) in zip(self._links, g["links"]):
            handle.position, handle.wxyz = centre, wxyz
        for k, handle in enumerate(self._joints):
            handle.position = g["points"][k]
            if not self._ghost:
                handle.color = g["joint_colors"][k]
        if self._tool is not None:
            self._tool.position, self._tool.wxyz = g["tool_point"], g["tool_wxyz"]
        if self._decorations:
            self._ellipsoid.position, self._ellipsoid.wxyz, self._ellipsoid.scale = (
                g["tool_point"],
                g["mass_wxyz"],
                g["semi"],
            )
            self._belts.points = g["belts"]
            self._bar.position = g["bar_start"]
            self._bar_label.position = g["bar_end"]
            self._arrows.points = g["arrows"]

    def set_visible(self, visible: bool) -> None:
        for handle in self._links + self._joints:
            handle.visible = visible
