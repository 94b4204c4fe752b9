"""Kinematic tasks: each an error to drive to zero, weighted into the IK objective."""

from .contact_task import ContactTask
from .damping_task import DampingTask
from .frame_task import FrameTask
from .posture_task import PostureTask
from .task import Task

__all__ = ["ContactTask", "DampingTask", "FrameTask", "PostureTask", "Task"]
