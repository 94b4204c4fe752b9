"""The trajectory's wrist path at arbitrary times: linear in position, slerp in rotation.

Units: [m], [s]; MuJoCo's quaternions are (w, x, y, z).
"""

from __future__ import annotations

import math

import numpy as np

from .pose import pose_to_pos_quat


class WristPath:
    """The trajectory's wrist poses at arbitrary times (linear + slerp), world frame.

    Args:
        times: Sample times [s], non-decreasing.
        wrist: Wrist pose at each sample (n, 4, 4) [m].
    """

    def __init__(self, times: np.ndarray, wrist: np.ndarray):
        self.times = np.asarray(times, dtype=float)
        self.positions = np.asarray(wrist, dtype=float)[:, :3, 3].copy()
        self.quaternions = np.zeros((len(times), 4))
        for i, pose in enumerate(np.asarray(wrist, dtype=float)):
            self.quaternions[i] = pose_to_pos_quat(pose)[1]
            if i and np.dot(self.quaternions[i], self.quaternions[i - 1]) < 0.0:
                self.quaternions[i] *= -1.0

    def moving(self, start: float, end: float) -> bool:
        """Whether the wrist moves between two times [s]."""
        i0 = int(np.searchsorted(self.times, start, side="right")) - 1
        i1 = int(np.searchsorted(self.times, end, side="left"))
        i0, i1 = max(i0, 0), min(i1, len(self.times) - 1)
        if i1 <= i0:
            return False
        segment_p = self.positions[i0 : i1 + 1]
        segment_q = self.quaternions[i0 : i1 + 1]
        return bool(np.ptp(segment_p, axis=0).max() > 1e-9 or np.ptp(segment_q, axis=0).max()
                    > 1e-9)

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and quaternion (w, x, y, z) at ``t`` [s] (held outside the path)."""
        times = self.times
        if t <= times[0]:
            return self.positions[0], self.quaternions[0]
        if t >= times[-1]:
            return self.positions[-1], self.quaternions[-1]
        i = int(np.searchsorted(times, t, side="right")) - 1
        span = times[i + 1] - times[i]
        s = (t - times[i]) / span if span > 0.0 else 1.0
        position = (1.0 - s) * self.positions[i] + s * self.positions[i + 1]
        q0, q1 = self.quaternions[i], self.quaternions[i + 1]
        dot = float(np.clip(np.dot(q0, q1), -1.0, 1.0))
        if dot > 0.9995:
            quaternion = q0 + s * (q1 - q0)
        else:
            angle = math.acos(dot)
            quaternion = (math.sin((1 - s) * angle) * q0 + math.sin(s * angle) * q1) / math.sin(
                angle)
        return position, quaternion / np.linalg.norm(quaternion)

    def at_many(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`at` for many times [s] at once: positions (k, 3) [m], quaternions (k, 4)."""
        t = np.clip(np.asarray(times, dtype=float), self.times[0], self.times[-1])
        last = len(self.times) - 1
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, max(last - 1, 0))
        j = np.minimum(i + 1, last)
        span = self.times[j] - self.times[i]
        s = np.where(span > 0.0, (t - self.times[i]) / np.where(span > 0.0, span, 1.0), 1.0)
        s = s[:, None]
        positions = (1.0 - s) * self.positions[i] + s * self.positions[j]
        q0, q1 = self.quaternions[i], self.quaternions[j]
        dot = np.clip(np.sum(q0 * q1, axis=1), -1.0, 1.0)[:, None]
        angle = np.arccos(dot)
        sine = np.sin(angle)
        near = dot > 0.9995
        w0 = np.where(near, 1.0 - s, np.sin((1.0 - s) * angle) / np.where(near, 1.0, sine))
        w1 = np.where(near, s, np.sin(s * angle) / np.where(near, 1.0, sine))
        quaternions = w0 * q0 + w1 * q1
        return positions, quaternions / np.linalg.norm(quaternions, axis=1, keepdims=True)
