r"""The held end of a grasp schedule: the SMA channels that stay on after the last event.

A grasp is not over when its schedule is: the object must stay in the hand. The flexor
motors' lead screws are self-locking and keep their position unpowered, but an SMA wire
switched off cools, passes :math:`M_s` about 0.65 s later (from its hold temperature) and lets
go of its contraction. So a grasp schedule ends *holding*: every SMA whose relay plan holds a
latched contraction at the end gets a last ``on`` event, at the schedule's end, with the
steady duty :func:`held_duty`, and the firmware keeps the last PWM levels after the schedule
(docs/protocol.md, section 6.2) until the host releases them (STOP, a new START) or goes
silent (the watchdog switches every output off).

A held duty must be one the wire can keep forever: its steady-state temperature
:math:`T_{amb} + u P / (h A)` must not exceed the safe temperature (the validator's
``sma_on_time`` rule counts a run of unsafe duties that is still on at the end as lasting
forever). :func:`held_duty` is the lowest firmware level whose steady state is at or above
the hold temperature (:math:`M_s` + 5 K): for the module of :mod:`cyjplan.actuators` it is
39 / 255 = 0.153, steady at 78.2 degC, half the 0.302 that holds 130 degC. The firmware's
on-time budget refills at exactly that safe duty, so a held duty never exhausts it.

Gestures and other schedules without a closing end with every channel off, as before.

Temperatures in [degC], times in [ms].
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from ..actuators.sma import SmaParams, steady_state_temperature
from ..motion.phase import Phase, PhaseLabel
from .sma_branches import hold_temperature, latched_stroke
from .sma_control import DUTY_LEVELS, DutyPlan, holding_duty

HELD_STROKE = 2e-6
"""A plan whose latched contraction at its end is above this [m] holds something."""

GRASP_PHASES = (Phase.CLOSE, Phase.SQUEEZE)
"""A motion with any of these phases is a grasp: its schedule ends holding."""


def held_duty(params: SmaParams) -> float:
    """The steady duty that keeps a latched contraction indefinitely, a firmware level.

    The lowest level ``k / 255`` whose steady state is at or above
    :func:`~cyjplan.schedule.sma_branches.hold_temperature`.
    """
    level = math.ceil(holding_duty(params, hold_temperature(params)) * DUTY_LEVELS - 1e-9)
    return min(level, DUTY_LEVELS) / DUTY_LEVELS


def is_grasp(phases: Iterable[PhaseLabel]) -> bool:
    """Whether a motion with these phase labels closes on an object (its schedule holds)."""
    return any(label.phase in GRASP_PHASES for label in phases)


def final_holds(params: SmaParams, plans: Mapping[int, DutyPlan | None]) -> dict[int, float]:
    """The SMA channels that hold at the end of their plans, with their held duty.

    Args:
        params: The SMA module.
        plans: Each SMA channel's relay plan (None: the channel is never used).

    Returns:
        Channel index to duty: the plans still on at their end whose latched contraction is
        above :data:`HELD_STROKE` (a wire switched off at the end, or holding nothing, is
        not held).
    """
    duty = held_duty(params)
    out: dict[int, float] = {}
    for channel, plan in plans.items():
        if plan is None or not plan.segments or plan.segments[-1][1] <= 0.0:
            continue
        if latched_stroke(params, plan.state) > HELD_STROKE:
            out[int(channel)] = duty
    return out


def held_is_safe(params: SmaParams, duty: float) -> bool:
    """Whether the wire may stay at ``duty`` forever: its steady state is not above the limit."""
    return steady_state_temperature(params, duty) <= params.max_safe_temperature
