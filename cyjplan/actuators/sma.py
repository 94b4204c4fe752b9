r"""The SMA module that pulls an extensor or lateral tendon: heat, phase, stroke, force.

The module heats Ni-Ti (DYNALLOY) wires by an electric current switched by a relay
(the Arduino's PWM output drives the relay). Hot wire turns austenite and contracts;
a pulley doubles the contraction ("double-amplified stroke"), so the tendon moves up to
18 mm. Switched off, the wire cools back to martensite and the module's bias spring
stretches it out again.

**Thermal model (lumped).** One wire of diameter :math:`D` and length :math:`L` is one
uniform body:

.. math::

    m c \frac{dT}{dt} = u I^2 R - h A (T - T_{amb}),

with :math:`m = \rho \pi D^2 L / 4`, :math:`A = \pi D L`, :math:`R = r' L`, relay duty
:math:`u \in [0, 1]` (0 or 1 when stepping faster than the PWM period; the average
duty otherwise, since the PWM period is far below the time constant). Its closed-form
limits:

.. math::

    T_\infty = T_{amb} + \frac{u I^2 R}{h A}, \qquad
    \tau = \frac{m c}{h A} = \frac{\rho c D}{4 h}, \qquad
    T(t) = T_\infty + (T_0 - T_\infty) e^{-t/\tau}.

:func:`sma_step` integrates with that exact exponential, so a step is exact for any
``dt`` at constant duty. The lumped model holds because the Biot number
:math:`h (D/4) / k` is about :math:`4 \cdot 10^{-4} \ll 0.1` (Table III conductivity).
Latent heat of the transformation is neglected (it would slow heating by a few tenths
of a second); heat conducted into the crimps is folded into :math:`h`.

**Phase (Liang-Rogers cosine kinetics).** With the martensite fraction :math:`\xi`,
on heating from a reversal point :math:`(T_r, \xi_r)`

.. math::

    \xi = \xi_r \frac{g_A(T)}{g_A(T_r)}, \qquad
    g_A(T) = \tfrac12 \left[1 + \cos\left(\pi \frac{T - A_s}{A_f - A_s}\right)\right]
    \text{ on } [A_s, A_f] \text{ (1 below, 0 above)},

and on cooling

.. math::

    1 - \xi = (1 - \xi_r) \frac{1 - g_M(T)}{1 - g_M(T_r)}, \qquad
    g_M(T) = \tfrac12 \left[1 + \cos\left(\pi \frac{T - M_f}{M_s - M_f}\right)\right]
    \text{ on } [M_f, M_s] \text{ (1 below, 0 above)}.

From a full phase (:math:`\xi_r = 1` below :math:`A_s`, or :math:`\xi_r = 0` above
:math:`M_s`) these are exactly Liang and Rogers' (1990) branches; the rescaling by the
reversal point makes partial (minor) loops continuous. Heating and cooling follow
different paths: the hysteresis of :math:`A_s, A_f` against :math:`M_s, M_f`.

**Stroke and force.** The tendon displacement (contraction positive) is

.. math::

    y = a \left[\varepsilon_r L (1 - \xi) - \alpha(\xi) L (T - T_{amb})\right],
    \qquad \alpha = \xi \alpha_M + (1 - \xi) \alpha_A,

with amplification :math:`a = 2` and recoverable strain :math:`\varepsilon_r` set so
that :math:`a \varepsilon_r L` is the 18 mm stroke; Table III's expansion coefficients
give the (small) thermal term. The tension the module can hold is
:math:`F = n \sigma_r \frac{\pi D^2}{4} (1 - \xi) / a`: the recovery stress of the
austenite fraction over :math:`n` wires, halved by the stroke-doubling pulley.

Values: Table III (density, specific heat, conductivity, expansion, the 90 degC
transition) and **[design]** values for the rest, reasons in ``docs/actuators.md``.
Units: [m], [s], [kg], [J], [W], [A], [ohm], [N], [Pa]; temperatures in [degC].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput
from .sma_params import SmaParams


class SmaConstants(NamedTuple):
    """The derived numbers of a parameter set the model reads at every step (SI)."""

    ambient: float  # [degC]
    power: float  # heating power [W]
    conductance: float  # [W/K]
    tau: float  # time constant [s]
    strain_length: float  # recoverable strain x wire length [m]
    wire_length: float  # [m]
    expansion_martensite: float  # [1/K]
    expansion_austenite: float  # [1/K]
    amplification: float
    max_force: float  # [N]


_CONSTANTS: dict[int, tuple[SmaParams, SmaConstants]] = {}
"""By the parameters' identity (a frozen parameter set; its properties are computed afresh at
every read, which costs more than the step that reads them)."""


def sma_constants(params: SmaParams) -> SmaConstants:
    """``params``' derived numbers, each computed once by its property (the same floats)."""
    found = _CONSTANTS.get(id(params))
    if found is None or found[0] is not params:
        if len(_CONSTANTS) > 64:
            _CONSTANTS.clear()
        found = _CONSTANTS[id(params)] = (params, SmaConstants(
            params.ambient_temperature, params.heating_power, params.conductance,
            params.time_constant, params.recoverable_strain * params.wire_length,
            params.wire_length, params.expansion_martensite, params.expansion_austenite,
            params.amplification, params.max_force))
    return found[1]


@dataclass(frozen=True)
class SmaState:
    r"""State of one SMA module. Temperatures in [degC].

    Attributes:
        temperature: Wire temperature, in [degC].
        martensite_fraction: :math:`\xi \in [0, 1]` (1 = cold, fully martensite).
        reversal_temperature: Temperature where the current branch began, in [degC]
            (default: ``temperature``).
        reversal_fraction: :math:`\xi` where the current branch began (default:
            ``martensite_fraction``).
        heating: Whether the wire is on a heating branch.
    """

    temperature: float
    martensite_fraction: float = 1.0
    reversal_temperature: float = math.nan
    reversal_fraction: float = math.nan
    heating: bool = False

    def __post_init__(self) -> None:
        if not math.isfinite(self.temperature):
            raise InvalidInput(f"SMA temperature must be finite, got {self.temperature!r}")
        if not 0.0 <= self.martensite_fraction <= 1.0:
            raise InvalidInput(
                f"martensite fraction must be in [0, 1], got {self.martensite_fraction!r}"
            )
        if math.isnan(self.reversal_temperature):
            object.__setattr__(self, "reversal_temperature", self.temperature)
        if math.isnan(self.reversal_fraction):
            object.__setattr__(self, "reversal_fraction", self.martensite_fraction)


def initial_state(params: SmaParams) -> SmaState:
    """A cold module: ambient temperature, fully martensite.

    Args:
        params: The module's parameters.

    Returns:
        The state.
    """
    return SmaState(temperature=params.ambient_temperature, martensite_fraction=1.0)


# ---- closed-form thermal limits ----------------------------------------------------------


def _check_duty(duty: float) -> float:
    if not math.isfinite(duty) or not 0.0 <= duty <= 1.0:
        raise InvalidInput(f"relay duty must be in [0, 1], got {duty!r}")
    return float(duty)


def steady_state_temperature(params: SmaParams, duty: float = 1.0) -> float:
    """Temperature the wire settles at, :math:`T_{amb} + u I^2 R / (h A)`.

    Args:
        params: The module's parameters.
        duty: Relay duty in [0, 1].

    Returns:
        The steady-state temperature in [degC].
    """
    c = sma_constants(params)
    return c.ambient + _check_duty(duty) * c.power / c.conductance


def heating_time(
    params: SmaParams, target: float, duty: float = 1.0, start: float | None = None
) -> float:
    r"""Time to heat from ``start`` to ``target`` at constant duty.

    .. math::

        t = \tau \ln\frac{T_\infty - T_0}{T_\infty - T}

    Args:
        params: The module's parameters.
        target: Temperature to reach, in [degC].
        duty: Relay duty in [0, 1].
        start: Initial temperature in [degC] (default: ambient).

    Returns:
        The time in [s]; 0 if already there, ``inf`` if the duty never gets there.
    """
    t0 = params.ambient_temperature if start is None else start
    t_inf = steady_state_temperature(params, duty)
    if target <= t0:
        return 0.0
    if target >= t_inf:
        return math.inf
    return sma_constants(params).tau * math.log((t_inf - t0) / (t_inf - target))


def cooling_time(params: SmaParams, start: float, target: float) -> float:
    r"""Time to cool unpowered: :math:`\tau \ln\frac{T_0 - T_{amb}}{T - T_{amb}}`.

    Args:
        params: The module's parameters.
        start: Initial temperature in [degC].
        target: Temperature to reach in [degC].

    Returns:
        The time in [s]; 0 if already there, ``inf`` at or below ambient.
    """
    if target >= start:
        return 0.0
    if target <= params.ambient_temperature:
        return math.inf
    ambient = params.ambient_temperature
    return sma_constants(params).tau * math.log((start - ambient) / (target - ambient))


def full_stroke_time(params: SmaParams, duty: float = 1.0) -> float:
    """Time from cold to fully austenite (:math:`A_f`), relay at ``duty``, in [s]."""
    return heating_time(params, params.austenite_finish, duty)


def release_time(params: SmaParams) -> float:
    """Time to cool from :math:`A_f` to fully martensite (:math:`M_f`), in [s]."""
    return cooling_time(params, params.austenite_finish, params.martensite_finish)


def max_on_time(params: SmaParams, start: float | None = None) -> float:
    """Longest the relay may stay on before the wire passes its safe temperature.

    Args:
        params: The module's parameters.
        start: Initial temperature in [degC] (default: ambient).

    Returns:
        The time in [s] (``inf`` if full power never reaches the limit).
    """
    return heating_time(params, params.max_safe_temperature, 1.0, start)


def hold_duty(params: SmaParams, temperature: float) -> float:
    """Relay duty that holds the wire at ``temperature`` in steady state.

    Args:
        params: The module's parameters.
        temperature: Temperature to hold, in [degC].

    Returns:
        The duty in [0, 1].

    Raises:
        InvalidInput: If full power cannot hold that temperature, or it is below ambient.
    """
    duty = (temperature - params.ambient_temperature) * params.conductance / params.heating_power
    if not 0.0 <= duty <= 1.0:
        raise InvalidInput(
            f"{temperature} degC cannot be held: it needs duty {duty:.3g} (outside [0, 1])"
        )
    return duty


# ---- phase kinetics ----------------------------------------------------------------------


def _heating_shape(params: SmaParams, temperature: float) -> float:
    """:math:`g_A`: 1 below As, 0 above Af, cosine in between."""
    a_s, a_f = params.austenite_start, params.austenite_finish
    if temperature <= a_s:
        return 1.0
    if temperature >= a_f:
        return 0.0
    return 0.5 * (1.0 + math.cos(math.pi * (temperature - a_s) / (a_f - a_s)))


def _cooling_shape(params: SmaParams, temperature: float) -> float:
    """:math:`g_M`: 0 above Ms, 1 below Mf, cosine in between."""
    m_s, m_f = params.martensite_start, params.martensite_finish
    if temperature >= m_s:
        return 0.0
    if temperature <= m_f:
        return 1.0
    return 0.5 * (1.0 + math.cos(math.pi * (temperature - m_f) / (m_s - m_f)))


def martensite_fraction(
    params: SmaParams,
    temperature: float,
    heating: bool,
    reversal_temperature: float,
    reversal_fraction: float,
) -> float:
    r"""Martensite fraction on a branch that began at a reversal point.

    Args:
        params: The module's parameters.
        temperature: Wire temperature, in [degC].
        heating: Whether the branch is a heating branch.
        reversal_temperature: Where the branch began, in [degC].
        reversal_fraction: :math:`\xi` where the branch began.

    Returns:
        :math:`\xi \in [0, 1]`.
    """
    if heating:
        start = _heating_shape(params, reversal_temperature)
        if start <= 1e-12:
            return 0.0
        ratio = _heating_shape(params, temperature) / start
        return float(min(max(reversal_fraction * ratio, 0.0), reversal_fraction))
    start = 1.0 - _cooling_shape(params, reversal_temperature)
    if start <= 1e-12:
        return 1.0
    austenite = (1.0 - reversal_fraction) * (1.0 - _cooling_shape(params, temperature)) / start
    return float(max(min(1.0 - austenite, 1.0), reversal_fraction))


def stroke(params: SmaParams, state: SmaState) -> float:
    """Tendon displacement, contraction positive, in [m].

    Args:
        params: The module's parameters.
        state: The module's state.

    Returns:
        :math:`y` in [m]: up to the 18 mm stroke, less the (sub-millimetre) thermal
        expansion of the hot wire.
    """
    return stroke_at(params, state.temperature, state.martensite_fraction)


def stroke_at(params: SmaParams, temperature: float, fraction: float) -> float:
    """:func:`stroke` of a state at ``temperature`` [degC] with martensite ``fraction``, [m]."""
    c = sma_constants(params)
    expansion = fraction * c.expansion_martensite + (1.0 - fraction) * c.expansion_austenite
    wire = c.strain_length * (1.0 - fraction) - expansion * (
        c.wire_length * (temperature - c.ambient))
    return c.amplification * wire


def max_tension(params: SmaParams, state: SmaState) -> float:
    r"""Tendon tension the module can hold in this state, in [N].

    Args:
        params: The module's parameters.
        state: The module's state.

    Returns:
        :math:`F = F_{max} (1 - \xi)` in [N]; 0 when cold.
    """
    return sma_constants(params).max_force * (1.0 - state.martensite_fraction)


# ---- time stepping -----------------------------------------------------------------------


def sma_step(params: SmaParams, state: SmaState, duty: float, dt: float) -> SmaState:
    """Advance one SMA module by one time step at constant relay duty (exact in time).

    Args:
        params: The module's parameters.
        state: State at the start of the step.
        duty: Relay duty in [0, 1] over the step (0 or 1 for an explicit relay
            schedule, the average duty for steps longer than the PWM period).
        dt: Time step, in [s] (>= 0).

    Returns:
        The state at the end of the step.
    """
    if not math.isfinite(dt) or dt < 0.0:
        raise InvalidInput(f"dt must be finite and >= 0 [s], got {dt!r}")
    t_inf = steady_state_temperature(params, duty)
    decay = math.exp(-dt / sma_constants(params).tau)
    temperature = t_inf + (state.temperature - t_inf) * decay
    if temperature == state.temperature:
        return state
    heating = temperature > state.temperature
    if heating != state.heating:
        reversal_temperature, reversal_fraction = state.temperature, state.martensite_fraction
    else:
        reversal_temperature, reversal_fraction = (
            state.reversal_temperature,
            state.reversal_fraction,
        )
    xi = martensite_fraction(params, temperature, heating, reversal_temperature, reversal_fraction)
    return SmaState(temperature, xi, reversal_temperature, reversal_fraction, heating)


@dataclass(frozen=True)
class SmaTrajectory:
    r"""A simulated SMA run, sampled at the start of each step and after the last.

    Attributes:
        time: Sample times, in [s], shape ``(N + 1,)``.
        duty: Relay duty applied from each sample to the next, shape ``(N + 1,)``
            (the last repeats the final duty).
        temperature: Wire temperature, in [degC].
        martensite_fraction: :math:`\xi`, dimensionless.
        stroke: Tendon displacement (contraction positive), in [m].
        max_tension: Tension the module can hold, in [N].
        final: The state after the last step.
        max_safe_temperature: The parameters' limit, in [degC].
    """

    time: NDArray[np.float64]
    duty: NDArray[np.float64]
    temperature: NDArray[np.float64]
    martensite_fraction: NDArray[np.float64]
    stroke: NDArray[np.float64]
    max_tension: NDArray[np.float64]
    final: SmaState
    max_safe_temperature: float

    @property
    def overheated(self) -> bool:
        """Whether the wire ever passed its safe temperature."""
        return bool(np.any(self.temperature > self.max_safe_temperature))


def simulate_sma(
    params: SmaParams,
    duty: ArrayLike,
    dt: float,
    state: SmaState | None = None,
) -> SmaTrajectory:
    """Run :func:`sma_step` over a relay duty sequence.

    Args:
        params: The module's parameters.
        duty: Relay duty in [0, 1] per step, shape ``(N,)``.
        dt: Time step, in [s].
        state: Initial state (default: :func:`initial_state`).

    Returns:
        The sampled trajectory (read-only arrays).
    """
    duties = np.asarray(duty, dtype=float)
    if duties.ndim != 1:
        raise InvalidInput(f"duty must be 1-D, got shape {duties.shape}")
    if not np.all(np.isfinite(duties)) or np.any((duties < 0.0) | (duties > 1.0)):
        raise InvalidInput("relay duty must be finite and in [0, 1]")
    current = state if state is not None else initial_state(params)
    states = [current]
    for value in duties:
        current = sma_step(params, current, float(value), dt)
        states.append(current)
    time = dt * np.arange(len(duties) + 1, dtype=float)
    applied = np.append(duties, duties[-1] if len(duties) else 0.0)
    arrays = (
        time,
        applied,
        np.array([s.temperature for s in states]),
        np.array([s.martensite_fraction for s in states]),
        np.array([stroke(params, s) for s in states]),
        np.array([max_tension(params, s) for s in states]),
    )
    for array in arrays:
        array.flags.writeable = False
    return SmaTrajectory(*arrays, final=current, max_safe_temperature=params.max_safe_temperature)
