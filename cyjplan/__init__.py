"""cyjplan: grasp and motion planning for the CYJ Hand-0, a 21-DOF tendon-driven hand.

``import cyjplan`` needs only the core dependencies; MuJoCo rendering and validation, serial
hardware and Ray live in their own modules and are imported when used.
"""

from importlib import import_module
from typing import TYPE_CHECKING, Any

from .exceptions import (
    CyjplanError,
    GraspFailure,
    GraspNotFound,
    Infeasible,
    InvalidInput,
    MeshError,
    MissingExtra,
    ModelError,
    NoSolutionFound,
    OutOfLimits,
    PlanningTimeout,
    RenderError,
    ScheduleFormatError,
    UnknownName,
    Unreachable,
    UnsafeSchedule,
)

if TYPE_CHECKING:
    from .grasp import Grasp, plan_grasp
    from .hand import Hand, load_hand
    from .ik import (
        CollisionLimit,
        Configuration,
        ConfigurationLimit,
        ContactTask,
        DampingTask,
        FrameTask,
        PostureTask,
        VelocityLimit,
        build_ik,
        converge,
        finger_ik,
        solve_ik,
    )
    from .motion.gesture_motion import gesture_trajectory
    from .motion.grasp_motion import plan_motion
    from .motion.phase import Phase, PhaseLabel
    from .motion.plan import Plan
    from .motion.trajectory import Trajectory
    from .schedule import Schedule, Violation, compile_schedule, validate_schedule
    from .sim.grasp_search import plan_grasp_motion
    from .taxonomy import Posture, postures
    from .tendons import (
        Allocation,
        Channel,
        HandCapacity,
        TendonModel,
        allocate_tensions,
        fingertip_capacity,
        hand_capacity,
    )

_LAZY = {
    "Grasp": ".grasp",
    "plan_grasp": ".grasp",
    "plan_grasps": ".grasp",
    "Hand": ".hand",
    "load_hand": ".hand",
    "CollisionLimit": ".ik",
    "Configuration": ".ik",
    "ConfigurationLimit": ".ik",
    "ContactTask": ".ik",
    "DampingTask": ".ik",
    "FrameTask": ".ik",
    "PostureTask": ".ik",
    "VelocityLimit": ".ik",
    "build_ik": ".ik",
    "converge": ".ik",
    "finger_ik": ".ik",
    "solve_ik": ".ik",
    "gesture_trajectory": ".motion.gesture_motion",
    "plan_grasp_motion": ".sim.grasp_search",
    "plan_motion": ".motion.grasp_motion",
    "Phase": ".motion.phase",
    "PhaseLabel": ".motion.phase",
    "Plan": ".motion.plan",
    "Trajectory": ".motion.trajectory",
    "Schedule": ".schedule",
    "Violation": ".schedule",
    "compile_schedule": ".schedule",
    "validate_schedule": ".schedule",
    "Posture": ".taxonomy",
    "postures": ".taxonomy",
    "Allocation": ".tendons",
    "Channel": ".tendons",
    "HandCapacity": ".tendons",
    "TendonModel": ".tendons",
    "allocate_tensions": ".tendons",
    "fingertip_capacity": ".tendons",
    "hand_capacity": ".tendons",
}
"""Public name -> the module that defines it, imported on first use (``import cyjplan`` stays
light: the command line's ``--help`` does not pay for Pinocchio, trimesh or the QP solvers)."""


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'cyjplan' has no attribute {name!r}")
    value = getattr(import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__version__ = "0.1.0"

__all__ = [
    "CyjplanError",
    "Hand",
    "InvalidInput",
    "MeshError",
    "MissingExtra",
    "ModelError",
    "NoSolutionFound",
    "RenderError",
    "UnknownName",
    "Unreachable",
    "load_hand",
    "OutOfLimits",
    "PlanningTimeout",
    "CollisionLimit",
    "Configuration",
    "ConfigurationLimit",
    "ContactTask",
    "DampingTask",
    "FrameTask",
    "PostureTask",
    "VelocityLimit",
    "build_ik",
    "converge",
    "finger_ik",
    "solve_ik",
    "Infeasible",
    "Allocation",
    "Channel",
    "HandCapacity",
    "TendonModel",
    "allocate_tensions",
    "fingertip_capacity",
    "hand_capacity",
    "Grasp",
    "GraspFailure",
    "GraspNotFound",
    "Posture",
    "plan_grasp",
    "postures",
    "Schedule",
    "ScheduleFormatError",
    "Trajectory",
    "Phase",
    "PhaseLabel",
    "Plan",
    "plan_grasp_motion",
    "plan_motion",
    "UnsafeSchedule",
    "Violation",
    "compile_schedule",
    "gesture_trajectory",
    "validate_schedule",
]
