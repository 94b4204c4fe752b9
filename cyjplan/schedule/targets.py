r"""Actuator targets along the path: the motors' nut positions, the SMAs' contractions.

At every path point the motors' nut positions are :math:`x = l^0 - l(q) + t/k`, with the
tendon stretch :math:`t/k` that holding the springs needs added (tensions from
:meth:`~cyjplan.tendons.actuation.Actuation.holding_tensions`), and a flexing joint's
flexors the stretch its dry friction takes (:mod:`~cyjplan.schedule.friction`). A
*spring*-role SMA holds its coordinate whenever it is off its rest; a *pair*-role SMA from
the start of a pull to the start of the next release; an *extensor* takes up its tendon
while its joint extends by at least :data:`ASSIST_MIN_RISE` (short of taut by
:data:`EXTENSOR_MARGIN` plus :data:`EXTENSOR_LEAD` tracking tolerances, so it never pulls
against its flexor, which leads its plan) and is switched off after. Every SMA's contraction
is capped (its *ceiling*) where it would start pulling against the planned pose.

Units: [m], [N].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..tendons.actuation import Actuation
from .friction import friction_tensions

EXTENSOR_MARGIN = 0.05e-3
"""An assisting extensor stops this short of taut [m]."""

EXTENSOR_LEAD = 2.0
"""An extensor's ceiling stays this many tracking tolerances short of taut: the flexors lead
their plan by up to one tolerance, and an extensor's tendon moves up to about twice as much
as its flexor's for the same joint motion."""

ASSIST_MIN_RISE = 0.5e-3
"""An extensor assists an extension only if it takes up at least this much tendon [m]."""


@dataclass(frozen=True)
class Targets:
    """What the actuators must do at every path point (module docstring).

    Attributes:
        slack: Each channel's tendon take-up from the open hand [m], (n, 32).
        tensions: Holding tensions [N], (n, 32).
        stretch: The tendons' stretch under them [m], (n, 32).
        X: Motor nut positions [m], (n, 15).
        desired: SMA contractions wanted [m], (n, 17).
        ceiling: SMA contractions never to exceed [m], (n, 17).
        hold: Whether each SMA holds its coordinate [-], (n, 17).
    """

    slack: NDArray[np.float64]
    tensions: NDArray[np.float64]
    stretch: NDArray[np.float64]
    X: NDArray[np.float64]
    desired: NDArray[np.float64]
    ceiling: NDArray[np.float64]
    hold: NDArray[np.bool_]

    @property
    def needed(self) -> NDArray[np.float64]:
        """The tendon take-up with the holding stretch [m], (n, 32)."""
        return self.slack + self.stretch


def _assist(exact: NDArray[np.float64]) -> NDArray[np.float64]:
    """An extensor's wanted contraction: taut less the margin along its long extensions."""
    out = np.zeros_like(exact)
    rising = np.diff(exact) > 1e-7
    j = 0
    while j < len(rising):
        if not rising[j]:
            j += 1
            continue
        k = j
        while k < len(rising) and rising[k]:
            k += 1
        if exact[k] - exact[j] >= ASSIST_MIN_RISE:
            out[j + 1 : k + 1] = np.maximum(exact[j + 1 : k + 1] - EXTENSOR_MARGIN, 0.0)
        j = k
    return out


def engagement(act: Actuation, slack: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Whether each SMA holds its coordinate at each point, (n, 32) (module docstring)."""
    n = len(slack)
    engaged = np.zeros((n, len(act.names)), dtype=bool)
    for e in act.sma_index:
        role = act.channels[e].role
        if role == "spring":
            engaged[:, e] = True
        elif role == "pair":
            on = False
            for j in range(1, n):
                if slack[j, e] > slack[j - 1, e] + 1e-7:
                    on = True
                elif slack[j, e] < slack[j - 1, e] - 1e-7:
                    on = False
                engaged[j, e] = on
    return engaged


def holding_tensions(act: Actuation, q: NDArray[np.float64], engaged: NDArray[np.bool_]
                     ) -> NDArray[np.float64]:
    """Holding tensions at every point [N], over the tendons that are taut there."""
    role = [c.role for c in act.channels]
    tensions = np.zeros((len(q), len(act.names)))
    taut_base = list(act.motor_index) + [e for e in act.sma_index if role[e] == "spring"]
    for j in range(len(q)):
        taut = taut_base + [e for e in act.sma_index if role[e] == "pair" and engaged[j, e]]
        tensions[j] = act.holding_tensions(q[j], taut)
    return tensions


def _sma_targets(act: Actuation, slack: NDArray[np.float64], stretch: NDArray[np.float64],
                 engaged: NDArray[np.bool_], tolerance: float, extensor_assist: bool
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Wanted contractions, ceilings and holding of every SMA at every point."""
    n, m = len(slack), len(act.sma_index)
    desired, ceiling = np.zeros((n, m)), np.zeros((n, m))
    hold = np.zeros((n, m), dtype=bool)
    for k, e in enumerate(act.sma_index):
        exact = slack[:, e]
        if act.channels[e].role in ("spring", "pair"):
            wanted = np.where(engaged[:, e], np.maximum(exact + stretch[:, e], 0.0), 0.0)
            desired[:, k] = wanted
            # a released pair SMA stays a margin short of taut: its partner pulls
            ceiling[:, k] = np.where(engaged[:, e], wanted,
                                     np.maximum(exact - EXTENSOR_MARGIN, 0.0))
            hold[:, k] = engaged[:, e]
        else:
            # the motors lead their plan by up to the tracking tolerance: an extensor
            # must stay that much (times its moment-arm ratio) short of taut
            lead = EXTENSOR_LEAD * tolerance
            ceiling[:, k] = np.maximum(exact - lead, 0.0) if math.isfinite(lead) else 0.0
            if extensor_assist and math.isfinite(lead):
                desired[:, k] = _assist(exact - lead)
    desired[desired < 1e-6] = 0.0
    return desired, ceiling, hold


def actuator_targets(act: Actuation, q: NDArray[np.float64], tolerance: float,
                     extensor_assist: bool, friction: bool | NDArray[np.float64] = True
                     ) -> Targets:
    """The actuator targets at the path points ``q`` [rad] (module docstring).

    Args:
        act: The actuation model.
        q: The path points [rad], (n, nq).
        tolerance: The motors' tracking tolerance [m] (may be ``inf``).
        extensor_assist: Whether extensor SMAs take up their tendons while joints extend.
        friction: Whether the flexors also take up the stretch that overcoming the joints'
            friction takes (:func:`~cyjplan.schedule.friction.friction_tensions`), or how
            much of it at each point (n,) [-].
    """
    slack = np.array([act.slack(point) for point in q])  # (n, 32)
    engaged = engagement(act, slack)
    tensions = holding_tensions(act, q, engaged)
    weights = np.broadcast_to(np.asarray(friction, dtype=float), (len(q),))
    if np.any(weights > 0.0):
        tensions = tensions + weights[:, None] * friction_tensions(act, q)
    stretch = tensions / act.tendon_stiffness
    X = slack[:, act.motor_index] + stretch[:, act.motor_index]
    desired, ceiling, hold = _sma_targets(act, slack, stretch, engaged, tolerance,
                                          extensor_assist)
    return Targets(slack, tensions, stretch, X, desired, ceiling, hold)
