"""Where the object starts relative to the palm, per approach family, before the QP runs.

The QP moves the object freely, so a start only has to be near the right basin: across the
palm for a wrap, between the pads for a pinch, beside the index for a lateral pinch, in the
finger hook for a hook, on the palm for a platform. Each start is then moved out along the
approach direction until nothing touches (the object arrives from there).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..exceptions import InvalidInput
from ..hand import Hand
from ..objects import GraspObject, Handle
from ..taxonomy import Posture
from .side_starts import side_centre, side_starts

PALM_SURFACE = -0.0125  # [m] z of the palmar surface in the palm frame

ELONGATED = 1.6
"""An object whose longest extent is at least this many times the others is elongated."""

WRAP_CROSSINGS = (-12.0, -45.0)
"""Angles [deg] about the palm normal at which an elongated object's axis crosses the palm in
a wrap's starts, in turn (the first is the nominal start). The steeper crossing, as a
person's power grasp from the hypothenar to the index's base, brings the thumb round the
object's side lower down: on a tall object whose support keeps the little finger up, the
first crossing leaves the thumb on the top rim."""


#: Handles of catalog objects (object frame). A user mesh passes its own to plan_grasp.
HANDLES = {
    "mug": Handle((0.0654, 0.0, 0.0095), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0)),
}


def _bar_thickness(obj: GraspObject, handle: Handle) -> float:
    """Thickness [m] of the handle's bar along its opening direction (from the mesh)."""
    center, opening = np.array(handle.center), np.array(handle.opening)
    samples = center + np.outer(np.linspace(-0.02, 0.02, 81), opening)
    inside = obj.signed_distance(samples) < 0.0
    return float(np.count_nonzero(inside) * 0.04 / 80) if inside.any() else 0.01


def _shape_class(obj: GraspObject) -> str:
    ex, ey, ez = obj.extents
    if ez >= ELONGATED * max(ex, ey):
        return "elongated"
    if ez <= 0.35 * min(ex, ey):
        return "flat"
    return "round"


def _rx(angle: float) -> np.ndarray:
    return pin.rpy.rpyToMatrix(angle, 0.0, 0.0)


def _rz(angle: float) -> np.ndarray:
    return pin.rpy.rpyToMatrix(0.0, 0.0, angle)


def nominal_placement(
    hand: Hand, obj: GraspObject, posture: Posture, q: np.ndarray, handle: Handle | None = None
) -> tuple[pin.SE3, np.ndarray | None]:
    """Nominal object pose in the palm frame and the direction it approaches from (or None).

    Args:
        hand: The hand.
        obj: The object.
        posture: The template.
        q: The pre-shape configuration [rad].
        handle: The bar to hook (hook postures); catalog objects have one in :data:`HANDLES`.
    """
    shape = _shape_class(obj)
    ex, ey, ez = obj.extents
    fk = hand.fk(q)
    if posture.approach == "wrap":
        if shape == "elongated":
            R = _rz(np.radians(WRAP_CROSSINGS[0])) @ _rx(-np.pi / 2)
            center = np.array([0.070, -0.004, PALM_SURFACE - 0.5 * ex - 0.004])
        elif shape == "flat":
            R = np.eye(3)  # lying on its support, the palm comes down onto it
            center = np.array([0.080, -0.004, PALM_SURFACE - 0.5 * ez - 0.003])
        else:
            R = np.eye(3)
            center = np.array([0.080, -0.004, PALM_SURFACE - 0.5 * max(ex, ey, ez) - 0.004])
        return pin.SE3(R, center), np.array([0.0, 0.0, -1.0])
    if posture.approach == "tips":
        pads = np.array([fk[p].translation for p in posture.contacts])
        center = pads.mean(axis=0)
        R = _rx(-np.pi / 2) if shape == "elongated" else np.eye(3)
        direction = center - fk["palm_center"].translation
        return pin.SE3(R, center), direction / np.linalg.norm(direction)
    if posture.approach == "lateral":
        thumb = fk["thumb_distal_pad"].translation
        side = fk["index_middle_radial"].translation
        direction = np.array([1.0, 0.0, -1.0]) / np.sqrt(2.0)
        reach = 0.5 * max(ex, ey) - 0.012
        center = 0.5 * (thumb + side) + reach * direction
        R = _rx(-np.pi / 2) @ _rz(np.radians(45.0))
        return pin.SE3(R, center), direction
    if posture.approach == "hook":
        handle = handle or HANDLES.get(obj.name)
        if handle is None:
            raise InvalidInput(
                f"a hook grasp needs the object's handle; pass handle=Handle(...) for "
                f"{obj.name!r} (catalog objects with one: {', '.join(HANDLES)})"
            )
        # The bar sits in the pocket of the closed hook (PIP at 90 deg), on the palmar side
        # of the middle phalanges, clear of the proximal ones; the pre-shape is more open.
        hooked = [d for d in posture.digits if d != "thumb"]
        closed = hand.q_from_joints({
            **{n: q[hand.joint_index(n)] for n in hand.q_names},
            **{f"{d}_pip": np.pi / 2 for d in hooked},
        })
        fk_closed = hand.fk(closed)
        pad = np.mean([fk_closed[f"{d}_middle_pad"].translation for d in hooked], axis=0)
        half = 0.5 * _bar_thickness(obj, handle)
        bar = pad + np.array([-(half + 0.002), 0.0, -0.004])
        # object axis -> palm y, object opening -> palm +x (the cup lies beyond the fingers)
        axis, opening = np.array(handle.axis), np.array(handle.opening)
        frame_obj = np.column_stack([-opening, np.cross(axis, -opening), axis])
        frame_palm = np.column_stack([[-1.0, 0, 0], [0, 0, 1.0], [0, 1.0, 0]])
        R = frame_palm @ frame_obj.T
        return pin.SE3(R, bar - R @ np.array(handle.center)), None
    if posture.approach == "platform":
        R = _rx(np.pi) if shape != "elongated" else _rx(-np.pi / 2)
        height = ez if shape != "elongated" else ex
        center = np.array([0.065, -0.004, PALM_SURFACE - 0.5 * height - 0.003])
        return pin.SE3(R, center), np.array([0.0, 0.0, -1.0])
    raise InvalidInput(f"unknown approach family {posture.approach!r}")


def _cylinder_template(posture: Posture) -> bool:
    """Whether a wrap template closes round a cylinder: its canonical object is elongated."""
    from ..objects import load

    return posture.approach == "wrap" and _shape_class(load(posture.object)) == "elongated"


def nominal_placements(
    hand: Hand, obj: GraspObject, posture: Posture, q: np.ndarray, handle: Handle | None = None
) -> tuple[tuple[pin.SE3, ...], np.ndarray | None, tuple[bool, ...]]:
    """The nominal starts a search takes in turn, the approach direction, their sideways.

    Returns the starts, the approach direction (or None) and, per start, whether the object
    lies across the palm (its z axis in the palm plane).

    One start, :func:`nominal_placement`'s (arguments as there), but for a wrap: an
    elongated object gets one per :data:`WRAP_CROSSINGS` angle, at the same place; an upright
    object that is not (a mug's body, as tall as half its width or more) in a template that
    closes round a cylinder gets, after the top-down start, the same side starts, its z axis
    across the palm; any other wrap of a round object gets
    :func:`~cyjplan.grasp.side_starts.side_starts` after its top-down start.
    """
    pose, direction = nominal_placement(hand, obj, posture, q, handle)
    shape = _shape_class(obj)
    ex, ey, ez = obj.extents
    across = shape == "elongated" or (
        shape == "round" and ez >= 0.5 * max(ex, ey) and _cylinder_template(posture))
    if posture.approach != "wrap" or not across:
        sides = side_starts(posture, shape, obj.extents, PALM_SURFACE)  # none but a wrap's
        return (pose, *sides), direction, (False,) + (True,) * len(sides)
    centre = (pose.translation if shape == "elongated" else
              side_centre(obj.extents, PALM_SURFACE))
    sides = tuple(pin.SE3(_rz(np.radians(angle)) @ _rx(-np.pi / 2), centre)
                  for angle in WRAP_CROSSINGS)
    if shape == "elongated":
        return sides, direction, (True,) * len(sides)
    return (pose, *sides), direction, (False,) + (True,) * len(sides)


def perturbed(
    pose: pin.SE3, obj: GraspObject, rng: np.random.Generator, index: int, spin: bool = True
) -> pin.SE3:
    """The ``index``-th seed around a nominal pose (index 0 is the nominal pose itself).

    A seed turns the object about its own z axis (free for bodies of revolution), tilts it by
    up to 10 deg and shifts it by up to 5 mm; ``spin=False`` keeps the turn (a mug's handle).
    """
    if index == 0:
        return pose
    turn = pin.rpy.rpyToMatrix(0.0, 0.0, rng.uniform(-np.pi, np.pi) if spin else 0.0)
    tilt = pin.exp3(rng.normal(size=3) * np.radians(5.0))
    shift = rng.uniform(-0.005, 0.005, size=3)
    return pin.SE3(tilt @ pose.rotation @ turn, pose.translation + shift)
