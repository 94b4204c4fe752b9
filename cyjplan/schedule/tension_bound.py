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
    before each time, within the object's stops from the squeeze on (``stops``).
    """
    solver = act.equilibrium
    hand = act.hand
    before = np.clip(np.searchsorted(path.times, times, side="right") - 1, 0, len(path.times) - 1)
    motor_digit = np.array([act.digits.index(act.channels[int(c)].digit)
                            for c in act.motor_index])
    out = np.empty((len(times), len(act.motor_index)))
    for i, t in enumerate(times):
        blocked = stops is not None and t >= stops.start
        lower, upper = (stops.lower, stops.upper) if stops is not None and blocked else (
            hand.lower, hand.upper)
        allowed, cap, forces = _terms(act, actuators.motor_position[i], actuators.sma_stroke[i],
                                      actuators.sma_force[i])
        previous = path.q[before[i]]
        start = np.clip(previous, lower, upper)
        stretch, springs, _ = solver._pieces(start, allowed, False)
        energy = solver._energy(start, previous, stretch, springs, cap, forces)
        slack = np.maximum(energy, 0.0) + ITERATIONS * RISE
        out[i] = np.sqrt(2.0 * solver.k * slack)[motor_digit]
    return out
