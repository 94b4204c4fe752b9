"""cyjplan: grasp and motion planning for the CYJ Hand-0, a 21-DOF tendon-driven hand.

``import cyjplan`` needs only the core dependencies; MuJoCo rendering and validation, serial
hardware and Ray live in their own modules and are imported when used.
"""

from .exceptions import (
    CyjplanError,
    InvalidInput,
    ModelError,
    NoSolutionFound,
    RenderError,
    UnknownName,
    Unreachable,
)
from .hand import Hand, load_hand

__version__ = "0.1.0"

__all__ = [
    "CyjplanError",
    "Hand",
    "InvalidInput",
    "ModelError",
    "NoSolutionFound",
    "RenderError",
    "UnknownName",
    "Unreachable",
    "load_hand",
]
