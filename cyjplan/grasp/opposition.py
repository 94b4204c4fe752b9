r"""Opposition of a fingertip grasp: pinch pads on one line, the thumb across the fingers.

A squeeze holds only where each pad can push along the line to the pad it opposes: a
two-pad pinch whose pads sit off the line joining them presses the object sideways out of
the pinch, and a precision grasp whose thumb lands beside a finger instead of across the
object from the fingers holds it only by friction. This module has the geometry that says
how far a grasp is from that (:func:`opposition_error`; a pinch's angles are
:func:`~cyjplan.grasp.robustness.pinch_angles`) and the synthesis rows that drive the hand
towards it (:func:`antipodal_rows`, :func:`opposition_rows`, :func:`across_rows`), all in the
palm frame.

Rows are least-squares rows in the synthesis step ``x = (dq, xi)`` (``xi`` the object twist,
which none of them involves) with their targets: ``rows @ x ~ target``, each target the
contact gain times minus the current error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import InvalidInput, UnknownName
from ..hand import Hand
from ..taxonomy import Posture
from .grasp import Grasp
from .robustness import pinch_margin

ANTIPODAL_WEIGHT = 1e-2
"""Weight of a two-pad pinch's antipodal rows (unitless errors, ``|n_pad -+ u|``).

At 1e-3 the 15 mm marble's pinch ended 13-14 deg off the pinch line (8.5 deg inside its
21.8 deg cone), was pushed 21 deg round on its stand by the closing and dropped; at 1e-2
its pads end 4-5 deg off the line and it holds in MuJoCo."""

PINCH_MARGIN = math.radians(8.0)
"""Margin [rad] inside the friction cone a pinch is asked for: each pad's normal within
``atan(mu)`` less this of the pinch line (the search keeps looking until a start gives one)."""


class PadFrames(NamedTuple):
    """The pads' placements at one configuration, palm frame.

    ``positions`` (k, 3) [m], ``normals`` (k, 3) outward unit normals, ``linear`` and
    ``angular`` (k, 3, nv) the pad frames' Jacobian rows (LOCAL_WORLD_ALIGNED).
    """

    positions: np.ndarray
    normals: np.ndarray
    linear: np.ndarray
    angular: np.ndarray


def pad_frames(hand: Hand, pads: Sequence[str], local_normals: Sequence[np.ndarray],
               jacobian: Callable[[int], np.ndarray]) -> PadFrames:
    """The pads' :class:`PadFrames` from ``hand.data`` (placements updated) and ``jacobian``.

    Args:
        hand: The hand, its frame placements computed at the current ``q``.
        pads: Pad site names.
        local_normals: Each pad's outward normal in its link frame (unit).
        jacobian: A frame id's 6 x nv Jacobian (LOCAL_WORLD_ALIGNED) at the current ``q``.
    """
    positions, normals, linear, angular = [], [], [], []
    for pad, local in zip(pads, local_normals, strict=True):
        fid = hand.frame_id(pad)
        placement = hand.data.oMf[fid]
        J = jacobian(fid)
        positions.append(placement.translation.copy())
        normals.append(placement.rotation @ local)
        linear.append(J[:3])
        angular.append(J[3:])
    return PadFrames(np.array(positions), np.array(normals), np.array(linear),
                     np.array(angular))


def pad_link(hand: Hand, site: str) -> str:
    """The link a pad site is on."""
    for link in hand.spec.links:
        if any(name == site for name, _ in link.sites):
            return link.name
    raise UnknownName("pad site", site, hand.spec.site_names)


def _rows(blocks: list[np.ndarray], errors: list[np.ndarray], gain: float):
    rows = [np.hstack([block, np.zeros((3, 6))]) for block in blocks]
    return ([row for block in rows for row in block],
            [float(v) for error in errors for v in -gain * error])


def antipodal_rows(points: np.ndarray, normals: np.ndarray, linear: np.ndarray, gain: float):
    r"""Two pads: the object's normals under them along the pinch line, opposed.

    With ``u`` the unit vector from pad 1's point to pad 2's and ``n_i`` the object's outward
    normal under pad ``i``, the errors are :math:`e_1 = n_1 + u` and :math:`e_2 = n_2 - u`
    (each pad pushes along :math:`-n_i`; :func:`~cyjplan.grasp.robustness.pinch_angles`).
    Their rates:

    .. math::

        \dot u = (I - u u^T)(\dot p_2 - \dot p_1) / \lVert p_2 - p_1 \rVert, \quad
        \dot n_i = \omega \times n_i

    with the pad points moving with the hand and the normals with the object's angular
    velocity (the surface's curvature under a sliding pad is left to the next iteration,
    which measures the normals afresh).

    Args:
        points: (2, 3) the pad points, palm frame [m].
        normals: (2, 3) the object's outward unit normals under them, palm frame.
        linear: (2, 3, nv) the pad points' linear Jacobians.
        gain: Fraction of the error closed per iteration.

    Returns:
        Six rows (step ``(dq, xi)``) and their targets; none unless there are two pads.
    """
    if len(points) != 2:
        return [], []
    line = points[1] - points[0]
    length = max(float(np.linalg.norm(line)), 1e-6)
    u = line / length
    du = (np.eye(3) - np.outer(u, u)) @ (linear[1] - linear[0]) / length
    blocks = [np.hstack([sign * du, np.zeros((3, 3)), -pin.skew(n)])
              for sign, n in zip((1.0, -1.0), normals, strict=True)]
    errors = [normals[0] + u, normals[1] - u]
    return ([row for block in blocks for row in block],
            [float(v) for error in errors for v in -gain * error])


def _thumb_split(pads: Sequence[str]) -> tuple[int | None, list[int]]:
    thumb = [i for i, pad in enumerate(pads) if pad.startswith("thumb_")]
    fingers = [i for i in range(len(pads)) if i not in thumb]
    return (thumb[0] if thumb else None), fingers


def opposition_error(thumb_normal: np.ndarray, finger_normals: np.ndarray) -> float:
    """``|n_thumb + mean(n_fingers)|`` (unitless): 0 when the thumb faces the fingers.

    Args:
        thumb_normal: (3,) the thumb pad's normal (or the object's at its contact).
        finger_normals: (k, 3) the other pads' normals, same convention.
    """
    finger_normals = np.asarray(finger_normals, dtype=float).reshape(-1, 3)
    if not len(finger_normals):
        raise InvalidInput("opposition needs at least one finger normal")
    return float(np.linalg.norm(np.asarray(thumb_normal) + finger_normals.mean(axis=0)))


def opposition_rows(pads: Sequence[str], frames: PadFrames, gain: float):
    """The thumb pad's normal against the mean of the other pads' (:func:`opposition_error`)."""
    thumb, fingers = _thumb_split(pads)
    if thumb is None or not fingers:
        return [], []
    dn = [-pin.skew(n) @ J for n, J in zip(frames.normals, frames.angular, strict=True)]
    error = frames.normals[thumb] + frames.normals[fingers].mean(axis=0)
    block = dn[thumb] + np.mean([dn[i] for i in fingers], axis=0)
    return _rows([block], [error], gain)


def across_rows(pads: Sequence[str], frames: PadFrames, gain: float):
    """The thumb pad across from the other pads' centroid, along their mean normal [m].

    The error is the thumb-to-centroid offset with its component along the fingers' mean
    normal removed: zero when the thumb squeezes through the object towards the fingers,
    not past them.
    """
    thumb, fingers = _thumb_split(pads)
    if thumb is None or not fingers:
        return [], []
    normal = frames.normals[fingers].mean(axis=0)
    normal /= max(float(np.linalg.norm(normal)), 1e-9)
    P = np.eye(3) - np.outer(normal, normal)
    error = P @ (frames.positions[thumb] - frames.positions[fingers].mean(axis=0))
    block = P @ (frames.linear[thumb] - frames.linear[fingers].mean(axis=0))
    return _rows([block], [error], gain)


OPPOSITION_LIMIT = 1.0
"""Largest thumb opposition error (:func:`grasp_opposition`) of an opposed precision grasp
of three or more digits (unitless; 2 is a thumb beside the fingers, 0 across from them)."""


def grasp_opposition(grasp: Grasp) -> float | None:
    """:func:`opposition_error` of a grasp's distal contacts (None: thumb or fingers have none).

    The object's normals under the thumb's distal phalanx (their mean) against those under
    the fingers' distal phalanges.
    """
    thumb = [c.normal for c in grasp.contacts if c.link == "thumb_distal"]
    fingers = [c.normal for c in grasp.contacts
               if c.link.endswith("_distal") and not c.link.startswith("thumb")]
    if not thumb or not fingers:
        return None
    return opposition_error(np.mean(thumb, axis=0), np.array(fingers))


def pads_touch(grasp: Grasp, digits: Sequence[str]) -> bool:
    """Whether each digit has a contact that touches the object (signed distance <= 0).

    The grasp's contacts include links up to a millimetre clear of the object; a pinch pad
    that clear squeezes nothing until the closing has pushed the object onto it (of 21
    verified pen pinches the 4 whose pads both touch held in MuJoCo, 7 of the other 17 did).

    Args:
        grasp: The grasp (its contacts' signed distances [m]).
        digits: The digits that must touch (``"thumb"``, ``"index"``, ...).
    """
    return all(any(c.distance <= 0.0 for c in grasp.contacts if c.link.startswith(f"{d}_"))
               for d in digits)


def opposed(grasp: Grasp, posture: Posture, friction: float) -> bool:
    """Whether an opposed precision grasp squeezes through its object.

    A two-digit pinch: both pads touch (:func:`pads_touch`) and its antipodal margin
    (:func:`~cyjplan.grasp.robustness.pinch_margin` at ``friction``) is at least
    :data:`PINCH_MARGIN`; three or more digits: the thumb's opposition error at most
    :data:`OPPOSITION_LIMIT`. Other grasps: True.
    """
    if posture.kind != "precision" or posture.thumb != "opposed":
        return True
    if len(posture.digits) == 2:
        margin = pinch_margin(grasp, friction)
        return (margin is not None and margin >= PINCH_MARGIN
                and pads_touch(grasp, posture.digits))
    error = grasp_opposition(grasp)
    return error is not None and error <= OPPOSITION_LIMIT
