r"""From tendon lengths to actuator coordinates: :class:`Actuation` (``hand.actuation``).

Every channel's tendon runs from its actuator to the hand. The actuator decides how long the
tendon may be; the springs and the antagonists pull it taut. With :math:`l_c(q)` the tendon
length (``hand.tendon_lengths``) and :math:`l^0_c` the channel's *zero length*:

- **Motor** (flexor): nut position :math:`x_c \in [0, 20]` mm, 0 = fully paid out. The tendon
  may be at most :math:`l^0_c - x_c` long. :math:`l^0_c` is its length at the open hand, so
  :math:`x_c = l^0_c - l_c(q)` is the flexor's shortening from the open hand: ``fwd`` pulls
  (:math:`\dot x = +1.167` mm/s), ``rev`` pays out.
- **SMA**: contraction :math:`y_e` of the module (the thermal model's
  :func:`~cyjplan.actuators.sma.stroke`, never below 0: the module's slider rests on its end
  stop when the wire is cold and stretched out). The tendon may be at most
  :math:`l^0_e - \max(y_e, 0)` long. The zero length depends on what the SMA works against
  (its *role*, found from the moment arms):

  - ``"extensor"`` (a motor flexor opposes it) and ``"pair"`` (another SMA does: the thumb's
    CMC ab/ad pair): the tendon's longest length over the joint ranges, so a cold module
    never restricts its antagonist;
  - ``"spring"`` (only a return spring opposes it: a finger's abduction SMA, the thumb's
    opposition SMA): the length at the open hand, shortened by the stretch of the tendon under
    the spring's pull there, so that the spring holds the joint against the cold module at
    exactly the open hand's angle. A cold module is the joint's rest: the open hand needs no
    heat, and the joint moves only to the SMA's side of the open hand.

**Tendon elasticity** [design]: a tendon stretches :math:`t / k` under tension :math:`t`, with
:attr:`Actuation.tendon_stiffness` :math:`k = 35` kN/m (``actuation.toml`` ``[tendon]``: a
0.3 m run of the 0.55 mm braided line, about 3.5 % elongation at its 392 N break load). The
compiler adds the stretch that holding the springs needs to every position it commands; the
executed-path reconstruction (:mod:`cyjplan.schedule.executed`, with
:class:`~cyjplan.tendons.equilibrium.Equilibrium`) and the validator's tension estimate use the
same law.

``Hand.actuation`` builds one :class:`Actuation` per hand, from the hand's
:class:`~cyjplan.tendons.actuation_spec.ActuationSpec` (``hand.tendons.actuation_spec``): the
motor and SMA parameters, the tendon stiffness, the springs, the pin map and the PWM period
all come from there. This module does not import the hand: it takes anything shaped like
one (:class:`HandLike`).

Units: [m], [N], [rad], [s].
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from ..actuators.motor import MotorParams
from ..actuators.sma_params import SmaParams
from ..exceptions import UnknownName
from .actuation_spec import ActuationSpec, Channel, Spring
from .crossings import CrossingTable
from .equilibrium import Equilibrium
from .model import TendonModel
from .routing import JointRouting


class HandLike(Protocol):
    """What the actuation model needs of a hand (:class:`cyjplan.hand.Hand` is one).

    Angles in [rad], lengths in [m], moment arms in [m/rad].
    """

    joint_names: tuple[str, ...]
    q_names: tuple[str, ...]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]

    @property
    def tendons(self) -> TendonModel: ...  # noqa: D102
    @property
    def nq(self) -> int: ...  # noqa: D102
    @property
    def digits(self) -> tuple[str, ...]: ...  # noqa: D102
    @property
    def channels(self) -> tuple[Channel, ...]: ...  # noqa: D102
    @property
    def coupling_matrix(self) -> NDArray[np.float64]: ...  # noqa: D102
    def neutral(self) -> NDArray[np.float64]: ...  # noqa: D102
    def joint_angles(self, q: NDArray[np.float64]) -> NDArray[np.float64]: ...  # noqa: D102
    def tendon_lengths(self, q: NDArray[np.float64]) -> NDArray[np.float64]: ...  # noqa: D102
    def moment_arms(self, q: NDArray[np.float64]) -> NDArray[np.float64]: ...  # noqa: D102


Role = Literal["flexor", "extensor", "pair", "spring"]

_ARM = 1e-6  # [m/rad] moment arms below this do not count


@dataclass(frozen=True)
class ChannelActuation:
    """How one channel's actuator sets its tendon.

    Attributes:
        name: Channel name.
        kind: ``"motor"`` or ``"sma"``.
        index: Position in ``hand.channels``.
        digit: The digit it acts on.
        role: ``"flexor"`` (every motor), ``"extensor"``, ``"pair"`` or ``"spring"`` (SMAs).
        zero_length: Tendon length at actuator position 0 (motor paid out, SMA cold), in [m].
        min_length: Shortest tendon length over the joint ranges, in [m].
        stroke: The module's stroke, in [m] (20 mm motor, 18 mm SMA).
        usable_stroke: Stroke within which the tendon still moves its joints:
            ``min(stroke, zero_length - min_length)``, in [m].
        coordinates: Indices in ``q`` of the coordinates the tendon crosses.
        antagonists: Channels pulling the other way on a shared coordinate.
    """

    name: str
    kind: Literal["motor", "sma"]
    index: int
    digit: str
    role: Role
    zero_length: float
    min_length: float
    stroke: float
    usable_stroke: float
    coordinates: tuple[int, ...]
    antagonists: tuple[str, ...]


class TendonTable:
    r"""Tendon lengths and their Jacobians in the hand's coordinates, vectorized.

    The same law as ``hand.tendon_lengths`` / ``hand.moment_arms`` (Eq. 9 per crossing through
    :func:`~cyjplan.tendons.routing.segment_lengths`, summed along each tendon, plus its
    constant segments; :math:`R = M E`), for the 32 channels and the return springs at once,
    without per-call input checks: the equilibrium solver calls it thousands of times per
    schedule. ``tests/test_schedule_executed.py`` checks it equals the hand's.

    Args:
        hand: The hand.
    """

    def __init__(self, hand: HandLike):
        joints = list(hand.joint_names)
        records = [c.crossings for c in hand.channels]
        records += [s.crossings for s in hand.tendons.springs]
        self.crossings = CrossingTable.build(records, joints)
        self.rows = self.crossings.row
        self.columns = self.crossings.joint
        rows = self.rows
        self.count = len(records)
        self.channels = len(hand.channels)
        self.E = hand.coupling_matrix
        self.nq = hand.nq
        # one-hot matrices: sum the crossings of each tendon, spread them on the joints
        self._sum = np.zeros((self.count, len(rows)))
        self._sum[self.rows, np.arange(len(rows))] = 1.0
        self._joint = np.zeros((len(rows), len(joints)))
        self._joint[np.arange(len(rows)), self.columns] = 1.0
        q0 = hand.neutral()
        theta0 = hand.joint_angles(q0)
        raw, _ = self._evaluate(theta0)
        exact = np.concatenate([hand.tendon_lengths(q0),
                                hand.tendons.spring_lengths(theta0)])
        self.constants = exact - raw

    def _evaluate(self, theta: NDArray[np.float64]) -> tuple[NDArray[np.float64],
                                                             NDArray[np.float64]]:
        segment, derivative = self.crossings.segments(theta)
        return self._sum @ segment, derivative

    def lengths(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Lengths [m] of the 32 channels then the springs, at ``q`` [rad]."""
        raw, _ = self._evaluate(self.E @ q)
        return raw + self.constants

    def lengths_and_jacobian(self, q: NDArray[np.float64]
                             ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        r"""Lengths [m] and :math:`\partial l / \partial q` [m/rad] (channels, then springs)."""
        raw, derivative = self._evaluate(self.E @ q)
        jacobian = (self._sum * derivative) @ self._joint @ self.E
        return raw + self.constants, jacobian


class Actuation:
    """The actuator side of a hand: zero lengths, roles, antagonists, holding tensions.

    ``hand.actuation`` is the hand's own, built once; build one yourself only to try other
    module parameters or another tendon stiffness.

    Args:
        hand: The hand.
        motor: Motor module parameters (default: the actuation spec's).
        sma: SMA module parameters (default: the actuation spec's).
        tendon_stiffness: Tendon stiffness, in [N/m] (default: the actuation spec's).

    Attributes:
        spec: The actuation spec (``hand.tendons.actuation_spec``).
        motor: The motor module's parameters.
        sma: The SMA module's parameters.
        tendon_stiffness: Axial tendon stiffness, in [N/m].
        channels: One :class:`ChannelActuation` per channel, in channel order.
        zero_length: The channels' zero lengths, in [m], read-only.
    """

    def __init__(
        self,
        hand: HandLike,
        motor: MotorParams | None = None,
        sma: SmaParams | None = None,
        tendon_stiffness: float | None = None,
    ):
        self.hand = hand
        self.spec: ActuationSpec = hand.tendons.actuation_spec
        self.motor = motor or self.spec.motor
        self.sma = sma or self.spec.sma
        self.tendon_stiffness = float(
            self.spec.tendon_stiffness if tendon_stiffness is None else tendon_stiffness
        )
        self.names: tuple[str, ...] = tuple(c.name for c in hand.channels)
        self.kinds: tuple[str, ...] = tuple(c.kind for c in hand.channels)
        self.motor_index = np.array([i for i, k in enumerate(self.kinds) if k == "motor"])
        self.sma_index = np.array([i for i, k in enumerate(self.kinds) if k == "sma"])
        self.motor_index.flags.writeable = False
        self.sma_index.flags.writeable = False
        self.q_open = hand.neutral()
        self.digits: tuple[str, ...] = hand.digits
        self.digit_coordinates: dict[str, tuple[int, ...]] = {
            d: tuple(i for i, n in enumerate(hand.q_names) if n.startswith(f"{d}_"))
            for d in self.digits
        }
        self.digit_channels: dict[str, tuple[int, ...]] = {
            d: tuple(i for i, n in enumerate(self.names) if n.startswith(f"{d}_"))
            for d in self.digits
        }
        self.channels: tuple[ChannelActuation, ...] = self._build()
        self._by_name = {c.name: c for c in self.channels}
        zero = np.array([c.zero_length for c in self.channels])
        zero.flags.writeable = False
        self.zero_length: NDArray[np.float64] = zero

    @cached_property
    def table(self) -> TendonTable:
        """The vectorized tendon lengths and Jacobians of the hand."""
        return TendonTable(self.hand)

    @cached_property
    def equilibrium(self) -> Equilibrium:
        """The quasi-static equilibrium solver of this actuation (tendons and springs)."""
        return Equilibrium(self)

    @property
    def routing(self) -> Mapping[str, JointRouting]:
        """The routing designs by name (distances in [m]); Eq. (9) is ``segment_lengths``."""
        return self.spec.routing

    @property
    def springs(self) -> tuple[Spring, ...]:
        """The return springs (stiffness [N/m], preload [N], routing)."""
        return self.spec.springs

    @property
    def pin_map(self) -> Mapping[str, Mapping[str, int]]:
        """``{channel: pins}``: Arduino Mega pins, ``{"fwd", "rev"}`` or ``{"relay"}``."""
        return self.spec.pin_map

    @property
    def reserved_pins(self) -> Mapping[int, str]:
        """Pins no channel may use, and what they are for."""
        return self.spec.pins.reserved

    @property
    def pwm_period(self) -> float:
        """The SMA relays' PWM period, in [s]."""
        return self.spec.pwm_period

    @property
    def tendon_breaking_tension(self) -> float:
        """The tendon's nominal breaking pull, in [N]."""
        return self.spec.tendon_breaking_tension

    # ---- construction -----------------------------------------------------------------------
    def _reference_arms(self) -> NDArray[np.float64]:
        middle = 0.5 * (self.hand.lower + self.hand.upper)
        return np.asarray(self.hand.moment_arms(middle))

    def _spring_arms(self) -> NDArray[np.float64]:
        middle = 0.5 * (self.hand.lower + self.hand.upper)
        theta = self.hand.joint_angles(middle)
        return np.asarray(self.hand.tendons.spring_jacobian(theta) @ self.hand.coupling_matrix)

    def _length_range(self, index: int, coordinates: Sequence[int]) -> tuple[float, float]:
        """Shortest and longest tendon length over the box of its coordinates' ranges."""
        lengths = []
        for corner in itertools.product((0, 1), repeat=len(coordinates)):
            q = self.q_open.copy()
            for j, side in zip(coordinates, corner, strict=True):
                q[j] = self.hand.upper[j] if side else self.hand.lower[j]
            lengths.append(float(self.hand.tendon_lengths(q)[index]))
        return min(lengths), max(lengths)

    def _build(self) -> tuple[ChannelActuation, ...]:
        arms = self._reference_arms()
        spring_arms = self._spring_arms()
        open_lengths = self.hand.tendon_lengths(self.q_open)
        records = []
        pending_springs = []
        for i, channel in enumerate(self.hand.channels):
            coordinates = tuple(int(j) for j in np.flatnonzero(np.abs(arms[i]) > _ARM))
            antagonists = tuple(
                self.names[k] for k in range(len(self.names))
                if k != i and any(arms[i, j] * arms[k, j] < -_ARM**2 for j in coordinates)
            )
            shortest, longest = self._length_range(i, coordinates)
            digit = channel.name.split("_")[0]
            if channel.kind == "motor":
                role: Role = "flexor"
                zero = float(open_lengths[i])
                stroke = self.motor.stroke
            else:
                stroke = self.sma.stroke
                kinds = {self.kinds[self.names.index(a)] for a in antagonists}
                opposed_by_spring = any(
                    arms[i, j] * spring_arms[s, j] < -_ARM**2
                    for j in coordinates for s in range(spring_arms.shape[0])
                )
                if "motor" in kinds:
                    role, zero = "extensor", longest
                elif "sma" in kinds or not opposed_by_spring:
                    role, zero = "pair", longest
                else:
                    role, zero = "spring", float(open_lengths[i])
                    pending_springs.append(i)
            records.append(ChannelActuation(
                channel.name, channel.kind, i, digit, role, zero, shortest, stroke,
                min(stroke, zero - shortest), coordinates, antagonists,
            ))
        # A spring-role tendon is tied so that the spring holds the open hand exactly.
        if pending_springs:
            tensions = self.holding_tensions(self.q_open, pending_springs)
            for i in pending_springs:
                record = records[i]
                zero = record.zero_length - tensions[i] / self.tendon_stiffness
                records[i] = ChannelActuation(
                    record.name, record.kind, i, record.digit, record.role, zero,
                    record.min_length, record.stroke, min(record.stroke, zero - record.min_length),
                    record.coordinates, record.antagonists,
                )
        return tuple(records)

    # ---- lookups ----------------------------------------------------------------------------
    def channel(self, name: str) -> ChannelActuation:
        """The record of channel ``name``."""
        try:
            return self._by_name[name]
        except KeyError:
            raise UnknownName("channel", name, self.names) from None

    @cached_property
    def antagonist_pairs(self) -> tuple[tuple[int, int], ...]:
        """Index pairs ``(a, b)``, ``a < b``, of channels that pull against each other."""
        pairs = set()
        for record in self.channels:
            for other in record.antagonists:
                j = self.names.index(other)
                pairs.add((min(record.index, j), max(record.index, j)))
        return tuple(sorted(pairs))

    # ---- kinematics -------------------------------------------------------------------------
    def slack(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        r""":math:`l^0 - l(q)` for all 32 channels, in [m].

        For a motor: the nut position that makes its tendon exactly taut at ``q`` (no
        stretch); for an SMA: the contraction that does.
        """
        return self.zero_length - self.hand.tendon_lengths(q)

    def holding_tensions(
        self, q: NDArray[np.float64], taut: Sequence[int], tolerance: float = 1e-9
    ) -> NDArray[np.float64]:
        r"""Tendon tensions that hold the springs at ``q``, over the channels ``taut``.

        Solves :math:`R_T^T f = E^T \tau_s` with :math:`f \ge 0` (non-negative least squares)
        over the coordinates that are not pushed into a joint stop by the springs (a stop
        takes that torque); channels not in ``taut`` carry nothing.

        Args:
            q: Configuration [rad].
            taut: Indices of the channels whose tendons are taut.
            tolerance: How close to a bound a coordinate counts as at its stop [rad].

        Returns:
            Tensions in [N], shape (32,), channel order.
        """
        from scipy.optimize import nnls  # imported here: keeps ``import cyjplan`` light

        hand = self.hand
        tau = np.asarray(hand.coupling_matrix.T @ hand.tendons.spring_torques(hand.joint_angles(q)))
        R = np.asarray(hand.moment_arms(q))
        at_lower = (q <= hand.lower + tolerance) & (tau < 0.0)
        at_upper = (q >= hand.upper - tolerance) & (tau > 0.0)
        rows = ~(at_lower | at_upper)
        out = np.zeros(len(self.names))
        columns = np.array(sorted(set(int(i) for i in taut)), dtype=int)
        if len(columns) == 0 or not np.any(rows):
            return out
        # Equilibrium: a tension f exerts -R^T f, the springs exert tau.
        A = -R[np.ix_(columns, rows)].T
        b = -tau[rows]
        scale = max(float(np.abs(A).max()), 1e-12)
        solution, _ = nnls(A / scale, b / scale)
        out[columns] = solution
        return out
