"""What a schedule's checks compute once: its reconstructions, their parts, its verdict.

A :class:`~cyjplan.schedule.format.Schedule` is immutable (frozen, read-only arrays, and
``eq=False``: it is its own identity), and the reconstruction
(:func:`~cyjplan.schedule.executed.reconstruct`) and the validation
(:func:`~cyjplan.schedule.validator.validate_schedule`) are deterministic functions of the
schedule, the hand, the actuation model and their options. So what one call computed for a
schedule object is what any later call with the same arguments would compute, bit for bit: the
compiler's gate check of the schedule it returns and the caller's validation of that schedule
are one computation, and the path without the object shares the samples before the squeeze
with the path with it. A schedule read again from its JSON (what the hardware sender checks)
is a new object and is checked afresh.

:func:`sma_step` is :func:`cyjplan.actuators.sma.sma_step` with the module's thermal constants
(its steady temperature per duty, its time constant) computed once per parameters: the same
arithmetic, so the same states bit for bit, without working the constants out from the
wire's geometry at every step (the checks step every SMA module to every event time of a
schedule).

:func:`schedule_memo` holds the values of one (schedule, hand, actuation) while the schedule
lives; :func:`min_self_distance` remembers the hand's self distances by configuration (each
query builds its own collision data, so a distance does not depend on the queries before it).

Units: [m], [rad].
"""

from __future__ import annotations

import functools
import math
import weakref
from collections import OrderedDict
from collections.abc import Hashable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import SmaState, martensite_fraction, sma_constants
from ..actuators.sma_params import SmaParams
from ..exceptions import InvalidInput

DISTANCES_KEPT = 50_000
"""Most self distances remembered per hand (the oldest are forgotten first)."""


@dataclass
class _Entry:
    hand: Any  # kept alive with the values, so that its id is not reused
    actuation: Any
    values: dict[Hashable, Any] = field(default_factory=dict)


_MEMOS: dict[int, tuple[weakref.ref[Any], dict[tuple[int, int], _Entry]]] = {}
"""By the schedule's identity (a schedule compares by its JSON and is not hashable)."""
_DISTANCES: weakref.WeakKeyDictionary[Any, OrderedDict[bytes, tuple[float, tuple[str, str]]]] = (
    weakref.WeakKeyDictionary())


def _forget(key: int, ref: weakref.ref[Any]) -> None:
    if key in _MEMOS and _MEMOS[key][0] is ref:
        del _MEMOS[key]


def schedule_memo(schedule: Any, hand: Any, actuation: Any) -> dict[Hashable, Any]:
    """The values computed for ``schedule`` with ``hand`` and ``actuation`` (module docstring).

    The dictionary lives as long as the schedule object; callers store what they computed
    under a key that names every option it depends on.
    """
    key = id(schedule)
    found = _MEMOS.get(key)
    if found is None or found[0]() is not schedule:
        ref = weakref.ref(schedule, functools.partial(_forget, key))
        found = _MEMOS[key] = (ref, {})
    per = found[1]
    pair = (id(hand), id(actuation))
    entry = per.get(pair)
    if entry is None or entry.hand is not hand or entry.actuation is not actuation:
        entry = per[pair] = _Entry(hand, actuation)
    return entry.values


def min_self_distance(hand: Any, q: NDArray[np.float64]) -> tuple[float, tuple[str, str]]:
    """``hand.min_self_distance(q)`` [m], remembered by the configuration's bytes [rad]."""
    q = np.ascontiguousarray(q, dtype=float)
    known = _DISTANCES.get(hand)
    if known is None:
        known = _DISTANCES[hand] = OrderedDict()
    key = q.tobytes()
    value = known.get(key)
    if value is None:
        value = known[key] = hand.min_self_distance(q)
        if len(known) > DISTANCES_KEPT:
            known.popitem(last=False)
    return value


def sma_step(params: SmaParams, state: SmaState, duty: float, dt: float) -> SmaState:
    """:func:`cyjplan.actuators.sma.sma_step`, bit for bit (module docstring).

    One exact step of ``dt`` [s] at relay ``duty`` in [0, 1] from ``state``.

    Raises:
        InvalidInput: ``dt`` not finite and >= 0, or ``duty`` outside [0, 1].
    """
    if not math.isfinite(dt) or dt < 0.0:
        raise InvalidInput(f"dt must be finite and >= 0 [s], got {dt!r}")
    if not math.isfinite(duty) or not 0.0 <= duty <= 1.0:
        raise InvalidInput(f"relay duty must be in [0, 1], got {duty!r}")
    c = sma_constants(params)
    ambient, power, conductance, tau = c.ambient, c.power, c.conductance, c.tau
    t_inf = ambient + float(duty) * power / conductance
    if state.temperature == t_inf:  # at its steady state (a cold idle wire): it stays
        return state
    temperature = t_inf + (state.temperature - t_inf) * math.exp(-dt / tau)
    if temperature == state.temperature:
        return state
    heating = temperature > state.temperature
    if heating != state.heating:
        reversal = (state.temperature, state.martensite_fraction)
    else:
        reversal = (state.reversal_temperature, state.reversal_fraction)
    xi = martensite_fraction(params, temperature, heating, *reversal)
    return _state(temperature, xi, reversal[0], reversal[1], heating)


def _state(temperature: float, fraction: float, reversal_temperature: float,
           reversal_fraction: float, heating: bool) -> SmaState:
    """``SmaState(...)`` without its checks, for states a step made from a checked one.

    The step keeps the temperature finite (a convex combination of two finite ones) and
    :func:`~cyjplan.actuators.sma.martensite_fraction` clips the fraction to [0, 1]; the
    reversal point is one of the checked state's. The fields are the constructor's, so the
    state is equal to (and hashes as) the checked one.
    """
    state = object.__new__(SmaState)
    state.__dict__.update(temperature=temperature, martensite_fraction=fraction,
                          reversal_temperature=reversal_temperature,
                          reversal_fraction=reversal_fraction, heating=heating)
    return state


def clear() -> None:
    """Forget everything remembered (a benchmark's cold start; results do not change)."""
    from .sma_branches import _HEAT_TARGETS

    _MEMOS.clear()
    _DISTANCES.clear()
    _HEAT_TARGETS.clear()
