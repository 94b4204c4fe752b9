"""``Trajectory``: the name the motion's :class:`~cyjplan.motion.plan.Plan` also goes by.

There is one trajectory type; this module keeps the spelling ``cyjplan.motion.trajectory
.Trajectory`` (and ``cyjplan.Trajectory``) working.
"""

from .phase import PhaseSpan
from .plan import JOINT_SPEED, Plan

Trajectory = Plan
"""The same class as :class:`~cyjplan.motion.plan.Plan`."""

__all__ = ["JOINT_SPEED", "PhaseSpan", "Trajectory"]
