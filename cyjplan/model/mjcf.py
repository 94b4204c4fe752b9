"""Write the MJCF (MuJoCo) model of a :class:`~cyjplan.model.spec.HandSpec`.

Same tree, frames and shapes as the URDF; capsules are native; the DIP-PIP coupling (Eq. 1) is
an ``<equality><joint>`` with ``polycoef="0 k 0 0 0"``. Tendons, when given, are MuJoCo spatial
tendons through sites (:class:`SpatialTendon`); this module only writes them: where the sites
go is the tendon layer's business (:mod:`cyjplan.tendons.model`).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..exceptions import ModelError
from .inertia import link_inertial
from .spec import Box, Capsule, HandSpec, Joint, Link
from .urdf import fmt

_COLORS = {"palm": "0.72 0.74 0.78 1", "thumb": "0.80 0.66 0.52 1"}
_FINGER_COLOR = "0.78 0.79 0.82 1"
# Tendon colours by kind; tendons sit in group 3 (hidden unless ``opt.tendongroup[3]`` is set),
# their sites in group 4, so pictures of the hand do not change.
_TENDON_COLORS = {
    "motor": "0.85 0.15 0.10 1",
    "sma": "0.10 0.35 0.85 1",
    "spring": "0.15 0.65 0.25 1",
}
TENDON_WIDTH = 0.275e-3
"""Drawn tendon radius [m]: the 0.55 mm fishing line."""


@dataclass(frozen=True)
class TendonSite:
    """One tendon anchor: a site on a body.

    Attributes:
        name: Site name (unique in the model).
        body: Name of the link (MJCF body) the site is fixed to.
        position: Position in that link's frame, in [m].
    """

    name: str
    body: str
    position: tuple[float, float, float]


@dataclass(frozen=True)
class SpatialTendon:
    """A MuJoCo spatial tendon: straight segments through its sites, in order.

    Attributes:
        name: Tendon name (a channel or spring name).
        kind: ``"motor"``, ``"sma"`` or ``"spring"`` (sets the drawing class).
        sites: The anchors, from the proximal end to the insertion.
        stiffness: Spring rate in [N/m] (0 for an actuated tendon).
        springlength: Length in [m] at which the spring force is zero (None: no spring).
    """

    name: str
    kind: str
    sites: tuple[TendonSite, ...]
    stiffness: float = 0.0
    springlength: float | None = None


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


def _tendon(tendon: SpatialTendon) -> list[str]:
    spring = ""
    if tendon.springlength is not None:
        spring = f' stiffness="{fmt(tendon.stiffness)}" springlength="{fmt(tendon.springlength)}"'
    lines = [f'    <spatial name="{tendon.name}" class="cyj_{tendon.kind}"{spring}>']
    lines += [f'      <site site="{site.name}"/>' for site in tendon.sites]
    lines.append("    </spatial>")
    return lines


def write_mjcf(spec: HandSpec, tendons: Sequence[SpatialTendon] = ()) -> str:
    """Return the MJCF text of the hand, fixed to the world at the palm frame.

    Args:
        spec: The hand.
        tendons: Spatial tendons to add (their sites are placed in their bodies).
    """
    tree = _BodyTree(spec, tendons)
    out = [
        "<!-- Generated from robots/cyj_hand0/hand.toml by `python -m cyjplan.tendons.generate`."
        " Do not edit. -->",
        f'<mujoco model="{spec.name}">',
        '  <compiler angle="radian" autolimits="true"/>',
        '  <option timestep="0.001" integrator="implicitfast"/>',
    ]
    out += _defaults(bool(tendons))
    out.append("  <worldbody>")
    out += tree.body(tree.links["palm"], None, 2)
    out.append("  </worldbody>")
    out += _contact(spec)
    out += _equality(spec)
    if tendons:
        out.append("  <tendon>")
        for tendon in tendons:
            out += _tendon(tendon)
        out.append("  </tendon>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"


class _BodyTree:
    """The kinematic tree as nested ``<body>`` elements, with the tendon sites in their bodies."""

    def __init__(self, spec: HandSpec, tendons: Sequence[SpatialTendon]):
        self.children: dict[str, list[Joint]] = defaultdict(list)
        for joint in spec.joints:
            self.children[joint.parent].append(joint)
        self.links = {link.name: link for link in spec.links}
        self.sites: dict[str, list[TendonSite]] = defaultdict(list)
        for tendon in tendons:
            if tendon.kind not in _TENDON_COLORS:
                raise ModelError(f"tendon {tendon.name}: unknown kind {tendon.kind!r}")
            for site in tendon.sites:
                if site.body not in self.links:
                    raise ModelError(f"tendon site {site.name} on unknown body {site.body!r}")
                self.sites[site.body].append(site)

    def body(self, link: Link, joint: Joint | None, depth: int) -> list[str]:
        """The element of ``link`` (moved by ``joint``, None at the root) and its subtree."""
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
        for anchor in self.sites[link.name]:
            lines.append(
                f'{pad}  <site name="{anchor.name}" class="cyj_tendon_site" '
                f'pos="{fmt(*anchor.position)}"/>'
            )
        for child in self.children[link.name]:
            lines += self.body(self.links[child.child], child, depth + 1)
        lines.append(f"{pad}</body>")
        return lines


def _defaults(tendons: bool) -> list[str]:
    """The ``<default>`` classes: the hand's joints, geoms and sites, and the tendons'."""
    out = [
        "  <default>",
        '    <default class="cyj_hand0">',
        '      <joint damping="0.02" armature="0.0001"/>',
        '      <geom friction="1 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>',
        '      <site size="0.0015" rgba="0.9 0.2 0.2 1" group="4"/>',
    ]
    if tendons:
        out += [
            '      <default class="cyj_tendon_site">',
            '        <site size="0.0005" rgba="0.95 0.85 0.1 1" group="4"/>',
            "      </default>",
        ]
        for kind, color in _TENDON_COLORS.items():
            out += [
                f'      <default class="cyj_{kind}">',
                f'        <tendon width="{fmt(TENDON_WIDTH)}" rgba="{color}" group="3"/>',
                "      </default>",
            ]
    return out + ["    </default>", "  </default>"]


def _contact(spec: HandSpec) -> list[str]:
    """The body pairs that never collide (``<contact><exclude>``)."""
    out = ["  <contact>"]
    for a, b in spec.excluded_pairs():
        out.append(f'    <exclude body1="{a}" body2="{b}"/>')
    return out + ["  </contact>"]


def _equality(spec: HandSpec) -> list[str]:
    """The joint couplings (Eq. 1) as ``<equality><joint>`` constraints."""
    out = ["  <equality>"]
    for joint in spec.joints:
        if joint.mimic is not None:
            source, k = joint.mimic
            out.append(
                f'    <joint name="{joint.name}_coupling" joint1="{joint.name}" joint2="{source}" '
                f'polycoef="0 {fmt(k)} 0 0 0" solref="0.002 1"/>'
            )
    return out + ["  </equality>"]
