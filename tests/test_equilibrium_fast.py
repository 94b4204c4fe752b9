"""The equilibrium solver's fast active-set walk gives the first version's answers, bit for bit.

``Reference`` is :class:`~cyjplan.tendons.equilibrium.Equilibrium` with the walk as it was
first written (every Hessian rebuilt, every term tested for both edges, ``np.linalg.solve``):
the solver's answers are sensitive to rounding (a 1e-15 change of the guess moves a few of
them by up to 1e-6 rad, where the line search's energy test sits at its resolution), so the
two must agree exactly, not only to a tolerance. Cases: random actuator states and starts, and
the samples of a compiled gesture's executed path.
"""

from __future__ import annotations

import numpy as np
import pytest

import cyjplan
from cyjplan.tendons.equilibrium import Equilibrium


class Reference(Equilibrium):
    """The solver with its first active-set walk."""

    def _step(self, q, previous, stretch, springs, jacobian, cap, force, lower, upper,
              capped=None):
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
            gradient = g + H @ step
            at = q + step
            free = ~(((at <= lower + 1e-12) & (gradient > 0))
                     | ((at >= upper - 1e-12) & (gradient < 0)))
            direction = np.zeros(nq)
            if np.any(free):
                Hf = H[free][:, free]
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


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


def _same(fast: Equilibrium, reference: Equilibrium, *case) -> None:
    q, tensions = fast.solve(*case)
    q0, tensions0 = reference.solve(*case)
    np.testing.assert_array_equal(q, q0)
    np.testing.assert_array_equal(tensions, tensions0)


def test_random_states_same_answers(hand):
    act = hand.actuation
    fast, reference = act.equilibrium, Reference(act)
    rng = np.random.default_rng(7)
    lower, upper = hand.lower, hand.upper
    stroke = act.sma.stroke
    solved_taut = 0
    for _ in range(150):
        guess = rng.uniform(lower, upper)
        previous = np.clip(guess + rng.normal(0.0, 0.05, hand.nq), lower, upper)
        motor_x = rng.uniform(0.0, act.motor.stroke, len(act.motor_index))
        sma_y = np.where(rng.random(len(act.sma_index)) < 0.5, 0.0,
                         rng.uniform(0.0, stroke, len(act.sma_index)))
        sma_force = rng.uniform(0.0, act.sma.max_force, len(act.sma_index))
        bounds = None
        if rng.random() < 0.3:  # an object's stops: a narrower box inside the ranges
            mid = rng.uniform(lower, upper)
            bounds = (np.maximum(lower, mid - 0.2), np.minimum(upper, mid + 0.2))
        _same(fast, reference, guess, previous, motor_x, sma_y, sma_force, 60, bounds)
        solved_taut += bool(np.any(fast.solve(guess, previous, motor_x, sma_y, sma_force,
                                              60, bounds)[1] > 0.0))
    assert solved_taut > 100  # the cases load the tendons, not only the springs


def test_executed_path_same_answers(hand):
    from cyjplan.motion import gesture_trajectory
    from cyjplan.schedule import compile_schedule
    from cyjplan.schedule.commands import histories

    act = hand.actuation
    fast, reference = act.equilibrium, Reference(act)
    schedule = compile_schedule(hand, gesture_trajectory(hand, "10101"))
    times = np.linspace(0.0, schedule.duration, 120)
    states = histories(schedule, act, times)
    previous = hand.neutral()
    moved = 0.0
    for i in range(len(times)):
        case = (previous, previous, states.motor_position[i], states.sma_stroke[i],
                states.sma_force[i])
        _same(fast, reference, *case)
        q, _ = fast.solve(*case)
        moved = max(moved, float(np.abs(q - hand.neutral()).max()))
        previous = q
    assert moved > 0.3  # the gesture bends the digits [rad]
