r"""Grasp quality: contact wrenches, force closure, Ferrari-Canny epsilon, wrench resistance.

Contact model. Contact ``i`` at position :math:`p_i` with *outward* object normal :math:`n_i`
(as :meth:`cyjplan.objects.GraspObject.closest_points` returns it) pushes on the object with a
force :math:`f_i` inside the Coulomb cone around the inward direction :math:`-n_i`:
:math:`\|f_t\| \le \mu f_n`. The cone is linearised by ``edges`` unit-normal-force edges

.. math:: f_{ik} = -n_i + \mu (\cos\phi_k\, t_1 + \sin\phi_k\, t_2), \quad
          \phi_k = 2\pi k / \text{edges},

an inscribed polygonal cone (conservative). A *soft-finger* contact (pads are soft) can also
apply a torsional friction moment about its normal, :math:`|\tau_n| \le \gamma f_n`, with
:math:`\gamma` [m] the torsional friction coefficient; by default
:math:`\gamma = \tfrac{3\pi}{16} \mu a` (Hertzian pressure over a circular patch of radius
:math:`a` = :data:`PAD_PATCH_RADIUS`). Its primitives are the cone's edges (no torsion) and the
two pure torsions :math:`(-n_i, \pm\gamma n_i)` at unit normal force, whose convex hull is a
conservative linearisation of the elliptic limit surface
:math:`(f_t/\mu)^2 + (\tau_n/\gamma)^2 \le f_n^2`. So ``edges + 2`` primitives per soft contact,
``edges`` per point contact with friction, 1 per frictionless contact.

Wrenches. Each primitive force gives the wrench

.. math:: w = \big(f,\; ((p_i - c) \times f + \tau_n n_i) / L\big),

about the centre ``c`` (the object's centre of mass, the object-frame origin, by default) with
the torque divided by the *torque scale* :math:`L` [m], so that force and torque components
are comparable (Ferrari and Canny use the object's largest radius;
:attr:`cyjplan.objects.GraspObject.characteristic_length` is the largest distance from the
centre of mass to the surface). All primitives have unit normal force, so a wrench in the
span of non-negative coefficients :math:`\lambda` needs a total normal force
:math:`\sum \lambda` [N].

Quality (Ferrari and Canny, ICRA 1992). The grasp wrench space under
:math:`\sum_i f_{n,i} \le 1` is :math:`W_{L1} = \operatorname{conv}(\bigcup_i W_i)`; under
:math:`f_{n,i} \le 1` for every contact it is the Minkowski sum
:math:`W_{L\infty} = \bigoplus_i \operatorname{conv}(\{0\} \cup W_i)`. Epsilon is the radius of
the largest origin-centred ball inside the space (its distance to the nearest facet), 0 if the
origin is not strictly inside. epsilon_L1 comes from the convex hull of the primitives (qhull,
:func:`hull_epsilon`). The Minkowski sum has too many facets to build beyond two or three
contacts (seconds for three, minutes for five), so epsilon_Linf minimises the sum's support
function over directions by linear-programming descent from many starts
(:func:`linf_epsilon`): exact with two contacts, and equal to the exact hull's value in the
tests with three; in general an upper bound that is exact when a start reaches the nearest
facet. Force closure: the origin is strictly inside :math:`W_{L1}` (a linear program,
:func:`positive_span_margin`; the same answer as epsilon_L1 > :data:`CLOSURE_TOLERANCE`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, QhullError

from ..exceptions import InvalidInput
from ..units import STANDARD_GRAVITY

#: Default number of edges of the linearised friction cone.
DEFAULT_EDGES = 8
#: [design] Radius [m] of a soft pad's contact patch, for the default torsional friction.
PAD_PATCH_RADIUS = 0.005
#: Torsional friction of a Hertzian circular patch: gamma = HERTZ_TORSION * mu * radius.
HERTZ_TORSION = 3.0 * math.pi / 16.0
#: Epsilon (in scaled wrench units, per newton of normal force) below which the origin is
#: taken to lie on the boundary of the wrench space: no force closure.
CLOSURE_TOLERANCE = 1e-9
_RANK_TOLERANCE = 1e-9
#: Start directions refined by the L-infinity epsilon's local search.
LINF_STARTS = 8
_SPHERE_SAMPLES = np.random.default_rng(20240605).normal(size=(512, 6))


def default_torsion(mu: float, patch_radius: float = PAD_PATCH_RADIUS) -> float:
    r"""Torsional friction coefficient :math:`\gamma = \tfrac{3\pi}{16}\mu a` [m].

    Args:
        mu: Coulomb friction coefficient.
        patch_radius: Contact patch radius :math:`a` [m].

    Returns:
        :math:`\gamma` [m]: the largest moment about the normal per newton of normal force.
    """
    return HERTZ_TORSION * float(mu) * float(patch_radius)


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


def _contacts(positions: np.ndarray, normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(positions, dtype=float)
    n = np.asarray(normals, dtype=float)
    if p.shape == (3,):
        p = p[None]
    if n.shape == (3,):
        n = n[None]
    if p.ndim != 2 or p.shape[1] != 3 or n.shape != p.shape:
        raise InvalidInput(
            f"positions and normals must both have shape (n, 3), got {p.shape} and {n.shape}"
        )
    if not (np.isfinite(p).all() and np.isfinite(n).all()):
        raise InvalidInput("contact positions or normals contain NaN or infinite values")
    norms = np.linalg.norm(n, axis=1)
    if (norms < 1e-12).any():
        raise InvalidInput(f"contact normals must be non-zero (contact {int(np.argmin(norms))})")
    return p, n / norms[:, None]


def _tangents(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents per normal, t1 x t2 = n (t1 from the least-aligned coordinate axis)."""
    axis = np.eye(3)[np.argmin(np.abs(normals), axis=1)]
    t1 = np.cross(normals, axis)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(normals, t1)
    return t1, t2


def _model(
    mu: float, edges: int, soft: bool, torsion: float | None
) -> tuple[float, int, float]:
    mu = float(mu)
    if not (math.isfinite(mu) and mu >= 0.0):
        raise InvalidInput(f"friction coefficient mu must be finite and >= 0, got {mu!r}")
    if int(edges) != edges or (mu > 0.0 and edges < 3):
        raise InvalidInput(f"a friction cone needs an integer >= 3 edges, got {edges!r}")
    gamma = 0.0
    if soft:
        gamma = default_torsion(mu) if torsion is None else float(torsion)
        if not (math.isfinite(gamma) and gamma >= 0.0):
            raise InvalidInput(f"torsion must be finite and >= 0 [m], got {torsion!r}")
    return mu, int(edges), gamma


def _scale(
    p: np.ndarray, center: np.ndarray, torque_scale: float | None
) -> float:
    if torque_scale is None:
        reach = float(np.linalg.norm(p - center, axis=1).max()) if len(p) else 0.0
        return reach if reach > 0.0 else 1.0
    scale = float(torque_scale)
    if not (math.isfinite(scale) and scale > 0.0):
        raise InvalidInput(f"torque_scale must be a positive length [m], got {torque_scale!r}")
    return scale


def _center(center: np.ndarray | None) -> np.ndarray:
    c = np.zeros(3) if center is None else np.asarray(center, dtype=float).reshape(-1)
    if c.shape != (3,) or not np.isfinite(c).all():
        raise InvalidInput(f"center must be a finite point (3,) [m], got {center!r}")
    return c


def _primitive_sets(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    edges: int,
    soft: bool,
    torsion: float | None,
    center: np.ndarray | None,
    torque_scale: float | None,
) -> tuple[np.ndarray, float, float]:
    """Primitive wrenches per contact, shape (n, k, 6), with the torque scale and gamma."""
    p, n = _contacts(positions, normals)
    mu, edges, gamma = _model(mu, edges, soft, torsion)
    c = _center(center)
    scale = _scale(p, c, torque_scale)
    if mu > 0.0:
        t1, t2 = _tangents(n)
        phi = 2.0 * np.pi * np.arange(edges) / edges
        forces = (
            -n[:, None, :]
            + mu * np.cos(phi)[None, :, None] * t1[:, None, :]
            + mu * np.sin(phi)[None, :, None] * t2[:, None, :]
        )
        spins = np.zeros_like(forces)
    else:
        forces = -n[:, None, :]
        spins = np.zeros_like(forces)
    if gamma > 0.0:
        torsion_forces = np.repeat(-n[:, None, :], 2, axis=1)
        torsion_spins = gamma * np.stack([n, -n], axis=1)
        forces = np.concatenate([forces, torsion_forces], axis=1)
        spins = np.concatenate([spins, torsion_spins], axis=1)
    arms = (p - c)[:, None, :]
    torques = (np.cross(arms, forces) + spins) / scale
    return np.concatenate([forces, torques], axis=2), scale, gamma


def contact_wrenches(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    edges: int = DEFAULT_EDGES,
    soft: bool = True,
    torsion: float | None = None,
    center: np.ndarray | None = None,
    torque_scale: float | None = None,
) -> np.ndarray:
    """Primitive contact wrenches (unit normal force each), torques scaled.

    Args:
        positions: Contact points, shape (n, 3), in [m], object frame.
        normals: *Outward* object surface normals at the contacts, shape (n, 3) (normalised
            here); each contact pushes along ``-normal``.
        mu: Coulomb friction coefficient (0: frictionless).
        edges: Edges of each linearised friction cone.
        soft: Soft-finger contacts (add torsional friction about the normal).
        torsion: Torsional friction coefficient gamma [m]; None: ``default_torsion(mu)``.
        center: Point torques are taken about [m]; None: the origin (centre of mass).
        torque_scale: Length [m] torques are divided by; None: the largest distance from
            ``center`` to a contact.

    Returns:
        Wrenches (force [N], torque / torque_scale [N]), shape (n k, 6); rows
        ``i k .. (i + 1) k - 1`` belong to contact ``i`` (``k = edges (+ 2 if soft)``, or
        ``1 (+ 2)`` without friction).
    """
    sets, _, _ = _primitive_sets(
        positions, normals, mu, edges, soft, torsion, center, torque_scale
    )
    return sets.reshape(-1, 6)


def _rank(points: np.ndarray) -> tuple[int, np.ndarray]:
    if len(points) == 0:
        return 0, np.zeros((0, points.shape[1]))
    _, sv, vt = np.linalg.svd(points, full_matrices=False)
    rank = int((sv > _RANK_TOLERANCE * max(1.0, sv[0])).sum())
    return rank, vt[:rank]


def hull_epsilon(points: np.ndarray) -> float:
    """Distance from the origin to the boundary of ``conv(points)``, 0 if not strictly inside.

    Args:
        points: Wrenches, shape (m, 6) (any dimension d works).

    Returns:
        The radius of the largest origin-centred ball inside the hull; 0 for fewer than d + 1
        points, a hull that does not span the space, or an origin outside or on it.
    """
    return _hull_facets(np.asarray(points, dtype=float))[0]


def _hull_facets(points: np.ndarray) -> tuple[float, np.ndarray]:
    """Epsilon of conv(points) and the hull's facet normals (none when epsilon is 0)."""
    dim = points.shape[1] if points.ndim == 2 else 0
    none = np.zeros((0, dim))
    if dim == 0 or len(points) <= dim or _rank(points)[0] < dim:
        return 0.0, none
    hull = _hull(points)
    if hull is None:
        return 0.0, none
    distance = float(np.min(-hull.equations[:, -1]))
    if distance <= CLOSURE_TOLERANCE:
        return 0.0, none
    return distance, hull.equations[:, :-1]


def _l1(sets: np.ndarray) -> tuple[float, np.ndarray]:
    """Epsilon of the L1 space and its hull's facet normals (start directions for L-inf)."""
    return _hull_facets(sets.reshape(-1, sets.shape[-1]))


def _hull(points: np.ndarray) -> ConvexHull | None:
    """Qhull's hull of full-dimensional points; joggled ("QJ") if the exact run fails."""
    for options in (None, "QJ"):
        try:
            return ConvexHull(points, qhull_options=options)
        except (QhullError, ValueError):
            continue
    return None


def _hull_vertices(points: np.ndarray) -> np.ndarray:
    """The vertices of conv(points) (points containing the origin), in their linear span."""
    points = np.unique(np.round(points, 12), axis=0)
    rank, basis = _rank(points)
    if rank == 0:
        return points[:1]
    coords = points @ basis.T
    if rank == 1:
        return points[[int(np.argmin(coords[:, 0])), int(np.argmax(coords[:, 0]))]]
    if len(points) <= rank + 1:
        return points
    hull = _hull(coords)
    return points if hull is None else points[hull.vertices]


def minkowski_epsilon(sets: np.ndarray) -> float:
    r"""Epsilon of :math:`\bigoplus_i \operatorname{conv}(\{0\} \cup W_i)` (the L-infinity space).

    Args:
        sets: Primitive wrenches per contact, shape (n, k, 6).

    Returns:
        Distance from the origin to the boundary of the Minkowski sum, 0 if not strictly
        inside. The sum is built one contact at a time, keeping only hull vertices.
    """
    sets = np.asarray(sets, dtype=float)
    if sets.ndim != 3 or len(sets) == 0:
        return 0.0
    dim = sets.shape[2]
    total = np.zeros((1, dim))
    for primitives in sets:
        summand = np.vstack([np.zeros((1, dim)), primitives])
        total = _hull_vertices((total[:, None, :] + summand[None, :, :]).reshape(-1, dim))
    return hull_epsilon(total)


def _linf_support(sets: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Support function of the L-infinity space at each direction (q, 6): sum_i max(0, ...)."""
    dots = np.einsum("qd,nkd->qnk", directions, sets)
    return np.maximum(dots.max(axis=2), 0.0).sum(axis=1)


def _unit_rows(vectors: np.ndarray) -> np.ndarray:
    return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)


def linf_epsilon(
    sets: np.ndarray,
    directions: np.ndarray | None = None,
    starts: int = LINF_STARTS,
) -> float:
    r"""Epsilon of the L-infinity grasp wrench space by local search over directions.

    The Minkowski sum has too many facets to build for more than a few contacts, so this
    minimises its support function :math:`h(u) = \sum_i \max(0, \max_j u \cdot w_{ij})` over
    unit directions: from the best ``starts`` of the candidate directions, each step solves the
    linear program :math:`\min h(u)` s.t. :math:`a \cdot u = 1` (``a`` the current direction)
    and moves to :math:`u / |u|`, which never increases :math:`h`. The result is exact when a
    search reaches the nearest facet (otherwise an upper bound); with two contacts the exact
    :func:`minkowski_epsilon` is used.

    Args:
        sets: Primitive wrenches per contact, shape (n, k, 6); must be in force closure.
        directions: Candidate start directions (q, 6), e.g. the L1 hull's facet normals; a
            fixed set of 512 seeded random directions and the coordinate axes are always added.
        starts: How many of the best candidates to refine.

    Returns:
        The epsilon (0 if the search finds a direction with zero support).
    """
    sets = np.asarray(sets, dtype=float)
    n, k, dim = sets.shape
    if n <= 2:
        return minkowski_epsilon(sets)
    candidates = [np.vstack([np.eye(dim), -np.eye(dim)]), _SPHERE_SAMPLES]
    if directions is not None and len(directions):
        candidates.append(np.asarray(directions, dtype=float))
    unit = _unit_rows(np.vstack(candidates))
    support = _linf_support(sets, unit)
    order = np.argsort(support)
    # LP in (u, s): min sum s  s.t.  w_ij . u - s_i <= 0,  s >= 0,  a . u = 1.
    A_ub = np.hstack([sets.reshape(-1, dim), -np.repeat(np.eye(n), k, axis=0)])
    b_ub = np.zeros(n * k)
    cost = np.concatenate([np.zeros(dim), np.ones(n)])
    bounds = [(None, None)] * dim + [(0.0, None)] * n
    best = float(support[order[0]])
    for start in order[:starts]:
        direction, value = unit[start], float(support[start])
        for _ in range(50):
            result = linprog(
                cost, A_ub=A_ub, b_ub=b_ub, A_eq=np.concatenate([direction, np.zeros(n)])[None],
                b_eq=[1.0], bounds=bounds, method="highs",
            )
            if result.status != 0:
                break
            step = np.asarray(result.x[:dim])
            step = step / np.linalg.norm(step)
            new_value = float(_linf_support(sets, step[None])[0])
            if new_value >= value - 1e-12:
                break
            direction, value = step, new_value
        best = min(best, value)
    return best if best > CLOSURE_TOLERANCE else 0.0


def positive_span_margin(wrenches: np.ndarray) -> float:
    r"""How strictly the origin lies inside the convex hull of ``wrenches`` (a linear program).

    .. math:: t^* = \max_{\lambda, t} t \quad \text{s.t.} \quad W^T \lambda = 0,\;
              \textstyle\sum_j \lambda_j = 1,\; \lambda_j \ge t .

    With the wrenches spanning the whole space, :math:`t^* > 0` exactly when the origin is
    strictly inside their hull (a strictly positive combination cancels), which is force
    closure.

    Args:
        wrenches: Primitive wrenches, shape (m, 6).

    Returns:
        :math:`t^*` times ``m`` (1 when equal weights cancel), or 0 if the wrenches do not span
        the space or no strictly positive combination cancels.
    """
    W = np.asarray(wrenches, dtype=float)
    if W.ndim != 2 or len(W) <= W.shape[1] or _rank(W)[0] < W.shape[1]:
        return 0.0
    m, dim = W.shape
    # variables (lambda_1..m, t): maximise t.
    cost = np.zeros(m + 1)
    cost[-1] = -1.0
    A_eq = np.vstack([np.hstack([W.T, np.zeros((dim, 1))]), np.append(np.ones(m), 0.0)])
    b_eq = np.append(np.zeros(dim), 1.0)
    A_ub = np.hstack([-np.eye(m), np.ones((m, 1))])  # t - lambda_j <= 0
    result = linprog(
        cost, A_ub=A_ub, b_ub=np.zeros(m), A_eq=A_eq, b_eq=b_eq,
        bounds=[(0.0, None)] * m + [(None, None)], method="highs",
    )
    if result.status != 0:
        return 0.0
    margin = float(result.x[-1]) * m
    return margin if margin > CLOSURE_TOLERANCE else 0.0


def force_closure(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    edges: int = DEFAULT_EDGES,
    soft: bool = True,
    torsion: float | None = None,
    center: np.ndarray | None = None,
    torque_scale: float | None = None,
) -> bool:
    """Whether the contacts reach force closure (can balance any wrench).

    The origin must be strictly inside the convex hull of the primitive wrenches (the L1
    grasp wrench space); tested with the linear program of :func:`positive_span_margin`
    (milliseconds, the same answer as ``hull_epsilon(...) > 0`` without building the hull).
    Arguments as :func:`contact_wrenches`; the torque scale does not change the answer.

    Returns:
        True for force closure; False otherwise, also for too few contacts or a degenerate
        (flat) wrench space.
    """
    wrenches = contact_wrenches(
        positions, normals, mu, edges=edges, soft=soft, torsion=torsion, center=center,
        torque_scale=torque_scale,
    )
    return positive_span_margin(wrenches) > 0.0


def ferrari_canny(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    torque_scale: float,
    edges: int = DEFAULT_EDGES,
    soft: bool = True,
    torsion: float | None = None,
    center: np.ndarray | None = None,
) -> Epsilon:
    """Ferrari-Canny epsilon of the L1 and L-infinity grasp wrench spaces.

    Arguments as :func:`contact_wrenches`, except that ``torque_scale`` [m] must be given
    (epsilon depends on it): pass the object's ``characteristic_length``.

    Returns:
        ``Epsilon(l1, linf)``, both 0 without force closure.
    """
    sets, _, _ = _primitive_sets(
        positions, normals, mu, edges, soft, torsion, center, torque_scale
    )
    l1, normals = _l1(sets)
    return Epsilon(l1, linf_epsilon(sets, normals) if l1 > 0.0 else 0.0)


def grasp_quality(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    torque_scale: float,
    edges: int = DEFAULT_EDGES,
    soft: bool = True,
    torsion: float | None = None,
    center: np.ndarray | None = None,
    linf: bool = True,
) -> GraspQuality:
    """Force closure and both epsilons of a contact set, with the contact model recorded.

    Arguments as :func:`ferrari_canny`; ``linf=False`` skips the L-infinity epsilon (its
    Minkowski sum grows with the number of contacts) and records None.

    Returns:
        The :class:`GraspQuality`.
    """
    sets, scale, gamma = _primitive_sets(
        positions, normals, mu, edges, soft, torsion, center, torque_scale
    )
    l1, normals = _l1(sets)
    eps_inf: float | None = None
    if linf:
        eps_inf = linf_epsilon(sets, normals) if l1 > 0.0 else 0.0
    return GraspQuality(l1 > 0.0, l1, eps_inf, float(mu), int(edges), bool(soft), scale, gamma)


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
    *,
    edges: int = DEFAULT_EDGES,
    soft: bool = True,
    torsion: float | None = None,
    center: np.ndarray | None = None,
    torque_scale: float | None = None,
) -> WrenchResistance:
    """Whether contacts can hold the object against an external wrench (e.g. its weight).

    For hook and platform grasps, which need not reach force closure but must resist gravity
    in the lifting direction. Contact arguments as :func:`contact_wrenches`.

    Args:
        positions: Contact points (n, 3) [m], object frame.
        normals: Outward object normals (n, 3) at the contacts.
        mu: Coulomb friction coefficient.
        wrench: External wrench on the object, (force [N], torque about ``center`` [N m]),
            shape (6,), object frame; see :func:`gravity_wrench`.
        edges: Edges of each linearised friction cone.
        soft: Soft-finger contacts.
        torsion: Torsional friction coefficient [m]; None: ``default_torsion(mu)``.
        center: Point torques are taken about [m]; None: the origin.
        torque_scale: Length [m] torques are divided by (changes only :attr:`margin`).

    Returns:
        The :class:`WrenchResistance` (truthy when resisted); coefficients and normal force
        in [N].
    """
    sets, scale, _ = _primitive_sets(
        positions, normals, mu, edges, soft, torsion, center, torque_scale
    )
    w = np.asarray(wrench, dtype=float).reshape(-1)
    if w.shape != (6,):
        raise InvalidInput(f"wrench must have shape (6,), got {w.shape}")
    return wrench_resistance(sets.reshape(-1, 6), np.concatenate([w[:3], w[3:] / scale]))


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
    arm = (np.zeros(3) if point is None else np.asarray(point, dtype=float)) - _center(center)
    return np.concatenate([force, np.cross(arm, force)])
