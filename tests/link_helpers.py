"""A test double of the device's serial port: answers scripted per request."""

import threading

from cyjplan.hardware.frames import FrameDecoder
from cyjplan.hardware.messages import MessageType


class ScriptedPort:
    """A port whose 'device' answers each sequenced frame through ``script(frame, n)``, where
    n counts the transmissions of that (type, seq); it returns the frames to send back."""

    def __init__(self, script):
        self.script = script
        self.decoder = FrameDecoder()
        self.inbox = bytearray()
        self.lock = threading.Condition()
        self.seen = {}
        self.heartbeats = 0
        self.closed = False

    def write(self, data):
        for frame in self.decoder.feed(data):
            if frame.type == MessageType.HEARTBEAT:
                self.heartbeats += 1
                continue
            key = (frame.type, frame.seq)
            self.seen[key] = self.seen.get(key, 0) + 1
            with self.lock:
                for answer in self.script(frame, self.seen[key]):
                    self.inbox += answer
                self.lock.notify_all()
        return len(data)

    def read(self, size=1):
        with self.lock:
            if not self.inbox:
                self.lock.wait(0.01)
            data = bytes(self.inbox[:size])
            del self.inbox[:size]
        return data

    @property
    def in_waiting(self):
        return len(self.inbox)

    def close(self):
        self.closed = True
