"""The ``plan`` section of a schedule document: a :class:`~cyjplan.motion.Plan` as JSON.

.. code-block:: json

    {"q_names": ["thumb_cmc_abd", ...], "q": [[0.0, ...], ...],
     "phases": ["open", "preshape", ..., "close:index", ...],
     "times": [0.0, 0.012, ...],
     "clocks": {"index.motor": ["index_mcp", "index_pip"], ...},
     "clock_times": {"index.motor": [0.0, 0.012, ...], ...},
     "wrist": [[16 numbers: the 4x4 pose, row by row], ...]}

``wrist`` only when the plan has one; ``clocks`` and ``clock_times`` only with clocks.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..exceptions import InvalidInput, ScheduleFormatError
from ..motion.plan import Plan
from .json_values import number_list, number_rows, record, string_list
from .records import label

_FIELDS = ("q_names", "q", "phases", "times")
_OPTIONAL = ("clocks", "clock_times", "wrist")


def plan_to_dict(plan: Plan) -> dict[str, Any]:
    """The JSON record of a plan (times [s], configurations [rad], wrist [m])."""
    out: dict[str, Any] = {
        "q_names": list(plan.q_names),
        "q": [[float(x) for x in row] for row in plan.q],
        "phases": [str(p) for p in plan.phases],
        "times": [float(t) for t in plan.times],
    }
    if plan.clocks:
        out["clocks"] = {c: list(names) for c, names in plan.clocks.items()}
        out["clock_times"] = {c: [float(t) for t in plan.clock_times[c]] for c in plan.clocks}
    if plan.wrist is not None:
        out["wrist"] = [[float(x) for x in pose.reshape(-1)] for pose in plan.wrist]
    return out


def _named_rows(value: Any, where: str, kind: str) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise ScheduleFormatError(where, f"expected {{clock: {kind}}}")
    return dict(value)


def plan_from_dict(value: Any, where: str = "plan") -> Plan:
    """Parse a plan record (structure, shapes, and the plan's own checks).

    Raises:
        ScheduleFormatError: Not a plan record.
    """
    fields = record(value, where, _FIELDS, _OPTIONAL)
    names = string_list(fields["q_names"], f"{where}.q_names")
    q = number_rows(fields["q"], f"{where}.q", len(names))
    phases = [label(p, f"{where}.phases[{i}]") for i, p in enumerate(fields["phases"])] \
        if isinstance(fields["phases"], (list, tuple)) else None
    if phases is None:
        raise ScheduleFormatError(f"{where}.phases", "expected a list of phase labels")
    times = number_list(fields["times"], f"{where}.times")
    clocks = {c: string_list(v, f"{where}.clocks.{c}")
              for c, v in _named_rows(fields.get("clocks", {}), f"{where}.clocks",
                                      "[coordinates]").items()}
    clock_times = {c: number_list(v, f"{where}.clock_times.{c}")
                   for c, v in _named_rows(fields.get("clock_times", {}), f"{where}.clock_times",
                                           "[times]").items()}
    wrist = None
    if "wrist" in fields:
        rows = number_rows(fields["wrist"], f"{where}.wrist", 16)
        wrist = np.array(rows, dtype=float).reshape(-1, 4, 4)
    return build_plan(where, times, q, phases, wrist, names, clocks, clock_times)


def build_plan(where: str, times: Any, q: Any, phases: Any, wrist: Any, names: Any,
               clocks: Any, clock_times: Any) -> Plan:
    """A :class:`Plan` from parsed parts, its checks raised as a format error at ``where``."""
    if len(q) == 0:
        raise ScheduleFormatError(where, "a plan needs at least one sample")
    try:
        return Plan(np.array(times, dtype=float), np.array(q, dtype=float), tuple(phases), wrist,
                    tuple(names), "", clocks, clock_times)
    except (InvalidInput, ValueError) as e:
        raise ScheduleFormatError(where, str(e)) from e
