"""What a validation run records every control tick: penetrations, tensions, joint errors.

The report reads the deepest overlap of every pair kind over the whole run, so every tick's
contacts are read: their pair kinds by one look-up in a geom-by-geom table built once.

Units: [m], [rad], [s], [N].
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Protocol

import numpy as np

from ..motion.phase import Phase, PhaseLabel
from .actuation import SATURATION
from .scene import Scene

FREE_PHASES = (Phase.OPEN, Phase.PRESHAPE, Phase.APPROACH)
"""Trajectory phases in which the hand moves without touching anything."""
PAIRS = (("hand-object", (1, 2)), ("hand-table", (1, 3)), ("object-table", (2, 3)),
         ("hand-hand", (1, 1)))
"""Contact pair kinds and the geom kinds they join (1 hand, 2 object, 3 table)."""


class Tick(NamedTuple):
    """What a control tick leaves in the record (:meth:`Recorder.tick`)."""

    contacts: tuple[np.ndarray, np.ndarray] | None  # geom pairs (ncon, 2), distances [m]
    height: float  # the object's height [m] (world z)
    tensions: np.ndarray  # per channel [N]


class PlannedMotion(Protocol):
    """The plan a recorder compares the simulated hand with (on the schedule's clock)."""

    @property
    def times(self) -> np.ndarray:
        """When the hand reaches each sample [s]."""

    @property
    def end(self) -> float:
        """The plan's last time [s]."""

    def phase_at(self, t: float) -> PhaseLabel:
        """The phase at ``t`` [s]."""

    def reference(self, t: float) -> np.ndarray | None:
        """The 21 planned joint angles [rad] at ``t`` [s], or None."""

    def references(self, times: np.ndarray) -> np.ndarray:
        """:meth:`reference` at each of ``times`` [s], (m, 21) [rad]."""


class Recorder:
    """Penetrations, tensions, joint samples, taken every control tick.

    Args:
        scene: The scene.
        plan: The plan: its sample times (the joints are sampled there) and joint reference
            (the error in the free phases, :data:`FREE_PHASES`).
        trace: Keep the time series (``trace``: object and palm positions, joint angles,
            tensions).
    """

    def __init__(self, scene: Scene, plan: PlannedMotion, trace: bool = False):
        model = scene.model
        sample_times = plan.times
        self.plan = plan
        self.free_error = 0.0  # [rad], complete after :meth:`finish`
        self._free_times: list[float] = []
        self._contact_geoms: list[np.ndarray] = []  # per tick with contacts, (ncon, 2)
        self._contact_dists: list[np.ndarray] = []  # their signed distances [m]
        self._free_joints: list[np.ndarray] = []
        self.trace: dict[str, list[Any]] | None = (
            {"t": [], "object": [], "palm": [], "joints": [], "tensions": []} if trace else None
        )
        self.scene = scene
        kind = np.zeros(model.ngeom, dtype=int)  # 0 world, 1 hand, 2 object, 3 table
        kind[scene.hand_geoms] = 1
        kind[scene.object_geoms] = 2
        if scene.table_geom >= 0:
            kind[scene.table_geom] = 3
        self.kind = kind
        # the pair kind (index in PAIRS, -1: none) of every two geoms
        of_kinds = np.full((4, 4), -1)
        for j, (_, (a, b)) in enumerate(PAIRS):
            of_kinds[a, b] = of_kinds[b, a] = j
        self._pair_of = of_kinds[kind[:, None], kind[None, :]]
        self._deepest = np.zeros(len(PAIRS))
        n = len(scene.hand.channels)
        self.tension_max = np.zeros(n)
        self.saturated = np.zeros(n)
        self._saturation = SATURATION * scene.limits
        self._actuators = np.array(scene.actuators)
        self._object = scene.object_body
        self.sample_times = sample_times
        self.samples = np.full((len(sample_times), len(scene.hand.joint_names)), np.nan)
        self.next_sample = 0
        self._free_until = _free_until(plan)
        self.peak_height = -math.inf  # the object's highest position [m] (world z)
        self.dropped = False  # the object lay on the floor after the hold
        self.settled = (0.0, 0.0)  # its move in the settle [m], [rad]
        self.pushed = (0.0, 0.0)  # its move from the settle's end to the lift's start

    @property
    def depth(self) -> dict[str, float]:
        """The deepest overlap [m] of each pair kind so far (:data:`PAIRS`; 0: none)."""
        self._fold_contacts()
        return {name: float(d) for (name, _), d in zip(PAIRS, self._deepest, strict=True)}

    def _fold_contacts(self) -> None:
        """Fold the contacts kept since the last fold into the deepest overlaps."""
        if self._contact_geoms:
            geom = np.concatenate(self._contact_geoms)
            dist = np.concatenate(self._contact_dists)
            self._contact_geoms, self._contact_dists = [], []
            pair = self._pair_of[geom[:, 0], geom[:, 1]]
            kept = pair >= 0
            np.maximum.at(self._deepest, pair[kept], -dist[kept])

    def tick(self, data: Any) -> Tick:
        """What every tick keeps of ``data``: its contacts, the object's height, the tensions."""
        contacts = data.contact
        return Tick((contacts.geom.copy(), contacts.dist.copy()) if data.ncon else None,
                    float(data.xpos[self._object, 2]), -data.actuator_force[self._actuators])

    def fold(self, tick: Tick, period: float) -> None:
        """Fold a :meth:`tick` into the run's extremes; ``period`` [s] since the last tick."""
        if tick.contacts is not None:  # their pair kinds and depths in :meth:`finish`
            self._contact_geoms.append(tick.contacts[0])
            self._contact_dists.append(tick.contacts[1])
        if tick.height > self.peak_height:
            self.peak_height = tick.height
        np.maximum(self.tension_max, tick.tensions, out=self.tension_max)
        self.saturated += period * (tick.tensions >= self._saturation)

    def quiet_after(self, t: float) -> bool:
        """Whether every tick after ``t`` [s] only needs :meth:`tick` and :meth:`fold`.

        True without a trace, past the free phases and with every plan sample taken by ``t``.
        """
        return (self.trace is None and t > self._free_until
                and self.next_sample >= len(self.sample_times))

    def record(self, data: Any, t: float, period: float) -> None:
        """Take the tick's numbers from ``data`` at ``t`` [s]; ``period`` [s] since the last."""
        tick = self.tick(data)
        self.fold(tick, period)
        tensions = tick.tensions
        joints = None
        if self.trace is not None:
            joints = self.scene.joint_angles(data)
            self.trace["t"].append(t)
            self.trace["object"].append(np.array(data.xpos[self.scene.object_body]))
            self.trace["palm"].append(np.array(data.xpos[self.scene.palm_body]))
            self.trace["joints"].append(joints)
            self.trace["tensions"].append(tensions)
        if t <= self._free_until:  # compared with the plan in :meth:`finish`
            joints = self.scene.joint_angles(data) if joints is None else joints
            self._free_times.append(t)
            self._free_joints.append(joints)
        times, count = self.sample_times, len(self.sample_times)
        while self.next_sample < count and times[self.next_sample] <= t + 1e-9:
            joints = self.scene.joint_angles(data) if joints is None else joints
            self.samples[self.next_sample] = joints
            self.next_sample += 1

    def finish(self) -> None:
        """Fold the ticks kept for the free phases into :attr:`free_error` [rad].

        Each tick up to the last free time whose phase is free counts, with the largest
        deviation of a joint from the plan's reference there (the plan asked once for all).
        """
        kept = [k for k, t in enumerate(self._free_times)
                if self.plan.phase_at(t).phase in FREE_PHASES]
        if kept:
            references = self.plan.references(np.array([self._free_times[k] for k in kept]))
            for k, reference in zip(kept, references, strict=True):
                error = float(np.abs(self._free_joints[k] - reference).max())
                if error > self.free_error:
                    self.free_error = error
        self._free_times, self._free_joints = [], []
        self._fold_contacts()


def _free_until(plan: PlannedMotion) -> float:
    """The last time [s] at which the plan is in a free phase (:data:`FREE_PHASES`).

    ``phase_at`` is constant between two sample times and takes, from one to the next, the
    phase of the later: the free times end at a sample's time.
    """
    free = [float(t) for t in plan.times if plan.phase_at(float(t)).phase in FREE_PHASES]
    return min(max(free), plan.end) if free else -math.inf
