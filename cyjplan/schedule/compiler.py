r"""``compile_schedule``: a joint trajectory becomes timed motor and SMA-relay events.

1. **Path points.** The trajectory's samples, each segment split so that no joint moves more
   than :data:`MAX_JOINT_STEP` between two points (the path is linear in ``q`` between
   samples).
2. **Actuator targets** at every point (:class:`~cyjplan.schedule.actuation.Actuation`): the
   motors' nut positions :math:`x = l^0 - l(q) + t/k` and the SMAs' contractions, with the
   tendon stretch :math:`t/k` that holding the springs needs added (tensions from
   :meth:`~cyjplan.schedule.actuation.Actuation.holding_tensions`). A *spring*-role SMA holds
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
   a phase in which several digits close together (``close:thumb+index``): they arrive at
   the object at the same time, as a pinch must (a light object is pushed over by whichever
   side arrives first).
4. **Events.** Motors follow their profiles by switching
   (:func:`~cyjplan.schedule.motor_control.track`, within ``tracking_tolerance``); the SMA
   plans become ``on``/``off`` events. The schedule ends with every channel switched off at
   ``Schedule.duration`` (as the firmware does after the last event).

The makespan is reported against a lower bound that no schedule of this trajectory can beat:
the phases' fixed durations plus the largest, over channels, of a motor's total travel over
its speed and an SMA's unavoidable heating (cold to :math:`A_s` at full power, for every SMA
that must contract). ``phase_lower_bound`` adds that per phase (phases run in order).

Units: [s] (events on the 1 ms grid), [m], [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import heating_time, initial_state, max_tension
from ..exceptions import InvalidInput, Unreachable
from ..hand import Hand
from ..motion.interpolation import interpolate
from ..motion.phase import Phase, PhaseLabel
from ..motion.plan import Plan
from .actuation import Actuation
from .format import HAND, PWM_PERIOD, Event, Schedule, ScheduleChannel
from .motor_control import track
from .pins import PIN_MAP
from .records import InitialState, Makespan, PhaseWindow, Timing
from .sma_control import (
    DutyPlan,
    heat_target,
    heating_threshold,
    hold_temperature,
    holding_stroke,
    plan_sma,
    state_at,
)

MAX_JOINT_STEP = np.radians(1.0)
"""Largest joint change between two path points [rad]."""

TRACKING_TOLERANCE = 0.05e-3
"""Default largest lead of a motor over its profile [m]."""

EXTENSOR_MARGIN = 0.05e-3
"""An assisting extensor stops this short of taut [m]."""

EXTENSOR_LEAD = 2.0
"""An extensor's ceiling stays this many tracking tolerances short of taut: the flexors lead
their plan by up to one tolerance, and an extensor's tendon moves up to about twice as much
as its flexor's for the same joint motion."""

UNREACHABLE_ANGLE = np.radians(2.0)
"""A spring-held joint needed further than this beyond its rest raises ``Unreachable`` [rad]."""

ASSIST_MIN_RISE = 0.5e-3
"""An extensor assists an extension only if it takes up at least this much tendon [m]."""

TIMINGS = ("async", "sync")

CLOCK_CLEARANCE = 0.5e-3
"""Separate clocks are kept only if the planned path stays this clear of self-collision (or as
clear as the trajectory itself), in [m]: the executed path deviates a little from it."""


@dataclass
class _Block:
    """One phase of the trajectory: a run of path-point intervals."""

    phase: PhaseLabel
    first: int  # first interval index
    last: int  # one past the last interval index
    static: bool
    wrist_moves: bool
    fixed: NDArray[np.int64]  # fixed duration of each interval [ms] (static blocks)
    mode: str = "async"
    groups: list[list[str]] = field(default_factory=list)  # clocks sharing durations (async)
    start: int = 0  # [ms]
    end: int = 0  # [ms]
    idle_request: dict[str, int] = field(default_factory=dict)


@dataclass
class _Timeline:
    """One digit's clock: knot times [ms] and the path point at each knot."""

    times: NDArray[np.int64]
    points: NDArray[np.int64]
    # what each knot interval is: (interval index, -1) or (-1, block index) for an idle wait
    owner: list[tuple[int, int]]


def _assist(exact: NDArray[np.float64]) -> NDArray[np.float64]:
    """An extensor's wanted contraction: taut less the margin along its long extensions."""
    out = np.zeros_like(exact)
    rising = np.diff(exact) > 1e-7
    j = 0
    while j < len(rising):
        if not rising[j]:
            j += 1
            continue
        k = j
        while k < len(rising) and rising[k]:
            k += 1
        if exact[k] - exact[j] >= ASSIST_MIN_RISE:
            out[j + 1 : k + 1] = np.maximum(exact[j + 1 : k + 1] - EXTENSOR_MARGIN, 0.0)
        j = k
    return out


def _path_points(tr: Plan) -> tuple[NDArray[np.float64], NDArray[np.int64],
                                          NDArray[np.int64], NDArray[np.float64]]:
    """Points, the sample each point interval comes from, sample -> point, nominal dt."""
    qs = [tr.q[0]]
    interval_sample: list[int] = []
    sample_point = [0]
    nominal: list[float] = []
    for i in range(tr.n - 1):
        a, b = tr.q[i], tr.q[i + 1]
        count = max(1, int(math.ceil(np.abs(b - a).max() / MAX_JOINT_STEP - 1e-9)))
        span = float(tr.times[i + 1] - tr.times[i])
        for j in range(1, count + 1):
            qs.append(a + (b - a) * (j / count))
            interval_sample.append(i)
            nominal.append(span / count)
        sample_point.append(len(qs) - 1)
    return (np.array(qs), np.array(interval_sample, dtype=np.int64),
            np.array(sample_point, dtype=np.int64), np.array(nominal))


class _Compiler:
    def __init__(self, hand: Hand, tr: Plan, act: Actuation, tolerance: float,
                 extensor_assist: bool, check_collisions: bool, timing: str):
        self.hand, self.tr, self.act = hand, tr, act
        self.tolerance = tolerance
        self.extensor_assist = extensor_assist
        self.check_collisions = check_collisions
        self.timing = timing
        self.v = act.motor.speed
        # ---- path points and actuator targets ----
        points, interval_sample, sample_point, nominal = _path_points(tr)
        # a zero-length "ready" interval first: SMAs may need time before the motion starts
        self.q = np.vstack([points[:1], points])
        self.interval_sample = np.concatenate([[-1], interval_sample])
        self.sample_point = sample_point + 1
        self.nominal = np.concatenate([[0.0], nominal])
        self.n_points = len(self.q)
        self.digits = act.digits
        self._clocks()
        self._targets()
        self._blocks()
        self._holdable(self.tensions)
        self.requests = {c: np.zeros(self.n_points - 1, dtype=np.int64) for c in self.clocks}
        self._distances: dict[int, float] = {}
        self._sample_points = {int(p) for p in self.sample_point}
        self._checked: set[tuple[int, tuple[tuple[str, ...], ...]]] = set()

    def _clocks(self) -> None:
        """One clock per digit part: its motor-driven coordinates, its SMA-only ones."""
        act = self.act
        self.clocks: dict[str, tuple[int, ...]] = {}
        self.clock_digit: dict[str, str] = {}
        self.channel_clock: dict[int, str] = {}
        for d in self.digits:
            motors = [c for c in act.digit_channels[d] if act.kinds[c] == "motor"]
            driven = {j for c in motors for j in act.channels[c].coordinates}
            parts = {
                f"{d}.motor": tuple(j for j in act.digit_coordinates[d] if j in driven),
                f"{d}.sma": tuple(j for j in act.digit_coordinates[d] if j not in driven),
            }
            for name, coordinates in parts.items():
                if coordinates:
                    self.clocks[name] = coordinates
                    self.clock_digit[name] = d
            for c in act.digit_channels[d]:
                on_motor_part = set(act.channels[c].coordinates) <= driven
                self.channel_clock[c] = f"{d}.motor" if on_motor_part else f"{d}.sma"

    # ---- targets -------------------------------------------------------------------------------
    def _targets(self) -> None:
        act = self.act
        n, m = self.n_points, len(act.names)
        slack = np.array([act.slack(q) for q in self.q])  # (n, 32)
        role = [c.role for c in act.channels]
        self.slack = slack
        # engagement of the SMAs along the path
        engaged = np.zeros((n, m), dtype=bool)
        for e in act.sma_index:
            if role[e] == "spring":
                engaged[:, e] = True
            elif role[e] == "pair":
                on = False
                for j in range(1, n):
                    if slack[j, e] > slack[j - 1, e] + 1e-7:
                        on = True
                    elif slack[j, e] < slack[j - 1, e] - 1e-7:
                        on = False
                    engaged[j, e] = on
        # holding tensions at every point, over the tendons that are taut there
        tensions = np.zeros((n, m))
        taut_base = list(act.motor_index) + [e for e in act.sma_index if role[e] == "spring"]
        for j in range(n):
            taut = taut_base + [e for e in act.sma_index if role[e] == "pair" and engaged[j, e]]
            tensions[j] = act.holding_tensions(self.q[j], taut)
        stretch = tensions / act.tendon_stiffness
        self.X = slack[:, act.motor_index] + stretch[:, act.motor_index]
        desired = np.zeros((n, len(act.sma_index)))
        ceiling = np.zeros((n, len(act.sma_index)))
        hold = np.zeros((n, len(act.sma_index)), dtype=bool)
        for k, e in enumerate(act.sma_index):
            exact = slack[:, e]
            if role[e] in ("spring", "pair"):
                wanted = np.where(engaged[:, e], np.maximum(exact + stretch[:, e], 0.0), 0.0)
                desired[:, k] = wanted
                # a released pair SMA stays a margin short of taut: its partner pulls
                ceiling[:, k] = np.where(engaged[:, e], wanted,
                                         np.maximum(exact - EXTENSOR_MARGIN, 0.0))
                hold[:, k] = engaged[:, e]
            else:
                # the motors lead their plan by up to the tracking tolerance: an extensor
                # must stay that much (times its moment-arm ratio) short of taut
                lead = EXTENSOR_LEAD * self.tolerance
                ceiling[:, k] = np.maximum(exact - lead, 0.0) if math.isfinite(lead) else 0.0
                if self.extensor_assist and math.isfinite(lead):
                    desired[:, k] = _assist(exact - lead)
        desired[desired < 1e-6] = 0.0
        self._reachable(slack + stretch)
        self.tensions = tensions
        self.desired, self.ceiling, self.hold = desired, ceiling, hold

    def _reachable(self, needed: NDArray[np.float64]) -> None:
        """Raise if the path needs a spring-held joint beyond its rest, on the spring's side."""
        act, hand = self.act, self.hand
        for e in act.sma_index:
            record = act.channels[e]
            if record.role != "spring":
                continue
            worst = int(np.argmax(-needed[:, e]))
            shortfall = float(-needed[worst, e])
            arm = float(np.abs(hand.moment_arms(self.q[worst])[e]).max())
            if shortfall / max(arm, 1e-9) > UNREACHABLE_ANGLE:
                j = record.coordinates[0]
                raise Unreachable(
                    f"the trajectory needs {hand.q_names[j]} = "
                    f"{np.degrees(self.q[worst, j]):.1f} deg, on its return spring's side of "
                    f"the rest ({np.degrees(act.q_open[j]):.1f} deg) where the cold "
                    f"{record.name} module holds it: one SMA pulls this joint, one way only "
                    "(docs/schedule-format.md); keep it between the rest and the SMA's side "
                    "(cyjplan.tendons.reach.reachable_bounds)",
                    shortfall,
                )

    def _holdable(self, tensions: NDArray[np.float64]) -> None:
        r"""Raise if a phase ends where a spring-held joint's SMA is too weak to hold it.

        The wire holds :math:`F_{max}(1 - \xi)`: a small contraction (little austenite)
        cannot hold the return spring's pull, and the spring takes the joint back.
        """
        act, hand = self.act, self.hand
        cold = initial_state(act.sma)
        ends = sorted({b.last for b in self.blocks if not b.static} | {self.n_points - 1})
        for k, e in enumerate(act.sma_index):
            record = act.channels[e]
            if record.role != "spring":
                continue
            for j in ends:
                wanted, pull = float(self.desired[j, k]), float(tensions[j, e])
                if wanted <= 0.0 or pull <= 0.0:
                    continue
                peak = heat_target(act.sma, cold, wanted, held=True)
                holds = max_tension(act.sma, state_at(act.sma, cold, peak))
                if holds >= pull:
                    continue
                c = record.coordinates[0]
                if abs(self.q[j, c] - act.q_open[c]) <= UNREACHABLE_ANGLE:
                    continue  # the spring takes it back to the rest: not far
                arm = max(float(np.abs(hand.moment_arms(self.q[j])[e]).max()), 1e-9)
                least = holding_stroke(act.sma, pull)
                raise Unreachable(
                    f"{hand.q_names[c]} = {np.degrees(self.q[j, c]):.1f} deg at the end of phase "
                    f"{self._phase_of(j)} needs {record.name} to contract only "
                    f"{wanted * 1e3:.2f} mm, where its wire holds {holds:.2f} N, less than the "
                    f"{pull:.2f} N of the return spring, which takes the joint back to its rest: "
                    f"hold it at the rest or at least about {np.degrees(least / arm):.0f} deg "
                    "from it",
                    least - wanted,
                )

    def _phase_of(self, point: int) -> PhaseLabel:
        for block in self.blocks:
            if block.first < point <= block.last:
                return block.phase
        return self.blocks[0].phase

    def _blocks(self) -> None:
        tr = self.tr
        blocks: list[_Block] = [
            _Block(PhaseLabel(Phase.READY), 0, 1, True, False, np.zeros(1, dtype=np.int64),
                   "sync")
        ]
        motor_moves = np.abs(np.diff(self.X, axis=0)).max(axis=1) > 1e-9
        joint_moves = np.abs(np.diff(self.q, axis=0)).max(axis=1) > 1e-12
        for span in tr.phase_spans():
            if span.first == 0:
                continue  # the starting state: no motion
            first = int(self.sample_point[span.first - 1])
            last = int(self.sample_point[span.last])
            static = not bool(np.any(joint_moves[first:last] | motor_moves[first:last]))
            wrist = False
            if tr.wrist is not None:
                a, b = span.first - 1, span.last
                wrist = not np.allclose(tr.wrist[a : b + 1], tr.wrist[a], atol=1e-9)
            fixed = (np.ceil(self.nominal[first:last] * 1e3 - 1e-6).astype(np.int64)
                     if static else np.zeros(last - first, dtype=np.int64))
            # digits that close in one phase meet the object together (a pinch pushes a light
            # object over if one side arrives first)
            together = span.phase.phase is Phase.CLOSE and span.phase.together
            mode = "sync" if static or wrist or together else "async"
            blocks.append(_Block(span.phase, first, last, static, wrist, fixed, mode))
        self.blocks = blocks

    # ---- timing ----------------------------------------------------------------------------------
    def _base_durations(self) -> dict[str, NDArray[np.float64]]:
        """Motor-limited duration of each point interval per clock [ms] (not rounded)."""
        act = self.act
        dX = np.abs(np.diff(self.X, axis=0))  # (n-1, 15)
        out = {}
        for clock in self.clocks:
            motors = [k for k, c in enumerate(act.motor_index)
                      if self.channel_clock[int(c)] == clock]
            if motors:
                out[clock] = dX[:, motors].max(axis=1) / self.v * 1e3
            else:
                out[clock] = np.zeros(self.n_points - 1)
        return out

    def _groups(self, block: _Block) -> list[list[str]]:
        """Clocks that share durations in a phase."""
        if block.mode == "sync" or not block.groups:
            return [list(self.clocks)]
        return block.groups

    def _merge(self, block: _Block, pair: tuple[str, str]) -> None:
        """Put the clocks of the digits a colliding link pair belongs to on one clock."""
        digits = {link.split("_")[0] for link in pair} & set(self.digits)
        involved = {c for c in self.clocks if self.clock_digit[c] in digits}
        joined = [g for g in block.groups if involved & set(g)]
        merged = sorted({c for g in joined for c in g} | involved)
        if len(joined) <= 1 and (not joined or set(joined[0]) >= involved):
            block.mode, block.groups = "sync", []  # merging cannot help: one clock for all
            return
        block.groups = [g for g in block.groups if not involved & set(g)] + [merged]
        if len(block.groups) == 1:
            block.mode, block.groups = "sync", []

    def _timing(self) -> dict[str, _Timeline]:
        base = self.base
        per: dict[str, tuple[list[int], list[int], list[tuple[int, int]]]] = {
            c: ([0], [0], []) for c in self.clocks
        }
        now = 0.0  # [ms], not rounded: the knots are rounded to the millisecond one by one
        for b, block in enumerate(self.blocks):
            block.start = round(now)
            intervals = range(block.first, block.last)
            groups = self._groups(block)
            own: dict[str, list[float]] = {}
            for group in groups:
                durations = [
                    max([float(block.fixed[j - block.first])]
                        + [max(float(base[c][j]), float(self.requests[c][j])) for c in group])
                    for j in intervals
                ]
                for c in group:
                    own[c] = durations
            length = max(sum(own[c]) + block.idle_request.get(c, 0) for c in self.clocks)
            for c in self.clocks:
                times, points, owner = per[c]
                durations = own[c]
                total = sum(durations)
                t = now
                for j, dur in zip(intervals, durations, strict=True):
                    t += dur
                    times.append(round(t))
                    points.append(j + 1)
                    owner.append((j, -1))
                if round(now + total) < round(now + length):
                    times.append(round(now + length))
                    points.append(block.last)
                    owner.append((-1, b))
            now += length
            block.end = round(now)
        return {c: _Timeline(np.array(per[c][0], dtype=np.int64),
                             np.array(per[c][1], dtype=np.int64), per[c][2])
                for c in self.clocks}

    def _plan_smas(self, timelines: dict[str, _Timeline]) -> bool:
        """Run every SMA plan; record longer intervals it needs. True if it needs any."""
        act = self.act
        wants = False
        self.sma_plans: dict[int, DutyPlan | None] = {}
        for k, e in enumerate(act.sma_index):
            record = act.channels[e]
            clock = self.channel_clock[int(e)]
            line = timelines[clock]
            points = line.points
            desired = self.desired[points, k]
            if not np.any(desired > 0.0):
                self.sma_plans[e] = None
                continue
            plan, requests = plan_sma(act.sma, record.role, line.times, desired,
                                      self.ceiling[points, k], self.hold[points, k])
            self.sma_plans[e] = plan
            for interval, need in requests.items():
                j, b = line.owner[interval]
                have = int(line.times[interval + 1] - line.times[interval])
                if need <= have:
                    continue
                wants = True
                if j >= 0:
                    self.requests[clock][j] = max(int(self.requests[clock][j]), need)
                else:
                    block = self.blocks[b]
                    block.idle_request[clock] = max(block.idle_request.get(clock, 0), need)
        return wants

    def _time(self) -> dict[str, _Timeline]:
        self.base = self._base_durations()
        for _ in range(200):
            timelines = self._timing()
            if not self._plan_smas(timelines):
                return timelines
        return timelines

    # ---- collision check of the planned path -------------------------------------------------
    def _planned_paths(self, timelines: dict[str, _Timeline]
                       ) -> dict[tuple[int, ...], tuple[NDArray[np.int64], NDArray[np.float64]]]:
        """Per clock: its coordinates, and its knot times [ms] with their values [rad]."""
        return {coordinates: (timelines[c].times, self.q[timelines[c].points][:, list(coordinates)])
                for c, coordinates in self.clocks.items()}

    def _planned_at(self, paths: dict[tuple[int, ...], tuple[NDArray[np.int64],
                                                                NDArray[np.float64]]],
                    t: float) -> NDArray[np.float64]:
        q = self.q[0].copy()
        for coordinates, (times, values) in paths.items():
            q[list(coordinates)] = interpolate(times, values, t)
        return q

    def _own_distance(self, point: int) -> float:
        """Smallest self distance of the trajectory's own path at a point [m] (cached)."""
        if point not in self._distances:
            self._distances[point] = self.hand.min_self_distance(self.q[point])[0]
        return self._distances[point]

    def _colliding_blocks(self, timelines: dict[str, _Timeline]) -> dict[int, tuple[str, str]]:
        """Phases whose planned path (each clock on its own time) self-collides, and where."""
        bad: dict[int, tuple[str, str]] = {}
        for b, block in enumerate(self.blocks):
            if block.mode == "sync" or block.end <= block.start:
                continue
            key = (b, tuple(tuple(g) for g in block.groups))
            if key in self._checked:
                continue
            moving = [c for c in self.clocks
                      if np.abs(np.diff(self.q[block.first:block.last + 1][:, list(
                          self.clocks[c])], axis=0)).max(initial=0.0) > 0.0]
            if len(moving) < 2:
                continue
            own = min(self._own_distance(j) for j in range(block.first, block.last + 1)
                      if j in self._sample_points or j == block.last)
            stamps = sorted({int(t) for c in moving for t in timelines[c].times
                             if block.start <= t <= block.end})
            last = None
            paths = self._planned_paths(timelines)
            for i, t in enumerate(stamps):
                q = self._planned_at(paths, t)
                if last is not None and i < len(stamps) - 1 and np.abs(q - last).max() < (
                    MAX_JOINT_STEP
                ):
                    continue
                last = q
                distance, pair = self.hand.min_self_distance(q)
                if distance < min(own, CLOCK_CLEARANCE) - 1e-4:
                    bad[b] = pair
                    break
            else:
                self._checked.add(key)
        return bad

    # ---- compile -------------------------------------------------------------------------------
    def run(self) -> Schedule:
        for block in self.blocks:
            if block.mode == "async":
                if self.timing == "sync":
                    block.mode = "sync"
                else:
                    block.groups = [[c] for c in self.clocks]
        timelines = self._time()
        if self.check_collisions:
            for _ in range(len(self.blocks) * len(self.clocks)):
                bad = self._colliding_blocks(timelines)
                if not bad:
                    break
                for b, pair in bad.items():
                    self._merge(self.blocks[b], pair)
                # the SMAs' needs depend on the timing: work them out afresh
                for clock in self.requests:
                    self.requests[clock][:] = 0
                for block in self.blocks:
                    block.idle_request.clear()
                timelines = self._time()
        return self._schedule(timelines)

    def _schedule(self, timelines: dict[str, _Timeline]) -> Schedule:
        act = self.act
        events: list[tuple[int, int, str, float | None]] = []  # (ms, channel, action, duty)
        end = self.blocks[-1].end
        for k, c in enumerate(act.motor_index):
            line = timelines[self.channel_clock[int(c)]]
            changes, _ = track(line.times, self.X[line.points, k], float(self.X[0, k]),
                               self.v, self.tolerance)
            for t, command in changes:
                events.append((t, int(c), {1: "fwd", -1: "rev", 0: "stop"}[command], None))
                end = max(end, t)
        for e in act.sma_index:
            plan = self.sma_plans.get(int(e))
            if plan is None:
                continue
            previous = 0.0
            for t, duty in plan.segments:
                if duty == previous:
                    continue
                events.append((t, int(e), "on" if duty > 0 else "off",
                               duty if duty > 0 else None))
                previous = duty
            end = max(end, plan.time)
        for c in range(len(act.names)):
            events.append((end, c, "stop" if act.kinds[c] == "motor" else "off", None))
        events.sort(key=lambda item: (item[0], item[1]))
        channels = tuple(ScheduleChannel(name, kind, PIN_MAP[name])
                         for name, kind in zip(act.names, act.kinds, strict=True))
        records = tuple(Event(t / 1000.0, act.names[c], action, duty)
                        for t, c, action, duty in events)
        act = self.act
        initial = InitialState({act.names[c]: float(self.X[0, k])
                                for k, c in enumerate(act.motor_index)},
                               act.sma.ambient_temperature)
        return Schedule(channels, records, self._meta(), HAND, duration=end * 1e-3,
                        sma_pwm_period=PWM_PERIOD, initial=initial,
                        makespan=self._makespan(end * 1e-3), timing=self._phase_timing(),
                        plan=self._plan(timelines))

    # ---- meta ----------------------------------------------------------------------------------
    def _bounds(self) -> tuple[float, float]:
        act = self.act
        heat = heating_time(act.sma, heating_threshold(act.sma, initial_state(act.sma)), 1.0)
        fixed = sum(int(b.fixed.sum()) for b in self.blocks if b.static) * 1e-3
        travel = np.abs(np.diff(self.X, axis=0))
        needs_heat = np.any(self.desired > 0.0, axis=0)
        overall = max([0.0] + list(travel.sum(axis=0) / self.v))
        if np.any(needs_heat):
            overall = max(overall, heat)
        first_need = [int(np.argmax(self.desired[:, k] > 0.0))
                      for k in range(self.desired.shape[1]) if needs_heat[k]]
        per_phase = 0.0
        for block in self.blocks:
            if block.static:
                part = int(block.fixed.sum()) * 1e-3
            else:
                part = max([0.0] + list(travel[block.first:block.last].sum(axis=0) / self.v))
            if any(block.first < p <= block.last or (block.first == 0 and p == 0)
                   for p in first_need):
                part = max(part, heat)
            per_phase += part
        return fixed + overall, per_phase

    def _plan(self, timelines: dict[str, _Timeline]) -> Plan:
        """The plan at every path point (after the zero-length "ready" copy of the first)."""
        tr = self.tr
        points = range(1, self.n_points)
        point_times: dict[str, list[float]] = {}
        for clock in self.clocks:  # first knot reaching each point
            line = timelines[clock]
            first: dict[int, int] = {}
            for t, p in zip(line.times, line.points, strict=True):
                first.setdefault(int(p), int(t))
            point_times[clock] = [first.get(p, 0) * 1e-3 for p in points]
        wrist_times = [max(point_times[c][i] for c in self.clocks) for i in range(len(points))]
        labels = [tr.phases[0]] + [tr.phases[int(i) + 1] for i in self.interval_sample[1:]]
        nominal = tr.times[0] + np.concatenate([[0.0], np.cumsum(self.nominal[1:])])
        wrist = None
        if tr.wrist is not None:
            wrist = np.array([np.asarray(tr.wrist_at(float(t))) for t in nominal])
        names = self.hand.q_names
        return Plan(np.array(wrist_times), self.q[1:], tuple(labels), wrist, names,
                    tr.description,
                    {c: tuple(names[j] for j in coordinates) for c, coordinates in self.clocks.items()},
                    {c: np.array(point_times[c]) for c in self.clocks})

    def _phase_timing(self) -> Timing:
        windows = tuple(
            PhaseWindow(b.phase, b.start * 1e-3, b.end * 1e-3, "static" if b.static else b.mode,
                        tuple(tuple(g) for g in b.groups)
                        if b.mode == "async" and not b.static else ())
            for b in self.blocks if b.end > b.start or b.phase.phase is not Phase.READY)
        return Timing(windows, self.tolerance if math.isfinite(self.tolerance) else None,
                      self.extensor_assist)

    def _makespan(self, duration: float) -> Makespan:
        bound, phase_bound = self._bounds()
        return Makespan(duration, float(bound), float(duration / bound) if bound > 0 else 1.0,
                        float(phase_bound),
                        float(duration / phase_bound) if phase_bound > 0 else 1.0)

    def _meta(self) -> dict[str, Any]:
        """What the compiler assumed, for the reader: nothing reads it back."""
        act = self.act
        return {
            "description": self.tr.description,
            "tendon": {
                "zero_length": {c.name: c.zero_length for c in act.channels},
                "stiffness": act.tendon_stiffness,
            },
            "limits": {
                "motor_speed": self.v,
                "motor_stroke": act.motor.stroke,
                "motor_overload_tension": act.motor.overload_tension,
                "sma_stroke": act.sma.stroke,
                "sma_max_temperature": act.sma.max_safe_temperature,
                "sma_hold_temperature": hold_temperature(act.sma),
            },
            "compiler": "cyjplan.compile_schedule",
        }


def compile_schedule(
    hand: Hand,
    trajectory: Any,
    tracking_tolerance: float = TRACKING_TOLERANCE,
    extensor_assist: bool = True,
    check_collisions: bool = True,
    timing: str = "async",
    actuation: Actuation | None = None,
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

    Returns:
        The schedule; ``schedule.makespan`` has its duration, lower bounds and ratios.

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
    act = actuation or Actuation(hand)
    return _Compiler(hand, tr, act, float(tracking_tolerance), extensor_assist,
                     check_collisions, timing).run()
