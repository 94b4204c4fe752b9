"""Grasps: synthesis (:func:`plan_grasp`, :func:`plan_grasps`), quality, holding with tendons.

Each concept is one module; this package re-exports their public names.
"""

from .contact_model import DEFAULT_EDGES, PAD_PATCH_RADIUS, contact_wrenches, default_torsion
from .grasp import Contact, Grasp, GraspRecord, read_grasp
from .grasp_format import GraspFormatError, ObjectReference
from .grasp_set import GraspEntry, GraspSet
from .holding import HoldingAllocation, holding_allocation, max_object_mass
from .placement import HANDLES, Handle
from .planner import plan_grasp, plan_grasps, problems
from .quality import (
    Epsilon,
    GraspQuality,
    WrenchResistance,
    ferrari_canny,
    force_closure,
    grasp_quality,
    gravity_wrench,
    resists_wrench,
    wrench_resistance,
)
from .synthesis_settings import SynthesisSettings
from .wrench_space import (
    CLOSURE_TOLERANCE,
    hull_epsilon,
    linf_epsilon,
    minkowski_epsilon,
    positive_span_margin,
)

__all__ = [
    # synthesis
    "HANDLES",
    "Contact",
    "Grasp",
    "Handle",
    # grasps as data
    "GraspEntry",
    "GraspFormatError",
    "GraspRecord",
    "GraspSet",
    "ObjectReference",
    "read_grasp",
    "HoldingAllocation",
    "SynthesisSettings",
    "holding_allocation",
    "max_object_mass",
    "plan_grasp",
    "plan_grasps",
    "problems",
    # quality
    "CLOSURE_TOLERANCE",
    "DEFAULT_EDGES",
    "PAD_PATCH_RADIUS",
    "Epsilon",
    "GraspQuality",
    "WrenchResistance",
    "contact_wrenches",
    "default_torsion",
    "ferrari_canny",
    "force_closure",
    "grasp_quality",
    "gravity_wrench",
    "hull_epsilon",
    "linf_epsilon",
    "minkowski_epsilon",
    "positive_span_margin",
    "resists_wrench",
    "wrench_resistance",
]
