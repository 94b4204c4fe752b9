"""The hand description: spec -> URDF / MJCF."""

from .spec import DIGITS, FINGERS, JOINT_NAMES, PHALANGES, HandSpec, load_spec

__all__ = ["DIGITS", "FINGERS", "JOINT_NAMES", "PHALANGES", "HandSpec", "load_spec"]
