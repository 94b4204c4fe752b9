"""The way into a hook: found from the grasp outwards, then played backwards.

A hook's fingers close round a bar they cannot reach in a straight line: their middle
phalanges lie behind the bar, inside the handle's loop, and the closed hook's mouth is narrower
than the bar. So the way in is searched from the grasp out. The hooking digits' flexion
coordinates are scaled down by :data:`CURL_STEP` at a time (the DIP follows its PIP through the
coupling), and at each step the wrist takes the translation, within 1 mm and then 0.5 mm of
each coordinate of the last one, that keeps the hand farthest from the object and from what it
rests on (:meth:`margin`). The search stops at the first step from which the hand can leave in
a straight line (:meth:`leaves`) along one of the exit directions; it fails where no move keeps
the hand clear. The motion is that path backwards: slide in, then curl while the wrist follows.

The pre-shape that leads to the way in turns the knuckles first and the middle joints after
(:func:`knuckles_first`): the hook's wrist comes in low beside what the object rests on, and a
finger whose MCP is already at its pre-shape keeps its proximal phalanx, its lowest link, where
it ends whatever its PIP does, so the compiler may let the PIP's curl go on while the wrist
comes in (:mod:`~cyjplan.schedule.deferral`; a half-curled finger turned as a whole dips its
proximal phalanx below where it ends, into the support).

Units: [m], [rad].
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from ..exceptions import NoSolutionFound

CURL_STEP = 0.01
"""Fraction of the grasp's flexion removed per step (about 1 deg of a hooked PIP)."""

MIN_CURL = 0.3
"""The search gives up below this fraction of the grasp's flexion."""

_MOVES = [np.array(m, dtype=float) for m in itertools.product((-1.0, 0.0, 1.0), repeat=3)]


def hook_entry(checker, q_grasp: np.ndarray, wrist: pin.SE3, flexion: np.ndarray,
               exits: list[np.ndarray], distance: float
               ) -> tuple[list[tuple[np.ndarray, pin.SE3]], np.ndarray]:
    """The hook's way in (module docstring).

    Args:
        checker: The motion's collision checker (``margin(q, wrist, above)`` [m],
            non-negative where the sample is collision-free, exact unless below ``above``,
            and ``first_collision(samples)``).
        q_grasp: The grasp [rad].
        wrist: The grasp's wrist pose (world).
        flexion: Mask of the coordinates that open (the hooking digits' flexion).
        exits: Unit directions (world) the hand may leave along, in order of preference.
        distance: How far it must be able to go [m].

    Returns:
        The configurations and wrist poses from the way out's start to the grasp (the order
        the motion plays them), and the direction the hand comes in from (world, pointing
        away from the grasp).

    Raises:
        NoSolutionFound: Every move hits something, or no exit opens above :data:`MIN_CURL`.
    """
    offset = np.zeros(3)
    path = [(np.array(q_grasp, dtype=float), wrist)]
    for curl in np.arange(1.0 - CURL_STEP, MIN_CURL - 1e-9, -CURL_STEP):
        q = np.where(flexion, curl * q_grasp, q_grasp)
        best = -np.inf
        for size in (1e-3, 5e-4):
            start = offset.copy()
            for move in _MOVES:
                candidate = start + size * move
                value = checker.margin(q, _shifted(wrist, candidate), above=best)
                if value > best:
                    best, offset = value, candidate
        if best < 0.0:
            raise NoSolutionFound(
                f"the hook cannot open past {100 * (curl + CURL_STEP):.0f} % of its flexion "
                f"without hitting the object ({best * 1e3:.1f} mm)"
            )
        pose = _shifted(wrist, offset)
        path.append((q, pose))
        for direction in exits:
            if leaves(checker, q, pose, direction, distance):
                return path[::-1], direction
    raise NoSolutionFound(
        f"no straight way out of the hook opened down to {100 * MIN_CURL:.0f} % of its flexion"
    )


KNUCKLE_PIPS = (0.75, 0.5, 0.25)
"""Fractions of their pre-shape the PIPs have made when the knuckles have made theirs, tried
in order (:func:`knuckles_first`)."""


def knuckles_first(checker, q_names: Sequence[str], q_from: np.ndarray, q_to: np.ndarray,
                   segment: Callable[[np.ndarray, np.ndarray], list]) -> list:
    """A pre-shape from ``q_from`` to ``q_to`` [rad] that turns the knuckles first.

    Its way point has every coordinate at ``q_to`` but the PIPs, which are the first of
    :data:`KNUCKLE_PIPS` of their way that keeps the pre-shape clear (module docstring);
    straight from ``q_from`` to ``q_to`` if none does.

    Args:
        checker: The motion's collision checker (``first_collision(samples)``).
        q_names: The coordinates' names.
        q_from: Where the pre-shape starts [rad].
        q_to: Where it ends [rad].
        segment: The samples from one configuration to another (excluding the first).
    """
    pip = np.array([name.endswith("_pip") for name in q_names])
    q_from, q_to = np.asarray(q_from, dtype=float), np.asarray(q_to, dtype=float)
    for share in KNUCKLE_PIPS:
        middle = np.where(pip, q_from + share * (q_to - q_from), q_to)
        samples = segment(q_from, middle) + segment(middle, q_to)
        if not checker.first_collision(samples):
            return samples
    return segment(q_from, q_to)


def leaves(checker, q: np.ndarray, wrist: pin.SE3, direction: np.ndarray, distance: float,
           step: float = 2e-3) -> bool:
    """Whether the hand at ``q`` slides ``distance`` [m] along ``direction`` clear of all."""
    for s in np.arange(step, distance + 1e-9, step):
        if checker.margin(q, _shifted(wrist, s * direction), above=0.0) < 0.0:
            return False
    return True


def _shifted(wrist: pin.SE3, offset: np.ndarray) -> pin.SE3:
    return pin.SE3(wrist.rotation, wrist.translation + offset)
