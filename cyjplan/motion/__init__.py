"""Motion: the grasp motion (open -> pre-shape -> approach -> close -> squeeze -> lift)."""

from .grasp_motion import MotionSamples, plan_motion

__all__ = ["MotionSamples", "plan_motion"]
