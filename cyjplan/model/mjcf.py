"""Write the MJCF (MuJoCo) model of a :class:`~cyjplan.model.spec.HandSpec`.

Same tree, frames and shapes as the URDF; capsules are native; the DIP-PIP coupling (Eq. 1) is
an ``<equality><joint>`` with ``polycoef="0 k 0 0 0"``.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pinocchio as pin

from .inertia import link_inertial
from .spec import Box, Capsule, HandSpec, Joint, Link
from .urdf import fmt

_COLORS = {"palm": "0.72 0.74 0.78 1", "thumb": "0.80 0.66 0.52 1"}
_FINGER_COLOR = "0.78 0.79 0.82 1"


def _quat(joint: Joint) -> str:
    R = pin.rpy.rpyToMatrix(*joint.rpy)
    q = pin.Quaternion(R)
    return fmt(q.w, q.x, q.y, q.z)


def _geom(link: Link, indent: str) -> list[str]:
    shape = link.shape
    color = _COLORS.get(link.name.split("_")[0], _FINGER_COLOR)
    name = f"{link.name}_collision"
    if isinstance(shape, Box):
        half = np.array(shape.size) / 2
        return [
            f'{indent}<geom name="{name}" type="box" pos="{fmt(*shape.center)}" '
            f'size="{fmt(*half)}" rgba="{color}"/>'
        ]
    if isinstance(shape, Capsule):
        return [
            f'{indent}<geom name="{name}" type="capsule" fromto="{fmt(*shape.start, *shape.end)}" '
            f'size="{fmt(shape.radius)}" rgba="{color}"/>'
        ]
    return []


def _inertial(link: Link, indent: str) -> str:
    inertial = link_inertial(link)
    i = inertial.inertia
    return (
        f'{indent}<inertial pos="{fmt(*inertial.com)}" mass="{fmt(inertial.mass)}" '
        f'fullinertia="{fmt(i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])}"/>'
    )


def write_mjcf(spec: HandSpec) -> str:
    """Return the MJCF text of the hand, fixed to the world at the palm frame."""
    children: dict[str, list[Joint]] = defaultdict(list)
    for joint in spec.joints:
        children[joint.parent].append(joint)
    links = {link.name: link for link in spec.links}

    def body(link: Link, joint: Joint | None, depth: int) -> list[str]:
        pad = "  " * depth
        if joint is None:
            lines = [f'{pad}<body name="{link.name}" childclass="cyj_hand0">']
        else:
            lines = [
                f'{pad}<body name="{link.name}" pos="{fmt(*joint.xyz)}" quat="{_quat(joint)}">',
                f'{pad}  <joint name="{joint.name}" axis="{fmt(*joint.axis)}" '
                f'range="{fmt(joint.lower, joint.upper)}"/>',
            ]
        lines.append(_inertial(link, pad + "  "))
        lines += _geom(link, pad + "  ")
        for site, xyz in link.sites:
            lines.append(f'{pad}  <site name="{site}" pos="{fmt(*xyz)}"/>')
        for child in children[link.name]:
            lines += body(links[child.child], child, depth + 1)
        lines.append(f"{pad}</body>")
        return lines

    out = [
        "<!-- Generated from robots/cyj_hand0/hand.toml by `python -m cyjplan.model.generate`."
        " Do not edit. -->",
        f'<mujoco model="{spec.name}">',
        '  <compiler angle="radian" autolimits="true"/>',
        '  <option timestep="0.001" integrator="implicitfast"/>',
        "  <default>",
        '    <default class="cyj_hand0">',
        '      <joint damping="0.02" armature="0.0001"/>',
        '      <geom friction="1 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>',
        '      <site size="0.0015" rgba="0.9 0.2 0.2 1" group="4"/>',
        "    </default>",
        "  </default>",
        "  <worldbody>",
    ]
    out += body(links["palm"], None, 2)
    out.append("  </worldbody>")
    out.append("  <contact>")
    for a, b in spec.excluded_pairs():
        out.append(f'    <exclude body1="{a}" body2="{b}"/>')
    out.append("  </contact>")
    out.append("  <equality>")
    for joint in spec.joints:
        if joint.mimic is not None:
            source, k = joint.mimic
            out.append(
                f'    <joint name="{joint.name}_coupling" joint1="{joint.name}" joint2="{source}" '
                f'polycoef="0 {fmt(k)} 0 0 0" solref="0.002 1"/>'
            )
    out.append("  </equality>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"
