"""A named library of hand gestures: the 32 flexed/extended combinations and 11 index gestures.

The paper (Fig. 19) shows the hand making every flexed/extended combination of its five
digits (2^5 = 32, named here by a bit string thumb..little, ``"01000"`` = index flexed) and 11
gestures of the index finger. Each gesture is given by nominal joint angles; the pose is what
the QP IK reaches when it drives the open hand towards them with the self-collision limit on
(:data:`CLEARANCE` between every pair of links), so every pose is within its joint ranges and
free of self-collision, as a real hand's would be (a flexed thumb rests on the flexed fingers
instead of passing through them).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .exceptions import UnknownName
from .hand import Hand
from .ik import (
    CollisionLimit,
    Configuration,
    ConfigurationLimit,
    Convergence,
    PostureTask,
    VelocityLimit,
    converge,
)
from .model.spec import DIGITS, FINGERS

DEG = np.pi / 180.0
#: Smallest distance kept between any two links in a gesture [m].
CLEARANCE = 1e-3

#: A flexed finger [deg] (the DIP follows the PIP, Eq. 1).
FLEXED_FINGER = {"mcp": 80.0, "pip": 95.0}
#: A flexed thumb [deg]: folded across the palm.
FLEXED_THUMB = {
    "thumb_cmc_abd": 20.0,
    "thumb_cmc_flex": 60.0,
    "thumb_cmc_rot": 0.0,
    "thumb_mcp": 50.0,
    "thumb_ip": 60.0,
}

#: The 32 combinations, thumb..little, 1 = flexed.
COMBINATIONS = tuple("".join(bits) for bits in itertools.product("01", repeat=5))

_FIST_OTHERS = {f"{d}_{j}": v for d in ("middle", "ring", "little") for j, v in
                FLEXED_FINGER.items()}
#: The 11 index-finger gestures: index joints [deg] with the other fingers and thumb flexed.
INDEX_GESTURES: dict[str, tuple[str, dict[str, float]]] = {
    "index_point": ("index straight, pointing", {}),
    "index_hook": ("MCP straight, PIP and DIP curled", {"index_pip": 100.0}),
    "index_tabletop": ("MCP at 90 deg, fingers straight", {"index_mcp": 90.0}),
    "index_half": ("half flexed", {"index_mcp": 45.0, "index_pip": 45.0}),
    "index_full": ("fully flexed", {"index_mcp": 85.0, "index_pip": 110.0}),
    "index_claw": ("MCP extended, PIP fully flexed", {"index_pip": 110.0}),
    "index_radial": ("straight, abducted towards the thumb", {"index_mcp_abd": 15.0}),
    "index_ulnar": ("straight, adducted towards the middle finger", {"index_mcp_abd": -12.0}),
    "index_beckon": ("beckoning curl", {"index_mcp": 30.0, "index_pip": 80.0}),
    "index_tap": ("slight flexion, tapping", {"index_mcp": 30.0, "index_pip": 20.0}),
    "index_trigger": ("trigger pull", {"index_mcp": 55.0, "index_pip": 60.0}),
}

GESTURE_NAMES = COMBINATIONS + tuple(INDEX_GESTURES)


@dataclass(frozen=True)
class Gesture:
    """One gesture.

    Attributes:
        name: Bit string (``"01000"``) or index-gesture name.
        description: What it is.
        q: The pose [rad] (model coordinates).
        joint_values: All 21 joint angles by name [rad].
        nominal: The nominal pose it was driven towards [rad].
        min_distance: Smallest self distance [m] over the checked link pairs.
        closest_pair: The pair at that distance.
    """

    name: str
    description: str
    q: np.ndarray = field(repr=False)
    joint_values: dict[str, float] = field(repr=False)
    nominal: np.ndarray = field(repr=False)
    min_distance: float
    closest_pair: tuple[str, str]

    def as_dict(self) -> dict:
        """JSON-ready record: joint values by name [rad] and the smallest self distance [m]."""
        return {
            "description": self.description,
            "joint_values_rad": self.joint_values,
            "min_self_distance_m": self.min_distance,
            "closest_pair": list(self.closest_pair),
        }


def describe(bits: str) -> str:
    """Human words for a combination: ``"01000"`` -> ``"index flexed"``."""
    flexed = [d for d, b in zip(DIGITS, bits, strict=True) if b == "1"]
    if not flexed:
        return "all extended (open hand)"
    if len(flexed) == 5:
        return "all flexed (fist)"
    return " + ".join(flexed) + " flexed"


def nominal_angles(name: str) -> dict[str, float]:
    """The nominal joint angles [deg] of a gesture (joints not named are 0)."""
    if name in INDEX_GESTURES:
        return {**_FIST_OTHERS, **FLEXED_THUMB, **INDEX_GESTURES[name][1]}
    if name not in COMBINATIONS:
        raise UnknownName("gesture", name, GESTURE_NAMES)
    angles: dict[str, float] = {}
    for digit, bit in zip(DIGITS, name, strict=True):
        if bit != "1":
            continue
        if digit == "thumb":
            angles.update(FLEXED_THUMB)
        else:
            angles.update({f"{digit}_{j}": v for j, v in FLEXED_FINGER.items()})
    return angles


def nominal_q(hand: Hand, angles: Mapping[str, float]) -> np.ndarray:
    """The configuration [rad] of nominal joint angles [deg], clipped to the joint ranges."""
    q = hand.neutral()
    for joint, value in angles.items():
        q[hand.joint_index(joint)] = value * DEG
    return np.clip(q, hand.lower, hand.upper)


def reach(
    hand: Hand,
    nominal: np.ndarray,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    ratchet: np.ndarray | None = None,
    steps: int = 200,
    record: bool = False,
) -> Convergence:
    """Drive the open hand to ``nominal`` [rad] with the self-collision limit on.

    A posture task (gain 0.5) within the joint ranges, 1 rad/s and :data:`CLEARANCE` between
    links, 50 ms steps, until a step moves no joint by 1e-6 rad.

    Args:
        hand: The hand.
        nominal: The posture target [rad].
        bounds: Joint bounds ``(lower, upper)`` [rad] (default the joint ranges).
        ratchet: Per coordinate: +1 may only increase, -1 only decrease, 0 stays, any other
            value free (default: all free).
        steps: IK steps at most.
        record: Keep every configuration (:attr:`~cyjplan.ik.Convergence.path`).
    """
    lower, upper = (hand.lower, hand.upper) if bounds is None else bounds
    posture = PostureTask(cost=1.0, gain=0.5)
    posture.set_target(nominal)
    limit = ConfigurationLimit(hand)
    limit.lower, limit.upper = np.array(lower), np.array(upper)
    limits = [
        limit,
        VelocityLimit(hand, velocity=1.0),
        CollisionLimit(hand, safety_distance=CLEARANCE, influence_distance=6e-3, gain=0.3),
    ]

    def hold_ratchet(step: int, configuration: Configuration) -> None:
        assert ratchet is not None
        q = configuration.q
        up, down, hold = ratchet == 1, ratchet == -1, ratchet == 0
        limit.lower = np.where(up | hold, np.maximum(lower, q), lower)
        limit.upper = np.where(down | hold, np.minimum(upper, q), upper)

    return converge(
        Configuration(hand, hand.neutral()), [posture], 0.05, damping=1e-9, limits=limits,
        max_steps=steps, tolerance=1e-6, norm_ord=np.inf, bounds=(lower, upper),
        before_step=None if ratchet is None else hold_ratchet, record=record,
    )


def gesture(hand: Hand, name: str) -> Gesture:
    """Compute one gesture (see the module docstring).

    Args:
        hand: The hand.
        name: A name from :data:`GESTURE_NAMES`.
    """
    description = INDEX_GESTURES[name][0] if name in INDEX_GESTURES else (
        describe(name) if name in COMBINATIONS else ""
    )
    nominal = nominal_q(hand, nominal_angles(name))
    q = np.array(reach(hand, nominal).q)
    distance, pair = hand.min_self_distance(q)
    return Gesture(name, description, q, hand.joint_values(q), nominal, distance, pair)


def gestures(hand: Hand, names: Sequence[str] = GESTURE_NAMES) -> dict[str, Gesture]:
    """Compute a set of gestures (default all 43), by name."""
    return {name: gesture(hand, name) for name in names}


def contact_sheet(
    hand: Hand,
    path: str | Path,
    library: Mapping[str, Gesture] | None = None,
    names: Sequence[str] = COMBINATIONS,
    columns: int = 8,
    view: str = "palmar",
    tile: int = 240,
) -> Path:
    """Render gestures (default the 32 combinations) as one labelled PNG grid.

    Args:
        hand: The hand.
        path: The PNG to write.
        library: Precomputed gestures (computed when None).
        names: Which gestures, in reading order.
        columns: Tiles per row.
        view: A camera view of :mod:`cyjplan.render`.
        tile: Tile side [pixels].
    """
    from .render import render_configurations, save_png

    library = library if library is not None else gestures(hand, names)
    rows = []
    for start in range(0, len(names), columns):
        chunk = list(names[start : start + columns])
        image = render_configurations(
            hand, [library[n].q for n in chunk], chunk, view, size=(tile, tile)
        )
        if len(chunk) < columns:
            pad = np.full((tile, tile * (columns - len(chunk)), 3), 255, dtype=image.dtype)
            image = np.concatenate([image, pad], axis=1)
        rows.append(image)
    return save_png(np.concatenate(rows, axis=0), path)


__all__ = [
    "COMBINATIONS",
    "FINGERS",
    "GESTURE_NAMES",
    "INDEX_GESTURES",
    "Gesture",
    "contact_sheet",
    "describe",
    "gesture",
    "gestures",
    "nominal_angles",
    "nominal_q",
    "reach",
]
