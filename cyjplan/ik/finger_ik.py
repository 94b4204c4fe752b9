r"""The paper's finger inverse kinematics (Eq. 6-8): :func:`finger_ik`.

In the frame of a finger's MCP ab/ad joint (fixed to the palm) the fingertip is (Eq. 3-5)

.. math::

    r = a_2 c_2 + a_3 c_{23} + a_4 c_{234}, \quad x = r \cos\theta_1, \quad
    y = r \sin\theta_1, \quad z = -(a_2 s_2 + a_3 s_{23} + a_4 s_{234})

with :math:`\theta_4 = k \theta_3` (Eq. 1). Inverting it:

1. :math:`\theta_1 = \arctan(y / x)` (Eq. 6), and :math:`r = x / \cos\theta_1` (Eq. 7), which
   keeps the sign of :math:`r` (negative when the fingertip curls behind the MCP).
2. The distance :math:`d^2 = r^2 + z^2` from the MCP fixes :math:`\theta_3` alone (Eq. 8,
   written for any k):

   .. math::

       \frac{\cos k\theta_3}{a_2} + \frac{\cos (1+k)\theta_3}{a_3} + \frac{\cos\theta_3}{a_4}
       = \frac{d^2 - a_2^2 - a_3^2 - a_4^2}{2 a_2 a_3 a_4}

   The left side decreases monotonically over the PIP range, so a bracketing root finder
   gives the unique :math:`\theta_3`.
3. :math:`\theta_2` by Newton (Gauss-Newton) iteration on Eq. 3 and 5 together.

The thumb has no such closed form: its target is reached by iterating the QP differential IK
(:func:`~cyjplan.ik.solve_ik`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import brentq, least_squares

from ..exceptions import InvalidInput, UnknownName, Unreachable
from ..hand import Hand
from ..model.spec import FINGERS
from .configuration import Configuration
from .converge import converge
from .limits import ConfigurationLimit
from .tasks import FrameTask, PostureTask

#: Joint-space tolerance on the ranges [rad]: a solution this far outside still counts.
RANGE_TOLERANCE = 1e-9


class _Finger:
    """The D-H data of one finger, read from the hand model (SI units)."""

    def __init__(self, hand: Hand, digit: str):
        spec = hand.spec
        joints = {j.name: j for j in spec.joints}
        self.digit = digit
        self.names = (f"{digit}_mcp_abd", f"{digit}_mcp", f"{digit}_pip", f"{digit}_dip")
        self.a2 = float(joints[self.names[2]].xyz[0])
        self.a3 = float(joints[self.names[3]].xyz[0])
        distal = spec.link(f"{digit}_distal")
        self.a4 = float(dict(distal.sites)[f"{digit}_tip"][0])
        mimic = joints[self.names[3]].mimic
        self.k = float(mimic[1]) if mimic is not None else spec.coupling_k
        self.lower = np.array([joints[n].lower for n in self.names[:3]])
        self.upper = np.array([joints[n].upper for n in self.names[:3]])
        # The DIP range caps theta_3 too: theta_4 = k theta_3 <= its upper limit.
        dip = joints[self.names[3]]
        self.upper[2] = min(self.upper[2], dip.upper / self.k)
        self.base = hand.model.jointPlacements[hand.model.getJointId(self.names[0])].copy()

    def local_tip(self, angles: np.ndarray) -> np.ndarray:
        """Eq. 3-5: fingertip in the MCP ab/ad frame [m] for (theta_1, theta_2, theta_3)."""
        t1, t2, t3 = angles
        t23 = t2 + t3
        t234 = t23 + self.k * t3
        r = self.a2 * np.cos(t2) + self.a3 * np.cos(t23) + self.a4 * np.cos(t234)
        z = -(self.a2 * np.sin(t2) + self.a3 * np.sin(t23) + self.a4 * np.sin(t234))
        return np.array([r * np.cos(t1), r * np.sin(t1), z])

    def tip(self, angles: np.ndarray) -> np.ndarray:
        """Fingertip in the palm frame [m]."""
        return self.base.act(self.local_tip(angles))

    def eq8_left(self, t3: float) -> float:
        """Left side of Eq. 8 [1/m]."""
        k = self.k
        return (
            np.cos(k * t3) / self.a2 + np.cos((1.0 + k) * t3) / self.a3 + np.cos(t3) / self.a4
        )

    def solve(self, local: np.ndarray) -> np.ndarray | None:
        """Eq. 6-8 for a target in the MCP frame; None if outside the joint ranges."""
        x, y, z = local
        scale = self.a2 + self.a3 + self.a4
        if abs(x) < 1e-12 * scale:
            if abs(y) > 1e-12 * scale:
                return None  # would need theta_1 = +-90 deg
            t1, r = 0.0, 0.0
        else:
            t1 = float(np.arctan(y / x))  # Eq. 6
            r = float(x / np.cos(t1))  # Eq. 7
        if not self.lower[0] - RANGE_TOLERANCE <= t1 <= self.upper[0] + RANGE_TOLERANCE:
            return None
        rhs = (r * r + z * z - self.a2**2 - self.a3**2 - self.a4**2) / (
            2.0 * self.a2 * self.a3 * self.a4
        )
        lo, hi = self.lower[2], self.upper[2]
        f_lo, f_hi = self.eq8_left(lo) - rhs, self.eq8_left(hi) - rhs
        if abs(f_lo) < 1e-12:
            t3 = lo
        elif abs(f_hi) < 1e-12:
            t3 = hi
        elif f_lo * f_hi > 0.0:
            return None  # too near to or too far from the MCP
        else:
            t3 = float(brentq(lambda t: self.eq8_left(t) - rhs, lo, hi, xtol=1e-15, rtol=1e-15))
        t4 = self.k * t3
        # The chain with theta_2 = 0, then rotate it onto (r, -z): Newton on Eq. 3 and 5.
        px = self.a2 + self.a3 * np.cos(t3) + self.a4 * np.cos(t3 + t4)
        py = self.a3 * np.sin(t3) + self.a4 * np.sin(t3 + t4)
        target = np.array([r, -z])
        t2 = 0.5 * (self.lower[1] + self.upper[1])
        for _ in range(50):
            c, s = np.cos(t2), np.sin(t2)
            residual = np.array([c * px - s * py, s * px + c * py]) - target
            jacobian = np.array([-s * px - c * py, c * px - s * py])
            step = -float(jacobian @ residual) / float(jacobian @ jacobian)
            t2 += step
            if abs(step) < 1e-15:
                break
        t2 = float(np.arctan2(np.sin(t2), np.cos(t2)))
        if not self.lower[1] - RANGE_TOLERANCE <= t2 <= self.upper[1] + RANGE_TOLERANCE:
            return None
        angles = np.clip(np.array([t1, t2, t3]), self.lower, self.upper)
        return angles

    def distance_to_workspace(self, target: np.ndarray) -> float:
        """Distance [m] from a palm-frame point to the finger's reachable set (bounded LSQ)."""
        best = np.inf
        grid = np.linspace(0.15, 0.85, 3)
        starts = [self.lower + (self.upper - self.lower) * np.array([a, b, c])
                  for a in (0.5,) for b in grid for c in grid]
        for start in starts:
            fit = least_squares(
                lambda angles: self.tip(angles) - target, start, bounds=(self.lower, self.upper),
                xtol=1e-14, ftol=1e-14, gtol=1e-14,
            )
            best = min(best, float(np.linalg.norm(fit.fun)))
        return best


def fingertip_position(hand: Hand, digit: str, angles: Sequence[float]) -> np.ndarray:
    """The paper's forward kinematics (Eq. 3-5, with Eq. 1) in the palm frame.

    Args:
        hand: The hand.
        digit: ``"index"``, ``"middle"``, ``"ring"`` or ``"little"``.
        angles: (theta_1, theta_2, theta_3) = MCP ab/ad, MCP flexion, PIP [rad].

    Returns:
        The fingertip position [m], palm frame.
    """
    if digit not in FINGERS:
        raise UnknownName("finger", digit, FINGERS)
    return _Finger(hand, digit).tip(np.asarray(angles, dtype=float))


def finger_ik(
    hand: Hand,
    digit: str,
    target: Sequence[float] | np.ndarray,
    q: np.ndarray | None = None,
    tolerance: float = 1e-6,
) -> np.ndarray:
    """Joint angles putting a digit's tip (site ``{digit}_tip``) on a target point.

    Fingers use the paper's closed form (Eq. 6-8, see the module docstring), which is exact
    and unique. The thumb (5 joints for 3 coordinates) iterates the QP IK from ``q`` (and a
    few other starts) within the joint ranges.

    Args:
        hand: The hand (coupled or uncoupled; in the uncoupled model DIP = k PIP is set too).
        digit: One of ``hand.digits``.
        target: Fingertip position [m] in the palm frame.
        q: Configuration [rad] whose other coordinates the result keeps; default the open
            hand (all zero).
        tolerance: Thumb only: largest accepted tip error [m].

    Returns:
        A full configuration (nq,) [rad]: ``q`` with only this digit's coordinates replaced.

    Raises:
        Unreachable: The target is outside the digit's workspace; ``distance`` says how far
            [m] (fingers: exact distance to the reachable set; thumb: the smallest tip error
            the iterations reached, an upper bound).
    """
    target = np.asarray(target, dtype=float)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise InvalidInput(f"target must be 3 finite numbers [m], got {target!r}")
    base = hand.neutral() if q is None else hand.check_q(q).copy()
    if digit == "thumb":
        return _thumb_ik(hand, target, base, tolerance)
    if digit not in FINGERS:
        raise UnknownName("digit", digit, hand.digits)
    finger = _Finger(hand, digit)
    angles = finger.solve(np.asarray(finger.base.actInv(target)))
    if angles is None:
        distance = finger.distance_to_workspace(target)
        raise Unreachable(
            f"{digit} tip target {np.round(target * 1e3, 3).tolist()} mm is outside the "
            f"{digit} workspace by {distance * 1e3:.3f} mm",
            max(distance, 0.0),
        )
    for name, angle in zip(finger.names[:3], angles, strict=True):
        base[hand.joint_index(name)] = angle
    if not hand.coupled:
        base[hand.joint_index(finger.names[3])] = finger.k * angles[2]
    return base


def _thumb_ik(hand: Hand, target: np.ndarray, q: np.ndarray, tolerance: float) -> np.ndarray:
    """QP-IK fallback for the thumb tip; keeps the other digits of ``q``."""
    thumb = [hand.joint_index(n) for n in hand.digit_joints("thumb") if n in hand.q_names]
    middle = 0.5 * (hand.lower + hand.upper)
    starts = [q.copy()]
    for fraction in (0.5, 0.25, 0.75):
        start = q.copy()
        start[thumb] = (hand.lower + fraction * (hand.upper - hand.lower))[thumb]
        starts.append(start)
    task = FrameTask("thumb_tip", position_cost=1.0, orientation_cost=0.0)
    task.set_position_target(target)
    posture = PostureTask(cost=1e-4)
    posture.set_target(middle)
    limits = [ConfigurationLimit(hand, gain=0.9)]

    def release_posture(step: int, configuration: Configuration) -> None:
        if float(np.linalg.norm(task.compute_error(configuration)[:3])) < 1e-3:
            posture.set_target(configuration.q)  # stop biasing near the end

    best_error, best_q = np.inf, q
    for start in starts:
        configuration = Configuration(hand, np.clip(start, hand.lower, hand.upper))
        converge(configuration, [task, posture], 1.0, damping=1e-9, limits=limits,
                 max_steps=200, tolerance=1e-12, bounds=(hand.lower, hand.upper),
                 after_step=release_posture)
        error = float(np.linalg.norm(task.compute_error(configuration)[:3]))
        posture.set_target(middle)
        if error < best_error:
            best_error, best_q = error, configuration.q.copy()
        if best_error <= tolerance:
            break
    if best_error > tolerance:
        raise Unreachable(
            f"thumb tip target {np.round(target * 1e3, 3).tolist()} mm not reached: the QP IK "
            f"stopped {best_error * 1e3:.3f} mm away (the thumb workspace ends there or "
            "nearer)",
            best_error,
        )
    result = q.copy()
    result[thumb] = best_q[thumb]
    return result

