"""Physical constants and the unit factors of the input files: one place for each.

Everything inside cyjplan is SI ([m], [rad], [s], [kg], [N]). The data files (``hand.toml``,
``actuation.toml``) and printed tables use millimetres, degrees, grams and kilogram-force;
multiply by these factors to convert once, at the edge.
"""

from __future__ import annotations

import math

STANDARD_GRAVITY = 9.80665
"""Standard gravity, in [m/s^2] (also 1 kgf in [N])."""

MM = 1e-3
"""One millimetre, in [m]."""

DEG = math.pi / 180.0
"""One degree, in [rad]."""

GRAM = 1e-3
"""One gram, in [kg]."""

KGF = STANDARD_GRAVITY
"""One kilogram-force, in [N]."""

MS = 1e-3
"""One millisecond, in [s]."""
