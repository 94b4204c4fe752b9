"""A hand configuration with its kinematics computed once: :class:`Configuration`.

Like pink's ``Configuration``: forward kinematics and the joint Jacobians are computed when the
configuration is set (``pin.computeJointJacobians`` + ``pin.updateFramePlacements``); frame
placements and frame Jacobians are then read, and cached, on demand.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..exceptions import InvalidInput, OutOfLimits, UnknownName
from ..hand import Hand

_REFERENCES = {
    "local": pin.LOCAL,
    "world": pin.WORLD,
    "local_world_aligned": pin.LOCAL_WORLD_ALIGNED,
}


class Configuration:
    """A configuration ``q`` of the hand with forward kinematics done.

    ``q`` is in the model's coordinates (17 in the coupled model, where each DIP is a mimic
    joint of its PIP; 21 uncoupled). It is stored as a read-only copy.

    Attributes:
        hand: The hand.
        model: ``hand.model`` (a ``pinocchio.Model``).
        data: This configuration's own ``pinocchio.Data``.
        q: The configuration [rad], read-only.
    """

    def __init__(self, hand: Hand, q: np.ndarray):
        """Set the configuration and run forward kinematics.

        Args:
            hand: The hand (coupled or uncoupled).
            q: Configuration [rad], shape (nq,).
        """
        self.hand = hand
        self.model = hand.model
        self.data = hand.model.createData()
        self._eye = np.eye(hand.model.nv)
        self._eye.flags.writeable = False
        self.q = np.empty(0)
        self.update(q)

    @property
    def nv(self) -> int:
        """Dimension of the velocity (tangent) space."""
        return int(self.model.nv)

    @property
    def eye(self) -> np.ndarray:
        """Identity matrix of the tangent space (nv x nv), read-only."""
        return self._eye

    def update(self, q: np.ndarray) -> None:
        """Move to a new configuration and recompute its kinematics.

        Args:
            q: Configuration [rad], shape (nq,).
        """
        q = np.array(q, dtype=float)
        if q.shape != (self.model.nq,):
            raise InvalidInput(f"q must have shape ({self.model.nq},), got {q.shape}")
        if not np.isfinite(q).all():
            raise InvalidInput(f"q has non-finite values: {q}")
        q.flags.writeable = False
        self.q = q
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        self._frame_jacobians: dict[tuple[int, int], np.ndarray] = {}
        self._joint_jacobians: np.ndarray | None = None

    def frame_id(self, frame: str) -> int:
        """Pinocchio index of a named frame (see :attr:`Hand.frame_names`)."""
        return self.hand.frame_id(frame)

    def frame_placement(self, frame: str) -> pin.SE3:
        """Placement of a frame in the palm frame (translation in [m]), a copy."""
        return self.data.oMf[self.hand.frame_id(frame)].copy()

    def frame_position(self, frame: str) -> np.ndarray:
        """Position of a frame's origin in the palm frame [m], shape (3,)."""
        return np.array(self.data.oMf[self.hand.frame_id(frame)].translation)

    def frame_rotation(self, frame: str) -> np.ndarray:
        """Orientation of a frame in the palm frame, a 3 x 3 rotation matrix."""
        return np.array(self.data.oMf[self.hand.frame_id(frame)].rotation)

    def frame_jacobian(self, frame: str, reference: str = "local_world_aligned") -> np.ndarray:
        """Frame Jacobian (6 x nv), linear rows first, cached and read-only.

        Args:
            frame: A frame name.
            reference: ``"local_world_aligned"`` (velocity of the frame origin and angular
                velocity, both in palm axes), ``"local"`` (both in the frame's axes) or
                ``"world"`` (spatial velocity at the palm origin).

        Returns:
            J with ``[v; omega] = J qdot``, in [m/rad] (linear rows) and [rad/rad].
        """
        fid = self.hand.frame_id(frame)
        try:
            ref = _REFERENCES[reference]
        except KeyError:
            raise UnknownName("reference frame", reference, _REFERENCES) from None
        key = (fid, int(ref))
        J = self._frame_jacobians.get(key)
        if J is None:
            J = pin.getFrameJacobian(self.model, self.data, fid, ref)
            J.flags.writeable = False
            self._frame_jacobians[key] = J
        return J

    def joint_jacobians(self) -> np.ndarray:
        """World-frame (spatial) Jacobians of every joint, shape (njoints, 6, nv), cached.

        The velocity of a point ``p`` [m] (palm frame) attached to joint ``j`` is
        ``J[j, :3] qdot + (J[j, 3:] qdot) x p``.
        """
        if self._joint_jacobians is None:
            stack = np.zeros((self.model.njoints, 6, self.model.nv))
            for joint in range(1, self.model.njoints):
                stack[joint] = pin.getJointJacobian(self.model, self.data, joint, pin.WORLD)
            stack.flags.writeable = False
            self._joint_jacobians = stack
        return self._joint_jacobians

    def check_limits(self, tolerance: float = 1e-6) -> None:
        """Raise :class:`OutOfLimits` if a coordinate is out of its range.

        Args:
            tolerance: Slack allowed on each bound [rad].
        """
        lower, upper = self.hand.lower, self.hand.upper
        q = self.q
        if (q >= lower - tolerance).all() and (q <= upper + tolerance).all():
            return
        # (a configuration out of its ranges is rare: find the joint to name)
        bad = np.flatnonzero((q < lower - tolerance) | (q > upper + tolerance))
        if bad.size:
            i = int(bad[0])
            name = next(n for n in self.hand.q_names if self.hand.joint_index(n) == i)
            raise OutOfLimits(name, float(self.q[i]), float(lower[i]), float(upper[i]))

    def integrate(self, velocity: np.ndarray, dt: float) -> np.ndarray:
        """Configuration reached by moving at ``velocity`` during ``dt``.

        Args:
            velocity: Joint velocity [rad/s], shape (nv,).
            dt: Integration step [s].

        Returns:
            The new configuration [rad] (this configuration is not changed).
        """
        velocity = np.asarray(velocity, dtype=float)
        if velocity.shape != (self.model.nv,):
            raise InvalidInput(f"velocity must have shape ({self.model.nv},), got {velocity.shape}")
        return pin.integrate(self.model, self.q, velocity * dt)

    def integrate_inplace(self, velocity: np.ndarray, dt: float) -> None:
        """Move this configuration by ``velocity`` [rad/s] during ``dt`` [s]."""
        self.update(self.integrate(velocity, dt))

    def __repr__(self) -> str:
        return f"Configuration({self.hand!r}, q={np.array2string(self.q, precision=3)})"
