"""Actuator schedules: compile a joint trajectory to motor and SMA events, check, export.

:func:`compile_schedule` (``compiler.py``) turns a :class:`~cyjplan.motion.Trajectory` into a
:class:`Schedule` (``format.py``, the versioned JSON of ``docs/schedule-format.md``) for the
Arduino Mega pin map :data:`PIN_MAP` (``pins.py``); :func:`validate_schedule`
(``validator.py``) lists the hardware rules it breaks, :func:`reconstruct` and
:func:`verify_executed` (``executed.py``) rebuild and check what the hand will really do with
it; ``export.py`` writes CSV and a Gantt chart. The document's sections are typed
(``records.py``, ``plan_record.py``; version-1 files: ``legacy.py``).
"""

from .actuation import TENDON_STIFFNESS, Actuation, ChannelActuation
from .compiler import compile_schedule
from .executed import ExecutedPath, ExecutedReport, reconstruct, verify_executed
from .format import ACTIONS, FORMAT, VERSION, Event, Schedule, ScheduleChannel
from .pins import PIN_MAP, channel_records
from .records import InitialState, Makespan, PhaseWindow, Timing
from .validator import RULES, Violation, check_schedule, validate_schedule

__all__ = [
    "ACTIONS",
    "FORMAT",
    "PIN_MAP",
    "RULES",
    "TENDON_STIFFNESS",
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
    "Timing",
    "Violation",
    "channel_records",
    "check_schedule",
    "compile_schedule",
    "reconstruct",
    "validate_schedule",
    "verify_executed",
]
