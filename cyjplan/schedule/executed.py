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
(``hand.tendon_lengths``, evaluated by :class:`~cyjplan.schedule.actuation.TendonTable`) with
the moment arms (``hand.moment_arms``) as the Jacobian: each step exactly minimizes the energy
with the lengths linearized (an active-set walk over the slack / elastic / yielded pieces of
the tendons) within the joint ranges, then a line search per digit (the digits do not
interact); warm-started from the previous sample. Each tendon's tension is
:math:`k \sigma` (the wire's capped): the statics estimate the validator uses.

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
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import max_tension
from ..exceptions import InvalidInput
from ..hand import Hand
from ..motion.phase import Phase
from .actuation import Actuation
from .commands import Commands, motor_positions, sma_states
from .format import Schedule
from .sma_control import effective_stroke

SAMPLE_STEP = 0.05
"""Time between reconstructed samples [s]."""

COLLISION_STEP = np.radians(1.0)
"""Largest joint motion between two self-collision checks [rad]."""

FRICTION = 1e-5
"""Stiffness that keeps an unloaded joint where it was, in [N.m/rad] (see module docstring)."""

STEP_TOLERANCE = 1e-6
"""The equilibrium is converged when a Gauss-Newton step is below this [rad]."""


# ---- equilibrium --------------------------------------------------------------------------


class Equilibrium:
    """The quasi-static pose of the hand for given actuator states (module docstring).

    Args:
        actuation: The hand's actuation model.
        friction: :data:`FRICTION` [N.m/rad].
    """

    def __init__(self, actuation: Actuation, friction: float = FRICTION):
        from ..tendons.channels import springs

        self.act = actuation
        self.hand = actuation.hand
        self.k = actuation.tendon_stiffness
        self.friction = friction
        tendons = self.hand.tendons
        self.spring_rest = tendons.spring_lengths(self.hand.joint_angles(self.hand.neutral()))
        records = springs()
        self.spring_k = np.array([s.stiffness for s in records])
        self.spring_t0 = np.array([s.preload for s in records])
        # the energy is a sum over the digits (every term acts on one digit): a line search
        # per digit keeps a poor step on one digit from holding back the others
        digits = list(actuation.digits)
        channel_digit = [digits.index(c.digit) for c in actuation.channels]
        self.term_digit = np.array(channel_digit + channel_digit)
        self.spring_digit = np.array([digits.index(s.name.split("_")[0]) for s in records])
        self.coordinate_digit = np.array([digits.index(n.split("_")[0])
                                          for n in self.hand.q_names])
        self.n_digits = len(digits)

    # Every actuated tendon contributes two one-sided elastic terms, a *stop* (the motor's
    # nut, or the SMA module's end stop) and a *wire* (an SMA wire, whose pull is capped at
    # the force its austenite holds). With s = l(q) - allowed length, a term's energy is
    # k/2 s^2 for 0 < s < cap, F (s - cap/2) beyond the cap (the wire yields), 0 when slack.

    def _pieces(self, q, allowed, need_jacobian: bool):
        table = self.act.table
        n = table.channels
        if need_jacobian:
            lengths, jacobian = table.lengths_and_jacobian(q)
        else:
            lengths, jacobian = table.lengths(q), None
        stretch = np.concatenate([lengths[:n] - allowed[0], lengths[:n] - allowed[1]])
        springs = lengths[n:] - self.spring_rest + self.spring_t0 / self.spring_k
        return stretch, springs, jacobian

    def _energy(self, q, previous, stretch, springs, cap, force) -> NDArray[np.float64]:
        """The potential energy of each digit [J]."""
        s = np.maximum(stretch, 0.0)
        elastic = np.minimum(s, cap)
        d = q - previous
        terms = 0.5 * self.k * elastic**2 + force * (s - elastic)
        out = np.bincount(self.term_digit, terms, self.n_digits).astype(float)
        out += np.bincount(self.spring_digit, 0.5 * self.spring_k * springs**2, self.n_digits)
        out += np.bincount(self.coordinate_digit, 0.5 * self.friction * d**2, self.n_digits)
        return out

    def _step(self, q, previous, stretch, springs, jacobian, cap, force, lower, upper):
        """The minimizer, within the joint ranges, of the energy with linearized lengths.

        The tendon and spring lengths are linearized at ``q``. The model is convex and
        piecewise quadratic in the step (each term slack, elastic or yielded); an active-set
        walk finds it: Newton's step for the present pieces, taken only up to the first point
        where a term changes piece, until no term changes.
        """
        n = self.act.table.channels
        R = np.vstack([jacobian[:n], jacobian[:n]])
        S = jacobian[n:]
        nq = len(q)
        base_H = (S.T * self.spring_k) @ S + self.friction * np.eye(nq)
        base_g = S.T @ (self.spring_k * springs) + self.friction * (q - previous)
        step = np.zeros(nq)
        for _ in range(60):
            s = stretch + R @ step
            taut = (s > 0.0) & (s < cap)
            yielded = s >= cap
            H = base_H + (R[taut].T * self.k) @ R[taut]
            g = base_g + R[taut].T @ (self.k * stretch[taut]) + R[yielded].T @ force[yielded]
            gradient = g + H @ step  # the model's gradient at the present step
            at = q + step
            free = ~(((at <= lower + 1e-12) & (gradient > 0))
                     | ((at >= upper - 1e-12) & (gradient < 0)))
            direction = np.zeros(nq)
            if np.any(free):
                Hf = H[np.ix_(free, free)]
                try:
                    direction[free] = -np.linalg.solve(Hf, gradient[free])
                except np.linalg.LinAlgError:
                    direction[free] = -np.linalg.lstsq(Hf, gradient[free], rcond=None)[0]
            if np.abs(direction).max() < 1e-13:
                break
            rate = R @ direction
            limits = [1.0]
            with np.errstate(divide="ignore", invalid="ignore"):
                for edge in (0.0, cap):
                    t = (edge - s) / rate
                    crossing = np.isfinite(t) & (t > 1e-12) & (t < 1.0) & (
                        np.sign(edge - s) == np.sign(rate))
                    if np.any(crossing):
                        limits.append(float(t[crossing].min()))
            t = min(limits)
            new = np.clip(q + step + t * direction, lower, upper) - q
            if np.abs(new - step).max() < 1e-13:
                break
            step = new
        return step

    def solve(
        self,
        guess: NDArray[np.float64],
        previous: NDArray[np.float64],
        motor_x: NDArray[np.float64],
        sma_y: NDArray[np.float64],
        sma_force: NDArray[np.float64],
        iterations: int = 60,
        bounds: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Equilibrium configuration [rad] and the 32 tendon tensions [N].

        Gauss-Newton on the tendon lengths: each step exactly minimizes the energy with the
        lengths linearized (so tendons going taut or slack within the step are accounted
        for), then a backtracking line search on the true energy.

        Args:
            guess: Starting configuration [rad].
            previous: The previous sample's configuration (friction anchor) [rad].
            motor_x: Nut positions [m], motor channel order (15).
            sma_y: Effective SMA contractions [m], SMA channel order (17).
            sma_force: Tension each SMA wire holds [N] (17).
            iterations: Gauss-Newton iterations at most.
            bounds: Lower and upper bounds of the coordinates [rad] (default: the joint
                ranges), e.g. with a grasped object's stops (:func:`object_stops`).
        """
        lower, upper = bounds if bounds is not None else (self.hand.lower, self.hand.upper)
        act = self.act
        zero = act.zero_length
        n = len(zero)
        stop = np.full(n, np.inf)
        wire = np.full(n, np.inf)
        force = np.zeros(n)
        stop[act.motor_index] = zero[act.motor_index] - motor_x
        stop[act.sma_index] = zero[act.sma_index]
        wire[act.sma_index] = np.where(sma_y > 0.0, zero[act.sma_index] - sma_y, np.inf)
        force[act.sma_index] = np.where(sma_y > 0.0, sma_force, 0.0)
        forces = np.concatenate([np.zeros(n), force])
        cap = np.concatenate([np.full(n, np.inf), force / self.k])
        q = np.clip(np.array(guess, dtype=float), lower, upper)
        stretch, springs, jacobian = self._pieces(q, (stop, wire), True)
        energy = self._energy(q, previous, stretch, springs, cap, forces)
        active = np.ones(self.n_digits, dtype=bool)  # digits still converging
        for _ in range(iterations):
            step = self._step(q, previous, stretch, springs, jacobian, cap, forces, lower, upper)
            size = np.zeros(self.n_digits)
            np.maximum.at(size, self.coordinate_digit, np.abs(step))
            active &= size >= STEP_TOLERANCE
            if not np.any(active):
                break
            alpha = np.zeros(self.n_digits)
            pending = active.copy()
            trial_alpha = 1.0
            while np.any(pending) and trial_alpha >= 1e-4:
                trial = np.clip(q + trial_alpha * step, lower, upper)
                t_stretch, t_springs, _ = self._pieces(trial, (stop, wire), False)
                t_energy = self._energy(trial, previous, t_stretch, t_springs, cap, forces)
                accept = pending & (t_energy <= energy + 1e-15)
                alpha[accept] = trial_alpha
                pending &= ~accept
                trial_alpha *= 0.5
            # a digit with no descent has converged to within the kinks' resolution
            active &= alpha > 0.0
            if not np.any(active):
                break
            trial = np.clip(q + alpha[self.coordinate_digit] * step, lower, upper)
            moved = np.abs(trial - q).max()
            q = trial
            stretch, springs, jacobian = self._pieces(q, (stop, wire), True)
            energy = self._energy(q, previous, stretch, springs, cap, forces)
            if moved < STEP_TOLERANCE:
                break
        s = np.maximum(stretch, 0.0)
        tension = self.k * np.minimum(s, cap)
        return q, tension[:n] + tension[n:]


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


class _Histories(NamedTuple):
    """The actuators at the samples: motors (m, 15), SMAs (m, 17)."""

    motor_position: NDArray[np.float64]  # [m], within the stroke
    motor_travel: NDArray[np.float64]  # [m], without the stroke's ends
    motor_command: NDArray[np.float64]  # -1/0/+1
    sma_stroke: NDArray[np.float64]  # [m]
    sma_temperature: NDArray[np.float64]  # [degC]
    sma_force: NDArray[np.float64]  # what each wire holds [N]


def _histories(schedule: Schedule, act: Actuation, times: NDArray[np.float64]) -> _Histories:
    """Every actuator's state at ``times`` [s] under the schedule's commands."""
    commands = Commands.from_schedule(schedule, act.names)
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
    return _Histories(positions, travel, command, strokes, temperatures, forces)


def _poses(hand: Hand, act: Actuation, times: NDArray[np.float64], actuators: _Histories,
           guess: NDArray[np.float64], stops: ObjectStops | None
           ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The equilibrium configuration [rad] and tensions [N] at every sample."""
    solver = Equilibrium(act)
    positions, strokes, forces = (actuators.motor_position, actuators.sma_stroke,
                                  actuators.sma_force)
    q = np.empty((len(times), hand.nq))
    tensions = np.empty((len(times), len(act.names)))
    previous = np.array(guess, dtype=float)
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
    return q, tensions


def _self_distances(hand: Hand, q: NDArray[np.float64]
                    ) -> tuple[list[int], list[float], list[tuple[str, str]]]:
    """The samples checked for self-collision (module docstring), their distances [m], pairs."""
    checked: list[int] = []
    distances: list[float] = []
    pairs: list[tuple[str, str]] = []
    last = None
    for i in range(len(q)):
        if last is None or i == len(q) - 1 or np.abs(q[i] - q[last]).max() > COLLISION_STEP:
            distance, pair = hand.min_self_distance(q[i])
            checked.append(i)
            distances.append(distance)
            pairs.append(pair)
            last = i
    return checked, distances, pairs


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
    act = actuation or Actuation(hand)
    duration = schedule.duration
    count = max(int(math.ceil(duration / step - 1e-9)), 1)
    times = np.linspace(0.0, duration, count + 1) if duration > 0 else np.zeros(1)
    actuators = _histories(schedule, act, times)
    plan = schedule.plan
    guess = plan.at(0.0) if plan is not None and plan.nq == hand.nq else hand.neutral()
    stops = object_stops(hand, schedule) if with_object else None
    q, tensions = _poses(hand, act, times, actuators, guess, stops)
    checked, distances, pairs = _self_distances(hand, q) if collisions else ([], [], [])
    arrays = (times, q, actuators.motor_position, actuators.motor_command,
              actuators.motor_travel, actuators.sma_stroke, actuators.sma_temperature, tensions)
    for array in arrays:
        array.flags.writeable = False
    return ExecutedPath(*arrays, np.array(checked, dtype=np.int64), np.array(distances),
                        tuple(pairs))


def _initial_positions(schedule: Schedule, act: Actuation) -> NDArray[np.float64]:
    """Motor positions at time 0 from ``schedule.initial`` (default 0) [m]."""
    return np.array([schedule.initial.position(act.names[int(c)]) for c in act.motor_index])
