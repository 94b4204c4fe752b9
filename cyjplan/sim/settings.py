"""The numbers of a validation run: physics, actuation, the test (:class:`SimSettings`).

Units: [m], [rad], [s], [N], [kg].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..exceptions import InvalidInput
from ..tendons.channels import tendon_stiffness
from ..units import STANDARD_GRAVITY

__all__ = ["STANDARD_GRAVITY", "SimSettings"]


@dataclass(frozen=True)
class SimSettings:
    """Numbers of a validation run (physics, actuation, test), all SI.

    Attributes:
        timestep: Physics step in [s]. 3 ms: contacts stay within about 0.5 mm (at 4 ms,
            with MuJoCo's contact time constant held at two steps, a bottle's grip sank
            2.4 mm into it; 2 ms costs 1.4x the time for 0.3 mm).
        control_period: Period of the actuation update (SMA thermal step, recording) in [s].
        tendon_stiffness: Axial stiffness of an actuated tendon in [N/m] (the compiler's).
        tendon_damping: Damping of a taut actuated tendon in [N s/m].
        joint_friction: Dry friction of the flexion joints and the thumb's CMC ab/ad in [N m]
            (:mod:`cyjplan.sim.scene`).
        lateral_friction: Dry friction of the joints a return spring holds against an SMA
            (the fingers' ab/ad, the thumb's CMC rotation) in [N m].
        impratio: MuJoCo's frictional-to-normal impedance ratio (elliptic cones).
        solver_iterations: Constraint solver iterations per step.
        noslip_iterations: Iterations of MuJoCo's noslip post-solver (0: off). MuJoCo's soft
            contacts let an object held inside its friction cones creep under a steady load
            (a few mm/s: the 40 mm ball slid out of its three-finger pinch in 4 s); the
            noslip pass removes that creep, as Coulomb friction has none (three quarters of a
            step's time once the hand holds the object).
        noslip_before_lift: Run the noslip pass from the start (the settle, the approach,
            the closing on the support), not only from the lift on. The default: from the
            lift on only saves ~15 % of a validation, but it changed a verdict (the 40 mm
            ball's precision-sphere grasp slipped in 4 of 6 directions; it holds with it).
        table: Whether to put a table under the object.
        settle_time: Time the object rests on the table before the schedule starts, in [s].
        hold_time: Time the lifted object is held (gravity down) before the test, in [s].
        test_time: Time of each of the six gravity directions of the test, in [s] (>= 1).
        max_displacement: Largest object displacement relative to the hand that passes, [m].
        max_rotation: Largest object rotation relative to the hand that passes, in [rad].
        min_lift: Smallest rise of the object with the hand's lift that counts as lifted, [m].
        max_settle_shift: Largest move of the object while it settles on its support, from
            where the plan put it (translation [m], rotation [rad]), that is not reported as
            "not at rest where planned" (a mesh whose pose in its file is not a stable one
            on the table topples in the settle, and the plan is then for an object that is
            not there); the same bound for the move of the object on its support from the
            settle to the lift (``SimReport.pushed``: a failure then says the closing pushed
            it).
        placement_noise: Standard deviations of the object's starting pose (translation [m],
            rotation [rad]): a real setup never places the object exactly; drawn from
            ``seed``.
        burn_motors: Latch a motor as burned (it stops and holds for good, as the paper's
            motor did) when it is driven while its tension is at the overload limit.
    """

    timestep: float = 0.003
    control_period: float = 0.021
    tendon_stiffness: float = field(default_factory=tendon_stiffness)
    tendon_damping: float = 5.0
    joint_friction: float = 0.03
    lateral_friction: float = 0.005
    impratio: float = 10.0
    solver_iterations: int = 50
    noslip_iterations: int = 10
    noslip_before_lift: bool = True
    table: bool = True
    settle_time: float = 0.3
    hold_time: float = 1.0
    test_time: float = 1.0
    max_displacement: float = 0.02
    max_rotation: float = math.radians(15.0)
    min_lift: float = 0.08
    max_settle_shift: tuple[float, float] = (0.003, math.radians(3.0))
    placement_noise: tuple[float, float] = (0.001, math.radians(1.0))
    burn_motors: bool = True

    def __post_init__(self) -> None:
        self._check(("timestep", "control_period", "tendon_stiffness", "impratio",
                     "max_displacement", "max_rotation"), strict=True)
        self._check(("tendon_damping", "joint_friction", "lateral_friction", "settle_time",
                     "hold_time", "min_lift"), strict=False)
        if self.test_time < 1.0:
            raise InvalidInput(
                f"SimSettings.test_time must be >= 1 s (DexGraspNet's test), got {self.test_time}"
            )
        if self.control_period < self.timestep:
            raise InvalidInput("SimSettings.control_period must be >= timestep")
        if self.solver_iterations < 1:
            raise InvalidInput("SimSettings.solver_iterations must be >= 1")
        if len(self.max_settle_shift) != 2 or not min(self.max_settle_shift) > 0.0:
            raise InvalidInput("SimSettings.max_settle_shift is (translation [m], rotation "
                               "[rad]) with both > 0")
        if len(self.placement_noise) != 2 or min(self.placement_noise) < 0.0:
            raise InvalidInput("SimSettings.placement_noise is (translation [m], rotation [rad])"
                               " with both >= 0")

    def _check(self, names: tuple[str, ...], strict: bool) -> None:
        """Raise InvalidInput unless each field is finite and > 0 (``strict``) or >= 0."""
        for name in names:
            value = getattr(self, name)
            if not (math.isfinite(value) and (value > 0.0 if strict else value >= 0.0)):
                bound = ">" if strict else ">="
                raise InvalidInput(
                    f"SimSettings.{name} must be finite and {bound} 0, got {value!r}")

    @property
    def steps_per_control(self) -> int:
        """Physics steps per control period."""
        return max(1, round(self.control_period / self.timestep))
