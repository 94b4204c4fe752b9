"""The hand specification: one data file (``robots/cyj_hand0/hand.toml``) read into SI dataclasses.

Everything else (URDF, MJCF, the Pinocchio model, collision shapes, named poses) is derived from
:class:`HandSpec`. The file is in millimetres, degrees and grams; this module converts them once.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import ModelError
from ..paths import robot_dir
from ..units import DEG, GRAM, MM

DIGITS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")
"""The five digits, thumb to little."""
FINGERS: tuple[str, ...] = ("index", "middle", "ring", "little")
"""The four fingers (the digits but the thumb)."""
PHALANGES: tuple[str, ...] = ("proximal", "middle", "distal")
"""A finger's phalanges, proximal first."""

JOINT_NAMES: tuple[str, ...] = (
    "thumb_cmc_abd",
    "thumb_cmc_flex",
    "thumb_cmc_rot",
    "thumb_mcp",
    "thumb_ip",
    *(f"{finger}_{joint}" for finger in FINGERS for joint in ("mcp_abd", "mcp", "pip", "dip")),
)
"""The 21 joint angles, in the hand model's order (``Hand.joint_names``)."""


@dataclass(frozen=True)
class Capsule:
    """A capsule between two points of its link frame.

    Attributes:
        start: Segment start in the link frame [m].
        end: Segment end in the link frame [m].
        radius: Radius [m].
    """

    start: tuple[float, float, float]
    end: tuple[float, float, float]
    radius: float

    @property
    def length(self) -> float:
        """Segment length (without the caps) [m]."""
        return float(np.linalg.norm(np.subtract(self.end, self.start)))


@dataclass(frozen=True)
class Box:
    """A box centred at ``center`` of its link frame, axis-aligned, sides ``size`` [m]."""

    center: tuple[float, float, float]
    size: tuple[float, float, float]


@dataclass(frozen=True)
class Link:
    """A rigid link: mass [kg], collision shape, and named points (sites) in its frame [m]."""

    name: str
    mass: float
    shape: Capsule | Box | None
    sites: tuple[tuple[str, tuple[float, float, float]], ...] = ()


@dataclass(frozen=True)
class Joint:
    """A revolute joint.

    Attributes:
        name: Joint name.
        parent: Parent link name.
        child: Child link name.
        xyz: Joint origin in the parent link frame [m].
        rpy: Joint frame orientation (roll, pitch, yaw) relative to the parent [rad].
        axis: Unit rotation axis in the joint frame.
        lower: Lower limit [rad].
        upper: Upper limit [rad].
        mimic: ``(joint, multiplier)`` when this joint follows another (Eq. 1), else None.
    """

    name: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    mimic: tuple[str, float] | None = None


@dataclass(frozen=True)
class HandSpec:
    """The whole hand: links, joints (tree order), named poses, coupling constant."""

    name: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    coupling_k: float
    total_mass: float
    poses: dict[str, dict[str, float]] = field(default_factory=dict)
    source: Path | None = None

    @property
    def joint_names(self) -> tuple[str, ...]:
        """All 21 joint names in tree order."""
        return tuple(j.name for j in self.joints)

    @property
    def site_names(self) -> tuple[str, ...]:
        """Every named point on the hand."""
        return tuple(name for link in self.links for name, _ in link.sites)

    def link(self, name: str) -> Link:
        """Return the link called ``name``."""
        for link in self.links:
            if link.name == name:
                return link
        from ..exceptions import UnknownName

        raise UnknownName("link", name, [lk.name for lk in self.links])

    def parent_of(self, link: str) -> str | None:
        """Return the parent link of ``link`` (None for the palm)."""
        for joint in self.joints:
            if joint.child == link:
                return joint.parent
        return None

    def excluded_pairs(self) -> tuple[tuple[str, str], ...]:
        """Link pairs that touch by construction and are never checked for collision.

        A link and its nearest ancestor that has a shape (skipping shapeless links such as
        the MCP knuckle) overlap at their joint; the thumb metacarpal sits in the thenar
        region of the palm.
        """
        shaped = {lk.name for lk in self.links if lk.shape is not None}
        pairs: set[tuple[str, str]] = set()
        for link in shaped:
            parent = self.parent_of(link)
            while parent is not None and parent not in shaped:
                parent = self.parent_of(parent)
            if parent is not None:
                first, second = sorted((link, parent))
                pairs.add((first, second))
        pairs.add(("palm", "thumb_metacarpal"))
        return tuple(sorted(pairs))


def _vec(values: Any, scale: float, what: str) -> tuple[float, float, float]:
    array = np.asarray(values, dtype=float)
    if array.shape != (3,):
        raise ModelError(f"{what}: expected 3 numbers, got {values!r}")
    return (float(array[0] * scale), float(array[1] * scale), float(array[2] * scale))


def _range(values: Any, what: str) -> tuple[float, float]:
    lower, upper = (float(v) * DEG for v in values)
    if not lower < upper:
        raise ModelError(f"{what}: empty range {values!r}")
    return lower, upper


def _finger(name: str, common: dict[str, Any], own: dict[str, Any], k: float):
    data = {**common, **own}
    lengths = (data["proximal_mm"] * MM, data["middle_mm"] * MM, data["distal_mm"] * MM)
    radii = [r * MM for r in data["radius_mm"]]
    masses = [m * GRAM for m in data["phalanx_mass_g"]]
    links = [Link(f"{name}_knuckle", data["knuckle_mass_g"] * GRAM, None)]
    for i, phalanx in enumerate(PHALANGES):
        length, radius = lengths[i], radii[i]
        # The distal capsule's rounded end reaches the D-H end point (the tip).
        end = length - radius if phalanx == "distal" else length
        sites = [
            (f"{name}_{phalanx}_pad", (0.5 * length, 0.0, -radius)),
            (f"{name}_{phalanx}_radial", (0.5 * length, radius, 0.0)),
        ]
        if phalanx == "distal":
            sites.append((f"{name}_tip", (length, 0.0, 0.0)))
            sites.append((f"{name}_tip_pad", (length - radius, 0.0, -radius)))
        links.append(
            Link(
                f"{name}_{phalanx}",
                masses[i],
                Capsule((0.0, 0.0, 0.0), (end, 0.0, 0.0), radius),
                tuple(sites),
            )
        )
    y_axis = (0.0, 1.0, 0.0)
    joints = [
        Joint(
            f"{name}_mcp_abd",
            "palm",
            f"{name}_knuckle",
            _vec(data["mcp_mm"], MM, f"{name}.mcp_mm"),
            _vec(data["rpy_deg"], DEG, f"{name}.rpy_deg"),
            (0.0, 0.0, 1.0),
            *_range(data["mcp_abd_deg"], f"{name}.mcp_abd_deg"),
        ),
        Joint(
            f"{name}_mcp", f"{name}_knuckle", f"{name}_proximal", (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0), y_axis, *_range(data["mcp_deg"], "mcp_deg"),
        ),
        Joint(
            f"{name}_pip", f"{name}_proximal", f"{name}_middle", (lengths[0], 0.0, 0.0),
            (0.0, 0.0, 0.0), y_axis, *_range(data["pip_deg"], "pip_deg"),
        ),
        Joint(
            f"{name}_dip", f"{name}_middle", f"{name}_distal", (lengths[1], 0.0, 0.0),
            (0.0, 0.0, 0.0), y_axis, *_range(data["dip_deg"], "dip_deg"),
            mimic=(f"{name}_pip", k),
        ),
    ]
    return links, joints


def _thumb(data: dict[str, Any]):
    links: list[Link] = []
    joints: list[Joint] = []
    parent = "palm"
    sites_by_link: dict[str, list[tuple[str, tuple[float, float, float]]]] = {}
    for site, (link, *xyz) in data.get("sites", {}).items():
        sites_by_link.setdefault(link, []).append((site, _vec(xyz, MM, site)))
    for i, jd in enumerate(data["joints"]):
        xyz = _vec(jd["xyz_mm"], MM, jd["name"])
        rpy = _vec(jd["rpy_deg"], DEG, jd["name"])
        if i == 0:
            xyz = _vec(data["base_mm"], MM, "thumb.base_mm")
            rpy = _vec(data["base_rpy_deg"], DEG, "thumb.base_rpy_deg")
        axis = _vec(jd["axis"], 1.0, jd["name"])
        axis = _vec(np.divide(axis, np.linalg.norm(axis)), 1.0, jd["name"])
        shape = None
        if "radius_mm" in jd:
            shape = Capsule(
                _vec(jd["capsule_from_mm"], MM, jd["name"]),
                _vec(jd["capsule_to_mm"], MM, jd["name"]),
                jd["radius_mm"] * MM,
            )
        child = jd["child"]
        links.append(
            Link(child, jd["mass_g"] * GRAM, shape, tuple(sites_by_link.pop(child, ())))
        )
        joints.append(
            Joint(jd["name"], parent, child, xyz, rpy, axis, *_range(jd["range_deg"], jd["name"]))
        )
        parent = child
    if sites_by_link:
        raise ModelError(f"thumb sites on unknown links: {sorted(sites_by_link)}")
    return links, joints


def load_spec(path: str | Path | None = None) -> HandSpec:
    """Read the hand specification.

    Args:
        path: A ``hand.toml``; default ``robots/cyj_hand0/hand.toml``.

    Returns:
        The specification in SI units (m, rad, kg).
    """
    path = Path(path) if path is not None else robot_dir() / "hand.toml"
    try:
        raw = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ModelError(f"cannot read hand spec {path}: {e}") from e
    k = float(raw["coupling_k"])
    palm = raw["palm"]
    palm_sites = tuple((n, _vec(v, MM, n)) for n, v in palm.get("sites", {}).items())
    links = [
        Link(
            "palm",
            palm["mass_g"] * GRAM,
            Box(_vec(palm["box_center_mm"], MM, "palm"), _vec(palm["box_size_mm"], MM, "palm")),
            palm_sites,
        )
    ]
    joints: list[Joint] = []
    thumb_links, thumb_joints = _thumb(raw["thumb"])
    links += thumb_links
    joints += thumb_joints
    for name in FINGERS:
        finger_links, finger_joints = _finger(name, raw["finger"], raw["digits"][name], k)
        links += finger_links
        joints += finger_joints
    _add_kapandji_sites(links)
    joint_names = {j.name for j in joints}
    poses = {}
    for pose, values in raw.get("poses", {}).items():
        unknown = set(values) - joint_names
        if unknown:
            raise ModelError(f"pose {pose!r} names unknown joints {sorted(unknown)}")
        poses[pose] = {j: float(v) * DEG for j, v in values.items()}
    spec = HandSpec(
        name=raw["name"],
        links=tuple(links),
        joints=tuple(joints),
        coupling_k=k,
        total_mass=float(raw["total_mass_g"]) * GRAM,
        poses=poses,
        source=path,
    )
    if len(spec.joints) != 21:
        raise ModelError(f"the CYJ Hand-0 has 21 joints, the spec gives {len(spec.joints)}")
    return spec


def _add_kapandji_sites(links: list[Link]) -> None:
    """Add the Kapandji targets 1-9 (10 is on the palm) as sites on the finger links."""
    targets = {
        "index_proximal": [("kapandji_1", "radial", 0.5)],
        "index_middle": [("kapandji_2", "radial", 0.5)],
        "index_distal": [("kapandji_3", "tip", 0.0)],
        "middle_distal": [("kapandji_4", "tip", 0.0)],
        "ring_distal": [("kapandji_5", "tip", 0.0)],
        "little_distal": [("kapandji_6", "tip", 0.0), ("kapandji_7", "crease", 0.0)],
        "little_middle": [("kapandji_8", "crease", 0.0)],
        "little_proximal": [("kapandji_9", "crease", 0.15)],
    }
    for i, link in enumerate(links):
        if link.name not in targets or not isinstance(link.shape, Capsule):
            continue
        capsule = link.shape
        length = capsule.end[0] + (capsule.radius if link.name.endswith("distal") else 0.0)
        extra = []
        for site, where, fraction in targets[link.name]:
            if where == "radial":
                point = (fraction * length, capsule.radius, 0.0)
            elif where == "tip":
                point = (length - capsule.radius, 0.0, -capsule.radius)
            else:
                point = (fraction * length, 0.0, -capsule.radius)
            extra.append((site, point))
        links[i] = Link(link.name, link.mass, link.shape, link.sites + tuple(extra))
