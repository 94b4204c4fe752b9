r"""The firmware's safety limits, derived from the actuator models, and their C header.

The device checks these on its own, whatever the host sends (docs/protocol.md, section 6.2):

- **Motor travel** by dead reckoning at the module's speed (1.167 mm/s): an integer number of
  nanometres per 1 ms tick. The window is the 20 mm stroke widened by
  :data:`TRAVEL_MARGIN` on each side, so that millisecond rounding of a valid schedule never
  trips it.
- **SMA heat.** The lumped thermal model of :mod:`cyjplan.actuators.sma`,
  :math:`m c \dot T = u I^2 R - h A (T - T_{amb})`, in units of full-power heating time:
  with :math:`H = (T - T_{amb})\, m c / (I^2 R)` [s] it is

  .. math::

      \dot H = u - H / \tau, \qquad \tau = m c / (h A),

  which the firmware integrates each millisecond in fixed point (:math:`H` in 1/256 ms,
  :math:`H \mathrel{-}= (H K) \gg 24` with :math:`K = \mathrm{round}(2^{24} / \tau)`). The relay
  locks out when the wire would reach :data:`TRIP_TEMPERATURE` and is released when it has
  cooled below :math:`M_f` (fully martensite). :func:`simulate_heat` is the same integer
  arithmetic in Python, for tests and for predicting a lockout.
- **SMA on-time budget** (:func:`simulate_budget`): a leaky bucket of relay-on time that
  leaks at the duty :math:`d_s` holding the wire at its safe temperature (130 degC) and faults
  when it holds the heat :math:`H_s = d_s \tau` of that temperature. While the model keeps
  the wire at or below 130 degC, :math:`\dot H = u - H/\tau \ge u - d_s`, so the bucket
  never holds more than :math:`H`: no schedule the validator accepts can exhaust it. It
  bounds the long-run duty at :math:`d_s` where the heat lockout (135 degC, released at 62
  degC) would let a wire cycle or sit above 130 degC. A fault forces a cool-down: no ``ON``
  until the bucket has emptied (:math:`H_s / d_s = \tau`, 6.4 s).
- **Motor forward drive** (:func:`drive_limits`, per motor): forward drive beyond the last
  position the host declared (SET_POSITIONS; 0 at power-on) may reach the tendon's usable
  stroke (its joints all at their flexion stops) plus the stretch that carries the overload
  tension (60.17 N / 35 kN/m = 1.72 mm): beyond it the tendon is certainly overloaded. One
  continuous forward drive may last at most the time that travel takes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..actuators.motor import MotorParams
from ..actuators.sma import SmaParams, hold_duty
from ..exceptions import InvalidInput

if TYPE_CHECKING:
    from ..hand import Hand

TRAVEL_MARGIN = 0.1e-3
"""Slack of the travel window beyond the stroke, each side, in [m]."""

TRIP_MARGIN = 5.0
"""How far above the planner's maximum safe wire temperature the device trips, in [K]."""

HEAT_SCALE = 256
"""Fixed-point units of the heat estimate per millisecond."""

BUDGET_SCALE = 4096
"""Fixed-point units of the SMA on-time budget per millisecond (its leak is a duty: finer)."""


@dataclass(frozen=True)
class DeviceLimits:
    r"""Integer limits compiled into the firmware (``firmware/cyj_hand0/limits.h``).

    Attributes:
        motor_speed_nm_per_ms: Dead-reckoning speed, in [nm/ms].
        travel_min_nm: Lower end of the travel window, in [nm].
        travel_max_nm: Upper end of the travel window, in [nm].
        sma_tau_ms: Thermal time constant, in [ms].
        sma_decay_k: :math:`K = \mathrm{round}(2^{24} / \tau)`.
        sma_trip_heat: Trip level of :math:`H`, in [1/256 ms].
        sma_release_heat: Release level of :math:`H`, in [1/256 ms].
        trip_temperature: Wire temperature at the trip level, in [degC].
        release_temperature: Wire temperature at the release level, in [degC].
        sma_budget_refill: Leak of the on-time budget per tick, in [1/4096 ms]: the duty that
            holds the wire at its safe temperature, rounded up.
        sma_budget: The budget, in [1/4096 ms]: the heat of the wire at its safe temperature.
    """

    motor_speed_nm_per_ms: int
    travel_min_nm: int
    travel_max_nm: int
    sma_tau_ms: int
    sma_decay_k: int
    sma_trip_heat: int
    sma_release_heat: int
    trip_temperature: float
    release_temperature: float
    sma_budget_refill: int
    sma_budget: int

    @property
    def trip_heat_ms(self) -> int:
        """Trip level in whole [ms] of full-power heating (as HELLO_ACK reports it)."""
        return self.sma_trip_heat // HEAT_SCALE

    @property
    def release_heat_ms(self) -> int:
        """Release level in whole [ms]."""
        return self.sma_release_heat // HEAT_SCALE


def device_limits(motor: MotorParams | None = None, sma: SmaParams | None = None) -> DeviceLimits:
    """The firmware's limits for these actuator parameters (defaults: the hand's modules).

    Raises:
        InvalidInput: A limit that does not fit the firmware's integer arithmetic.
    """
    motor = motor or MotorParams()
    sma = sma or SmaParams()
    speed = round(motor.speed * 1e6)  # [m/s] -> [nm/ms]
    tau_ms = round(sma.time_constant * 1e3)
    decay_k = round(2**24 / tau_ms)
    seconds_per_kelvin = sma.heat_capacity / sma.heating_power  # H [s] per K of rise
    trip_temperature = sma.max_safe_temperature + TRIP_MARGIN
    release_temperature = sma.martensite_finish
    trip = round((trip_temperature - sma.ambient_temperature) * seconds_per_kelvin * 1e3
                 * HEAT_SCALE)
    release = round((release_temperature - sma.ambient_temperature) * seconds_per_kelvin
                    * 1e3 * HEAT_SCALE)
    budget = round((sma.max_safe_temperature - sma.ambient_temperature) * seconds_per_kelvin
                   * 1e3 * BUDGET_SCALE)
    limits = DeviceLimits(
        motor_speed_nm_per_ms=speed,
        travel_min_nm=-round(TRAVEL_MARGIN * 1e9),
        travel_max_nm=round((motor.stroke + TRAVEL_MARGIN) * 1e9),
        sma_tau_ms=tau_ms,
        sma_decay_k=decay_k,
        sma_trip_heat=trip,
        sma_release_heat=release,
        trip_temperature=trip_temperature,
        release_temperature=release_temperature,
        sma_budget_refill=math.ceil(BUDGET_SCALE * hold_duty(sma, sma.max_safe_temperature)),
        sma_budget=budget,
    )
    if (trip + HEAT_SCALE) * decay_k >= 2**32:
        raise InvalidInput(f"SMA heat {trip} x K {decay_k} overflows the firmware's 32 bits")
    if budget + BUDGET_SCALE >= 2**32:
        raise InvalidInput(f"SMA budget {budget} overflows the firmware's 32 bits")
    if not 0 < release < trip or not 0 < speed < 2**16 or tau_ms >= 2**16:
        raise InvalidInput(f"device limits out of the firmware's ranges: {limits}")
    if max(abs(limits.travel_min_nm), limits.travel_max_nm) // 1000 >= 2**15:
        raise InvalidInput("the travel window does not fit the protocol's i16 micrometres")
    return limits


def simulate_heat(limits: DeviceLimits, relay: list[bool] | tuple[bool, ...],
                  heat: int = 0) -> list[int]:
    """The firmware's heat estimate, tick by tick, for a relay waveform.

    Args:
        limits: The device limits.
        relay: Relay state during each millisecond.
        heat: Initial :math:`H`, in [1/256 ms].

    Returns:
        :math:`H` after each millisecond, in [1/256 ms] (the value the tick compares with the
        trip level).
    """
    out = []
    for high in relay:
        if high:
            heat += HEAT_SCALE
        heat -= (heat * limits.sma_decay_k) >> 24
        out.append(heat)
    return out


@dataclass(frozen=True)
class DriveLimits:
    """Per-motor forward-drive limits compiled into the firmware, motor order.

    Attributes:
        names: The motor channels.
        advance_max_nm: Forward travel beyond the last declared position at which the
            firmware faults, in [nm].
        run_max_ms: Longest continuous forward drive, in [ms] (``advance_max_nm`` at the
            dead-reckoning speed, rounded up).
    """

    names: tuple[str, ...]
    advance_max_nm: tuple[int, ...]
    run_max_ms: tuple[int, ...]


def drive_limits(hand: Hand | None = None, motor: MotorParams | None = None) -> DriveLimits:
    """The firmware's forward-drive limits for this hand (default: the CYJ Hand-0).

    Each motor may pull its tendon through the usable stroke (``zero_length -
    min_length``: every joint it crosses at its flexion stop) plus the stretch at which the
    tendon carries the motor's overload tension; one continuous forward drive may last as
    long as that travel takes.

    Raises:
        InvalidInput: A limit that does not fit the firmware's integers.
    """
    from ..hand import load_hand

    motor = motor or MotorParams()
    actuation = (hand if hand is not None else load_hand()).actuation
    speed = round(motor.speed * 1e6)  # [nm/ms], as the dead reckoning
    stretch = motor.overload_tension / actuation.tendon_stiffness
    records = [r for r in actuation.channels if r.kind == "motor"]
    advance = tuple(round((r.usable_stroke + stretch) * 1e9) for r in records)
    run = tuple(math.ceil(a / speed) for a in advance)
    if not all(0 < a < 2**31 for a in advance) or not all(r < 2**16 for r in run):
        raise InvalidInput(f"forward-drive limits out of the firmware's ranges: {advance}")
    return DriveLimits(tuple(r.name for r in records), advance, run)


def simulate_budget(limits: DeviceLimits, relay: list[bool] | tuple[bool, ...],
                    budget: int = 0) -> list[int]:
    """The firmware's SMA on-time budget, tick by tick, for a relay waveform.

    Args:
        limits: The device limits.
        relay: Relay state during each millisecond.
        budget: Initial content of the bucket, in [1/4096 ms].

    Returns:
        The bucket after each millisecond, in [1/4096 ms] (the firmware faults when it reaches
        ``limits.sma_budget``).
    """
    out = []
    for high in relay:
        if high:
            budget += BUDGET_SCALE
        budget = max(budget - limits.sma_budget_refill, 0)
        out.append(budget)
    return out


def _drive_lines(drive: DriveLimits) -> list[str]:
    rows = [f"    {a}L, /* {name} */ \\" for name, a in zip(drive.names, drive.advance_max_nm,
                                                          strict=True)]
    return [
        "/* motor forward drive, motor order: fault beyond the declared position + ADVANCE_MAX",
        " * [nm] (usable stroke + overload stretch), or after RUN_MAX [ms] of continuous forward",
        " * drive (ADVANCE_MAX at the dead-reckoning speed) */",
        "#define CYJ_MOTOR_ADVANCE_MAX_NM { \\",
        *rows,
        "}",
        "#define CYJ_MOTOR_RUN_MAX_MS {" + ", ".join(f"{r}U" for r in drive.run_max_ms) + "}",
    ]


def limits_header(limits: DeviceLimits, drive: DriveLimits) -> str:
    """The text of ``firmware/cyj_hand0/limits.h``."""
    return "\n".join([
        "/* Generated by `python -m cyjplan.hardware.generate` from cyjplan.actuators",
        " * (MotorParams, SmaParams) and the hand's tendons through",
        " * cyjplan.hardware.limits.device_limits and drive_limits.",
        " * Do not edit: regenerate. `--check` proves this file is up to date. */",
        "#ifndef CYJ_LIMITS_H",
        "#define CYJ_LIMITS_H",
        "",
        "/* motor dead reckoning and travel window */",
        f"#define CYJ_MOTOR_SPEED_NM_PER_MS {limits.motor_speed_nm_per_ms}L",
        f"#define CYJ_TRAVEL_MIN_NM ({limits.travel_min_nm}L)",
        f"#define CYJ_TRAVEL_MAX_NM {limits.travel_max_nm}L",
        "",
        "/* SMA heat estimate H [1/256 ms of full-power heating]: H += 256 while on,",
        f" * H -= (H * K) >> 24 each ms; trip at {limits.trip_temperature:.0f} degC, release "
        f"below {limits.release_temperature:.0f} degC */",
        f"#define CYJ_SMA_TAU_MS {limits.sma_tau_ms}",
        f"#define CYJ_SMA_DECAY_K {limits.sma_decay_k}UL",
        f"#define CYJ_SMA_TRIP_HEAT {limits.sma_trip_heat}UL",
        f"#define CYJ_SMA_RELEASE_HEAT {limits.sma_release_heat}UL",
        "",
        "/* SMA on-time budget [1/4096 ms]: B += 4096 while on, B -= REFILL each ms (floor 0);",
        " * fault at B >= BUDGET (the heat at the safe temperature), then no ON until B = 0 */",
        f"#define CYJ_SMA_BUDGET_REFILL {limits.sma_budget_refill}UL",
        f"#define CYJ_SMA_BUDGET {limits.sma_budget}UL",
        "",
        *_drive_lines(drive),
        "",
        "#endif",
        "",
    ])
