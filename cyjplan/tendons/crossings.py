r"""Every joint crossing of a set of tendons as flat arrays: lengths and moment arms at once.

A tendon's length over its crossings is the sum of their Eq. (9) segments
(:func:`~cyjplan.tendons.routing.segment_lengths`, the one kernel); its moment arms
:math:`M = \partial l / \partial \theta` gather the segments' derivatives on their joints.
:class:`CrossingTable` holds one set of tendons (the channels, or the springs);
:class:`TendonTables` the channels and the springs of an actuation spec, with the springs'
law :math:`t = \max(0, t_0 + k (l - l(0)))`.

Joint angles ``theta`` are in [rad], shape ``(..., n_joints)`` in the table's joint order;
lengths in [m], moment arms in [m/rad], tensions in [N], torques in [N.m].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidInput, UnknownName
from ..model.spec import JOINT_NAMES
from .routing import JointRouting, segment_lengths

Crossing = tuple[str, JointRouting]


def check_angles(theta: NDArray[np.float64], order: str = "JOINT_NAMES") -> None:
    """Check joint angles [rad] of shape ``(..., 21)`` (``order`` names the column order).

    Raises:
        InvalidInput: Wrong shape or non-finite values.
    """
    if theta.ndim == 0 or theta.shape[-1] != len(JOINT_NAMES):
        raise InvalidInput(
            f"joint angles must have shape (..., {len(JOINT_NAMES)}) in {order} order, "
            f"got {theta.shape}"
        )
    if not np.all(np.isfinite(theta)):
        raise InvalidInput("joint angles must be finite")


def _frozen(values: Sequence[float] | Sequence[int], dtype: type) -> NDArray[Any]:
    array: NDArray[Any] = np.array(values, dtype=dtype)
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class CrossingTable:
    """The crossings of ``rows`` tendons, one entry per (tendon, joint) crossing.

    Attributes:
        row: Tendon index of each crossing.
        joint: Joint index (column of ``theta``) of each crossing.
        L1: Parent anchor distances, in [m].
        L2: Child anchor distances, in [m].
        base: Interior angles at zero joint angle, in [rad].
        sign: +1 flexor side, -1 extensor side.
        rows: Number of tendons.
        joints: Number of joint angles.
    """

    row: NDArray[np.intp]
    joint: NDArray[np.intp]
    L1: NDArray[np.float64]
    L2: NDArray[np.float64]
    base: NDArray[np.float64]
    sign: NDArray[np.float64]
    rows: int
    joints: int

    @classmethod
    def build(
        cls, crossings: Sequence[Sequence[Crossing]], joint_names: Sequence[str] = JOINT_NAMES
    ) -> CrossingTable:
        """The table of tendons given as their crossings, over ``joint_names``.

        Raises:
            UnknownName: A crossing names a joint not in ``joint_names``.
        """
        names = list(joint_names)
        items = []
        for i, record in enumerate(crossings):
            for joint, routing in record:
                if joint not in names:
                    raise UnknownName("joint", joint, names)
                items.append((i, names.index(joint), routing))
        return cls(
            row=_frozen([i for i, _, _ in items], np.intp),
            joint=_frozen([j for _, j, _ in items], np.intp),
            L1=_frozen([r.L1 for _, _, r in items], float),
            L2=_frozen([r.L2 for _, _, r in items], float),
            base=_frozen([r.base_angle for _, _, r in items], float),
            sign=_frozen([r.sign for _, _, r in items], float),
            rows=len(crossings),
            joints=len(names),
        )

    def segments(
        self, theta: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Segment lengths [m] and dl/dtheta [m/rad], shape (..., n_crossings)."""
        return segment_lengths(self.L1, self.L2, self.base, self.sign, theta[..., self.joint])

    def lengths(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        """Tendon lengths over the crossings, in [m], shape ``(..., rows)``."""
        length, _ = self.segments(theta)
        out = np.zeros(theta.shape[:-1] + (self.rows,))
        np.add.at(out, (..., self.row), length)  # type: ignore[arg-type]
        return out

    def jacobian(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        r""":math:`\partial l / \partial \theta`, in [m/rad], shape ``(..., rows, joints)``."""
        _, derivative = self.segments(theta)
        out = np.zeros(theta.shape[:-1] + (self.rows, self.joints))
        np.add.at(out, (..., self.row, self.joint), derivative)  # type: ignore[arg-type]
        return out


class TendonTables:
    """The channels' and the springs' crossing tables, and the springs' law.

    Args:
        channels: Per channel, its crossings.
        springs: Per spring, its crossings.
        stiffness: Spring rates :math:`k`, in [N/m].
        preload: Spring tensions at zero joint angles :math:`t_0`, in [N].
        joint_names: The joint order of ``theta``.
    """

    def __init__(
        self,
        channels: Sequence[Sequence[Crossing]],
        springs: Sequence[Sequence[Crossing]],
        stiffness: Sequence[float],
        preload: Sequence[float],
        joint_names: Sequence[str] = JOINT_NAMES,
    ):
        self.channels = CrossingTable.build(channels, joint_names)
        self.springs = CrossingTable.build(springs, joint_names)
        self.stiffness = _frozen(stiffness, float)
        self.preload = _frozen(preload, float)
        rest = self.springs.lengths(np.zeros(len(joint_names)))
        rest.flags.writeable = False
        self.rest: NDArray[np.float64] = rest

    def spring_tensions(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        r"""Tension of every spring, :math:`\max(0, t_0 + k (l - l(0)))`, in [N]."""
        return np.maximum(
            self.preload + self.stiffness * (self.springs.lengths(theta) - self.rest), 0.0
        )

    def spring_torques(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        """Joint torques the springs exert, :math:`-M_s^T t_s`, in [N.m], ``(..., joints)``."""
        tensions = self.spring_tensions(theta)
        arms = self.springs.jacobian(theta)
        return -np.einsum("...sj,...s->...j", arms, tensions)
