"""Actuator schedules: compile a joint trajectory to motor and SMA events, check, export.

:func:`compile_schedule` (``compiler.py``, its steps in ``path.py``, ``clocks.py``,
``targets.py``, ``reachability.py``, ``blocks.py``, ``timing.py``, ``layout.py``,
``deferral.py``, ``deferred_path.py``, ``clock_check.py``, ``compiled_plan.py``,
``makespan.py``) turns a :class:`~cyjplan.motion.Plan` into a :class:`Schedule`
(``format.py``, the versioned JSON of ``docs/schedule-format.md``; its typed sections in
``records.py`` and ``plan_record.py``, version-1 files read by ``legacy.py``) for the Arduino
Mega pin map :data:`PIN_MAP` (``pins.py``); :func:`validate_schedule` and
:func:`check_schedule` (``validator.py``, the exact motor rules in ``motor_rules.py`` with
the energy bound of ``tension_bound.py``) list or refuse the hardware rules it breaks;
:func:`reconstruct` (``executed.py``, from the command histories of ``commands.py``) and
:func:`verify_executed` (``verification.py``) rebuild and check what the hand will really do
with it, each computed once per schedule object (``memo.py``), with the joints' friction
(``friction.py``) and the digits' weight (``gravity.py``) on request; :func:`sma_stalls`
(``stalls.py``) names the SMA-driven coordinates that path leaves off the plan at the end of
the closing; ``export.py`` writes CSV and a
Gantt chart. The SMA relay plans are ``sma_control.py`` and ``sma_branches.py``.
"""

from ..tendons.actuation import Actuation, ChannelActuation
from .compiler import compile_schedule
from .executed import ExecutedPath, reconstruct
from .format import ACTIONS, FORMAT, VERSION, Event, Schedule, ScheduleChannel
from .pins import PIN_MAP, channel_records
from .records import InitialState, Makespan, PhaseWindow, Timing
from .stalls import Stall, sma_stalls
from .validator import RULES, Violation, check_schedule, validate_schedule
from .verification import ExecutedReport, verify_executed

__all__ = [
    "ACTIONS",
    "FORMAT",
    "PIN_MAP",
    "RULES",
    "VERSION",
    "Actuation",
    "ChannelActuation",
    "Event",
    "InitialState",
    "Makespan",
    "PhaseWindow",
    "ExecutedPath",
    "ExecutedReport",
    "Schedule",
    "ScheduleChannel",
    "Stall",
    "Timing",
    "Violation",
    "channel_records",
    "check_schedule",
    "compile_schedule",
    "reconstruct",
    "sma_stalls",
    "validate_schedule",
    "verify_executed",
]
