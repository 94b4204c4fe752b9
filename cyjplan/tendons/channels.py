r"""The 32 actuator channels of the CYJ Hand-0, their tendon routing and the return springs.

**Channels** (order of :func:`channels`):

- 15 motor channels, digit by digit (thumb, index, middle, ring, little):
  ``{digit}_flex_proximal`` (inserts on the proximal phalanx; thumb: metacarpal),
  ``{digit}_flex_middle`` (middle phalanx; thumb: proximal phalanx),
  ``{digit}_flex_distal`` (distal phalanx).
- 17 SMA channels: ``{digit}_ext_proximal`` and ``{digit}_ext_middle`` for the five
  digits (10, dorsal, same insertions as the flexors), then 7 lateral / thumb channels:
  one abduction SMA per finger pulling against an adduction spring,
  ``index_lat_radial``, ``middle_lat_radial``, ``ring_lat_ulnar``, ``little_lat_ulnar``
  (each pulls its finger away from the middle finger; the middle finger pulls radially),
  and three thumb CMC channels, ``thumb_abd`` and ``thumb_add`` (an antagonistic pair on
  the CMC ab/ad joint) and ``thumb_opp`` (CMC rotation towards opposition, against a
  return spring). A pair per finger would need 8 SMA modules for the fingers alone; the
  paper's 7 spare modules allow one per finger plus three for the thumb, and side pinch
  needs active thumb adduction, hence the thumb pair.

**Routing.** Each channel crosses one or more joints; across each it is a
:class:`~cyjplan.tendons.routing.JointRouting` (Eq. 9-10). A channel's length
:math:`l_c(\theta)` is the sum of its crossing segments (the constant run down the
forearm is left out: it changes no moment arm), so

.. math::

    \frac{\partial l_c}{\partial \theta_j} = \sum_{\text{crossings of } j}
    \frac{dl}{d\theta_j} = -s\,h_j(\theta_j),

which :func:`moment_arms_full` returns as a (32, 21) matrix :math:`M` over the 21 joint
angles of :data:`JOINT_NAMES`. With the coupling :math:`\theta = E q` (DIP = k PIP),
the moment arms in model coordinates are :math:`R = M E`. A tension vector :math:`f`
exerts the joint torques :math:`-M^T f`.

Flexors and extensors run through the MCP ab/ad axis (they cross the MCP at the joint
centre, where the two axes meet), so their lengths do not depend on ab/ad and those
crossings are not listed. The designed values and the paper's facts they reproduce are
in ``docs/tendon-routing.md``. In short: the middle-phalanx flexor's PIP crossing
(:data:`FLEXOR_MAIN`) shortens 16.86 mm over 0-110 deg with a moment arm rising from
5.1 mm to 10.7 mm over 0-90 deg (the paper's two facts); a tendon bound for a distal
phalanx passes the proximal joints close to their axes so that every motor channel's
travel over its joints' full ranges stays within 20 mm (largest: the middle flexors,
18.88 mm) and every SMA channel's within 18 mm (largest: 10.32 mm).

**Springs** (:func:`springs`): a dorsal spring across every flexion joint
(``{digit}_{joint}_spring``; across the DIP and the thumb IP it is the paper's distal
return spring), an adduction spring across each finger's MCP ab/ad joint opposite its
lateral SMA, and a return spring across the thumb CMC rotation. A spring's tension is
:math:`t = \max(0, t_0 + k (l(\theta) - l(0)))`: preload :math:`t_0` [N] at the open
hand, stiffness :math:`k` [N/m].

Everything is SI: [m], [rad], [N], [N/m].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..actuators.motor import MotorParams
from ..actuators.sma import SmaParams
from ..exceptions import InvalidInput, ModelError, UnknownName
from ..model.spec import load_spec
from .routing import JointRouting

DIGITS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")
FINGERS: tuple[str, ...] = ("index", "middle", "ring", "little")

JOINT_NAMES: tuple[str, ...] = (
    "thumb_cmc_abd",
    "thumb_cmc_flex",
    "thumb_cmc_rot",
    "thumb_mcp",
    "thumb_ip",
    *(f"{finger}_{joint}" for finger in FINGERS for joint in ("mcp_abd", "mcp", "pip", "dip")),
)
"""The 21 joint angles, in the hand model's order (``Hand.joint_names``)."""

_MM = 1e-3

def _spec_ranges() -> Mapping[str, tuple[float, float]]:
    """The joint ranges of the hand spec (``robots/cyj_hand0/hand.toml``), by joint name."""
    spec = load_spec()
    ranges = {joint.name: (joint.lower, joint.upper) for joint in spec.joints}
    if set(ranges) != set(JOINT_NAMES):
        raise ModelError(
            f"the hand spec's joints {sorted(ranges)} are not the 21 the channel map routes "
            f"across: {sorted(JOINT_NAMES)}"
        )
    return MappingProxyType({name: ranges[name] for name in JOINT_NAMES})


JOINT_RANGES: Mapping[str, tuple[float, float]] = _spec_ranges()
"""Joint ranges ``(lower, upper)`` in [rad] the strokes are sized for.

Read from the hand spec, the one source (Table I + design): a change of a range there (the
thumb's, say) changes every channel's travel here.
"""


def _holes(r1: float, d1: float, r2: float, d2: float, side: str = "flexor") -> JointRouting:
    """Routing through two holes given in [mm]."""
    return JointRouting.from_holes(r1 * _MM, d1 * _MM, r2 * _MM, d2 * _MM, side)  # type: ignore[arg-type]


# ---- the routing designs (values and reasons: docs/tendon-routing.md) --------------------

FLEXOR_MAIN = _holes(11.0, 5.0, 9.5, 5.14)
"""The paper's analysed routing: the universal finger's middle-phalanx flexor at the PIP.

Shortens 16.86 mm from 0 to 110 deg; moment arm 5.1 mm at 0 rising to 10.7 mm near
100 deg. "The MCP, PIP and DIP have the same configuration": the same holes serve the
proximal flexor at the MCP and, scaled, the distal flexor at the DIP and the thumb.
"""

FLEXOR_DIP = FLEXOR_MAIN.scaled(0.65)
"""The distal flexor at the DIP: :data:`FLEXOR_MAIN` scaled to the smaller phalanges."""

FLEXOR_THUMB_IP = FLEXOR_MAIN.scaled(0.8)
"""The thumb's distal flexor at the IP."""

FLEXOR_PASS_MCP = _holes(2.0, 0.6, 2.0, 0.6)
"""A flexor passing the MCP close to its centre (middle and distal flexors): ~2 mm."""

FLEXOR_PASS_PIP = _holes(3.0, 0.8, 3.0, 0.8)
"""The distal flexor passing the PIP (and thumb flexors passing the CMC) near the axis."""

EXTENSOR_MCP = _holes(4.5, 6.5, 4.5, 6.5, "extensor")
"""Dorsal routing across the MCP (proximal extensor, dorsal MCP spring)."""

EXTENSOR_PIP = _holes(3.0, 6.5, 3.0, 6.5, "extensor")
"""Dorsal routing across the PIP (middle extensor, dorsal PIP spring, thumb CMC)."""

EXTENSOR_DIP = EXTENSOR_PIP.scaled(0.8)
"""The distal return spring across the DIP and the thumb IP."""

EXTENSOR_PASS_MCP = _holes(1.5, 2.2, 1.5, 2.2, "extensor")
"""The middle extensor passing the MCP close to its centre."""

EXTENSOR_PASS_CMC = _holes(1.2, 2.5, 1.2, 2.5, "extensor")
"""The thumb's middle extensor passing the CMC flexion joint near its centre."""

LATERAL_POSITIVE = _holes(6.0, 4.5, 6.0, 4.5, "flexor")
"""Across a finger's MCP ab/ad on the radial side (shortens as the angle grows)."""

LATERAL_NEGATIVE = _holes(6.0, 4.5, 6.0, 4.5, "extensor")
"""Across a finger's MCP ab/ad on the ulnar side (lengthens as the angle grows)."""

THUMB_ABDUCTOR = _holes(8.0, 5.0, 8.0, 5.0, "flexor")
"""Across the thumb CMC ab/ad on the abduction side."""

THUMB_ADDUCTOR = _holes(6.0, 5.0, 6.0, 5.0, "extensor")
"""Across the thumb CMC ab/ad on the adduction side."""

THUMB_OPPONENS = _holes(7.0, 5.0, 7.0, 5.0, "flexor")
"""Across the thumb CMC rotation on the opposition side."""

THUMB_ROTATION_RETURN = _holes(6.0, 5.0, 6.0, 5.0, "extensor")
"""The return spring across the thumb CMC rotation."""

_MOTOR = MotorParams()
_SMA = SmaParams()
TENDON_BREAKING_TENSION = 40.0 * 9.80665
"""Nominal breaking pull of the 0.55 mm fishing-line tendon: 40 kgf = 392 [N]."""

TENDON_STIFFNESS = 3.5e4
"""Axial stiffness of a tendon between its actuator and the hand, in [N/m] [design]."""

Kind = Literal["motor", "sma"]
Crossing = tuple[str, JointRouting]


@dataclass(frozen=True)
class Channel:
    """One actuator channel: an actuator, its tendon and where the tendon crosses joints.

    Attributes:
        name: Channel name, e.g. ``"index_flex_middle"``.
        kind: ``"motor"`` (lead-screw module) or ``"sma"`` (SMA module).
        crossings: ``(joint name, routing)`` for every joint the tendon crosses.
        stroke: Actuator stroke, in [m].
        max_tension: Largest tension the actuator may apply, in [N].
        min_tension: Smallest tension (tendons only pull), in [N].
    """

    name: str
    kind: Kind
    crossings: tuple[Crossing, ...]
    stroke: float
    max_tension: float
    min_tension: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("motor", "sma"):
            raise InvalidInput(
                f"channel {self.name}: kind must be 'motor' or 'sma', got {self.kind!r}"
            )
        if not self.crossings:
            raise InvalidInput(f"channel {self.name} crosses no joint")
        joints = [joint for joint, _ in self.crossings]
        for joint in joints:
            if joint not in JOINT_NAMES:
                raise UnknownName("joint", joint, JOINT_NAMES)
        if len(set(joints)) != len(joints):
            raise InvalidInput(f"channel {self.name} crosses a joint twice: {joints}")
        if not (math.isfinite(self.stroke) and self.stroke > 0.0):
            raise InvalidInput(f"channel {self.name}: stroke must be > 0 [m], got {self.stroke}")
        if not (0.0 <= self.min_tension <= self.max_tension < math.inf):
            raise InvalidInput(
                f"channel {self.name}: need 0 <= min_tension <= max_tension < inf [N], got "
                f"{self.min_tension}, {self.max_tension}"
            )

    @property
    def joints(self) -> tuple[str, ...]:
        """Names of the joints the tendon crosses."""
        return tuple(joint for joint, _ in self.crossings)

    def travel(self) -> float:
        """Length change over the full ranges of its joints (:data:`JOINT_RANGES`), in [m].

        Each crossing's length is monotonic over its joint's range, so the channel's
        largest length change is the sum of the crossings' travels.
        """
        return sum(routing.travel(*JOINT_RANGES[joint]) for joint, routing in self.crossings)


@dataclass(frozen=True)
class Spring:
    """A passive return spring: a tendon tied to a spring instead of an actuator.

    Attributes:
        name: Spring name, e.g. ``"index_dip_spring"``.
        crossings: ``(joint name, routing)`` for every joint the spring crosses.
        stiffness: Spring rate :math:`k`, in [N/m].
        preload: Tension at the open hand (all joint angles zero), in [N].
    """

    name: str
    crossings: tuple[Crossing, ...]
    stiffness: float
    preload: float

    def __post_init__(self) -> None:
        for joint, _ in self.crossings:
            if joint not in JOINT_NAMES:
                raise UnknownName("joint", joint, JOINT_NAMES)
        if not self.crossings:
            raise InvalidInput(f"spring {self.name} crosses no joint")
        if not (math.isfinite(self.stiffness) and self.stiffness >= 0.0):
            raise InvalidInput(f"spring {self.name}: stiffness must be >= 0 [N/m]")
        if not (math.isfinite(self.preload) and self.preload >= 0.0):
            raise InvalidInput(f"spring {self.name}: preload must be >= 0 [N]")

    @property
    def joints(self) -> tuple[str, ...]:
        """Names of the joints the spring crosses."""
        return tuple(joint for joint, _ in self.crossings)


def _motor(name: str, *crossings: Crossing) -> Channel:
    return Channel(
        name,
        "motor",
        crossings,
        stroke=_MOTOR.stroke,
        max_tension=min(_MOTOR.overload_tension, TENDON_BREAKING_TENSION),
    )


def _sma(name: str, *crossings: Crossing) -> Channel:
    return Channel(
        name,
        "sma",
        crossings,
        stroke=_SMA.stroke,
        max_tension=min(_SMA.max_force, TENDON_BREAKING_TENSION),
    )


@lru_cache(maxsize=1)
def channels() -> tuple[Channel, ...]:
    """The 32 channels: 15 motor (digit by digit) then 17 SMA, in a fixed order.

    Returns:
        The channel records.
    """
    motors: list[Channel] = [
        _motor("thumb_flex_proximal", ("thumb_cmc_flex", FLEXOR_MAIN)),
        _motor(
            "thumb_flex_middle",
            ("thumb_cmc_flex", FLEXOR_PASS_PIP),
            ("thumb_mcp", FLEXOR_MAIN),
        ),
        _motor(
            "thumb_flex_distal",
            ("thumb_cmc_flex", FLEXOR_PASS_PIP),
            ("thumb_mcp", FLEXOR_PASS_MCP),
            ("thumb_ip", FLEXOR_THUMB_IP),
        ),
    ]
    extensors: list[Channel] = [
        _sma("thumb_ext_proximal", ("thumb_cmc_flex", EXTENSOR_PIP)),
        _sma(
            "thumb_ext_middle",
            ("thumb_cmc_flex", EXTENSOR_PASS_CMC),
            ("thumb_mcp", EXTENSOR_MCP),
        ),
    ]
    for finger in FINGERS:
        mcp, pip, dip = f"{finger}_mcp", f"{finger}_pip", f"{finger}_dip"
        motors += [
            _motor(f"{finger}_flex_proximal", (mcp, FLEXOR_MAIN)),
            _motor(f"{finger}_flex_middle", (mcp, FLEXOR_PASS_MCP), (pip, FLEXOR_MAIN)),
            _motor(
                f"{finger}_flex_distal",
                (mcp, FLEXOR_PASS_MCP),
                (pip, FLEXOR_PASS_PIP),
                (dip, FLEXOR_DIP),
            ),
        ]
        extensors += [
            _sma(f"{finger}_ext_proximal", (mcp, EXTENSOR_MCP)),
            _sma(f"{finger}_ext_middle", (mcp, EXTENSOR_PASS_MCP), (pip, EXTENSOR_PIP)),
        ]
    lateral = [
        _sma("index_lat_radial", ("index_mcp_abd", LATERAL_POSITIVE)),
        _sma("middle_lat_radial", ("middle_mcp_abd", LATERAL_POSITIVE)),
        _sma("ring_lat_ulnar", ("ring_mcp_abd", LATERAL_NEGATIVE)),
        _sma("little_lat_ulnar", ("little_mcp_abd", LATERAL_NEGATIVE)),
        _sma("thumb_abd", ("thumb_cmc_abd", THUMB_ABDUCTOR)),
        _sma("thumb_add", ("thumb_cmc_abd", THUMB_ADDUCTOR)),
        _sma("thumb_opp", ("thumb_cmc_rot", THUMB_OPPONENS)),
    ]
    return tuple(motors + extensors + lateral)


@lru_cache(maxsize=1)
def channel_names() -> tuple[str, ...]:
    """Names of :func:`channels`, in order."""
    return tuple(channel.name for channel in channels())


def channel(name: str) -> Channel:
    """The channel called ``name``.

    Raises:
        UnknownName: With the valid channel names.
    """
    for record in channels():
        if record.name == name:
            return record
    raise UnknownName("channel", name, channel_names())


DORSAL_SPRING_STIFFNESS = 150.0
"""Stiffness of the dorsal MCP / PIP / thumb CMC and MCP springs, in [N/m]."""
DORSAL_SPRING_PRELOAD = 1.0
"""Preload of the dorsal springs at the open hand, in [N]."""
RETURN_SPRING_STIFFNESS = 250.0
"""Stiffness of the distal return springs (DIP, thumb IP), in [N/m]."""
RETURN_SPRING_PRELOAD = 1.5
"""Preload of the distal return springs, in [N]."""
LATERAL_SPRING_STIFFNESS = 200.0
"""Stiffness of the ab/ad and thumb rotation return springs, in [N/m]."""
LATERAL_SPRING_PRELOAD = 2.0
"""Preload of the ab/ad and thumb rotation return springs, in [N]."""


@lru_cache(maxsize=1)
def springs() -> tuple[Spring, ...]:
    """The return springs, digit by digit.

    Returns:
        The spring records.
    """
    dorsal = (DORSAL_SPRING_STIFFNESS, DORSAL_SPRING_PRELOAD)
    distal = (RETURN_SPRING_STIFFNESS, RETURN_SPRING_PRELOAD)
    lateral = (LATERAL_SPRING_STIFFNESS, LATERAL_SPRING_PRELOAD)
    records = [
        Spring("thumb_cmc_spring", (("thumb_cmc_flex", EXTENSOR_PIP),), *dorsal),
        Spring("thumb_mcp_spring", (("thumb_mcp", EXTENSOR_MCP),), *dorsal),
        Spring("thumb_ip_spring", (("thumb_ip", EXTENSOR_DIP),), *distal),
        Spring("thumb_rot_spring", (("thumb_cmc_rot", THUMB_ROTATION_RETURN),), *lateral),
    ]
    for finger in FINGERS:
        adduction = LATERAL_NEGATIVE if finger in ("index", "middle") else LATERAL_POSITIVE
        records += [
            Spring(f"{finger}_mcp_spring", ((f"{finger}_mcp", EXTENSOR_MCP),), *dorsal),
            Spring(f"{finger}_pip_spring", ((f"{finger}_pip", EXTENSOR_PIP),), *dorsal),
            Spring(f"{finger}_dip_spring", ((f"{finger}_dip", EXTENSOR_DIP),), *distal),
            Spring(f"{finger}_abd_spring", ((f"{finger}_mcp_abd", adduction),), *lateral),
        ]
    return tuple(records)


# ---- vectorised tendon kinematics -------------------------------------------------------


@dataclass(frozen=True)
class _CrossingTable:
    """Every crossing of a set of tendons as flat arrays, for vectorised evaluation."""

    row: NDArray[np.intp]
    joint: NDArray[np.intp]
    L1: NDArray[np.float64]
    L2: NDArray[np.float64]
    base: NDArray[np.float64]  # pi - offset angle [rad]
    sign: NDArray[np.float64]
    rows: int

    @classmethod
    def build(cls, crossings: list[tuple[Crossing, ...]]) -> _CrossingTable:
        items = [
            (i, JOINT_NAMES.index(joint), routing)
            for i, record in enumerate(crossings)
            for joint, routing in record
        ]
        table = cls(
            row=np.array([i for i, _, _ in items], dtype=np.intp),
            joint=np.array([j for _, j, _ in items], dtype=np.intp),
            L1=np.array([r.L1 for _, _, r in items]),
            L2=np.array([r.L2 for _, _, r in items]),
            base=np.array([math.pi - r.offset_angle for _, _, r in items]),
            sign=np.array([r.sign for _, _, r in items]),
            rows=len(crossings),
        )
        for array in (table.row, table.joint, table.L1, table.L2, table.base, table.sign):
            array.flags.writeable = False
        return table

    def segments(
        self, theta: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Segment lengths [m] and dl/dtheta [m/rad], shape (..., n_crossings)."""
        alpha = self.base - self.sign * theta[..., self.joint]
        product = self.L1 * self.L2
        length = np.sqrt(np.maximum(self.L1**2 + self.L2**2 - 2.0 * product * np.cos(alpha), 0.0))
        derivative = -self.sign * product * np.sin(alpha) / length
        return length, derivative

    def lengths(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        length, _ = self.segments(theta)
        out = np.zeros(theta.shape[:-1] + (self.rows,))
        np.add.at(out, (..., self.row), length)  # type: ignore[arg-type]
        return out

    def jacobian(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        _, derivative = self.segments(theta)
        out = np.zeros(theta.shape[:-1] + (self.rows, len(JOINT_NAMES)))
        np.add.at(out, (..., self.row, self.joint), derivative)  # type: ignore[arg-type]
        return out


@lru_cache(maxsize=1)
def _channel_table() -> _CrossingTable:
    return _CrossingTable.build([c.crossings for c in channels()])


@lru_cache(maxsize=1)
def _spring_table() -> _CrossingTable:
    return _CrossingTable.build([s.crossings for s in springs()])


def joint_angle_array(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """The 21 joint angles as an array in :data:`JOINT_NAMES` order.

    Args:
        joint_angles: Either a mapping from joint name to angle in [rad] (joints not
            named are 0), or an array of shape ``(..., 21)`` in :data:`JOINT_NAMES`
            order, in [rad].

    Returns:
        Array of shape ``(..., 21)`` in [rad].

    Raises:
        UnknownName: A mapping names a joint that does not exist.
        InvalidInput: Wrong shape or non-finite values.
    """
    if isinstance(joint_angles, Mapping):
        theta = np.zeros(len(JOINT_NAMES))
        for name, value in joint_angles.items():
            if name not in JOINT_NAMES:
                raise UnknownName("joint", name, JOINT_NAMES)
            theta[JOINT_NAMES.index(name)] = value
    else:
        theta = np.array(joint_angles, dtype=float)
        if theta.ndim == 0 or theta.shape[-1] != len(JOINT_NAMES):
            raise InvalidInput(
                f"joint angles must have shape (..., {len(JOINT_NAMES)}) in JOINT_NAMES order, "
                f"got {theta.shape}"
            )
    if not np.all(np.isfinite(theta)):
        raise InvalidInput("joint angles must be finite")
    return theta


def tendon_lengths(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """Length of every channel's tendon over its joint crossings, Eq. (9).

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        Lengths in [m], shape ``(..., 32)`` in :func:`channels` order.
    """
    return _channel_table().lengths(joint_angle_array(joint_angles))


def moment_arms_full(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    r"""Moment-arm matrix :math:`M = \partial l / \partial \theta` over the 21 joints.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        :math:`M` in [m/rad], shape ``(..., 32, 21)``: rows in :func:`channels` order,
        columns in :data:`JOINT_NAMES` order. Negative where a tendon flexes a joint.
        Chain-rule with the coupling, :math:`R = M E`, for model coordinates.
    """
    return _channel_table().jacobian(joint_angle_array(joint_angles))


def spring_lengths(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """Length of every spring's tendon over its crossings, in [m], shape ``(..., n_springs)``.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).
    """
    return _spring_table().lengths(joint_angle_array(joint_angles))


def spring_moment_arms(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    r""":math:`\partial l_s / \partial \theta` of the springs, [m/rad], ``(..., n_springs, 21)``.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).
    """
    return _spring_table().jacobian(joint_angle_array(joint_angles))


@lru_cache(maxsize=1)
def _spring_constants() -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    records = springs()
    stiffness = np.array([s.stiffness for s in records])
    preload = np.array([s.preload for s in records])
    rest = _spring_table().lengths(np.zeros(len(JOINT_NAMES)))
    for array in (stiffness, preload, rest):
        array.flags.writeable = False
    return stiffness, preload, rest


def spring_tensions(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    r"""Tension of every spring, :math:`\max(0, t_0 + k (l - l(0)))`.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        Tensions in [N], shape ``(..., n_springs)`` in :func:`springs` order.
    """
    stiffness, preload, rest = _spring_constants()
    return np.maximum(preload + stiffness * (spring_lengths(joint_angles) - rest), 0.0)


def spring_torques(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """Joint torques the springs exert, :math:`-M_s^T t_s`.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        Torques in [N.m], shape ``(..., 21)`` in :data:`JOINT_NAMES` order (negative
        where a spring pulls a joint back towards extension).
    """
    theta = joint_angle_array(joint_angles)
    tensions = spring_tensions(theta)
    arms = _spring_table().jacobian(theta)
    return -np.einsum("...sj,...s->...j", arms, tensions)
