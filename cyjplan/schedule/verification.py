"""Verifying a schedule's executed path: collision-free, and ending where the plan does.

The executed path (:func:`~cyjplan.schedule.executed.reconstruct`) must end within
:data:`FINAL_TOLERANCE` of the target on every joint, and stay clear of self-collision except
where the plan itself makes links overlap (a grasp squeezing the fingers into the object,
which is not simulated): there by at most :data:`PLANNED_OVERLAP` more
(:func:`planned_clearance`).

Units: [rad], [m], [s].
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidInput
from ..hand import Hand
from ..motion.phase import PhaseLabel
from .executed import ExecutedPath, object_stops, reconstruct
from .format import Schedule
from .memo import min_self_distance

FINAL_TOLERANCE = np.radians(2.0)
"""Largest final joint error of a verified executed path, per joint [rad]."""

PLANNED_OVERLAP = 0.5e-3
"""Overlap [m] beyond the plan's own at the same moment that counts as a collision (see
:func:`verify_executed`)."""


@dataclass(frozen=True)
class ExecutedReport:
    """The verification of an executed path against a target.

    Attributes:
        final: Executed final configuration [rad].
        target: The target [rad].
        joint_errors: Final error of each of the 21 joints [rad] (``hand.joint_names``).
        max_error: The largest [rad].
        worst_joint: Where it is.
        min_distance: Smallest self distance along the path [m] (negative: overlap).
        closest_pair: Where.
        collision_free: Whether the path stays clear of self-collision: no overlap, except
            up to :data:`PLANNED_OVERLAP` beyond the plan's own overlap at the same moment
            (a grasp's squeeze presses links into the object, which is not simulated).
        passed: Collision-free and every final joint error within the tolerance.
        tolerance: The tolerance [rad].
    """

    final: NDArray[np.float64]
    target: NDArray[np.float64]
    joint_errors: NDArray[np.float64]
    max_error: float
    worst_joint: str
    min_distance: float
    closest_pair: tuple[str, str]
    collision_free: bool
    passed: bool
    tolerance: float

    def __str__(self) -> str:
        verdict = "passed" if self.passed else "FAILED"
        return (f"executed path {verdict}: final error max {np.degrees(self.max_error):.2f} deg "
                f"({self.worst_joint}), min self distance {self.min_distance * 1e3:.2f} mm "
                f"({'-'.join(self.closest_pair)})")


def planned_clearance(hand: Hand, schedule: Schedule) -> Callable[[float], float]:
    """The self distance [m] below which the executed path collides, as a function of time.

    0 where the schedule's plan keeps the links apart; in a phase where the plan itself makes
    links overlap (a grasp squeezing the fingers into the object, which is not simulated),
    that overlap plus :data:`PLANNED_OVERLAP`.
    """
    plan, timing = schedule.plan, schedule.timing
    if plan is None or timing is None or plan.nq != hand.nq:
        return lambda t: 0.0
    own: dict[PhaseLabel, float] = {}
    for label in set(plan.phases):
        chosen = [q for q, name in zip(plan.q, plan.phases, strict=True) if name == label]
        own[label] = min(min_self_distance(hand, q)[0] for q in chosen)
    windows = timing.phases

    def allowed(t: float) -> float:
        for window in windows:
            if window.start <= t <= window.end and window.phase in own:
                return min(own[window.phase] - PLANNED_OVERLAP, 0.0)
        return 0.0

    return allowed


def verify_executed(
    hand: Hand,
    schedule: Schedule,
    target: NDArray[np.float64] | None = None,
    executed: ExecutedPath | None = None,
    tolerance: float = FINAL_TOLERANCE,
) -> ExecutedReport:
    """Verify a schedule's executed path: collision-free and ending at the target.

    Args:
        hand: The hand.
        schedule: The schedule.
        target: The configuration it must end at [rad] (default: the grasp, where the
            object stops the hand (:func:`object_stops`); for a plan without a squeeze,
            ``schedule.target``, its last sample).
        executed: A reconstruction already made (default: :func:`reconstruct`).
        tolerance: Largest final error per joint [rad].

    Raises:
        InvalidInput: No target given and the schedule has no plan.
    """
    stops = object_stops(hand, schedule)
    goal = target if target is not None else (
        stops.grasp if stops is not None else schedule.target)
    if goal is None:
        raise InvalidInput("the schedule has no plan: pass the target q")
    goal = hand.check_q(np.asarray(goal, dtype=float))
    path = executed if executed is not None else reconstruct(hand, schedule)
    errors = np.abs(hand.joint_angles(path.final) - hand.joint_angles(goal))
    worst = int(np.argmax(errors))
    if len(path.distances):
        k = int(np.argmin(path.distances))
        distance, pair = float(path.distances[k]), path.pairs[k]
    else:
        distance, pair = min_self_distance(hand, path.final)
    touching = np.flatnonzero(path.distances <= 0.0)
    free = True
    if len(touching):  # the plan's own overlaps (self distances over all its samples)
        allowed = planned_clearance(hand, schedule)
        free = not any(path.distances[k] <= allowed(float(path.times[int(path.checked[k])]))
                       for k in touching)
    return ExecutedReport(
        path.final.copy(), goal, errors, float(errors[worst]), hand.joint_names[worst],
        distance, pair, free, bool(free and errors.max() <= tolerance), tolerance,
    )
