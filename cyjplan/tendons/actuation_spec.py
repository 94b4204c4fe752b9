r"""The actuation side of the hand, read from ``robots/cyj_hand0/actuation.toml``.

:func:`load_actuation_spec` reads the file beside ``hand.toml`` into an
:class:`ActuationSpec`: the routing designs (hole positions in [mm] at the file's edge,
:class:`~cyjplan.tendons.routing.JointRouting` in [m] here), the 32 :class:`Channel` records
(which joints each tendon crosses with which design; stroke and tension limit from its
module and the tendon), the return :class:`Spring` records, the tendon's stiffness and
breaking pull, the motor and SMA module parameters, the Arduino pin map (:class:`PinSpec`)
and the SMA relays' PWM period. Nothing is read at import time: the default spec is read on
the first call of :func:`default_actuation_spec`, once.

Everything here is SI: [m], [rad], [N], [N/m], [s].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal, TypeVar

from ..actuators.defaults import motor_fields, read_actuation_file, sma_fields
from ..actuators.motor import MotorParams
from ..actuators.sma_params import SmaParams
from ..exceptions import InvalidInput, ModelError, UnknownName
from ..model.spec import JOINT_NAMES, load_spec
from ..units import MM, STANDARD_GRAVITY
from .crossings import Crossing, TendonTables
from .routing import JointRouting

Kind = Literal["motor", "sma"]
Key = TypeVar("Key")
Value = TypeVar("Value")


class LazyMapping(Mapping[Key, Value]):
    """A read-only mapping built by ``load()`` when first used (so nothing is read at import).

    Args:
        load: Returns the mapping; called once.
    """

    def __init__(self, load: Callable[[], Mapping[Key, Value]]):
        self._load = lru_cache(maxsize=1)(load)

    def __getitem__(self, key: Key) -> Value:
        return self._load()[key]

    def __iter__(self) -> Iterator[Key]:
        return iter(self._load())

    def __len__(self) -> int:
        return len(self._load())

    def __repr__(self) -> str:
        return repr(dict(self._load()))


@lru_cache(maxsize=1)
def joint_ranges() -> Mapping[str, tuple[float, float]]:
    """Joint ranges ``(lower, upper)`` in [rad] of ``hand.toml``, by joint name (read once).

    Raises:
        ModelError: The spec's joints are not the 21 the channels route across.
    """
    spec = load_spec()
    ranges = {joint.name: (joint.lower, joint.upper) for joint in spec.joints}
    if set(ranges) != set(JOINT_NAMES):
        raise ModelError(
            f"the hand spec's joints {sorted(ranges)} are not the 21 the channel map routes "
            f"across: {sorted(JOINT_NAMES)}"
        )
    return MappingProxyType({name: ranges[name] for name in JOINT_NAMES})


@dataclass(frozen=True)
class Channel:
    """One actuator channel: an actuator, its tendon and where the tendon crosses joints.

    Attributes:
        name: Channel name, e.g. ``"index_flex_middle"``.
        kind: ``"motor"`` (lead-screw module) or ``"sma"`` (SMA module).
        crossings: ``(joint name, routing)`` for every joint the tendon crosses.
        stroke: Actuator stroke, in [m].
        max_tension: Largest tension the actuator may apply, in [N].
        min_tension: Smallest tension (tendons only pull), in [N].
    """

    name: str
    kind: Kind
    crossings: tuple[Crossing, ...]
    stroke: float
    max_tension: float
    min_tension: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("motor", "sma"):
            raise InvalidInput(
                f"channel {self.name}: kind must be 'motor' or 'sma', got {self.kind!r}"
            )
        if not self.crossings:
            raise InvalidInput(f"channel {self.name} crosses no joint")
        joints = [joint for joint, _ in self.crossings]
        for joint in joints:
            if joint not in JOINT_NAMES:
                raise UnknownName("joint", joint, JOINT_NAMES)
        if len(set(joints)) != len(joints):
            raise InvalidInput(f"channel {self.name} crosses a joint twice: {joints}")
        if not (math.isfinite(self.stroke) and self.stroke > 0.0):
            raise InvalidInput(f"channel {self.name}: stroke must be > 0 [m], got {self.stroke}")
        if not (0.0 <= self.min_tension <= self.max_tension < math.inf):
            raise InvalidInput(
                f"channel {self.name}: need 0 <= min_tension <= max_tension < inf [N], got "
                f"{self.min_tension}, {self.max_tension}"
            )

    @property
    def joints(self) -> tuple[str, ...]:
        """Names of the joints the tendon crosses."""
        return tuple(joint for joint, _ in self.crossings)

    def travel(self) -> float:
        """Length change over the full ranges of its joints (:func:`joint_ranges`), in [m].

        Each crossing's length is monotonic over its joint's range, so the channel's
        largest length change is the sum of the crossings' travels.
        """
        ranges = joint_ranges()
        return sum(routing.travel(*ranges[joint]) for joint, routing in self.crossings)


@dataclass(frozen=True)
class Spring:
    """A passive return spring: a tendon tied to a spring instead of an actuator.

    Attributes:
        name: Spring name, e.g. ``"index_dip_spring"``.
        crossings: ``(joint name, routing)`` for every joint the spring crosses.
        stiffness: Spring rate :math:`k`, in [N/m].
        preload: Tension at the open hand (all joint angles zero), in [N].
    """

    name: str
    crossings: tuple[Crossing, ...]
    stiffness: float
    preload: float

    def __post_init__(self) -> None:
        for joint, _ in self.crossings:
            if joint not in JOINT_NAMES:
                raise UnknownName("joint", joint, JOINT_NAMES)
        if not self.crossings:
            raise InvalidInput(f"spring {self.name} crosses no joint")
        if not (math.isfinite(self.stiffness) and self.stiffness >= 0.0):
            raise InvalidInput(f"spring {self.name}: stiffness must be >= 0 [N/m]")
        if not (math.isfinite(self.preload) and self.preload >= 0.0):
            raise InvalidInput(f"spring {self.name}: preload must be >= 0 [N]")

    @property
    def joints(self) -> tuple[str, ...]:
        """Names of the joints the spring crosses."""
        return tuple(joint for joint, _ in self.crossings)


@dataclass(frozen=True)
class PinSpec:
    """The Arduino Mega 2560 pins of the channels (``[pins]`` of ``actuation.toml``).

    Attributes:
        motor_first: Forward pin of motor 0; motor ``k`` uses ``motor_first + 2k`` (fwd) and
            ``motor_first + 2k + 1`` (rev).
        sma: Relay pins of the SMA channels, in channel order (A0 = 54).
        reserved: ``{pin: what it is for}``: pins no channel may use.
    """

    motor_first: int
    sma: tuple[int, ...]
    reserved: Mapping[int, str]

    def pin_map(self, channels: tuple[Channel, ...]) -> Mapping[str, Mapping[str, int]]:
        """``{channel: pins}`` in channel order: ``{"fwd", "rev"}`` or ``{"relay"}``.

        Raises:
            ModelError: More SMA channels than relay pins.
        """
        out: dict[str, Mapping[str, int]] = {}
        motor = sma = 0
        for channel in channels:
            if channel.kind == "motor":
                first = self.motor_first + 2 * motor
                pins = {"fwd": first, "rev": first + 1}
                motor += 1
            else:
                if sma >= len(self.sma):
                    raise ModelError(f"no relay pin for SMA channel {channel.name}")
                pins = {"relay": self.sma[sma]}
                sma += 1
            out[channel.name] = MappingProxyType(pins)
        return MappingProxyType(out)


@dataclass(frozen=True)
class ActuationSpec:
    """Everything on the actuator side of the hand, in SI (module docstring).

    Attributes:
        routing: ``{design name: routing}`` (``[routing]``).
        channels: The 32 channels, 15 motors then 17 SMAs (``[channels]``).
        springs: The return springs (``[springs]``, ``[spring_types]``).
        tendon_stiffness: Axial stiffness of a tendon between actuator and hand, in [N/m].
        tendon_breaking_tension: The tendon's nominal breaking pull, in [N].
        motor: The motor module (``[motor]``).
        sma: The SMA module (``[sma]``).
        pins: The Arduino pin assignment (``[pins]``).
        pwm_period: The SMA relays' PWM period, in [s] (``[relay]``).
        source: The file read, if any.
    """

    routing: Mapping[str, JointRouting]
    channels: tuple[Channel, ...]
    springs: tuple[Spring, ...]
    tendon_stiffness: float
    tendon_breaking_tension: float
    motor: MotorParams
    sma: SmaParams
    pins: PinSpec
    pwm_period: float
    source: Path | None = None

    @cached_property
    def channel_names(self) -> tuple[str, ...]:
        """Names of :attr:`channels`, in order."""
        return tuple(c.name for c in self.channels)

    def channel(self, name: str) -> Channel:
        """The channel called ``name``; :class:`UnknownName` lists the valid ones."""
        for record in self.channels:
            if record.name == name:
                return record
        raise UnknownName("channel", name, self.channel_names)

    @cached_property
    def pin_map(self) -> Mapping[str, Mapping[str, int]]:
        """``{channel: pins}`` (:meth:`PinSpec.pin_map`)."""
        return self.pins.pin_map(self.channels)

    @cached_property
    def tables(self) -> TendonTables:
        """The vectorised crossing tables of the channels and springs (:data:`JOINT_NAMES`)."""
        return TendonTables(
            [c.crossings for c in self.channels],
            [s.crossings for s in self.springs],
            [s.stiffness for s in self.springs],
            [s.preload for s in self.springs],
        )


def _routing(raw: Mapping[str, Any]) -> dict[str, JointRouting]:
    out: dict[str, JointRouting] = {}
    for name, entry in raw.items():
        if "holes_mm" in entry:
            r1, d1, r2, d2 = entry["holes_mm"]
            out[name] = JointRouting.from_holes(r1 * MM, d1 * MM, r2 * MM, d2 * MM, entry["side"])
        else:
            source, factor = entry["scale_of"]
            if source not in out:
                raise ModelError(f"routing {name!r} scales {source!r}, not listed before it")
            out[name] = out[source].scaled(factor)
    return out


def _crossings(name: str, raw: Mapping[str, str], routing: Mapping[str, JointRouting]
               ) -> tuple[Crossing, ...]:
    for design in raw.values():
        if design not in routing:
            raise UnknownName("routing design", design, tuple(routing))
    return tuple((joint, routing[design]) for joint, design in raw.items())


def _channels(raw: Mapping[str, Any], routing: Mapping[str, JointRouting], motor: MotorParams,
              sma: SmaParams, breaking: float) -> tuple[Channel, ...]:
    out = []
    for name, entry in raw.items():
        kind = entry["kind"]
        stroke, limit = (motor.stroke, motor.overload_tension) if kind == "motor" else (
            sma.stroke, sma.max_force)
        out.append(Channel(name, kind, _crossings(name, entry["crossings"], routing),
                           stroke=stroke, max_tension=min(limit, breaking)))
    return tuple(out)


def _springs(raw: Mapping[str, Any], types: Mapping[str, Any],
             routing: Mapping[str, JointRouting]) -> tuple[Spring, ...]:
    out = []
    for name, entry in raw.items():
        if entry["type"] not in types:
            raise UnknownName("spring type", entry["type"], tuple(types))
        law = types[entry["type"]]
        out.append(Spring(name, _crossings(name, entry["crossings"], routing),
                          law["stiffness_n_per_m"], law["preload_n"]))
    return tuple(out)


def load_actuation_spec(path: str | Path | None = None) -> ActuationSpec:
    """Read an ``actuation.toml`` (default: ``robots/cyj_hand0/actuation.toml``).

    Returns:
        The spec in SI units.

    Raises:
        ModelError: The file is missing, not TOML, or lacks a table or key.
        UnknownName: A channel or spring names an unknown joint or routing design.
    """
    raw = read_actuation_file(Path(path) if path is not None else None)
    try:
        motor = MotorParams(**motor_fields(raw["motor"]))
        sma = SmaParams(**sma_fields(raw["sma"]))
        breaking = raw["tendon"]["breaking_kgf"] * STANDARD_GRAVITY
        routing = _routing(raw["routing"])
        pins = raw["pins"]
        return ActuationSpec(
            routing=MappingProxyType(routing),
            channels=_channels(raw["channels"], routing, motor, sma, breaking),
            springs=_springs(raw["springs"], raw["spring_types"], routing),
            tendon_stiffness=float(raw["tendon"]["stiffness_n_per_m"]),
            tendon_breaking_tension=breaking,
            motor=motor,
            sma=sma,
            pins=PinSpec(int(pins["motor_first"]), tuple(int(p) for p in pins["sma"]),
                         MappingProxyType({int(k): str(v) for k, v in pins["reserved"].items()})),
            pwm_period=float(raw["relay"]["pwm_period_s"]),
            source=Path(path) if path is not None else None,
        )
    except UnknownName:
        raise
    except KeyError as e:
        raise ModelError(f"actuation spec lacks {e}") from e


@lru_cache(maxsize=1)
def default_actuation_spec() -> ActuationSpec:
    """The CYJ Hand-0's :class:`ActuationSpec`, read on the first call."""
    return load_actuation_spec()
