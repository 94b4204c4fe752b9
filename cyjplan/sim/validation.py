r"""``validate``: play a schedule open loop in MuJoCo, lift, hold, and test the grasp.

The run (all on one simulated clock, the schedule's):

1. **settle**: the object rests on the table for :attr:`SimSettings.settle_time`, the hand
   open at the start of the wrist path;
2. **play**: the schedule's events drive the actuators (:mod:`cyjplan.sim.actuation`) while
   the mount follows the trajectory's wrist path (the trajectory must be on the schedule's
   clock: the compiler's re-timed trajectory), including its lift;
3. **hold**: the wrist stays at the end of the path for :attr:`SimSettings.hold_time`;
4. **test** (DexGraspNet's): from the held state, gravity is turned to each of the six
   directions :math:`\pm x, \pm y, \pm z` of the world (the object's initial frame) for
   :attr:`SimSettings.test_time`, the hand still; each direction starts from the same held
   state. A direction passes when the object's pose relative to the palm moved less than
   :attr:`SimSettings.max_displacement` (2 cm, its centre of mass) and rotated less than
   :attr:`SimSettings.max_rotation` (15 deg) at the end of the test. A test whose object
   has already moved 3 times the allowed displacement is stopped early (it cannot pass).

A grasp **succeeds** when the object was lifted (it rose at least
:attr:`SimSettings.min_lift` with the hand's 10 cm lift) and every *required* direction
passes: all six for a prehensile posture; for a non-prehensile one (hook, platform: their
templates hold the weight in one direction only, ``Posture.lift``) the lifting direction,
world :math:`-z`. The six results are reported either way. A prehensile grasp's rise is that
of its object's origin; a non-prehensile one's, that of the object's mesh vertex nearest the
palm centre where the plan starts to lift (a mug hanging from a hook turns under its handle,
and its centre rises less than the hand). Every direction is measured from where the object
is after the hold.

Units: [m], [rad], [s], [N].
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidInput, SimulationError
from ..grasp.support import support_of
from ..hand import Hand
from ..motion.interpolation import interpolate
from ..objects import GraspObject, load
from ..schedule.format import Schedule
from .actuation import SATURATION, Player, schedule_document, schedule_events
from .scene import Scene, SimSettings, body_pose, build_scene, release

STANDARD_GRAVITY = 9.80665
DIRECTIONS: tuple[tuple[float, float, float], ...] = (
    (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0),
    (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0),
)
"""The test's gravity directions (world frame): +x, +y, +z, -x, -y, -z."""
EARLY_STOP = 3.0
"""A test stops once the displacement exceeds this many times the allowed one."""
FREE_PHASES = ("open", "preshape", "approach")
"""Trajectory phases in which the hand moves without touching anything."""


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
    """What a validation run found (see the module docstring).

    Attributes:
        object: Object name.
        posture: Posture id (or ``""`` when not known).
        success: Lifted and every required direction passed.
        lifted: The object rose with the hand.
        lift_height: How far the object rose from its settled pose [m].
        directions: One result per gravity direction (:data:`DIRECTIONS` order); empty when
            the object was not lifted (the test is then skipped).
        max_penetration: Deepest hand-object overlap seen during the run [m].
        penetrations: Deepest overlap per pair kind (``hand-object``, ``hand-table``,
            ``object-table``, ``hand-hand``) [m].
        tracking_error: Largest joint error against the plan in the free phases
            (:data:`FREE_PHASES`) [rad].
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
                f"  gravity {_direction_name(d.direction)}: {mark} displacement "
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


def _direction_name(direction: Sequence[float]) -> str:
    axis = int(np.argmax(np.abs(direction)))
    return ("+" if direction[axis] > 0 else "-") + "xyz"[axis]


def _rotation_angle(R: np.ndarray) -> float:
    return float(math.acos(min(1.0, max(-1.0, (np.trace(R) - 1.0) / 2.0))))


class _WristPath:
    """The trajectory's wrist poses at arbitrary times (linear + slerp), world frame."""

    def __init__(self, times: np.ndarray, wrist: np.ndarray):
        import mujoco

        self.times = np.asarray(times, dtype=float)
        self.positions = np.asarray(wrist, dtype=float)[:, :3, 3].copy()
        self.quaternions = np.zeros((len(times), 4))
        for i, pose in enumerate(np.asarray(wrist, dtype=float)):
            mujoco.mju_mat2Quat(self.quaternions[i], np.ascontiguousarray(pose[:3, :3]).ravel())
            if i and np.dot(self.quaternions[i], self.quaternions[i - 1]) < 0.0:
                self.quaternions[i] *= -1.0

    def moving(self, start: float, end: float) -> bool:
        """Whether the wrist moves between two times [s]."""
        i0 = int(np.searchsorted(self.times, start, side="right")) - 1
        i1 = int(np.searchsorted(self.times, end, side="left"))
        i0, i1 = max(i0, 0), min(i1, len(self.times) - 1)
        if i1 <= i0:
            return False
        segment_p = self.positions[i0 : i1 + 1]
        segment_q = self.quaternions[i0 : i1 + 1]
        return bool(np.ptp(segment_p, axis=0).max() > 1e-9 or np.ptp(segment_q, axis=0).max()
                    > 1e-9)

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and quaternion (w, x, y, z) at ``t`` [s] (held outside the path)."""
        times = self.times
        if t <= times[0]:
            return self.positions[0], self.quaternions[0]
        if t >= times[-1]:
            return self.positions[-1], self.quaternions[-1]
        i = int(np.searchsorted(times, t, side="right")) - 1
        span = times[i + 1] - times[i]
        s = (t - times[i]) / span if span > 0.0 else 1.0
        position = (1.0 - s) * self.positions[i] + s * self.positions[i + 1]
        q0, q1 = self.quaternions[i], self.quaternions[i + 1]
        dot = float(np.clip(np.dot(q0, q1), -1.0, 1.0))
        if dot > 0.9995:
            quaternion = q0 + s * (q1 - q0)
        else:
            angle = math.acos(dot)
            quaternion = (math.sin((1 - s) * angle) * q0 + math.sin(s * angle) * q1) / math.sin(
                angle)
        return position, quaternion / np.linalg.norm(quaternion)


def _trajectory_arrays(hand: Hand, trajectory: Any) -> tuple[np.ndarray, np.ndarray,
                                                             np.ndarray, tuple[str, ...]]:
    try:
        times = np.asarray(trajectory.times, dtype=float)
        q = np.asarray(trajectory.q, dtype=float)
        phases = tuple(trajectory.phases)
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
    phases: tuple[str, ...]
    angles: Any  # t -> the 21 planned joint angles [rad] at t

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def phase_at(self, t: float) -> str:
        i = int(np.searchsorted(self.times, t, side="left"))
        return self.phases[min(max(i, 0), len(self.phases) - 1)]

    def reference(self, t: float) -> np.ndarray | None:
        return self.angles(t)


def _plan(hand: Hand, schedule: Any, trajectory: Any) -> _Plan:
    """The plan from ``Schedule.plan`` (the compiler's, with its wrist), else the trajectory."""
    plan = _schedule(schedule).plan
    E = hand.coupling_matrix
    if plan is not None and plan.wrist is not None:
        if plan.nq != hand.nq or plan.q_names != hand.q_names:
            raise InvalidInput("the schedule's plan is for other coordinates than the hand's")
        return _Plan(plan.times, plan.q, plan.wrist, tuple(str(p) for p in plan.phases),
                     lambda t: E @ plan.at(t))
    if trajectory is None:
        raise InvalidInput(
            "the schedule carries no wrist path (Schedule.plan): pass the trajectory on its clock"
        )
    times, q, wrist, phases = _trajectory_arrays(hand, trajectory)
    return _Plan(times, q, wrist, tuple(str(p) for p in phases),
                 lambda t: E @ interpolate(times, q, t))


def _schedule(schedule: Any) -> Schedule:
    """The schedule as a :class:`Schedule` (from a mapping, a JSON file or text)."""
    return schedule if isinstance(schedule, Schedule) else Schedule.from_dict(
        schedule_document(schedule))


class _Recorder:
    """Penetrations, tensions, joint samples, taken every control tick."""

    def __init__(self, scene: Scene, plan: _Plan, trace: bool = False):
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
        self.depth = {"hand-object": 0.0, "hand-table": 0.0, "object-table": 0.0,
                      "hand-hand": 0.0}
        n = len(scene.hand.channels)
        self.tension_max = np.zeros(n)
        self.saturated = np.zeros(n)
        self.sample_times = sample_times
        self.samples = np.full((len(sample_times), len(scene.hand.joint_names)), np.nan)
        self.next_sample = 0
        self.peak_height = -math.inf  # the object's highest position [m] (world z)

    def record(self, data: Any, t: float, period: float) -> None:
        ncon = data.ncon
        if ncon:
            contacts = data.contact
            dist = np.asarray(contacts.dist[:ncon])
            geoms = np.asarray(contacts.geom[:ncon])
            a, b = self.kind[geoms[:, 0]], self.kind[geoms[:, 1]]
            low, high = np.minimum(a, b), np.maximum(a, b)
            for name, pair in (("hand-object", (1, 2)), ("hand-table", (1, 3)),
                               ("object-table", (2, 3)), ("hand-hand", (1, 1))):
                mask = (low == pair[0]) & (high == pair[1])
                if np.any(mask):
                    self.depth[name] = max(self.depth[name], float(-dist[mask].min()))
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
        if t <= self.plan.end and self.plan.phase_at(t) in FREE_PHASES:
            reference = self.plan.reference(t)
            if reference is not None:
                error = np.abs(self.scene.joint_angles(data) - reference)
                self.free_error = max(self.free_error, float(error.max()))
        while self.next_sample < len(self.sample_times) and \
                self.sample_times[self.next_sample] <= t + 1e-9:
            self.samples[self.next_sample] = self.scene.joint_angles(data)
            self.next_sample += 1


def _run(scene: Scene, data: Any, player: Player | None, wrist: _WristPath | None,
         start: float, end: float, recorder: _Recorder | None, frames: Any = None,
         watch: Any = None) -> float:
    """Step from ``start`` to ``end`` [s] (schedule clock); returns the time reached.

    ``watch(t)`` returning True stops early.
    """
    import mujoco

    model = scene.model
    settings = scene.settings
    steps = settings.steps_per_control
    period = steps * settings.timestep
    t = start
    while t < end - 1e-9:
        if player is not None:
            player.control(data)
        if wrist is not None and wrist.moving(t, t + period):
            for k in range(steps):
                position, quaternion = wrist.at(t + (k + 1) * settings.timestep)
                data.mocap_pos[scene.palm_mocap] = position
                data.mocap_quat[scene.palm_mocap] = quaternion
                mujoco.mj_step(model, data)
        elif wrist is not None:
            position, quaternion = wrist.at(t + period)
            data.mocap_pos[scene.palm_mocap] = position
            data.mocap_quat[scene.palm_mocap] = quaternion
            mujoco.mj_step(model, data, steps)
        else:
            mujoco.mj_step(model, data, steps)
        t += period
        if player is not None:
            player.check_overload(data)
        if not np.all(np.isfinite(data.qpos)):
            raise SimulationError(
                f"the simulation diverged at t = {t:.3f} s: try a smaller SimSettings.timestep",
                t)
        if recorder is not None:
            recorder.record(data, t, period)
        if frames is not None:
            frames.capture(data, t)
        if watch is not None and watch(t):
            break
    return t


def _initial_positions(hand: Hand, schedule: Any) -> np.ndarray:
    """Motor nut positions at the schedule's start [m] (``Schedule.initial``; default 0)."""
    initial = _schedule(schedule).initial
    return np.array([initial.position(c.name) if c.kind == "motor" else 0.0
                     for c in hand.channels])


def _required_directions(posture: Any) -> tuple[bool, ...]:
    if posture is None or getattr(posture, "prehensile", True):
        return (True,) * len(DIRECTIONS)
    return tuple(d == (0.0, 0.0, -1.0) for d in DIRECTIONS)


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
            schedule's ``meta["plan"]`` holds the wrist path (the compiler's schedules do:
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
    from ..taxonomy import posture as get_posture

    obj = load(obj) if isinstance(obj, str) else obj
    if isinstance(posture, str):
        posture = get_posture(posture)
    settings = settings or SimSettings()
    events = schedule_events(hand, schedule)
    plan = _plan(hand, schedule, trajectory)
    times, q_plan, wrist_plan, phases = plan.times, plan.q, plan.wrist, plan.phases
    support = support_of(obj, posture)
    scene = build_scene(hand, obj, settings, seed=seed, object_mass=object_mass,
                        support=support)
    player = Player(scene, events, initial=_initial_positions(hand, schedule))
    data = scene.new_data(q_plan[0], wrist_plan[0], player.state.position)
    path = _WristPath(times, wrist_plan)
    frames = _Frames(scene, video) if video is not None else None

    # 1. settle (before the schedule's clock starts)
    settle = settings.settle_time
    _run(scene, data, player=None, wrist=None, start=-settle, end=0.0, recorder=None,
         frames=frames)
    # Hold every actuator at its zero while settling: the player has not started.
    rest = body_pose(data, scene.object_body)
    # 2. play, 3. hold
    recorder = _Recorder(scene, plan, trace)
    end = max(float(times[-1]), player.end)
    t = 0.0
    if support.kind == "hand":
        # placed onto the hand: let go once the hand is under it
        arrived = [times[i] for i, p in enumerate(phases) if p in FREE_PHASES]
        t = _run(scene, data, player, path, 0.0, float(max(arrived, default=0.0)), recorder,
                 frames)
        release(scene, data)
    t = _run(scene, data, player, path, t, end + settings.hold_time, recorder, frames)
    held = body_pose(data, scene.object_body)
    point = np.zeros(3)
    if posture is not None and not getattr(posture, "prehensile", True) and "lift" in phases:
        # a hook lets its object hang: it is lifted where the hand holds it
        palm = hand.frame_placement(hand.neutral(), "palm_center").homogeneous
        at_palm = wrist_plan[phases.index("lift")] @ palm
        centre = (np.linalg.inv(rest) @ at_palm)[:3, 3]
        vertices = np.asarray(obj.mesh.vertices)
        point = vertices[np.argmin(np.linalg.norm(vertices - centre, axis=1))]
    lift_height = float((held[:3, :3] @ point + held[:3, 3])[2]
                        - (rest[:3, :3] @ point + rest[:3, 3])[2])
    lifted = lift_height >= settings.min_lift
    if render is not None:
        from .render import render_scene

        render_scene(scene, data, render, title=f"{getattr(posture, 'id', '')} / {obj.name}")

    # 4. the six directions
    required = _required_directions(posture)
    results: list[DirectionResult] = []
    simulated = settle + t
    if lifted:
        import mujoco

        size = mujoco.mj_stateSize(scene.model, mujoco.mjtState.mjSTATE_INTEGRATION)
        saved = np.zeros(size)
        mujoco.mj_getState(scene.model, data, saved, mujoco.mjtState.mjSTATE_INTEGRATION)
        saved_player = player.snapshot()
        reference = scene.object_in_palm(data)
        for direction, needed in zip(DIRECTIONS, required, strict=True):
            mujoco.mj_setState(scene.model, data, saved, mujoco.mjtState.mjSTATE_INTEGRATION)
            mujoco.mj_forward(scene.model, data)
            player.restore(saved_player)
            scene.model.opt.gravity[:] = STANDARD_GRAVITY * np.asarray(direction)
            peak = [0.0]

            def watch(_t: float, peak: list[float] = peak) -> bool:
                moved = scene.object_in_palm(data)
                shift = float(np.linalg.norm(moved[:3, 3] - reference[:3, 3]))
                peak[0] = max(peak[0], shift)
                return shift > EARLY_STOP * settings.max_displacement

            reached = _run(scene, data, player, None, t, t + settings.test_time, recorder,
                           frames, watch)
            moved = scene.object_in_palm(data)
            displacement = float(np.linalg.norm(moved[:3, 3] - reference[:3, 3]))
            rotation = _rotation_angle(reference[:3, :3].T @ moved[:3, :3])
            passed = (displacement < settings.max_displacement
                      and rotation < settings.max_rotation)
            results.append(DirectionResult(direction, displacement, rotation, peak[0],
                                           reached - t, passed, needed))
            simulated += reached - t
        scene.model.opt.gravity[:] = [0.0, 0.0, -STANDARD_GRAVITY]
    if frames is not None:
        frames.save()

    # errors against the plan
    error = np.abs(recorder.samples - q_plan @ hand.coupling_matrix.T)
    tracking = recorder.free_error
    closing = [i for i, p in enumerate(phases) if p.startswith("close")]
    last = closing[-1] if closing else len(phases) - 1
    joint_errors = {n: float(e) for n, e in zip(hand.joint_names, error[last], strict=True)}

    names = [c.name for c in hand.channels]
    burned = tuple(names[i] for i in np.flatnonzero(player.state.stopped_at_limit))
    peaks = {names[i]: float(player.state.peak_temperature[i]) for i in player.sma_index}
    hot = tuple(n for n, v in peaks.items() if v > player.sma_params.max_safe_temperature)
    failed = [r for r in results if r.required and not r.passed]
    success = lifted and not failed
    risen = recorder.peak_height - rest[2, 3]
    if not lifted and risen >= 0.01:
        failure = (f"lost during the lift (rose to {risen * 1e3:.0f} mm, ended at "
                   f"{max(lift_height, -1.0) * 1e3:.0f} mm of {settings.min_lift * 1e3:.0f})")
    elif not lifted and lift_height < -0.05:
        failure = f"not lifted (knocked off the {support.kind})"
    elif not lifted:
        failure = f"not lifted (rose {lift_height * 1e3:.0f} mm of {settings.min_lift * 1e3:.0f})"
    elif failed:
        failure = "slipped under gravity " + ", ".join(_direction_name(r.direction)
                                                       for r in failed)
    else:
        failure = ""
    wall = time.perf_counter() - started
    return SimReport(
        object=obj.name,
        posture=str(getattr(posture, "id", "")),
        success=success,
        lifted=lifted,
        lift_height=lift_height,
        directions=tuple(results),
        max_penetration=recorder.depth["hand-object"],
        penetrations=dict(recorder.depth),
        tracking_error=tracking,
        grasp_error=max(joint_errors.values()),
        joint_errors=joint_errors,
        tension_max={n: float(v) for n, v in zip(names, recorder.tension_max, strict=True)},
        tension_limits={n: float(v) for n, v in zip(names, scene.limits, strict=True)},
        saturated_time={n: float(v) for n, v in zip(names, recorder.saturated, strict=True)},
        burned_motors=burned,
        sma_peak_temperature=peaks,
        overheated=hot,
        simulated_time=simulated,
        wall_time=wall,
        real_time_factor=simulated / wall if wall > 0 else math.inf,
        seed=seed,
        failure=failure,
        extra={"trace": {k: np.array(v) for k, v in recorder.trace.items()}}
        if recorder.trace is not None else {},
    )


class _Frames:
    """Video frames, :attr:`FPS` per second of simulated time (written by :meth:`save`).

    CPU rendering (Mesa) costs tens of milliseconds a frame: a 40 s run at 20 frames per
    second, 480 x 360, adds about half a minute.
    """

    FPS = 20

    def __init__(self, scene: Scene, path: str | Path):
        from .render import SceneCamera

        self.path = Path(path)
        self.camera = SceneCamera(scene, width=480, height=360)
        self.frames: list[np.ndarray] = []
        self.next_time = -math.inf

    def capture(self, data: Any, t: float) -> None:
        if t + 1e-9 < self.next_time:
            return
        self.frames.append(self.camera.render(data))
        self.next_time = t + 1.0 / self.FPS

    def save(self) -> None:
        from .render import write_video

        self.camera.close()
        write_video(self.frames, self.path, self.FPS)

