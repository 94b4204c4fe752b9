r"""Load capacity: the largest fingertip force a digit holds within its actuators' limits.

A digit in posture :math:`q` presses on the environment with the force :math:`s\,d` at its
tip frame ``{digit}_tip`` (:math:`d` a unit vector in the palm frame, :math:`s \ge 0` in [N]);
the environment pushes back with :math:`-s\,d`. A load that hangs from the fingertip in
direction :math:`g` is held with :math:`d = -g`. The digit holds it if tensions within their
bounds balance the load and the springs on every coordinate of the digit:

.. math::

    -R^T f + E^T \tau_s - s\,J^T d = 0 \iff R^T f + s\,J^T d = E^T \tau_s,
    \qquad f_{min} \le f \le f_{max},

with :math:`R` the digit's rows and columns of ``hand.moment_arms`` (coupled: :math:`M E`,
the DIP's torque reaching the PIP coordinate through the coupling mechanism) and :math:`J`
the linear rows of the tip's Jacobian in the palm frame. The capacity is the largest such
:math:`s`, a linear programme in :math:`(f, s)` (SciPy's HiGHS).

**Calibration.** Nothing here is fitted. The one calibrated number is the motor overload
tension, 60.17 N (:data:`cyjplan.actuators.motor.OVERLOAD_TENSION`): the smallest largest
flexor tension with which the universal finger holds 1.5 kgf, the load above which the
paper's motor burned out, in the calibration posture (MCP 30 deg, PIP 60 deg, DIP = k PIP =
40 deg, load normal to the distal phalanx). So :func:`fingertip_capacity` gives the universal
finger 1.5 kgf (14.71 N) there, between the 1.2 kgf the paper's finger held and the 1.5 kgf
that burned its motor; every other digit and posture is a prediction of the same model.

**Whole hand.** :func:`hand_capacity` sums the five digits' capacities in a power grasp
(:data:`POWER_GRASP`), each loaded normal to its distal phalanx (palmar, the direction a
grasped object is squeezed): the digits load different tendons, so their capacities add.
It is an estimate of the paper's "whole hand about 8 kgf", not a grasp-stability analysis
(no friction cone, no object).

Units: [N], [m], [rad].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput, NoSolutionFound, UnknownName
from ..model.spec import DIGITS, FINGERS
from ..units import DEG, STANDARD_GRAVITY
from .allocation import solve_allocation
from .statics import HandStatics, SmaStates, tension_bounds

POWER_GRASP: Mapping[str, float] = MappingProxyType(
    {
        **{f"{finger}_mcp": 30.0 * DEG for finger in FINGERS},
        **{f"{finger}_pip": 60.0 * DEG for finger in FINGERS},
        "thumb_cmc_abd": 30.5 * DEG,
        "thumb_cmc_flex": 50.7 * DEG,
        "thumb_mcp": 46.2 * DEG,
        "thumb_ip": 59.2 * DEG,
    }
)
"""Joint angles [rad] of the power grasp :func:`hand_capacity` evaluates (joints not named 0,
DIP = k PIP). Every finger in the calibration posture (MCP 30, PIP 60, DIP 40 deg: curled
round a handle or a bottle), the thumb closed over them with the angles of the spec's
``fist`` pose (CMC ab/ad 30.5, CMC flexion 50.7, MCP 46.2, IP 59.2 deg). Collision-free."""


def distal_normal(hand: HandStatics, q: np.ndarray, digit: str) -> NDArray[np.float64]:
    """Palmar normal of a digit's distal phalanx (``-z`` of ``{digit}_distal``), palm frame.

    Args:
        hand: The hand.
        q: Configuration [rad].
        digit: ``"thumb"``, ``"index"``, ``"middle"``, ``"ring"`` or ``"little"``.

    Returns:
        Unit vector (3,): the direction in which the pad of the distal phalanx presses.
    """
    if digit not in DIGITS:
        raise UnknownName("digit", digit, DIGITS)
    rotation = np.asarray(hand.frame_placement(q, f"{digit}_distal").rotation)
    return -rotation[:, 2]


def _direction(direction: ArrayLike) -> NDArray[np.float64]:
    try:
        vector = np.array(direction, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"direction must be 3 numbers (palm frame): {e}") from e
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise InvalidInput(f"direction must be 3 finite numbers (palm frame), got {direction!r}")
    norm = float(np.linalg.norm(vector))
    if norm < 1e-9:
        raise InvalidInput("direction must not be zero")
    return vector / norm


def _digit_problem(
    hand: HandStatics, q: np.ndarray, digit: str, include_springs: bool
) -> tuple[list[int], list[int], NDArray[np.float64], NDArray[np.float64]]:
    """The digit's channel rows, coordinate columns, R (rows x cols) and spring torque."""
    model = hand.tendons
    prefix = f"{digit}_"
    rows = [i for i, c in enumerate(model.channels) if c.joints[0].startswith(prefix)]
    E = hand.coupling_matrix
    joint_rows = [i for i, name in enumerate(model.spec.joint_names) if name.startswith(prefix)]
    columns = [int(j) for j in np.flatnonzero(np.abs(E[joint_rows]).sum(axis=0) > 0.0)]
    theta = hand.joint_angles(q)
    R = hand.moment_arms(q)[np.ix_(rows, columns)]
    spring = np.zeros(len(columns))
    if include_springs:
        spring = (E.T @ model.spring_torques(theta))[columns]
    return rows, columns, R, spring


def fingertip_capacity(
    hand: HandStatics,
    q: np.ndarray,
    digit: str,
    direction: ArrayLike,
    sma_states: SmaStates = None,
    include_springs: bool = True,
) -> float:
    r"""Largest force [N] the digit's tip presses with in ``direction``, within actuator limits.

    Args:
        hand: The hand; use the coupled model for the fingers (the DIP follows the PIP
            through a mechanism, which carries torque).
        q: Configuration [rad], shape (nq,).
        digit: ``"thumb"``, ``"index"``, ``"middle"``, ``"ring"`` or ``"little"``.
        direction: Direction of the force the fingertip applies *to* the environment, in
            the palm frame (normalized here; to hold a load hanging in direction ``g``, pass
            ``-g``).
        sma_states: SMA states for the bounds (default: every SMA may be heated; see
            :func:`~cyjplan.tendons.statics.tension_bounds`).
        include_springs: Count the return springs (default True).

    Returns:
        The capacity :math:`s_{max}` in [N]; ``math.inf`` if the load loads no tendon
        (:math:`J^T d = 0`, e.g. along a straight finger: the structure takes it).

    Raises:
        UnknownName: Unknown digit.
        InvalidInput: Bad ``q`` or ``direction``.
        Infeasible: The digit cannot hold the posture even unloaded (``rows`` names the
            coordinates the tendons cannot balance, ``saturated`` the channels at their limit).
    """
    from ..exceptions import Infeasible
    from .linprog import linprog

    if digit not in DIGITS:
        raise UnknownName("digit", digit, DIGITS)
    q = hand.check_q(q)
    d = _direction(direction)
    rows, columns, R, spring = _digit_problem(hand, q, digit, include_springs)
    f_min, f_max = tension_bounds(hand.tendons.channels, sma_states)
    f_min, f_max = f_min[rows], f_max[rows]
    J = np.asarray(hand.frame_jacobian(q, f"{digit}_tip", "local_world_aligned"))[:3, columns]
    load = J.T @ d  # generalized torque per newton pressed [N.m/N]
    A = np.column_stack([R.T, load])
    scale = 1.0 / np.maximum(np.abs(A).max(axis=1), 1e-12)  # rows to order one
    cost = np.zeros(len(rows) + 1)
    cost[-1] = -1.0
    bounds = [(lo, hi) for lo, hi in zip(f_min, f_max, strict=True)] + [(0.0, None)]
    result = linprog(cost, A_eq=A * scale[:, None], b_eq=spring * scale, bounds=bounds,
                     method="highs")
    if result.status == 3:
        return math.inf
    if result.status == 2:
        names = [hand.tendons.channel_names[i] for i in rows]
        joints = [hand.q_names[j] for j in columns]
        closest = solve_allocation(R, np.zeros(len(columns)), f_min, f_max,
                                   spring_torque=spring, channel_names=names, joint_names=joints)
        raise Infeasible(
            f"the {digit} cannot hold this posture within its actuator limits even unloaded: "
            f"unbalanced {list(closest.unmet_joints)}, at their limit {list(closest.saturated)}"
            " (heat the SMA channels, i.e. sma_states=None, or move the posture)",
            rows=closest.unmet_joints,
            saturated=closest.saturated,
            problem=result,
            result=closest,
        )
    if result.status != 0 or result.x is None:
        raise NoSolutionFound(f"HiGHS failed on the capacity LP: {result.message}", result)
    residual = float(np.abs(A @ result.x - spring).max())
    if residual > 1e-9:
        raise NoSolutionFound(f"capacity LP residual {residual:.3g} N.m is too large", result)
    return float(result.x[-1])


class HandCapacity(NamedTuple):
    """The whole hand's fingertip load estimate.

    Attributes:
        digits: The digits, thumb to little.
        capacities: Each digit's :func:`fingertip_capacity`, in [N].
        total: Their sum, in [N].
        q: The posture [rad].
    """

    digits: tuple[str, ...]
    capacities: tuple[float, ...]
    total: float
    q: NDArray[np.float64]

    @property
    def total_kgf(self) -> float:
        """:attr:`total` in kilogram-force."""
        return self.total / STANDARD_GRAVITY


def hand_capacity(
    hand: HandStatics,
    q: np.ndarray | None = None,
    sma_states: SmaStates = None,
) -> HandCapacity:
    """Sum of the five digits' capacities, each loaded normal to its distal phalanx.

    Args:
        hand: The hand.
        q: Posture [rad] (default: :data:`POWER_GRASP`).
        sma_states: SMA states for the bounds (default: every SMA may be heated).

    Returns:
        The per-digit capacities and their total.
    """
    if q is None:
        q = hand.q_from_joints(POWER_GRASP)
    q = hand.check_q(q)
    capacities = tuple(
        fingertip_capacity(hand, q, digit, distal_normal(hand, q, digit), sma_states)
        for digit in DIGITS
    )
    q = q.copy()
    q.flags.writeable = False
    return HandCapacity(DIGITS, capacities, float(sum(capacities)), q)
