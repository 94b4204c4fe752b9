"""A session with the hand's controller: one method per protocol request.

:class:`Controller` wraps a :class:`~cyjplan.hardware.link.Link` with the handshake (HELLO
retried until the device answers: a real Mega reboots when its port opens) and typed
requests (LOAD_BEGIN, LOAD, START, STOP, QUERY, SET_POSITIONS). It does not validate
schedules; :func:`cyjplan.hardware.send` does, and is what programs should call.
"""

from __future__ import annotations

import time
from typing import Any

from ..exceptions import DeviceRefused, HandshakeError, InvalidInput, LinkError
from .link import BAUDRATE, Link, SerialPort
from .messages import (
    PROTOCOL_VERSION,
    BriefStatus,
    Hello,
    HelloAck,
    HelloResult,
    LoadBegin,
    MessageType,
    NackReason,
    SetPositions,
    Telemetry,
)
from .pinmap import N_MOTORS

RUN_MARGIN = 5.0
"""Fixed part of a run's deadline after START, in [s] (:func:`run_deadline`)."""
RUN_MARGIN_FRACTION = 0.1
"""Part of a run's deadline proportional to the schedule's duration, [-]."""


def run_deadline(duration: float) -> float:
    """How long after START a run may last before the host stops it, in [s].

    The schedule's ``duration`` [s] plus :data:`RUN_MARGIN` and :data:`RUN_MARGIN_FRACTION`
    of it (the device's clock, the link's latency, the last QUERY): a device still RUNNING
    then is stuck, and its heartbeat-fed watchdog will not stop it.
    """
    return duration * (1.0 + RUN_MARGIN_FRACTION) + RUN_MARGIN


def open_port(port: str, baudrate: int = BAUDRATE, timeout: float = 0.01) -> SerialPort:
    """Open a serial port (or a pyserial URL) for the link.

    Raises:
        LinkError: pyserial is missing or the port cannot be opened.
    """
    try:
        import serial
    except ImportError as e:  # pragma: no cover - the hardware extra is missing
        raise LinkError("cyjplan.hardware needs pyserial: pip install 'cyjplan[hardware]'") from e
    try:
        return serial.serial_for_url(port, baudrate=baudrate, timeout=timeout)
    except (serial.SerialException, OSError, ValueError) as e:
        raise LinkError(f"cannot open serial port {port!r}: {e}") from e


class Controller:
    """A session with the device.

    Args:
        link: The link to it.
        pin_map_hash: The host's pin-map hash (:func:`cyjplan.hardware.pinmap.pin_map_hash`).
    """

    def __init__(self, link: Link, pin_map_hash: int):
        self.link = link
        self.pin_map_hash = pin_map_hash
        self.hello_ack: HelloAck | None = None

    @classmethod
    def open(cls, port: str, pin_map_hash: int, *, baudrate: int = BAUDRATE,
             **link_options: Any) -> Controller:
        """Open ``port`` and make a controller on it (no handshake yet)."""
        return cls(Link(open_port(port, baudrate), baudrate=baudrate, **link_options),
                   pin_map_hash)

    # ---- handshake -------------------------------------------------------------------

    def hello(self, *, telemetry_period: float = 0.1, timeout: float = 10.0,
              retry: float = 0.25) -> HelloAck:
        """Handshake: ``0x00`` then HELLO every ``retry`` s until HELLO_ACK (docs 7.1).

        Args:
            telemetry_period: STATUS period in [s]; 0 for none.
            timeout: Give up after this long, in [s].
            retry: Interval between HELLOs, in [s].

        Raises:
            LinkError: No answer within ``timeout``.
            HandshakeError: The device speaks another version or drives another pin map.
        """
        payload = Hello(PROTOCOL_VERSION, self.pin_map_hash,
                        round(telemetry_period * 1000)).pack()
        deadline = time.monotonic() + timeout
        seq = 0
        while True:
            self.link.write(b"\x00")
            saved = self.link.extra_timeout
            self.link.extra_timeout = retry
            try:
                frame, _ = self.link.request(MessageType.HELLO, payload, seq=seq, attempts=1)
                break
            except LinkError:
                self.link.check_port()  # a failed port does not come back: no retrying
                if time.monotonic() > deadline:
                    raise LinkError(f"the device did not answer HELLO within {timeout:.1f} s; "
                                    "is it running the cyj_hand0 firmware at "
                                    f"{self.link.baudrate} baud?", self.link.stats) from None
            finally:
                self.link.extra_timeout = saved
            seq = (seq + 1) & 0xFF
        ack = HelloAck.unpack(frame.payload)
        self.hello_ack = ack
        host = (PROTOCOL_VERSION, self.pin_map_hash)
        if ack.result != HelloResult.OK:
            what = ("protocol version" if ack.result == HelloResult.VERSION_MISMATCH
                    else "pin map")
            raise HandshakeError(
                f"the device has another {what}: host version {PROTOCOL_VERSION} pin map "
                f"{self.pin_map_hash:#010x}, device version {ack.version} pin map "
                f"{ack.pin_map_hash:#010x}; rebuild and flash the firmware "
                "(cyjplan firmware build)", host, (ack.version, ack.pin_map_hash))
        self.link.heartbeats(True)
        return ack

    # ---- requests --------------------------------------------------------------------

    def _ack(self, type_: MessageType, payload: bytes = b"") -> BriefStatus:
        frame, _ = self.link.request(type_, payload)
        return BriefStatus.unpack(frame.payload)

    def load_begin(self, begin: LoadBegin) -> BriefStatus:
        """Announce a stream (LOAD_BEGIN)."""
        return self._ack(MessageType.LOAD_BEGIN, begin.pack())

    def load(self, offset: int, data: bytes, attempts: int | None = None
             ) -> tuple[BriefStatus | None, int]:
        """Send one chunk (LOAD).

        Args:
            offset: Its position in the stream, in [bytes].
            data: Whole events.
            attempts: Transmissions before :class:`LinkError` (default: the link's).

        Returns:
            The ACK's status (None if the buffer had no room: NACK ``BUFFER_FULL``) and the
            number of transmissions it took.

        Raises:
            DeviceRefused: Any other NACK.
        """
        from .messages import Load

        try:
            frame, attempts = self.link.request(MessageType.LOAD, Load(offset, data).pack(),
                                                attempts=attempts)
        except DeviceRefused as e:
            if e.reason == NackReason.BUFFER_FULL.name:
                return None, 1
            raise
        return BriefStatus.unpack(frame.payload), attempts

    def start(self) -> BriefStatus:
        """START: schedule time 0 is the device's next tick."""
        return self._ack(MessageType.START)

    def stop(self, attempts: int | None = None) -> BriefStatus:
        """STOP: every output off at once."""
        frame, _ = self.link.request(MessageType.STOP, attempts=attempts)
        return BriefStatus.unpack(frame.payload)

    def stop_quietly(self, attempts: int = 3) -> bool:
        """Best-effort STOP (after a failure): True if the device acknowledged it.

        Never raises: a link that is gone, or a device that does not answer, is why it is
        called; the device's watchdog switches everything off 200 ms after the heartbeats
        stop anyway.
        """
        try:
            self.stop(attempts=attempts)
        except Exception:
            return False
        return True

    def query(self) -> BriefStatus:
        """QUERY: the brief status."""
        return self._ack(MessageType.QUERY)

    def set_positions(self, positions: tuple[float, ...]) -> BriefStatus:
        """SET_POSITIONS: declare the motors' positions, in [m] (after a manual homing)."""
        if len(positions) != N_MOTORS:
            raise InvalidInput(f"set_positions needs {N_MOTORS} positions [m]")
        um = tuple(round(p * 1e6) for p in positions)
        return self._ack(MessageType.SET_POSITIONS, SetPositions(um).pack())

    @property
    def telemetry(self) -> Telemetry | None:
        """The latest STATUS received, if any."""
        return self.link.telemetry

    def close(self) -> None:
        """Close the link (the device's watchdog switches everything off 200 ms later)."""
        self.link.close()

    def __enter__(self) -> Controller:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
