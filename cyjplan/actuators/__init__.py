"""Actuator models: the lead-screw motor module and the SMA module.

Pure parameter dataclasses and step / simulate functions, shared by the planner, the
PWM schedule compiler and the MuJoCo validation. No plotting or simulation backend is
imported here (see :mod:`cyjplan.actuators.plots`).
"""

from .motor import (
    FINGERTIP_HELD_FORCE,
    FINGERTIP_OVERLOAD_FORCE,
    OVERLOAD_CALIBRATION_POSTURE,
    MotorParams,
    MotorState,
    MotorTrajectory,
    motor_step,
    simulate_motor,
)
from .sma import (
    SmaParams,
    SmaState,
    SmaTrajectory,
    cooling_time,
    full_stroke_time,
    heating_time,
    hold_duty,
    initial_state,
    martensite_fraction,
    max_on_time,
    max_tension,
    release_time,
    simulate_sma,
    sma_step,
    steady_state_temperature,
    stroke,
)

__all__ = [
    "FINGERTIP_HELD_FORCE",
    "FINGERTIP_OVERLOAD_FORCE",
    "OVERLOAD_CALIBRATION_POSTURE",
    "OVERLOAD_TENSION",
    "MotorParams",
    "MotorState",
    "MotorTrajectory",
    "SmaParams",
    "SmaState",
    "SmaTrajectory",
    "cooling_time",
    "full_stroke_time",
    "heating_time",
    "hold_duty",
    "initial_state",
    "martensite_fraction",
    "max_on_time",
    "max_tension",
    "motor_step",
    "release_time",
    "simulate_motor",
    "simulate_sma",
    "sma_step",
    "steady_state_temperature",
    "stroke",
]


def __getattr__(name: str) -> float:
    """``OVERLOAD_TENSION`` (:mod:`.motor`), read from the data file when asked."""
    if name == "OVERLOAD_TENSION":
        from . import motor

        return motor.OVERLOAD_TENSION
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
