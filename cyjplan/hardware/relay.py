"""A fault-injecting relay between a host and a serial device (for link tests).

:class:`FaultyRelay` opens the device's port (a pty of the simulator, say), makes a new pty
for the host, and copies bytes both ways, dropping or corrupting each byte with the given
probabilities from a seeded generator: the same seed gives the same faults for the same
traffic. It can also be :meth:`cut` (nothing passes, as if the cable were pulled).
"""

from __future__ import annotations

import os
import random
import select
import threading
import tty
from dataclasses import dataclass

from ..exceptions import InvalidInput


@dataclass
class RelayStats:
    """Bytes per direction: passed, dropped, corrupted (``to_device``, ``to_host``)."""

    to_device: int = 0
    to_host: int = 0
    dropped_to_device: int = 0
    dropped_to_host: int = 0
    corrupted_to_device: int = 0
    corrupted_to_host: int = 0

    @property
    def faults(self) -> int:
        """Bytes dropped or corrupted, both directions."""
        return (self.dropped_to_device + self.dropped_to_host + self.corrupted_to_device
                + self.corrupted_to_host)


class FaultyRelay:
    """Relay bytes between a new host-side pty and ``device_port``, with faults.

    Args:
        device_port: Path of the device's serial port or pty.
        drop: Probability that a byte is dropped, per byte and direction.
        corrupt: Probability that a byte is replaced by a different random byte.
        seed: Seed of the fault generator.

    Attributes:
        port: Path of the pty the host should open.
        stats: Counters.
    """

    def __init__(self, device_port: str, *, drop: float = 0.005, corrupt: float = 0.005,
                 seed: int = 0):
        if not (0.0 <= drop <= 1.0 and 0.0 <= corrupt <= 1.0 and drop + corrupt <= 1.0):
            raise InvalidInput(f"drop {drop} and corrupt {corrupt} must be probabilities")
        self.drop = drop
        self.corrupt = corrupt
        self.stats = RelayStats()
        self._random = random.Random(seed)
        self._device = os.open(device_port, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        tty.setraw(self._device)
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        os.set_blocking(self._master, False)
        self.port = os.ttyname(self._slave)
        self._cut = threading.Event()
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="cyjplan-relay", daemon=True)
        self._thread.start()

    def cut(self, on: bool = True) -> None:
        """Stop (or resume) passing bytes in both directions."""
        if on:
            self._cut.set()
        else:
            self._cut.clear()

    def _mangle(self, data: bytes, to_device: bool) -> bytes:
        out = bytearray()
        for byte in data:
            roll = self._random.random()
            if roll < self.drop:
                if to_device:
                    self.stats.dropped_to_device += 1
                else:
                    self.stats.dropped_to_host += 1
                continue
            if roll < self.drop + self.corrupt:
                byte ^= self._random.randrange(1, 256)
                if to_device:
                    self.stats.corrupted_to_device += 1
                else:
                    self.stats.corrupted_to_host += 1
            out.append(byte)
        if to_device:
            self.stats.to_device += len(data)
        else:
            self.stats.to_host += len(data)
        return bytes(out)

    def _loop(self) -> None:
        pending = {self._device: bytearray(), self._master: bytearray()}
        while not self._closed.is_set():
            writers = [fd for fd, buffer in pending.items() if buffer]
            try:
                readable, writable, _ = select.select([self._master, self._device], writers,
                                                      [], 0.05)
            except (OSError, ValueError):
                return
            for fd in readable:
                try:
                    data = os.read(fd, 4096)
                except (BlockingIOError, OSError):  # EIO: the host side is closed right now
                    continue
                if self._cut.is_set() or not data:
                    continue
                to_device = fd == self._master
                target = self._device if to_device else self._master
                pending[target] += self._mangle(data, to_device)
            for fd in writable:
                try:
                    written = os.write(fd, pending[fd])
                except (BlockingIOError, OSError):
                    continue
                del pending[fd][:written]

    def close(self) -> None:
        """Stop relaying and close both ends."""
        self._closed.set()
        self._thread.join(timeout=1.0)
        for fd in (self._device, self._master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass

    def __enter__(self) -> FaultyRelay:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
