"""Limits: hard constraints of the IK QP (joint ranges, joint speeds, collisions)."""

from .collision_limit import CollisionLimit, as_coal_shape, as_placement
from .configuration_limit import ConfigurationLimit
from .limit import Limit
from .velocity_limit import VelocityLimit

__all__ = [
    "CollisionLimit",
    "ConfigurationLimit",
    "Limit",
    "VelocityLimit",
    "as_coal_shape",
    "as_placement",
]
