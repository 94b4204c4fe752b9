"""Tendons: routing (Eq. 9-10), the 32-channel map and springs, sites in the hand, statics.

The channel records come from :func:`cyjplan.tendons.channels.channels`; that function
is not re-exported here, where its name would hide the :mod:`~cyjplan.tendons.channels`
module. Lengths in [m], angles in [rad], tensions in [N], torques in [N.m].
"""

from .actuation import Actuation, ChannelActuation, TendonTable
from .actuation_spec import ActuationSpec, PinSpec, default_actuation_spec, load_actuation_spec
from .allocation import (
    DEFAULT_SOLVER,
    TORQUE_TOLERANCE,
    Allocation,
    available_solvers,
    build_allocation_problem,
    build_relaxed_problem,
    solve_allocation,
)
from .capacity import POWER_GRASP, HandCapacity, distal_normal, fingertip_capacity, hand_capacity
from .channels import (
    JOINT_NAMES,
    JOINT_RANGES,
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
    tendon_breaking_tension,
    tendon_lengths,
    tendon_stiffness,
)
from .equilibrium import Equilibrium
from .model import CrossingPlane, TendonModel, TendonPath, crossing_plane
from .routing import JointRouting, segment_lengths
from .statics import HandStatics, allocate_tensions, spring_torque, tension_bounds

__all__ = [
    "Actuation",
    "ActuationSpec",
    "ChannelActuation",
    "Equilibrium",
    "PinSpec",
    "TendonTable",
    "default_actuation_spec",
    "load_actuation_spec",
    "segment_lengths",
    "DEFAULT_SOLVER",
    "JOINT_NAMES",
    "POWER_GRASP",
    "JOINT_RANGES",
    "TORQUE_TOLERANCE",
    "Allocation",
    "Channel",
    "CrossingPlane",
    "HandCapacity",
    "HandStatics",
    "JointRouting",
    "Spring",
    "TendonModel",
    "TendonPath",
    "allocate_tensions",
    "available_solvers",
    "build_allocation_problem",
    "build_relaxed_problem",
    "channel",
    "channel_names",
    "crossing_plane",
    "distal_normal",
    "fingertip_capacity",
    "hand_capacity",
    "joint_angle_array",
    "moment_arms_full",
    "solve_allocation",
    "spring_lengths",
    "spring_moment_arms",
    "spring_tensions",
    "spring_torque",
    "spring_torques",
    "springs",
    "tendon_breaking_tension",
    "tendon_lengths",
    "tendon_stiffness",
    "tension_bounds",
]
