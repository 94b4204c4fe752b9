"""The hand description: spec -> URDF / MJCF."""

from .spec import DIGITS, FINGERS, PHALANGES, HandSpec, load_spec

__all__ = ["DIGITS", "FINGERS", "PHALANGES", "HandSpec", "load_spec"]
