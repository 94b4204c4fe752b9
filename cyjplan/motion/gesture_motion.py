"""``gesture_trajectory``: open hand -> gesture pose -> hold, as a :class:`Trajectory`.

The path is the one the gesture library's QP IK takes from the open hand to the gesture
(:func:`cyjplan.gestures.reach`: a posture task towards the nominal angles with the
self-collision limit on), so it is collision-free by construction: the same loop is run and
its configurations recorded, then thinned to the waypoints that keep the path within
:data:`PATH_TOLERANCE` of every recorded configuration (the straight segments between kept
waypoints are checked for self-collision at :data:`MAX_JOINT_STEP` and split where needed).

Two things the actuators impose (:func:`reachable_bounds`):

- A coordinate that only SMAs drive (a finger's ab/ad, the thumb's CMC ab/ad and rotation: no
  motor flexor crosses them) moves from the open hand only to the side some SMA pulls it: a
  finger has one abduction SMA against an adduction spring that returns it to the open hand
  (``docs/tendon-routing.md``, ``docs/schedule-format.md``). The IK runs with those
  coordinates bounded to that side, so the pose may differ slightly from
  ``gesture(hand, name).q`` where the library's IK used the spring's side to clear a
  collision; a gesture whose nominal pose needs that side (``index_ulnar``) is unreachable.
- Those coordinates are kept between their start and final values where that stays
  collision-free: an SMA that overshoots has to cool for seconds before it can come back.

Phases: ``open`` (the open hand, t = 0), ``gesture`` (the motion), ``hold`` (the gesture,
held for ``hold`` seconds). Times are nominal (:data:`~cyjplan.motion.trajectory.JOINT_SPEED`);
:func:`cyjplan.compile_schedule` re-times the motion to the actuators and keeps the hold.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidInput, NoSolutionFound, Unreachable
from ..gestures import INDEX_GESTURES, describe, nominal_angles, nominal_q, reach
from ..hand import Hand
from ..tendons.reach import reachable_bounds, sma_coordinates
from .phase import Phase, PhaseLabel
from .trajectory import JOINT_SPEED, Trajectory

UNREACHABLE_ANGLE = np.radians(2.0)
"""A gesture whose nominal pose is further than this beyond the reachable bounds raises [rad]."""

RATCHET_SLACK = np.radians(10.0)
"""The one-way IK is used if it ends within this of the unrestricted IK's distance to the
nominal pose [rad]."""

PATH_TOLERANCE = np.radians(0.5)
"""Largest joint deviation [rad] of the thinned path from the IK's recorded configurations."""

MAX_JOINT_STEP = np.radians(1.0)
"""Joint step [rad] at which the thinned path's segments are checked for self-collision."""


def _deviation(path: np.ndarray, first: int, last: int) -> tuple[float, int]:
    """Largest joint deviation of path[first..last] from the chord, and where."""
    if last - first < 2:
        return 0.0, first
    a, b = path[first], path[last]
    chord = b - a
    length = float(chord @ chord)
    inner = path[first + 1 : last]
    s = np.clip((inner - a) @ chord / length, 0.0, 1.0) if length > 0 else np.zeros(len(inner))
    error = np.abs(inner - (a + s[:, None] * chord)).max(axis=1)
    k = int(np.argmax(error))
    return float(error[k]), first + 1 + k


def _segment_clear(hand: Hand, a: np.ndarray, b: np.ndarray) -> bool:
    count = max(1, int(np.ceil(np.abs(b - a).max() / MAX_JOINT_STEP)))
    return all(hand.min_self_distance(a + (b - a) * s)[0] > 0.0
               for s in np.linspace(0.0, 1.0, count + 1)[1:-1])


def _thin(hand: Hand, path: np.ndarray) -> list[int]:
    """Indices of the waypoints kept (Ramer-Douglas-Peucker, then collision splits)."""
    keep = {0, len(path) - 1}
    stack = [(0, len(path) - 1)]
    while stack:
        first, last = stack.pop()
        error, k = _deviation(path, first, last)
        if error > PATH_TOLERANCE or (
            last - first > 1 and not _segment_clear(hand, path[first], path[last])
        ):
            k = k if error > PATH_TOLERANCE else (first + last) // 2
            keep.add(k)
            stack += [(first, k), (k, last)]
    return sorted(keep)


def _monotone(hand: Hand, path: np.ndarray) -> np.ndarray:
    """The path with its SMA-only coordinates kept between their start and final values."""
    mask = sma_coordinates(hand)
    low = np.minimum(path[0], path[-1])
    high = np.maximum(path[0], path[-1])
    clipped = path.copy()
    clipped[:, mask] = np.clip(path[:, mask], low[mask], high[mask])
    if np.array_equal(clipped, path):
        return path
    for a, b in zip(clipped[:-1], clipped[1:], strict=True):
        if hand.min_self_distance(b)[0] <= 0.0 or not _segment_clear(hand, a, b):
            return path
    return clipped


def _valid(hand: Hand, q: NDArray[np.float64], goal: NDArray[np.float64],
           reach: float) -> bool:
    """Collision-free, within range, and within ``reach`` [rad] of the goal on every joint."""
    if not hand.within_limits(q, tolerance=1e-6) or hand.min_self_distance(q)[0] <= 0.0:
        return False
    return bool(np.abs(q - goal).max() <= reach)


def gesture_trajectory(hand: Hand, name: str, hold: float = 1.0) -> Trajectory:
    """The motion from the open hand to a gesture, then the hold (module docstring).

    Args:
        hand: The hand.
        name: A gesture name of :data:`cyjplan.gestures.GESTURE_NAMES` (``"01100"``,
            ``"index_point"``, ...).
        hold: How long the gesture is held at the end [s] (> 0).

    Returns:
        The trajectory, phases ``open``, ``gesture``, ``hold``.

    Raises:
        UnknownName: An unknown gesture (the message lists the valid ones).
        Unreachable: The gesture needs a joint on a side no actuator pulls it to
            (``index_ulnar``); ``distance`` is the tendon length [m] that is missing.
        InvalidInput: ``hold`` not positive.
    """
    if not (np.isfinite(hold) and hold > 0.0):
        raise InvalidInput(f"hold must be > 0 [s], got {hold}")
    angles = nominal_angles(name)  # raises UnknownName
    description = INDEX_GESTURES[name][0] if name in INDEX_GESTURES else describe(name)
    lower, upper = reachable_bounds(hand)
    nominal = nominal_q(hand, angles)
    outside = np.maximum(lower - nominal, nominal - upper)
    if np.any(outside > UNREACHABLE_ANGLE):
        j = int(np.argmax(outside))
        shortfall = float(np.abs(hand.moment_arms(nominal)[:, j]).max() * outside[j])
        raise Unreachable(
            f"gesture {name} needs {hand.q_names[j]} = {np.degrees(nominal[j]):.1f} deg, "
            f"{np.degrees(outside[j]):.1f} deg beyond what the actuators reach "
            f"({np.degrees(lower[j]):.1f}..{np.degrees(upper[j]):.1f} deg): only a return spring "
            "acts on that side, and it stops at the open hand (one lateral SMA per finger, "
            "docs/schedule-format.md)",
            shortfall,
        )
    goal = np.clip(nominal, lower, upper)
    # First with the SMA-only coordinates moving one way only (or not at all when the
    # gesture leaves them at rest): an SMA that has to come back must cool for seconds, and
    # it holds a small deflection against its return spring only weakly.
    rest = hand.neutral()
    ratchet = np.where(sma_coordinates(hand), np.sign(np.round(goal - rest, 9)), 2).astype(int)
    free = np.array(reach(hand, goal, (lower, upper), record=True).path)
    path = np.array(reach(hand, goal, (lower, upper), ratchet, record=True).path)
    if not _valid(hand, path[-1], goal, np.abs(free[-1] - goal).max() + RATCHET_SLACK):
        path = _monotone(hand, free)
    distance, pair = hand.min_self_distance(path[-1])
    if not hand.within_limits(path[-1], tolerance=1e-6) or distance <= 0.0:
        raise NoSolutionFound(
            f"gesture {name}: the IK within the reachable bounds ends in collision "
            f"({pair[0]}-{pair[1]}, {distance * 1e3:.2f} mm)"
        )
    kept = path[_thin(hand, path)]
    if np.abs(kept[-1] - kept[0]).max() == 0.0:  # the open hand: nothing moves
        kept = kept[:1]
    qs = [*kept, kept[-1]]
    steps = np.abs(np.diff(np.array(qs), axis=0)).max(axis=1)
    times = np.concatenate([[0.0], np.cumsum(np.maximum(steps / JOINT_SPEED, 1e-3))])
    times[-1] = times[-2] + hold
    phases = ([PhaseLabel(Phase.OPEN)] + [PhaseLabel(Phase.GESTURE)] * (len(qs) - 2)
              + [PhaseLabel(Phase.HOLD)])
    return Trajectory.from_waypoints(
        hand, qs, times, phases, description=f"gesture {name}: {description}"
    )
