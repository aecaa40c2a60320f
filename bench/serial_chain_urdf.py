"""A URDF of a generated serial arm with any number of revolute joints, for the scaling benchmark
(bench/scaling.py). No ROS needed.

The arm has the LWR 4+'s size and mass whatever the number of joints n, so that only the
redundancy grows: 1.1 m from the first joint to the tool point, split into n equal links along
the chain, 15 kg of links in total, and a 0.3 kg tool (a 5 cm cylinder) at the tool point. Joint axes alternate z, y, z, y, ... (the LWR's pattern:
a roll joint, then a pitch joint); limits +-170 deg on the z joints and +-120 deg on the y joints
(the LWR's), 1.9 rad/s. Each link is a solid aluminium-like cylinder whose radius tapers from
7 cm at the base to 4 cm at the tip; its mass is proportional to its volume (radius^2 x length),
its inertia that of the cylinder about its centre of mass (axial m r^2 / 2, transverse
m (3 r^2 + l^2) / 12). Effort limits: twice the static torque of everything beyond the joint held
horizontal (at least 10 Nm), the margin a motor sized for the arm would have.

    python bench/serial_chain_urdf.py 14 > chain14.urdf
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import List

REACH = 1.1  #: first joint to the tool point, along the stretched chain [m]
LINK_MASS = 15.0  #: all links together [kg]
TOOL_LENGTH, TOOL_MASS, TOOL_RADIUS = 0.05, 0.3, 0.03  #: [m], [kg], [m]
BASE_RADIUS, TIP_RADIUS = 0.07, 0.04  #: link radius at the base and at the tip [m]
ROLL_LIMIT, PITCH_LIMIT = math.radians(170.0), math.radians(120.0)  #: [rad]
VELOCITY_LIMIT = 1.9  #: [rad/s]
GRAVITY = 9.81  #: [m/s^2]


def _inertial(mass: float, radius: float, length: float) -> str:
    axial = 0.5 * mass * radius**2
    transverse = mass * (3.0 * radius**2 + length**2) / 12.0
    return (
        f'    <inertial><origin xyz="0 0 {length / 2:.6g}"/><mass value="{mass:.6g}"/>'
        f'<inertia ixx="{transverse:.6g}" iyy="{transverse:.6g}" izz="{axial:.6g}" ixy="0" ixz="0" iyz="0"/>'
        "</inertial>\n"
    )


def serial_chain_urdf(joints: int) -> str:
    """The URDF text of the n-joint arm (links base, link_1 ... link_n, tool)."""
    if isinstance(joints, bool) or not isinstance(joints, int) or joints < 2:
        raise ValueError(f"joints: must be an int >= 2, got {joints!r}")
    length = REACH / joints
    radii = [BASE_RADIUS + (TIP_RADIUS - BASE_RADIUS) * i / (joints - 1) for i in range(joints)]
    volume = sum(r**2 for r in radii) * length
    masses = [LINK_MASS * r**2 * length / volume for r in radii]
    parts: List[str] = [f'<?xml version="1.0"?>\n<robot name="serial_chain_{joints}">\n', '  <link name="base"/>\n']
    for i in range(joints):
        # Static torque at joint i with the rest of the arm held horizontal: each later link's mass at
        # its centre, the tool at the end.
        lever = sum(masses[k] * ((k - i) * length + length / 2) for k in range(i, joints))
        lever += TOOL_MASS * ((joints - i) * length + TOOL_LENGTH / 2)
        effort = max(10.0, 2.0 * GRAVITY * lever)
        axis, limit = ("0 0 1", ROLL_LIMIT) if i % 2 == 0 else ("0 1 0", PITCH_LIMIT)
        parent = "base" if i == 0 else f"link_{i}"
        parts.append(
            f'  <joint name="joint_{i + 1}" type="revolute">\n'
            f'    <parent link="{parent}"/><child link="link_{i + 1}"/>\n'
            f'    <origin xyz="0 0 {0.0 if i == 0 else length:.6g}"/><axis xyz="{axis}"/>\n'
            f'    <limit lower="{-limit:.6f}" upper="{limit:.6f}" velocity="{VELOCITY_LIMIT}" '
            f'effort="{effort:.4g}"/>\n  </joint>\n'
        )
        parts.append(f'  <link name="link_{i + 1}">\n' + _inertial(masses[i], radii[i], length) + "  </link>\n")
    parts.append(
        f'  <joint name="tool_mount" type="fixed">\n    <parent link="link_{joints}"/><child link="tool"/>\n'
        f'    <origin xyz="0 0 {length:.6g}"/>\n  </joint>\n'
    )
    parts.append('  <link name="tool">\n' + _inertial(TOOL_MASS, TOOL_RADIUS, TOOL_LENGTH) + "  </link>\n")
    parts.append("</robot>\n")
    return "".join(parts)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("joints", type=int, help="number of revolute joints (>= 2)")
    args = parser.parse_args()
    try:
        sys.stdout.write(serial_chain_urdf(args.joints))
    except ValueError as error:
        parser.error(str(error))
    return 0


if __name__ == "__main__":
    sys.exit(main())
