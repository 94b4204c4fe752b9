"""The host's side of a held grasp: keep the link up while the device holds, then release.

A grasp schedule ends *holding* (:mod:`cyjplan.schedule.held`): its last events leave some SMA
relays on, at steady duties the validator checked, and the firmware keeps those PWM levels
after the run completes (docs/protocol.md, section 6.2). The device only holds while its
host is there: 200 ms without a valid frame and its watchdog switches every output off. So
:func:`~cyjplan.hardware.send` keeps the link up (heartbeats, a QUERY every 100 ms) for the
``hold`` it is given, then sends STOP, which releases the grasp at once; a held run is never
left to the watchdog. A device that stops holding on its own (a lockout, a budget fault, a
reset) ends the hold with :class:`~cyjplan.exceptions.RunFailed`.

Times in [s].
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from ..exceptions import InvalidInput, RunFailed
from .controller import Controller
from .events import Action, EventStream
from .messages import BriefStatus, DeviceState, Flag, Outcome

HOLD_QUERY_PERIOD = 0.1
"""How often the host asks the device how the hold goes, in [s]."""

HOLD_FLAGS = Flag.SMA_LOCKOUT | Flag.SMA_BUDGET | Flag.WATCHDOG | Flag.REFUSED_EVENT
"""Flags that say the device stopped holding (or never held) what the schedule says."""


def held_channels(stream: EventStream) -> tuple[int, ...]:
    """The channels (link numbers) a stream leaves on after its last event: the held SMAs."""
    last: dict[int, Action] = {}
    for event in stream.events:
        last[event.channel] = event.action
    return tuple(sorted(c for c, action in last.items() if action is Action.ON))


def check_hold(hold: float) -> float:
    """``hold`` [s] as a number, or :class:`InvalidInput` (finite, >= 0)."""
    try:
        value = float(hold)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"hold must be a number of seconds, got {hold!r}") from e
    if not 0.0 <= value < float("inf"):
        raise InvalidInput(f"hold must be finite and >= 0 [s], got {hold!r}")
    return value


def hold_and_release(controller: Controller, result: Any, held: tuple[int, ...], hold: float,
                     report: Callable[[str, BriefStatus | None], None]) -> Any:
    """Keep the device holding ``held`` for ``hold`` [s] after a completed run, then STOP.

    Args:
        controller: The open controller (heartbeats on).
        result: The run's :class:`~cyjplan.hardware.SendResult`.
        held: The held channels (:func:`held_channels`; empty: nothing to hold or release).
        hold: How long to hold, in [s].
        report: Progress callback, called with stage ``"hold"`` at every query.

    Returns:
        ``result`` with ``held`` and the time held (``held_time`` [s]).

    Raises:
        RunFailed: The device stopped holding before the end (its state, outcome or flags
            changed); STOP was sent (best effort).
    """
    if not held:
        return result
    started = time.monotonic()
    while time.monotonic() - started < hold:
        time.sleep(min(HOLD_QUERY_PERIOD, max(0.0, hold - (time.monotonic() - started))))
        status = controller.query()
        report("hold", status)
        lost = Flag(status.flags) & HOLD_FLAGS
        if (status.state != DeviceState.IDLE or status.outcome != Outcome.COMPLETED or lost):
            controller.stop_quietly()
            raise RunFailed(f"the hold ended after {time.monotonic() - started:.2f} s of "
                            f"{hold:.2f} s: the device is {status.state!r}, outcome "
                            f"{status.outcome!r}, flags {lost!r}", status.outcome,
                            replace(result, held=held))
    held_for = time.monotonic() - started
    controller.stop()  # the release: every output off at once
    return replace(result, held=held, held_time=held_for)
