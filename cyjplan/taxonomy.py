"""Grasp posture templates: Schlesinger's 6 and Cutkosky's 16 grasps.

A :class:`Posture` says which digits close and which of their pads should touch the object,
whether the thumb opposes the fingers or lies adducted beside them, power or precision, the
pre-shape the hand opens to before approaching, how the object sits relative to the palm
(the approach family), the digits' closing order, and the catalog object the posture is shown
on. Names follow the paper (Schlesinger) and Cutkosky's numbering (Cutkosky 1989, Fig. 22a).

No two templates are the same grasp under two names: the wraps open wider and abduct the
thumb further the larger the diameter (large, medium, small; Schlesinger's cylindrical grasp
opens wider than the medium wrap), the adducted-thumb wrap and the
light tool differ in the fingers' pre-curl, the power sphere and the power disk spread the
fingers wider than Schlesinger's spherical grasp, Cutkosky's thumb-index and thumb-2-finger
pinches fold the fingers that do not take part, the tripod spreads index and middle apart, the
precision disk spreads the fingers wider than the precision sphere, and the side pinch of a
flat card flexes the index less than the lateral pinch of a key.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

import numpy as np

from .exceptions import UnknownName
from .model.spec import FINGERS

Kind = Literal["power", "precision", "non-prehensile"]
Thumb = Literal["opposed", "adducted", "none"]
Approach = Literal["wrap", "tips", "lateral", "hook", "platform"]



@dataclass(frozen=True)
class Posture:
    """One grasp template.

    Attributes:
        id: ``"family/name"``, e.g. ``"schlesinger/cylindrical"``.
        title: Human-readable name.
        kind: ``"power"``, ``"precision"`` or ``"non-prehensile"`` (hook, platform).
        thumb: ``"opposed"``, ``"adducted"`` or ``"none"``.
        digits: The digits that close on the object.
        contacts: Names of the hand sites (pads) that should touch the object.
        palm_contact: Whether the palm touches the object.
        preshape: Joint angles of the open pre-shape [rad]; joints not named are 0.
        approach: How the object is placed relative to the palm (see :mod:`cyjplan.grasp`).
        close_order: Digit order when closing (the thumb first or last as the grasp needs).
        object: The canonical catalog object of this posture.
        lift: The direction, in the palm frame, in which the grasp must hold the object's
            weight for non-prehensile postures (unit vector), or None.
    """

    id: str
    title: str
    kind: Kind
    thumb: Thumb
    digits: tuple[str, ...]
    contacts: tuple[str, ...]
    palm_contact: bool
    preshape: Mapping[str, float]
    approach: Approach
    close_order: tuple[str, ...]
    object: str
    lift: tuple[float, float, float] | None = None
    notes: str = field(default="", compare=False)

    def __hash__(self) -> int:
        # equal postures (every field but the notes) hash alike; the pre-shape is a mapping
        return hash((self.id, tuple(sorted(self.preshape.items()))))

    @property
    def family(self) -> str:
        """``"schlesinger"`` or ``"cutkosky"``."""
        return self.id.split("/")[0]

    @property
    def prehensile(self) -> bool:
        """Whether the grasp must reach force closure (hook and platform need not)."""
        return self.kind != "non-prehensile"


def untouched(posture: Posture, links: Iterable[str]) -> str:
    """The posture's closing digits (and palm) that no contact is on, in words ("" if none).

    ``links``: the links that touch the object (``Contact.link``: ``"index_distal"``,
    ``"palm"``, ...). A grasp without closure often lacks one of them.
    """
    touching = {link.split("_")[0] for link in links}
    missing = [d for d in posture.digits if d not in touching]
    if posture.palm_contact and "palm" not in touching:
        missing.append("palm")
    return f" (nothing touches on the {', '.join(missing)})" if missing else ""


def _deg(**angles: float) -> Mapping[str, float]:
    return MappingProxyType({name: float(np.radians(v)) for name, v in angles.items()})


def _pads(digits, phalanges=("distal",)) -> tuple[str, ...]:
    out = []
    for digit in digits:
        for phalanx in phalanges:
            if digit == "thumb" and phalanx == "middle":
                continue
            if digit == "thumb" and phalanx == "tip":
                phalanx = "distal"  # the thumb's pulp
            out.append(f"{digit}_{phalanx}_pad")
    return tuple(out)


_WRAP = _pads(FINGERS, ("proximal", "middle", "distal"))
_OPPOSED_THUMB = dict(thumb_cmc_abd=45.0, thumb_cmc_flex=20.0, thumb_cmc_rot=20.0)
_ADDUCTED_THUMB = dict(thumb_cmc_abd=10.0, thumb_cmc_flex=5.0)
_SPREAD = dict(index_mcp_abd=8.0, ring_mcp_abd=-6.0, little_mcp_abd=-15.0)
_WIDE_SPREAD = dict(index_mcp_abd=15.0, ring_mcp_abd=-13.0, little_mcp_abd=-15.0)
_FINGERS_FIRST = ("index", "middle", "ring", "little", "thumb")
_THUMB_FIRST = ("thumb", "index", "middle", "ring", "little")


def _fingers(mcp: float, pip: float, digits=FINGERS) -> dict[str, float]:
    """The fingers' flexion [deg] in a pre-shape."""
    return {f"{f}_{j}": v for f in digits for j, v in (("mcp", mcp), ("pip", pip))}


_OPEN_FINGERS = _fingers(10.0, 10.0)


def _wrap(id, title, obj, thumb: Mapping[str, float] = _OPPOSED_THUMB, aperture=(10.0, 10.0),
          spread: Mapping[str, float] | None = None, notes=""):
    """A wrap: every finger's three pads and the thumb's two round the object, the palm on it.

    ``thumb``: the thumb's CMC pre-shape [deg] (its abduction says opposed or adducted);
    ``aperture``: the fingers' MCP and PIP flexion [deg] (closed further for a thinner
    object); ``spread``: the fingers' ab/adduction [deg] (none: side by side).
    """
    thumb_pads = ("thumb_distal_pad", "thumb_proximal_pad")
    kind: Thumb = "opposed" if thumb["thumb_cmc_abd"] > 25.0 else "adducted"
    preshape = {**_fingers(*aperture), **thumb, **(spread or {})}
    return Posture(
        id, title, "power", kind, ("thumb", *FINGERS), _WRAP + thumb_pads, True,
        _deg(**preshape), "wrap", _FINGERS_FIRST, obj, notes=notes,
    )


def _precision(id, title, digits, obj, approach: Approach = "tips", spread=None,
               flexion=(25.0, 20.0), curled=False, notes=""):
    """Pads of the digits' tips on the object, the thumb opposed, the palm clear of it.

    ``flexion``: the closing fingers' MCP and PIP pre-shape [deg]; ``spread``: their
    ab/adduction [deg]; ``curled``: the other fingers fold into the palm, out of the way.
    """
    preshape = {**_OPEN_FINGERS, **_OPPOSED_THUMB, **(spread or {})}
    for finger in FINGERS:
        if finger in digits:
            preshape.update(_fingers(flexion[0], flexion[1], (finger,)))
        elif curled:
            preshape.update(_fingers(70.0, 80.0, (finger,)))
    return Posture(
        id, title, "precision", "opposed", digits, _pads(digits, ("tip",)), False,
        _deg(**preshape), approach, _THUMB_FIRST, obj, notes=notes,
    )


def _power_round(id, title, obj, spread: Mapping[str, float] = _SPREAD,
                 thumb: Mapping[str, float] = _OPPOSED_THUMB, aperture=(10.0, 10.0)):
    """A power grasp of a round object: every digit's middle and distal pads, spread fingers."""
    return Posture(
        id, title, "power", "opposed", ("thumb", *FINGERS),
        _pads(("thumb", *FINGERS), ("middle", "distal")), True,
        _deg(**_fingers(*aperture), **thumb, **spread), "wrap", _FINGERS_FIRST, obj,
    )


def _lateral(id, title, obj, index=(45.0, 60.0)):
    """The thumb's pad pressed on the index's radial side, the other fingers curled.

    ``index``: the index's MCP and PIP pre-shape [deg] (the flatter the object, the less
    it flexes).
    """
    return Posture(
        id, title, "precision", "adducted", ("thumb", "index"),
        ("thumb_distal_pad", "index_middle_radial"), False,
        _deg(index_mcp=index[0], index_pip=index[1], middle_mcp=60, middle_pip=80, ring_mcp=70,
             ring_pip=90, little_mcp=75, little_pip=95, thumb_cmc_abd=5.0),
        "lateral", _FINGERS_FIRST, obj,
    )


_POSTURES = (
    _wrap("schlesinger/cylindrical", "Cylindrical", "bottle_550ml"),
    _power_round("schlesinger/spherical", "Spherical", "tennis_ball"),
    _precision(
        "schlesinger/three-finger-pinch", "Three-finger pinch", ("thumb", "index", "middle"),
        "sphere_40mm",
    ),
    _lateral("schlesinger/side-pinch", "Side pinch", "credit_card", index=(40.0, 50.0)),
    _precision(
        "schlesinger/two-finger-pinch", "Two-finger pinch", ("thumb", "index"), "pen",
    ),
    Posture(
        "schlesinger/hook", "Hook", "non-prehensile", "none", ("index", "middle"),
        _pads(("index", "middle"), ("middle", "distal")), False,
        _deg(index_pip=85.0, middle_pip=85.0, ring_mcp=80.0, ring_pip=95.0, little_mcp=80.0,
             little_pip=95.0),
        "hook", ("index", "middle"), "mug", lift=(-1.0, 0.0, 0.0),
        notes="two fingers through the handle, ring and little curled; the weight pulls "
        "towards the wrist",
    ),
    _wrap("cutkosky/1-large-diameter", "Large diameter heavy wrap", "cylinder_thick",
          thumb=dict(thumb_cmc_abd=50.0, thumb_cmc_flex=15.0, thumb_cmc_rot=25.0),
          aperture=(5.0, 5.0), spread=dict(index_mcp_abd=4.0, little_mcp_abd=-6.0),
          notes="the hand opened wide, the thumb fully abducted, the fingers a little apart"),
    _wrap("cutkosky/2-small-diameter", "Small diameter heavy wrap", "cylinder_thin",
          thumb=dict(thumb_cmc_abd=35.0, thumb_cmc_flex=30.0, thumb_cmc_rot=15.0),
          aperture=(25.0, 30.0),
          notes="the fingers pre-curled for a thin bar, the thumb wrapping over them"),
    _wrap("cutkosky/3-medium-wrap", "Medium wrap", "cylinder_medium", aperture=(15.0, 15.0),
          notes="between the heavy wraps: the fingers half open, the thumb opposed"),
    _wrap("cutkosky/4-adducted-thumb", "Adducted thumb wrap", "cylinder_medium",
          thumb=_ADDUCTED_THUMB),
    _wrap("cutkosky/5-light-tool", "Light tool", "tool_handle",
          thumb=dict(thumb_cmc_abd=15.0, thumb_cmc_flex=10.0), aperture=(20.0, 20.0),
          notes="a thin handle: the fingers pre-curled, the thumb adducted along it"),
    _precision(
        "cutkosky/6-thumb-4-finger", "Thumb-4 finger", ("thumb", *FINGERS), "small_box",
    ),
    _precision(
        "cutkosky/7-thumb-3-finger", "Thumb-3 finger", ("thumb", "index", "middle", "ring"),
        "cylinder_thin",
    ),
    _precision(
        "cutkosky/8-thumb-2-finger", "Thumb-2 finger", ("thumb", "index", "middle"), "pen",
        curled=True, notes="index and middle side by side on the object, ring and little folded",
    ),
    _precision(
        "cutkosky/9-thumb-index-finger", "Thumb-index finger", ("thumb", "index"),
        "marble_15mm", curled=True,
        notes="the index's tip against the thumb's, the other fingers folded",
    ),
    _power_round("cutkosky/10-power-disk", "Power disk", "jar_lid", spread=_WIDE_SPREAD,
                 aperture=(5.0, 10.0)),
    _power_round("cutkosky/11-power-sphere", "Power sphere", "sphere_65mm",
                 spread=_WIDE_SPREAD,
                 thumb=dict(thumb_cmc_abd=50.0, thumb_cmc_flex=20.0, thumb_cmc_rot=25.0)),
    _precision(
        "cutkosky/12-precision-disk", "Precision disk", ("thumb", *FINGERS), "cd_disk",
        spread=_WIDE_SPREAD,
    ),
    _precision(
        "cutkosky/13-precision-sphere", "Precision sphere", ("thumb", *FINGERS), "sphere_40mm",
        spread=_SPREAD,
    ),
    _precision("cutkosky/14-tripod", "Tripod", ("thumb", "index", "middle"), "tennis_ball",
               spread=dict(index_mcp_abd=8.0, middle_mcp_abd=-4.0),
               notes="index and middle apart round the object, the thumb between them"),
    Posture(
        "cutkosky/15-hook-platform", "Hook, platform, push", "non-prehensile", "none", FINGERS,
        (*_pads(FINGERS, ("proximal", "middle")), "palm_center"), True,
        _deg(), "platform", _FINGERS_FIRST, "small_box", lift=(0.0, 0.0, -1.0),
        notes="the object rests on the open palm facing up; the weight pushes into the palm",
    ),
    _lateral("cutkosky/16-lateral-pinch", "Lateral pinch", "key"),
)

_BY_ID = {p.id: p for p in _POSTURES}


def postures(family: str | None = None) -> tuple[Posture, ...]:
    """All 22 posture templates, or those of one family (``"schlesinger"``/``"cutkosky"``)."""
    if family is None:
        return _POSTURES
    if family not in ("schlesinger", "cutkosky"):
        raise UnknownName("posture family", family, ("schlesinger", "cutkosky"))
    return tuple(p for p in _POSTURES if p.family == family)


def posture(id: str | Posture) -> Posture:
    """The template with this id (a :class:`Posture` is returned as is)."""
    if isinstance(id, Posture):
        return id
    try:
        return _BY_ID[id]
    except KeyError:
        raise UnknownName("posture", id, _BY_ID) from None
