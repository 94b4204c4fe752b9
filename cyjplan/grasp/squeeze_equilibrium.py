r"""Where the squeeze leaves the object and the digits: a quasi-static equilibrium.

Once the digits have closed onto the object (:func:`~cyjplan.grasp.closing_contacts.
close_digits`, the object held where planned), the flexors go on pulling and the object is
free to give way: it slides and turns until the digits' pushes balance. In MuJoCo the object
moved 0.2-3 mm in the palm during the squeeze, and the links that had touched it at the plan
but pressed least lifted off (the jar lid kept 2 of its 15 planned contacts).

The model: the closing digits' motor flexors are springs (the tendons' stiffness
:math:`k_t`) stretched by :math:`\sigma_0 = t_s / k_t` where the closing ends (the squeeze
tension :data:`SQUEEZE_TENSION`), slack when the joints turn past that; the return springs
add their torque :math:`\tau_s`; every link within :data:`REACH` of the object is a candidate
contact, with its gap linearised in the joint motion :math:`\delta q` and the object's small
displacement :math:`\delta = (v, \omega)` (palm frame, about the object's origin),

.. math:: g_k' = g_k + a_k^T \delta q - n_k^T (v + \omega \times r_k),

and a penalty force :math:`K s_k` where it overlaps by :math:`s_k = \max(0, -g_k')`
(:data:`CONTACT_STIFFNESS`). The equilibrium minimises the potential energy

.. math:: \tfrac{K}{2} \lVert s \rVert^2 + \tfrac{k_t}{2} \lVert u \rVert^2
          + \tfrac{K_o}{2} \lVert \delta \rVert_L^2 - \tau_s^T \delta q \quad
          \text{s.t.}\ s \ge -g',\ s \ge 0,\ u \ge \sigma_0 + R\,\delta q,\ u \ge 0

(:math:`u` the flexors' stretch, :math:`K_o` :data:`OBJECT_STIFFNESS` what holds the
object back), a convex QP, with the motion bounded (:data:`TRAVEL`, :data:`SHIFT`,
:data:`TURN`, the joint ranges). A link presses where its force exceeds :data:`PRESS`.

Units: [m], [rad], [N], [N m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import qpsolvers

from ..hand import Hand
from ..tendons.channels import spring_torques
from .contact_geometry import HandObjectDistances

SQUEEZE_TENSION = 15.0
"""[N] Tension of a closing digit's motor flexors in the squeeze (the motion's least)."""

CONTACT_STIFFNESS = 2.0e4
"""[N/m] A soft contact's stiffness: MuJoCo's hand-object overlaps were 0.1-0.3 mm at
2-6 N."""

OBJECT_STIFFNESS = 2.0e3
"""[N/m] What holds the object back when the digits' pushes do not balance: the support's
friction and the contacts' own tangential give (MuJoCo's objects moved 0.2-3 mm in the
squeeze; with this stiffness the model's moves are of that size on the same grasps)."""

TURN_LEVER = 0.03
"""[m] Lever of the object's turn: its rotational stiffness is
``OBJECT_STIFFNESS * TURN_LEVER**2`` [N m/rad]."""

REACH = 3e-3
"""[m] Links this close to the object are candidate contacts."""

PRESS = 0.2
"""[N] A link presses on the object where its contact force is at least this."""

TRAVEL = (math.radians(-5.0), math.radians(10.0))
"""[rad] How far a closing coordinate may turn in the squeeze (back, on)."""

SHIFT = 3e-3
"""[m] Largest object translation per axis in the squeeze."""

TURN = math.radians(5.0)
"""[rad] Largest object rotation per axis in the squeeze."""


@dataclass(frozen=True)
class SqueezeEquilibrium:
    """The squeeze's equilibrium.

    Attributes:
        q: The configuration [rad].
        object_pose: The object's placement in the palm frame.
        forces: Per candidate link, its contact force [N] (0: it does not press).
        pressing: The links that press (force at least :data:`PRESS`).
    """

    q: np.ndarray
    object_pose: pin.SE3
    forces: dict[str, float]
    pressing: tuple[str, ...]


def _rows(hand: Hand, proximities, q, object_pose: pin.SE3, moving: np.ndarray):
    """Per candidate link: gap [m], a (gap per joint motion), b (gap per object motion)."""
    pin.computeJointJacobians(hand.model, hand.data, q)
    pin.updateFramePlacements(hand.model, hand.data)
    centre = object_pose.translation
    names, gaps, A, B = [], [], [], []
    for p in proximities:
        n = np.asarray(p.normal, dtype=float)  # object -> hand, palm frame
        a = np.zeros(int(moving.sum()))
        if p.name != "palm":
            J = pin.getJointJacobian(hand.model, hand.data, p.joint, pin.LOCAL_WORLD_ALIGNED)
            arm = np.asarray(p.point_hand) - hand.data.oMi[p.joint].translation
            J_lin = J[:3] - pin.skew(arm) @ J[3:]
            a = n @ J_lin[:, moving]
        r = np.asarray(p.point_object) - centre
        names.append(p.name)
        gaps.append(p.distance)
        A.append(a)
        B.append(-np.concatenate([n, np.cross(r, n)]))
    return names, np.array(gaps), np.reshape(A, (len(names), -1)), np.reshape(B, (-1, 6))


def squeeze_equilibrium(hand: Hand, distances: HandObjectDistances, q: np.ndarray,
                        object_pose: pin.SE3, moving: np.ndarray,
                        tension: float = SQUEEZE_TENSION) -> SqueezeEquilibrium:
    """The equilibrium of the squeeze from ``q`` (module docstring).

    Args:
        hand: The hand.
        distances: Distances to the object's convex parts.
        q: Where the closing left the hand [rad].
        object_pose: The object's placement in the palm frame.
        moving: Mask of the coordinates the closing digits' flexors drive.
        tension: The flexors' tension [N].
    """
    q = np.asarray(q, dtype=float)
    near = [p for p in distances.links(q, object_pose) if p.distance <= REACH]
    names, gaps, A, B = _rows(hand, near, q, object_pose, moving)
    m, k = int(moving.sum()), len(names)
    R = hand.moment_arms(q)
    digits = {name.split("_")[0] for name, on in zip(hand.q_names, moving, strict=True) if on}
    flexors = [i for i, c in enumerate(hand.channels)
               if c.kind == "motor" and c.name.split("_")[0] in digits]
    R_f = R[np.ix_(np.array(flexors, dtype=int), np.flatnonzero(moving))]  # (f, m)
    nf = len(flexors)
    stiffness = np.full(nf, float(hand.actuation.tendon_stiffness))
    stretch = tension / stiffness  # [m] each flexor's stretch where the closing ends
    spring = (hand.coupling_matrix.T @ spring_torques(hand.joint_angles(q)))[moving]
    # x = (dq, delta, s, u): energy K/2 |s|^2 + k_t/2 |u|^2 - tau_s dq (u: a flexor's
    # stretch, >= 0 and >= stretch + R dq), a small regularisation on the rest
    n = m + 6 + k + nf
    P = np.diag(np.concatenate([np.full(m, 1e-6), np.full(3, OBJECT_STIFFNESS),
                                np.full(3, OBJECT_STIFFNESS * TURN_LEVER ** 2),
                                np.full(k, CONTACT_STIFFNESS), stiffness]))
    c = np.concatenate([-spring, np.zeros(6 + k + nf)])
    G = np.block([[-A, -B, -np.eye(k), np.zeros((k, nf))],  # -(a dq + b delta) - s <= g
                  [R_f, np.zeros((nf, 6 + k)), -np.eye(nf)]])  # R dq - u <= -stretch
    h = np.concatenate([gaps, -stretch])
    lower_dq = np.maximum(TRAVEL[0], hand.lower[moving] - q[moving])
    upper_dq = np.minimum(TRAVEL[1], hand.upper[moving] - q[moving])
    lb = np.concatenate([lower_dq, np.full(3, -SHIFT), np.full(3, -TURN), np.zeros(k + nf)])
    ub = np.concatenate([upper_dq, np.full(3, SHIFT), np.full(3, TURN), np.full(k + nf, 1.0)])
    x = qpsolvers.solve_qp(P, c, G, h, lb=lb, ub=ub, solver="daqp") if k else np.zeros(n)
    if x is None:
        x = np.zeros(n)
    q_new = q.copy()
    q_new[moving] += x[:m]
    move = pin.SE3(pin.exp3(x[m + 3 : m + 6]), x[m : m + 3])
    pose = pin.SE3(move.rotation @ object_pose.rotation,
                   object_pose.translation + move.translation)
    forces = {name: float(CONTACT_STIFFNESS * s) for name, s in zip(names, x[m + 6 : m + 6 + k],
                                                                      strict=True)}
    pressing = tuple(name for name, f in forces.items() if f >= PRESS)
    return SqueezeEquilibrium(q_new, pose, forces, pressing)
