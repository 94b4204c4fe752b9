"""The result of grasp synthesis: :class:`Grasp` and its :class:`Contact` records.

A grasp is data: :meth:`Grasp.save` writes it as JSON (``"format": "cyjplan.grasp"``, version
:data:`VERSION`, SI units) with the object it holds and, given the motion, its pre-grasp and
squeeze states; :meth:`Grasp.load` and :func:`read_grasp` read it back exactly. The format:
``docs/viewer.md``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from .grasp_format import (
    STATES,
    UNITS,
    GraspFormatError,
    ObjectReference,
    array,
    check_header,
    encode,
    encode_array,
    field,
    motion_states,
    number,
    typed,
)
from .holding import HoldingAllocation
from .quality import GraspQuality

if TYPE_CHECKING:
    from ..hand import Hand
    from ..objects import GraspObject

FORMAT = "cyjplan.grasp"
"""The ``"format"`` field of a grasp file."""

VERSION = 1
"""The grasp file version this module reads and writes."""


@dataclass(frozen=True)
class Contact:
    """One hand-object contact.

    Attributes:
        link: The hand link (or ``"palm"``) touching the object.
        position: Contact point on the object's surface, object frame [m].
        normal: Outward object normal there, object frame (unit).
        distance: Signed link-object distance [m] (negative: overlap).
    """

    link: str
    position: np.ndarray
    normal: np.ndarray
    distance: float


@dataclass(frozen=True)
class Grasp:
    """A grasp of one object in one posture.

    Attributes:
        posture: The posture id.
        object: The object's name.
        q: Hand configuration [rad] (read-only, ``hand.q_names`` order).
        wrist: 4x4 placement of the hand base (palm frame) in the object frame [m].
        contacts: The contacts, object frame: soft-finger contacts (torsional friction,
            :mod:`cyjplan.grasp.quality`), several per link where a capsule lies along the
            surface (samples of its axis within 1 mm of the object: a line patch).
        quality: Force closure and Ferrari-Canny epsilon of the contacts.
        force_closure: Whether the contacts reach force closure.
        resists_load: Whether the contacts hold the object's weight in the posture's
            lifting direction (what hook and platform grasps need instead of closure).
        allocation: Tendon tensions holding the object's weight in 6 directions.
        feasible: Whether the actuators hold the object's mass (in the directions the
            posture must hold it).
        max_object_mass: Largest mass the actuators hold in this grasp [kg].
        penetration: Deepest hand-object overlap, measured with python-fcl [m].
        self_distance: Smallest distance between two hand links [m].
        support: What the object rests on before the grasp (:mod:`cyjplan.grasp.support`).
        support_clearance: Smallest distance from the hand to that support [m] (inf for the
            hand itself).
        solve_time: Wall time of the synthesis [s].
        seed: The seed index that produced it.
    """

    posture: str
    object: str
    q: np.ndarray
    wrist: np.ndarray
    contacts: tuple[Contact, ...]
    quality: GraspQuality
    force_closure: bool
    resists_load: bool
    allocation: HoldingAllocation
    feasible: bool
    max_object_mass: float
    penetration: float
    self_distance: float
    support: str
    support_clearance: float
    solve_time: float
    seed: int

    @property
    def object_pose(self) -> pin.SE3:
        """The object's placement in the palm frame."""
        return pin.SE3(self.wrist).inverse()

    @property
    def contact_links(self) -> tuple[str, ...]:
        """Links in contact."""
        return tuple(c.link for c in self.contacts)

    # ---- files ----------------------------------------------------------------------------
    def save(self, path: str | Path, hand: Hand | None = None,
             obj: GraspObject | ObjectReference | str | None = None, motion: Any = None,
             scale: float | None = None) -> Path:
        """Write the grasp as a JSON file (floats at full precision); returns the path.

        Args:
            path: The file to write.
            hand: The hand (names of ``q`` and of the channels); :func:`cyjplan.load_hand`'s
                if None.
            obj: The object held (its reference is saved); the catalogue object
                :attr:`object` names if None.
            motion: The grasp's motion (:func:`cyjplan.plan_motion`): its pre-grasp, grasp and
                squeeze states are saved too.
            scale: The scale ``obj`` was read from its mesh file with [m per file unit]
                (None: found from the file, :meth:`ObjectReference.of`).
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        document = grasp_document(self, hand, obj, motion, scale)
        path.write_text(json.dumps(document, indent=1, allow_nan=False) + "\n")
        return path

    @classmethod
    def load(cls, path: str | Path) -> Grasp:
        """Read a grasp file written by :meth:`save` (:func:`read_grasp` gives the rest).

        Raises:
            GraspFormatError: The file is unreadable or not the format (the field is named).
        """
        return read_grasp(path).grasp


@dataclass(frozen=True)
class GraspRecord:
    """Everything a grasp file holds.

    Attributes:
        grasp: The grasp.
        object: The object it holds.
        q_names: Names of ``q``'s coordinates [rad].
        channels: Names of the allocation's tension columns [N].
        states: ``{"pregrasp" | "grasp" | "squeeze": (q [rad], wrist 4x4 [m])}`` from the
            motion, empty when none was saved.
    """

    grasp: Grasp
    object: ObjectReference
    q_names: tuple[str, ...]
    channels: tuple[str, ...]
    states: Mapping[str, tuple[np.ndarray, np.ndarray]]


def grasp_document(grasp: Grasp, hand: Hand | None = None,
                   obj: GraspObject | ObjectReference | str | None = None, motion: Any = None,
                   scale: float | None = None) -> dict[str, Any]:
    """The JSON document of :meth:`Grasp.save` (plain Python values)."""
    if hand is None:
        from ..hand import load_hand

        hand = load_hand()
    reference = obj if isinstance(obj, ObjectReference) else ObjectReference.of(
        grasp.object if obj is None else obj, scale)
    states = motion_states(motion) if motion is not None else {}
    allocation = grasp.allocation
    return {
        "format": FORMAT, "version": VERSION, "units": UNITS, "hand": hand.spec.name,
        "posture": grasp.posture, "seed": grasp.seed,
        "object": {**reference.to_dict(), "pose": encode_array(grasp.object_pose.homogeneous)},
        "q_names": list(hand.q_names),
        "q": encode_array(grasp.q),
        "q_by_name": dict(zip(hand.q_names, encode_array(grasp.q), strict=True)),
        "wrist": encode_array(grasp.wrist),
        "contacts": {
            "links": list(grasp.contact_links),
            "points": encode_array(np.reshape([c.position for c in grasp.contacts], (-1, 3))),
            "normals": encode_array(np.reshape([c.normal for c in grasp.contacts], (-1, 3))),
            "distances": encode_array([c.distance for c in grasp.contacts]),
        },
        "quality": {f.name: _plain(getattr(grasp.quality, f.name)) for f in fields(GraspQuality)},
        "force_closure": bool(grasp.force_closure),
        "resists_load": bool(grasp.resists_load),
        "feasible": bool(grasp.feasible),
        "capacity": {"max_object_mass": encode(grasp.max_object_mass)},
        "allocation": {
            "channels": [c.name for c in hand.channels],
            "directions": encode_array(allocation.directions),
            "mass": encode(allocation.mass),
            "feasible": [bool(v) for v in allocation.feasible],
            "tensions": encode_array(allocation.tensions),
            "utilization": encode(allocation.utilization),
        },
        **{name: encode(getattr(grasp, name))
           for name in ("penetration", "self_distance", "support_clearance", "solve_time")},
        "support": grasp.support,
        "states": {state: {"q": encode_array(q), "wrist": encode_array(w)}
                   for state, (q, w) in states.items()},
    }


def _plain(value: Any) -> Any:
    """A scalar as JSON: None, a bool, an int, or a float as :func:`encode` writes it."""
    if value is None or isinstance(value, bool | np.bool_):
        return None if value is None else bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    return encode(value)


def read_grasp(path: str | Path) -> GraspRecord:
    """Read a grasp file (:meth:`Grasp.save`): the grasp, its object and its states.

    Raises:
        GraspFormatError: The file is unreadable or not the format (the field is named).
    """
    try:
        document = json.loads(Path(path).read_bytes())
    except (OSError, ValueError) as e:
        raise GraspFormatError("", f"cannot read {path} as JSON: {e}") from e
    return grasp_from_document(document)


def _flag(document: Any, key: str, where: str = "") -> bool:
    return bool(typed(document, key, where, bool, "true or false"))


def _text(document: Any, key: str, where: str = "") -> str:
    return str(typed(document, key, where, str, "a string"))


def _names(document: Any, key: str, where: str = "") -> tuple[str, ...]:
    value = typed(document, key, where, list, "a list of strings")
    if not all(isinstance(v, str) for v in value):
        raise GraspFormatError(f"{where}.{key}" if where else key, "expected a list of strings")
    return tuple(value)


def _contacts(document: Any) -> tuple[Contact, ...]:
    links = _names(document, "links", "contacts")
    n = len(links)
    points = array(field(document, "points", "contacts"), "contacts.points", (n, 3))
    normals = array(field(document, "normals", "contacts"), "contacts.normals", (n, 3))
    distances = array(field(document, "distances", "contacts"), "contacts.distances", (n,))
    out = []
    for i, link in enumerate(links):
        position, normal = points[i].copy(), normals[i].copy()
        position.flags.writeable = normal.flags.writeable = False
        out.append(Contact(link, position, normal, float(distances[i])))
    return tuple(out)


def _quality(document: Any) -> GraspQuality:
    where = "quality"
    linf = field(document, "epsilon_linf", where)
    return GraspQuality(
        force_closure=_flag(document, "force_closure", where),
        epsilon_l1=number(field(document, "epsilon_l1", where), f"{where}.epsilon_l1"),
        epsilon_linf=None if linf is None else number(linf, f"{where}.epsilon_linf"),
        mu=number(field(document, "mu", where), f"{where}.mu"),
        edges=int(number(field(document, "edges", where), f"{where}.edges")),
        soft=_flag(document, "soft", where),
        torque_scale=number(field(document, "torque_scale", where), f"{where}.torque_scale"),
        torsion=number(field(document, "torsion", where), f"{where}.torsion"),
    )


def _allocation(document: Any, nq_channels: int) -> HoldingAllocation:
    where = "allocation"
    directions = array(field(document, "directions", where), f"{where}.directions", (None, 3))
    feasible = field(document, "feasible", where)
    if not isinstance(feasible, list) or len(feasible) != len(directions) or not all(
            isinstance(v, bool) for v in feasible):
        raise GraspFormatError(f"{where}.feasible", "expected one true/false per direction")
    tensions = array(field(document, "tensions", where), f"{where}.tensions",
                     (len(directions), nq_channels))
    return HoldingAllocation(
        directions=tuple((float(x), float(y), float(z)) for x, y, z in directions),
        mass=number(field(document, "mass", where), f"{where}.mass"),
        feasible=tuple(feasible),
        tensions=tensions,
        utilization=number(field(document, "utilization", where), f"{where}.utilization"),
    )


def _states(document: Any, nq: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    states = field(document, "states")
    if not isinstance(states, Mapping) or not set(states) <= set(STATES):
        raise GraspFormatError("states", f"expected an object with keys among {STATES}")
    return {s: (array(field(v, "q", f"states.{s}"), f"states.{s}.q", (nq,)),
                array(field(v, "wrist", f"states.{s}"), f"states.{s}.wrist", (4, 4)))
            for s, v in states.items()}


def grasp_from_document(document: Any) -> GraspRecord:
    """Parse :func:`grasp_document`'s output (plain Python values).

    Raises:
        GraspFormatError: Not the format (the field is named).
    """
    check_header(document, FORMAT, VERSION)
    q_names = _names(document, "q_names")
    q = array(field(document, "q"), "q", (len(q_names),))
    by_name = field(document, "q_by_name")
    if not isinstance(by_name, Mapping) or tuple(by_name) != q_names or any(
            number(by_name[n], f"q_by_name.{n}") != v for n, v in zip(q_names, q, strict=True)):
        raise GraspFormatError("q_by_name", "does not match q_names and q")
    channels = _names(field(document, "allocation"), "channels", "allocation")
    grasp = Grasp(
        posture=_text(document, "posture"),
        object=_text(field(document, "object"), "name", "object"),
        q=q,
        wrist=array(field(document, "wrist"), "wrist", (4, 4)),
        contacts=_contacts(field(document, "contacts")),
        quality=_quality(field(document, "quality")),
        force_closure=_flag(document, "force_closure"),
        resists_load=_flag(document, "resists_load"),
        allocation=_allocation(field(document, "allocation"), len(channels)),
        feasible=_flag(document, "feasible"),
        max_object_mass=number(field(field(document, "capacity"), "max_object_mass", "capacity"),
                               "capacity.max_object_mass"),
        **{name: number(field(document, name), name)
           for name in ("penetration", "self_distance", "support_clearance", "solve_time")},
        support=_text(document, "support"),
        seed=int(number(field(document, "seed"), "seed")),
    )
    return GraspRecord(grasp, ObjectReference.from_dict(field(document, "object")), q_names,
                       channels, _states(document, len(q_names)))
