r"""The small immutable pieces a differential-IK QP is assembled from.

Every piece is in terms of the displacement :math:`\Delta q = v \, \mathrm{d}t` [rad] that
the QP solves for.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Residual(NamedTuple):
    r"""Weighted least-squares rows :math:`\frac12 \| A \Delta q - b \|^2` of a task.

    Attributes:
        A: Weighted task Jacobian :math:`W J` (k x nv), in [cost/rad].
        b: Weighted desired task change :math:`-\alpha W e` (k,), in [cost].
        mu: Levenberg-Marquardt damping added to the Hessian diagonal, in [cost^2/rad^2].
    """

    A: np.ndarray
    b: np.ndarray
    mu: float = 0.0


class Objective(NamedTuple):
    r"""QP objective :math:`\frac12 \Delta q^T H \Delta q + c^T \Delta q`.

    Attributes:
        H: Hessian (nv x nv), symmetric positive semi-definite, [cost^2/rad^2].
        c: Linear term (nv,), [cost^2/rad].
    """

    H: np.ndarray
    c: np.ndarray


class Constraint(NamedTuple):
    r"""Linear inequality :math:`G \Delta q \le h`.

    Attributes:
        G: Matrix (m x nv).
        h: Bound (m,), in the unit of :math:`G \Delta q` (e.g. [m] for distances).
    """

    G: np.ndarray
    h: np.ndarray


class Bounds(NamedTuple):
    r"""Box :math:`\mathrm{lower} \le \Delta q \le \mathrm{upper}`, both (nv,) in [rad]."""

    lower: np.ndarray
    upper: np.ndarray
