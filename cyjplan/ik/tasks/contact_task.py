"""Put a hand point on a surface point with its normal opposed: :class:`ContactTask`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...exceptions import InvalidInput
from ..configuration import Configuration
from .task import Task, check_cost


def _unit(vector: Sequence[float] | np.ndarray, what: str) -> np.ndarray:
    array = np.asarray(vector, dtype=float)
    norm = float(np.linalg.norm(array)) if array.shape == (3,) else 0.0
    if not np.isfinite(norm) or norm < 1e-12:
        raise InvalidInput(f"{what} must be a non-zero 3-vector, got {vector!r}")
    return array / norm


def skew(vector: np.ndarray) -> np.ndarray:
    """Cross-product matrix: ``skew(a) @ b == np.cross(a, b)``."""
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


class ContactTask(Task):
    r"""Bring a point of the hand onto a target point, its outward normal against the surface.

    A contact frame of the hand (a pad site) has an outward normal :math:`n_\ell` in its own
    axes (pads: :math:`-z`). The target is a point :math:`p^*` on a surface and that
    surface's outward normal :math:`n^*`, both in the palm frame. The pad touches the surface
    face-on when its normal :math:`n = R n_\ell` opposes :math:`n^*`:

    .. math::

        e(q) = \begin{bmatrix} p(q) - p^* \\ n(q) + n^* \end{bmatrix}, \qquad
        J(q) = \begin{bmatrix} J_v^{\mathrm{lwa}} \\ -[n]_\times J_\omega^{\mathrm{lwa}}
        \end{bmatrix}

    Attributes:
        frame: Contact frame name.
        local_normal: Unit outward normal of the contact in the frame's axes.
        target_point: Target point [m] (palm frame), or None until set.
        target_normal: Unit outward normal of the touched surface (palm frame), or None.
    """

    def __init__(
        self,
        frame: str,
        position_cost: float | Sequence[float],
        normal_cost: float,
        *,
        local_normal: Sequence[float] = (0.0, 0.0, -1.0),
        lm_damping: float = 0.0,
        gain: float = 1.0,
    ):
        r"""Define the task.

        Args:
            frame: Name of the contact frame on the hand (e.g. ``"thumb_distal_pad"``).
            position_cost: Cost of a point error in [cost/m], scalar or per palm axis.
            normal_cost: Cost of a normal misalignment in [cost] (the error is unitless;
                :math:`|n + n^*| = 2 \sin(\phi/2)` for an angle :math:`\phi` off opposition).
            local_normal: Outward normal of the contact in the frame's own axes.
            lm_damping: Levenberg-Marquardt damping scale (unitless).
            gain: Task gain in (0, 1].
        """
        super().__init__(gain=gain, lm_damping=lm_damping)
        self.frame = frame
        self.local_normal = _unit(local_normal, "local_normal")
        self._weights = np.concatenate(
            [
                check_cost(position_cost, 3, "position_cost"),
                check_cost(normal_cost, 3, "normal_cost"),
            ]
        )
        self.target_point: np.ndarray | None = None
        self.target_normal: np.ndarray | None = None

    def set_target(self, point: Sequence[float] | np.ndarray, normal: Sequence[float]) -> None:
        """Set the surface point [m] and the surface's outward normal (palm frame)."""
        point = np.array(point, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise InvalidInput(f"point must be 3 finite numbers [m], got {point!r}")
        self.target_point = point
        self.target_normal = _unit(normal, "normal")

    def _targets(self) -> tuple[np.ndarray, np.ndarray]:
        if self.target_point is None or self.target_normal is None:
            raise InvalidInput(f"ContactTask({self.frame!r}) has no target: call set_target")
        return self.target_point, self.target_normal

    def weights(self) -> np.ndarray:
        """Costs: 3 position [cost/m], then 3 normal [cost]."""
        return self._weights

    def contact_normal(self, configuration: Configuration) -> np.ndarray:
        """The contact's outward normal in the palm frame (unit vector)."""
        return configuration.frame_rotation(self.frame) @ self.local_normal

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        """Error, shape (6,): point error [m], then :math:`n + n^*` (unitless)."""
        point, normal = self._targets()
        error = np.empty(6)
        error[:3] = configuration.frame_position(self.frame) - point
        error[3:] = self.contact_normal(configuration) + normal
        return error

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        """Jacobian of :meth:`compute_error` (6 x nv), [m/rad] and [1/rad]."""
        self._targets()
        J_frame = configuration.frame_jacobian(self.frame)
        J = np.empty((6, configuration.nv))
        J[:3] = J_frame[:3]
        J[3:] = -skew(self.contact_normal(configuration)) @ J_frame[3:]
        return J

    def __repr__(self) -> str:
        return (
            f"ContactTask(frame={self.frame!r}, position_cost={self._weights[:3].tolist()}, "
            f"normal_cost={self._weights[3]}, local_normal={self.local_normal.tolist()})"
        )
