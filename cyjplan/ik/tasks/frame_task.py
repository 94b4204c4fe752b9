"""Regulate the position and orientation of a hand frame: :class:`FrameTask`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from ...exceptions import InvalidInput
from ..configuration import Configuration
from ..terms import Residual
from .task import Task, check_cost

_LWA = pin.LOCAL_WORLD_ALIGNED


class FrameTask(Task):
    r"""Drive a frame (link or site) to a target placement in the palm frame.

    The error stacks the position error in palm axes and the orientation error in the frame's
    own axes:

    .. math::

        e(q) = \begin{bmatrix} p(q) - p^* \\ \log_3(R^{*T} R(q)) \end{bmatrix}, \qquad
        J(q) = \begin{bmatrix} J_{v}^{\mathrm{lwa}}(q) \\
            \mathrm{Jlog}_3(R^{*T} R)\, J_{\omega}^{\mathrm{local}}(q) \end{bmatrix}

    so a position cost of 1 [cost/m] and an orientation cost of 0.01 [cost/rad] price a 1 mm
    error like a 0.1 rad one. With a zero orientation cost the task is a pure position task
    (3 rows).

    The constructor takes pink's arguments in pink's order, but the error is not pink's: pink's
    ``FrameTask`` uses the body twist :math:`\log_6(T^{*-1} T(q))`, whose translation part is
    in the frame's (rotating) axes and couples with the rotation; here the position error is
    :math:`p - p^*` in the fixed palm axes and the orientation error is :math:`\log_3` alone,
    so ``position_cost`` per axis means per palm axis, and a position-only task does not depend
    on the frame's orientation at all. At the target both errors vanish together, so both
    conventions have the same fixed points; the steps towards them differ.

    Attributes:
        frame: Frame name.
        target: Target placement in the palm frame [m], or None until set.
    """

    def __init__(
        self,
        frame: str,
        position_cost: float | Sequence[float],
        orientation_cost: float | Sequence[float],
        lm_damping: float = 0.0,
        gain: float = 1.0,
    ):
        """Define the task.

        Args:
            frame: Name of a frame of the hand (see ``Hand.frame_names``).
            position_cost: Cost of position errors in [cost/m], scalar or per palm axis.
            orientation_cost: Cost of orientation errors in [cost/rad], scalar or per axis
                of the frame.
            lm_damping: Levenberg-Marquardt damping scale (unitless).
            gain: Task gain in (0, 1].
        """
        super().__init__(gain=gain, lm_damping=lm_damping)
        self.frame = frame
        self._target_placement: pin.SE3 | None = None
        self._weights = np.zeros(6)
        self._isotropic = True
        self._position_only = True
        self._target_position: np.ndarray | None = None
        self._model: object = None
        self._frame_id = -1
        self.set_position_cost(position_cost)
        self.set_orientation_cost(orientation_cost)

    def set_position_cost(self, position_cost: float | Sequence[float]) -> None:
        """Set the position cost [cost/m] (scalar or 3 values)."""
        self._weights[:3] = check_cost(position_cost, 3, "position_cost")
        self._isotropic = bool(np.all(self._weights[:3] == self._weights[0]))

    def set_orientation_cost(self, orientation_cost: float | Sequence[float]) -> None:
        """Set the orientation cost [cost/rad] (scalar or 3 values)."""
        self._weights[3:] = check_cost(orientation_cost, 3, "orientation_cost")
        self._position_only = not self._weights[3:].any()

    @property
    def position_cost(self) -> np.ndarray:
        """Position cost per palm axis [cost/m]."""
        return self._weights[:3].copy()

    @property
    def orientation_cost(self) -> np.ndarray:
        """Orientation cost per frame axis [cost/rad]."""
        return self._weights[3:].copy()

    @property
    def target(self) -> pin.SE3 | None:
        """Target placement in the palm frame [m], or None until set."""
        return self._target_placement

    @target.setter
    def target(self, target: pin.SE3 | None) -> None:
        self._target_placement = None if target is None else target.copy()
        self._target_position = None if target is None else np.array(target.translation)

    def set_target(self, target: pin.SE3) -> None:
        """Set the target placement (palm frame, translation in [m]); stored as a copy."""
        if not isinstance(target, pin.SE3):
            raise InvalidInput(f"target must be a pinocchio.SE3, got {type(target).__name__}")
        self.target = target

    def set_position_target(self, position: Sequence[float] | np.ndarray) -> None:
        """Set only the target position [m] (palm frame); the orientation target is identity.

        Meant for pure position tasks (zero orientation cost).
        """
        position = np.asarray(position, dtype=float)
        if position.shape != (3,) or not np.all(np.isfinite(position)):
            raise InvalidInput(f"position must be 3 finite numbers [m], got {position!r}")
        self.target = pin.SE3(np.eye(3), position)

    def set_target_from_configuration(self, configuration: Configuration) -> None:
        """Set the target to the frame's current placement."""
        self.target = configuration.frame_placement(self.frame)

    def _target(self) -> pin.SE3:
        if self.target is None:
            raise InvalidInput(f"FrameTask({self.frame!r}) has no target: call set_target first")
        return self.target

    def weights(self) -> np.ndarray:
        """Costs: 3 position [cost/m], then 3 orientation [cost/rad]."""
        return self._weights

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        """Error [m, rad], shape (6,): position (palm axes), orientation (frame axes)."""
        target = self._target()
        placement = configuration.data.oMf[configuration.frame_id(self.frame)]
        error = np.empty(6)
        error[:3] = placement.translation - target.translation
        error[3:] = pin.log3(target.rotation.T @ placement.rotation)
        return error

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        """Jacobian of :meth:`compute_error` (6 x nv), [m/rad] and [rad/rad]."""
        target = self._target()
        J = np.empty((6, configuration.nv))
        J[:3] = configuration.frame_jacobian(self.frame)[:3]
        placement = configuration.data.oMf[configuration.frame_id(self.frame)]
        J[3:] = pin.Jlog3(target.rotation.T @ placement.rotation) @ configuration.frame_jacobian(
            self.frame, "local"
        )[3:]
        return J

    def compute_residual(self, configuration: Configuration) -> Residual:
        """Weighted rows; a pure position task skips the orientation maths."""
        if not self._position_only:
            return super().compute_residual(configuration)
        target = self._target_position
        if target is None:
            self._target()
        model = configuration.model
        if self._model is not model:
            self._frame_id = configuration.hand.frame_id(self.frame)
            self._model = model
        data = configuration.data
        J = pin.getFrameJacobian(model, data, self._frame_id, _LWA)[:3]
        b = target - data.oMf[self._frame_id].translation
        if self._isotropic:
            weight = self._weights[0]
            A = J if weight == 1.0 else J * weight
            scale = self.gain * weight
            if scale != 1.0:
                b *= scale
        else:
            weights = self._weights[:3]
            A = weights[:, None] * J
            b *= self.gain * weights
        mu = self.lm_damping * float(b @ b) if self.lm_damping else 0.0
        return Residual(A, b, mu)

    def __repr__(self) -> str:
        return (
            f"FrameTask(frame={self.frame!r}, position_cost={self.position_cost.tolist()}, "
            f"orientation_cost={self.orientation_cost.tolist()}, gain={self.gain}, "
            f"lm_damping={self.lm_damping})"
        )
