r"""An upper bound on a motor tendon's tension at equilibrium, from the energy where it starts.

The reconstruction's equilibrium (:meth:`~cyjplan.tendons.equilibrium.Equilibrium.solve`)
starts at its guess clipped into the bounds, :math:`q_0`, and only descends: each Gauss-Newton
step is taken on a digit only where the digit's energy :math:`E_d` does not rise by more than
:math:`10^{-15}` J, for at most ``iterations`` steps (the energy is a sum over the digits:
every tendon and spring acts on one digit). Every term of the energy is non-negative, and a
motor's tendon stores :math:`\tfrac{k}{2} s^2` of it when its tension is :math:`k s`. So at the
equilibrium

.. math::

    T_c \le \sqrt{2 k \left(E_d(q_0) + n_{it}\,10^{-15}\right)}

for every motor :math:`c` of digit :math:`d`. Where that is below the overload tension, a
motor there cannot be overloaded whatever the equilibrium, and the validator's exact motor
rule (:mod:`~cyjplan.schedule.motor_rules`) need not solve it: its verdict is the same.

Units: [N], [J], [m], [rad].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..tendons.actuation import Actuation
from .commands import Histories
from .executed import ExecutedPath, ObjectStops

ITERATIONS = 60
"""The solver's iterations at most (``Equilibrium.solve``'s default, which the path uses)."""

RISE = 1e-15
"""Energy [J] a digit's line search accepts as no rise, per iteration (``Equilibrium.solve``)."""


def _terms(act: Actuation, motor_x: NDArray[np.float64], sma_y: NDArray[np.float64],
           sma_force: NDArray[np.float64]
           ) -> tuple[tuple[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64],
                      NDArray[np.float64]]:
    """The energy's allowed lengths [m], caps [m] and yield forces [N], as the solver sets them."""
    zero = act.zero_length
    n = len(zero)
    stop, wire, force = np.full(n, np.inf), np.full(n, np.inf), np.zeros(n)
    stop[act.motor_index] = zero[act.motor_index] - motor_x
    stop[act.sma_index] = zero[act.sma_index]
    wire[act.sma_index] = np.where(sma_y > 0.0, zero[act.sma_index] - sma_y, np.inf)
    force[act.sma_index] = np.where(sma_y > 0.0, sma_force, 0.0)
    cap = np.concatenate([np.full(n, np.inf), force / act.equilibrium.k])
    return (stop, wire), cap, np.concatenate([np.zeros(n), force])


def motor_tension_bounds(act: Actuation, path: ExecutedPath, times: NDArray[np.float64],
                         actuators: Histories, stops: ObjectStops | None
                         ) -> NDArray[np.float64]:
    """The bound on every motor's tension [N], (len(times), 15), at ``times`` [s].

    As :func:`~cyjplan.schedule.executed.tensions_at` solves them: from the path's last sample
    before each time, within the object's stops from the squeeze on (``stops``). The solver's
    energy (``Equilibrium._pieces`` and ``_energy``) with the same floating-point operations,
    all times at once: the tendon lengths once per starting pose (the events between two
    samples share it), each digit's energy summed in the solver's order.
    """
    solver = act.equilibrium
    hand = act.hand
    m, n = len(times), len(act.zero_length)
    before = np.clip(np.searchsorted(path.times, times, side="right") - 1, 0, len(path.times) - 1)
    motor_digit = np.array([act.digits.index(act.channels[int(c)].digit)
                            for c in act.motor_index])
    if m == 0:
        return np.empty((0, len(act.motor_index)))
    blocked = np.zeros(m, dtype=bool) if stops is None else np.asarray(times) >= stops.start
    lower = np.where(blocked[:, None], stops.lower if stops is not None else hand.lower,
                     hand.lower)
    upper = np.where(blocked[:, None], stops.upper if stops is not None else hand.upper,
                     hand.upper)
    previous = path.q[before]
    start = np.clip(previous, lower, upper)
    lengths = _lengths(solver, start, before, blocked)
    (stop, wire), cap, forces = _all_terms(act, actuators.motor_position, actuators.sma_stroke,
                                           actuators.sma_force)
    stretch = np.concatenate([lengths[:, :n] - stop, lengths[:, :n] - wire], axis=1)
    springs = lengths[:, n:] - solver.spring_rest + solver.spring_t0 / solver.spring_k
    energy = _energies(solver, start, previous, stretch, springs, cap, forces)
    slack = np.maximum(energy, 0.0) + ITERATIONS * RISE
    return np.sqrt(2.0 * solver.k * slack)[:, motor_digit]


def _lengths(solver, start: NDArray[np.float64], before: NDArray[np.intp],
             blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """``solver.act.table.lengths`` at each row of ``start`` [m], once per starting pose."""
    table = solver.act.table
    out = np.empty((len(start), table.count))
    known: dict[tuple[int, bool], NDArray[np.float64]] = {}
    for i, key in enumerate(zip(before.tolist(), blocked.tolist(), strict=True)):
        found = known.get(key)
        if found is None:
            found = known[key] = table.lengths(start[i])
        out[i] = found
    return out


def _all_terms(act: Actuation, motor_x: NDArray[np.float64], sma_y: NDArray[np.float64],
               sma_force: NDArray[np.float64]
               ) -> tuple[tuple[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64],
                          NDArray[np.float64]]:
    """:func:`_terms` of every row of the actuator states, (m, 32) and (m, 64)."""
    zero = act.zero_length
    m, n = len(motor_x), len(zero)
    stop, wire, force = np.full((m, n), np.inf), np.full((m, n), np.inf), np.zeros((m, n))
    stop[:, act.motor_index] = zero[act.motor_index] - motor_x
    stop[:, act.sma_index] = zero[act.sma_index]
    wire[:, act.sma_index] = np.where(sma_y > 0.0, zero[act.sma_index] - sma_y, np.inf)
    force[:, act.sma_index] = np.where(sma_y > 0.0, sma_force, 0.0)
    cap = np.concatenate([np.full((m, n), np.inf), force / act.equilibrium.k], axis=1)
    return (stop, wire), cap, np.concatenate([np.zeros((m, n)), force], axis=1)


def _energies(solver, q, previous, stretch, springs, cap, force) -> NDArray[np.float64]:
    """``solver._energy`` of every row [J], (m, digits): each bin summed in the same order."""
    digits = solver.n_digits
    s = np.maximum(stretch, 0.0)
    elastic = np.minimum(s, cap)
    d = q - previous
    terms = 0.5 * solver.k * elastic**2 + force * (s - elastic)
    out = _bins(solver.term_digit, terms, digits)
    out += _bins(solver.spring_digit, 0.5 * solver.spring_k * springs**2, digits)
    out += _bins(solver.coordinate_digit, 0.5 * solver.friction * d**2, digits)
    return out


def _bins(index: NDArray[np.intp], weights: NDArray[np.float64], bins: int
          ) -> NDArray[np.float64]:
    """``np.bincount(index, row, bins)`` of every row of ``weights`` (one call, same sums)."""
    m = len(weights)
    flat = (index[None, :] + bins * np.arange(m)[:, None]).ravel()
    return np.bincount(flat, weights.ravel(), bins * m).reshape(m, bins).astype(float, copy=False)
