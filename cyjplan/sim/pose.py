"""Poses in MuJoCo's terms: 4x4 homogeneous matrices to and from position and quaternion.

Units: [m]; MuJoCo's quaternions are (w, x, y, z).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def pose_to_pos_quat(pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and MuJoCo quaternion (w, x, y, z) of a 4x4 pose."""
    import mujoco

    pose = np.asarray(pose, dtype=float)
    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, np.ascontiguousarray(pose[:3, :3]).ravel())
    return pose[:3, 3].copy(), quaternion


def body_pose(data: Any, body: int) -> np.ndarray:
    """A body's pose in the world (4x4) [m]."""
    pose = np.eye(4)
    pose[:3, :3] = np.asarray(data.xmat[body]).reshape(3, 3)
    pose[:3, 3] = data.xpos[body]
    return pose
