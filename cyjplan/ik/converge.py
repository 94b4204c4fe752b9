r"""Iterate the differential IK until it settles: :func:`converge`.

Each step solves the QP of :func:`~cyjplan.ik.solve_ik` at the current configuration and
integrates the displacement :math:`\Delta q = v\,\mathrm{d}t` [rad]. The loop stops at the
first of:

- ``goal(configuration)`` true before a step (:attr:`Stop.GOAL`);
- a displacement whose norm is under ``tolerance`` [rad] (:attr:`Stop.TOLERANCE`);
- a QP with no solution (:attr:`Stop.NO_SOLUTION`: the configuration stays where the last
  step left it);
- ``max_steps`` steps (:attr:`Stop.MAX_STEPS`).

The loops of the gesture library, the gesture motion, the Kapandji test, the grasp motion's
closing and the thumb's fallback IK are this loop with different parameters.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import NoSolutionFound
from .configuration import Configuration
from .solve_ik import solve_ik
from .tasks import Task

#: A per-step hook: the 0-based step index and the configuration.
StepHook = Callable[[int, Configuration], None]


class Stop(enum.Enum):
    """Why :func:`converge` stopped."""

    GOAL = "goal"
    TOLERANCE = "tolerance"
    NO_SOLUTION = "no_solution"
    MAX_STEPS = "max_steps"


@dataclass(frozen=True)
class Convergence:
    """The outcome of :func:`converge`.

    Attributes:
        q: The final configuration [rad], read-only.
        steps: Number of steps integrated.
        stop: Why the loop stopped.
        residual: Norm of the last displacement solved for [rad] (the quantity compared
            with the tolerance); ``inf`` if no QP was solved.
        path: With ``record``, the start and the configuration after every step [rad];
            empty otherwise.
    """

    q: np.ndarray = field(repr=False)
    steps: int
    stop: Stop
    residual: float
    path: tuple[np.ndarray, ...] = field(default=(), repr=False)

    def __post_init__(self) -> None:
        """Store ``q`` as a read-only copy."""
        q = np.array(self.q, dtype=float)
        q.flags.writeable = False
        object.__setattr__(self, "q", q)

    @property
    def converged(self) -> bool:
        """Whether the goal was met or the displacement fell under the tolerance."""
        return self.stop in (Stop.GOAL, Stop.TOLERANCE)


def converge(
    configuration: Configuration,
    tasks: Iterable[Task],
    dt: float,
    *,
    max_steps: int,
    tolerance: float,
    norm_ord: float | None = None,
    min_steps: int = 0,
    apply_small_step: bool = True,
    max_displacement: float | None = None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    goal: Callable[[Configuration], bool] | None = None,
    before_step: StepHook | None = None,
    after_step: StepHook | None = None,
    record: bool = False,
    **options,
) -> Convergence:
    r"""Step the IK from ``configuration`` (moved in place) until it settles (module docstring).

    Args:
        configuration: The start; it ends at the result.
        tasks: The tasks (their targets may change in the hooks).
        dt: Integration step [s].
        max_steps: Largest number of steps.
        tolerance: A displacement with a norm under this [rad] stops the loop.
        norm_ord: ``ord`` of ``numpy.linalg.norm`` for it (None: Euclidean, ``np.inf``: max).
        min_steps: The tolerance test applies from this 0-based step index on.
        apply_small_step: Whether the displacement that stops the loop is still integrated.
        max_displacement: Clip every coordinate of the displacement to this [rad].
        bounds: Clip every configuration reached to ``(lower, upper)`` [rad].
        goal: Tested before each step; true stops the loop.
        before_step: Called before each QP (e.g. to move a target or a bound).
        after_step: Called after each integrated step.
        record: Keep the configurations in :attr:`Convergence.path`.
        **options: Passed to :func:`~cyjplan.ik.solve_ik` at every step: ``solver``,
            ``damping``, ``limits``, ``coupling``, ``safety_break``, solver options.

    Returns:
        The final configuration, the step count, why it stopped, the last step's norm.
    """
    path = [configuration.q.copy()]  # cheap beside a QP; returned only with ``record``
    stop, steps, residual = Stop.MAX_STEPS, 0, np.inf
    for step in range(max_steps):
        if goal is not None and goal(configuration):
            stop = Stop.GOAL
            break
        if before_step is not None:
            before_step(step, configuration)
        displacement = _displacement(configuration, tasks, dt, max_displacement, **options)
        if displacement is None:
            stop = Stop.NO_SOLUTION
            break
        residual = float(np.linalg.norm(displacement, norm_ord))
        small = step >= min_steps and residual < tolerance
        if small and not apply_small_step:
            stop = Stop.TOLERANCE
            break
        _integrate(configuration, displacement, bounds)
        steps += 1
        path.append(configuration.q.copy())
        if after_step is not None:
            after_step(step, configuration)
        if small:
            stop = Stop.TOLERANCE
            break
    return Convergence(configuration.q, steps, stop, residual, tuple(path) if record else ())


def _displacement(configuration: Configuration, tasks: Iterable[Task], dt: float,
                  max_displacement: float | None, **options) -> np.ndarray | None:
    """The IK's displacement [rad], clipped to ``max_displacement``; None if no solution."""
    try:
        velocity = solve_ik(configuration, tasks, dt, **options)
    except NoSolutionFound:
        return None
    displacement = velocity * dt
    if max_displacement is None:
        return displacement
    return np.clip(displacement, -max_displacement, max_displacement)


def _integrate(configuration: Configuration, displacement: np.ndarray,
               bounds: tuple[np.ndarray, np.ndarray] | None) -> None:
    """Move by ``displacement`` [rad], then clip to ``bounds`` [rad] if given."""
    q = configuration.integrate(displacement, 1.0)
    configuration.update(q if bounds is None else np.clip(q, *bounds))
