"""Write the URDF of a :class:`~cyjplan.model.spec.HandSpec`.

urdfdom (inside Pinocchio 4.1) rejects ``<capsule>``, so each capsule is written as a cylinder
and two spheres; :mod:`cyjplan.hand` builds the collision model as true capsules from the spec.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .inertia import link_inertial, segment_rotation
from .spec import Box, Capsule, HandSpec, Link


def fmt(*values: float) -> str:
    """Format numbers for the generated files (stable, 9 significant digits)."""
    return " ".join(f"{float(v):.9g}" if abs(v) > 1e-15 else "0" for v in values)


def _origin(xyz, R: np.ndarray | None = None) -> str:
    rpy = pin.rpy.matrixToRpy(R) if R is not None else np.zeros(3)
    return f'<origin xyz="{fmt(*xyz)}" rpy="{fmt(*rpy)}"/>'


def _shapes(link: Link) -> list[str]:
    shape = link.shape
    if isinstance(shape, Box):
        return [f'{_origin(shape.center)}<geometry><box size="{fmt(*shape.size)}"/></geometry>']
    if isinstance(shape, Capsule):
        start, end = np.array(shape.start), np.array(shape.end)
        R = segment_rotation(start, end)
        r = shape.radius
        return [
            f"{_origin(0.5 * (start + end), R)}"
            f'<geometry><cylinder radius="{fmt(r)}" length="{fmt(shape.length)}"/></geometry>',
            f'{_origin(start)}<geometry><sphere radius="{fmt(r)}"/></geometry>',
            f'{_origin(end)}<geometry><sphere radius="{fmt(r)}"/></geometry>',
        ]
    return []


def _link(link: Link) -> str:
    inertial = link_inertial(link)
    inertia = inertial.inertia
    lines = [f'  <link name="{link.name}">', "    <inertial>"]
    lines.append(f"      {_origin(inertial.com)}")
    lines.append(f'      <mass value="{fmt(inertial.mass)}"/>')
    lines.append(
        f'      <inertia ixx="{fmt(inertia[0, 0])}" ixy="{fmt(inertia[0, 1])}" '
        f'ixz="{fmt(inertia[0, 2])}" iyy="{fmt(inertia[1, 1])}" iyz="{fmt(inertia[1, 2])}" '
        f'izz="{fmt(inertia[2, 2])}"/>'
    )
    lines.append("    </inertial>")
    for body in _shapes(link):
        lines.append(f"    <visual>{body}</visual>")
        lines.append(f"    <collision>{body}</collision>")
    lines.append("  </link>")
    for site, xyz in link.sites:
        lines.append(f'  <link name="{site}"/>')
        lines.append(f'  <joint name="{site}_fixed" type="fixed">')
        lines.append(f'    <parent link="{link.name}"/><child link="{site}"/>{_origin(xyz)}')
        lines.append("  </joint>")
    return "\n".join(lines)


def write_urdf(spec: HandSpec) -> str:
    """Return the URDF text of the hand; DIP joints carry ``<mimic>`` of their PIP (Eq. 1)."""
    parts = [
        '<?xml version="1.0"?>',
        "<!-- Generated from robots/cyj_hand0/hand.toml by `python -m cyjplan.tendons.generate`."
        " Do not edit. -->",
        f'<robot name="{spec.name}">',
    ]
    parts += [_link(link) for link in spec.links]
    for joint in spec.joints:
        R = pin.rpy.rpyToMatrix(*joint.rpy)
        parts.append(f'  <joint name="{joint.name}" type="revolute">')
        parts.append(f'    <parent link="{joint.parent}"/><child link="{joint.child}"/>')
        parts.append(f"    {_origin(joint.xyz, R)}")
        parts.append(f'    <axis xyz="{fmt(*joint.axis)}"/>')
        parts.append(
            f'    <limit lower="{fmt(joint.lower)}" upper="{fmt(joint.upper)}" '
            'effort="10" velocity="2"/>'
        )
        if joint.mimic is not None:
            source, k = joint.mimic
            parts.append(f'    <mimic joint="{source}" multiplier="{fmt(k)}"/>')
        parts.append("  </joint>")
    parts.append("</robot>")
    return "\n".join(parts) + "\n"
