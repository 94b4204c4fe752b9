r"""Tendon statics on the hand: which tensions hold a set of joint torques.

:func:`allocate_tensions` is the hand-level front of
:func:`~cyjplan.tendons.allocation.solve_allocation`: it takes the moment arms
:math:`R = \partial L / \partial q` of the hand in its own coordinates (``hand.moment_arms``,
:math:`M E` in the coupled model), the tension bounds of the channels
(:func:`tension_bounds`) and the springs' generalized torque :math:`E^T \tau_s`
(:func:`spring_torque`), and solves

.. math::

    \min_f \|W f\|^2 \quad \text{s.t.} \quad R^T f = \tau + E^T \tau_s, \quad
    f_{min} \le f \le f_{max}.

``tau`` is the generalized torque of the external loads on the hand (e.g. :math:`J^T F` of
a force :math:`F` applied *to* a fingertip, gravity), in the hand's coordinates.

**Tension bounds.** Tendons only pull: :math:`f_{min} = 0` (``Channel.min_tension``). A motor
channel's :math:`f_{max}` is its calibrated overload tension (60.17 N, far below the 400 N
rated screw thrust and the 392 N tendon; ``docs/actuators.md``). An SMA channel's is the force
its module holds in its state, :func:`cyjplan.actuators.sma.max_tension`, :math:`F_{max}
(1 - \xi)`: 0 N when cold (martensite, slack), 58.52 N fully austenite. By default every
SMA counts as *available*, i.e. may be heated (bound 58.52 N): the allocation then says which
SMAs a posture needs hot. Pass ``sma_states`` to bound them by their present state instead.
Joint stops are not counted on: the tendons and springs hold every joint, also at the end of
its range.

The hand is passed in as a parameter (anything with the members of :class:`HandStatics`,
such as :class:`cyjplan.Hand`); this module does not import the hand. Units: [N], [m/rad],
[N.m], [rad].
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..actuators.sma import SmaParams, SmaState
from ..actuators.sma import max_tension as sma_max_tension
from ..exceptions import InvalidInput, UnknownName
from .allocation import DEFAULT_SOLVER, Allocation, solve_allocation
from .channels import Channel
from .model import TendonModel

SmaStates = SmaState | Mapping[str, SmaState] | None
"""SMA states for the tension bounds: None (all available, i.e. may be heated), one state for
every SMA channel, or ``{channel name: state}`` (channels not named are available)."""


class HandStatics(Protocol):
    """The members of a hand the statics functions use (:class:`cyjplan.Hand` has them)."""

    @property
    def tendons(self) -> TendonModel:
        """The routed channels and springs."""

    @property
    def nv(self) -> int:
        """Number of velocity coordinates."""

    @property
    def q_names(self) -> tuple[str, ...]:
        """Names of the coordinates, in ``q`` order."""

    @property
    def coupling_matrix(self) -> np.ndarray:
        """E (21 x nv): joint velocities = E v."""

    def check_q(self, q: np.ndarray) -> np.ndarray:
        """``q`` as a float array of shape (nq,), or raise InvalidInput."""

    def joint_angles(self, q: np.ndarray) -> np.ndarray:
        """The 21 joint angles [rad]."""

    def moment_arms(self, q: np.ndarray) -> np.ndarray:
        """R (32 x nv) [m/rad]."""

    def frame_jacobian(self, q: np.ndarray, frame: str, reference: str = ...) -> np.ndarray:
        """Frame Jacobian (6 x nv)."""

    def frame_placement(self, q: np.ndarray, frame: str) -> Any:
        """Placement of a frame in the palm frame."""

    def q_from_joints(self, values: Mapping[str, float]) -> np.ndarray:
        """``q`` from ``{joint name: angle [rad]}``."""


def tension_bounds(
    channels: tuple[Channel, ...], sma_states: SmaStates = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lowest and highest tension of every channel, in [N].

    Args:
        channels: The channel records (e.g. ``hand.channels``).
        sma_states: None: every SMA may be heated (its full-austenite force); one
            :class:`~cyjplan.actuators.sma.SmaState` for all SMA channels; or
            ``{channel name: state}`` (SMA channels not named stay available). A state
            bounds its channel by :func:`cyjplan.actuators.sma.max_tension` with the default
            :class:`~cyjplan.actuators.sma.SmaParams` (0 N when cold).

    Returns:
        ``(f_min, f_max)``, each of shape (channels,), in [N].

    Raises:
        UnknownName: A mapping names a channel that does not exist.
        InvalidInput: A mapping gives a state for a motor channel.
    """
    f_min = np.array([c.min_tension for c in channels])
    f_max = np.array([c.max_tension for c in channels])
    if sma_states is None:
        return f_min, f_max
    names = tuple(c.name for c in channels)
    if isinstance(sma_states, SmaState):
        states = {c.name: sma_states for c in channels if c.kind == "sma"}
    elif isinstance(sma_states, Mapping):
        states = dict(sma_states)
        for name, state in states.items():
            if name not in names:
                raise UnknownName("channel", name, names)
            if channels[names.index(name)].kind != "sma":
                raise InvalidInput(f"{name} is a motor channel: only SMA channels have a state")
            if not isinstance(state, SmaState):
                raise InvalidInput(f"the state of {name} must be an SmaState, got {state!r}")
    else:
        raise InvalidInput(f"sma_states must be None, an SmaState or a mapping, got {sma_states!r}")
    params = SmaParams()
    for name, state in states.items():
        i = names.index(name)
        f_max[i] = min(f_max[i], sma_max_tension(params, state))
    f_min = np.minimum(f_min, f_max)
    return f_min, f_max


def spring_torque(hand: HandStatics, q: np.ndarray) -> NDArray[np.float64]:
    r"""Generalized torque of the return springs in the hand's coordinates, :math:`E^T \tau_s`.

    Args:
        hand: The hand.
        q: Configuration [rad], shape (nq,).

    Returns:
        Torques in [N.m], shape (nv,), in ``hand.q_names`` order.
    """
    theta = hand.joint_angles(q)
    return np.asarray(hand.coupling_matrix.T @ hand.tendons.spring_torques(theta))


def _torque(tau: ArrayLike, hand: HandStatics) -> NDArray[np.float64]:
    try:
        array = np.array(tau, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"tau must be numbers in [N.m]: {e}") from e
    if array.shape != (hand.nv,):
        raise InvalidInput(
            f"tau must have shape ({hand.nv},): one generalized torque [N.m] per coordinate, in "
            f"hand.q_names order; got shape {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        bad = [hand.q_names[i] for i in np.flatnonzero(~np.isfinite(array))]
        raise InvalidInput(f"tau must be finite; not finite at {bad}")
    return array


def allocate_tensions(
    hand: HandStatics,
    q: np.ndarray,
    tau: ArrayLike,
    weights: ArrayLike | None = None,
    solver: str = DEFAULT_SOLVER,
    include_springs: bool = True,
    sma_states: SmaStates = None,
    **solver_options: Any,
) -> Allocation:
    r"""Least-effort channel tensions that hold the external torque ``tau`` in posture ``q``.

    Solves :math:`\min \|W f\|^2` s.t. :math:`R(q)^T f = \tau + E^T \tau_s(q)`,
    :math:`f_{min} \le f \le f_{max}` (see the module docstring for the bounds).

    Args:
        hand: The hand (coupled or uncoupled).
        q: Configuration in [rad], shape (nq,).
        tau: Generalized torque of the external loads on the hand, in [N.m], shape (nv,)
            in ``hand.q_names`` order (e.g. ``J.T @ F`` for a force ``F`` [N] applied to a
            frame with Jacobian ``J``).
        weights: Positive per-channel weights :math:`w` (default ones), shape (32,).
        solver: QP solver name (:func:`~cyjplan.tendons.allocation.available_solvers`).
        include_springs: Add the return springs' torque (default True).
        sma_states: SMA states for the bounds (:func:`tension_bounds`); default: every SMA
            may be heated.
        **solver_options: Passed to the solver.

    Returns:
        The :class:`~cyjplan.tendons.allocation.Allocation`: tensions in [N] in
        ``hand.channels`` order; when infeasible, the relaxed tensions with the saturated
        channels and unmet coordinates named.

    Raises:
        InvalidInput: ``q`` or ``tau`` of the wrong shape or not finite, bad weights.
        UnknownName: Unknown solver or channel name in ``sma_states``.
    """
    q = hand.check_q(q)
    target = _torque(tau, hand)
    R = hand.moment_arms(q)
    f_min, f_max = tension_bounds(hand.tendons.channels, sma_states)
    springs = spring_torque(hand, q) if include_springs else None
    return solve_allocation(
        R,
        target,
        f_min,
        f_max,
        weights=weights,
        spring_torque=springs,
        solver=solver,
        channel_names=hand.tendons.channel_names,
        joint_names=hand.q_names,
        **solver_options,
    )
