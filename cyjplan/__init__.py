"""cyjplan: grasp and motion planning for the CYJ Hand-0, a 21-DOF tendon-driven hand.

``import cyjplan`` needs only the core dependencies; MuJoCo rendering and validation, serial
hardware and Ray live in their own modules and are imported when used.
"""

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
    RenderError,
    ScheduleFormatError,
    UnknownName,
    Unreachable,
    UnsafeSchedule,
)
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
from .motion.grasp_motion import plan_grasp_motion, plan_motion
from .motion.phase import Phase, PhaseLabel
from .motion.plan import Plan
from .motion.trajectory import Trajectory
from .schedule import Schedule, Violation, compile_schedule, validate_schedule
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
