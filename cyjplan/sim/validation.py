r"""``validate``: play a schedule open loop in MuJoCo, lift, hold, and test the grasp.

The run (all on one simulated clock, the schedule's):

1. **settle**: the object rests on the table for :attr:`SimSettings.settle_time`, the hand
   open at the start of the wrist path (``SimReport.settle_shift``: how far it moved there
   from where the plan put it; beyond :attr:`SimSettings.max_settle_shift` a failure says
   first that the object was not at rest where planned: a mesh whose file pose is not a
   stable one topples);
2. **play**: the schedule's events drive the actuators (:mod:`cyjplan.sim.actuation`) while
   the mount follows the trajectory's wrist path (the trajectory must be on the schedule's
   clock: the compiler's re-timed trajectory), including its lift (``SimReport.pushed``: how
   far the object moved on its support before the lift; beyond
   :attr:`SimSettings.max_settle_shift` a failure says so last);
3. **hold**: the wrist stays at the end of the path for :attr:`SimSettings.hold_time`, the
   actuators at the schedule's end (motors stopped; a grasp's held SMAs at their steady held
   duty, :mod:`cyjplan.schedule.held`, as the firmware keeps them, through the test too)
   (MuJoCo's noslip pass, against the creep of soft contacts, runs in every phase unless
   :attr:`SimSettings.noslip_before_lift` is False);
4. **test** (DexGraspNet's): from the held state, gravity is turned to each of the six
   directions :math:`\pm x, \pm y, \pm z` of the world (the object's initial frame) for
   :attr:`SimSettings.test_time`, the hand still; each direction starts from the same held
   state. A direction passes when the object's pose relative to the palm moved less than
   :attr:`SimSettings.max_displacement` (2 cm, its centre of mass) and rotated less than
   :attr:`SimSettings.max_rotation` (15 deg) at the end of the test. A test whose object
   has already moved 3 times the allowed displacement is stopped early (it cannot pass)
   (:mod:`cyjplan.sim.gravity_test`).

A grasp **succeeds** when the object was lifted (it rose at least
:attr:`SimSettings.min_lift` with the hand's 10 cm lift) and every *required* direction
passes: all six for a prehensile posture; for a non-prehensile one (hook, platform: their
templates hold the weight in one direction only, ``Posture.lift``) the lifting direction,
world :math:`-z`. The six results are reported either way (:class:`SimReport`). A
prehensile grasp's rise is that of its object's origin; a non-prehensile one's, that of the
object's mesh vertex nearest the palm centre where the plan starts to lift
(:mod:`cyjplan.sim.lift`). Every direction is measured from where the object is after the
hold. An object on the floor after the hold (under every support) was **dropped**
(``SimReport.dropped``).

Units: [m], [rad], [s], [N].
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import InvalidInput
from ..grasp.support import Support, support_of
from ..hand import Hand
from ..motion.interpolation import interpolate_many
from ..motion.phase import Phase, PhaseLabel
from ..objects import GraspObject, load
from ..schedule.format import Schedule
from ..taxonomy import posture as get_posture
from .actuation import Player, schedule_document, schedule_events
from .gravity_test import gravity_test, pose_change, required_directions
from .lift import lift_height, lift_point
from .recorder import FREE_PHASES, Recorder
from .report import DirectionResult, SimReport, failure_reason
from .scene import Scene, SimSettings, body_pose, release
from .scene_cache import scene_for
from .stepping import run_until
from .support_geoms import on_floor
from .wrist_path import WristPath

if TYPE_CHECKING:  # the camera imports the renderer: only when a picture is made
    from .camera import VideoFrames


def _trajectory_arrays(hand: Hand, trajectory: Any) -> tuple[np.ndarray, np.ndarray,
                                                             np.ndarray, tuple[PhaseLabel, ...]]:
    try:
        times = np.asarray(trajectory.times, dtype=float)
        q = np.asarray(trajectory.q, dtype=float)
        phases = tuple(PhaseLabel.parse(p) for p in trajectory.phases)
        wrist = trajectory.wrist
    except AttributeError as e:
        raise InvalidInput(
            "the trajectory must have times, q, phases and wrist (a Trajectory or "
            f"MotionSamples), got {type(trajectory).__name__}"
        ) from e
    if wrist is None:
        raise InvalidInput("the trajectory has no wrist path: the simulation needs one")
    wrist = np.asarray(wrist, dtype=float)
    if q.ndim != 2 or q.shape != (len(times), hand.nq) or wrist.shape != (len(times), 4, 4):
        raise InvalidInput(
            f"trajectory shapes: times {times.shape}, q {q.shape}, wrist {wrist.shape}; "
            f"expected (n,), (n, {hand.nq}), (n, 4, 4)"
        )
    return times, q, wrist, phases


@dataclass(frozen=True)
class _Plan:
    """The planned motion on the schedule's clock: samples, wrist path, joint reference."""

    times: np.ndarray  # when the hand reaches each sample (all its clocks) [s]
    q: np.ndarray  # (n, nq) [rad]
    wrist: np.ndarray  # (n, 4, 4) [m], world
    phases: tuple[PhaseLabel, ...]
    coordinates: Any  # times (m,) [s] -> the planned coordinates there (m, nq) [rad]
    coupling: np.ndarray  # (21, nq): joint angles = coupling @ coordinates

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def phase_at(self, t: float) -> PhaseLabel:
        i = int(np.searchsorted(self.times, t, side="left"))
        return self.phases[min(max(i, 0), len(self.phases) - 1)]

    def reference(self, t: float) -> np.ndarray | None:
        return self.coupling @ self.coordinates(np.array([float(t)]))[0]

    def references(self, times: np.ndarray) -> np.ndarray:
        """:meth:`reference` at each of ``times`` [s], (m, 21) [rad] (the same floats)."""
        E = self.coupling
        return np.array([E @ q for q in self.coordinates(np.asarray(times, dtype=float))])


def _plan(hand: Hand, schedule: Any, trajectory: Any) -> _Plan:
    """The plan from ``Schedule.plan`` (the compiler's, with its wrist), else the trajectory."""
    plan = _schedule(schedule).plan
    E = hand.coupling_matrix
    if plan is not None and plan.wrist is not None:
        if plan.nq != hand.nq or plan.q_names != hand.q_names:
            raise InvalidInput("the schedule's plan is for other coordinates than the hand's")
        return _Plan(plan.times, plan.q, plan.wrist, plan.phases,
                     plan.at_many, E)
    if trajectory is None:
        raise InvalidInput(
            "the schedule carries no wrist path (Schedule.plan): pass the trajectory on its clock"
        )
    times, q, wrist, phases = _trajectory_arrays(hand, trajectory)
    return _Plan(times, q, wrist, phases, lambda ts: interpolate_many(times, q, ts), E)


def _schedule(schedule: Any) -> Schedule:
    """The schedule as a :class:`Schedule` (from a mapping, a JSON file or text)."""
    return schedule if isinstance(schedule, Schedule) else Schedule.from_dict(
        schedule_document(schedule))


def _initial_positions(hand: Hand, schedule: Any) -> np.ndarray:
    """Motor nut positions at the schedule's start [m] (``Schedule.initial``; default 0)."""
    initial = _schedule(schedule).initial
    return np.array([initial.position(c.name) if c.kind == "motor" else 0.0
                     for c in hand.channels])


def validate(
    hand: Hand,
    obj: GraspObject | str,
    schedule: Any,
    trajectory: Any = None,
    *,
    posture: Any = None,
    settings: SimSettings | None = None,
    seed: int = 0,
    object_mass: float | None = None,
    render: str | Path | None = None,
    video: str | Path | None = None,
    trace: bool = False,
) -> SimReport:
    """Simulate a grasp's schedule in MuJoCo and judge it (module docstring).

    Args:
        hand: The hand (coupled model).
        obj: The object (a catalog name or a :class:`~cyjplan.objects.GraspObject`).
        schedule: The actuator schedule (a :class:`cyjplan.Schedule`, its JSON mapping or a
            JSON file).
        trajectory: The motion on the schedule's clock (a :class:`cyjplan.Trajectory` or
            :class:`~cyjplan.motion.MotionSamples`: ``times``, ``q``, ``phases``, ``wrist``
            in the object's initial frame = the world). Not needed, and not used, when the
            schedule's ``Schedule.plan`` holds the wrist path (the compiler's schedules do:
            the path with the times at which the re-timed hand reaches each sample; the
            joint reference is then :meth:`cyjplan.Schedule.planned_q`).
        posture: The posture (a :class:`~cyjplan.taxonomy.Posture` or its id) for the
            required directions; default: prehensile (all six).
        settings: Physics, actuation and test numbers.
        seed: Seed of the object's placement noise (same seed, same result).
        object_mass: Simulate the object with this mass [kg] (default ``obj.mass``).
        render: PNG file to write: the grasp after the hold, before the test.
        video: MP4 (or GIF) file to write: the whole run (needs ``imageio``).
        trace: Keep the time series (object and palm positions, joint angles, tensions, one
            row per control tick) in ``report.extra["trace"]``.

    Returns:
        The :class:`SimReport`.

    Raises:
        InvalidInput: Bad schedule or trajectory.
        SimulationError: The simulation diverged.
    """
    started = time.perf_counter()
    obj = load(obj) if isinstance(obj, str) else obj
    if isinstance(posture, str):
        posture = get_posture(posture)
    settings = settings or SimSettings()
    plan, support, scene, player, data = prepared(hand, obj, posture, schedule, trajectory,
                                                  settings, seed, object_mass)
    frames = _video(scene, video) if video is not None else None
    # 1. settle (before the schedule's clock starts): every actuator holds at its zero
    scene.model.opt.noslip_iterations = settings.noslip_iterations * settings.noslip_before_lift
    run_until(scene, data, None, None, -settings.settle_time, 0.0, None, frames)
    rest = body_pose(data, scene.object_body)
    # 2. play, 3. hold
    recorder = Recorder(scene, plan, trace)
    recorder.settled = pose_change(scene.object_pose, rest)
    t = _play_and_hold(scene, data, player, plan, recorder, frames, support, rest)
    height = lift_height(rest, body_pose(data, scene.object_body),
                         lift_point(hand, obj, posture, plan.wrist, plan.phases, rest))
    recorder.dropped = on_floor(scene.model, data, scene.object_body)
    if render is not None:
        from .camera import render_scene

        render_scene(scene, data, render, title=f"{getattr(posture, 'id', '')} / {obj.name}")
    # 4. the six directions
    directions: tuple[DirectionResult, ...] = ()
    if height >= settings.min_lift:
        directions = gravity_test(scene, data, player, recorder, frames, t,
                                  required_directions(posture))
    if frames is not None:
        frames.save()
    return _report(scene, player, recorder, plan, posture, directions, height, rest, support,
                   seed, t, started)


def prepared(hand: Hand, obj: GraspObject, posture: Any, schedule: Any, trajectory: Any,
             settings: SimSettings, seed: int = 0, object_mass: float | None = None) -> tuple:
    """A run's start, before it settles: ``(plan, support, scene, player, data)``.

    The arguments as :func:`validate`'s (``obj`` loaded, ``posture`` a Posture or None); the
    hand in ``data`` at the plan's first sample, the actuators at the schedule's start.
    """
    plan = _plan(hand, schedule, trajectory)
    support = support_of(obj, posture)
    scene = scene_for(hand, obj, settings, seed, object_mass, support)
    player = Player(scene, schedule_events(hand, schedule),
                    initial=_initial_positions(hand, schedule))
    return plan, support, scene, player, scene.new_data(plan.q[0], plan.wrist[0],
                                                        player.state.position)


def _video(scene: Scene, path: str | Path) -> VideoFrames:
    """The video's frames (imports the renderer)."""
    from .camera import VideoFrames

    return VideoFrames(scene, path)


def _play_and_hold(scene: Scene, data: Any, player: Player, plan: _Plan, recorder: Recorder,
                   frames: VideoFrames | None, support: Support, rest: np.ndarray) -> float:
    """Play the schedule with the wrist on its path, then hold; returns the time reached [s].

    ``recorder.pushed`` gets how far the object moved from ``rest`` (its settled pose, 4x4)
    until the lift starts: the closing and the squeeze pushed it on its support.

    An object placed onto the hand is let go once the hand is under it (the end of the free
    phases). MuJoCo's noslip pass (:attr:`SimSettings.noslip_iterations`: three quarters of
    a step's time once the hand holds the object) runs in every phase, or from the lift on
    only with ``SimSettings(noslip_before_lift=False)``.
    """
    path = WristPath(plan.times, plan.wrist)
    end = max(float(plan.times[-1]), player.end)
    settings = scene.settings
    t = 0.0
    if support.kind == "hand":
        arrived = [plan.times[i] for i, p in enumerate(plan.phases) if p.phase in FREE_PHASES]
        t = run_until(scene, data, player, path, 0.0, float(max(arrived, default=0.0)),
                      recorder, frames)
        release(scene, data)
    t = run_until(scene, data, player, path, t, max(t, _lift_start(plan)), recorder, frames)
    if support.kind != "hand":
        recorder.pushed = pose_change(rest, body_pose(data, scene.object_body))
    scene.model.opt.noslip_iterations = settings.noslip_iterations
    return run_until(scene, data, player, path, t, end + settings.hold_time, recorder, frames)


def _lift_start(plan: _Plan) -> float:
    """When the plan's lift begins [s] (its end without a lift)."""
    lifting = [i for i, p in enumerate(plan.phases) if p.phase is Phase.LIFT]
    return float(plan.times[max(lifting[0] - 1, 0)]) if lifting else plan.end


def _beyond(shift: tuple[float, float], limit: tuple[float, float]) -> bool:
    """Whether a move (translation [m], rotation [rad]) exceeds ``limit`` in either."""
    return shift[0] > limit[0] or shift[1] > limit[1]


def _report(scene: Scene, player: Player, recorder: Recorder, plan: _Plan, posture: Any,
            directions: tuple[DirectionResult, ...], height: float, rest: np.ndarray,
            support: Support, seed: int, t: float, started: float) -> SimReport:
    """The :class:`SimReport`: the verdict, the errors against the plan, the hardware's load.

    ``t`` [s] is when the hold ended, ``started`` the wall clock's start
    (``time.perf_counter``) [s].
    """
    hand, settings = scene.hand, scene.settings
    recorder.finish()
    simulated = settings.settle_time + t
    for result in directions:
        simulated += result.duration
    risen = recorder.peak_height - rest[2, 3]
    lifted = height >= settings.min_lift
    error = np.abs(recorder.samples - plan.q @ hand.coupling_matrix.T)
    closing = [i for i, p in enumerate(plan.phases) if p.phase is Phase.CLOSE]
    last = closing[-1] if closing else len(plan.phases) - 1
    joint_errors = {n: float(e) for n, e in zip(hand.joint_names, error[last], strict=True)}
    names = [c.name for c in hand.channels]
    peaks = {names[i]: float(player.state.peak_temperature[i]) for i in player.sma_index}
    failed = [r for r in directions if r.required and not r.passed]
    settled = recorder.settled
    unsettled = settled if _beyond(settled, settings.max_settle_shift) else None
    pushed = recorder.pushed if _beyond(recorder.pushed, settings.max_settle_shift) else None
    wall = time.perf_counter() - started
    return SimReport(
        object=scene.obj.name,
        posture=str(getattr(posture, "id", "")),
        success=lifted and not failed,
        lifted=lifted,
        lift_height=height,
        directions=directions,
        max_penetration=recorder.depth["hand-object"],
        penetrations=dict(recorder.depth),
        tracking_error=recorder.free_error,
        grasp_error=max(joint_errors.values()),
        joint_errors=joint_errors,
        tension_max={n: float(v) for n, v in zip(names, recorder.tension_max, strict=True)},
        tension_limits={n: float(v) for n, v in zip(names, scene.limits, strict=True)},
        saturated_time={n: float(v) for n, v in zip(names, recorder.saturated, strict=True)},
        burned_motors=tuple(names[i] for i in np.flatnonzero(player.state.stopped_at_limit)),
        sma_peak_temperature=peaks,
        overheated=tuple(n for n, v in peaks.items()
                         if v > player.sma_params.max_safe_temperature),
        simulated_time=simulated,
        wall_time=wall,
        real_time_factor=simulated / wall if wall > 0 else math.inf,
        seed=seed,
        failure=failure_reason(lifted, height, risen, settings.min_lift, support.kind, failed,
                               recorder.dropped, unsettled, pushed,
                               max(joint_errors.items(), key=lambda item: item[1])),
        dropped=recorder.dropped,
        settle_shift=settled,
        pushed=recorder.pushed,
        extra={"trace": {k: np.array(v) for k, v in recorder.trace.items()}}
        if recorder.trace is not None else {},
    )
