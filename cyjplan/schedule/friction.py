r"""The joints' dry friction in the compiler: what it costs the tendons, where it stops a joint.

The hand's joints (and MuJoCo's model of them, :class:`cyjplan.sim.SimSettings`) have dry
friction: :data:`JOINT_FRICTION` on the flexion joints and the thumb's CMC ab/ad,
:data:`LATERAL_FRICTION` on the joints a return spring holds against an SMA (the fingers'
ab/ad, the thumb's CMC rotation). On a coordinate :math:`q_i` that drives joints
:math:`\theta = E q` it is :math:`\tau_i = \sum_j |E_{ji}|\,\tau_j` (the DIP's share with
its PIP).

Two uses:

- **Feed-forward** (:func:`friction_tensions`): while a coordinate flexes, its flexors pull
  against the friction as well as the springs, so the motors take up the extra stretch
  :math:`f/k` of the tensions :math:`f \ge 0` with :math:`-R^T f = \tau` on the flexing
  coordinates (non-negative least squares over the digit's motors); a coordinate keeps its
  last direction while it rests (the friction that stopped it still loads the tendon). A
  grasp's squeeze presses the object with the tension its plan asks for (the object, not the
  friction, stops the digits there): the feed-forward fades out over the squeeze, and a
  pinch has none (:func:`feed_forward_weights`).
- **Prediction** (:func:`frictional_pose`): the quasi-static pose under dry friction, the
  minimizer of :math:`V(q) + \sum_i \tau_i |q_i - q_{i,\text{prev}}|`. Each coordinate first
  finds the way the frictionless equilibrium moves it; on that side of where it was, the
  friction is a constant torque against it, which the equilibrium's anchor term
  :math:`\tfrac{\mu}{2}\lVert q - a\rVert^2` gives exactly with the anchor moved by
  :math:`\tau/\mu`, and a bound at where it was keeps it from crossing back (where it sticks).

Units: [rad], [N], [N m], [m].
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from ..hand import Hand
from ..motion.phase import Phase, PhaseLabel
from ..tendons.actuation import Actuation
from ..tendons.held import JOINT_FRICTION as JOINT_FRICTION
from ..tendons.held import LATERAL_FRICTION as LATERAL_FRICTION
from ..tendons.held import held_friction

MOVING = 1e-7
"""A coordinate moves when it changes by more than this [rad]."""


def coordinate_friction(hand: Hand | Any) -> NDArray[np.float64]:
    """Dry friction on each coordinate [N m], (nq,) (module docstring)."""
    return held_friction(hand.actuation)


def directions(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each coordinate's direction of motion arriving at each point (-1, 0, +1), (n, nq).

    A coordinate at rest keeps the direction it last moved in (0 before it first moves).
    """
    out = np.zeros_like(q)
    for j in range(1, len(q)):
        step = q[j] - q[j - 1]
        out[j] = np.where(step > MOVING, 1.0, np.where(step < -MOVING, -1.0, out[j - 1]))
    return out


def feed_forward_weights(labels: Sequence[PhaseLabel]) -> NDArray[np.float64]:
    """How much of the friction feed-forward each path point gets [-], (n,).

    1 up to a squeeze, falling linearly to 0 over it, 0 after (the lift); 1 everywhere in a
    motion without a squeeze. 0 everywhere in a motion with a lockstep closing of several
    digits (a pinch, a hook: ``close:thumb+index``): measured in MuJoCo on the 22 canonical
    grasps, pinches fed forward came 2 to 10 times closer to their planned closing, but two
    that held (Cutkosky's thumb-3-finger and precision sphere) then slipped; a pinch keeps
    the tensions its grasps were checked with.
    """
    if any(label.phase is Phase.CLOSE and label.together and label.lockstep
           for label in labels):
        return np.zeros(len(labels))
    out = np.ones(len(labels))
    squeeze = [i for i, label in enumerate(labels) if label.phase is Phase.SQUEEZE]
    if squeeze:
        first, last = squeeze[0] - 1, squeeze[-1]
        out[first:last + 1] = np.linspace(1.0, 0.0, last - first + 1)
        out[last + 1:] = 0.0
    return out


def friction_tensions(act: Actuation, q: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""The motors' extra tensions against the friction of flexing coordinates [N], (n, 32).

    At each point, over each digit's motors: :math:`f \ge 0` with :math:`-R^T f = \tau` on
    the digit's coordinates that flex (or last flexed) and that a motor pulls.
    """
    hand = act.hand
    friction = coordinate_friction(hand)
    moving = directions(q)
    out = np.zeros((len(q), len(act.names)))
    digit_of = np.array([name.split("_")[0] for name in hand.q_names])
    motors = {d: np.array([int(c) for c in act.motor_index if act.channels[int(c)].digit == d])
              for d in set(digit_of)}
    for j in range(len(q)):
        flexing = moving[j] > 0.0
        if not np.any(flexing):
            continue
        R = np.asarray(hand.moment_arms(q[j]))
        for digit, rows in motors.items():
            cols = np.flatnonzero(flexing & (digit_of == digit))
            if len(rows) == 0 or len(cols) == 0:
                continue
            A = -R[np.ix_(rows, cols)].T
            pulled = np.any(A > 1e-6, axis=1)
            if not np.any(pulled):
                continue
            scale = float(np.abs(A).max())
            f, _ = nnls(A[pulled] / scale, friction[cols][pulled] / scale)
            out[j, rows] = f
    return out


def frictional_pose(solver, previous: NDArray[np.float64], free: NDArray[np.float64],
                    friction: NDArray[np.float64], actuators: tuple, bounds: tuple,
                    load: NDArray[np.float64] | float = 0.0
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The equilibrium [rad] and tensions [N] under dry friction (module docstring).

    Args:
        solver: The :class:`~cyjplan.tendons.equilibrium.Equilibrium`.
        previous: Where the hand was [rad].
        free: The frictionless equilibrium from there [rad].
        friction: Each coordinate's dry friction [N m].
        actuators: ``(motor_x, sma_y, sma_force)`` for :meth:`Equilibrium.solve`.
        bounds: The coordinates' lower and upper bounds [rad].
        load: A constant torque the tendons and springs must hold besides [N m] (the weight,
            :func:`~cyjplan.schedule.gravity.gravity_torques`; ``free`` solved with it).
    """
    step = free - previous
    way = np.where(step > MOVING, 1.0, np.where(step < -MOVING, -1.0, 0.0))
    anchor = previous - (way * friction + load) / solver.friction
    # a coordinate moves only the way the frictionless pose (with the load) takes it, if at all
    held = np.clip(previous, bounds[0], bounds[1])
    lower = np.where(way >= 0.0, np.maximum(bounds[0], held), bounds[0])
    upper = np.where(way <= 0.0, np.minimum(bounds[1], held), bounds[1])
    # from where it was: a joint the pull there cannot break free stays, even when a pose
    # further along (where the moment arms are longer) would balance
    guess = np.clip(previous, lower, upper)
    return solver.solve(guess, anchor, *actuators, bounds=(lower, upper))
