"""The hardware: ``send`` a schedule to the hand (live telemetry), ``firmware build``."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import typer
from rich.markup import escape
from rich.table import Table

from .common import console, load_hand

#: The motor command in the two low bits of a channel's telemetry state.
_COMMANDS = {0: "stop", 1: "fwd", 2: "rev"}
#: The dry run's summary, in this order.
_SUMMARY_KEYS = ("events", "stream_bytes", "bytes_per_event", "duration_s", "pwm_period_s",
                 "channels_used")


def send_command(
    schedule: Path = typer.Argument(..., help="Schedule JSON (docs/schedule-format.md)."),
    port: str = typer.Option("/dev/ttyACM0", "--port", help="Serial port of the Arduino Mega."),
    dry_run: bool = typer.Option(False, "--dry-run", help="Validate and encode; send nothing."),
    baud: int | None = typer.Option(
        None, "--baud", help="Link speed \\[bit/s] (default: the firmware's)."),
    check_positions: bool = typer.Option(
        True, "--check-positions/--no-check-positions",
        help="Let the device refuse if its motor positions differ from the schedule's start."),
    hold: float = typer.Option(
        0.0, "--hold", help="Keep a grasp's held SMA wires on this long after the run \\[s], "
        "then release them (0: release at once)."),
) -> None:
    """Validate SCHEDULE and run it on the hand, with progress and live telemetry."""
    from rich.console import Group
    from rich.live import Live
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..hardware.held import check_hold
    from ..hardware.link import BAUDRATE
    from ..hardware.messages import Telemetry
    from ..hardware.sender import Progress as SendProgress
    from ..hardware.sender import _send_prepared as run_prepared
    from ..hardware.sender import dry_run_summary, prepare

    hold = check_hold(hold)
    hand = load_hand()
    prepared = prepare(schedule, hand)  # validates: UnsafeSchedule before anything is sent
    if dry_run:
        console.print(_dry_run_table(schedule, dry_run_summary(prepared)))
        return
    progress = Progress(TextColumn("{task.description}"), BarColumn(),
                        TextColumn("{task.completed}/{task.total} events"), TimeElapsedColumn())
    task = progress.add_task("connecting", total=prepared.stream.n_events)
    live = Live(Group(progress, Table(title="telemetry")), console=console, refresh_per_second=8)
    names = [c.name for c in prepared.pins]

    def on_progress(p: SendProgress) -> None:
        progress.update(task, completed=p.executed,
                        description=f"{p.stage} {p.schedule_time:6.2f}/{p.duration:.2f} s")

    def on_telemetry(t: Telemetry) -> None:
        live.update(Group(progress, _telemetry_table(t, names)))

    with live:
        # ``prepare`` validated the schedule as it is sent: run that, not a second validation
        result = run_prepared(prepared, port, baudrate=baud or BAUDRATE,
                              on_progress=on_progress, on_telemetry=on_telemetry,
                              check_positions=check_positions, hold=hold)
    console.print(
        f"{result.outcome.name}: {result.executed}/{result.n_events} events in "
        f"{result.wall_time:.1f} s ({result.stats.retransmits} retransmissions, device flags "
        f"{int(result.flags):#04x})"
        + (f"; held {len(result.held)} SMA channel(s) for {result.held_time:.1f} s, then "
           "released" if result.held else "")
    )


def _dry_run_table(schedule: Path, summary: dict[str, Any]) -> Table:
    """What a dry run found: the stream's size and timing, the channels used."""
    table = Table(title=f"{schedule}: valid; dry run, nothing sent")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for key in _SUMMARY_KEYS:
        value = summary[key]
        table.add_row(key, f"{value:.3f}" if isinstance(value, float) else str(value))
    return table


def _telemetry_table(t: Any, names: Sequence[str]) -> Table:
    """One STATUS frame: a row per motor and SMA channel pair (15 motors, 17 SMA)."""
    table = Table(title=f"device {getattr(t.state, 'name', t.state)}, {t.executed} events, "
                        f"flags {int(t.flags):#04x}, {t.frame_errors} bad frames")
    for column in ("motor", "command", "position [mm]", "SMA", "duty", "heat [ms]"):
        table.add_column(escape(column))
    for row in range(17):
        motor = ("", "", "")
        if row < 15:
            motor = (names[row], _COMMANDS.get(t.channel_state[row] & 3, "?"),
                     f"{t.motor_position[row] / 1000:.2f}")
        locked = " locked" if t.channel_state[15 + row] & 8 else ""
        table.add_row(*motor, names[15 + row], f"{t.sma_duty[row] / 255:.2f}{locked}",
                      str(t.sma_heat[row]))
    return table


def firmware_build(
    sim: bool = typer.Option(False, "--sim", help="Also build the simavr harness."),
    clean: bool = typer.Option(False, "--clean", help="Rebuild from scratch."),
) -> None:
    """Build firmware/build/cyj_hand0.elf and .hex (make -C firmware; needs gcc-avr)."""
    from ..hardware.firmware import build, elf_path, hex_path, memory_usage

    build(sim=sim, clean=clean)
    use = memory_usage()
    console.print(f"ATmega2560: flash {use['flash']} of {use['flash_total']} bytes, SRAM "
                  f"{use['sram']} of {use['sram_total']} bytes (static; the rest is stack)")
    console.print(f"wrote {elf_path()} and {hex_path()}")
