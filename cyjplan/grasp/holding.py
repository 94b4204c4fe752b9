r"""Can the tendons hold the object? Contact forces and tendon tensions against gravity.

For a gravity direction :math:`d` and mass :math:`m`, the unknowns are the coefficients
:math:`\lambda \ge 0` of the contacts' primitive wrenches (:mod:`cyjplan.grasp.quality`:
unit normal force each, inside the friction cones narrowed by the error a contact normal
may have, at most :data:`NORMAL_ERROR`, soft-finger torsion included) and the 32
tendon tensions :math:`t` within their actuators' limits in the hold
(:func:`~cyjplan.tendons.held.held_tension_limits`: a motor's channel limit, an SMA's force
latched at the contraction the posture takes up):

.. math::

    W \lambda + m\, w_g(d) = 0, \qquad
    R^T t = \tau_s - \sum_k \lambda_k J_{c(k)}^T \phi_k - \tau_f, \quad |\tau_f| \le f

(object equilibrium; hand equilibrium with the object pushing back on the links,
:mod:`cyjplan.tendons.allocation`'s convention :math:`-R^T t + \tau + \tau_s = 0`; a joint
resting on a range limit, or within :data:`STOP_REACH` of it, adds the limit's reaction,
which only pushes away from it; :math:`\tau_f` is the held joints' dry friction,
:func:`~cyjplan.tendons.held.held_friction`), where
:math:`\phi_k` is primitive :math:`k`'s force and torsional moment on the object in the palm
frame and :math:`J_{c(k)}` the Jacobian of the link touching there. Palm contacts load the
wrist, not the tendons. :func:`max_object_mass` maximises :math:`m` (a linear program per
direction); :func:`holding_allocation` finds least-squares tensions for a given mass (a QP),
counting on the friction and on the stops a joint only reaches under load where the tendons
cannot hold without them (so the tensions a grasp squeezes with do not lean on them).
:func:`weakest_direction` says, from the LP's duals, which joints and limits bind.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import qpsolvers

from ..hand import Hand
from ..model.spec import Box
from ..tendons.channels import spring_torques
from ..tendons.held import held_friction, held_tension_limits
from ..tendons.linprog import linprog
from .contact_model import box_contact_normal
from .hand_load import hand_load as contact_hand_load
from .quality import STANDARD_GRAVITY, contact_wrenches
from .weakness import joint_reason

LIMIT_CONTACT = 2e-3  # [rad] a joint this close to a range limit rests on its stop

STOP_REACH = math.radians(1.0)
"""A joint planned this close [rad] to a range limit reaches its stop under a load that pushes
it there. 1 deg is the worst plan-vs-MuJoCo final joint error over the canonical set: a plan
cannot tell a joint this close from one on its stop, and a load pushing it that way moves it
there, a change smaller than the execution's own error (on the real set, a thumb MCP planned
0.34 deg off its stop held a 100 g cube in MuJoCo whose holding LP, without the stop, gave
0.08 kg). 2 deg would be too far: ab/ad joints 2 deg off their stops made a ring's power disk
hold 0.94 kg in the LP, and it fell in MuJoCo."""

NORMAL_ERROR = math.radians(10.0)
"""How far [rad] the normal at which the executed hand meets the object may be from the
planned one, at most. The holding programs count on friction only within a cone narrowed by
an object's own error (:func:`~cyjplan.grasp.object_parts.collided_normal_error`, capped at
this; this angle itself where the object is not known; :func:`holding_friction`): in MuJoCo
at the end of the closing, the contacts of real
meshes sat 1-15 deg (median per grasp) from their planned normals (rounded edges, the
digits a few degrees short of their plan), and grasps whose weight hung on friction at the
edge of the full cone did not lift their object at all."""

#: The six test directions of gravity (object frame), as DexGraspNet's simulation test.
DIRECTIONS = tuple(tuple(float(v) for v in row) for row in np.vstack([np.eye(3), -np.eye(3)]))


@dataclass(frozen=True)
class ContactSet:
    """Contacts of a grasp, in the object frame, with the links that make them."""

    positions: np.ndarray  # (n, 3) [m]
    normals: np.ndarray  # (n, 3) outward object normals
    links: tuple[str, ...]


@dataclass(frozen=True)
class HoldingAllocation:
    """Tendon tensions holding the object's weight, one row per gravity direction.

    Attributes:
        directions: Gravity directions tested (object frame, unit).
        mass: The mass held [kg].
        feasible: Per direction, whether tensions within limits hold it.
        tensions: (directions, 32) tensions [N] in ``hand.channels`` order (NaN where
            infeasible).
        utilization: Largest tension / limit over channels and feasible directions.
        weakest: Where the grasp is weakest, in words (:func:`weakest_direction`; empty
            when every direction holds, or not known: a grasp read from a file).
    """

    directions: tuple[tuple[float, float, float], ...]
    mass: float
    feasible: tuple[bool, ...]
    tensions: np.ndarray
    utilization: float
    weakest: str = ""

    @property
    def all_feasible(self) -> bool:
        """Whether every direction is held."""
        return all(self.feasible)


def holding_friction(mu: float, normal_error: float = NORMAL_ERROR) -> float:
    r"""The friction coefficient the holding programs count on: :math:`\tan(\arctan\mu - \delta)`.

    The friction cone of half-angle :math:`\arctan\mu` narrowed by the normal's error
    :math:`\delta` [rad] (:data:`NORMAL_ERROR`): a force inside the narrowed cone about the
    planned normal stays inside the full cone about any normal within :math:`\delta` of it.
    0 (frictionless) when the error takes the whole cone.
    """
    return math.tan(max(math.atan(mu) - normal_error, 0.0))


def box_link_normals(hand: Hand, object_pose: pin.SE3, contacts: ContactSet) -> np.ndarray:
    """The contacts' outward object normals, a box link's (the palm's) taken from its face.

    Where a flat link face touches the object, it presses along the face's normal
    (:func:`~cyjplan.grasp.contact_model.box_face_normal`), which is not the normal of the
    object's nearest face where the face lies on an edge or a corner of the object (the
    mesh's nearest face is then either side of the edge). On the box's edges, the object's
    normal projected onto the box's cone; others keep it. Needs ``hand.data``'s frames at the
    grasp posture (``pin.updateFramePlacements``). Object frame, unit vectors.
    """
    normals = np.array(contacts.normals, dtype=float).reshape(-1, 3)
    boxes = {link.name: link.shape for link in hand.spec.links if isinstance(link.shape, Box)}
    for i, name in enumerate(contacts.links):
        box = boxes.get(name)
        if box is None:
            continue
        placement = hand.data.oMf[hand.frame_id(name)] * pin.SE3(np.eye(3), np.array(box.center))
        local = placement.actInv(object_pose.act(np.asarray(contacts.positions[i], dtype=float)))
        implied = -(placement.rotation.T @ (object_pose.rotation @ normals[i]))
        face = box_contact_normal(local, 0.5 * np.array(box.size), implied)
        if face is not None:
            normals[i] = -(object_pose.rotation.T @ (placement.rotation @ face))
    return normals


class Statics:
    """The linear maps shared by the LP and the QP for one grasp (build once, pass to both).

    ``mu`` is the Coulomb coefficient; the maps count on :func:`holding_friction` of it,
    narrowed by ``normal_error`` [rad] (the object's, :func:`~cyjplan.grasp.object_parts.
    collided_normal_error`, where the caller knows the object; else :data:`NORMAL_ERROR`).
    """

    def __init__(self, hand: Hand, q, object_pose: pin.SE3, contacts: ContactSet, mu, scale,
                 normal_error: float = NORMAL_ERROR):
        self.scale = scale
        self.q = np.array(q, dtype=float)
        self.mu = holding_friction(float(mu), normal_error)
        pin.computeJointJacobians(hand.model, hand.data, q)
        pin.updateFramePlacements(hand.model, hand.data)
        self.normals = box_link_normals(hand, object_pose, contacts)
        W = contact_wrenches(
            contacts.positions, self.normals, self.mu, torque_scale=scale, soft=True
        )
        self.W = W.T  # (6, k)
        nv = hand.nv
        hand_load = contact_hand_load(hand, object_pose, contacts.positions, contacts.links,
                                      W, scale)
        self.hand_load = hand_load  # tau per unit lambda (the hand pushes the object)
        self.links = tuple(contacts.links)
        self.R = hand.moment_arms(q)  # (32, nv)
        self.spring = hand.coupling_matrix.T @ spring_torques(hand.joint_angles(q))  # (nv,)
        # Joints resting on (or within STOP_REACH of) a range limit: the stop pushes back
        # (one column each, >= 0); ``on_stop`` marks those within LIMIT_CONTACT
        lower, upper = q - hand.lower, hand.upper - q
        near = [(i, 1.0, lower[i]) for i in np.flatnonzero(lower <= STOP_REACH)]
        near += [(i, -1.0, upper[i]) for i in np.flatnonzero(upper <= STOP_REACH)]
        self.stops = np.array([sign * np.eye(nv)[:, i] for i, sign, _ in near]).T.reshape(nv, -1)
        self.on_stop = np.array([gap <= LIMIT_CONTACT for _, _, gap in near], dtype=bool)
        # [N m] the joints' dry friction, either way
        self.friction = held_friction(hand.actuation)
        # The hold's limits: SMAs keep only what their latched contraction at q gives.
        self.t_max = held_tension_limits(hand.actuation, q)
        self.t_min = np.minimum([c.min_tension for c in hand.channels], self.t_max)
        # Sizes of the unknowns: primitive coefficients, tensions, stop reactions.
        self.n_lambda, self.n_tensions, self.n_stops = len(W), len(self.t_min), self.stops.shape[1]

    def gravity(self, direction) -> np.ndarray:
        """Unit-mass gravity wrench on the object (force, torque / scale), object frame."""
        force = STANDARD_GRAVITY * np.asarray(direction, dtype=float)
        return np.concatenate([force, np.zeros(3)])


def direction_masses(
    hand: Hand,
    q: np.ndarray,
    object_pose: pin.SE3,
    contacts: ContactSet,
    mu: float,
    torque_scale: float,
    directions: Sequence[Sequence[float]] = DIRECTIONS,
    statics: Statics | None = None,
    reserves: bool = True,
) -> list[float]:
    """Largest mass [kg] the grasp holds in each gravity direction (an LP each, <= 50 kg).

    0 where no mass can be held (the LP is infeasible), NaN where the LP did not finish.
    ``statics``: the grasp's :class:`Statics` if already built (same arguments).
    ``reserves``: count the joints' dry friction and the stops within :data:`STOP_REACH`
    (else only the tendons, the springs and the stops joints rest on).
    """
    if len(contacts.links) == 0:
        return [0.0] * len(directions)
    s = statics or Statics(hand, q, object_pose, contacts, mu, torque_scale)
    return [_held_mass(hand, s, direction, reserves) for direction in directions]


def holding_masses(hand: Hand, statics: Statics, needed: float,
                   directions: Sequence[Sequence[float]] = DIRECTIONS) -> list[float]:
    """:func:`direction_masses` [kg] with the reserves counted only where they are needed.

    Per direction, what the tendons hold on their own where that reaches ``needed`` [kg] (the
    object's mass), else what they hold with the reserves (dry friction, stops within
    reach): a grasp the tendons hold is ranked by what they hold, as
    :func:`holding_allocation` gives its tensions without the reserves. ``statics``: the
    grasp's :class:`Statics`; 0 in every direction without contacts.
    """
    if statics.n_lambda == 0:
        return [0.0] * len(directions)
    out = []
    for direction in directions:
        own = _held_mass(hand, statics, direction, reserves=False)
        out.append(own if own >= needed else _held_mass(hand, statics, direction, True))
    return out


def _held_mass(hand: Hand, s: Statics, direction, reserves: bool) -> float:
    """The optimum of :func:`_mass_program` [kg]: 0 if proven infeasible, NaN if unsolved."""
    result = _mass_program(hand, s, direction, reserves)
    if result.status == 0:
        return float(result.x[-1])
    return 0.0 if result.status == 2 else math.nan  # 2: proven infeasible


def _held_columns(s: Statics, reserves: bool) -> tuple[np.ndarray, np.ndarray]:
    """The stop columns and the indices of the coordinates with friction the programs count."""
    if reserves:
        return s.stops, np.flatnonzero(s.friction > 0.0)
    return s.stops[:, s.on_stop], np.zeros(0, dtype=int)


def _mass_program(hand: Hand, s: Statics, direction, reserves: bool = True):
    """The LP of :func:`direction_masses` for one direction, solved (scipy's result)."""
    k, n_t = s.n_lambda, s.n_tensions
    stops, slips = _held_columns(s, reserves)
    # x = (lambda, t, stop reactions, joint friction, m); maximise m
    A_eq = np.block([
        [s.W, np.zeros((6, n_t + stops.shape[1] + len(slips))), s.gravity(direction)[:, None]],
        [s.hand_load, s.R.T, -stops, np.eye(hand.nv)[:, slips], np.zeros((hand.nv, 1))],
    ])
    cost = np.zeros(A_eq.shape[1])
    cost[-1] = -1.0
    b_eq = np.concatenate([np.zeros(6), s.spring])
    bounds = (
        [(0.0, None)] * k + list(zip(s.t_min, s.t_max, strict=True))
        + [(0.0, None)] * stops.shape[1] + [(-f, f) for f in s.friction[slips]] + [(0.0, 50.0)]
    )
    return linprog(cost, A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs")


def _axis_name(direction) -> str:
    d = np.asarray(direction, dtype=float)
    i = int(np.argmax(np.abs(d)))
    if abs(abs(d[i]) - 1.0) < 1e-9:
        return f"{'+-'[int(d[i] < 0)]}{'xyz'[i]}"
    return "(" + ", ".join(f"{v:+.2f}" for v in d) + ")"


def weakest_direction(hand: Hand, statics: Statics, directions, masses) -> str:
    r"""Where a grasp is weakest, in words: the direction, the joints and the limits that bind.

    The gravity direction holding the least mass; there, from the duals of its LP
    (:func:`direction_masses`): the coordinates whose torque balance limits the mass most,
    with the way a torque would have to turn them to hold more and how much more mass
    [kg] a 1 N m torque that way would hold (:math:`\partial m / \partial \tau`), and the
    channels whose tension limit binds (raising it would hold more), each with its limit
    [N] and, for an SMA, what sets it (a cold extensor, a latched take-up [mm]).

    ``masses``: :func:`direction_masses` of ``directions`` (same ``statics``).
    """
    held = np.nan_to_num(np.asarray(masses, dtype=float), nan=np.inf)
    i = int(np.argmin(held))
    where = f"weakest with gravity along {_axis_name(directions[i])} (object frame)"
    result = _mass_program(hand, statics, directions[i])
    if result.status != 0:
        return f"{where}: no tensions within limits balance the contacts and the springs"
    parts = [part for part in (_binding_joints(hand, result, statics), _binding_channels(
        hand, statics, result)) if part]
    if not parts:
        return f"{where}: the contact forces, not a tension limit (friction cones, stops)"
    return f"{where}: " + "; ".join(parts)


BINDING = 0.25
"""A coordinate or a channel is named when its dual is at least this fraction of the largest."""


def _binding_joints(hand: Hand, result, statics: Statics) -> str:
    """The coordinates of :func:`weakest_direction`, from the LP's joint-row duals."""
    gain = -np.asarray(result.eqlin.marginals[6:], dtype=float)  # dm/dtau [kg / N m]
    top = float(np.max(np.abs(gain), initial=0.0))
    if top <= 1e-9:
        return ""
    order = [j for j in np.argsort(-np.abs(gain)) if abs(gain[j]) >= BINDING * top][:3]
    why = [joint_reason(hand, statics, result.x, j, np.sign(gain[j])) for j in order]
    words = [f"{hand.q_names[j]} (a torque toward {'larger' if gain[j] > 0 else 'smaller'} "
             f"angles: {abs(gain[j]):.2g} kg per N m{': ' + w if w else ''})"
             for j, w in zip(order, why, strict=True)]
    return "limited at " + ", ".join(words)


def _binding_channels(hand: Hand, statics: Statics, result) -> str:
    """The channels of :func:`weakest_direction` whose upper bound's dual is not zero."""
    k, n_t = statics.n_lambda, statics.n_tensions
    gain = -np.asarray(result.upper.marginals[k : k + n_t], dtype=float)  # dm/dt_max [kg/N]
    top = float(np.max(gain, initial=0.0))
    if top <= 1e-12:
        return ""
    take_up = hand.actuation.slack(np.asarray(statics.q))
    words = []
    for c in np.flatnonzero(gain >= BINDING * top):
        channel, limit = hand.channels[c], float(statics.t_max[c])
        why = ""
        if channel.kind != "motor":
            why = (", a cold extensor" if limit == 0.0 else
                   f", SMA latched at {take_up[c] * 1e3:.2f} mm take-up")
        words.append(f"{channel.name} ({limit:.1f} N{why})")
    return "tension limits binding: " + ", ".join(words)


def max_object_mass(
    hand: Hand,
    q: np.ndarray,
    object_pose: pin.SE3,
    contacts: ContactSet,
    mu: float,
    torque_scale: float,
    directions: Sequence[Sequence[float]] = DIRECTIONS,
    statics: Statics | None = None,
    reserves: bool = True,
) -> float:
    """Largest mass [kg] the grasp holds in every given gravity direction (LP per direction).

    ``statics``: the grasp's :class:`Statics` if already built (same arguments).
    ``reserves``: as in :func:`direction_masses`.
    """
    if len(contacts.links) == 0:
        return 0.0
    masses = direction_masses(hand, q, object_pose, contacts, mu, torque_scale, directions,
                              statics, reserves)
    return float(min(np.nan_to_num(masses, nan=0.0)))


def _checked(x, A, b, lb, ub) -> np.ndarray | None:
    """``x`` if it solves ``A x = b`` (1e-6) within the bounds (1e-7), else None."""
    if x is None:
        return None
    x = np.asarray(x, dtype=float)
    ok = np.linalg.norm(A @ x - b) < 1e-6 and np.all(x >= lb - 1e-7) and np.all(x <= ub + 1e-7)
    return x if ok else None


def _least_tensions(s: Statics, mass: float, direction, solver: str, reserves: bool
                    ) -> np.ndarray | None:
    """``(lambda, t, stops, friction)`` of least squared tensions holding ``mass`` [kg], or None.

    ``reserves``: count the joints' dry friction and the stops a joint only reaches under load
    (:data:`STOP_REACH`); without, only the stops joints rest on.
    """
    stops, slips = _held_columns(s, reserves)
    friction, nf = s.friction[slips], len(slips)
    k, n_t, n_s = s.n_lambda, s.n_tensions, stops.shape[1]
    P = np.diag(np.concatenate([np.full(k, 1e-4), np.full(n_t, 1.0), np.full(n_s + nf, 1e-4)]))
    A = np.block([[s.W, np.zeros((6, n_t + n_s + nf))],
                  [s.hand_load, s.R.T, -stops, np.eye(len(s.spring))[:, slips]]])
    b = np.concatenate([-mass * s.gravity(direction), s.spring])
    lb = np.concatenate([np.zeros(k), s.t_min, np.zeros(n_s), -friction])
    ub = np.concatenate([np.full(k, 1e3), s.t_max, np.full(n_s, 1e3), friction])
    problem = qpsolvers.Problem(P, np.zeros(len(lb)), A=A, b=b, lb=lb, ub=ub)
    x = _checked(qpsolvers.solve_problem(problem, solver=solver).x, A, b, lb, ub)
    if x is None:  # the active-set QP can stall on this degenerate a problem: an LP
        result = linprog(
            np.concatenate([np.zeros(k), np.ones(n_t), np.zeros(n_s + nf)]), A_eq=A, b_eq=b,
            bounds=list(zip(lb, ub, strict=True)), method="highs",
        )
        x = _checked(result.x if result.status == 0 else None, A, b, lb, ub)
    return x


def holding_allocation(
    hand: Hand,
    q: np.ndarray,
    object_pose: pin.SE3,
    contacts: ContactSet,
    mu: float,
    torque_scale: float,
    mass: float,
    directions: Sequence[Sequence[float]] = DIRECTIONS,
    solver: str = "daqp",
    statics: Statics | None = None,
    hopeless: Sequence[bool] | None = None,
) -> HoldingAllocation:
    """Least-squares tensions [N] holding ``mass`` [kg] in each gravity direction (a QP).

    Where the QP solver fails, the least total tension of an LP is used instead; a direction
    is feasible only with tensions that satisfy the statics and the limits. ``statics``: the
    grasp's :class:`Statics` if already built (same arguments). ``hopeless``: per direction,
    whether it is known infeasible (:func:`direction_masses` below the mass: that LP has
    looser bounds, so no tensions exist); those directions are not solved.
    """
    s = statics or Statics(hand, q, object_pose, contacts, mu, torque_scale)
    k, n_t = s.n_lambda, s.n_tensions
    feasible, rows = [], []
    for i, direction in enumerate(directions):
        x = None
        if hopeless is None or not hopeless[i]:
            # the tendons and the stops joints rest on where they can; the reserves (dry
            # friction, stops reached under load) only where they cannot
            x = _least_tensions(s, mass, direction, solver, reserves=False)
            if x is None:
                x = _least_tensions(s, mass, direction, solver, reserves=True)
        feasible.append(x is not None)
        rows.append(x[k : k + n_t] if x is not None else np.full(n_t, np.nan))
    tensions = np.array(rows)
    held = tensions[np.array(feasible)] if any(feasible) else np.zeros((0, n_t))
    ratio = np.divide(held, s.t_max, out=np.zeros_like(held), where=s.t_max > 0.0)
    utilization = float(np.max(ratio, initial=0.0)) if len(held) else float("inf")
    tensions.flags.writeable = False
    return HoldingAllocation(
        tuple((float(d[0]), float(d[1]), float(d[2])) for d in directions),
        float(mass),
        tuple(feasible),
        tensions,
        utilization,
    )
