r"""The contact model: linearised friction cones and the primitive wrenches of a contact set.

Contact ``i`` at position :math:`p_i` with *outward* object normal :math:`n_i`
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

The keyword options of the model (``edges``, ``soft``, ``torsion``, ``center``,
``torque_scale``) are :class:`ContactOptions`, documented once at :func:`primitive_sets`; every
function of :mod:`cyjplan.grasp.quality` that takes contacts passes them on.
"""

from __future__ import annotations

import math
from typing import NamedTuple, TypedDict, Unpack

import numpy as np

from ..exceptions import InvalidInput

#: Default number of edges of the linearised friction cone.
DEFAULT_EDGES = 8
#: [design] Radius [m] of a soft pad's contact patch, for the default torsional friction.
PAD_PATCH_RADIUS = 0.005
#: Torsional friction of a Hertzian circular patch: gamma = HERTZ_TORSION * mu * radius.
HERTZ_TORSION = 3.0 * math.pi / 16.0


class ContactShape(TypedDict, total=False):
    """The contact model's keyword options but the torque scale (see :func:`primitive_sets`)."""

    edges: int
    soft: bool
    torsion: float | None
    center: np.ndarray | None


class ContactOptions(ContactShape, total=False):
    """Every keyword option of the contact model (see :func:`primitive_sets`)."""

    torque_scale: float | None


class Primitives(NamedTuple):
    """The primitive wrenches of a contact set, with the model's resolved numbers.

    Attributes:
        wrenches: Per contact, its primitives (unit normal force each), shape (n, k, 6):
            force [N], torque / torque_scale [N].
        torque_scale: The length [m] torques were divided by.
        torsion: The torsional friction coefficient gamma [m] (0 for point contacts).
        edges: The edges of each linearised friction cone.
        soft: Whether the contacts are soft-finger ones.
    """

    wrenches: np.ndarray
    torque_scale: float
    torsion: float
    edges: int
    soft: bool


def default_torsion(mu: float, patch_radius: float = PAD_PATCH_RADIUS) -> float:
    r"""Torsional friction coefficient :math:`\gamma = \tfrac{3\pi}{16}\mu a` [m].

    Args:
        mu: Coulomb friction coefficient.
        patch_radius: Contact patch radius :math:`a` [m].

    Returns:
        :math:`\gamma` [m]: the largest moment about the normal per newton of normal force.
    """
    return HERTZ_TORSION * float(mu) * float(patch_radius)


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


def center_point(center: np.ndarray | None) -> np.ndarray:
    """The point torques are taken about [m], checked: (3,), finite; None is the origin."""
    c = np.zeros(3) if center is None else np.asarray(center, dtype=float).reshape(-1)
    if c.shape != (3,) or not np.isfinite(c).all():
        raise InvalidInput(f"center must be a finite point (3,) [m], got {center!r}")
    return c


def primitive_sets(
    positions: np.ndarray,
    normals: np.ndarray,
    mu: float,
    *,
    edges: int = DEFAULT_EDGES,
    soft: bool = True,
    torsion: float | None = None,
    center: np.ndarray | None = None,
    torque_scale: float | None = None,
) -> Primitives:
    """Primitive wrenches per contact (unit normal force each), torques scaled.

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
        The :class:`Primitives`: wrenches of shape (n, k, 6) with ``k = edges (+ 2 if soft)``,
        or ``1 (+ 2)`` without friction.
    """
    p, n = _contacts(positions, normals)
    mu, edges, gamma = _model(mu, edges, soft, torsion)
    c = center_point(center)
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
    return Primitives(np.concatenate([forces, torques], axis=2), scale, gamma, edges, bool(soft))


def contact_wrenches(
    positions: np.ndarray, normals: np.ndarray, mu: float, **options: Unpack[ContactOptions]
) -> np.ndarray:
    """Primitive contact wrenches (unit normal force each), torques scaled, one row each.

    Arguments as :func:`primitive_sets`.

    Returns:
        Wrenches (force [N], torque / torque_scale [N]), shape (n k, 6); rows
        ``i k .. (i + 1) k - 1`` belong to contact ``i`` (``k = edges (+ 2 if soft)``, or
        ``1 (+ 2)`` without friction).
    """
    return primitive_sets(positions, normals, mu, **options).wrenches.reshape(-1, 6)


FACE_BAND = 2e-3
"""A point of a box's surface closer than this [m] to a second face's plane is on an edge
(:func:`box_face_normal`): the box's normal there is not determined."""


def box_face_normal(point: np.ndarray, half_size: np.ndarray,
                    band: float = FACE_BAND) -> np.ndarray | None:
    r"""Outward normal (box frame) of the box face ``point`` [m] lies on, or None.

    The face is the one whose plane the point is nearest (:math:`|h_i - |p_i||` smallest,
    ``half_size`` :math:`h` [m]). None where the point is not on the box's surface (no face
    plane within ``band`` [m], or beyond a face by more) or where a second face's plane is
    within ``band`` too: the point is on an edge or a corner, no single normal. A flat face
    against an object's edge or corner presses along the *face's* normal, whatever the
    object's faces there.
    """
    p = np.asarray(point, dtype=float)
    half = np.asarray(half_size, dtype=float)
    gaps = np.abs(half - np.abs(p))
    order = np.argsort(gaps)
    if gaps[order[0]] > band or np.any(np.abs(p) - half > band) or gaps[order[1]] < band:
        return None
    axis = int(order[0])
    normal = np.zeros(3)
    normal[axis] = 1.0 if p[axis] >= 0.0 else -1.0
    return normal


def box_contact_normal(point: np.ndarray, half_size: np.ndarray, implied: np.ndarray,
                       band: float = FACE_BAND) -> np.ndarray | None:
    r"""Outward normal (box frame) along which a box presses at ``point`` [m], or None.

    On a face, the face's normal (:func:`box_face_normal`). On an edge or a corner (the
    planes of the faces :math:`A` within ``band`` [m]), a rigid box can push only along its
    normal cone there, the non-negative combinations of those faces' outward normals
    :math:`s_i e_i` (:math:`s_i = \operatorname{sign} p_i`): the normal is the unit
    projection of ``implied`` (the box's outward normal the object's surface implies, box
    frame: minus the object's outward normal) onto that cone,
    :math:`\sum_{i \in A} \max(s_i m_i, 0)\, s_i e_i`; where it points away from the whole
    cone, the face of the cone it leans towards most. The object's own normal is kept
    inside the cone (a box edge on a smooth surface); outside it (the object's rim meeting
    the box's edge), the box's face over the rim does the pressing: in MuJoCo the palm's
    edge at a bread roll's top rim pushed 22 deg from its front face's normal, 55 deg from
    the rim's. None where the point is not on the box's surface.
    """
    p = np.asarray(point, dtype=float)
    half = np.asarray(half_size, dtype=float)
    gaps = np.abs(half - np.abs(p))
    active = np.flatnonzero(gaps < band)
    if len(active) == 0 or np.any(np.abs(p) - half > band):
        return None
    if len(active) == 1:
        return box_face_normal(p, half, band)
    m = np.asarray(implied, dtype=float)
    signs = np.where(p >= 0.0, 1.0, -1.0)
    normal = np.zeros(3)
    normal[active] = np.maximum(signs[active] * m[active], 0.0) * signs[active]
    length = float(np.linalg.norm(normal))
    if length < 1e-9:
        axis = active[int(np.argmax(signs[active] * m[active]))]
        normal[axis] = signs[axis]
        return normal
    return normal / length
