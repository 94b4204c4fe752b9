r"""Why a grasp is weak at a joint, in words: what cannot turn it, and which contact loads it.

:func:`~cyjplan.grasp.holding.weakest_direction` finds, from the duals of the holding LP in
the weakest gravity direction, the coordinates whose torque balance limits the mass (a torque
toward ``sign`` would hold more). :func:`joint_reason` says, for one of them, why the hand
cannot give that torque (:func:`~cyjplan.tendons.held.unturned`: no tendon turns it that way,
or only cold extensors) and which contacts press it the other way at the LP's optimum: the
object's torque on coordinate :math:`j` from contact :math:`i` is
:math:`\tau_{ij} = -\sum_{k \in i} L_{jk} \lambda_k` (:math:`L` the statics' ``hand_load``,
:math:`\lambda` the primitive coefficients; the hand's equilibrium
:math:`R^T t = \tau + \tau_s`), and a contact loads the joint against ``sign`` where
:math:`\mathrm{sign}\,\tau_{ij} < 0`. The optimum is one of possibly many, so the contact is
the one *this* holding solution leans on. Units: [N m].
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..hand import Hand
from ..tendons.held import unturned

LOADED = 1e-6
"""Smallest adverse torque [N m] a contact must put on the joint to be named."""


def pressing_links(links: tuple[str, ...], hand_load: np.ndarray, lam: np.ndarray,
                   coordinate: int, sign: float, most: int = 2) -> str:
    """The links whose contacts turn ``coordinate`` against ``sign`` most, in words ("" if none).

    Args:
        links: The link of each contact, in contact order.
        hand_load: (nv, k) torque per unit primitive coefficient (the statics' ``hand_load``),
            the ``k`` primitives grouped by contact, equally many per contact.
        lam: (k,) the primitive coefficients of a holding solution.
        coordinate: The coordinate's index.
        sign: +1 if a torque toward larger angles would hold more, -1 toward smaller.
        most: Most links named.
    """
    if not links:
        return ""
    per = hand_load.shape[1] // len(links)
    against: dict[str, float] = {}
    for i, link in enumerate(links):
        part = slice(i * per, (i + 1) * per)
        torque = -float(hand_load[coordinate, part] @ lam[part])
        against[link] = against.get(link, 0.0) - sign * torque
    named = sorted(((v, link) for link, v in against.items() if v > LOADED), reverse=True)[:most]
    if not named:
        return ""
    return "pressed the other way by the object at " + ", ".join(
        f"{link} ({value:.3f} N m)" for value, link in named)


def joint_reason(hand: Hand, statics: Any, x: Any, coordinate: int, sign: float) -> str:
    """Why the hand holds no more at ``coordinate`` (module docstring), in words ("" if unknown).

    ``statics``: the grasp's :class:`~cyjplan.grasp.holding.Statics`; ``x``: the holding LP's
    solution (its first ``statics.n_lambda`` entries the primitive coefficients); ``sign`` as
    in :func:`pressing_links`.
    """
    words = [unturned(hand.actuation, statics.q, coordinate, sign, statics.t_max)]
    if x is not None:
        lam = np.asarray(x, dtype=float)[: statics.n_lambda]
        words.append(pressing_links(statics.links, statics.hand_load, lam, coordinate, sign))
    return "; ".join(w for w in words if w)
