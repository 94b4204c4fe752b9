r"""``compile_schedule``: a joint trajectory becomes timed motor and SMA-relay events.

1. **Path points.** The trajectory's samples, each segment split so that no joint moves more
   than :data:`MAX_JOINT_STEP` between two points (the path is linear in ``q`` between
   samples).
2. **Actuator targets** at every point (:mod:`~cyjplan.schedule.targets`): the
   motors' nut positions :math:`x = l^0 - l(q) + t/k` and the SMAs' contractions, with the
   tendon stretch :math:`t/k` that holding the springs needs added (tensions from
   :meth:`~cyjplan.tendons.actuation.Actuation.holding_tensions`), and, fed forward, the
   stretch that overcoming a flexing joint's dry friction takes (faded out over a squeeze,
   none in a pinch: :mod:`~cyjplan.schedule.friction`). A *spring*-role SMA holds
   its coordinate whenever it is off its rest; a *pair*-role SMA from the start of a pull to
   the start of the next release; an *extensor* takes up its tendon while its joint extends
   by at least :data:`ASSIST_MIN_RISE` (short of taut by :data:`EXTENSOR_MARGIN` plus
   :data:`EXTENSOR_LEAD` tracking tolerances, so it never pulls against its flexor, which
   leads its plan) and is switched off after. Every SMA's contraction is capped (its
   *ceiling*) where it would start pulling against the planned pose. A path that needs a
   spring-held joint on its spring's side of the rest, or a phase that ends where such a joint
   is held by a wire weaker than its spring, raises :class:`~cyjplan.exceptions.Unreachable`.
3. **Timing.** The phases are kept in order (each phase starts when every digit has finished
   the previous one). Segments in which no joint moves keep the trajectory's duration (holds,
   wrist motions). Otherwise the hand's coordinates run on *clocks*, one for each digit's
   motor-driven coordinates and one for its SMA-only ones (ab/ad, the thumb's CMC ab/ad and
   rotation), each following its part of the path as fast as its actuators allow: a
   point-to-point interval lasts :math:`\max_c |\Delta x_c| / v` over the clock's motors (the
   exact time-optimal scaling of a piecewise-linear path under the per-channel speed limit
   :math:`v`; knots on the millisecond grid). The SMA plans
   (:func:`~cyjplan.schedule.sma_control.plan_sma`) then ask for longer intervals where heating
   or cooling cannot keep up, and the timing is redone until they need nothing more. If the
   clocks' independent times make the planned path come closer than :data:`CLOCK_CLEARANCE`
   to self-collision where the trajectory did not, the clocks of the two digits involved are
   put on one time (sharing every interval's duration) and the phase is timed again, until it
   is clear; at worst the whole hand runs on one clock (``"sync"``, the trajectory's own
   path). A phase whose wrist moves while the hand does always runs on one clock, and so does
   a phase in which several digits close in lockstep (``close:thumb+index``): they arrive at
   the object at the same time, as a pinch must (a light object is pushed over by whichever
   side arrives first). Digits that close each on its own time (``close:index,thumb``, a
   wrap) start together and arrive together: each clock's intervals are stretched to end with
   the phase, which lasts as long as its slowest clock (:mod:`~cyjplan.schedule.blocks`); so
   does a lockstep closing followed by a squeeze (the closing ends where the digits meet the
   object). No extensor assists an extension that starts in a closing: the joint flexes
   again before the phase ends, and the heated wire would have to cool first. Nothing moves
   in a static phase but a deferred pre-shape: given the grasp's object check
   (``object_check``), a pre-shape may be cut short where the approach starts: a digit still
   pre-shaping goes on while the wrist approaches and then while the others close, if it
   keeps clear of the object and its support
   (:mod:`~cyjplan.schedule.layout`, :mod:`~cyjplan.schedule.deferral`); one of SMA-only
   coordinates, if its executed path, lags and all, keeps clear too
   (:mod:`~cyjplan.schedule.sma_deferral`).
4. **Events.** Motors follow their profiles by switching
   (:func:`~cyjplan.schedule.motor_control.track`, within ``tracking_tolerance``); the SMA
   plans become ``on``/``off`` events. The schedule ends with every channel switched off at
   ``Schedule.duration``, but a grasp's: its SMAs that hold a contraction stay on at their
   steady holding duty (:mod:`~cyjplan.schedule.held`; the firmware keeps them on).

The makespan is reported against a lower bound that no schedule of this trajectory beats
while nothing moves in its static phases: the phases' fixed durations plus the largest, over
channels, of a motor's total travel over its speed and an SMA's unavoidable heating (cold to
:math:`A_s` at full power, for every SMA that must contract). ``phase_lower_bound`` adds that
per phase (phases run in order). A pre-shape deferred into the approach may end before it.

Units: [s] (events on the 1 ms grid), [m], [rad].
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..exceptions import InvalidInput
from ..hand import Hand
from ..motion.phase import Phase
from ..motion.plan import Plan
from ..tendons.actuation import Actuation
from .blocks import Block, merge_clocks, phase_blocks, phase_of, without_closing_assists
from .clock_check import CLOCK_CLEARANCE, ClockCheck
from .clocks import Clocks, digit_clocks
from .compiled_plan import compiled_plan
from .deferral import defer
from .deferred_path import ObjectCheck
from .format import HAND, Event, Schedule, ScheduleChannel
from .friction import feed_forward_weights
from .held import final_holds, is_grasp
from .makespan import lower_bounds, makespan
from .motor_control import track
from .path import MAX_JOINT_STEP, PathPoints, path_points
from .pins import PIN_MAP
from .reachability import UNREACHABLE_ANGLE, check_holdable, check_reachable
from .records import InitialState, PhaseWindow, Timing
from .sma_control import DutyPlan, hold_temperature
from .sma_deferral import executed_near, sma_tails
from .targets import ASSIST_MIN_RISE, EXTENSOR_LEAD, EXTENSOR_MARGIN, Targets, actuator_targets
from .timing import Timeline, Timer
from .validator import validate_schedule

__all__ = ["ASSIST_MIN_RISE", "CLOCK_CLEARANCE", "EXTENSOR_LEAD", "EXTENSOR_MARGIN",
           "MAX_JOINT_STEP", "TIMINGS", "TRACKING_TOLERANCE", "UNREACHABLE_ANGLE",
           "compile_schedule"]

TRACKING_TOLERANCE = 0.05e-3
"""Default largest lead of a motor over its profile [m]."""

TIMINGS = ("async", "sync")
"""The ``timing`` options of :func:`compile_schedule`."""

_Events = list[tuple[int, int, str, float | None]]  # (ms, channel, action, duty)


def _time_clocks(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, blocks: list[Block],
                 timer: Timer, timing: str, check_collisions: bool,
                 object_check: ObjectCheck | None, refused: frozenset[str]
                 ) -> dict[str, Timeline]:
    """Every clock's knots: phases timed, clocks that would collide put on one time.

    With an object check, a pre-shape is deferred where the object leaves room for it
    (:mod:`~cyjplan.schedule.deferral`; its SMA-only clocks too, but the ``refused`` digits').
    """
    for block in blocks:
        if block.mode == "async":
            if timing == "sync":
                block.mode = "sync"
            else:
                block.groups = [[c] for c in clocks.names]
    sequential = None
    if object_check is not None and timing == "async":
        timelines, sequential = defer(hand, tr, path, clocks, timer, object_check, True,
                                      refused)
    else:
        timelines = timer.time()
    if not check_collisions:
        return timelines
    check = ClockCheck(hand, path, clocks)
    for _ in range(len(blocks) * len(clocks.names) + 1):
        bad = check.colliding(blocks, timelines)
        if not bad:
            break
        if timer.cut is not None:  # the deferred pre-shape collides: defer nothing
            timer.cut = None
            if sequential is not None:  # timed afresh, it is the sequential timing again
                timelines = sequential.restore(timer)
                continue
        else:
            for b, pair in bad.items():
                merge_clocks(blocks[b], pair, clocks)
        timer.reset()  # the SMAs' needs depend on the timing: work them out afresh
        timelines = timer.time()
    return timelines


def _motor_events(act: Actuation, clocks: Clocks, targets: Targets,
                  timelines: dict[str, Timeline], tolerance: float) -> tuple[_Events, int]:
    """Each motor's switching along its clock's profile, and the last switch [ms]."""
    events: _Events = []
    end = 0
    for k, c in enumerate(act.motor_index):
        line = timelines[clocks.channel[int(c)]]
        changes, _ = track(line.times, targets.X[line.points, k], float(targets.X[0, k]),
                           act.motor.speed, tolerance)
        for t, command in changes:
            events.append((t, int(c), {1: "fwd", -1: "rev", 0: "stop"}[command], None))
            end = max(end, t)
    return events, end


def _sma_events(act: Actuation, plans: dict[int, DutyPlan | None]) -> tuple[_Events, int]:
    """Each SMA plan's duty changes as on/off events, and the plans' end [ms]."""
    events: _Events = []
    end = 0
    for e in act.sma_index:
        plan = plans.get(int(e))
        if plan is None:
            continue
        previous = 0.0
        for t, duty in plan.segments:
            if duty == previous:
                continue
            events.append((t, int(e), "on" if duty > 0 else "off", duty if duty > 0 else None))
            previous = duty
        end = max(end, plan.time)
    return events, end


def _events(act: Actuation, motor: tuple[_Events, int], sma: tuple[_Events, int],
            end: int, held: dict[int, float]) -> tuple[tuple[Event, ...], int]:
    """All events in time order, ending with every channel off at the end [ms] but ``held``."""
    end = max(end, motor[1], sma[1])
    # a command at the end itself is overridden by the final stop/off (one event per time)
    events = [event for event in motor[0] + sma[0] if event[0] < end]
    for c in range(len(act.names)):
        events.append((end, c, "stop" if act.kinds[c] == "motor" else "on" if c in held
                       else "off", held.get(c)))
    events.sort(key=lambda item: (item[0], item[1]))
    return tuple(Event(t / 1000.0, act.names[c], action, duty)
                 for t, c, action, duty in events), end


def _phase_timing(blocks: list[Block], tolerance: float, extensor_assist: bool) -> Timing:
    """The phases' windows (the ready phase only if it takes time) and the options."""
    windows = tuple(
        PhaseWindow(b.phase, b.start * 1e-3, b.end * 1e-3, "static" if b.static else b.mode,
                    tuple(tuple(g) for g in b.groups) if b.mode == "async" and not b.static
                    else ())
        for b in blocks if b.end > b.start or b.phase.phase is not Phase.READY)
    return Timing(windows, tolerance if math.isfinite(tolerance) else None, extensor_assist)


def _meta(act: Actuation, description: str) -> dict[str, Any]:
    """What the compiler assumed, for the reader: nothing reads it back."""
    return {
        "description": description,
        "tendon": {
            "zero_length": {c.name: c.zero_length for c in act.channels},
            "stiffness": act.tendon_stiffness,
        },
        "limits": {
            "motor_speed": act.motor.speed,
            "motor_stroke": act.motor.stroke,
            "motor_overload_tension": act.motor.overload_tension,
            "sma_stroke": act.sma.stroke,
            "sma_max_temperature": act.sma.max_safe_temperature,
            "sma_hold_temperature": hold_temperature(act.sma),
        },
        "compiler": "cyjplan.compile_schedule",
    }


def _compile(hand: Hand, tr: Plan, act: Actuation, tolerance: float, extensor_assist: bool,
             check_collisions: bool, timing: str, object_check: ObjectCheck | None,
             feed_forward: bool = True, refused: frozenset[str] = frozenset()
             ) -> tuple[Schedule, bool, bool]:
    """The steps of :func:`compile_schedule` (module docstring).

    Returns the schedule, whether any flexor took up friction (the feed-forward changed it)
    and whether a pre-shape was deferred past the approach's start. A schedule whose deferred
    SMA pre-shape fails on its executed path is compiled again with the failing digits' SMA
    clocks ``refused`` deferral (:mod:`~cyjplan.schedule.sma_deferral`).
    """
    path = path_points(tr)
    clocks = digit_clocks(act)
    labels = path.labels(tr)  # of the points after the first (the ready copy)
    weights = feed_forward_weights((labels[0], *labels)) if feed_forward else np.zeros(1)
    targets = actuator_targets(act, path.q, tolerance, extensor_assist, weights)
    check_reachable(hand, act, path.q, targets.needed)
    blocks = phase_blocks(tr, path, targets.X, hand.q_names)
    targets = without_closing_assists(act, targets, blocks)
    ends = sorted({b.last for b in blocks if not b.static} | {path.n - 1})
    check_holdable(hand, act, path.q, targets.desired, targets.tensions, ends,
                   lambda point: phase_of(blocks, point))
    for block in blocks:
        block.moving = frozenset(clocks.moving(path.q[block.first:block.last + 1]))
    timer = Timer(act, clocks, blocks, targets)
    timelines = _time_clocks(hand, tr, path, clocks, blocks, timer, timing, check_collisions,
                             object_check, refused)
    records, end = _events(act, _motor_events(act, clocks, targets, timelines, tolerance),
                           _sma_events(act, timer.sma_plans), blocks[-1].end,
                           final_holds(act.sma, timer.sma_plans) if is_grasp(tr.phases) else {})
    channels = tuple(ScheduleChannel(name, kind, PIN_MAP[name])
                     for name, kind in zip(act.names, act.kinds, strict=True))
    initial = InitialState({act.names[c]: float(targets.X[0, k])
                            for k, c in enumerate(act.motor_index)}, act.sma.ambient_temperature)
    duration = end * 1e-3
    plan = compiled_plan(hand, tr, path, clocks, timelines, timer.static_times)
    schedule = Schedule(channels, records, _meta(act, tr.description), HAND, duration=duration,
                        sma_pwm_period=act.pwm_period, initial=initial,
                        makespan=makespan(duration, lower_bounds(act, blocks, targets)),
                        timing=_phase_timing(blocks, tolerance, extensor_assist), plan=plan)
    tails = sma_tails(timer, timelines, path)
    failing = set() if tails is None or object_check is None else executed_near(
        hand, schedule, object_check, tails)
    if failing:
        return _compile(hand, tr, act, tolerance, extensor_assist, check_collisions, timing,
                        object_check, feed_forward, refused | failing)
    return schedule, bool(np.any(weights)), timer.cut is not None


def compile_schedule(
    hand: Hand,
    trajectory: Any,
    tracking_tolerance: float = TRACKING_TOLERANCE,
    extensor_assist: bool = True,
    check_collisions: bool = True,
    timing: str = "async",
    actuation: Actuation | None = None,
    object_check: ObjectCheck | None = None,
) -> Schedule:
    """Compile a joint trajectory into a hardware schedule (module docstring).

    Args:
        hand: The hand.
        trajectory: A :class:`~cyjplan.motion.Plan` (or anything with ``times``, ``q``,
            ``phases`` and optionally ``wrist``, such as :func:`cyjplan.plan_motion`'s
            result).
        tracking_tolerance: Largest lead of a motor over its planned position [m] (> 0;
            ``inf``: every motor runs straight to the end of each of its moves).
        extensor_assist: Whether extensor SMAs take up their tendons while joints extend.
        check_collisions: Whether per-digit timings are checked for self-collision against
            the trajectory (phases falling back to one clock where they collide).
        timing: ``"async"``: each clock (a digit's motor-driven or SMA-driven coordinates)
            runs on its own time within a phase, clocks that would collide being put on one
            time; ``"sync"``: one time for the whole hand (the trajectory's path in time too).
        actuation: The actuation model (default: built from ``hand``).
        object_check: The grasp's object check (the motion's
            :class:`~cyjplan.motion.collision.MotionChecker`): with it, an ``"async"`` grasp's
            pre-shape may end after the approach has started, where the planned path stays
            clear of the object (:mod:`~cyjplan.schedule.deferral`); without it the phases
            run one after another.

    Returns:
        The schedule; ``schedule.makespan`` has its duration, lower bounds and ratios. When
        the flexors' friction take-up makes it break a rule of :func:`validate_schedule`
        (self-collision, antagonists), it is compiled again without the take-up; when a
        deferred pre-shape still does (the executed path, not the planned one, self-collides),
        again without deferring (with the take-up if that is safe).

    Raises:
        InvalidInput: A trajectory that does not fit the hand, or a bad option.
        OutOfLimits: A sample outside the joint ranges.
        Unreachable: The trajectory needs a joint that only one SMA pulls (ab/ad, the thumb's
            CMC rotation) on its return spring's side of the rest (``distance``: the tendon
            length missing [m]).
    """
    tr = Plan.from_samples(trajectory).check(hand)
    if not (tracking_tolerance > 0.0):
        raise InvalidInput(f"tracking_tolerance must be > 0 [m], got {tracking_tolerance}")
    if timing not in TIMINGS:
        raise InvalidInput(f"timing must be one of {TIMINGS}, got {timing!r}")
    act = actuation or hand.actuation
    options = (hand, tr, act, float(tracking_tolerance), extensor_assist, check_collisions, timing,
               object_check)
    schedule, took_up, deferred = _compile(*options)
    if took_up and validate_schedule(hand, schedule, actuation=act):  # the take-up made it unsafe
        schedule, _, deferred = _compile(*options, feed_forward=False)
    if deferred and validate_schedule(hand, schedule, actuation=act):  # the cut made it unsafe
        schedule, took_up, _ = _compile(*options[:-1], None)
        if took_up and validate_schedule(hand, schedule, actuation=act):
            schedule, _, _ = _compile(*options[:-1], None, feed_forward=False)
    return schedule
