"""Exports of a schedule: JSON, CSV of its events, a Gantt chart (PNG). Each validates first.

The Gantt chart needs matplotlib, imported inside :func:`write_gantt` (``import cyjplan``
stays light).
"""

from __future__ import annotations

import csv
from pathlib import Path

from ..hand import Hand, load_hand
from .executed import ExecutedPath
from .format import Schedule
from .validator import check_schedule


def _checked(schedule: Schedule, hand: Hand | None, check: bool,
             executed: ExecutedPath | None = None) -> None:
    if check:
        check_schedule(hand if hand is not None else load_hand(), schedule, executed)


def write_csv(schedule: Schedule, path: str | Path, hand: Hand | None = None,
              check: bool = True) -> Path:
    """Write the events as CSV, one row each: ``t,channel,kind,action,duty``.

    ``t`` in [s], ``duty`` in [0, 1] for ``on`` events and empty otherwise.

    Args:
        schedule: The schedule.
        path: The file to write.
        hand: The hand to validate against (default: ``cyjplan.load_hand()``).
        check: Validate first (raise :class:`~cyjplan.exceptions.UnsafeSchedule`).
    """
    _checked(schedule, hand, check)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    kinds = {c.name: c.kind for c in schedule.channels}
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["t", "channel", "kind", "action", "duty"])
        for event in schedule.events:
            writer.writerow([f"{event.t:.3f}", event.channel, kinds.get(event.channel, ""),
                             event.action, "" if event.duty is None else f"{event.duty:.6f}"])
    return path


def write_gantt(schedule: Schedule, path: str | Path, hand: Hand | None = None,
                check: bool = True, title: str | None = None) -> Path:
    """Draw the schedule as a Gantt chart, one row per channel, and save it as PNG.

    Motors: green while ``fwd`` (pulling), red while ``rev``; SMAs: orange while on, the
    shade showing the duty. Phase boundaries (``schedule.timing``) are dashed lines.

    Args:
        schedule: The schedule.
        path: The PNG to write.
        hand: The hand to validate against (default: ``cyjplan.load_hand()``).
        check: Validate first (raise :class:`~cyjplan.exceptions.UnsafeSchedule`).
        title: Figure title (default: ``meta.description``).
    """
    _checked(schedule, hand, check)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(schedule.channel_names)
    kinds = {c.name: c.kind for c in schedule.channels}
    end = schedule.duration
    fig, ax = plt.subplots(figsize=(12, 0.28 * len(names) + 1.6))
    for row, name in enumerate(names):
        events = sorted(schedule.events_for(name), key=lambda e: e.t)
        for event, after in zip(events, [*events[1:], None][:len(events)], strict=True):
            stop = after.t if after is not None else end
            width = stop - event.t
            if width <= 0:
                continue
            if kinds[name] == "motor" and event.action in ("fwd", "rev"):
                color = "tab:green" if event.action == "fwd" else "tab:red"
                ax.broken_barh([(event.t, width)], (row - 0.4, 0.8), facecolors=color)
            elif event.action == "on" and event.duty:
                shade = 0.25 + 0.75 * float(event.duty)
                ax.broken_barh([(event.t, width)], (row - 0.4, 0.8),
                               facecolors=(1.0, 0.55, 0.0, shade))
    for window in schedule.timing.phases if schedule.timing is not None else ():
        ax.axvline(window.start, color="0.5", linestyle="--", linewidth=0.8)
        ax.text(window.start, len(names) - 0.3, f" {window.phase}", fontsize=7,
                color="0.3", va="bottom")
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=7)
    ax.set_ylim(len(names) - 0.4, -0.6)
    ax.set_xlim(0.0, max(end, 1e-3))
    ax.set_xlabel("time [s]")
    description = title if title is not None else str(schedule.meta.get("description", ""))
    ax.set_title(f"{description}  ({end:.2f} s; motors: green fwd, red rev; SMA: orange on)",
                 fontsize=9)
    ax.grid(axis="x", linewidth=0.3)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def export_schedule(
    hand: Hand,
    schedule: Schedule,
    json_path: str | Path | None = None,
    csv_path: str | Path | None = None,
    gantt_path: str | Path | None = None,
    executed: ExecutedPath | None = None,
) -> list[Path]:
    """Validate once, then write the JSON, CSV and Gantt files asked for.

    Raises:
        UnsafeSchedule: The schedule breaks a rule; nothing is written.
    """
    _checked(schedule, hand, True, executed)
    written = []
    if json_path is not None:
        written.append(schedule.save(json_path))
    if csv_path is not None:
        written.append(write_csv(schedule, csv_path, hand, check=False))
    if gantt_path is not None:
        written.append(write_gantt(schedule, gantt_path, hand, check=False))
    return written
