r"""The grasp wrench space: its epsilon (Ferrari and Canny, ICRA 1992) and positive span.

The grasp wrench space under :math:`\sum_i f_{n,i} \le 1` is
:math:`W_{L1} = \operatorname{conv}(\bigcup_i W_i)`, with :math:`W_i` the primitive wrenches of
contact ``i`` (:mod:`cyjplan.grasp.contact_model`); under :math:`f_{n,i} \le 1` for every contact
it is the Minkowski sum :math:`W_{L\infty} = \bigoplus_i \operatorname{conv}(\{0\} \cup W_i)`.
Epsilon is the radius of the largest origin-centred ball inside the space (its distance to the
nearest facet), 0 if the origin is not strictly inside. epsilon_L1 comes from the convex hull of
a growing subset of the primitives, certified against all of them
(:func:`~cyjplan.grasp.inscribed_ball.hull_epsilon`: the whole set's hull's value, several
times faster on wraps of 20-26 contacts). The Minkowski sum
has too many facets to build beyond two or three contacts (seconds for three, minutes for
five), so epsilon_Linf minimises the sum's support function over directions by
linear-programming descent from many starts
(:func:`linf_epsilon`): exact with two contacts, and equal to the exact hull's value in the
tests with three; in general an upper bound that is exact when a start reaches the nearest
facet. Force closure: the origin is strictly inside :math:`W_{L1}` (a linear program,
:func:`positive_span_margin`; the same answer as epsilon_L1 > :data:`CLOSURE_TOLERANCE`).
"""

from __future__ import annotations

import numpy as np

from ..tendons.linprog import linprog
from .inscribed_ball import CERTIFY_TOLERANCE as CERTIFY_TOLERANCE
from .inscribed_ball import CLOSURE_TOLERANCE, full_hull_epsilon, hull_facets, qhull, span_basis
from .inscribed_ball import hull_epsilon as hull_epsilon

#: How far [scaled wrench units] every wrench must lie behind a plane through the origin for
#: :func:`positive_span_margin` to answer "no closure" without its linear program.
SEPARATION = 1e-6
#: Start directions refined by the L-infinity epsilon's local search.
LINF_STARTS = 8
_SPHERE_SAMPLES = np.random.default_rng(20240605).normal(size=(512, 6))


def l1_epsilon(sets: np.ndarray) -> tuple[float, np.ndarray]:
    """Epsilon of the L1 space of per-contact primitives (n, k, 6), and its hull's facet normals.

    The normals are start directions for :func:`linf_epsilon`.
    """
    return hull_facets(sets.reshape(-1, sets.shape[-1]))


def _hull_vertices(points: np.ndarray) -> np.ndarray:
    """The vertices of conv(points) (points containing the origin), in their linear span."""
    points = np.unique(np.round(points, 12), axis=0)
    rank, basis = span_basis(points)
    if rank == 0:
        return points[:1]
    coords = points @ basis.T
    if rank == 1:
        return points[[int(np.argmin(coords[:, 0])), int(np.argmax(coords[:, 0]))]]
    if len(points) <= rank + 1:
        return points
    hull = qhull(coords)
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
    return full_hull_epsilon(total)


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


def _separated(W: np.ndarray) -> bool:
    r"""Whether a unit direction has every wrench at least :data:`SEPARATION` behind it.

    Then :math:`u \cdot W^T \lambda \le -` SEPARATION for every convex combination, so no
    combination cancels within the linear program's feasibility tolerance (1e-7): its answer
    is 0 (no closure) and it need not run. Tried: -+ each axis and minus the wrenches'
    mean (on the checks of the 22 canonical postures these find 46 of the 60 separated
    sets 512 more random directions find).
    """
    if np.min(W.max(axis=0)) <= -SEPARATION or np.max(W.min(axis=0)) >= SEPARATION:
        return True  # an axis
    mean = W.mean(axis=0)
    length = float(np.linalg.norm(mean))
    return bool(length > 0.0 and np.max(W @ (-mean / length)) <= -SEPARATION)


def positive_span_margin(wrenches: np.ndarray) -> float:
    r"""How strictly the origin lies inside the convex hull of ``wrenches`` (a linear program).

    .. math:: t^* = \max_{\lambda, t} t \quad \text{s.t.} \quad W^T \lambda = 0,\;
              \textstyle\sum_j \lambda_j = 1,\; \lambda_j \ge t .

    With the wrenches spanning the whole space, :math:`t^* > 0` exactly when the origin is
    strictly inside their hull (a strictly positive combination cancels), which is force
    closure. Solved as :math:`\lambda = \mu + t` with :math:`\mu, t \ge 0` (a negative
    :math:`t^*` is no closure either way): ``dim + 1`` equality rows instead of ``m`` more
    inequality rows, the same optimum (4x faster on the grasp checks' 100-300 primitives).

    Args:
        wrenches: Primitive wrenches, shape (m, 6).

    Returns:
        :math:`t^*` times ``m`` (1 when equal weights cancel), or 0 if the wrenches do not span
        the space or no strictly positive combination cancels.
    """
    W = np.asarray(wrenches, dtype=float)
    if W.ndim != 2 or len(W) <= W.shape[1] or span_basis(W)[0] < W.shape[1] or _separated(W):
        return 0.0
    m, dim = W.shape
    # variables (mu_1..m, t): maximise t; W^T mu + (W^T 1) t = 0, 1^T mu + m t = 1.
    cost = np.zeros(m + 1)
    cost[-1] = -1.0
    A_eq = np.vstack([np.hstack([W.T, W.sum(axis=0)[:, None]]), np.append(np.ones(m), m)])
    b_eq = np.append(np.zeros(dim), 1.0)
    result = linprog(cost, A_eq=A_eq, b_eq=b_eq, bounds=(0.0, None), method="highs")
    if result.status != 0:
        return 0.0
    margin = float(result.x[-1]) * m
    return margin if margin > CLOSURE_TOLERANCE else 0.0
