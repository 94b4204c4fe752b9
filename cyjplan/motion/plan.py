r"""A timed joint trajectory of the hand, the plan a motion hands on: :class:`Plan`.

Samples :math:`(t_i, q_i)` with a phase label on each (:class:`~cyjplan.motion.phase.PhaseLabel`),
and optionally the wrist pose (the palm frame's placement in the object frame, a 4x4 matrix).
Between samples the motion is linear in the joint coordinates and in the wrist's translation
(:func:`~cyjplan.motion.interpolation.interpolate`), and a geodesic (slerp) in the wrist's
rotation. ``Trajectory`` is the same class (:mod:`cyjplan.motion.trajectory`).

**Phase labels.** ``phases[i]`` names the motion that *arrives* at sample ``i``: the segment
from sample ``i - 1`` to sample ``i`` belongs to phase ``phases[i]`` (``phases[0]`` names the
starting state, e.g. :attr:`Phase.OPEN`). :func:`cyjplan.plan_motion` labels ``OPEN``,
``PRESHAPE``, ``APPROACH``, ``CLOSE`` (with its digits), ``SQUEEZE``, ``LIFT``;
:func:`gesture_trajectory` labels ``OPEN``, ``GESTURE``, ``HOLD``.

**Clocks.** The times of a motion's plan are a nominal timing. :func:`cyjplan.compile_schedule`
keeps the path and the phases and re-times the motion to what the actuators can do; the plan
it stores in the schedule (``Schedule.plan``) runs the hand's coordinates on *clocks* (each
digit's motor-driven and SMA-driven coordinates): ``clocks`` names each clock's coordinates,
``clock_times`` the time each clock reaches each sample, ``times`` the time the whole hand has
(the wrist follows it). :meth:`Plan.at` interpolates every clock on its own times.

Units: [s], [rad], [m].
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput, OutOfLimits
from ..hand import Hand
from .interpolation import interpolate, interpolate_many, locate
from .phase import Phase, PhaseLabel, PhaseSpan, phase_spans

JOINT_SPEED = np.radians(30.0)
"""Nominal joint speed [rad/s] of :meth:`Plan.from_waypoints` when no times are given."""


def _read_only(array: NDArray[Any]) -> NDArray[Any]:
    array.flags.writeable = False
    return array


@dataclass(frozen=True, eq=False)
class Plan:
    """An immutable joint trajectory (see the module docstring).

    Attributes:
        times: Sample times [s], shape (n,), non-decreasing (with clocks: when the whole
            hand has reached each sample).
        q: Configurations [rad], shape (n, nq), in ``hand.q_names`` order.
        phases: One :class:`~cyjplan.motion.phase.PhaseLabel` per sample (a
            :class:`~cyjplan.motion.phase.Phase` or its JSON spelling is converted).
        wrist: Wrist poses, shape (n, 4, 4): the palm frame in the object frame [m], or None.
        q_names: Names of the columns of ``q`` (empty: unknown).
        description: What the trajectory is (``"gesture 01100"``, ``"cylindrical on can"``).
        clocks: Clock name -> the names of the coordinates it times (empty: one clock,
            ``times``); needs ``q_names``.
        clock_times: Clock name -> the time [s] it reaches each sample, shape (n,).
    """

    times: NDArray[np.float64]
    q: NDArray[np.float64]
    phases: tuple[PhaseLabel, ...]
    wrist: NDArray[np.float64] | None = None
    q_names: tuple[str, ...] = ()
    description: str = field(default="")
    clocks: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    clock_times: Mapping[str, NDArray[np.float64]] = field(default_factory=dict)
    _clock_pieces: tuple[Any, ...] = field(default=(), init=False, repr=False)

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
        phases = tuple(PhaseLabel.parse(p) for p in self.phases)
        if len(phases) != len(times):
            raise InvalidInput(
                f"phases must be {len(times)} phase labels (one per sample), got {len(phases)}"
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
        self._set_clocks(len(times))

    def _set_clocks(self, n: int) -> None:
        """Check and freeze ``clocks`` and ``clock_times``."""
        clocks = {str(c): tuple(names) for c, names in dict(self.clocks).items()}
        unknown = {name for names in clocks.values() for name in names} - set(self.q_names)
        if clocks and unknown:
            raise InvalidInput(f"clocks name coordinates that q_names lacks: {sorted(unknown)}")
        if set(self.clock_times) != set(clocks):
            raise InvalidInput(f"clock_times must have one row per clock {sorted(clocks)}, "
                               f"got {sorted(self.clock_times)}")
        times = {}
        for clock, row in dict(self.clock_times).items():
            values = np.array(row, dtype=float)
            if values.shape != (n,) or not np.all(np.isfinite(values)) or np.any(
                    np.diff(values) < 0.0):
                raise InvalidInput(f"clock_times[{clock!r}] must be {n} finite, "
                                   "non-decreasing times [s]")
            times[str(clock)] = _read_only(values)
        object.__setattr__(self, "clocks", MappingProxyType(clocks))
        object.__setattr__(self, "clock_times", MappingProxyType(times))
        pieces = []  # per clock: its times, its columns' samples and the columns (for ``at``)
        for clock, names in clocks.items():
            columns = [self.q_names.index(name) for name in names]
            if columns:
                pieces.append((times[clock], self.q[:, columns], columns))
        object.__setattr__(self, "_clock_pieces", tuple(pieces))

    # ---- construction -----------------------------------------------------------------------
    @classmethod
    def from_waypoints(
        cls,
        hand: Hand,
        qs: Sequence[ArrayLike],
        times: ArrayLike | None = None,
        phases: Sequence[PhaseLabel | Phase | str] | None = None,
        wrist: ArrayLike | None = None,
        description: str = "",
        speed: float = JOINT_SPEED,
    ) -> Plan:
        """A trajectory through configurations, checked against the hand.

        Args:
            hand: The hand (shapes and joint ranges are checked against it).
            qs: The configurations [rad], each of shape (nq,).
            times: Their times [s]; default: starting at 0, each segment as long as its
                largest joint change at ``speed``.
            phases: One label per waypoint; default :attr:`Phase.OPEN` then
                :attr:`Phase.MOVE`.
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
        given = phases if phases is not None else (
            [Phase.OPEN] + [Phase.MOVE] * (len(q) - 1))
        labels = tuple(PhaseLabel.parse(p) for p in given)
        trajectory = cls(np.asarray(times, dtype=float), q, labels,
                         None if wrist is None else np.asarray(wrist, dtype=float),
                         hand.q_names, description)
        return trajectory.check(hand)

    @classmethod
    def from_samples(cls, samples: Any, description: str = "") -> Plan:
        """Convert anything with ``times``, ``q``, ``phases`` (and optionally ``wrist``).

        A :class:`Plan` is returned as it is.
        """
        if isinstance(samples, Plan):
            return samples
        try:
            times, q, phases = samples.times, samples.q, samples.phases
        except AttributeError as e:
            raise InvalidInput(
                f"expected a Plan or an object with times, q and phases, got "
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

    def at(self, t: float) -> NDArray[np.float64]:
        """Configuration [rad] at time ``t`` [s] (held before the start and after the end).

        With clocks, each clock's coordinates follow its own times; the others are at the
        last sample.
        """
        if not self.clocks:
            return interpolate(self.times, self.q, float(t))
        out = self.q[-1].copy()
        for times, values, columns in self._clock_pieces:
            out[columns] = interpolate(times, values, float(t))
        return out

    def at_many(self, times: ArrayLike) -> NDArray[np.float64]:
        """:meth:`at` [rad] at each of ``times`` [s], shape (m, nq), the same floats."""
        times = np.asarray(times, dtype=float)
        if not self.clocks:
            return interpolate_many(self.times, self.q, times)
        out = np.repeat(self.q[-1][None, :], len(times), axis=0)
        for knots, values, columns in self._clock_pieces:
            out[:, columns] = interpolate_many(knots, values, times)
        return out

    def wrist_at(self, t: float) -> NDArray[np.float64] | None:
        """Wrist pose (4x4) [m] at time ``t`` [s], or None when the trajectory has none."""
        if self.wrist is None:
            return None
        if self.n == 1:
            return self.wrist[0].copy()
        i, s = locate(self.times, float(t))
        a, b = self.wrist[i], self.wrist[i + 1]
        out = np.eye(4)
        out[:3, :3] = a[:3, :3] @ pin.exp3(s * pin.log3(a[:3, :3].T @ b[:3, :3]))
        out[:3, 3] = (1.0 - s) * a[:3, 3] + s * b[:3, 3]
        return out

    def phase_at(self, t: float) -> PhaseLabel:
        """Phase label of the motion at time ``t`` [s]."""
        if self.n == 1 or t <= self.times[0]:
            return self.phases[0]
        i, _ = locate(self.times, float(t))
        return self.phases[i + 1]

    def grasp_states(self) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """The pre-grasp, grasp and squeeze states ``(q [rad], wrist 4x4 [m])`` of a grasp motion.

        Pre-grasp: the last sample before the fingers close (the end of the approach); grasp:
        the last sample before the squeeze (the planned grasp); squeeze: the last squeeze sample.

        Raises:
            InvalidInput: The plan has no wrist poses, or no closing or squeeze phase.
        """
        if self.wrist is None:
            raise InvalidInput("the motion has no wrist poses; give the one plan_motion returns")
        kinds = [label.phase for label in self.phases]
        closing = [i for i, k in enumerate(kinds) if k in (Phase.CLOSE, Phase.SQUEEZE)]
        squeezing = [i for i, k in enumerate(kinds) if k is Phase.SQUEEZE]
        if not closing or not squeezing:
            raise InvalidInput("the motion has no closing and squeeze phases (phases: "
                               f"{sorted({str(label) for label in self.phases})})")
        picks = {"pregrasp": max(closing[0] - 1, 0), "grasp": max(squeezing[0] - 1, 0),
                 "squeeze": squeezing[-1]}
        return {state: (self.q[i].copy(), self.wrist[i].copy()) for state, i in picks.items()}

    def phase_spans(self) -> tuple[PhaseSpan, ...]:
        """The maximal runs of equal phase labels, in order."""
        return phase_spans(self.phases)

    def retimed(self, times: ArrayLike) -> Plan:
        """The same samples at new times [s] (on one clock)."""
        return Plan(np.asarray(times, dtype=float), self.q, self.phases, self.wrist,
                    self.q_names, self.description)

    def check(self, hand: Hand, tolerance: float = 1e-6) -> Plan:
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
        phases = ", ".join(dict.fromkeys(str(p) for p in self.phases))
        name = f"{self.description!r}, " if self.description else ""
        return (f"Plan({name}{self.n} samples, {self.duration:.3g} s, nq={self.nq}, "
                f"phases: {phases})")
