"""PNG figures of the actuator models (matplotlib is imported only inside the functions).

:func:`plot_actuators` draws, on one page: the motor module's tendon retraction under
a forward / stop / reverse command sequence; the SMA module's temperature, martensite
fraction and stroke under a relay PWM schedule (heat at full power, hold by PWM, switch
off); and the SMA's martensite fraction against temperature, the hysteresis loop.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .motor import MotorParams, simulate_motor
from .sma import SmaParams, full_stroke_time, hold_duty, simulate_sma


def relay_schedule(
    params: SmaParams, dt: float, hold_temperature: float = 110.0, period: float = 0.2
) -> np.ndarray:
    """A demonstration relay schedule: full power, PWM hold, then off.

    Args:
        params: The SMA module's parameters.
        dt: Time step, in [s]; the relay switches on step boundaries.
        hold_temperature: Temperature the PWM phase holds, in [degC].
        period: Relay PWM period, in [s].

    Returns:
        Relay state (0 or 1) per step.
    """
    heat = int(np.ceil(1.1 * full_stroke_time(params) / dt))
    per_period = max(int(round(period / dt)), 1)
    on = int(round(hold_duty(params, hold_temperature) * per_period))
    hold_steps = int(4.0 / dt)
    hold = (np.arange(hold_steps) % per_period < on).astype(float)
    off = np.zeros(int(3.0 * params.time_constant / dt))
    return np.concatenate([np.ones(heat), hold, off])


def plot_actuators(
    path: str | Path,
    motor: MotorParams | None = None,
    sma: SmaParams | None = None,
    dt: float = 0.01,
) -> Path:
    """Write a PNG of the motor and SMA models.

    Args:
        path: Output file (PNG).
        motor: Motor module parameters (default :class:`MotorParams`).
        sma: SMA module parameters (default :class:`SmaParams`).
        dt: Simulation step, in [s].

    Returns:
        The path written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    motor = motor or MotorParams()
    sma = sma or SmaParams()
    commands = np.r_[np.ones(int(20 / dt)), np.zeros(int(5 / dt)), -np.ones(int(10 / dt))]
    motor_run = simulate_motor(motor, commands.astype(int), dt)
    sma_run = simulate_sma(sma, relay_schedule(sma, dt), dt)

    figure, axes = plt.subplots(2, 2, figsize=(11, 7.5), constrained_layout=True)
    _motor_panel(axes[0, 0], motor, motor_run)
    _temperature_panel(axes[0, 1], sma, sma_run)
    _stroke_panel(axes[1, 0], sma, sma_run)
    _hysteresis_panel(axes[1, 1], sma, sma_run)
    output = Path(path)
    figure.savefig(output, dpi=110)
    plt.close(figure)
    return output


def _motor_panel(ax: Any, motor: MotorParams, run: Any) -> None:
    """Tendon retraction under forward, stop, reverse; the stroke dashed."""
    ax.plot(run.time, 1e3 * run.position, color="tab:blue")
    ax.axhline(1e3 * motor.stroke, color="grey", ls="--", lw=0.8)
    ax.set(
        title=f"Motor module: {1e3 * motor.speed:.2f} mm/s, self-locking at stop",
        xlabel="time [s]",
        ylabel="tendon retraction [mm]",
    )


def _temperature_panel(ax: Any, sma: SmaParams, run: Any) -> None:
    """Wire temperature under the relay, with the transformation and safety temperatures."""
    ax.plot(run.time, run.temperature, color="tab:red", label="wire")
    for value, label in (
        (sma.austenite_finish, "Af"),
        (sma.austenite_start, "As"),
        (sma.martensite_start, "Ms"),
        (sma.martensite_finish, "Mf"),
    ):
        ax.axhline(value, color="grey", lw=0.6, ls=":")
        ax.text(run.time[-1], value, f" {label}", va="center", fontsize=8)
    ax.axhline(sma.max_safe_temperature, color="black", lw=0.8, ls="--", label="safe limit")
    ax.fill_between(
        run.time,
        0.0,
        15.0 * run.duty,
        color="tab:orange",
        alpha=0.4,
        step="post",
        label="relay on",
    )
    ax.set(
        title="SMA module: relay PWM heating, hold, cooling",
        xlabel="time [s]",
        ylabel="temperature [degC]",
    )
    ax.legend(loc="upper right", fontsize=8)


def _stroke_panel(ax: Any, sma: SmaParams, run: Any) -> None:
    """Martensite fraction and tendon stroke against time (two y axes)."""
    ax.plot(run.time, run.martensite_fraction, color="tab:purple", label="martensite")
    ax.set(xlabel="time [s]", ylabel="martensite fraction", ylim=(-0.05, 1.05))
    twin = ax.twinx()
    twin.plot(run.time, 1e3 * run.stroke, color="tab:green", label="stroke")
    twin.set_ylabel("tendon stroke [mm]")
    lines = ax.get_lines() + twin.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="center right", fontsize=8)
    ax.set_title(f"SMA stroke (max {1e3 * sma.stroke:.0f} mm) and phase")


def _hysteresis_panel(ax: Any, sma: SmaParams, run: Any) -> None:
    """Martensite fraction against temperature: the heating and the cooling branch."""
    heating = np.r_[True, np.diff(run.temperature) > 0]
    for branch, color, label in ((heating, "tab:red", "heating"),
                                 (~heating, "tab:blue", "cooling")):
        ax.plot(run.temperature[branch], run.martensite_fraction[branch], ".", ms=2,
                color=color, label=label)
    ax.set(
        title="Liang-Rogers hysteresis",
        xlabel="temperature [degC]",
        ylabel="martensite fraction",
        xlim=(sma.martensite_finish - 15, sma.austenite_finish + 15),
    )
    ax.legend(fontsize=8)
