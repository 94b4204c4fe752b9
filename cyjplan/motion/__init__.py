"""Motion: trajectories, the grasp motion and gesture motions.

:class:`Trajectory` (timed configurations, wrist poses, phase labels), :func:`plan_motion`
(open -> pre-shape -> approach -> close -> squeeze -> lift) and :func:`gesture_trajectory`
(open hand -> gesture -> hold).
"""

from .gesture_motion import gesture_trajectory
from .grasp_motion import MotionSamples, plan_grasp_motion, plan_motion
from .trajectory import PhaseSpan, Trajectory

__all__ = [
    "MotionSamples",
    "PhaseSpan",
    "Trajectory",
    "gesture_trajectory",
    "plan_grasp_motion",
    "plan_motion",
]
