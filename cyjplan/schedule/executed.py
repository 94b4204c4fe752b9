r"""What the hardware will do with a schedule, reconstructed from the schedule alone.

**Actuators.** A motor's nut position is the integral of its commands,
:math:`x(t) = x_0 + \int u\,v\,dt` (open loop, as the firmware dead-reckons it), held within
its stroke by the module's ends. An SMA's state follows the lumped thermal model under the
relay duties (:func:`~cyjplan.actuators.sma.sma_step`, exact for each constant-duty piece),
starting cold; its contraction is :func:`~cyjplan.schedule.sma_control.effective_stroke`.

**Joints.** The hand then sits where its tendons and springs balance: the quasi-static
equilibrium of :class:`~cyjplan.tendons.equilibrium.Equilibrium` (``hand.actuation.equilibrium``,
the energy it minimizes and how, in its docstring), warm-started from the previous sample.
Each tendon's tension is :math:`k \sigma` (the wire's capped): the statics estimate the
validator uses.

**Friction** (``friction=True``). Each joint has its dry friction
(:mod:`~cyjplan.schedule.friction`): a joint moves only as far as the tendons and springs
overcome it, and stays where it was when they do not. The validator's gate runs without it.
**Weight** (``gravity=True``): the links' weight for the plan's wrist rotation
(:mod:`~cyjplan.schedule.gravity`), a constant torque at each sample like the friction's, on
the coordinates only SMA modules move (the ab/ads and the thumb's CMC).

**The object.** A grasp's object is not in the schedule, but its plan (``Schedule.plan``) says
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
from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidInput
from ..hand import Hand
from ..motion.phase import Phase
from ..tendons.actuation import Actuation
from ..tendons.equilibrium import FRICTION, Equilibrium  # noqa: F401 (FRICTION: documented here)
from ..tendons.reach import sma_coordinates
from .commands import Histories, histories
from .format import Schedule
from .friction import coordinate_friction, frictional_pose
from .gravity import gravity_torques, wrist_rotations
from .memo import min_self_distance, schedule_memo

SAMPLE_STEP = 0.05
"""Time between reconstructed samples [s]."""

COLLISION_STEP = np.radians(1.0)
"""Largest joint motion between two self-collision checks [rad]."""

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
    """The grasped object as joint stops, from the schedule's plan and timing.

    A grasp's plan closes the digits onto the object, then commands them past it (the
    ``squeeze`` phase) so that the flexors press. The object itself is not in the schedule;
    where the hand would close on it, each coordinate the squeeze moves stops at its value at
    the end of the closing, on the side it is squeezed towards. None for a plan without a
    squeeze (a gesture), or a schedule without a plan or timing.
    """
    plan, timing = schedule.plan, schedule.timing
    if plan is None or timing is None or plan.nq != hand.nq:
        return None
    starts = timing.starts(Phase.SQUEEZE)
    closed = [i for i, label in enumerate(plan.phases) if label.phase is Phase.CLOSE]
    squeezed = [i for i, label in enumerate(plan.phases) if label.phase is Phase.SQUEEZE]
    if not closed or not squeezed or not starts:
        return None
    grasp, pressed = plan.q[closed[-1]].copy(), plan.q[squeezed[-1]]
    upper = np.where(pressed > grasp + 1e-9, np.minimum(grasp, hand.upper), hand.upper)
    lower = np.where(pressed < grasp - 1e-9, np.maximum(grasp, hand.lower), hand.lower)
    return ObjectStops(min(starts), grasp, lower, upper)


def _poses(hand: Hand, act: Actuation, times: NDArray[np.float64], actuators: Histories,
           guess: NDArray[np.float64], stops: ObjectStops | None,
           friction: NDArray[np.float64] | None = None,
           head: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
           rotations: NDArray[np.float64] | None = None
           ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The equilibrium configuration [rad] and tensions [N] at every sample.

    Args:
        hand: The hand.
        act: Its actuation model.
        times: The sample times [s].
        actuators: The actuators' states there.
        guess: Where the hand starts [rad].
        stops: The object's stops, or None (no object).
        friction: Each coordinate's dry friction [N m] (:func:`frictional_pose`), or None.
        head: The configurations and tensions of the first samples, already solved the same
            way (the path with and without the object agree up to the squeeze): the solve
            goes on from the sample after them, warm-started from the last of them.
        rotations: The wrist's rotation at each sample (n, 3, 3): the digits' weight
            (:func:`~cyjplan.schedule.gravity.gravity_torques`) loads the coordinates only SMA
            modules move; None: no weight.
    """
    solver = act.equilibrium
    positions, strokes, forces = (actuators.motor_position, actuators.sma_stroke,
                                  actuators.sma_force)
    q = np.empty((len(times), hand.nq))
    tensions = np.empty((len(times), len(act.names)))
    previous = np.array(guess, dtype=float)
    begin = 0
    if head is not None and len(head[0]):
        begin = len(head[0])
        q[:begin], tensions[:begin] = head
        previous = q[begin - 1]
    free = (hand.lower, hand.upper)
    weak = None if rotations is None else sma_coordinates(hand)
    squeeze_start, stopped = (stops.start, (stops.lower, stops.upper)) if stops else (
        math.inf, free)
    same = _unchanged(times, (positions, strokes, forces) if rotations is None else (
        positions, strokes, forces, rotations))
    for i in range(begin, len(times)):
        blocked = times[i] >= squeeze_start
        bounds = stopped if blocked else free
        first = blocked and (i == 0 or times[i - 1] < squeeze_start)
        if same[i] and not first:
            q[i], tensions[i] = q[i - 1], tensions[i - 1]  # nothing changed
            continue
        state = (positions[i], strokes[i], forces[i])
        load = 0.0 if rotations is None or weak is None else np.where(
            weak, gravity_torques(hand, previous, rotations[i]), 0.0)
        q[i], tensions[i] = solver.solve(previous, previous - load / solver.friction, *state,
                                         bounds=bounds)
        if friction is not None:
            q[i], tensions[i] = frictional_pose(solver, previous, q[i], friction, state, bounds,
                                                load)
        previous = q[i]
    return q, tensions


def _unchanged(times: NDArray[np.float64], inputs: tuple[NDArray[np.float64], ...]
               ) -> NDArray[np.bool_]:
    """Per sample, whether every input equals the sample's before (False at the first)."""
    same = np.zeros(len(times), dtype=bool)
    if len(times) > 1:
        same[1:] = True
        for values in inputs:
            flat = values.reshape(len(values), -1)
            same[1:] &= np.all(flat[1:] == flat[:-1], axis=1)
    return same


def _self_distances(hand: Hand, q: NDArray[np.float64]
                    ) -> tuple[list[int], list[float], list[tuple[str, str]]]:
    """The samples checked for self-collision (module docstring), their distances [m], pairs."""
    checked: list[int] = []
    distances: list[float] = []
    pairs: list[tuple[str, str]] = []
    last = None
    for i in range(len(q)):
        if last is None or i == len(q) - 1 or np.abs(q[i] - q[last]).max() > COLLISION_STEP:
            distance, pair = min_self_distance(hand, q[i])
            checked.append(i)
            distances.append(distance)
            pairs.append(pair)
            last = i
    return checked, distances, pairs


def _read_only(array: NDArray[Any]) -> NDArray[Any]:
    array.flags.writeable = False
    return array


def _sampled(schedule: Schedule, act: Actuation, step: float, memo: dict[Hashable, Any]
             ) -> tuple[NDArray[np.float64], Histories]:
    """The sample times [s] and the actuators there (computed once per schedule and step)."""
    key = ("histories", step)
    if key not in memo:
        duration = schedule.duration
        count = max(int(math.ceil(duration / step - 1e-9)), 1)
        times = np.linspace(0.0, duration, count + 1) if duration > 0 else np.zeros(1)
        actuators = histories(schedule, act, times)
        memo[key] = (_read_only(times), Histories(*(_read_only(a) for a in actuators)))
    return memo[key]


def _solved(hand: Hand, schedule: Schedule, act: Actuation, step: float, with_object: bool,
            friction: bool, memo: dict[Hashable, Any], gravity: bool = False
            ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The configurations [rad] and tensions [N] at the samples (once per set of options).

    The path with the object and the one without it are solved alike until the squeeze
    starts; whichever comes second goes on from the other's samples before it.
    """
    key = ("poses", step, with_object, friction, gravity)
    if key in memo:
        return memo[key]
    times, actuators = _sampled(schedule, act, step, memo)
    stops = object_stops(hand, schedule)
    other = memo.get(("poses", step, not with_object, friction, gravity))
    head = None
    if other is not None:
        shared = len(times) if stops is None else int(np.searchsorted(times, stops.start))
        head = (other[0][:shared], other[1][:shared])
    plan = schedule.plan
    guess = plan.at(0.0) if plan is not None and plan.nq == hand.nq else hand.neutral()
    q, tensions = _poses(hand, act, times, actuators, guess, stops if with_object else None,
                         coordinate_friction(hand) if friction else None, head,
                         wrist_rotations(plan, times) if gravity else None)
    memo[key] = (_read_only(q), _read_only(tensions))
    return memo[key]


def reconstruct(
    hand: Hand,
    schedule: Schedule,
    actuation: Actuation | None = None,
    step: float = SAMPLE_STEP,
    collisions: bool = True,
    with_object: bool = True,
    friction: bool = False,
    gravity: bool = False,
) -> ExecutedPath:
    """Reconstruct what the hardware does with ``schedule`` (module docstring).

    Computed once per schedule object and set of arguments (:mod:`~cyjplan.schedule.memo`):
    a second call returns the same :class:`ExecutedPath`.

    Args:
        hand: The hand.
        schedule: The schedule (events of unknown channels are ignored).
        actuation: The actuation model (default: built from ``hand``).
        step: Sample spacing [s].
        collisions: Whether to check self-collision.
        with_object: Whether the grasped object stops the digits the plan squeezes past it
            (:func:`object_stops`); without it they close on into free space.
        friction: Whether the joints have their dry friction
            (:mod:`~cyjplan.schedule.friction`), as MuJoCo's and the hand's do: the
            prediction of where each joint ends; without it (the gate's model) they sit
            where the tendons and springs balance.
        gravity: Whether the digits weigh (:mod:`~cyjplan.schedule.gravity`, the wrist's
            rotation from the plan), as MuJoCo's and the hand's do; with ``friction`` the
            prediction of whether a weakly pulled joint (an SMA abduction) moves at all.

    Returns:
        The executed path.
    """
    if not (math.isfinite(step) and step > 0.0):
        raise InvalidInput(f"step must be > 0 [s], got {step}")
    act = actuation or hand.actuation
    memo = schedule_memo(schedule, hand, act)
    step = float(step)
    key = ("path", step, collisions, with_object, friction, gravity)
    if key in memo:
        return memo[key]
    times, actuators = _sampled(schedule, act, step, memo)
    q, tensions = _solved(hand, schedule, act, step, with_object, friction, memo, gravity)
    checked, distances, pairs = _self_distances(hand, q) if collisions else ([], [], [])
    memo[key] = ExecutedPath(times, q, actuators.motor_position, actuators.motor_command,
                             actuators.motor_travel, actuators.sma_stroke,
                             actuators.sma_temperature, tensions,
                             _read_only(np.array(checked, dtype=np.int64)),
                             _read_only(np.array(distances)), tuple(pairs))
    return memo[key]


def is_reconstruction(hand: Hand, schedule: Schedule, act: Actuation, path: ExecutedPath) -> bool:
    """Whether ``path`` is :func:`reconstruct`'s default path of ``schedule`` (the gate's)."""
    default = ("path", SAMPLE_STEP, True, True, False, False)
    return schedule_memo(schedule, hand, act).get(default) is path


def tensions_at(hand: Hand, schedule: Schedule, path: ExecutedPath, times: NDArray[np.float64],
                actuation: Actuation | None = None, with_object: bool = True,
                friction: bool = False, actuators: Histories | None = None,
                where: NDArray[np.bool_] | None = None) -> NDArray[np.float64]:
    """Tendon tensions [N], (len(times), 32), at any ``times`` [s] between the path's samples.

    Each time is solved on its own, warm-started from the path's last sample before it (the
    validator's exact motor rules evaluate every event time this way).

    Args:
        hand: The hand.
        schedule: The schedule.
        path: Its reconstruction (:func:`reconstruct`, same options).
        times: The times [s].
        actuation: The actuation model (default: built from ``hand``).
        with_object: As in :func:`reconstruct`.
        friction: As in :func:`reconstruct`.
        actuators: The actuators' states at ``times``, if already known
            (:func:`~cyjplan.schedule.commands.histories` at the same times).
        where: Which times to solve (default: all); the others' rows are NaN.
    """
    act = actuation or hand.actuation
    times = np.asarray(times, dtype=float)
    if actuators is None:
        actuators = histories(schedule, act, times)
    stops = object_stops(hand, schedule) if with_object else None
    frictions = coordinate_friction(hand) if friction else None
    out = np.full((len(times), len(act.names)), np.nan)
    before = np.clip(np.searchsorted(path.times, times, side="right") - 1, 0, len(path.times) - 1)
    for i in range(len(times)) if where is None else np.flatnonzero(where).tolist():
        _, tension = _poses(hand, act, times[i:i + 1], actuators.at(i), path.q[before[i]], stops,
                            frictions)
        out[i] = tension[0]
    return out
