"""Time one differential-IK step of the whole hand: cyjplan, pink and mink on the same QP.

The step: move the configuration (forward kinematics + Jacobians), build the QP of 5
fingertip position tasks + a posture task + joint-range and joint-speed limits, solve it.
Run twice: without and with the self-collision limit over the hand's 105 link pairs.

The three libraries are given the same problem, and the benchmark checks that they solve it
before it times anything: at every timed configuration, pink's and mink's joint velocities must
equal cyjplan's to ``AGREEMENT`` [rad/s] (max over the 17 coordinates), else it stops. The one
exception is stated where it is printed: mink on a step where a pair is already closer than the
safety distance (see below). What "the same problem" takes:

- Position tasks. pink's and mink's ``FrameTask`` error is the body twist
  ``log6(T*^-1 T)``; with a zero orientation cost its translation part still couples with the
  rotation. mink's target rotation is set, at every step, to the tip's current one (inside the
  timed step, as a mink user needs it): its error and Jacobian are then the position ones.
  pink's Jacobian is ``Jlog6``'s, whose translation rows keep ``1/2 [t]x J_omega`` for a
  position error t even then, so pink gets a position task written on its own ``Task`` base
  (:func:`pink_position_task`); its stock ``FrameTask``, re-targeted the same way, is timed
  beside it for reference, with its (large) velocity difference printed.
- The coupling. pink reads the same URDF with mimic DIPs (17 coordinates). mink works on
  MuJoCo's 21 joints: the 4 DIP = 0.6667 PIP equalities of the MJCF go in as exact equality
  constraints (``constraints=[EqualityConstraintTask]``), the posture task costs nothing on
  the DIPs, and its 21 velocities are compared through the coupling matrix.
- Limits. Joint ranges with gain 0.5, joint speeds 2 rad/s, and the collision rows
  ``-J_d dq <= 0.5 (d - 1 mm)`` for pairs closer than 10 mm. pink has no collision limit:
  its ``SelfCollisionBarrier`` gives ``-J_d dq / dt <= gain (d - d_min)`` on every pair,
  so gain = 0.5 / dt and no safe-displacement cost. mink's ``CollisionAvoidanceLimit``
  bounds ``-J_d dq`` by ``gain (d - d_min) / dt``, so gain = 0.5 dt; but for a pair already
  closer than ``d_min`` its bound is 0 (do not come closer) where cyjplan's and pink's is
  ``0.5 (d - d_min) < 0`` (move apart): on those steps mink's velocity is not asserted.

Only moving steps are timed: the configurations cyjplan's own loop visits from the open hand
towards a named pose's fingertips, up to the first whose velocity has fallen under
``MOVING`` of its largest (a converged step has no active rows and is not what IK costs).

Then the QP solvers alone on the problems cyjplan built: daqp, proxqp and osqp through
qpsolvers, and OSQP's own API set up once and updated with warm starts.

Usage: ``python benchmarks/bench_ik.py [--steps N] [--repeats N] [--solver daqp]
[--pose fist] [--quick]``. Prints median and p95 per step [us] and the ratios to cyjplan.
"""

from __future__ import annotations

import argparse
import platform
import time
import warnings
from importlib.metadata import version

import numpy as np
import pinocchio as pin
import qpsolvers

import cyjplan
from cyjplan.ik import (
    CollisionLimit,
    Configuration,
    ConfigurationLimit,
    FrameTask,
    PostureTask,
    VelocityLimit,
    build_ik,
    converge,
    solve_ik,
)

TIPS = ("thumb_tip", "index_tip", "middle_tip", "ring_tip", "little_tip")
DT = 0.01  # [s]
POSTURE_COST = 1e-3  # [cost/rad]
LIMIT_GAIN = 0.5  # joint ranges and collision pairs: the fraction of the margin per step
SAFETY_DISTANCE = 1e-3  # [m]
INFLUENCE_DISTANCE = 1e-2  # [m]
AGREEMENT = 1e-5  # [rad/s]: largest velocity difference to cyjplan accepted
MOVING = 0.02  # a step is timed while its velocity is above this fraction of the largest


class Disagreement(RuntimeError):
    """A library solved a different problem than cyjplan's."""


def stats(samples: list[float]) -> tuple[float, float]:
    """Median and 95th percentile of timings in [s], returned in [us]."""
    array = np.array(samples) * 1e6
    return float(np.median(array)), float(np.percentile(array, 95))


def tip_tasks(hand, targets: dict[str, np.ndarray]) -> list:
    """Fingertip position tasks on ``targets`` [m] and a posture task towards the open hand."""
    tasks: list = []
    for tip in TIPS:
        task = FrameTask(tip, position_cost=1.0, orientation_cost=0.0)
        task.set_position_target(targets[tip])
        tasks.append(task)
    posture = PostureTask(cost=POSTURE_COST)
    posture.set_target(hand.neutral())
    return [*tasks, posture]


def limits_of(hand, collision: bool) -> list:
    """Joint ranges and speeds, and the self-collision limit if ``collision``."""
    limits = [ConfigurationLimit(hand, gain=LIMIT_GAIN), VelocityLimit(hand)]
    if collision:
        limits.append(CollisionLimit(hand, safety_distance=SAFETY_DISTANCE,
                                     influence_distance=INFLUENCE_DISTANCE, gain=LIMIT_GAIN))
    return limits


def trajectory(hand, steps: int, collision: bool, pose: str) -> tuple[list[np.ndarray], dict]:
    """The moving configurations cyjplan's loop visits, from the open hand to a pose's tips."""
    goal = hand.pose(pose)
    targets = {tip: hand.frame_placement(goal, tip).translation.copy() for tip in TIPS}
    configuration = Configuration(hand, hand.neutral())
    result = converge(configuration, tip_tasks(hand, targets), DT,
                      limits=limits_of(hand, collision), max_steps=steps, tolerance=0.0,
                      record=True)
    path = np.asarray(result.path[: steps + 1])
    speed = np.abs(np.diff(path, axis=0)).max(axis=1) / DT  # [rad/s] of each step
    slow = np.flatnonzero(speed < MOVING * speed.max())
    end = int(slow[0]) if slow.size else len(speed)
    return [q.copy() for q in path[:end]], targets


class Cyjplan:
    """cyjplan's step: update the configuration, solve the QP."""

    name = "cyjplan"

    def __init__(self, hand, targets, collision: bool, solver: str):
        self.tasks = tip_tasks(hand, targets)
        self.limits = limits_of(hand, collision)
        self.configuration = Configuration(hand, hand.neutral())
        self.solver = solver

    def step(self, q: np.ndarray) -> np.ndarray:
        self.configuration.update(q)
        return solve_ik(self.configuration, self.tasks, DT, solver=self.solver,
                        limits=self.limits)


def pink_position_task(frame: str, target: np.ndarray):
    """A position-only task on pink's ``Task`` base: e = p - p* [m], J = J_v (palm axes).

    pink has no position task; its ``FrameTask``'s translation rows are those of
    ``Jlog6(T*^-1 T)``, which carry ``1/2 [t]x J_omega`` whenever the position error t is not
    zero, even with the target rotation set to the current one.
    """
    from pink.tasks import Task as PinkTask

    class PositionTask(PinkTask):
        def __init__(self):
            super().__init__(cost=1.0)
            self.frame, self.target = frame, target

        def compute_error(self, configuration):
            return configuration.get_transform_frame_to_world(self.frame).translation - target

        def compute_jacobian(self, configuration):
            model, data = configuration.model, configuration.data
            frame_id = model.getFrameId(self.frame)
            return pin.getFrameJacobian(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)[:3]

        def __repr__(self):
            return f"PositionTask({self.frame!r})"

    return PositionTask()


class Pink:
    """pink's step on the same URDF model (mimic DIPs): update, solve.

    ``frame_task=True``: pink's own ``FrameTask`` (zero orientation cost), its target rotation
    set to the tip's current one at every step, inside the timed step. Not the same problem
    (see :func:`pink_position_task`): it is timed for reference, its difference reported.
    """

    def __init__(self, hand, targets, collision: bool, solver: str, frame_task: bool = False):
        import pink
        from pink.barriers import SelfCollisionBarrier
        from pink.limits import ConfigurationLimit as PinkConfigurationLimit
        from pink.limits import VelocityLimit as PinkVelocityLimit
        from pink.tasks import FrameTask as PinkFrameTask
        from pink.tasks import PostureTask as PinkPostureTask

        self.pink, self.solver, self.targets = pink, solver, targets
        self.name = "pink FrameTask" if frame_task else "pink"
        model = hand.model
        self.frames = {tip: PinkFrameTask(tip, position_cost=1.0, orientation_cost=0.0)
                       for tip in TIPS} if frame_task else {}
        positions = [] if frame_task else [pink_position_task(tip, targets[tip]) for tip in TIPS]
        posture = PinkPostureTask(cost=POSTURE_COST)
        posture.set_target(hand.neutral())
        self.tasks = [*self.frames.values(), *positions, posture]
        self.limits = [PinkConfigurationLimit(model, config_limit_gain=LIMIT_GAIN),
                       PinkVelocityLimit(model)]
        collision_model = hand.collision_model if collision else None
        self.configuration = pink.Configuration(model, model.createData(), hand.neutral(),
                                                collision_model=collision_model)
        self.barriers = None
        if collision:
            self.barriers = [SelfCollisionBarrier(
                n_collision_pairs=len(hand.collision_model.collisionPairs),
                gain=LIMIT_GAIN / DT, safe_displacement_gain=0.0, d_min=SAFETY_DISTANCE)]

    def step(self, q: np.ndarray) -> np.ndarray:
        configuration = self.configuration
        configuration.update(q)
        for tip, task in self.frames.items():
            rotation = configuration.get_transform_frame_to_world(tip).rotation
            task.set_target(pin.SE3(rotation, self.targets[tip]))
        return self.pink.solve_ik(configuration, self.tasks, DT, solver=self.solver,
                                  limits=self.limits, barriers=self.barriers,
                                  safety_break=False)


class Mink:
    """mink's step on the MJCF (21 joints, the DIP couplings as equality constraints)."""

    name = "mink"

    def __init__(self, hand, targets, collision: bool, solver: str):
        import mink
        import mujoco

        self.mink, self.solver, self.targets = mink, solver, targets
        self.coupling = np.asarray(hand.coupling_matrix)  # (21, 17): joint angles from q
        model = mujoco.MjModel.from_xml_path(str(hand.mjcf_path))
        names = [model.joint(j).name for j in range(model.njnt)]
        if names != list(hand.joint_names):
            raise Disagreement(f"MJCF joints {names} are not the hand's {hand.joint_names}")
        self.frames = {tip: mink.FrameTask(tip, "site", position_cost=1.0,
                                           orientation_cost=0.0) for tip in TIPS}
        mimic = [i for i, name in enumerate(names) if name not in hand.q_names]
        cost = np.full(model.nv, POSTURE_COST)
        cost[mimic] = 0.0
        posture = mink.PostureTask(model, cost=cost)
        posture.set_target(self.coupling @ hand.neutral())
        self.tasks = [*self.frames.values(), posture]
        self.constraints = [mink.EqualityConstraintTask(model, cost=1.0)]
        speeds = np.asarray(hand.model.velocityLimit)
        velocity = {name: float(speeds[hand.q_names.index(name)]) if name in hand.q_names
                    else float(speeds.max()) for name in names}  # a DIP is bound by its PIP
        self.limits = [mink.ConfigurationLimit(model, gain=LIMIT_GAIN),
                       mink.VelocityLimit(model, velocity)]
        if collision:
            pairs = [([a], [b]) for a, b in self_collision_pairs(hand)]
            self.limits.append(mink.CollisionAvoidanceLimit(
                model, pairs, gain=LIMIT_GAIN * DT,
                minimum_distance_from_collisions=SAFETY_DISTANCE,
                collision_detection_distance=INFLUENCE_DISTANCE))
        self.configuration = mink.Configuration(model, self.coupling @ hand.neutral())

    def step(self, q: np.ndarray) -> np.ndarray:
        mink, configuration = self.mink, self.configuration
        configuration.update(self.coupling @ q)
        for tip, task in self.frames.items():
            rotation = mink.SO3.from_matrix(configuration.data.site(tip).xmat.reshape(3, 3))
            task.set_target(mink.SE3.from_rotation_and_translation(rotation, self.targets[tip]))
        return mink.solve_ik(configuration, self.tasks, DT, solver=self.solver,
                             limits=self.limits, constraints=self.constraints,
                             safety_break=False)

    def in_coupled(self, velocity: np.ndarray) -> np.ndarray:
        """The 21 joint velocities as cyjplan's 17, after checking they obey the coupling."""
        coupled, *_ = np.linalg.lstsq(self.coupling, velocity, rcond=None)
        off = float(np.abs(self.coupling @ coupled - velocity).max())
        if off > AGREEMENT:
            raise Disagreement(f"mink's DIP velocities break the coupling by {off:.2e} rad/s")
        return coupled


def self_collision_pairs(hand) -> list[tuple[str, str]]:
    """The hand's checked link pairs by MJCF geom name (the URDF's and the MJCF's agree)."""
    objects = hand.collision_model.geometryObjects
    return [(objects[p.first].name, objects[p.second].name)
            for p in hand.collision_model.collisionPairs]


def differences(reference, others, visited: list[np.ndarray]) -> tuple[dict, dict, int]:
    """Largest velocity difference [rad/s] of each library to ``reference`` over ``visited``.

    Returns the differences on the steps where every pair is at least the safety distance
    apart, the differences on the others (mink's rule differs there: a pair already closer
    than ``d_min`` gets ``J_d dq >= 0``, cyjplan's and pink's must move apart by
    ``0.5 (d_min - d)``), and the number of those other steps.
    """
    worst = {runner.name: 0.0 for runner in others}
    inside = {runner.name: 0.0 for runner in others}
    collision = next((limit for limit in reference.limits if isinstance(limit, CollisionLimit)),
                     None)
    count = 0
    for q in visited:
        expected = reference.step(q)
        close = collision is not None and min(
            collision.distances(reference.configuration).values()) < SAFETY_DISTANCE
        count += close
        for runner in others:
            velocity = runner.step(q)
            if isinstance(runner, Mink):
                velocity = runner.in_coupled(velocity)
            error = float(np.abs(velocity - expected).max())
            bucket = inside if close and isinstance(runner, Mink) else worst
            bucket[runner.name] = max(bucket[runner.name], error)
    return worst, inside, count


def time_steps(runners, visited: list[np.ndarray], repeats: int) -> dict[str, list[float]]:
    """Per-step times [s]; the libraries alternate pass by pass (same machine load)."""
    samples: dict[str, list[float]] = {runner.name: [] for runner in runners}
    for _ in range(repeats):
        for runner in runners:
            times = samples[runner.name]
            for q in visited:
                start = time.perf_counter()
                runner.step(q)
                times.append(time.perf_counter() - start)
    return samples


def compare(hand, args, collision: bool) -> None:
    """Check that pink and mink solve cyjplan's problem on the moving steps, then time them."""
    visited, targets = trajectory(hand, args.steps, collision, args.pose)
    same = [kind(hand, targets, collision, args.solver) for kind in (Cyjplan, Pink, Mink)]
    stock = Pink(hand, targets, collision, args.solver, frame_task=True)
    worst, inside, count = differences(same[0], [*same[1:], stock], visited)
    for runner in same[1:]:
        if worst[runner.name] > AGREEMENT:
            raise Disagreement(f"{runner.name}'s velocities differ from cyjplan's by"
                               f" {worst[runner.name]:.2e} rad/s (more than {AGREEMENT:.0e}):"
                               " not the same problem")
    samples = time_steps([*same, stock], visited, args.repeats)
    label = "with self-collision limits" if collision else "joint limits only"
    print(f"IK step, {label}: {len(visited)} moving steps x {args.repeats} passes")
    print("  max |v - v_cyjplan| [rad/s]: " + ", ".join(
        f"{runner.name} {worst[runner.name]:.1e}" for runner in same[1:])
        + f" (asserted <= {AGREEMENT:.0e}); {stock.name} {worst[stock.name]:.1e}"
        " (log6 coupling: another problem, timed for reference)")
    if count:
        print(f"  {count} steps with a pair inside the safety distance, where mink's rule differs:"
              f" max |v - v_cyjplan| {inside['mink']:.1e} rad/s there (not asserted)")
    m_ours, p_ours = stats(samples["cyjplan"])
    for name, times in samples.items():
        median, p95 = stats(times)
        ratio = "" if name == "cyjplan" else (
            f"   / cyjplan: median {median / m_ours:.2f}, p95 {p95 / p_ours:.2f}")
        print(f"  {name:15s} median {median:8.1f} us   p95 {p95:8.1f} us{ratio}")
    print()


class OsqpWarm:
    """OSQP's own API: set up once with a dense pattern, then update values and warm start."""

    def __init__(self, nv: int, max_rows: int, **settings):
        import osqp
        from scipy import sparse

        self.nv, self.max_rows = nv, max_rows
        upper = sparse.triu(np.ones((nv, nv)), format="csc")
        self.p_rows, self.p_cols = upper.nonzero()
        order = np.lexsort((self.p_rows, self.p_cols))  # CSC order: by column, then row
        self.p_rows, self.p_cols = self.p_rows[order], self.p_cols[order]
        pattern = np.vstack([np.eye(nv), np.ones((max_rows, nv))])
        A = sparse.csc_matrix(pattern)
        self.a_rows, self.a_cols = A.nonzero()
        order = np.lexsort((self.a_rows, self.a_cols))
        self.a_rows, self.a_cols = self.a_rows[order], self.a_cols[order]
        self.solver = osqp.OSQP()
        self.solver.setup(upper, np.zeros(nv), A, -np.ones(nv + max_rows),
                          np.ones(nv + max_rows), verbose=False, warm_starting=True, **settings)

    def solve(self, problem: qpsolvers.Problem) -> np.ndarray:
        nv, rows = self.nv, self.max_rows
        dense_A = np.zeros((nv + rows, nv))
        dense_A[:nv] = np.eye(nv)
        lower = np.full(nv + rows, -np.inf)
        upper = np.full(nv + rows, np.inf)
        lower[:nv], upper[:nv] = problem.lb, problem.ub
        if problem.G is not None:
            m = problem.G.shape[0]
            dense_A[nv : nv + m] = problem.G
            upper[nv : nv + m] = problem.h
        self.solver.update(q=problem.q, l=lower, u=upper, Px=problem.P[self.p_rows, self.p_cols],
                           Ax=dense_A[self.a_rows, self.a_cols])
        return self.solver.solve().x


def _time_solver(solve, problems, reference, repeats: int) -> tuple[float, float, float]:
    samples, errors = [], []
    for _ in range(repeats):
        for problem, x_ref in zip(problems, reference, strict=True):
            start = time.perf_counter()
            x = solve(problem)
            samples.append(time.perf_counter() - start)
            errors.append(np.inf if x is None or x_ref is None else float(np.abs(x - x_ref).max()))
    return (*stats(samples), max(errors))


def time_solvers(problems: list[qpsolvers.Problem], repeats: int) -> None:
    reference = [qpsolvers.solve_problem(p, solver="daqp").x for p in problems]
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for solver in ("daqp", "proxqp", "osqp"):
            if solver in qpsolvers.available_solvers:
                def solve(p, solver=solver):
                    return qpsolvers.solve_problem(p, solver=solver).x
                rows.append((f"{solver} (qpsolvers)",
                             *_time_solver(solve, problems, reference, repeats)))
    try:
        max_rows = max(p.G.shape[0] if p.G is not None else 0 for p in problems)
        for label, settings in (("osqp own API, warm", {}),
                                ("osqp own API, warm, eps 1e-8",
                                 {"eps_abs": 1e-8, "eps_rel": 1e-8})):
            warm = OsqpWarm(problems[0].P.shape[0], max(max_rows, 1), **settings)
            rows.append((label, *_time_solver(warm.solve, problems, reference, repeats)))
    except ImportError:
        pass
    header = f"{'solver':34s} {'median [us]':>12s} {'p95 [us]':>10s}"
    print(f"{header} {'max |dq - dq_daqp| [rad]':>26s}")
    for label, median, p95, error in rows:
        print(f"{label:34s} {median:12.1f} {p95:10.1f} {error:26.2e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="IK steps per trajectory at most")
    parser.add_argument("--quick", action="store_true", help="10 steps, 1 pass")
    parser.add_argument("--repeats", type=int, default=5, help="passes over the trajectory")
    parser.add_argument("--solver", default="daqp", help="QP solver for every library")
    parser.add_argument("--pose", default="fist", help="named pose: its fingertips are the targets")
    args = parser.parse_args()
    if args.quick:
        args.steps, args.repeats = 10, 1
    import mujoco

    hand = cyjplan.load_hand()
    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()},"
          f" pinocchio {pin.__version__}, qpsolvers {qpsolvers.__version__}, pink"
          f" {version('pin-pink')}, mink {version('mink')}, mujoco"
          f" {mujoco.__version__}")
    print(f"hand: {hand}; 5 fingertip position tasks + posture; dt = {DT} s; solver"
          f" {args.solver}\n")
    for collision in (False, True):
        compare(hand, args, collision)
    visited, targets = trajectory(hand, args.steps, True, args.pose)
    tasks, limits = tip_tasks(hand, targets), limits_of(hand, True)
    problems = [build_ik(Configuration(hand, q), tasks, DT, limits=limits) for q in visited]
    print(f"QP solvers alone on the {len(problems)} collision-limited problems (17 variables):")
    time_solvers(problems, max(1, args.repeats // 2))


if __name__ == "__main__":
    main()
