"""What an object rests on before the hand takes it: a table, a stand, or the hand itself.

The object stands in its own frame with z up, its lowest point on the support. The grasp, its
motion and the MuJoCo scene all use the same support, so a plan never puts a finger through
the table the simulation stands the object on:

- **table** (the default): a plane at the object's lowest point; no hand link comes closer
  to it than :data:`TABLE_CLEARANCE`;
- **stand**: a post under the centre of mass, for objects thinner than :data:`STAND_BELOW`
  (a card, a key, a CD, a jar lid): a pinch or a rim grasp cannot reach under them on a
  table (a person would first slide them to the edge), so they are presented on a post
  narrower than themselves; balls sit on three studs on a post's rim, so they cannot roll;
- **holder**: a cup around the foot of an object too narrow-footed to stand by itself (it
  tips over at less than :data:`MIN_TIP_ANGLE`: a pen on its tip, a thin rod, a mallet on
  its handle), as a pen stands in a pen cup: a tube :data:`HOLDER_HEIGHT` high, with
  :data:`HOLDER_GAP` around the object;
- **hand**: the platform posture's object is put onto the open palm (nothing is under it;
  the simulation holds it in place until the hand arrives).

Units: [m].
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..objects import GraspObject
from ..taxonomy import Posture
from .contact_geometry import ObjectPart

#: Smallest distance kept between the hand and the support [m].
TABLE_CLEARANCE = 2e-3
#: Objects thinner than this (their z extent) stand on a post [m].
STAND_BELOW = 0.025
#: Post radius: this fraction of the object's smaller footprint side ...
STAND_FRACTION = 0.25
#: ... within these bounds [m].
STAND_RADIUS = (0.003, 0.012)
#: Height of the post below the object [m] (what the planner sees of it).
STAND_HEIGHT = 0.3
#: Radius of the studs a round object sits on [m].
STUD_RADIUS = 0.0015
#: A ball: every vertex within this fraction of the largest vertex radius of it, and as wide
#: every way to this fraction.
ROUNDNESS = 0.02
#: An object that tips over at a smaller tilt than this stands in a holder [rad].
MIN_TIP_ANGLE = np.radians(7.0)
#: Holder: height (at most this fraction of the object's height) [m], gap, wall [m].
HOLDER_HEIGHT = 0.03
HOLDER_FRACTION = 0.2
HOLDER_GAP = 0.001
HOLDER_WALL = 0.002


@dataclass(frozen=True)
class Support:
    """The support under an object, in the object frame.

    Attributes:
        kind: ``"table"``, ``"stand"``, ``"holder"`` or ``"hand"``.
        top: Height of the support's top, the object's lowest point [m] (object frame z);
            a holder's floor.
        radius: The post's radius (stands), the tube's inner radius (holders) [m].
        studs: Whether the object sits on three studs on the post's rim (balls).
        height: A holder's height above its floor [m].
    """

    kind: str
    top: float
    radius: float = 0.0
    studs: bool = False
    height: float = 0.0

    def parts(self) -> tuple[ObjectPart, ...]:
        """Its collision shapes for the planner (coal, object frame); none for ``hand``."""
        if self.kind == "table":
            box = coal.Box(1.0, 1.0, 0.1)
            return (ObjectPart(box, pin.SE3(np.eye(3), np.array([0.0, 0.0, self.top - 0.05]))),)
        if self.kind == "stand":
            post = coal.Cylinder(self.radius + (STUD_RADIUS if self.studs else 0.0), STAND_HEIGHT)
            center = np.array([0.0, 0.0, self.top - 0.5 * STAND_HEIGHT])
            return (ObjectPart(post, pin.SE3(np.eye(3), center)),)
        if self.kind == "holder":
            tube = coal.Cylinder(self.radius + HOLDER_WALL, self.height)
            center = np.array([0.0, 0.0, self.top + 0.5 * self.height])
            return (ObjectPart(tube, pin.SE3(np.eye(3), center)),)
        return ()


def _is_round(obj: GraspObject) -> bool:
    """A ball: as wide every way, every vertex as far from the centre."""
    vertices = np.asarray(obj.mesh.vertices)
    radius = np.linalg.norm(vertices, axis=1)
    extents = np.asarray(obj.extents)
    return bool(len(vertices) >= 24 and np.ptp(extents) < ROUNDNESS * extents.max()
                and np.ptp(radius) < ROUNDNESS * radius.max())


def support_of(obj: GraspObject, posture: Posture | None = None) -> Support:
    """The support ``obj`` rests on for ``posture`` (module docstring)."""
    vertices = np.asarray(obj.mesh.vertices, dtype=float)
    bottom = float(vertices[:, 2].min())
    if posture is not None and posture.approach == "platform":
        return Support("hand", bottom)
    ex, ey, ez = (float(v) for v in obj.extents)
    if _is_round(obj):
        # the ball sinks between the studs: they meet it below its centre
        radius = float(np.clip(STAND_FRACTION * min(ex, ey), *STAND_RADIUS))
        R = 0.5 * ez
        return Support("stand", -float(np.sqrt(max(R * R - radius * radius, 0.0))), radius,
                       True)
    if ez < STAND_BELOW:
        radius = float(np.clip(STAND_FRACTION * min(ex, ey), *STAND_RADIUS))
        return Support("stand", bottom, radius)
    foot = vertices[vertices[:, 2] < bottom + 1e-4]
    tip = np.arctan2(np.linalg.norm(foot[:, :2], axis=1).max(), -bottom)
    if tip < MIN_TIP_ANGLE:
        height = min(HOLDER_HEIGHT, HOLDER_FRACTION * ez)
        inside = vertices[vertices[:, 2] < bottom + height]
        radius = float(np.linalg.norm(inside[:, :2], axis=1).max()) + HOLDER_GAP
        return Support("holder", bottom, radius, height=height)
    return Support("table", bottom)
