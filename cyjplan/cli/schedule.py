"""Actuator schedules: compile a ``gesture`` into one, ``export`` a schedule file."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.table import Table

from .common import console, load_hand

if TYPE_CHECKING:
    from ..hand import Hand


def _schedule_report(hand: Hand, schedule, executed) -> Table:
    """The table ``cyjplan gesture`` and ``cyjplan export`` print for a schedule."""
    from ..schedule import verify_executed

    makespan = schedule.makespan
    table = Table(title=f"schedule: {schedule.meta.get('description', '')}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("events", str(len(schedule.events)))
    table.add_row("duration \\[s]", f"{schedule.duration:.3f}")
    if makespan is not None:
        table.add_row("lower bound \\[s]", f"{makespan.lower_bound:.3f}")
        table.add_row("makespan / lower bound", f"{makespan.ratio:.3f}")
        table.add_row("makespan / phase lower bound", f"{makespan.phase_ratio:.3f}")
    if schedule.target is not None:
        report = verify_executed(hand, schedule, executed=executed)
        table.add_row("executed final error, max \\[deg]",
                      f"{math.degrees(report.max_error):.2f} ({report.worst_joint})")
        table.add_row("executed min self distance \\[mm]",
                      f"{report.min_distance * 1e3:.2f} ({'-'.join(report.closest_pair)})")
    return table


def _write_exports(hand: Hand, schedule, executed, json_path: Path | None,
                   csv_path: Path | None, gantt_path: Path | None) -> None:
    from ..schedule.export import export_schedule

    for path in export_schedule(hand, schedule, json_path, csv_path, gantt_path, executed):
        console.print(f"wrote {path}")


def gesture(
    name: str = typer.Argument(..., help="Gesture: a bit string thumb..little (01100) or an "
                                         "index gesture name."),
    export: Path | None = typer.Option(None, "--export", help="Schedule JSON to write."),
    csv_path: Path | None = typer.Option(None, "--csv", help="Events as CSV."),
    gantt: Path | None = typer.Option(None, "--gantt", help="Gantt chart PNG."),
    hold: float = typer.Option(1.0, help="How long the gesture is held at the end \\[s]."),
) -> None:
    """Compile a gesture (open hand -> gesture -> hold) into an actuator schedule.

    The schedule is validated (and its executed path verified) before anything is written.
    """
    from ..motion import gesture_trajectory
    from ..schedule import compile_schedule, reconstruct

    hand = load_hand()
    schedule = compile_schedule(hand, gesture_trajectory(hand, name, hold=hold))
    executed = reconstruct(hand, schedule)
    console.print(_schedule_report(hand, schedule, executed))
    _write_exports(hand, schedule, executed, export, csv_path, gantt)


def export_command(
    schedule_path: Path = typer.Argument(..., metavar="SCHEDULE.json",
                                         help="A schedule JSON file."),
    csv_path: Path | None = typer.Option(None, "--csv", help="Events as CSV."),
    gantt: Path | None = typer.Option(None, "--gantt", help="Gantt chart PNG."),
) -> None:
    """Validate a schedule file and export it as CSV and/or a Gantt chart.

    An unsafe schedule is refused (exit code 1) with its violations listed.
    """
    from ..schedule import Schedule, reconstruct, validate_schedule

    hand = load_hand()
    schedule = Schedule.load(schedule_path)
    violations = validate_schedule(hand, schedule)
    if violations:
        from ..exceptions import UnsafeSchedule

        raise UnsafeSchedule(violations)
    executed = reconstruct(hand, schedule)
    console.print(_schedule_report(hand, schedule, executed))
    _write_exports(hand, schedule, executed, None, csv_path, gantt)
    if csv_path is None and gantt is None:
        console.print("valid: nothing to write (use --csv or --gantt)")
