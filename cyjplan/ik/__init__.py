"""Differential inverse kinematics for the hand, shaped like pink.

Build a :class:`Configuration`, define tasks (:class:`FrameTask`, :class:`PostureTask`,
:class:`ContactTask`, :class:`DampingTask`) and limits (:class:`ConfigurationLimit`,
:class:`VelocityLimit`, :class:`CollisionLimit`), then :func:`solve_ik` returns a joint
velocity. :func:`finger_ik` is the paper's closed-form finger IK (Eq. 6-8).
"""

from .configuration import Configuration
from .finger_ik import finger_ik, fingertip_position
from .limits import CollisionLimit, ConfigurationLimit, Limit, VelocityLimit
from .solve_ik import DEFAULT_SOLVER, build_ik, default_limits, solve_ik
from .tasks import ContactTask, DampingTask, FrameTask, PostureTask, Task
from .terms import Bounds, Constraint, Objective, Residual

__all__ = [
    "DEFAULT_SOLVER",
    "Bounds",
    "CollisionLimit",
    "Configuration",
    "ConfigurationLimit",
    "Constraint",
    "ContactTask",
    "DampingTask",
    "FrameTask",
    "Limit",
    "Objective",
    "PostureTask",
    "Residual",
    "Task",
    "VelocityLimit",
    "build_ik",
    "default_limits",
    "finger_ik",
    "fingertip_position",
    "solve_ik",
]
