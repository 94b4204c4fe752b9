r"""What the hardware will do with a schedule, reconstructed from the schedule alone.

**Actuators.** A motor's nut position is the integral of its commands,
:math:`x(t) = x_0 + \int u\,v\,dt` (open loop, as the firmware dead-reckons it), held within
its stroke by the module's ends. An SMA's state follows the lumped thermal model under the
relay duties (:func:`~cyjplan.actuators.sma.sma_step`, exact for each constant-duty piece),
starting cold; its contraction is :func:`~cyjplan.schedule.sma_control.effective_stroke`.

**Joints.** The hand then sits where its tendons and springs balance (quasi-static, no
friction): the configuration that minimizes the potential energy

.. math::

    V(q) = \sum_{\text{motors}} \tfrac{k}{2}\,\sigma_c^2
         + \sum_{\text{SMAs}} \left[\tfrac{k}{2}\,\sigma_{e,\text{stop}}^2
           + H_{F_e}(\sigma_{e,\text{wire}})\right]
         + \sum_{\text{springs}} \tfrac{k_s}{2} (l_s(q) - l_s^0)^2
         + \tfrac{\mu}{2}\,\lVert q - q_{\text{prev}} \rVert^2,

within the joint ranges, where :math:`\sigma = \max(0, l(q) - \text{allowed length})` is a
tendon's stretch (allowed length: :math:`l^0_c - x_c` for a motor, :math:`l^0_e` at the SMA
module's stop and :math:`l^0_e - y_e` at its wire), :math:`k` the tendon stiffness, and
:math:`H_F` the Huber function that caps the wire's pull at what its austenite holds,
:math:`F_e = F_{max}(1 - \xi_e)` (beyond it the wire yields). The small term :math:`\mu`
(:data:`FRICTION`) keeps a joint that nothing loads where it was (the thumb's CMC ab/ad when
both its SMAs are cold). It is solved by Gauss-Newton on the tendon lengths
(``hand.tendon_lengths``, evaluated by :class:`~cyjplan.tendons.actuation.TendonTable`) with
the moment arms (``hand.moment_arms``) as the Jacobian: each step exactly minimizes the energy
with the lengths linearized (an active-set walk over the slack / elastic / yielded pieces of
the tendons) within the joint ranges, then a line search per digit (the digits do not
interact); warm-started from the previous sample. Each tendon's tension is
:math:`k \sigma` (the wire's capped): the statics estimate the validator uses.

**The object.** A grasp's object is not in the schedule, but its plan (``meta.plan``) says
where the hand meets it: from the ``squeeze`` phase on, each coordinate the squeeze moves is
bounded at its value at the end of the closing (:func:`object_stops`), so a pressing flexor
stretches against the object instead of closing the digit on into free space.

**Sampling.** Every :data:`SAMPLE_STEP` and at the end; self-collision is checked at every
sample where some joint has moved more than :data:`COLLISION_STEP` since the last check (and at
the first and last), so no joint moves more than 1 deg unchecked (1.6 mm at the tip of the
longest finger).

Units: [s], [m], [rad], [N], [degC].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import SmaState, initial_state, max_tension, sma_step
from ..exceptions import InvalidInput
from ..hand import Hand
from ..tendons.actuation import Actuation
from ..tendons.equilibrium import FRICTION, Equilibrium  # noqa: F401 (FRICTION: documented here)
from .format import Schedule
from .sma_control import effective_stroke

SAMPLE_STEP = 0.05
"""Time between reconstructed samples [s]."""

COLLISION_STEP = np.radians(1.0)
"""Largest joint motion between two self-collision checks [rad]."""

FINAL_TOLERANCE = np.radians(2.0)
"""Largest final joint error of a verified executed path, per joint [rad]."""

PLANNED_OVERLAP = 0.5e-3
"""Overlap [m] beyond the plan's own at the same moment that counts as a collision (see
:func:`verify_executed`)."""


# ---- actuator histories -------------------------------------------------------------------


@dataclass(frozen=True)
class Commands:
    """Piecewise-constant commands of every channel, from a schedule's events.

    Attributes:
        names: Channel names (the hand's order).
        times: Per channel, the times [s] its command changes (sorted).
        values: Per channel, the command from each change on: motor -1/0/+1, SMA duty.
    """

    names: tuple[str, ...]
    times: tuple[NDArray[np.float64], ...]
    values: tuple[NDArray[np.float64], ...]

    @classmethod
    def from_schedule(cls, schedule: Schedule, names: Sequence[str]) -> Commands:
        """Read the events (stable-sorted by time; unknown channels are ignored)."""
        index = {name: i for i, name in enumerate(names)}
        per: list[list[tuple[float, int, float]]] = [[] for _ in names]
        for order, event in enumerate(schedule.events):
            i = index.get(event.channel)
            if i is None:
                continue
            value = {"fwd": 1.0, "rev": -1.0, "stop": 0.0, "off": 0.0}.get(event.action)
            if event.action == "on":
                value = float(event.duty or 0.0)
            if value is None:
                continue
            per[i].append((event.t, order, value))
        times, values = [], []
        for items in per:
            items.sort()
            times.append(np.array([t for t, _, _ in items], dtype=float))
            values.append(np.array([v for _, _, v in items], dtype=float))
        return cls(tuple(names), tuple(times), tuple(values))

    def value_at(self, channel: int, t: float) -> float:
        """The command of a channel at time ``t`` (0 before its first event)."""
        times = self.times[channel]
        i = int(np.searchsorted(times, t, side="right")) - 1
        return float(self.values[channel][i]) if i >= 0 else 0.0


def motor_positions(commands: Commands, channel: int, start: float, speed: float,
                    stroke: float, times: NDArray[np.float64], clip: bool = True
                    ) -> NDArray[np.float64]:
    """Nut positions [m] of one motor at ``times`` [s] (held within its stroke if ``clip``)."""
    changes, values = commands.times[channel], commands.values[channel]
    knots = np.concatenate([[0.0], changes])
    commands_after = np.concatenate([[0.0], values])
    positions = np.empty(len(knots))
    x = start
    for i in range(len(knots)):
        positions[i] = x
        if i + 1 < len(knots):
            x = x + commands_after[i] * speed * (knots[i + 1] - knots[i])
            if clip:
                x = min(max(x, 0.0), stroke)
    at = np.clip(np.searchsorted(knots, times, side="right") - 1, 0, len(knots) - 1)
    out = positions[at] + commands_after[at] * speed * (times - knots[at])
    return np.clip(out, 0.0, stroke) if clip else out


def sma_states(commands: Commands, channel: int, params, times: NDArray[np.float64]
               ) -> list[SmaState]:
    """SMA states at ``times`` [s] (sorted), stepping the thermal model exactly."""
    changes, values = commands.times[channel], commands.values[channel]
    state = initial_state(params)
    out: list[SmaState] = []
    if len(changes) == 0:
        return [state] * len(times)
    now, duty, j = 0.0, 0.0, 0
    for t in times:
        while j < len(changes) and changes[j] <= t:
            state = sma_step(params, state, duty, max(changes[j] - now, 0.0))
            now, duty = max(changes[j], now), values[j]
            j += 1
        state = sma_step(params, state, duty, max(t - now, 0.0))
        now = max(t, now)
        out.append(state)
    return out


# ---- the executed path --------------------------------------------------------------------


@dataclass(frozen=True)
class ExecutedPath:
    """A schedule's reconstructed execution.

    Attributes:
        times: Sample times [s].
        q: Configurations [rad], (m, nq).
        motor_position: Nut positions [m], (m, 15), within the stroke.
        motor_command: Motor commands at the samples (-1/0/+1), (m, 15).
        motor_travel: Nut positions without the stroke's ends [m], (m, 15) (where the
            commands would take an unbounded nut).
        sma_stroke: Effective SMA contractions [m], (m, 17).
        sma_temperature: Wire temperatures [degC], (m, 17).
        tensions: Tendon tensions [N], (m, 32), channel order.
        checked: Indices of the samples checked for self-collision.
        distances: Smallest self distance at each checked sample [m].
        pairs: The closest link pair at each checked sample.
    """

    times: NDArray[np.float64]
    q: NDArray[np.float64]
    motor_position: NDArray[np.float64]
    motor_command: NDArray[np.float64]
    motor_travel: NDArray[np.float64]
    sma_stroke: NDArray[np.float64]
    sma_temperature: NDArray[np.float64]
    tensions: NDArray[np.float64]
    checked: NDArray[np.int64]
    distances: NDArray[np.float64]
    pairs: tuple[tuple[str, str], ...]

    @property
    def final(self) -> NDArray[np.float64]:
        """The configuration at the end [rad]."""
        return self.q[-1]

    @property
    def min_distance(self) -> float:
        """Smallest self distance over the checked samples [m]."""
        return float(self.distances.min()) if len(self.distances) else math.inf


@dataclass(frozen=True)
class ObjectStops:
    """Where a grasped object stops the digits that the plan squeezes past it.

    Attributes:
        start: Schedule time [s] from which the object is in the way (the squeeze's start).
        grasp: The plan's configuration at the end of its closing, the grasp [rad].
        lower: Lower bounds of the coordinates from ``start`` on [rad].
        upper: Upper bounds [rad].
    """

    start: float
    grasp: NDArray[np.float64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]


def object_stops(hand: Hand, schedule: Schedule) -> ObjectStops | None:
    """The grasped object as joint stops, from the schedule's plan (``meta.plan``, ``timing``).

    A grasp's plan closes the digits onto the object, then commands them past it (the
    ``squeeze`` phase) so that the flexors press. The object itself is not in the schedule;
    where the hand would close on it, each coordinate the squeeze moves stops at its value at
    the end of the closing, on the side it is squeezed towards. None for a plan without a
    squeeze (a gesture) or without the meta.
    """
    plan, timing = schedule.meta.get("plan"), schedule.meta.get("timing")
    if not isinstance(plan, Mapping) or not isinstance(timing, Mapping):
        return None
    try:
        points = np.array(plan["q"], dtype=float)
        labels = [str(label) for label in plan["phases"]]
        starts = [float(p["start"]) for p in timing["phases"] if p["phase"] == "squeeze"]
    except (KeyError, TypeError, ValueError):
        return None
    if points.ndim != 2 or points.shape[1] != hand.nq or len(labels) != len(points):
        return None
    closed = [i for i, label in enumerate(labels) if label.startswith("close")]
    squeezed = [i for i, label in enumerate(labels) if label == "squeeze"]
    if not closed or not squeezed or not starts:
        return None
    grasp, pressed = points[closed[-1]], points[squeezed[-1]]
    upper = np.where(pressed > grasp + 1e-9, np.minimum(grasp, hand.upper), hand.upper)
    lower = np.where(pressed < grasp - 1e-9, np.maximum(grasp, hand.lower), hand.lower)
    return ObjectStops(min(starts), grasp, lower, upper)


def reconstruct(
    hand: Hand,
    schedule: Schedule,
    actuation: Actuation | None = None,
    step: float = SAMPLE_STEP,
    collisions: bool = True,
    with_object: bool = True,
) -> ExecutedPath:
    """Reconstruct what the hardware does with ``schedule`` (module docstring).

    Args:
        hand: The hand.
        schedule: The schedule (events of unknown channels are ignored).
        actuation: The actuation model (default: built from ``hand``).
        step: Sample spacing [s].
        collisions: Whether to check self-collision.
        with_object: Whether the grasped object stops the digits the plan squeezes past it
            (:func:`object_stops`); without it they close on into free space.

    Returns:
        The executed path.
    """
    if not (math.isfinite(step) and step > 0.0):
        raise InvalidInput(f"step must be > 0 [s], got {step}")
    act = actuation or hand.actuation
    commands = Commands.from_schedule(schedule, act.names)
    duration = schedule.duration
    count = max(int(math.ceil(duration / step - 1e-9)), 1)
    times = np.linspace(0.0, duration, count + 1) if duration > 0 else np.zeros(1)
    initial = _initial_positions(schedule, act)
    speed, stroke = act.motor.speed, act.motor.stroke
    n_motor, n_sma = len(act.motor_index), len(act.sma_index)
    positions = np.empty((len(times), n_motor))
    travel = np.empty((len(times), n_motor))
    command = np.empty((len(times), n_motor))
    for j, c in enumerate(act.motor_index):
        positions[:, j] = motor_positions(commands, int(c), initial[j], speed, stroke, times)
        travel[:, j] = motor_positions(commands, int(c), initial[j], speed, stroke, times,
                                       clip=False)
        command[:, j] = [commands.value_at(int(c), float(t)) for t in times]
    strokes = np.zeros((len(times), n_sma))
    temperatures = np.full((len(times), n_sma), act.sma.ambient_temperature)
    forces = np.zeros((len(times), n_sma))
    for j, c in enumerate(act.sma_index):
        if len(commands.times[int(c)]) == 0:
            continue
        states = sma_states(commands, int(c), act.sma, times)
        strokes[:, j] = [effective_stroke(act.sma, s) for s in states]
        temperatures[:, j] = [s.temperature for s in states]
        forces[:, j] = [max_tension(act.sma, s) for s in states]
    solver = Equilibrium(act)
    start = schedule.target if schedule.target is not None else hand.neutral()
    plan_start = schedule.planned_q(0.0)
    guess = plan_start if plan_start is not None and len(plan_start) == hand.nq else (
        start if len(start) == hand.nq else hand.neutral())
    q = np.empty((len(times), hand.nq))
    tensions = np.empty((len(times), len(act.names)))
    previous = np.array(guess, dtype=float)
    stops = object_stops(hand, schedule) if with_object else None
    free = (hand.lower, hand.upper)
    squeeze_start, stopped = (stops.start, (stops.lower, stops.upper)) if stops else (
        math.inf, free)
    for i in range(len(times)):
        blocked = times[i] >= squeeze_start
        bounds = stopped if blocked else free
        first = blocked and (i == 0 or times[i - 1] < squeeze_start)
        if i > 0 and not first and np.array_equal(positions[i], positions[i - 1]) and (
            np.array_equal(strokes[i], strokes[i - 1])
        ) and np.array_equal(forces[i], forces[i - 1]):
            q[i], tensions[i] = q[i - 1], tensions[i - 1]  # nothing changed
            continue
        q[i], tensions[i] = solver.solve(previous, previous, positions[i], strokes[i], forces[i],
                                         bounds=bounds)
        previous = q[i]
    checked, distances, pairs = [], [], []
    if collisions:
        last = None
        for i in range(len(times)):
            if last is None or i == len(times) - 1 or np.abs(q[i] - q[last]).max() > (
                COLLISION_STEP
            ):
                distance, pair = hand.min_self_distance(q[i])
                checked.append(i)
                distances.append(distance)
                pairs.append(pair)
                last = i
    arrays = (times, q, positions, command, travel, strokes, temperatures, tensions)
    for array in arrays:
        array.flags.writeable = False
    return ExecutedPath(*arrays, np.array(checked, dtype=np.int64), np.array(distances),
                        tuple(pairs))


def _initial_positions(schedule: Schedule, act: Actuation) -> NDArray[np.float64]:
    """Motor positions at time 0 from ``meta.initial.motor_position`` (default 0) [m]."""
    out = np.zeros(len(act.motor_index))
    initial = schedule.meta.get("initial", {})
    values = initial.get("motor_position", {}) if hasattr(initial, "get") else {}
    for j, c in enumerate(act.motor_index):
        value = values.get(act.names[int(c)], 0.0) if hasattr(values, "get") else 0.0
        if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(
            value
        ):
            out[j] = float(value)
    return out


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

    0 where the schedule's plan (``meta.plan``) keeps the links apart; in a phase where the
    plan itself makes links overlap (a grasp squeezing the fingers into the object, which is
    not simulated), that overlap plus :data:`PLANNED_OVERLAP`.
    """
    plan = schedule.meta.get("plan")
    timing = schedule.meta.get("timing")
    if not isinstance(plan, Mapping) or not isinstance(timing, Mapping):
        return lambda t: 0.0
    try:
        points = np.array(plan["q"], dtype=float)
        labels = list(plan["phases"])
        phases = [(float(p["start"]), float(p["end"]), str(p["phase"]))
                  for p in timing["phases"]]
    except (KeyError, TypeError, ValueError):
        return lambda t: 0.0
    if points.ndim != 2 or points.shape[1] != hand.nq or len(labels) != len(points):
        return lambda t: 0.0
    own: dict[str, float] = {}
    for label in set(labels):
        chosen = [q for q, name in zip(points, labels, strict=True) if name == label]
        own[label] = min(hand.min_self_distance(q)[0] for q in chosen)

    def allowed(t: float) -> float:
        for start, end, label in phases:
            if start <= t <= end and label in own:
                return min(own[label] - PLANNED_OVERLAP, 0.0)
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
        InvalidInput: No target given and none in the schedule's ``meta``.
    """
    stops = object_stops(hand, schedule)
    goal = target if target is not None else (
        stops.grasp if stops is not None else schedule.target)
    if goal is None:
        raise InvalidInput("the schedule has no plan in its meta: pass the target q")
    goal = hand.check_q(np.asarray(goal, dtype=float))
    path = executed if executed is not None else reconstruct(hand, schedule)
    errors = np.abs(hand.joint_angles(path.final) - hand.joint_angles(goal))
    worst = int(np.argmax(errors))
    if len(path.distances):
        k = int(np.argmin(path.distances))
        distance, pair = float(path.distances[k]), path.pairs[k]
    else:
        distance, pair = hand.min_self_distance(path.final)
    allowed = planned_clearance(hand, schedule)
    free = not any(path.distances[k] <= allowed(float(path.times[int(path.checked[k])]))
                   for k in np.flatnonzero(path.distances <= 0.0))
    return ExecutedReport(
        path.final.copy(), goal, errors, float(errors[worst]), hand.joint_names[worst],
        distance, pair, free, bool(free and errors.max() <= tolerance), tolerance,
    )
