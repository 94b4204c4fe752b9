"""Time one differential-IK step of the whole hand, cyjplan against pink, in the same run.

The step: move the configuration (forward kinematics + Jacobians), build the QP of 5
fingertip position tasks + a posture task + joint-range and joint-speed limits, solve it.
Run twice: without and with the self-collision limit (pink: its ``SelfCollisionBarrier`` over
the same 105 capsule pairs). Both libraries visit the same sequence of configurations, use
the same model (coupled, 17 coordinates with mimic DIPs) and the same QP solver.

Then the QP solvers alone on the problems cyjplan built: daqp, proxqp and osqp through
qpsolvers, and OSQP's own API set up once and updated with warm starts.

Usage: ``python benchmarks/bench_ik.py [--steps N] [--solver daqp] [--pose fist]``. Prints
median and p95 per step [us] and the ratio cyjplan / pink.
"""

from __future__ import annotations

import argparse
import platform
import time
import warnings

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
    limits = [ConfigurationLimit(hand), VelocityLimit(hand)]
    return [*limits, CollisionLimit(hand)] if collision else limits


def trajectory(hand, steps: int, collision: bool, pose: str) -> tuple[list[np.ndarray], dict]:
    """The configurations cyjplan's loop visits, from the open hand to a named pose's tips."""
    goal = hand.pose(pose)
    targets = {tip: hand.frame_placement(goal, tip).translation.copy() for tip in TIPS}
    configuration = Configuration(hand, hand.neutral())
    result = converge(configuration, tip_tasks(hand, targets), DT,
                      limits=limits_of(hand, collision), max_steps=steps, tolerance=0.0,
                      record=True)
    return list(result.path[:steps]), targets


def time_cyjplan(hand, visited, targets, collision: bool, solver: str, repeats: int):
    all_tasks = tip_tasks(hand, targets)
    limits = limits_of(hand, collision)
    configuration = Configuration(hand, visited[0])
    samples, velocities = [], []
    for _ in range(repeats):
        for q in visited:
            start = time.perf_counter()
            configuration.update(q)
            velocity = solve_ik(configuration, all_tasks, DT, solver=solver, limits=limits)
            samples.append(time.perf_counter() - start)
            velocities.append(velocity)
    return samples, velocities[: len(visited)]


def time_pink(hand, visited, targets, collision: bool, solver: str, repeats: int):
    import pink
    from pink.barriers import SelfCollisionBarrier
    from pink.tasks import FrameTask as PinkFrameTask
    from pink.tasks import PostureTask as PinkPostureTask

    model = hand.model
    tasks = []
    for tip in TIPS:
        task = PinkFrameTask(tip, position_cost=1.0, orientation_cost=0.0)
        task.set_target(pin.SE3(np.eye(3), targets[tip]))
        tasks.append(task)
    posture = PinkPostureTask(cost=POSTURE_COST)
    posture.set_target(hand.neutral())
    all_tasks = [*tasks, posture]
    collision_model = hand.collision_model if collision else None
    configuration = pink.Configuration(
        model, model.createData(), visited[0], collision_model=collision_model
    )
    barriers = None
    if collision:
        barriers = [
            SelfCollisionBarrier(
                n_collision_pairs=len(hand.collision_model.collisionPairs), d_min=1e-3
            )
        ]
    samples, velocities = [], []
    for _ in range(repeats):
        for q in visited:
            start = time.perf_counter()
            configuration.update(q)
            velocity = pink.solve_ik(
                configuration,
                all_tasks,
                DT,
                solver=solver,
                barriers=barriers,
                safety_break=False,
            )
            samples.append(time.perf_counter() - start)
            velocities.append(velocity)
    return samples, velocities[: len(visited)]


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
        self.solver.setup(
            upper,
            np.zeros(nv),
            A,
            -np.ones(nv + max_rows),
            np.ones(nv + max_rows),
            verbose=False,
            warm_starting=True,
            **settings,
        )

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
        self.solver.update(
            q=problem.q,
            l=lower,
            u=upper,
            Px=problem.P[self.p_rows, self.p_cols],
            Ax=dense_A[self.a_rows, self.a_cols],
        )
        result = self.solver.solve()
        return result.x


def time_solvers(problems: list[qpsolvers.Problem], repeats: int) -> None:
    reference = [qpsolvers.solve_problem(p, solver="daqp").x for p in problems]
    rows = []
    for solver in ("daqp", "proxqp", "osqp"):
        if solver not in qpsolvers.available_solvers:
            continue
        samples, errors = [], []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for _ in range(repeats):
                for problem, x_ref in zip(problems, reference, strict=True):
                    start = time.perf_counter()
                    x = qpsolvers.solve_problem(problem, solver=solver).x
                    samples.append(time.perf_counter() - start)
                    if x is None or x_ref is None:
                        errors.append(np.inf)
                    else:
                        errors.append(float(np.abs(x - x_ref).max()))
        rows.append((f"{solver} (qpsolvers)", *stats(samples), max(errors)))
    try:
        max_rows = max(p.G.shape[0] if p.G is not None else 0 for p in problems)
        for label, settings in (
            ("osqp own API, warm", {}),
            ("osqp own API, warm, eps 1e-8", {"eps_abs": 1e-8, "eps_rel": 1e-8}),
        ):
            warm = OsqpWarm(problems[0].P.shape[0], max(max_rows, 1), **settings)
            samples, errors = [], []
            for _ in range(repeats):
                for problem, x_ref in zip(problems, reference, strict=True):
                    start = time.perf_counter()
                    x = warm.solve(problem)
                    samples.append(time.perf_counter() - start)
                    errors.append(float(np.abs(x - x_ref).max()))
            rows.append((label, *stats(samples), max(errors)))
    except ImportError:
        pass
    print(
        f"{'solver':34s} {'median [us]':>12s} {'p95 [us]':>10s} {'max |dq - dq_daqp| [rad]':>26s}"
    )
    for label, median, p95, error in rows:
        print(f"{label:34s} {median:12.1f} {p95:10.1f} {error:26.2e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="IK steps per trajectory")
    parser.add_argument("--quick", action="store_const", const=10, dest="steps", help="10 steps")
    parser.add_argument("--repeats", type=int, default=5, help="passes over the trajectory")
    parser.add_argument("--solver", default="daqp", help="QP solver for both libraries")
    parser.add_argument("--pose", default="fist", help="named pose: its fingertips are the targets")
    args = parser.parse_args()
    hand = cyjplan.load_hand()
    print(
        f"machine: {platform.processor() or platform.machine()}, {platform.python_version()},"
        f" pinocchio {pin.__version__}, qpsolvers {qpsolvers.__version__}"
    )
    print(f"hand: {hand}; 5 fingertip tasks + posture; dt = {DT} s; solver {args.solver}\n")
    for collision in (False, True):
        visited, targets = trajectory(hand, args.steps, collision, args.pose)
        ours, ours_v = time_cyjplan(hand, visited, targets, collision, args.solver, args.repeats)
        theirs, theirs_v = time_pink(hand, visited, targets, collision, args.solver, args.repeats)
        m_ours, p_ours = stats(ours)
        m_pink, p_pink = stats(theirs)
        label = "with self-collision limits" if collision else "joint limits only"
        print(f"IK step, {label} ({len(ours)} steps):")
        print(f"  cyjplan  median {m_ours:8.1f} us   p95 {p_ours:8.1f} us")
        print(f"  pink     median {m_pink:8.1f} us   p95 {p_pink:8.1f} us")
        print(f"  ratio cyjplan / pink: median {m_ours / m_pink:.3f}, p95 {p_ours / p_pink:.3f}")
        print()
    visited, targets = trajectory(hand, args.steps, True, args.pose)
    tasks, limits = tip_tasks(hand, targets), limits_of(hand, True)
    problems = [build_ik(Configuration(hand, q), tasks, DT, limits=limits) for q in visited]
    print(f"QP solvers alone on the {len(problems)} collision-limited problems (17 variables):")
    time_solvers(problems, max(1, args.repeats // 2))


if __name__ == "__main__":
    main()
