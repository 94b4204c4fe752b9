"""The result of grasp synthesis: :class:`Grasp` and its :class:`Contact` records."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .holding import HoldingAllocation
from .quality import GraspQuality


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
