r"""Grasp quality: force closure, Ferrari-Canny epsilon, resistance to a wrench (the weight).

The contacts' primitive wrenches come from the contact model
(:mod:`cyjplan.grasp.contact_model`: linearised friction cones, soft-finger torsion, torques
scaled by a length); the epsilons and the force-closure test are properties of the grasp wrench
space they span (:mod:`cyjplan.grasp.wrench_space`). This module puts them together:
:func:`grasp_quality` (closure and both epsilons, with the model recorded),
:func:`ferrari_canny`, :func:`force_closure`, and whether the contacts can hold an external
wrench at all and at what normal force (:func:`resists_wrench`, :func:`wrench_resistance`), as
hook and platform grasps must against the object's weight (:func:`gravity_wrench`).

The contact functions take the contact model's keyword options (``edges``, ``soft``,
``torsion``, ``center``, ``torque_scale``: :class:`~cyjplan.grasp.contact_model.ContactOptions`,
documented at :func:`~cyjplan.grasp.contact_model.primitive_sets`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple, Unpack

import numpy as np

from ..exceptions import InvalidInput
from ..tendons.linprog import linprog
from ..units import STANDARD_GRAVITY
from .contact_model import (
    ContactOptions,
    ContactShape,
    center_point,
    contact_wrenches,
    primitive_sets,
)
from .wrench_space import hull_epsilon, l1_epsilon, linf_epsilon, positive_span_margin


class Epsilon(NamedTuple):
    """Ferrari-Canny epsilon of a grasp (dimensionless: scaled wrench per newton).

    Unpacks as ``l1, linf``.

    Attributes:
        l1: Epsilon of the L1 grasp wrench space (total normal force <= 1).
        linf: Epsilon of the L-infinity space (every contact's normal force <= 1).
    """

    l1: float
    linf: float


@dataclass(frozen=True)
class GraspQuality:
    """Force closure and Ferrari-Canny epsilon of a contact set, with the model used.

    Attributes:
        force_closure: Whether the origin is strictly inside the L1 grasp wrench space.
        epsilon_l1: Ferrari-Canny epsilon, total normal force <= 1 (0 without closure).
        epsilon_linf: Ferrari-Canny epsilon, each normal force <= 1 (0 without closure);
            None when not computed.
        mu: Coulomb friction coefficient used.
        edges: Edges of the linearised friction cones.
        soft: Whether contacts were soft-finger (with torsional friction).
        torque_scale: Length [m] torques were divided by.
        torsion: Torsional friction coefficient gamma [m] (0 for point contacts).
    """

    force_closure: bool
    epsilon_l1: float
    epsilon_linf: float | None
    mu: float
    edges: int
    soft: bool
    torque_scale: float
    torsion: float = 0.0


@dataclass(frozen=True)
class WrenchResistance:
    """Whether, and how cheaply, contacts can balance an external wrench (a linear program).

    ``bool(result)`` is :attr:`resisted`.

    Attributes:
        resisted: Whether non-negative primitive coefficients balance the wrench.
        normal_force: Smallest total normal force that does it [N] (inf if impossible).
        coefficients: Those coefficients, one per primitive wrench [N], read-only.
        margin: Reach of the L1 grasp wrench space against the wrench: the largest multiple of
            the (scaled) unit wrench direction a total normal force of 1 N can balance,
            ``|w| / normal_force`` (0 if not resisted, inf for a zero wrench).
    """

    resisted: bool
    normal_force: float
    coefficients: np.ndarray = field(repr=False)
    margin: float

    def __bool__(self) -> bool:
        return self.resisted


def force_closure(
    positions: np.ndarray, normals: np.ndarray, mu: float, **options: Unpack[ContactOptions]
) -> bool:
    """Whether the contacts reach force closure (can balance any wrench).

    The origin must be strictly inside the convex hull of the primitive wrenches (the L1
    grasp wrench space); tested with the linear program of :func:`positive_span_margin`
    (milliseconds, the same answer as ``hull_epsilon(...) > 0`` without building the hull).
    Arguments as :func:`~cyjplan.grasp.contact_model.primitive_sets`; the torque scale does not
    change the answer.

    Returns:
        True for force closure; False otherwise, also for too few contacts or a degenerate
        (flat) wrench space.
    """
    return positive_span_margin(contact_wrenches(positions, normals, mu, **options)) > 0.0


def ferrari_canny(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    torque_scale: float,
    **options: Unpack[ContactShape],
) -> Epsilon:
    """Ferrari-Canny epsilon of the L1 and L-infinity grasp wrench spaces.

    Arguments as :func:`~cyjplan.grasp.contact_model.primitive_sets`, except that
    ``torque_scale`` [m] must be given (epsilon depends on it): pass the object's
    ``characteristic_length``.

    Returns:
        ``Epsilon(l1, linf)``, both 0 without force closure.
    """
    quality = grasp_quality(positions, normals, mu, torque_scale=torque_scale, **options)
    return Epsilon(quality.epsilon_l1, quality.epsilon_linf or 0.0)


def grasp_quality(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    torque_scale: float,
    linf: bool = True,
    **options: Unpack[ContactShape],
) -> GraspQuality:
    """Force closure and both epsilons of a contact set, with the contact model recorded.

    Arguments as :func:`ferrari_canny`; ``linf=False`` skips the L-infinity epsilon (its
    Minkowski sum grows with the number of contacts) and records None.

    Returns:
        The :class:`GraspQuality`.
    """
    primitives = primitive_sets(positions, normals, mu, torque_scale=torque_scale, **options)
    sets = primitives.wrenches
    eps_inf: float | None = None
    if linf:  # the whole hull's facet normals start the L-infinity search
        l1, facet_normals = l1_epsilon(sets)
        eps_inf = linf_epsilon(sets, facet_normals) if l1 > 0.0 else 0.0
    else:
        l1 = hull_epsilon(sets.reshape(-1, sets.shape[-1]))
    return GraspQuality(l1 > 0.0, l1, eps_inf, float(mu), primitives.edges, primitives.soft,
                        primitives.torque_scale, primitives.torsion)


def wrench_resistance(wrenches: np.ndarray, wrench: np.ndarray) -> WrenchResistance:
    r"""Whether primitive wrenches can balance an external wrench, and at what normal force.

    Solves the linear program (scipy's HiGHS)

    .. math:: \min_{\lambda \ge 0} \textstyle\sum_j \lambda_j
              \quad \text{s.t.} \quad \textstyle\sum_j \lambda_j w_j = -w .

    Args:
        wrenches: Primitive wrenches with unit normal force, shape (m, 6), e.g. from
            :func:`contact_wrenches`.
        wrench: External wrench on the object in the *same* coordinates (force [N], torque
            divided by the same torque scale [N]), shape (6,).

    Returns:
        The :class:`WrenchResistance`.
    """
    W = np.asarray(wrenches, dtype=float).reshape(-1, 6)
    w = np.asarray(wrench, dtype=float).reshape(-1)
    if w.shape != (6,) or not np.isfinite(w).all() or not np.isfinite(W).all():
        raise InvalidInput(f"wrench must be a finite (6,) vector, got shape {w.shape}")
    magnitude = float(np.linalg.norm(w))
    if magnitude == 0.0:
        return WrenchResistance(True, 0.0, _frozen(np.zeros(len(W))), math.inf)
    if len(W) == 0:
        return WrenchResistance(False, math.inf, _frozen(np.zeros(0)), 0.0)
    result = linprog(
        c=np.ones(len(W)), A_eq=W.T, b_eq=-w, bounds=(0.0, None), method="highs"
    )
    if result.status != 0:
        return WrenchResistance(False, math.inf, _frozen(np.zeros(len(W))), 0.0)
    coefficients = np.maximum(np.asarray(result.x, dtype=float), 0.0)
    force = float(coefficients.sum())
    margin = magnitude / force if force > 0.0 else math.inf
    return WrenchResistance(True, force, _frozen(coefficients), margin)


def _frozen(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


def resists_wrench(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    wrench: np.ndarray,
    **options: Unpack[ContactOptions],
) -> WrenchResistance:
    """Whether contacts can hold the object against an external wrench (e.g. its weight).

    For hook and platform grasps, which need not reach force closure but must resist gravity
    in the lifting direction. Contact arguments as
    :func:`~cyjplan.grasp.contact_model.primitive_sets` (the torque scale changes only
    :attr:`WrenchResistance.margin`).

    Args:
        positions: Contact points (n, 3) [m], object frame.
        normals: Outward object normals (n, 3) at the contacts.
        mu: Coulomb friction coefficient.
        wrench: External wrench on the object, (force [N], torque about ``center`` [N m]),
            shape (6,), object frame; see :func:`gravity_wrench`.
        **options: The contact model's keyword options (:class:`ContactOptions`).

    Returns:
        The :class:`WrenchResistance` (truthy when resisted); coefficients and normal force
        in [N].
    """
    primitives = primitive_sets(positions, normals, mu, **options)
    w = np.asarray(wrench, dtype=float).reshape(-1)
    if w.shape != (6,):
        raise InvalidInput(f"wrench must have shape (6,), got {w.shape}")
    scaled = np.concatenate([w[:3], w[3:] / primitives.torque_scale])
    return wrench_resistance(primitives.wrenches.reshape(-1, 6), scaled)


def gravity_wrench(
    mass: float,
    down: np.ndarray | tuple[float, float, float] = (0.0, 0.0, -1.0),
    point: np.ndarray | None = None,
    center: np.ndarray | None = None,
    gravity: float = STANDARD_GRAVITY,
) -> np.ndarray:
    """The weight of an object as a wrench (force [N], torque about ``center`` [N m]).

    Args:
        mass: Mass [kg].
        down: Direction of gravity in the object frame (normalised here).
        point: Where the weight acts (the centre of mass) [m]; None: the origin.
        center: Point torques are taken about [m]; None: the origin.
        gravity: Gravitational acceleration [m/s^2].

    Returns:
        The wrench, shape (6,).
    """
    direction = np.asarray(down, dtype=float).reshape(3)
    norm = np.linalg.norm(direction)
    if not (np.isfinite(direction).all() and norm > 0.0):
        raise InvalidInput(f"down must be a non-zero finite direction, got {down!r}")
    force = float(mass) * float(gravity) * direction / norm
    arm = (np.zeros(3) if point is None else np.asarray(point, dtype=float)) - center_point(center)
    return np.concatenate([force, np.cross(arm, force)])
