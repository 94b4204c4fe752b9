r"""Tendon geometry across one joint: the paper's Eq. (9)-(10).

A tendon crosses a revolute joint as a straight segment between two anchors (holes or
guides): one on the parent link at distance :math:`L_1` from the joint axis, one on the
child link at distance :math:`L_2`. Seen along the axis, the parent anchor lies
:math:`R_1` behind the axis along the parent link and :math:`d_1` off the link's centre
line, towards the tendon's side; the child anchor lies :math:`R_2` ahead along the child
link and :math:`d_2` off it (Fig. 8 of the paper). For a flexor, the angle at the axis
between the two anchors is

.. math::

    \alpha(\theta) = \pi - \theta - \arctan\frac{d_2}{R_2} - \arctan\frac{d_1}{R_1}
    \qquad\text{Eq. (9)}

and the segment has the law-of-cosines length and the moment arm (distance from the
axis to the segment)

.. math::

    l = \sqrt{L_1^2 + L_2^2 - 2 L_1 L_2 \cos\alpha}, \qquad
    h = \frac{L_1 L_2 \sin\alpha}{l} \qquad\text{Eq. (9), (10)}.

An extensor runs on the other side of the axis, so a positive joint angle opens the
angle instead: :math:`\alpha = \pi + \theta - \arctan(d_2/R_2) - \arctan(d_1/R_1)`.

**The moment arm is the derivative of the length.** Differentiating Eq. (9),

.. math::

    \frac{dl}{d\theta} = \frac{L_1 L_2 \sin\alpha}{l}\,\frac{d\alpha}{d\theta}
    = -s\,h, \qquad s = +1 \text{ (flexor)}, \; s = -1 \text{ (extensor)},

so the paper's :math:`h` of Eq. (10) is exactly :math:`-dl/d\theta` for a flexor and
:math:`+dl/d\theta` for an extensor: no approximation. :meth:`JointRouting.moment_arm`
returns :math:`h`, :meth:`JointRouting.length_derivative` returns :math:`dl/d\theta`.
A tension :math:`f` [N] in the tendon exerts the joint torque :math:`-f\,dl/d\theta`
[N.m] (it does work by shortening the tendon).

The formulas hold while :math:`0 < \alpha < \pi`: the segment then stays on the
tendon's own side of the axis. At :math:`\alpha = 0` or :math:`\pi` the segment runs
through the axis and :math:`h` changes sign; a real tendon would wrap over the knuckle
instead, which Eq. (9) does not model. :meth:`JointRouting.is_valid_over` checks a range.

Sign convention: "flexor" means the side of the joint towards which a positive joint
angle turns the child link, so the tendon shortens as the angle grows (palmar for the
flexion joints of this hand; radial for a finger's MCP ab/ad joint, whose positive
angle turns the finger towards the thumb; abduction for the thumb CMC ab/ad joint;
opposition for the thumb CMC rotation). "extensor" is the opposite side.

The values chosen for the CYJ Hand-0 and the reasons are in ``docs/tendon-routing.md``
and :mod:`cyjplan.tendons.channels`. Everything here is SI: lengths in [m], angles in
[rad].
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput

Side = Literal["flexor", "extensor"]
SIDES: tuple[str, ...] = ("flexor", "extensor")
Number = float | NDArray[np.float64]


def segment_lengths(
    L1: Number, L2: Number, base: Number, sign: Number, theta: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Eq. (9) and its derivative, vectorised: the one place the law is written.

    With :math:`\alpha = \beta - s\,\theta`, where :math:`\beta = \pi - \arctan(d_1/R_1) -
    \arctan(d_2/R_2)` (``base``),

    .. math::

        l = \sqrt{L_1^2 + L_2^2 - 2 L_1 L_2 \cos\alpha}, \qquad
        \frac{dl}{d\theta} = -s\,\frac{L_1 L_2 \sin\alpha}{l} = -s\,h.

    Every argument broadcasts against the others (one crossing and many angles, or a table of
    crossings and their joints' angles).

    Args:
        L1: Parent anchor distance from the axis, in [m].
        L2: Child anchor distance from the axis, in [m].
        base: :math:`\beta`, the interior angle at zero joint angle, in [rad].
        sign: :math:`s`: +1 flexor, -1 extensor.
        theta: Joint angle(s), in [rad].

    Returns:
        Segment lengths in [m] and :math:`dl/d\theta` in [m/rad].
    """
    alpha = base - sign * np.asarray(theta, dtype=float)
    product = np.multiply(L1, L2)
    squared = np.square(L1) + np.square(L2) - 2.0 * product * np.cos(alpha)
    length: NDArray[np.float64] = np.sqrt(np.maximum(squared, 0.0))
    derivative: NDArray[np.float64] = -sign * product * np.sin(alpha) / length
    return length, derivative


@dataclass(frozen=True)
class JointRouting:
    """Where one tendon crosses one joint (Eq. 9-10, Fig. 8).

    Attributes:
        L1: Distance from the joint axis to the anchor on the parent link, in [m].
        L2: Distance from the joint axis to the anchor on the child link, in [m].
        R1: Distance of the parent anchor behind the axis, along the parent link, in [m].
        R2: Distance of the child anchor ahead of the axis, along the child link, in [m].
        d1: Offset of the parent anchor from the link's centre line, towards the
            tendon's side, in [m].
        d2: Offset of the child anchor from the link's centre line, in [m].
        side: ``"flexor"`` (shortens as the joint angle grows) or ``"extensor"``
            (lengthens); see the module docstring for what that means at each joint.
    """

    L1: float
    L2: float
    R1: float
    R2: float
    d1: float
    d2: float
    side: Side = "flexor"

    def __post_init__(self) -> None:
        for field in ("L1", "L2", "R1", "R2", "d1", "d2"):
            value = getattr(self, field)
            if not isinstance(value, numbers.Real) or not math.isfinite(value):
                raise InvalidInput(f"JointRouting.{field} must be a finite number, got {value!r}")
            object.__setattr__(self, field, float(value))
        for field in ("L1", "L2", "R1", "R2"):
            if getattr(self, field) <= 0.0:
                raise InvalidInput(
                    f"JointRouting.{field} must be > 0 [m], got {getattr(self, field)}"
                )
        for field in ("d1", "d2"):
            if getattr(self, field) < 0.0:
                raise InvalidInput(
                    f"JointRouting.{field} must be >= 0 [m], got {getattr(self, field)}"
                )
        if self.side not in SIDES:
            raise InvalidInput(f"JointRouting.side must be one of {SIDES}, got {self.side!r}")

    @classmethod
    def from_holes(
        cls, R1: float, d1: float, R2: float, d2: float, side: Side = "flexor"
    ) -> JointRouting:
        r"""Routing through two holes, with the anchor distances they imply.

        The anchor distances are :math:`L_i = \sqrt{R_i^2 + d_i^2}`, which makes Eq. (9)
        exactly the straight segment between the holes at :math:`(-R_1, d_1)` on the
        parent and :math:`(R_2, d_2)` on the child (see :meth:`anchor_points`).

        Args:
            R1: Parent hole behind the axis, along the parent link, in [m].
            d1: Parent hole offset from the link centre line, in [m].
            R2: Child hole ahead of the axis, along the child link, in [m].
            d2: Child hole offset from the link centre line, in [m].
            side: ``"flexor"`` or ``"extensor"``.

        Returns:
            The routing.
        """
        return cls(math.hypot(R1, d1), math.hypot(R2, d2), R1, R2, d1, d2, side)

    def scaled(self, factor: float) -> JointRouting:
        """The same routing shape with every distance multiplied by ``factor``.

        Angles are unchanged, so lengths, travel and moment arms scale by ``factor``.

        Args:
            factor: Positive scale factor (dimensionless).

        Returns:
            The scaled routing.
        """
        if not math.isfinite(factor) or factor <= 0.0:
            raise InvalidInput(f"scale factor must be finite and > 0, got {factor!r}")
        return JointRouting(
            self.L1 * factor,
            self.L2 * factor,
            self.R1 * factor,
            self.R2 * factor,
            self.d1 * factor,
            self.d2 * factor,
            self.side,
        )

    @property
    def sign(self) -> float:
        """:math:`s = +1` for a flexor, :math:`-1` for an extensor (dimensionless)."""
        return 1.0 if self.side == "flexor" else -1.0

    @property
    def offset_angle(self) -> float:
        r""":math:`\arctan(d_1/R_1) + \arctan(d_2/R_2)` in [rad]."""
        return math.atan2(self.d1, self.R1) + math.atan2(self.d2, self.R2)

    def interior_angle(self, theta: ArrayLike) -> NDArray[np.float64]:
        r"""Angle :math:`\alpha` at the joint axis between the two anchors, Eq. (9).

        Args:
            theta: Joint angle(s) in [rad], any shape.

        Returns:
            :math:`\alpha` in [rad], same shape as ``theta``.
        """
        theta = np.asarray(theta, dtype=float)
        return self.base_angle - self.sign * theta

    @property
    def base_angle(self) -> float:
        r"""Interior angle :math:`\alpha` at zero joint angle, :math:`\pi -` the offset, [rad]."""
        return math.pi - self.offset_angle

    def _segment(self, theta: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return segment_lengths(self.L1, self.L2, self.base_angle, self.sign, theta)

    def length(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Length of the segment between the two anchors, Eq. (9).

        Args:
            theta: Joint angle(s) in [rad], any shape.

        Returns:
            Length(s) in [m], same shape as ``theta``.
        """
        return self._segment(theta)[0]

    def moment_arm(self, theta: ArrayLike) -> NDArray[np.float64]:
        r"""Moment arm :math:`h = L_1 L_2 \sin\alpha / l` of Eq. (10).

        Positive while the segment stays on the tendon's side of the axis
        (:math:`0 < \alpha < \pi`).

        Args:
            theta: Joint angle(s) in [rad], any shape.

        Returns:
            Moment arm(s) in [m], same shape as ``theta``.
        """
        return -self.sign * self._segment(theta)[1]

    def length_derivative(self, theta: ArrayLike) -> NDArray[np.float64]:
        r"""Exact derivative :math:`dl/d\theta = -s\,h` of the length.

        Args:
            theta: Joint angle(s) in [rad], any shape.

        Returns:
            :math:`dl/d\theta` in [m/rad], same shape as ``theta``: negative for a
            flexor (it shortens as the joint flexes), positive for an extensor.
        """
        return self._segment(theta)[1]

    def is_valid_over(self, lower: float, upper: float) -> bool:
        r"""Whether Eq. (9)-(10) hold over a joint range.

        True when :math:`0 < \alpha < \pi` on all of ``[lower, upper]``; the length is
        then strictly monotonic in the joint angle.

        Args:
            lower: Lower joint limit in [rad].
            upper: Upper joint limit in [rad].

        Returns:
            Whether the segment stays on the tendon's side of the axis.
        """
        alphas = self.interior_angle(np.array([lower, upper]))
        return bool(np.all(alphas > 0.0) and np.all(alphas < np.pi))

    def travel(self, lower: float, upper: float) -> float:
        r"""Length change of the segment over a joint range.

        Args:
            lower: Lower joint limit in [rad].
            upper: Upper joint limit in [rad].

        Returns:
            :math:`\max l - \min l` over the range, in [m].

        Raises:
            InvalidInput: If ``lower > upper`` or the routing is not valid over the
                range (see :meth:`is_valid_over`).
        """
        if not lower <= upper:
            raise InvalidInput(f"travel needs lower <= upper, got [{lower}, {upper}] [rad]")
        if not self.is_valid_over(lower, upper):
            raise InvalidInput(
                f"routing {self} runs through the joint axis within [{lower}, {upper}] [rad]"
            )
        ends = self.length(np.array([lower, upper]))
        return float(abs(ends[1] - ends[0]))

    def anchor_points(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Anchor positions that reproduce Eq. (9) as a straight segment.

        Coordinates are in the joint's plane, origin on the axis: first along the link
        (distal positive), second across it, positive towards the tendon's side (palmar
        for a finger flexor). The parent anchor is given in the parent link frame, the
        child anchor in the child link frame at zero joint angle. The distance between
        them is :meth:`length` for every joint angle when the child frame turns by the
        joint angle towards the ``"flexor"`` side.

        Returns:
            ``((x1, y1), (x2, y2))`` in [m].
        """
        phi1 = math.atan2(self.d1, self.R1)
        phi2 = math.atan2(self.d2, self.R2)
        parent = (-self.L1 * math.cos(phi1), self.L1 * math.sin(phi1))
        child = (self.L2 * math.cos(phi2), self.L2 * math.sin(phi2))
        return parent, child
