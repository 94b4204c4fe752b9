"""Numbers of the grasp synthesis loop, and the ones each posture's seeds take in turn.

Weights are unitless where their rows' errors are (alignments), per metre where the errors
are distances [m]; distances are in metres and angles in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..taxonomy import Posture
from .lateral import LATERAL_WEIGHT
from .opposition import ANTIPODAL_WEIGHT
from .thumb_opposition import across_weight

AXIAL_WEIGHT = 0.3
"""Weight of a wrap's axial row (:attr:`SynthesisSettings.axial_weight`)."""

@dataclass(frozen=True)
class SynthesisSettings:
    """Numbers of the synthesis loop.

    Attributes:
        iterations: Maximum QP iterations per seed.
        contact_gain: Fraction of a pad's distance closed per iteration.
        target_distance: Pad-object distance aimed at [m] (slightly negative: a firm touch).
        penetration_slack: Deepest hand-object overlap the constraints allow [m].
        self_margin: Smallest distance between two hand links [m].
        palm_clearance: Palm-object clearance kept in precision grasps [m].
        influence: Distance under which a pair is constrained [m].
        max_joint_step: Bound on each joint's step [rad].
        max_object_step: Bound on the object's translation step [m] and rotation step [rad].
        alignment_weight: Weight of the pad-normal alignment rows (unitless errors; a 1 rad
            misalignment weighs as much as ``sqrt(weight)`` [m] of distance).
        lateral_hold: Weight pulling the ab/ad joints a pre-shape spreads towards it.
        across_weight: Weight of the rows placing the thumb pad across from the other pads
            (precision grasps; errors in [m]).
        antipodal_weight: Weight of the rows turning the object's normals under a two-pad
            pinch (thumb opposed) onto the line between the pads (unitless errors,
            :mod:`cyjplan.grasp.opposition`).
        axial_weight: Weight of the row bringing an elongated object's centre, along its
            axis, midway between the outermost pads (errors in [m]): the hand then closes
            round its middle, not with the thumb on an end face.
        lateral_weight: Weight of the rows sliding a wrap's pads and digit links, along an
            elongated object's axis, off a rim or an end face onto its side (errors in [m],
            :mod:`cyjplan.grasp.lateral`).
        damping_joint: Weight of the joint-step damping.
        damping_object: Weight of the object-step damping.
        tolerance: Converged when every pad is within this of the object [m].
        patience: Stop when the largest pad distance (plus 2 mm per unit of misalignment) has
            not improved by 0.05 mm for this many iterations.
        alignment_tolerance: ... and every pad normal within this of its target (unitless,
            ``|n_pad + n_object|``; 0.35 is about 20 deg).
        solver: QP solver name (qpsolvers).
    """

    iterations: int = 120
    contact_gain: float = 0.6
    target_distance: float = -1e-4
    penetration_slack: float = 3e-4
    self_margin: float = 5e-4
    palm_clearance: float = 3e-3
    influence: float = 0.03
    max_joint_step: float = 0.12
    max_object_step: tuple[float, float] = (0.006, 0.12)
    alignment_weight: float = 2e-5
    lateral_hold: float = 2e-4
    across_weight: float = 0.0
    antipodal_weight: float = ANTIPODAL_WEIGHT
    axial_weight: float = 0.0
    lateral_weight: float = 0.0
    damping_joint: float = 1e-4
    damping_object: float = 1e-3
    tolerance: float = 7e-4
    patience: int = 20
    alignment_tolerance: float = 0.35
    solver: str = "daqp"


def default_settings(posture: Posture) -> tuple[SynthesisSettings, ...]:
    """Settings the seeds take in turn.

    Precision grasps alternate a harder pad alignment, the thumb pulled across the object
    (:func:`~cyjplan.grasp.thumb_opposition.across_weight`) and the plain one, all with a
    slower convergence; wraps hold an elongated object's centre along its axis; other power grasps
    use the defaults.
    """
    if posture.kind == "precision":
        return (
            SynthesisSettings(iterations=200, patience=60, alignment_weight=1e-4),
            SynthesisSettings(iterations=200, patience=60, across_weight=across_weight(posture)),
            SynthesisSettings(iterations=200, patience=60, across_weight=0.1),
        )
    if posture.approach == "wrap":
        return (SynthesisSettings(axial_weight=AXIAL_WEIGHT, lateral_weight=LATERAL_WEIGHT),)
    return (SynthesisSettings(),)
