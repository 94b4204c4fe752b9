"""Grasps: contact quality (force closure, Ferrari-Canny epsilon, wrench resistance).

Each concept is one module; this package re-exports their public names.
"""

from .quality import (
    CLOSURE_TOLERANCE,
    DEFAULT_EDGES,
    PAD_PATCH_RADIUS,
    Epsilon,
    GraspQuality,
    WrenchResistance,
    contact_wrenches,
    default_torsion,
    ferrari_canny,
    force_closure,
    grasp_quality,
    gravity_wrench,
    hull_epsilon,
    linf_epsilon,
    minkowski_epsilon,
    positive_span_margin,
    resists_wrench,
    wrench_resistance,
)

__all__ = [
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
