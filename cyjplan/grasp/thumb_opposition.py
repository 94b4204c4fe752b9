"""How hard the synthesis pulls the thumb across the object from the fingers, and why.

A precision grasp holds by squeezing: the thumb must push through the object's centre
against the fingers' resultant. The synthesis has two kinds of rows for it
(:mod:`cyjplan.grasp.opposition`): the thumb pad's normal against the fingers' mean
(:func:`~cyjplan.grasp.opposition.opposition_rows`, weighed like the pads' own alignment) and
the thumb pad's position across from the fingers' centroid
(:func:`~cyjplan.grasp.opposition.across_rows`, errors in metres).

The normal rows alone cannot bring the thumb round. This hand's thumb pad faces the palm
(+z) wherever it crosses the hand's midline: on a 40 mm ball under four fingers spread by
their SMA-held ab/ad joints, the distal pads reach an opposition error of about 0.34 only
with the ball in the palm's centre and the thumb's proximal phalanx 25 mm inside it (a
kinematic optimisation of the pads alone); with no link deeper than 0.5 mm none of 6 local
optimisations found a configuration at all. The synthesis then turns the thumb to the end of
its travel (CMC abducted and rotated fully, MCP straight) beside the middle finger, the ball
sitting in a cage of fingertips that all push towards the palm; nothing pushes it away, and
it slips in MuJoCo once it has moved on its stand.

The across rows move the object instead: pulled with :data:`ACROSS_WEIGHT`, the ball goes
out to where the thumb meets it from the wrist's side and the middle or ring finger from the
other (opposition 0.83-0.94, 0.20-0.37 kg held), or down between the flexed thumb and the
fingers (1.26-1.27); at 0.1 its starts ended with the thumb beside the fingers (1.46-1.52).
The index and little pads then stay 15-17 mm off the ball: their SMA-held spread is wider
than a 40 mm ball the thumb opposes.
"""

from __future__ import annotations

from ..taxonomy import Posture

ACROSS_WEIGHT = 1.0
"""Weight of the across rows in the plain variant of a thumb opposing three fingers or more
(errors in [m], :func:`across_weight`).

Measured on the 40 mm ball's precision sphere, 16 starts, all with the across rows: at 1.0,
MuJoCo held 3 of the 5 verified grasps checked (thumb opposition error 0.83, 1.26, 1.27) and
dropped the two with the thumb beside the fingers (1.46, 1.52); the third variant keeps 0.1
(at 1.0 there the CD's precision disk found no grasp with closure)."""


def across_weight(posture: Posture) -> float:
    """The across rows' weight in the plain precision variant of ``posture`` (errors in [m]).

    :data:`ACROSS_WEIGHT` for a precision grasp of the opposed thumb and three fingers or
    more, whose spread fingers surround a small object; 0.0 otherwise, as before: a lateral
    pinch, a two-digit pinch (its antipodal rows put the pads on one line; at 1.0 the 15 mm
    marble's and the pen's pinches lost their index contact) and a thumb with two fingers
    (at 1.0 the real lemon's tripod went to a start whose lemon MuJoCo pushed 2 mm on the
    table and let slip along -x; the 1324aa1 start held).
    """
    opposing = posture.kind == "precision" and posture.thumb == "opposed"
    return ACROSS_WEIGHT if opposing and len(posture.digits) >= 4 else 0.0
