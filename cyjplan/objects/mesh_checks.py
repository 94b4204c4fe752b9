"""Unit and density checks of an object's mesh: a unit slip shows as an absurd size or density.

A mesh written in millimetres, centimetres, decimetres or inches and read as metres is 10-1000
times too large, so its volume is 10^3-10^9 times too large and its density (mass over volume)
as many times too small. :func:`check_size` and :func:`check_density` warn
(:class:`~cyjplan.exceptions.MeshWarning`) when a value is merely unusual and refuse
(:class:`~cyjplan.exceptions.MeshError`, :class:`~cyjplan.exceptions.InvalidInput`) when it
is impossible, naming the unit slip that explains it and the ``scale=`` that fixes it.
"""

from __future__ import annotations

import math
import warnings

from ..exceptions import InvalidInput, MeshError, MeshWarning

#: Largest and smallest bounding-box size [m] a graspable object may have.
MAX_SIZE = 0.5
MIN_SIZE = 0.002
#: Densities [kg/m^3] of ordinary solid objects (foam and hollow ware to stone); outside: a warning.
PLAUSIBLE_DENSITY = (50.0, 5000.0)
#: Densities [kg/m^3] outside which a value is impossible (lighter than any foam, denser than
#: osmium): a unit mistake, refused.
DENSITY_LIMITS = (5.0, 25_000.0)
#: Hand-sized objects [m]: a suggested scale must bring the largest extent into this range.
HAND_SIZED = (0.01, 0.3)
#: Factors from a file's unit to [m], for the hints.
UNIT_FACTORS = {"mm": 0.001, "cm": 0.01, "dm": 0.1, "inch": 0.0254}


def suggest_scale(size: float, volume: float,
                  mass: float | None = None) -> tuple[str, float] | None:
    """The unit slip that best explains a size (and density), as ``(explanation, factor)``.

    Args:
        size: Largest bounding-box extent as read [m].
        volume: Enclosed volume as read [m^3].
        mass: Mass [kg], or None to judge by size alone.

    Returns:
        ``("in dm", 0.1)``: multiplying the current scale by ``factor`` makes the object
        hand-sized and, with a mass, of possible density (plausible if any factor gives one;
        the likeliest is the nearest to water's); None if no factor does.
    """
    choices = [(f"in {unit}", factor) for unit, factor in UNIT_FACTORS.items()]
    choices += [(f"scaled by 1/{unit} too many", 1.0 / factor)
                for unit, factor in UNIT_FACTORS.items()]
    best: tuple[float, str, float] | None = None
    for explanation, factor in choices:
        if not HAND_SIZED[0] <= size * factor <= HAND_SIZED[1]:
            continue
        if mass is None or volume <= 0.0:
            badness = abs(math.log(size * factor / 0.08))  # the middle of what a hand holds
        else:
            density = mass / (volume * factor**3)
            if not DENSITY_LIMITS[0] <= density <= DENSITY_LIMITS[1]:
                continue
            badness = abs(math.log(density / 1000.0))  # water, the commonest household density
            if not PLAUSIBLE_DENSITY[0] <= density <= PLAUSIBLE_DENSITY[1]:
                badness += 10.0  # possible, but any plausible reading is likelier
        if best is None or badness < best[0]:
            best = (badness, explanation, factor)
    return None if best is None else (best[1], best[2])


def _hint(size: float, volume: float, mass: float | None, scale: float | None) -> str:
    found = suggest_scale(size, volume, mass)
    if found is None:
        return "check the file's units (mm, cm, m?), the scale and the mass"
    explanation, factor = found
    if scale is None:
        return (f"the mesh looks {explanation}: scale its vertices by {factor:g} (or read it "
                f"with from_mesh(..., scale={factor:g}))")
    return f"the file looks {explanation}: pass scale={scale * factor:g} to from_mesh"


def check_size(source: str, size: float, volume: float, scale: float | None = None,
               mass: float | None = None) -> None:
    """Refuse a mesh too large or too small for a hand (a unit slip).

    Args:
        source: The file or object name, for the message.
        size: Largest bounding-box extent [m].
        volume: Enclosed volume [m^3] (0 if not known yet).
        scale: The scale the file was read with (for the hint), or None for a mesh given
            directly.
        mass: Mass [kg], if known, to pick the likeliest unit.

    Raises:
        MeshError: The size is outside [:data:`MIN_SIZE`, :data:`MAX_SIZE`].
    """
    if size > MAX_SIZE:
        raise MeshError(source, f"is {size:.4g} m across, larger than the {MAX_SIZE} m a hand can"
                        f" hold: {_hint(size, volume, mass, scale)}")
    if size < MIN_SIZE:
        raise MeshError(source, f"is {size * 1e3:.4g} mm across, smaller than {MIN_SIZE * 1e3:.0f}"
                        " mm (a mesh already in metres scaled by 0.001?): "
                        + _hint(size, volume, mass, scale))


def check_density(source: str, mass: float, volume: float, size: float,
                  scale: float | None = None, warn: bool = True) -> None:
    """Warn about an unusual density, refuse an impossible one, naming the likely unit slip.

    Args:
        source: The file or object name, for the message.
        mass: Mass [kg].
        volume: Enclosed volume [m^3].
        size: Largest bounding-box extent [m].
        scale: The scale the file was read with (for the hint), or None.
        warn: Warn about an unusual density (False: only refuse an impossible one).

    Raises:
        InvalidInput: The density is outside :data:`DENSITY_LIMITS` (grams given as kg, or a
            mesh in the wrong unit).

    Warns:
        MeshWarning: The density is outside :data:`PLAUSIBLE_DENSITY` but possible.
    """
    density = mass / volume
    said = (f"{source}: {mass:g} kg in {volume * 1e6:.4g} cm^3 ({size * 1e3:.4g} mm across) is"
            f" {density:.4g} kg/m^3")
    if density > DENSITY_LIMITS[1]:
        raise InvalidInput(f"{said}, denser than any solid: did you give grams instead of kg, or"
                           f" is the mesh too small? {_hint(size, volume, mass, scale)}")
    if density < DENSITY_LIMITS[0]:
        raise InvalidInput(f"{said}, lighter than any solid foam: did you give kg where grams were"
                           " meant, or is the mesh too large (mm or dm read as m)? "
                           + _hint(size, volume, mass, scale))
    if warn and not PLAUSIBLE_DENSITY[0] <= density <= PLAUSIBLE_DENSITY[1]:
        low = density < PLAUSIBLE_DENSITY[0]
        warnings.warn(
            f"{said}, {'lighter' if low else 'denser'} than ordinary objects "
            f"({PLAUSIBLE_DENSITY[0]:g}-{PLAUSIBLE_DENSITY[1]:g} kg/m^3); if that is not meant: "
            f"{_hint(size, volume, mass, scale)}",
            MeshWarning,
            stacklevel=3,
        )
