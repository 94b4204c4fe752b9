"""Motion: plans (timed trajectories), the grasp motion and gesture motions.

:class:`Plan` (alias :class:`Trajectory`: timed configurations, wrist poses, a
:class:`PhaseLabel` per sample), :func:`plan_motion` (open -> pre-shape -> approach -> close
-> squeeze -> lift) and :func:`gesture_trajectory` (open hand -> gesture -> hold);
:func:`interpolate`, the piecewise-linear interpolation every timed path uses.
"""

from .gesture_motion import gesture_trajectory
from .grasp_motion import MotionSamples, plan_grasp_motion, plan_motion
from .interpolation import interpolate
from .phase import Phase, PhaseLabel, PhaseSpan
from .plan import Plan
from .trajectory import Trajectory

__all__ = [
    "MotionSamples",
    "Phase",
    "PhaseLabel",
    "PhaseSpan",
    "Plan",
    "Trajectory",
    "gesture_trajectory",
    "interpolate",
    "plan_grasp_motion",
    "plan_motion",
]
