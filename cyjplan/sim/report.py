"""What a validation run found: :class:`SimReport` and its :class:`DirectionResult` rows.

Units: [m], [rad], [s], [N], [degC].
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

OFF_PLAN = math.radians(10.0)
"""A joint this far [rad] from its plan at the end of the closing is named in a failure."""


@dataclass(frozen=True)
class DirectionResult:
    """The grasp under gravity in one direction.

    Attributes:
        direction: Gravity direction (world frame, unit).
        displacement: Object displacement relative to the palm at the end of the test [m].
        rotation: Object rotation relative to the palm at the end of the test [rad].
        peak_displacement: Largest displacement during the test [m].
        duration: How long the test ran [s] (shorter: stopped early).
        passed: Displacement and rotation within the limits.
        required: Whether success needs this direction.
    """

    direction: tuple[float, float, float]
    displacement: float
    rotation: float
    peak_displacement: float
    duration: float
    passed: bool
    required: bool


@dataclass(frozen=True)
class SimReport:
    """What a validation run found (:mod:`cyjplan.sim.validation` says how it is judged).

    Attributes:
        object: Object name.
        posture: Posture id (or ``""`` when not known).
        success: Lifted and every required direction passed.
        lifted: The object rose with the hand.
        lift_height: How far the object rose from its settled pose [m].
        directions: One result per gravity direction
            (:data:`cyjplan.sim.gravity_test.DIRECTIONS` order); empty when the object was
            not lifted (the test is then skipped).
        max_penetration: Deepest hand-object overlap seen during the run [m].
        penetrations: Deepest overlap per pair kind (``hand-object``, ``hand-table``,
            ``object-table``, ``hand-hand``) [m].
        tracking_error: Largest joint error against the plan in the free phases
            (:data:`cyjplan.sim.recorder.FREE_PHASES`) [rad].
        grasp_error: Largest joint error against the plan at the end of closing [rad] (the
            contacts stop a digit; squeeze commands beyond them).
        joint_errors: Per joint (``hand.joint_names``), the error at the end of closing [rad].
        tension_max: Per channel (``hand.channels``), the largest tension [N].
        tension_limits: Per channel, the limit [N].
        saturated_time: Per channel, the time spent at the limit [s].
        burned_motors: Motors driven at their overload limit (they then stop and hold).
        sma_peak_temperature: Per SMA channel, the hottest its wire got [degC].
        overheated: SMA channels whose wire passed its safe temperature.
        simulated_time: Simulated time [s] (settle, schedule, hold and the six tests).
        wall_time: Wall-clock time of the run [s] (scene building included).
        real_time_factor: ``simulated_time / wall_time``.
        seed: The seed of the object's placement noise.
        failure: Why it failed, in words (``""`` on success).
        dropped: The object lay on the floor (under every support) after the hold: the hand
            dropped it or knocked it off its support.
        settle_shift: How far the object moved while it settled on its support before the
            schedule started, from where the plan put it: (translation [m], rotation [rad]).
        pushed: How far the object moved on its support from its settled pose until the
            lift started, (translation [m], rotation [rad]): a grasp holds the object where
            it stands, so a move here is the closing or the squeeze pushing it (contacts whose
            forces do not balance); zero for an object put on the hand.
    """

    object: str
    posture: str
    success: bool
    lifted: bool
    lift_height: float
    directions: tuple[DirectionResult, ...]
    max_penetration: float
    penetrations: Mapping[str, float]
    tracking_error: float
    grasp_error: float
    joint_errors: Mapping[str, float]
    tension_max: Mapping[str, float]
    tension_limits: Mapping[str, float]
    saturated_time: Mapping[str, float]
    burned_motors: tuple[str, ...]
    sma_peak_temperature: Mapping[str, float]
    overheated: tuple[str, ...]
    simulated_time: float
    wall_time: float
    real_time_factor: float
    seed: int
    failure: str = ""
    dropped: bool = False
    settle_shift: tuple[float, float] = (0.0, 0.0)
    pushed: tuple[float, float] = (0.0, 0.0)
    extra: Mapping[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def hardware_safe(self) -> bool:
        """No motor burned and no SMA wire overheated (a success can still break these)."""
        return not self.burned_motors and not self.overheated

    def outcome(self) -> tuple:
        """Everything the physics decided (no timings): equal for equal runs."""
        return (
            self.success, self.lifted, self.lift_height, self.directions,
            self.max_penetration, tuple(self.penetrations.items()), self.tracking_error,
            self.grasp_error, tuple(self.tension_max.items()), self.burned_motors,
        )

    def summary(self) -> str:
        """A few lines for a terminal."""
        verdict = "SUCCESS" if self.success else f"FAILED ({self.failure})"
        if not self.hardware_safe:
            verdict += ", but the hardware would be damaged (see below)"
        lines = [
            f"{self.posture or '?'} on {self.object}: {verdict}",
            f"  lifted {self.lift_height * 1e3:.1f} mm; max penetration "
            f"{self.max_penetration * 1e3:.2f} mm; tracking error "
            f"{math.degrees(self.tracking_error):.2f} deg (free), "
            f"{math.degrees(self.grasp_error):.2f} deg (end of closing)",
        ]
        for d in self.directions:
            mark = "ok  " if d.passed else "SLIP"
            need = "" if d.required else " (not required)"
            lines.append(
                f"  gravity {direction_name(d.direction)}: {mark} displacement "
                f"{d.displacement * 1e3:6.1f} mm, rotation {math.degrees(d.rotation):5.1f} deg"
                f"{need}"
            )
        worst = max(self.tension_max, key=lambda n: self.tension_max[n] / self.tension_limits[n])
        lines.append(
            f"  highest tension {worst} {self.tension_max[worst]:.1f} N of "
            f"{self.tension_limits[worst]:.1f} N; burned motors: "
            f"{', '.join(self.burned_motors) or 'none'}; overheated SMA: "
            f"{', '.join(self.overheated) or 'none'}"
        )
        lines.append(
            f"  simulated {self.simulated_time:.1f} s in {self.wall_time:.2f} s "
            f"(real-time factor {self.real_time_factor:.1f})"
        )
        return "\n".join(lines)

    def as_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        out: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            if name == "extra":
                continue
            value = getattr(self, name)
            if name == "directions":
                value = [d.__dict__ for d in value]
            elif isinstance(value, Mapping):
                value = dict(value)
            elif isinstance(value, tuple):
                value = list(value)
            out[name] = value
        return out


def direction_name(direction: Sequence[float]) -> str:
    """``"+x"``, ``"-z"``...: the world axis a unit direction lies along."""
    axis = int(np.argmax(np.abs(direction)))
    return ("+" if direction[axis] > 0 else "-") + "xyz"[axis]


def failure_reason(lifted: bool, lift_height: float, risen: float, min_lift: float,
                   support: str, slipped: Sequence[DirectionResult],
                   dropped: bool = False, unsettled: tuple[float, float] | None = None,
                   pushed: tuple[float, float] | None = None,
                   off_plan: tuple[str, float] | None = None) -> str:
    """Why a run failed, in words (``""`` when it did not).

    Args:
        lifted: The object rose at least ``min_lift`` [m].
        lift_height: How far it rose from its settled pose [m] (negative: it fell).
        risen: The highest it rose at any time [m].
        min_lift: The rise that counts as lifted [m].
        support: What it stood on (``Support.kind``).
        slipped: The required directions that failed.
        dropped: The object lay on the floor after the hold.
        unsettled: How far (translation [m], rotation [rad]) the object moved while it
            settled, when more than allowed: the plan was for a pose it does not rest in
            (said first).
        pushed: How far (translation [m], rotation [rad]) the hand pushed the object on its
            support before the lift, when more than allowed (said last).
        off_plan: The joint furthest from its plan at the end of the closing and by how much
            [rad], when more than :data:`OFF_PLAN` (said after the cause: the digit did not
            get where the grasp needs it).
    """
    cause = _failure(lifted, lift_height, risen, min_lift, support, slipped, dropped)
    if cause and off_plan is not None and off_plan[1] > OFF_PLAN:
        cause += (f", with {off_plan[0]} {math.degrees(off_plan[1]):.0f} deg off its plan at "
                  "the end of the closing")
    if cause and pushed is not None:
        shift, turn = pushed
        cause += (f", after it moved {shift * 1e3:.0f} mm, {math.degrees(turn):.0f} deg on the "
                  f"{support} between its settle and the lift")  # the hand's push or its own
    if cause and unsettled is not None:
        shift, turn = unsettled
        return (f"not at rest where planned (it moved {shift * 1e3:.0f} mm, "
                f"{math.degrees(turn):.0f} deg on the {support} before the grasp: its mesh pose "
                f"is not a stable one; stand it on a face, z up), then {cause}")
    return cause


def _failure(lifted: bool, lift_height: float, risen: float, min_lift: float,
             support: str, slipped: Sequence[DirectionResult], dropped: bool) -> str:
    """:func:`failure_reason` without the settle."""
    if not lifted and risen >= 0.01:
        end = "dropped to the floor" if dropped else \
            f"ended at {max(lift_height, -1.0) * 1e3:.0f} mm of {min_lift * 1e3:.0f}"
        return f"lost during the lift (rose to {risen * 1e3:.0f} mm, {end})"
    if not lifted and dropped:
        return f"not lifted (knocked off the {support}: dropped to the floor)"
    if not lifted and lift_height < -0.05:
        return f"not lifted (knocked off the {support})"
    if not lifted:
        return f"not lifted (rose {lift_height * 1e3:.0f} mm of {min_lift * 1e3:.0f})"
    if slipped:
        return "slipped under gravity " + ", ".join(direction_name(r.direction)
                                                    for r in slipped)
    return ""
