"""``send``'s run against a scripted device: the run's deadline, a lost port, short COMPLETED.

Every failure ends as a :class:`LinkError` or :class:`RunFailed` (never a raw OSError), and
the host sends STOP first when the device can still hear it.
"""

import time

import pytest
from link_helpers import ScriptedPort

from cyjplan.exceptions import LinkError, RunFailed
from cyjplan.hardware import DeviceState, Flag, MessageType, Outcome, send
from cyjplan.hardware import controller as controller_module
from cyjplan.hardware.frames import encode_frame
from cyjplan.hardware.messages import (
    PROTOCOL_VERSION,
    BriefStatus,
    Hello,
    HelloAck,
    Load,
    LoadBegin,
)
from cyjplan.schedule.pins import channel_records

SMALL = {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
         "channels": channel_records(), "meta": {},
         "events": [{"t": 0.0, "channel": "index_flex_middle", "action": "fwd"},
                    {"t": 0.2, "channel": "index_flex_middle", "action": "stop"}]}
OPTIONS = {"link_options": {"heartbeat_period": 0, "extra_timeout": 0.02}, "hello_timeout": 2.0}


class PortLost(OSError):
    """What pyserial raises when the device is unplugged (``SerialException`` is an OSError)."""


class FakeDevice(ScriptedPort):
    """A port whose device follows the protocol's requests, then ends the run as ``ending``:

    ``"complete"`` (every event executed), ``"short"`` (COMPLETED after 0 events),
    ``"stuck"`` (RUNNING forever) or ``"unplugged"`` (the port fails after START).
    """

    def __init__(self, ending):
        super().__init__(lambda frame, _: [self.answer(frame)])
        self.ending = ending
        self.received = self.n_events = 0
        self.state = DeviceState.IDLE
        self.outcome = Outcome.NONE
        self.requests = []
        self.lost = False

    def answer(self, frame):
        kind = MessageType(frame.type)
        self.requests.append(kind.name)
        if kind == MessageType.HELLO:
            pin_hash = Hello.unpack(frame.payload).pin_map_hash
            ack = HelloAck(0, PROTOCOL_VERSION, pin_hash, 15, 17, 4096, 200, 200, 0, 0, 4000,
                           0, 20000, 0, 0, 0, "fake")
            return encode_frame(MessageType.HELLO_ACK, frame.seq, ack.pack())
        if kind == MessageType.LOAD_BEGIN:
            self.n_events = LoadBegin.unpack(frame.payload).n_events
            self.state = DeviceState.LOADING
        elif kind == MessageType.LOAD:
            self.received += len(Load.unpack(frame.payload).data)
        elif kind == MessageType.START:
            self.state, self.outcome = DeviceState.RUNNING, Outcome.RUNNING
            self.lost = self.ending == "unplugged"
        elif kind == MessageType.QUERY and self.ending in ("complete", "short"):
            self.state, self.outcome = DeviceState.IDLE, Outcome.COMPLETED
        elif kind == MessageType.STOP:
            self.state, self.outcome = DeviceState.IDLE, Outcome.STOPPED
        executed = self.n_events if self.ending == "complete" and \
            self.outcome == Outcome.COMPLETED else 0
        status = BriefStatus(frame.type, self.state, self.outcome, Flag(0),
                             4096 - self.received, self.received, executed, 0)
        return encode_frame(MessageType.ACK, frame.seq, status.pack())

    def write(self, data):
        if self.lost:
            raise PortLost(5, "Input/output error")
        return super().write(data)

    def read(self, size=1):
        if self.lost:
            time.sleep(0.01)
            raise PortLost(5, "Input/output error")
        return super().read(size)

    def close(self):
        if self.lost:
            raise PortLost(9, "Bad file descriptor")


def test_a_complete_run(hand):
    device = FakeDevice("complete")
    result = send(SMALL, device, hand=hand, **OPTIONS)
    assert result.outcome is Outcome.COMPLETED and result.executed == 2
    assert "STOP" not in device.requests


def test_completed_with_fewer_events_executed_than_sent_is_an_error(hand):
    device = FakeDevice("short")
    with pytest.raises(RunFailed, match="COMPLETED after 0 of the 2 events") as failure:
        send(SMALL, device, hand=hand, **OPTIONS)
    assert failure.value.result.executed == 0


def test_a_device_stuck_running_is_stopped_at_the_deadline(hand, monkeypatch):
    monkeypatch.setattr(controller_module, "RUN_MARGIN", 0.5)
    device = FakeDevice("stuck")
    started = time.monotonic()
    with pytest.raises(LinkError, match="still reports RUNNING.*STOP sent and acknowledged"):
        send(SMALL, device, hand=hand, **OPTIONS)
    deadline = controller_module.run_deadline(0.2)
    assert deadline == pytest.approx(0.72)
    assert deadline <= time.monotonic() - started < deadline + 5.0
    assert device.requests[-1] == "STOP" and device.outcome is Outcome.STOPPED


def test_a_port_lost_mid_run_is_a_link_error_after_a_try_to_stop(hand):
    device = FakeDevice("unplugged")
    started = time.monotonic()
    with pytest.raises(LinkError, match="the serial port failed: .*Input/output error") as error:
        send(SMALL, device, hand=hand, **OPTIONS)
    assert isinstance(error.value.__cause__, OSError)
    assert time.monotonic() - started < 5.0  # no waiting out every retransmission
    assert device.requests[-1] == "START"  # STOP was tried, but nothing could be written


def test_a_port_lost_before_the_handshake_ends_it_at_once(hand):
    device = FakeDevice("complete")
    device.lost = True
    started = time.monotonic()
    with pytest.raises(LinkError, match="the serial port failed"):
        send(SMALL, device, hand=hand, **OPTIONS)
    assert time.monotonic() - started < 1.5  # not hello_timeout's retries
