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
in ``docs/tendon-routing.md``; the values themselves (routing designs, channel
crossings, springs) are the ``[routing]``, ``[channels]``, ``[springs]`` and
``[spring_types]`` tables of ``robots/cyj_hand0/actuation.toml``
(:mod:`~cyjplan.tendons.actuation_spec` reads them). In short: the middle-phalanx
flexor's PIP crossing (``flexor_main``) shortens 16.86 mm over 0-110 deg with a moment arm
rising from 5.1 mm to 10.7 mm over 0-90 deg (the paper's two facts); a tendon bound for a distal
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

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import UnknownName
from ..model.spec import DIGITS, FINGERS, JOINT_NAMES
from .actuation_spec import (
    Channel,
    Kind,
    LazyMapping,
    Spring,
    default_actuation_spec,
    joint_ranges,
)
from .crossings import Crossing, TendonTables, check_angles
from .routing import JointRouting

__all__ = [
    "DIGITS", "FINGERS", "JOINT_NAMES", "JOINT_RANGES", "Channel", "Crossing", "Kind", "Spring",
    "channel", "channel_names", "channels", "joint_angle_array", "moment_arms_full", "routing",
    "spring_lengths", "spring_moment_arms", "spring_tensions", "spring_torques", "springs",
    "tendon_breaking_tension", "tendon_lengths", "tendon_stiffness",
]


JOINT_RANGES: Mapping[str, tuple[float, float]] = LazyMapping(joint_ranges)
"""Joint ranges ``(lower, upper)`` in [rad] the strokes are sized for.

Read from the hand spec (``hand.toml``, Table I + design) when first used: a change of a range
there (the thumb's, say) changes every channel's travel here.
"""


def routing(name: str) -> JointRouting:
    """The routing design ``name`` of ``actuation.toml`` ``[routing]`` (e.g. ``"flexor_main"``).

    Raises:
        UnknownName: With the valid design names.
    """
    designs = default_actuation_spec().routing
    if name not in designs:
        raise UnknownName("routing design", name, tuple(designs))
    return designs[name]


def tendon_stiffness() -> float:
    """Axial stiffness of a tendon between its actuator and the hand, in [N/m] [design]."""
    return default_actuation_spec().tendon_stiffness


def tendon_breaking_tension() -> float:
    """Nominal breaking pull of the 0.55 mm fishing-line tendon: 40 kgf = 392 [N]."""
    return default_actuation_spec().tendon_breaking_tension


def channels() -> tuple[Channel, ...]:
    """The 32 channels: 15 motor (digit by digit) then 17 SMA, in a fixed order."""
    return default_actuation_spec().channels


def channel_names() -> tuple[str, ...]:
    """Names of :func:`channels`, in order."""
    return default_actuation_spec().channel_names


def channel(name: str) -> Channel:
    """The channel called ``name``.

    Raises:
        UnknownName: With the valid channel names.
    """
    return default_actuation_spec().channel(name)


def springs() -> tuple[Spring, ...]:
    """The return springs, digit by digit."""
    return default_actuation_spec().springs


def _tables() -> TendonTables:
    return default_actuation_spec().tables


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
    check_angles(theta)
    return theta


def tendon_lengths(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """Length of every channel's tendon over its joint crossings, Eq. (9).

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        Lengths in [m], shape ``(..., 32)`` in :func:`channels` order.
    """
    return _tables().channels.lengths(joint_angle_array(joint_angles))


def moment_arms_full(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    r"""Moment-arm matrix :math:`M = \partial l / \partial \theta` over the 21 joints.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        :math:`M` in [m/rad], shape ``(..., 32, 21)``: rows in :func:`channels` order,
        columns in :data:`JOINT_NAMES` order. Negative where a tendon flexes a joint.
        Chain-rule with the coupling, :math:`R = M E`, for model coordinates.
    """
    return _tables().channels.jacobian(joint_angle_array(joint_angles))


def spring_lengths(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """Length of every spring's tendon over its crossings, in [m], shape ``(..., n_springs)``.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).
    """
    return _tables().springs.lengths(joint_angle_array(joint_angles))


def spring_moment_arms(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    r""":math:`\partial l_s / \partial \theta` of the springs, [m/rad], ``(..., n_springs, 21)``.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).
    """
    return _tables().springs.jacobian(joint_angle_array(joint_angles))


def spring_tensions(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    r"""Tension of every spring, :math:`\max(0, t_0 + k (l - l(0)))`.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        Tensions in [N], shape ``(..., n_springs)`` in :func:`springs` order.
    """
    return _tables().spring_tensions(joint_angle_array(joint_angles))


def spring_torques(joint_angles: Mapping[str, float] | ArrayLike) -> NDArray[np.float64]:
    """Joint torques the springs exert, :math:`-M_s^T t_s`.

    Args:
        joint_angles: The 21 joint angles in [rad] (see :func:`joint_angle_array`).

    Returns:
        Torques in [N.m], shape ``(..., 21)`` in :data:`JOINT_NAMES` order (negative
        where a spring pulls a joint back towards extension).
    """
    return _tables().spring_torques(joint_angle_array(joint_angles))
