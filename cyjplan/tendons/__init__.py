"""Tendons: routing geometry (Eq. 9-10), the 32-channel map with its springs, allocation.

The channel records come from :func:`cyjplan.tendons.channels.channels`; that function
is not re-exported here, where its name would hide the :mod:`~cyjplan.tendons.channels`
module. Lengths in [m], angles in [rad], tensions in [N], torques in [N.m].
"""

from .allocation import (
    DEFAULT_SOLVER,
    TORQUE_TOLERANCE,
    Allocation,
    available_solvers,
    build_allocation_problem,
    build_relaxed_problem,
    solve_allocation,
)
from .channels import (
    JOINT_NAMES,
    JOINT_RANGES,
    TENDON_BREAKING_TENSION,
    Channel,
    Spring,
    channel,
    channel_names,
    joint_angle_array,
    moment_arms_full,
    spring_lengths,
    spring_moment_arms,
    spring_tensions,
    spring_torques,
    springs,
    tendon_lengths,
)
from .routing import JointRouting

__all__ = [
    "DEFAULT_SOLVER",
    "JOINT_NAMES",
    "JOINT_RANGES",
    "TENDON_BREAKING_TENSION",
    "TORQUE_TOLERANCE",
    "Allocation",
    "Channel",
    "JointRouting",
    "Spring",
    "available_solvers",
    "build_allocation_problem",
    "build_relaxed_problem",
    "channel",
    "channel_names",
    "joint_angle_array",
    "moment_arms_full",
    "solve_allocation",
    "spring_lengths",
    "spring_moment_arms",
    "spring_tensions",
    "spring_torques",
    "springs",
    "tendon_lengths",
]
