"""Differential inverse kinematics for the hand, shaped like pink.

Build a :class:`Configuration`, define tasks (:class:`FrameTask`, :class:`PostureTask`,
:class:`ContactTask`, :class:`DampingTask`) and limits (:class:`ConfigurationLimit`,
:class:`VelocityLimit`, :class:`CollisionLimit`), then :func:`solve_ik` returns a joint
velocity; :func:`converge` iterates it until the hand settles. :func:`finger_ik` is the
paper's closed-form finger IK (Eq. 6-8).
"""

from .configuration import Configuration
from .converge import Convergence, Stop, converge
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
    "Convergence",
    "DampingTask",
    "FrameTask",
    "Limit",
    "Objective",
    "PostureTask",
    "Residual",
    "Stop",
    "Task",
    "VelocityLimit",
    "build_ik",
    "converge",
    "default_limits",
    "finger_ik",
    "fingertip_position",
    "solve_ik",
]
