r"""A timed joint trajectory of the hand: :class:`Trajectory`.

Samples :math:`(t_i, q_i)` with a phase label on each, and optionally the wrist pose (the
palm frame's placement in the object frame, a 4x4 matrix). Between samples the motion is
linear in the joint coordinates and in the wrist's translation, and a geodesic (slerp) in the
wrist's rotation.

**Phase labels.** ``phases[i]`` names the motion that *arrives* at sample ``i``: the segment
from sample ``i - 1`` to sample ``i`` belongs to phase ``phases[i]`` (``phases[0]`` names the
starting state, e.g. ``"open"``). :func:`cyjplan.plan_motion` labels ``open``, ``preshape``,
``approach``, ``close:<digit>``, ``squeeze``, ``lift``; :func:`gesture_trajectory` labels
``open``, ``gesture``, ``hold``.

The times of a trajectory are a nominal timing. :func:`cyjplan.compile_schedule` keeps the
path and the phases and re-times the motion to what the actuators can do; it keeps the
duration of segments in which the hand does not move (holds, wrist motions).

Units: [s], [rad], [m].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput, OutOfLimits
from ..hand import Hand

JOINT_SPEED = np.radians(30.0)
"""Nominal joint speed [rad/s] of :meth:`Trajectory.from_waypoints` when no times are given."""


class PhaseSpan(NamedTuple):
    """A maximal run of samples with one phase label.

    Attributes:
        phase: The label.
        first: Index of the first sample of the run.
        last: Index of the last sample of the run (inclusive).
    """

    phase: str
    first: int
    last: int

    @property
    def start_sample(self) -> int:
        """Index of the sample the phase's motion starts from (``first - 1``, or 0)."""
        return max(self.first - 1, 0)


def _read_only(array: NDArray[Any]) -> NDArray[Any]:
    array.flags.writeable = False
    return array


@dataclass(frozen=True, eq=False)
class Trajectory:
    """An immutable joint trajectory (see the module docstring).

    Attributes:
        times: Sample times [s], shape (n,), non-decreasing.
        q: Configurations [rad], shape (n, nq), in ``hand.q_names`` order.
        phases: One phase label per sample.
        wrist: Wrist poses, shape (n, 4, 4): the palm frame in the object frame [m], or None.
        q_names: Names of the columns of ``q`` (empty: unknown).
        description: What the trajectory is (``"gesture 01100"``, ``"cylindrical on can"``).
    """

    times: NDArray[np.float64]
    q: NDArray[np.float64]
    phases: tuple[str, ...]
    wrist: NDArray[np.float64] | None = None
    q_names: tuple[str, ...] = ()
    description: str = field(default="")

    def __post_init__(self) -> None:
        try:
            times = np.array(self.times, dtype=float)
            q = np.array(self.q, dtype=float)
        except (TypeError, ValueError) as e:
            raise InvalidInput(f"trajectory times and q must be numbers: {e}") from e
        if times.ndim != 1 or len(times) == 0:
            raise InvalidInput(f"times must be a non-empty 1-D array [s], got shape {times.shape}")
        if not np.all(np.isfinite(times)):
            raise InvalidInput("times must be finite [s]")
        if np.any(np.diff(times) < 0.0):
            index = int(np.flatnonzero(np.diff(times) < 0.0)[0]) + 1
            raise InvalidInput(
                f"times must be non-decreasing; times[{index}] = {times[index]:.6g} s comes "
                f"before times[{index - 1}] = {times[index - 1]:.6g} s"
            )
        if q.ndim != 2 or q.shape[0] != len(times):
            raise InvalidInput(
                f"q must have shape (n, nq) with n = len(times) = {len(times)}, got {q.shape}"
            )
        if not np.all(np.isfinite(q)):
            raise InvalidInput("q must be finite [rad]")
        phases = tuple(self.phases)
        if len(phases) != len(times) or not all(isinstance(p, str) and p for p in phases):
            raise InvalidInput(
                f"phases must be {len(times)} non-empty strings (one per sample), got "
                f"{len(phases)}"
            )
        wrist = None
        if self.wrist is not None:
            wrist = np.array(self.wrist, dtype=float)
            if wrist.shape != (len(times), 4, 4):
                raise InvalidInput(f"wrist must have shape ({len(times)}, 4, 4), got {wrist.shape}")
            if not np.all(np.isfinite(wrist)) or not np.allclose(wrist[:, 3], [0, 0, 0, 1]):
                raise InvalidInput("wrist poses must be finite homogeneous 4x4 matrices")
            rotations = wrist[:, :3, :3]
            products = np.einsum("nji,njk->nik", rotations, rotations)
            if not np.allclose(products, np.eye(3), atol=1e-6):
                raise InvalidInput("wrist rotations must be orthonormal")
        names = tuple(self.q_names)
        if names and len(names) != q.shape[1]:
            raise InvalidInput(f"q_names names {len(names)} columns, q has {q.shape[1]}")
        object.__setattr__(self, "times", _read_only(times))
        object.__setattr__(self, "q", _read_only(q))
        object.__setattr__(self, "phases", phases)
        object.__setattr__(self, "wrist", None if wrist is None else _read_only(wrist))
        object.__setattr__(self, "q_names", names)

    # ---- construction -----------------------------------------------------------------------
    @classmethod
    def from_waypoints(
        cls,
        hand: Hand,
        qs: Sequence[ArrayLike],
        times: ArrayLike | None = None,
        phases: Sequence[str] | None = None,
        wrist: ArrayLike | None = None,
        description: str = "",
        speed: float = JOINT_SPEED,
    ) -> Trajectory:
        """A trajectory through configurations, checked against the hand.

        Args:
            hand: The hand (shapes and joint ranges are checked against it).
            qs: The configurations [rad], each of shape (nq,).
            times: Their times [s]; default: starting at 0, each segment as long as its
                largest joint change at ``speed``.
            phases: One label per waypoint; default ``"open"`` then ``"move"``.
            wrist: Wrist poses (n, 4, 4) [m], or None.
            description: What the trajectory is.
            speed: Nominal joint speed for the default times [rad/s].

        Raises:
            InvalidInput: Wrong shapes, non-finite values, decreasing times.
            OutOfLimits: A configuration outside the joint ranges.
        """
        if len(qs) == 0:
            raise InvalidInput("a trajectory needs at least one waypoint")
        q = np.array([hand.check_q(np.asarray(x, dtype=float)) for x in qs])
        if times is None:
            if not speed > 0.0:
                raise InvalidInput(f"speed must be > 0 [rad/s], got {speed}")
            steps = np.abs(np.diff(q, axis=0)).max(axis=1) if len(q) > 1 else np.zeros(0)
            times = np.concatenate([[0.0], np.cumsum(np.maximum(steps / speed, 1e-3))])
        labels = tuple(phases) if phases is not None else ("open",) + ("move",) * (len(q) - 1)
        trajectory = cls(np.asarray(times, dtype=float), q, labels,
                         None if wrist is None else np.asarray(wrist, dtype=float),
                         hand.q_names, description)
        return trajectory.check(hand)

    @classmethod
    def from_samples(cls, samples: Any, description: str = "") -> Trajectory:
        """Convert anything with ``times``, ``q``, ``phases`` (and optionally ``wrist``).

        A :class:`Trajectory` is returned as it is; e.g. :class:`cyjplan.motion.MotionSamples`
        is converted.
        """
        if isinstance(samples, Trajectory):
            return samples
        try:
            times, q, phases = samples.times, samples.q, samples.phases
        except AttributeError as e:
            raise InvalidInput(
                f"expected a Trajectory or an object with times, q and phases, got "
                f"{type(samples).__name__}"
            ) from e
        return cls(times, q, tuple(phases), getattr(samples, "wrist", None),
                   tuple(getattr(samples, "q_names", ())),
                   description or str(getattr(samples, "description", "")))

    # ---- queries ----------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of samples."""
        return len(self.times)

    @property
    def nq(self) -> int:
        """Number of configuration coordinates."""
        return int(self.q.shape[1])

    @property
    def start(self) -> float:
        """Time of the first sample [s]."""
        return float(self.times[0])

    @property
    def end(self) -> float:
        """Time of the last sample [s]."""
        return float(self.times[-1])

    @property
    def duration(self) -> float:
        """``end - start`` [s]."""
        return self.end - self.start

    @property
    def final(self) -> NDArray[np.float64]:
        """The last configuration [rad] (read-only)."""
        return self.q[-1]

    def _locate(self, t: float) -> tuple[int, float]:
        """Segment index i (from sample i to i + 1) and the fraction along it."""
        if not np.isfinite(t):
            raise InvalidInput(f"t must be finite [s], got {t}")
        if self.n == 1 or t <= self.times[0]:
            return 0, 0.0
        if t >= self.times[-1]:
            return self.n - 2, 1.0
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        span = self.times[i + 1] - self.times[i]
        return i, (t - self.times[i]) / span if span > 0.0 else 1.0

    def at(self, t: float) -> NDArray[np.float64]:
        """Configuration [rad] at time ``t`` [s] (held before the start and after the end)."""
        if self.n == 1:
            return self.q[0].copy()
        i, s = self._locate(float(t))
        return (1.0 - s) * self.q[i] + s * self.q[i + 1]

    def wrist_at(self, t: float) -> NDArray[np.float64] | None:
        """Wrist pose (4x4) [m] at time ``t`` [s], or None when the trajectory has none."""
        if self.wrist is None:
            return None
        if self.n == 1:
            return self.wrist[0].copy()
        i, s = self._locate(float(t))
        a, b = self.wrist[i], self.wrist[i + 1]
        out = np.eye(4)
        out[:3, :3] = a[:3, :3] @ pin.exp3(s * pin.log3(a[:3, :3].T @ b[:3, :3]))
        out[:3, 3] = (1.0 - s) * a[:3, 3] + s * b[:3, 3]
        return out

    def phase_at(self, t: float) -> str:
        """Phase label of the motion at time ``t`` [s]."""
        if self.n == 1 or t <= self.times[0]:
            return self.phases[0]
        i, _ = self._locate(float(t))
        return self.phases[i + 1]

    def phase_spans(self) -> tuple[PhaseSpan, ...]:
        """The maximal runs of equal phase labels, in order."""
        spans: list[PhaseSpan] = []
        first = 0
        for i in range(1, self.n + 1):
            if i == self.n or self.phases[i] != self.phases[first]:
                spans.append(PhaseSpan(self.phases[first], first, i - 1))
                first = i
        return tuple(spans)

    def retimed(self, times: ArrayLike) -> Trajectory:
        """The same samples at new times [s]."""
        return Trajectory(np.asarray(times, dtype=float), self.q, self.phases, self.wrist,
                          self.q_names, self.description)

    def check(self, hand: Hand, tolerance: float = 1e-6) -> Trajectory:
        """Check the trajectory against the hand: coordinates and joint ranges.

        Args:
            hand: The hand.
            tolerance: Allowed excursion beyond a joint range [rad].

        Returns:
            The trajectory itself.

        Raises:
            InvalidInput: ``q`` has the wrong number of columns or names other coordinates.
            OutOfLimits: A sample outside the joint ranges.
        """
        if self.nq != hand.nq:
            raise InvalidInput(
                f"the trajectory has {self.nq} coordinates, the hand {hand.nq} ({hand!r})"
            )
        if self.q_names and self.q_names != hand.q_names:
            raise InvalidInput(
                f"the trajectory's coordinates {self.q_names} are not the hand's {hand.q_names}"
            )
        lower = np.array([j.lower for j in hand.spec.joints]) - tolerance
        upper = np.array([j.upper for j in hand.spec.joints]) + tolerance
        angles = self.q @ hand.coupling_matrix.T
        bad = np.argwhere((angles < lower) | (angles > upper))
        if len(bad):
            i, j = bad[0]
            joint = hand.spec.joints[j]
            raise OutOfLimits(joint.name, float(angles[i, j]), joint.lower, joint.upper)
        return self

    def __len__(self) -> int:
        return self.n

    def __repr__(self) -> str:
        phases = ", ".join(dict.fromkeys(self.phases))
        name = f"{self.description!r}, " if self.description else ""
        return (f"Trajectory({name}{self.n} samples, {self.duration:.3g} s, nq={self.nq}, "
                f"phases: {phases})")
