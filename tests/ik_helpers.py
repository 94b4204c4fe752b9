"""Shared helpers of the IK tests: finite differences and per-solver tight tolerances."""

import numpy as np
import pinocchio as pin
import qpsolvers

SOLVERS = [s for s in ("daqp", "proxqp", "osqp") if s in qpsolvers.available_solvers]
TIGHT = {
    "daqp": {},
    "proxqp": {"eps_abs": 1e-10, "eps_rel": 0.0},
    "osqp": {"eps_abs": 1e-10, "eps_rel": 1e-10, "polish": True, "max_iter": 100000},
}


def finite_difference(model, function, q, eps=1e-6):
    """Central differences of ``function(q)`` along each tangent direction."""
    columns = []
    for i in range(model.nv):
        step = np.zeros(model.nv)
        step[i] = eps
        plus = function(pin.integrate(model, q, step))
        minus = function(pin.integrate(model, q, -step))
        columns.append((plus - minus) / (2 * eps))
    return np.array(columns).T


def random_q(hand, rng, shrink=0.8):
    """A random configuration inside the joint ranges."""
    middle = 0.5 * (hand.lower + hand.upper)
    half = 0.5 * (hand.upper - hand.lower) * shrink
    return middle + half * rng.uniform(-1, 1, hand.nq)
