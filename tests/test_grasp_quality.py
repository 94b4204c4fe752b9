"""Grasp quality against analytic cases: force closure, Ferrari-Canny epsilon, resistance."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan.exceptions import InvalidInput
from cyjplan.grasp.contact_model import contact_wrenches, default_torsion, primitive_sets
from cyjplan.grasp.quality import (
    GraspQuality,
    ferrari_canny,
    force_closure,
    grasp_quality,
    gravity_wrench,
    resists_wrench,
    wrench_resistance,
)
from cyjplan.grasp.wrench_space import (
    hull_epsilon,
    linf_epsilon,
    minkowski_epsilon,
    positive_span_margin,
)

R = 0.03  # [m] sphere radius


def on_sphere(directions, radius=R):
    """Contacts on a sphere: positions and outward normals."""
    d = np.asarray(directions, dtype=float)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    return radius * d, d


def equator(n=3):
    a = 2 * np.pi * np.arange(n) / n
    return on_sphere(np.column_stack([np.cos(a), np.sin(a), np.zeros(n)]))


OCTAHEDRON = np.vstack([np.eye(3), -np.eye(3)])
ANTIPODAL = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])


def random_grasp(seed, n):
    return on_sphere(np.random.default_rng(seed).normal(size=(n, 3)))


# --- the primitive wrenches themselves ----------------------------------------------------------


def test_primitives_have_unit_normal_force_and_the_right_torque():
    p, n = random_grasp(0, 4)
    mu, edges, L = 0.4, 8, 0.05
    W = contact_wrenches(p, n, mu, edges=edges, soft=False, torque_scale=L)
    assert W.shape == (4 * edges, 6)
    for i in range(4):
        rows = W[i * edges:(i + 1) * edges]
        force = rows[:, :3]
        normal_part = force @ -n[i]
        assert np.allclose(normal_part, 1.0)
        tangential = force + np.outer(normal_part, n[i])
        assert np.allclose(np.linalg.norm(tangential, axis=1), mu)
        assert np.allclose(rows[:, 3:], np.cross(p[i], force) / L)


def test_soft_contacts_add_two_pure_torsions():
    p, n = on_sphere(ANTIPODAL)
    W = contact_wrenches(p, n, 0.5, edges=8, soft=True, torsion=0.002, torque_scale=R)
    assert W.shape == (2 * 10, 6)
    torsions = W[8:10]  # contact 0, after its 8 edges
    assert np.allclose(torsions[:, :3], -n[0])
    assert np.allclose(torsions[:, 3:], np.array([n[0], -n[0]]) * 0.002 / R)


def test_default_torsion_is_hertzian():
    assert default_torsion(0.5) == pytest.approx(3 * math.pi / 16 * 0.5 * 0.005)
    q = grasp_quality(*on_sphere(ANTIPODAL), 0.5, torque_scale=R)
    assert q.torsion == pytest.approx(default_torsion(0.5))
    assert grasp_quality(*on_sphere(ANTIPODAL), 0.5, torque_scale=R, soft=False).torsion == 0


# --- force closure: what is and is not --------------------------------------------------------


def test_three_frictionless_equatorial_contacts_do_not_close():
    # All normals pass through the centre: no torque at all, and no force along z.
    p, n = equator(3)
    assert not force_closure(p, n, 0.0)
    assert ferrari_canny(p, n, 0.0, torque_scale=R) == (0.0, 0.0)


def test_three_equatorial_contacts_with_friction_close():
    # In-plane forces: the three normals at 120 deg positively span the plane. Out of plane:
    # each contact can push along +-z by friction (any mu > 0 with a squeeze), and three
    # non-collinear z-forces produce any f_z, tau_x, tau_y. Torque about z: equal tangential
    # forces at 120 deg cancel as forces and add as torque. So force closure for any mu > 0,
    # point contacts suffice.
    p, n = equator(3)
    for mu in (0.05, 0.5):
        assert force_closure(p, n, mu, soft=False)
        q = grasp_quality(p, n, mu, torque_scale=R, soft=False)
        assert q.force_closure and q.epsilon_l1 > 0 and q.epsilon_linf >= q.epsilon_l1


def test_two_antipodal_point_contacts_cannot_resist_torque_about_their_axis():
    p, n = on_sphere(ANTIPODAL)
    assert not force_closure(p, n, 0.5, soft=False)
    assert ferrari_canny(p, n, 0.5, torque_scale=R, soft=False) == (0.0, 0.0)
    twist = np.array([0, 0, 0, 0.01, 0, 0])  # 0.01 N m about the contact axis
    tilt = np.array([0, 0, 0, 0, 0.01, 0])  # about a perpendicular axis: friction pair
    assert not resists_wrench(p, n, 0.5, twist, soft=False)
    assert resists_wrench(p, n, 0.5, tilt, soft=False)


def test_two_antipodal_soft_contacts_close():
    p, n = on_sphere(ANTIPODAL)
    assert force_closure(p, n, 0.5, soft=True)
    twist = np.array([0, 0, 0, 0.01, 0, 0])
    result = resists_wrench(p, n, 0.5, twist, soft=True, torsion=0.002)
    # Torsion gamma f_n per contact: two contacts need a squeeze of tau / gamma in total.
    assert result and result.normal_force == pytest.approx(0.01 / 0.002, rel=1e-6)


@pytest.mark.parametrize("mu, torsion", [(0.5, 0.005), (1.0, 0.001), (0.3, 0.02)])
def test_antipodal_soft_epsilon_in_closed_form(mu, torsion):
    # Contacts at +-R e_x, 4 cone edges along +-e_y, +-e_z, torque scale L = R, g = gamma / L.
    # In the orthonormal coordinates (f_x, (f_y + t_z)/sqrt2, (f_y - t_z)/sqrt2,
    # (f_z + t_y)/sqrt2, (f_z - t_y)/sqrt2, t_x) the primitives are, with s = sqrt2 mu:
    #   contact at +R: (-1, +-s e_1), (-1, +-s e_4), (-1, +-g e_5)
    #   contact at -R: (+1, +-s e_2), (+1, +-s e_3), (+1, +-g e_5)
    # Support function: a = max(s|u1|, s|u4|, g|u5|) - u0, b = max(s|u2|, s|u3|, g|u5|) + u0.
    # L1 space: h = max(a, b); minimising over the unit sphere (the norm is convex in the
    # split u0, so the optimum is at an end of its range):
    #   eps_L1 = 1 / sqrt(max(4/s^2 + 1/g^2, 1 + 8/s^2)).
    # L-inf space (Minkowski sum with 0): h = max(0, a) + max(0, b), likewise
    #   eps_Linf = 1 / sqrt(max(1 + 2/s^2, 1/4 + 1/s^2 + 1/(4 g^2))).
    s2 = 2 * mu**2
    g = torsion / R
    l1 = 1 / math.sqrt(max(4 / s2 + 1 / g**2, 1 + 8 / s2))
    linf = 1 / math.sqrt(max(1 + 2 / s2, 0.25 + 1 / s2 + 0.25 / g**2))
    p, n = on_sphere(ANTIPODAL)
    eps = ferrari_canny(p, n, mu, torque_scale=R, edges=4, soft=True, torsion=torsion)
    assert eps.l1 == pytest.approx(l1, abs=1e-6)
    assert eps.linf == pytest.approx(linf, abs=1e-6)


def test_a_single_contact_never_closes():
    p, n = on_sphere([[0.0, 0.0, 1.0]])
    for soft in (False, True):
        assert not force_closure(p, n, 1.0, soft=soft)
        q = grasp_quality(p, n, 1.0, torque_scale=R, soft=soft)
        assert not q.force_closure and q.epsilon_l1 == 0 and q.epsilon_linf == 0


def test_no_contacts_at_all():
    empty = np.zeros((0, 3))
    assert contact_wrenches(empty, empty, 0.5).shape == (0, 6)
    assert not force_closure(empty, empty, 0.5)
    assert ferrari_canny(empty, empty, 0.5, torque_scale=R) == (0.0, 0.0)


def test_octahedral_contacts_on_a_sphere():
    # Frictionless: the six normals pass through the centre, so no torque (rank 3).
    p, n = on_sphere(OCTAHEDRON)
    assert np.linalg.matrix_rank(contact_wrenches(p, n, 0.0)) == 3
    assert not force_closure(p, n, 0.0)
    # With friction, tangential forces at the six poles give every torque.
    assert force_closure(p, n, 0.3, soft=False)


def test_coplanar_wrenches_do_not_crash_qhull():
    # Every contact on the top of a box pushing down: the wrenches span less than 6-D.
    p = np.array([[x, y, 0.01] for x in (-0.02, 0.02) for y in (-0.01, 0.01)])
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    assert not force_closure(p, n, 0.5, soft=False)
    assert hull_epsilon(contact_wrenches(p, n, 0.5, soft=False)) == 0.0
    assert grasp_quality(p, n, 0.5, torque_scale=R).epsilon_l1 == 0.0


def test_box_squeezed_between_two_pads_on_opposite_faces():
    # Two soft pads on the +-x faces of a box, off the centre line by the same 5 mm: the
    # antipodal pair still closes, and point contacts still cannot twist about x.
    p = np.array([[0.02, 0.005, 0.0], [-0.02, 0.005, 0.0]])
    n = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    assert force_closure(p, n, 0.6, soft=True)
    assert not force_closure(p, n, 0.6, soft=False)


# --- invariances and bounds ---------------------------------------------------------------------


def test_translating_the_grasp_with_its_centre_changes_nothing():
    p, n = random_grasp(3, 5)
    shift = np.array([0.3, -0.2, 0.1])
    a = ferrari_canny(p, n, 0.5, torque_scale=R)
    b = ferrari_canny(p + shift, n, 0.5, torque_scale=R, center=shift)
    assert a.l1 > 0
    assert b.l1 == pytest.approx(a.l1, abs=1e-9) and b.linf == pytest.approx(a.linf, abs=1e-9)


def test_more_friction_never_lowers_epsilon():
    p, n = random_grasp(4, 4)
    previous = 0.0
    for mu in (0.1, 0.2, 0.4, 0.8, 1.2):
        eps = ferrari_canny(p, n, mu, torque_scale=R, soft=False).l1
        assert eps >= previous - 1e-12
        previous = eps
    assert previous > 0


def test_linf_search_matches_the_exact_minkowski_sum():
    checked = 0
    for seed in range(12):
        p, n = random_grasp(100 + seed, 3)
        sets = primitive_sets(p, n, 0.8, edges=4, soft=False, torque_scale=R).wrenches
        if hull_epsilon(sets.reshape(-1, 6)) == 0:
            continue
        eps = ferrari_canny(p, n, 0.8, torque_scale=R, edges=4, soft=False)
        assert eps.linf == pytest.approx(minkowski_epsilon(sets), abs=1e-7)
        checked += 1
    assert checked >= 3


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(2, 6),
    mu=st.sampled_from([0.0, 0.3, 0.7]),
    soft=st.booleans(),
)
def test_epsilon_is_the_largest_inscribed_ball(seed, n, mu, soft):
    p, normals = random_grasp(seed, n)
    sets = primitive_sets(p, normals, mu, edges=8, soft=soft, torque_scale=R).wrenches
    W = sets.reshape(-1, 6)
    eps = hull_epsilon(W)
    # Closure by hull and by linear program agree.
    assert (eps > 0) == (positive_span_margin(W) > 0) == force_closure(p, normals, mu, soft=soft)
    if eps == 0:
        return
    # The ball of radius eps lies in the hull: every direction's support is at least eps.
    u = np.random.default_rng(seed).normal(size=(2000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    assert (u @ W.T).max(axis=1).min() >= eps - 1e-9
    # The L-inf space contains the L1 space and lies inside n times it.
    linf = linf_epsilon(sets)
    assert eps - 1e-9 <= linf <= n * eps + 1e-9


# --- resisting one wrench: platform and hook grasps -------------------------------------------


def _platform(half=0.02, height=0.01):
    """Four pads under a box's bottom face (outward normal -z), pushing it up."""
    p = np.array([[x, y, -height] for x in (-half, half) for y in (-half, half)])
    return p, np.tile([0.0, 0.0, -1.0], (4, 1))


def test_platform_holds_the_weight_with_exactly_m_g():
    p, n = _platform()
    weight = gravity_wrench(0.2)  # 0.2 kg, gravity -z, acting at the origin (COM)
    result = resists_wrench(p, n, 0.5, weight, soft=False)
    assert result.resisted
    assert result.normal_force == pytest.approx(0.2 * 9.80665, rel=1e-9)  # every primitive: 1 N
    assert result.margin == pytest.approx(1.0, rel=1e-9)
    assert result.coefficients.shape == (4 * 8,) and (result.coefficients >= 0).all()


def test_platform_tips_when_the_weight_acts_outside_the_support():
    p, n = _platform(half=0.02)
    inside = gravity_wrench(0.2, point=[0.015, 0.0, 0.0])
    outside = gravity_wrench(0.2, point=[0.025, 0.0, 0.0])
    assert resists_wrench(p, n, 0.5, inside, soft=False)
    assert not resists_wrench(p, n, 0.5, outside, soft=False)


def test_a_tilted_load_is_held_only_inside_the_friction_cone():
    p, n = _platform()
    mu, edges = 0.5, 8
    inscribed = mu * math.cos(math.pi / edges)  # the 8-edge pyramid's inscribed cone
    for slope, held in ((0.9 * inscribed, True), (1.1 * mu, False)):
        down = np.array([slope, 0.3 * slope, -1.0])
        down[:2] *= slope / np.linalg.norm(down[:2])
        result = resists_wrench(p, n, mu, gravity_wrench(0.1, down), edges=edges, soft=False)
        assert bool(result) is held


def test_hook_under_a_handle_holds_a_hanging_mug():
    # Two finger pads under a horizontal bar (outward normal -z), 20 mm apart along the bar,
    # the mug's weight hanging 40 mm below the bar on its midpoint.
    p = np.array([[-0.01, 0.0, 0.04], [0.01, 0.0, 0.04]])
    n = np.tile([0.0, 0.0, -1.0], (2, 1))
    assert resists_wrench(p, n, 0.5, gravity_wrench(0.35), soft=True)
    assert not resists_wrench(p, n, 0.5, gravity_wrench(0.35, down=[0.0, 0.0, 1.0]))


def test_wrench_resistance_on_primitive_wrenches():
    p, n = on_sphere(ANTIPODAL)
    W = contact_wrenches(p, n, 0.5, soft=False, torque_scale=R)
    squeeze = wrench_resistance(W, np.zeros(6))
    assert squeeze.resisted and squeeze.normal_force == 0 and squeeze.margin == math.inf
    push = wrench_resistance(W, np.array([1.0, 0, 0, 0, 0, 0]))  # 1 N along +x
    assert push.resisted and push.normal_force == pytest.approx(1.0)
    assert not wrench_resistance(np.zeros((0, 6)), np.ones(6))


# --- results and bad input ------------------------------------------------------------------------


def test_grasp_quality_records_its_model():
    p, n = equator(3)
    q = grasp_quality(p, n, 0.5, torque_scale=0.04, edges=6, soft=False, linf=False)
    assert isinstance(q, GraspQuality)
    assert (q.mu, q.edges, q.soft, q.torque_scale, q.torsion) == (0.5, 6, False, 0.04, 0.0)
    assert q.epsilon_linf is None and q.force_closure
    with pytest.raises(AttributeError):
        q.mu = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(positions=np.zeros((2, 3)), normals=np.ones((3, 3))),
        dict(normals=np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])),
        dict(positions=np.full((2, 3), np.nan)),
        dict(mu=-0.1),
        dict(mu=0.5, edges=2),
        dict(torque_scale=0.0),
        dict(torsion=-1.0),
        dict(center=[0.0, 0.0]),
    ],
)
def test_bad_input_raises(kwargs):
    args = dict(positions=ANTIPODAL * R, normals=ANTIPODAL, mu=0.5)
    args.update(kwargs)
    with pytest.raises(InvalidInput):
        contact_wrenches(**args)
