"""The host's end of the serial link: stop-and-wait requests, retransmission, heartbeats.

:class:`Link` implements the host rules of docs/protocol.md, section 7.2: one sequenced
frame outstanding at a time; on a timeout or a NACK ``BAD_FRAME`` it retransmits the
identical bytes (the device executes a sequence number once, so a copy is harmless); an ACK
means executed exactly once; any other NACK means no effect and is raised as
:class:`~cyjplan.exceptions.DeviceRefused`. A reader thread parses every frame the device
sends (ACK, NACK, HELLO_ACK, STATUS telemetry) and a heartbeat thread sends HEARTBEAT at a
fixed period, also while a request waits for its answer.

``port`` is anything with pyserial's ``read(n)``, ``write(data)`` and ``close()`` (a
``serial.Serial``, or a test double); this module does not import pyserial.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from ..exceptions import DeviceRefused, InvalidInput, LinkError
from .frames import Frame, FrameDecoder, encode_frame
from .messages import BriefStatus, HelloAck, MessageType, Nack, NackReason, Telemetry

BAUDRATE = 115200
HEARTBEAT_PERIOD = 0.025  # [s]
MAX_ATTEMPTS = 10
STATUS_WIRE_BYTES = 177  # a STATUS frame on the wire, delimiter included


class SerialPort(Protocol):
    """What :class:`Link` needs of a port (a subset of ``serial.Serial``)."""

    def read(self, size: int = 1) -> bytes:
        """Up to ``size`` bytes; returns early (possibly empty) after the port's timeout."""
        ...

    def write(self, data: bytes) -> int | None:
        """Send ``data``."""
        ...

    def close(self) -> None:
        """Release the port."""
        ...


@dataclass
class LinkStats:
    """Counters of one link (host side).

    Attributes:
        sent: Sequenced frames written, retransmissions included.
        retransmits: Retransmissions.
        timeouts: Answers that did not come in time.
        bad_frame_nacks: NACK ``BAD_FRAME`` received (the device saw a corrupted frame).
        refused: Other NACKs received.
        heartbeats: HEARTBEAT frames written.
        max_heartbeat_gap: Longest time between two heartbeats, in [s] (the host's own
            scheduling: the device trips at 0.2 s).
        telemetry: STATUS frames received.
        rx_errors: Malformed frames received by the host.
        stale: Answers ignored because they did not match the outstanding frame.
    """

    sent: int = 0
    retransmits: int = 0
    timeouts: int = 0
    bad_frame_nacks: int = 0
    refused: int = 0
    heartbeats: int = 0
    max_heartbeat_gap: float = 0.0
    telemetry: int = 0
    rx_errors: int = 0
    stale: int = 0


def airtime(n_bytes: int, baudrate: int = BAUDRATE) -> float:
    """Time to send ``n_bytes`` at ``baudrate`` with 8N1 framing, in [s]."""
    return n_bytes * 10.0 / baudrate


class Link:
    """A running link to the device over ``port``.

    Args:
        port: An open port (see :class:`SerialPort`); ``Link`` closes it in :meth:`close`.
        baudrate: Its baud rate, for the timeouts [bit/s].
        heartbeat_period: HEARTBEAT period in [s]; 0 disables heartbeats.
        max_attempts: Transmissions of one frame before :class:`LinkError`.
        extra_timeout: Fixed part of the answer timeout, in [s].
    """

    def __init__(
        self,
        port: SerialPort,
        *,
        baudrate: int = BAUDRATE,
        heartbeat_period: float = HEARTBEAT_PERIOD,
        max_attempts: int = MAX_ATTEMPTS,
        extra_timeout: float = 0.05,
    ):
        if max_attempts < 1 or heartbeat_period < 0 or baudrate <= 0:
            raise InvalidInput("max_attempts >= 1, heartbeat_period >= 0, baudrate > 0")
        self.port = port
        self.baudrate = baudrate
        self.heartbeat_period = heartbeat_period
        self.max_attempts = max_attempts
        self.extra_timeout = extra_timeout
        self.stats = LinkStats()
        self.seq = 0
        self.telemetry: Telemetry | None = None
        self.telemetry_time = 0.0
        self.port_error: OSError | None = None
        self._answers: queue.Queue[Frame] = queue.Queue()
        self._write_lock = threading.Lock()
        self._request_lock = threading.Lock()
        self._closed = threading.Event()
        self._heartbeats_on = threading.Event()
        self._decoder = FrameDecoder()
        self._reader = threading.Thread(target=self._read_loop, name="cyjplan-link-rx",
                                        daemon=True)
        self._beater = threading.Thread(target=self._heartbeat_loop, name="cyjplan-link-hb",
                                        daemon=True)
        self._reader.start()
        self._beater.start()

    # ---- threads ---------------------------------------------------------------------

    def _read_loop(self) -> None:
        while not self._closed.is_set():
            try:  # a blocking read of 1 byte, then whatever else is waiting: low latency
                data = self.port.read(max(1, getattr(self.port, "in_waiting", 0)))
            except Exception as error:  # the port went away: the next request says so
                if self._closed.is_set():
                    return
                if isinstance(error, OSError) and self.port_error is None:
                    self.port_error = error  # pyserial's SerialException is an OSError
                time.sleep(0.01)
                continue
            if not data:
                continue
            errors = self._decoder.errors
            for frame in self._decoder.feed(data):
                if frame.type == MessageType.STATUS:
                    try:
                        self.telemetry = Telemetry.unpack(frame.payload)
                    except InvalidInput:
                        self.stats.rx_errors += 1
                        continue
                    self.telemetry_time = time.monotonic()
                    self.stats.telemetry += 1
                else:
                    self._answers.put(frame)
            self.stats.rx_errors += self._decoder.errors - errors

    def _heartbeat_loop(self) -> None:
        beat = encode_frame(MessageType.HEARTBEAT, 0)
        next_time = last = time.monotonic()
        while not self._closed.is_set():
            self._heartbeats_on.wait(0.1)
            if not self._heartbeats_on.is_set() or self.heartbeat_period == 0:
                next_time = last = time.monotonic()
                continue
            now = time.monotonic()
            if now < next_time:
                self._closed.wait(next_time - now)
                continue
            next_time = max(next_time + self.heartbeat_period, now)
            try:
                self.write(beat)
            except Exception:
                continue
            if self.stats.heartbeats:
                self.stats.max_heartbeat_gap = max(self.stats.max_heartbeat_gap, now - last)
            self.stats.heartbeats += 1
            last = now

    # ---- writing -------------------------------------------------------------------

    def write(self, data: bytes) -> None:
        """Write bytes atomically with respect to the other writers.

        Raises:
            LinkError: The port failed (unplugged, closed by the system), now or before.
        """
        self.check_port()
        with self._write_lock:
            try:
                self.port.write(data)
            except OSError as error:  # pyserial's SerialException is an OSError
                if self.port_error is None:
                    self.port_error = error
        self.check_port()

    def check_port(self) -> None:
        """Raise :class:`LinkError` if reading or writing the port has failed.

        Raises:
            LinkError: The port's error, in words (it does not come back: reopen the port).
        """
        if self.port_error is not None:
            raise LinkError(f"the serial port failed: {self.port_error} (unplugged? reconnect "
                            "the hand and run again)", self.stats) from self.port_error

    def heartbeats(self, on: bool) -> None:
        """Start or stop the periodic HEARTBEAT."""
        if on:
            self._heartbeats_on.set()
        else:
            self._heartbeats_on.clear()

    def timeout_for(self, frame_bytes: int) -> float:
        """How long to wait for the answer to a frame of ``frame_bytes``, in [s]."""
        return (self.extra_timeout + airtime(2 * frame_bytes + STATUS_WIRE_BYTES,
                                             self.baudrate))

    # ---- requests ------------------------------------------------------------------

    def request(self, type_: MessageType, payload: bytes = b"", *, seq: int | None = None,
                attempts: int | None = None) -> tuple[Frame, int]:
        """Send a sequenced frame until it is answered (docs/protocol.md, 7.2).

        Args:
            type_: The message type.
            payload: Its payload.
            seq: Sequence number to use (default: the link's next one). HELLO sets the link's
                sequence from its answer.
            attempts: Transmissions before giving up (default :attr:`max_attempts`).

        Returns:
            The answer frame (ACK or HELLO_ACK) and the number of transmissions it took.

        Raises:
            DeviceRefused: The device answered with a NACK other than ``BAD_FRAME``.
            LinkError: No answer after every transmission.
        """
        with self._request_lock:
            seq = self.seq if seq is None else seq
            frame = encode_frame(type_, seq, payload)
            timeout = self.timeout_for(len(frame))
            limit = attempts or self.max_attempts
            self._drain()
            for attempt in range(1, limit + 1):
                self.write(frame)
                self.stats.sent += 1
                if attempt > 1:
                    self.stats.retransmits += 1
                answer = self._await(type_, seq, timeout)
                if answer is None:
                    continue
                if answer.type == MessageType.NACK:
                    nack = Nack.unpack(answer.payload)
                    self.stats.refused += 1
                    raise DeviceRefused(MessageType(type_).name, nack.reason_name, nack.detail,
                                        nack)
                if type_ == MessageType.HELLO:
                    self.seq = (seq + 1) & 0xFF
                elif type_ != MessageType.STOP or seq == self.seq:
                    self.seq = (seq + 1) & 0xFF
                return answer, attempt
            raise LinkError(f"no answer to {MessageType(type_).name} (seq {seq}) after "
                            f"{limit} transmissions; is the device connected and running?",
                            self.stats)

    def _drain(self) -> None:
        while True:
            try:
                self._answers.get_nowait()
            except queue.Empty:
                return
            self.stats.stale += 1

    def _await(self, type_: int, seq: int, timeout: float) -> Frame | None:
        """The matching answer, or None to retransmit (timeout or NACK BAD_FRAME)."""
        deadline = time.monotonic() + timeout
        while True:
            self.check_port()
            left = deadline - time.monotonic()
            if left <= 0:
                self.stats.timeouts += 1
                return None
            try:
                frame = self._answers.get(timeout=min(left, 0.05))
            except queue.Empty:
                continue
            try:
                if frame.type == MessageType.NACK:
                    nack = Nack.unpack(frame.payload)
                    if nack.reason == NackReason.BAD_FRAME:
                        self.stats.bad_frame_nacks += 1
                        return None
                    if frame.seq == seq and nack.nacked_type == type_:
                        return frame
                elif frame.type == MessageType.ACK:
                    if frame.seq == seq and BriefStatus.unpack(frame.payload).acked_type == type_:
                        return frame
                elif frame.type == MessageType.HELLO_ACK:
                    if type_ == MessageType.HELLO and frame.seq == seq:
                        HelloAck.unpack(frame.payload)
                        return frame
            except InvalidInput:
                self.stats.rx_errors += 1
                continue
            self.stats.stale += 1

    def close(self) -> None:
        """Stop the threads and close the port."""
        self._closed.set()
        self._heartbeats_on.clear()
        self._beater.join(timeout=1.0)
        try:
            self.port.close()
        except OSError:  # a port that failed may fail to close too: it is gone either way
            pass
        finally:
            self._reader.join(timeout=1.0)

    def __enter__(self) -> Link:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


TelemetryCallback = Callable[[Telemetry], None]
