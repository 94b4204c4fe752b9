"""Run a schedule on the hand: validate, handshake, load, start, stream, watch, report.

:func:`send` is the one entry point (``cyjplan send schedule.json --port /dev/ttyACM0``). It
refuses an unsafe schedule before it opens the port (``cyjplan.schedule.validate_schedule``;
:class:`~cyjplan.exceptions.UnsafeSchedule`), then follows docs/protocol.md, section 7.3:
HELLO, LOAD_BEGIN, LOAD until the device buffer is full, START, the rest of the stream as
space frees up, QUERY for progress, heartbeats throughout. Any failure or interruption sends
STOP before the error propagates. A grasp's schedule ends holding (its SMAs stay on): the link
stays up for ``hold`` seconds after the run, then STOP releases it (:mod:`.held`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..exceptions import DeviceRefused, InvalidInput, LinkError, RunFailed
from .controller import Controller, run_deadline
from .events import EventStream, encode_events, events_from_document
from .held import check_hold, held_channels, hold_and_release
from .link import BAUDRATE, Link, LinkStats, SerialPort
from .messages import BriefStatus, DeviceState, Flag, HelloAck, LoadBegin, Outcome, Telemetry
from .pinmap import N_MOTORS, ChannelPins, hand_pin_map, pin_map_hash

SAFETY_FLAGS = Flag.MOTOR_LIMIT | Flag.SMA_LOCKOUT | Flag.REFUSED_EVENT
PWM_PERIOD_RANGE = (10, 255)  # [ms], docs/protocol.md 4.3
QUERY_PERIOD = 0.1  # [s]
CHUNK_MIN = 16
LOAD_ATTEMPTS = 3  # transmissions of one LOAD before it is retried as a smaller chunk
LOAD_ROUNDS = 12  # such retries in a row before the link is given up
CHUNK_MAX = 196


@dataclass(frozen=True)
class Progress:
    """Where a send is.

    Attributes:
        stage: ``"connect"``, ``"load"``, ``"run"``, ``"done"`` or ``"hold"`` (a completed
            grasp held, :mod:`.held`).
        loaded: Stream bytes the device has accepted.
        total_bytes: Stream length, in [bytes].
        executed: Events the device has executed.
        total_events: Events in the schedule.
        schedule_time: Device schedule time, in [s].
        duration: The schedule's duration (its last event), in [s].
    """

    stage: str
    loaded: int
    total_bytes: int
    executed: int
    total_events: int
    schedule_time: float
    duration: float


@dataclass(frozen=True)
class PreparedSchedule:
    """A validated schedule, encoded for the device.

    Attributes:
        stream: The event stream.
        pins: The pin map in link order.
        pwm_period: SMA PWM period, in [s] (``Schedule.sma_pwm_period``).
        start_positions: Motor positions the schedule starts from, in [m]
            (``Schedule.initial``, default 0).
        document: The schedule's JSON document.
    """

    stream: EventStream
    pins: tuple[ChannelPins, ...]
    pwm_period: float
    start_positions: tuple[float, ...]
    document: Mapping[str, Any]


@dataclass(frozen=True)
class SendResult:
    """What happened.

    Attributes:
        outcome: The device's outcome (COMPLETED on success; NONE for a dry run).
        n_events: Events in the schedule.
        n_bytes: Stream length, in [bytes].
        executed: Events the device executed.
        duration: The schedule's duration, in [s].
        wall_time: Time from opening the port to the end, in [s].
        flags: Device flags latched during the run.
        dry_run: Nothing was sent.
        hello: The device's HELLO_ACK (None for a dry run).
        stats: Link counters (retransmissions, timeouts, ...).
        telemetry: The last STATUS received, if any.
        held: The channels (link numbers) the schedule left on at its end, if it was held.
        held_time: How long the device held them after the run, in [s] (then STOP).
    """

    outcome: Outcome
    n_events: int
    n_bytes: int
    executed: int
    duration: float
    wall_time: float = 0.0
    flags: Flag = Flag(0)
    dry_run: bool = False
    hello: HelloAck | None = None
    stats: LinkStats = field(default_factory=LinkStats)
    telemetry: Telemetry | None = None
    held: tuple[int, ...] = ()
    held_time: float = 0.0


def validate(schedule: Any, hand: Any = None) -> None:
    """Refuse an unsafe schedule: the schedule side's validator, ``check_schedule``.

    Raises:
        UnsafeSchedule: ``cyjplan.schedule.validate_schedule`` found violations.
        ScheduleFormatError: The document is not a schedule.
    """
    from ..hand import load_hand
    from ..schedule import check_schedule
    from .admission import read_schedule

    check_schedule(hand if hand is not None else load_hand(), read_schedule(schedule))


def prepare(schedule: Any, hand: Any = None, *, check: bool = True) -> PreparedSchedule:
    """Parse ``schedule`` once, encode it, validate the encoded events (unless not ``check``).

    What is validated is the schedule the stream's bytes hold (:mod:`.admission`).

    Args:
        schedule: A ``cyjplan.Schedule``, a path to its JSON file (read once), its JSON text
            or its JSON document.
        hand: The hand model for validation (default: ``cyjplan.load_hand()``).
        check: Validate (False only for the HIL tests' synthetic stress schedules).

    Raises:
        ScheduleFormatError: Not a schedule (unreadable, not JSON, beyond the limits).
        UnsafeSchedule: The schedule, as it would be sent, is unsafe.
        InvalidInput: Its channels or pins do not match the hand's pin map.
    """
    from ..hand import load_hand
    from ..schedule.canonical import POSITION_RANGE
    from .admission import admit, check_structure, read_schedule

    parsed = read_schedule(schedule)
    if check:
        hand = hand if hand is not None else load_hand()
        check_structure(hand, parsed)
    document = parsed.to_dict()
    pins, _ = hand_pin_map()
    _check_pins(document, pins)
    stream = encode_events(events_from_document(document, pins))
    pwm_ms = round(parsed.sma_pwm_period * 1000)
    if not PWM_PERIOD_RANGE[0] <= pwm_ms <= PWM_PERIOD_RANGE[1]:
        raise InvalidInput(f"sma_pwm_period {parsed.sma_pwm_period!r} s is outside the "
                           f"firmware's {PWM_PERIOD_RANGE[0]}..{PWM_PERIOD_RANGE[1]} ms")
    start_positions = tuple(round(parsed.initial.position(channel.name) * 1e6) / 1e6
                            for channel in pins[:N_MOTORS])
    low, high = POSITION_RANGE
    for channel, position in zip(pins, start_positions, strict=False):
        if not low <= position <= high:
            raise InvalidInput(f"initial.motor_position.{channel.name} = {position!r} m is "
                               f"outside the link's {low:g}..{high:g} m")
    if check:
        admit(hand, parsed, stream, pins, pwm_ms / 1000.0, start_positions)
    return PreparedSchedule(stream, pins, parsed.sma_pwm_period, start_positions, document)


def _check_pins(document: Mapping[str, Any], pins: tuple[ChannelPins, ...]) -> None:
    """Raise InvalidInput if a channel record's pins are not the hand's pin map's."""
    by_name = {channel.name: channel for channel in pins}
    for channel in document.get("channels", ()):
        name = channel.get("name")
        if name not in by_name:
            continue  # an event naming it fails below, listing the valid names
        known = by_name[name]
        given = dict(channel.get("pins", {}))
        wanted = dict(zip(("fwd", "rev"), known.pins, strict=True)) if known.kind == "motor" \
            else {"relay": known.pins[0]}
        if given != wanted:
            raise InvalidInput(
                f"channel {name!r}: the schedule's pins {given} are not the hand's {wanted} "
                "(cyjplan.schedule.PIN_MAP); recompile the schedule for this pin map"
            )


def send(
    schedule: Any,
    port: str | SerialPort,
    *,
    hand: Any = None,
    baudrate: int = BAUDRATE,
    dry_run: bool = False,
    on_progress: Callable[[Progress], None] | None = None,
    on_telemetry: Callable[[Telemetry], None] | None = None,
    telemetry_period: float = 0.1,
    chunk_size: int = 96,
    check_positions: bool = True,
    position_tolerance: float = 0.5e-3,
    hello_timeout: float = 10.0,
    link_options: Mapping[str, Any] | None = None,
    hold: float = 0.0,
) -> SendResult:
    """Validate a schedule and run it on the hand.

    Args:
        schedule: A ``cyjplan.Schedule``, its JSON document, or a path to the JSON file.
        port: Serial device (``/dev/ttyACM0``), a pyserial URL, or an open port object.
        hand: The hand model for validation (default: ``cyjplan.load_hand()``).
        baudrate: Link speed, in [bit/s].
        dry_run: Validate and encode only; open nothing.
        on_progress: Called with a :class:`Progress` after every step.
        on_telemetry: Called with every new STATUS (:class:`Telemetry`).
        telemetry_period: STATUS period asked of the device, in [s].
        chunk_size: Largest LOAD chunk, in [bytes] of events; it halves after a
            retransmission and grows back by 8 bytes per clean one.
        check_positions: Let the device refuse the schedule if its dead-reckoned motor
            positions differ from the schedule's start positions.
        position_tolerance: Allowed difference, in [m].
        hello_timeout: How long to retry the handshake, in [s].
        link_options: Passed to :class:`~cyjplan.hardware.link.Link`.
        hold: How long the device holds a grasp after its run, in [s]: a schedule that
            leaves SMA relays on keeps them on while the link stays up, then STOP releases
            them (0: at once). Nothing is held past ``send``: the device's watchdog would
            release a grasp 200 ms after its host went silent anyway.

    Returns:
        The :class:`SendResult` of a completed run.

    Raises:
        UnsafeSchedule: The validator found violations (nothing was sent).
        HandshakeError: The firmware has another protocol version or pin map.
        LinkError: The device stopped answering, the port failed (unplugged), or the run
            outlived :func:`~cyjplan.hardware.controller.run_deadline` (STOP sent).
        DeviceRefused: The device refused a request.
        RunFailed: The run ended STOPPED, WATCHDOG or UNDERRUN, it reported COMPLETED with
            fewer events executed than sent, or the device's safety limits intervened (a
            motor at its travel limit, an SMA locked out), or the device stopped holding
            during ``hold``.
        InvalidInput: ``hold`` is not a finite number >= 0.
    """
    hold = check_hold(hold)
    prepared = prepare(schedule, hand)
    stream = prepared.stream
    if dry_run:
        return SendResult(Outcome.NONE, stream.n_events, len(stream.data), 0, stream.duration,
                          dry_run=True)
    return _send_prepared(prepared, port, baudrate=baudrate, on_progress=on_progress,
                          on_telemetry=on_telemetry, telemetry_period=telemetry_period,
                          chunk_size=chunk_size, check_positions=check_positions,
                          position_tolerance=position_tolerance, hello_timeout=hello_timeout,
                          link_options=link_options, hold=hold)


def _send_prepared(
    prepared: PreparedSchedule,
    port: str | SerialPort,
    *,
    baudrate: int = BAUDRATE,
    on_progress: Callable[[Progress], None] | None = None,
    on_telemetry: Callable[[Telemetry], None] | None = None,
    telemetry_period: float = 0.1,
    chunk_size: int = 96,
    check_positions: bool = True,
    position_tolerance: float = 0.5e-3,
    hello_timeout: float = 10.0,
    link_options: Mapping[str, Any] | None = None,
    hold: float = 0.0,
) -> SendResult:
    """:func:`send` after validation (the HIL tests use it for synthetic stress schedules)."""
    pin_hash = pin_map_hash(prepared.pins)
    options = dict(link_options or {})
    if isinstance(port, str):
        controller = Controller.open(port, pin_hash, baudrate=baudrate, **options)
    else:
        controller = Controller(Link(port, baudrate=baudrate, **options), pin_hash)
    started = time.monotonic()
    try:
        return _run(controller, prepared, started, on_progress, on_telemetry, telemetry_period,
                    chunk_size, check_positions, position_tolerance, hello_timeout, hold)
    except BaseException:
        controller.stop_quietly()
        raise
    finally:
        controller.close()


def _run(controller: Controller, prepared: PreparedSchedule, started: float,
         on_progress: Callable[[Progress], None] | None,
         on_telemetry: Callable[[Telemetry], None] | None, telemetry_period: float,
         chunk_size: int, check_positions: bool, position_tolerance: float,
         hello_timeout: float, hold: float = 0.0) -> SendResult:
    stream = prepared.stream
    total = len(stream.data)
    seen_telemetry = [0.0]

    def report(stage: str, status: BriefStatus | None) -> None:
        if on_telemetry is not None and controller.link.telemetry_time > seen_telemetry[0]:
            seen_telemetry[0] = controller.link.telemetry_time
            telemetry = controller.link.telemetry
            if telemetry is not None:
                on_telemetry(telemetry)
        if on_progress is not None:
            on_progress(Progress(
                stage, status.received if status else 0, total,
                status.executed if status else 0, stream.n_events,
                status.schedule_time / 1000.0 if status else 0.0, stream.duration))

    report("connect", None)
    hello = controller.hello(telemetry_period=telemetry_period, timeout=hello_timeout)
    begin = LoadBegin(
        n_events=stream.n_events,
        n_bytes=total,
        pwm_period=max(1, round(prepared.pwm_period * 1000)),
        check_positions=check_positions,
        position_tolerance=round(position_tolerance * 1e6),
        start_positions=tuple(round(p * 1e6) for p in prepared.start_positions),
    )
    status = controller.load_begin(begin)
    loader = _Loader(controller, stream, max(CHUNK_MIN, min(chunk_size, CHUNK_MAX,
                                                            hello.max_payload - 4)))
    status = loader.fill(status)
    report("load", status)
    status = controller.start()
    last_query = time.monotonic()
    deadline = last_query + run_deadline(stream.duration)
    while status.state == DeviceState.RUNNING:
        if time.monotonic() > deadline:
            _stuck(controller, status, stream)
        if loader.offset < total:  # streaming: the LOAD answers carry the status
            try:
                status = loader.fill(status)
            except DeviceRefused as e:
                if e.reason != "BAD_STATE":  # the run ended while the stream was loading
                    raise
                status = controller.query()
            if loader.waiting:  # the buffer is full: ask again when some of it has run
                time.sleep(0.02)
                status = controller.query()
        else:
            time.sleep(max(0.0, QUERY_PERIOD - (time.monotonic() - last_query)))
            status = controller.query()
            last_query = time.monotonic()
        report("run", status)
    report("done", status)
    result = SendResult(
        outcome=status.outcome, n_events=stream.n_events, n_bytes=total,
        executed=status.executed, duration=stream.duration,
        wall_time=time.monotonic() - started, flags=status.flags, hello=hello,
        stats=controller.link.stats, telemetry=controller.link.telemetry)
    return hold_and_release(controller, _checked(result, status), held_channels(stream), hold,
                            report)


def _stuck(controller: Controller, status: BriefStatus, stream: EventStream) -> None:
    """The run outlived its deadline: STOP (best effort), then raise.

    Raises:
        LinkError: Always.
    """
    stopped = controller.stop_quietly()
    raise LinkError(
        f"the device still reports RUNNING after {run_deadline(stream.duration):.1f} s (the "
        f"schedule lasts {stream.duration:.2f} s; {status.executed}/{stream.n_events} events "
        f"executed, device time {status.schedule_time / 1000:.2f} s): "
        + ("STOP sent and acknowledged" if stopped else "STOP sent, not acknowledged"),
        controller.link.stats)


def _checked(result: SendResult, status: BriefStatus) -> SendResult:
    """The result of a run that ended, if it did what the schedule says.

    Raises:
        RunFailed: It did not complete, it completed without executing every event, or the
            device's safety limits intervened.
    """
    if status.outcome == Outcome.COMPLETED and status.executed != result.n_events:
        raise RunFailed(f"the device reports COMPLETED after {status.executed} of the "
                        f"{result.n_events} events sent: the hand did not do what the "
                        "schedule says", status.outcome, result)
    if status.outcome != Outcome.COMPLETED:
        raise RunFailed(f"the schedule did not complete: outcome {status.outcome!r} after "
                        f"{status.executed}/{result.n_events} events (flags "
                        f"{Flag(status.flags)!r})", status.outcome, result)
    intervened = Flag(status.flags) & SAFETY_FLAGS
    if intervened:
        raise RunFailed(f"the schedule ran to its end, but the device's safety limits changed "
                        f"it ({intervened!r}): the hand did not do what the schedule says; "
                        "check the motors' start positions and the SMA duties",
                        status.outcome, result)
    return result


class _Loader:
    """Sends the stream in whole-event chunks as the device's buffer allows."""

    def __init__(self, controller: Controller, stream: EventStream, chunk_size: int):
        self.controller = controller
        self.stream = stream
        self.starts = {offset: i for i, offset in enumerate(stream.boundaries)}
        self.offset = 0
        self.chunk = self.chunk_max = chunk_size
        self.waiting = False
        self.failures = 0

    def fill(self, status: BriefStatus) -> BriefStatus:
        """Send chunks until the stream is loaded or the buffer is full."""
        self.offset, free = status.received, status.free
        self.waiting = False
        boundaries = self.stream.boundaries
        while self.offset < len(self.stream.data):
            following = boundaries[self.starts[self.offset] + 1] - self.offset
            if free < following:
                self.waiting = True
                break
            data = self.stream.chunk_at(self.offset, min(self.chunk, free))
            try:
                answer, attempts = self.controller.load(self.offset, data,
                                                        attempts=LOAD_ATTEMPTS)
            except DeviceRefused as e:
                if e.reason != "BAD_OFFSET":
                    raise
                answer, attempts = None, 1  # resynchronise on the device's count
            except LinkError:
                # A noisy link: try a smaller chunk under the same sequence number. LOAD is
                # idempotent by offset, so whether or not the device stored the larger one,
                # its answer says where the stream is.
                self.failures += 1
                if self.failures > LOAD_ROUNDS:
                    raise
                self.chunk = max(CHUNK_MIN, self.chunk // 2)
                continue
            self.failures = 0
            if answer is None:  # BUFFER_FULL or BAD_OFFSET
                answer = self.controller.query()
            status = answer
            self.offset, free = status.received, status.free
            if attempts > 1:
                self.chunk = max(CHUNK_MIN, self.chunk // 2)
            else:
                self.chunk = min(self.chunk_max, self.chunk + 8)
        return status


def dry_run_summary(prepared: PreparedSchedule) -> dict[str, Any]:
    """Figures of a prepared schedule, for ``--dry-run``."""
    stream = prepared.stream
    per_channel: dict[str, int] = {}
    for event in stream.events:
        name = prepared.pins[event.channel].name
        per_channel[name] = per_channel.get(name, 0) + 1
    return {
        "events": stream.n_events,
        "stream_bytes": len(stream.data),
        "bytes_per_event": len(stream.data) / max(1, stream.n_events),
        "duration_s": stream.duration,
        "pwm_period_s": prepared.pwm_period,
        "channels_used": len(per_channel),
        "events_per_channel": per_channel,
    }
