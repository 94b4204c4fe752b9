r"""An SMA wire held at its hold temperature: the force a latched contraction gives.

A grasp ends with its SMAs *held*: heated until their tendons take up what the posture needs,
then kept just above :math:`M_s` (:func:`hold_temperature`) so the phase stays latched
(:mod:`cyjplan.schedule.held`). The wire's austenite fraction :math:`1 - \xi` then sets both
its contraction and its force (:mod:`cyjplan.actuators.sma`): at temperature :math:`T`

.. math::

    y = a L \left[\varepsilon_r (1 - \xi) - (\xi \alpha_M + (1 - \xi) \alpha_A)(T - T_{amb})
    \right], \qquad F = F_{max} (1 - \xi),

so, :math:`y` being affine in :math:`1 - \xi`, a wire latched at contraction :math:`y` holds

.. math::

    F(y) = F_{max} \, \mathrm{clip}\left(\frac{y / (a L) + \alpha_M \Delta T}
    {\varepsilon_r - (\alpha_A - \alpha_M) \Delta T}, 0, 1\right),
    \qquad \Delta T = T - T_{amb}.

A held wire cannot give more without contracting further, i.e. moving its joint: the force of
a held grasp is bounded by the contraction its posture takes up, not by the 58.5 N of a wire
heated through. Units: [m], [N], temperatures in [degC].
"""

from __future__ import annotations

import math

from .sma_params import SmaParams

HOLD_MARGIN = 5.0
"""A latched contraction is held this far above :math:`M_s`, in [K]."""

STOP_TAKE_UP = 1e-6
"""A posture taking up at most this [m] of an SMA's tendon leaves the module on its end stop
(the schedules heat no wire for less: :mod:`cyjplan.schedule.targets`)."""


def hold_temperature(params: SmaParams) -> float:
    """Temperature a latched contraction is held at: :math:`M_s` + :data:`HOLD_MARGIN` [degC]."""
    return params.martensite_start + HOLD_MARGIN


def _austenite_per_metre(params: SmaParams, temperature: float) -> tuple[float, float]:
    r"""``(c0, c1)`` with :math:`1 - \xi = c_0 + c_1 y` at ``temperature`` (module docstring)."""
    rise = temperature - params.ambient_temperature
    per_wire = params.amplification * params.wire_length
    denominator = params.recoverable_strain - (
        params.expansion_austenite - params.expansion_martensite) * rise
    return params.expansion_martensite * rise / denominator, 1.0 / (per_wire * denominator)


def latched_force(params: SmaParams, contraction: float, temperature: float | None = None
                  ) -> float:
    """Tension [N] a wire holds at ``contraction`` [m], its phase latched at ``temperature``.

    Args:
        params: The SMA module.
        contraction: The tendon's take-up by the module, contraction positive, in [m].
        temperature: The wire's temperature in [degC] (default: :func:`hold_temperature`).

    Returns:
        :math:`F(y)` of the module docstring, in [0, F_max] [N]: 0 at or below no contraction.
    """
    at = hold_temperature(params) if temperature is None else temperature
    c0, c1 = _austenite_per_metre(params, at)
    return params.max_force * min(max(c0 + c1 * contraction, 0.0), 1.0)


def held_tension(params: SmaParams, take_up: float, tendon_stiffness: float,
                 temperature: float | None = None) -> float:
    r"""Largest tension [N] a held module gives a tendon whose posture takes up ``take_up`` [m].

    A posture that takes up at most :data:`STOP_TAKE_UP` (:math:`s \le 0`: the tendon is taut
    or stretched with the module at its zero) leaves the module's slider on its end stop, and
    the stop holds any tension (``inf``: the channel's own limit bounds it), as a locked motor
    does. Otherwise the tendon (stiffness :math:`k` [N/m]) carries :math:`t = k (y - s)` with
    the joint fixed and the wire contracted by :math:`y`, and the wire holds at most
    :math:`F(y)` (:func:`latched_force`): the largest :math:`t \le F(s + t / k)` is, with
    :math:`F(y) = F_{max}(c_0 + c_1 y)` on its rising part,

    .. math::

        t^* = \min\left(F_{max}, \frac{F_{max}(c_0 + c_1 s)}{1 - F_{max} c_1 / k}\right)

    (0 if the numerator is not positive). Needs :math:`F_{max} c_1 < k`: a tendon stiffer than
    the wire's force per contraction (35 kN/m against 3.3 kN/m for the hand's modules). A load
    beyond :math:`t^*` stretches the wire back until its joint has given up the whole take-up.
    """
    if take_up <= STOP_TAKE_UP:
        return math.inf
    at = hold_temperature(params) if temperature is None else temperature
    c0, c1 = _austenite_per_metre(params, at)
    gain = params.max_force * c1 / tendon_stiffness
    if not gain < 1.0:
        return params.max_force  # a soft tendon: the wire contracts through before it binds
    return min(params.max_force, max(params.max_force * (c0 + c1 * take_up), 0.0) / (1.0 - gain))
