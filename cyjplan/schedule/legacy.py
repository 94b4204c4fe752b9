"""Reading version-1 schedule files: their ``meta`` translated into the typed sections.

Version 1 kept the duration, the initial state, the PWM period, the makespan, the timing and
the plan inside ``meta``. Reading a version-1 file moves each of them to its own field of
:class:`~cyjplan.schedule.Schedule`; a field the version-1 readers would have ignored (a
wrong type) stays in ``meta``, where nothing reads it. ``time_unit``, ``time_resolution`` and
``duty_levels`` are fixed by the format and dropped.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..exceptions import ScheduleFormatError
from ..motion.plan import Plan
from .json_values import number, number_list, number_rows, string_list
from .plan_record import build_plan
from .records import InitialState, Makespan, Timing, label

DROPPED = ("time_unit", "time_resolution", "duty_levels")
"""Version-1 ``meta`` fields the format now fixes (seconds, 1 ms, the PWM period in ms)."""


def _plan(value: Any) -> Plan:
    """A version-1 ``meta.plan``: ``t`` per clock and ``wrist``, ``clocks`` optional."""
    if not isinstance(value, Mapping):
        raise ScheduleFormatError("meta.plan", "expected an object")
    q = number_rows(value.get("q"), "meta.plan.q")
    names = string_list(value.get("q_names", ()), "meta.plan.q_names")
    phases = [label(p, f"meta.plan.phases[{i}]")
              for i, p in enumerate(string_list(value.get("phases", ()), "meta.plan.phases"))]
    times = value.get("t", {})
    if not isinstance(times, Mapping):
        raise ScheduleFormatError("meta.plan.t", "expected {clock: [times]}")
    clocks = value.get("clocks")
    if not isinstance(clocks, Mapping):  # the earliest files: one clock per digit
        clocks = {d: [n for n in names if n.split("_")[0] == d] for d in times if d != "wrist"}
    clocks = {str(c): string_list(v, f"meta.plan.clocks.{c}") for c, v in clocks.items()}
    clock_times = {c: number_list(times.get(c), f"meta.plan.t.{c}") for c in clocks}
    if "wrist" in times:
        hand_times = np.array(number_list(times["wrist"], "meta.plan.t.wrist"))
    elif clock_times:
        hand_times = np.max(np.array(list(clock_times.values())), axis=0)
    else:
        hand_times = np.zeros(len(q))
    wrist = None
    if "wrist" in value:
        wrist = np.array(number_rows(value["wrist"], "meta.plan.wrist", 16)).reshape(-1, 4, 4)
    return build_plan("meta.plan", hand_times, q, phases, wrist, names, clocks, clock_times)


_READERS = {
    "duration": lambda v: number(v, "meta.duration"),
    "sma_pwm_period": lambda v: number(v, "meta.sma_pwm_period"),
    "initial": lambda v: InitialState.from_dict(v, "meta.initial"),
    "makespan": lambda v: Makespan.from_dict(v, "meta.makespan"),
    "timing": lambda v: Timing.from_dict(v, "meta.timing"),
    "plan": _plan,
}


def translate_v1(meta: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """``(typed fields, the meta left)`` of a version-1 ``meta`` (module docstring)."""
    typed: dict[str, Any] = {}
    left: dict[str, Any] = {}
    for key, value in meta.items():
        if key in DROPPED:
            continue
        reader = _READERS.get(key)
        if reader is None:
            left[key] = value
            continue
        try:
            typed[key] = reader(value)
        except (ValueError, TypeError):  # ScheduleFormatError, or ragged clock times
            left[key] = value  # version 1 ignored it too
    return typed, left
