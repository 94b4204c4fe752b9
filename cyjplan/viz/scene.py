"""What the viewer draws, independent of the browser: :class:`ViewScene` and its builders.

A scene is in the object frame (z up, the object on its support): the object's mesh, the
support's shapes, the contacts with their normals and friction coefficient, the hand's states
(one per motion sample, schedule point or saved state, each with its phase label) and the
holding tensions. Build one from a planned grasp (:func:`grasp_scene`), a grasp file
(:func:`record_scene`), a schedule (:func:`schedule_scene`) or by planning
(:func:`planned_scene`). Units: [m], [rad], [N].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
import trimesh

from ..grasp import Grasp, GraspRecord, problems
from ..grasp.support import support_of
from ..hand import Hand
from ..objects import GraspObject
from ..schedule import Schedule
from ..taxonomy import posture as get_posture
from .hand_meshes import shape_mesh

#: Most hand states a scene keeps from a long motion (evenly spaced, the phase ends kept).
MAX_STATES = 240
#: Half the side of the table drawn under the object [m] (the planner's is 1 m wide).
TABLE_HALF = 0.2


class HandState(NamedTuple):
    """One state of the hand.

    Attributes:
        q: Configuration [rad].
        wrist: The palm frame in the object frame, 4x4 [m].
        phase: The motion phase (or saved state) it belongs to.
        time: When it is reached [s] (NaN: unknown).
        object_pose: Where the object is then (object frame at the start, 4x4 [m]): it moves
            with the hand once lifted.
        tensions: The tendon tensions then [N] (32, channel order), or None.
    """

    q: np.ndarray
    wrist: np.ndarray
    phase: str
    time: float = float("nan")
    object_pose: np.ndarray = np.eye(4)
    tensions: np.ndarray | None = None

    @property
    def label(self) -> str:
        """The phase, and the time when known."""
        return self.phase if np.isnan(self.time) else f"{self.phase} (t = {self.time:.2f} s)"


@dataclass(frozen=True)
class ViewScene:
    """Everything the viewer draws (module docstring).

    Attributes:
        hand: The hand.
        title: One line saying what it is (``FAILED: ...`` for a grasp that fails).
        states: The hand's states, in order (at least one).
        object_mesh: The object's mesh (object frame), or None.
        support: The support's meshes (object frame).
        contact_points: (n, 3) contact points [m].
        contact_normals: (n, 3) outward unit normals.
        friction: Coulomb friction coefficient of the contacts (the cones' half-angle's tan).
        tensions: (32,) holding tensions [N] in ``hand.channels`` order, or None (states
            may carry their own).
        failed: Whether the grasp fails its template.
    """

    hand: Hand
    title: str
    states: tuple[HandState, ...]
    object_mesh: trimesh.Trimesh | None = None
    support: tuple[trimesh.Trimesh, ...] = ()
    contact_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    contact_normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    friction: float = 0.5
    tensions: np.ndarray | None = None
    failed: bool = False


def support_meshes(obj: GraspObject, posture: str | None) -> tuple[trimesh.Trimesh, ...]:
    """Meshes of what ``obj`` rests on for ``posture`` (a smaller table than the planner's)."""
    support = support_of(obj, get_posture(posture) if posture else None)
    out = []
    for part in support.parts():
        mesh = shape_mesh(part.shape)
        if support.kind == "table":
            mesh = trimesh.creation.box(extents=(2 * TABLE_HALF, 2 * TABLE_HALF, 0.01))
            mesh.apply_translation((0.0, 0.0, support.top - 0.005))
        else:
            mesh.apply_transform(part.placement.homogeneous)
        out.append(mesh)
    return tuple(out)


def holding_tensions(grasp: Grasp) -> np.ndarray | None:
    """The largest holding tension of each channel over the held directions [N]."""
    tensions = np.asarray(grasp.allocation.tensions, dtype=float)
    if tensions.size == 0 or np.isnan(tensions).all():
        return None
    return np.nan_to_num(np.nanmax(tensions, axis=0), nan=0.0)


def _carried(states: Sequence[HandState]) -> list[HandState]:
    """The states with the object carried by the hand from the first ``lift`` state on."""
    lifting = [i for i, state in enumerate(states) if state.phase == "lift"]
    if not lifting:
        return list(states)
    grasped = np.linalg.inv(states[max(lifting[0] - 1, 0)].wrist)
    return [state._replace(object_pose=state.wrist @ grasped) if i >= lifting[0] else state
            for i, state in enumerate(states)]


def _thinned(states: Sequence[HandState]) -> tuple[HandState, ...]:
    """At most :data:`MAX_STATES` states, keeping the last of every phase."""
    states = _carried(states)
    if len(states) <= MAX_STATES:
        return tuple(states)
    ends = {i for i in range(len(states) - 1) if states[i].phase != states[i + 1].phase}
    spaced = np.linspace(0, len(states) - 1, max(MAX_STATES - len(ends), 2)).astype(int)
    keep = set(spaced) | ends
    return tuple(states[i] for i in sorted(keep))


def motion_states(motion: Any) -> tuple[HandState, ...]:
    """The states of a motion (:func:`cyjplan.plan_motion`'s samples or a trajectory)."""
    return _thinned([HandState(np.asarray(q), np.asarray(w), str(p), float(t))
                     for q, w, p, t in zip(motion.q, motion.wrist, motion.phases, motion.times,
                                           strict=True)])


def grasp_scene(hand: Hand, grasp: Grasp, obj: GraspObject | None,
                states: Sequence[HandState] = ()) -> ViewScene:
    """The scene of a grasp (its own state unless ``states`` are given)."""
    failures = problems(grasp, get_posture(grasp.posture))
    title = (f"{grasp.posture} on {grasp.object}: epsilon {grasp.quality.epsilon_l1:.4f}, "
             f"holds {grasp.max_object_mass:.2f} kg")
    if failures:
        title = f"FAILED: {title}; " + "; ".join(failures)
    return ViewScene(
        hand=hand, title=title,
        states=tuple(states) or (HandState(grasp.q, grasp.wrist, "grasp"),),
        object_mesh=obj.mesh if obj is not None else None,
        support=support_meshes(obj, grasp.posture) if obj is not None else (),
        contact_points=np.reshape([c.position for c in grasp.contacts], (-1, 3)),
        contact_normals=np.reshape([c.normal for c in grasp.contacts], (-1, 3)),
        friction=grasp.quality.mu, tensions=holding_tensions(grasp), failed=bool(failures))


def record_scene(hand: Hand, record: GraspRecord) -> ViewScene:
    """The scene of a grasp file (:func:`cyjplan.grasp.read_grasp`): its saved states."""
    states = [HandState(q, w, name) for name, (q, w) in record.states.items()]
    return grasp_scene(hand, record.grasp, record.object.load(), states)


def _planned_states(hand: Hand, schedule: Schedule) -> list[HandState]:
    """The schedule's planned path points (``Schedule.plan``) with their reach times [s]."""
    plan = schedule.plan
    if plan is None:
        return [HandState(np.zeros(hand.nq), pin.SE3.Identity().homogeneous, "plan", 0.0)]
    wrist = (plan.wrist if plan.wrist is not None
             else np.repeat(pin.SE3.Identity().homogeneous[None], plan.n, axis=0))
    return [HandState(plan.q[i], wrist[i], str(plan.phases[i]), float(plan.times[i]))
            for i in range(plan.n)]


def _executed_states(hand: Hand, schedule: Schedule, planned: list[HandState]
                     ) -> list[HandState]:
    """The executed path (:func:`cyjplan.schedule.executed.reconstruct`), with its tensions.

    The wrist and the phase at each executed sample are the plan's last point reached by then.
    """
    from ..schedule.executed import reconstruct

    path = reconstruct(hand, schedule, collisions=False)
    reached = np.array([state.time for state in planned])
    out = []
    for t, q, tensions in zip(path.times, path.q, path.tensions, strict=True):
        k = int(np.clip(np.searchsorted(reached, t, side="right") - 1, 0, len(planned) - 1))
        out.append(HandState(q, planned[k].wrist, planned[k].phase, float(t),
                             tensions=np.asarray(tensions)))
    return out


def schedule_scene(hand: Hand, schedule: Schedule, obj: GraspObject | None = None,
                   posture: str | None = None, executed: bool = True) -> ViewScene:
    """The scene of a schedule: the path the hardware executes, or the planned one.

    Args:
        hand: The hand.
        schedule: The schedule.
        obj: The object it grasps (none drawn if None).
        posture: Its posture (for the object's support).
        executed: Show the executed path (reconstructed from the events, with the tendon
            tensions at each sample); False: the planned path points (``Schedule.plan``).
    """
    states = _planned_states(hand, schedule)
    if executed and schedule.plan is not None:
        states = _executed_states(hand, schedule, states)
    kind = "executed" if executed else "planned"
    description = schedule.meta.get("description", "")
    return ViewScene(
        hand=hand, title=f"schedule {description} ({kind} path, {schedule.duration:.1f} s)",
        states=_thinned(states),
        object_mesh=obj.mesh if obj is not None else None,
        support=support_meshes(obj, posture) if obj is not None else ())


def planned_scene(hand: Hand, obj: GraspObject, posture: str, seed: int = 0) -> ViewScene:
    """Plan a grasp of ``obj`` in ``posture`` and its motion; the scene shows both.

    A grasp that fails its template is shown anyway (marked FAILED), without a motion.
    """
    from ..exceptions import GraspNotFound, NoSolutionFound
    from ..grasp import plan_grasp
    from ..motion import plan_motion

    try:
        grasp = plan_grasp(hand, obj, posture, seed=seed)
    except GraspNotFound as failure:
        if failure.best is None:
            raise
        return grasp_scene(hand, failure.best, obj)
    try:
        states = motion_states(plan_motion(hand, obj, grasp))
    except NoSolutionFound:
        states = ()
    return grasp_scene(hand, grasp, obj, states)
