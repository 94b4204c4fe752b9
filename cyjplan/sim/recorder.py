"""What a validation run records every control tick: penetrations, tensions, joint errors.

Units: [m], [rad], [s], [N].
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from ..motion.phase import Phase, PhaseLabel
from .actuation import SATURATION
from .scene import Scene

FREE_PHASES = (Phase.OPEN, Phase.PRESHAPE, Phase.APPROACH)
"""Trajectory phases in which the hand moves without touching anything."""
PAIRS = (("hand-object", (1, 2)), ("hand-table", (1, 3)), ("object-table", (2, 3)),
         ("hand-hand", (1, 1)))
"""Contact pair kinds and the geom kinds they join (1 hand, 2 object, 3 table)."""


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
        self.free_error = 0.0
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
        self.depth = {name: 0.0 for name, _ in PAIRS}
        n = len(scene.hand.channels)
        self.tension_max = np.zeros(n)
        self.saturated = np.zeros(n)
        self.sample_times = sample_times
        self.samples = np.full((len(sample_times), len(scene.hand.joint_names)), np.nan)
        self.next_sample = 0
        self.peak_height = -math.inf  # the object's highest position [m] (world z)
        self.dropped = False  # the object lay on the floor after the hold
        self.settled = (0.0, 0.0)  # its move in the settle [m], [rad]
        self.pushed = (0.0, 0.0)  # its move from the settle's end to the lift's start

    def record(self, data: Any, t: float, period: float) -> None:
        """Take the tick's numbers from ``data`` at ``t`` [s]; ``period`` [s] since the last."""
        self._record_contacts(data)
        self.peak_height = max(self.peak_height, float(data.xpos[self.scene.object_body][2]))
        tensions = self.scene.tensions(data)
        self.tension_max = np.maximum(self.tension_max, tensions)
        self.saturated += period * (tensions >= SATURATION * self.scene.limits)
        if self.trace is not None:
            self.trace["t"].append(t)
            self.trace["object"].append(np.array(data.xpos[self.scene.object_body]))
            self.trace["palm"].append(np.array(data.xpos[self.scene.palm_body]))
            self.trace["joints"].append(self.scene.joint_angles(data))
            self.trace["tensions"].append(tensions)
        if t <= self.plan.end and self.plan.phase_at(t).phase in FREE_PHASES:
            reference = self.plan.reference(t)
            if reference is not None:
                error = np.abs(self.scene.joint_angles(data) - reference)
                self.free_error = max(self.free_error, float(error.max()))
        while self.next_sample < len(self.sample_times) and \
                self.sample_times[self.next_sample] <= t + 1e-9:
            self.samples[self.next_sample] = self.scene.joint_angles(data)
            self.next_sample += 1

    def _record_contacts(self, data: Any) -> None:
        """The deepest overlap [m] of each pair kind so far."""
        ncon = data.ncon
        if not ncon:
            return
        contacts = data.contact
        dist = np.asarray(contacts.dist[:ncon])
        geoms = np.asarray(contacts.geom[:ncon])
        a, b = self.kind[geoms[:, 0]], self.kind[geoms[:, 1]]
        low, high = np.minimum(a, b), np.maximum(a, b)
        for name, pair in PAIRS:
            mask = (low == pair[0]) & (high == pair[1])
            if np.any(mask):
                self.depth[name] = max(self.depth[name], float(-dist[mask].min()))
