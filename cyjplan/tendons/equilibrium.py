r"""The quasi-static pose of the hand for given actuator states: :class:`Equilibrium`.

The hand sits where its tendons and springs balance (quasi-static, no friction): the
configuration that minimizes the potential energy

.. math::

    V(q) = \sum_{\text{motors}} \tfrac{k}{2}\,\sigma_c^2
         + \sum_{\text{SMAs}} \left[\tfrac{k}{2}\,\sigma_{e,\text{stop}}^2
           + H_{F_e}(\sigma_{e,\text{wire}})\right]
         + \sum_{\text{springs}} \tfrac{k_s}{2} (l_s(q) - l_s^0)^2
         + \tfrac{\mu}{2}\,\lVert q - q_{\text{prev}} \rVert^2,

within the joint ranges, where :math:`\sigma = \max(0, l(q) - \text{allowed length})` is a
tendon's stretch (allowed length: :math:`l^0_c - x_c` for a motor, :math:`l^0_e + F_e / k` at
the SMA module's stop and :math:`l^0_e - y_e` at its wire), :math:`k` the tendon stiffness
(``actuation.toml`` ``[tendon]``), and :math:`H_F` the Huber function that caps the wire's pull
at what its austenite holds, :math:`F_e = F_{max}(1 - \xi_e)` (beyond it the wire yields). The
small term :math:`\mu` (:data:`FRICTION`) keeps a joint that nothing loads where it was (the
thumb's CMC ab/ad when both its SMAs are cold). It is solved by Gauss-Newton on the tendon
lengths (:class:`~cyjplan.tendons.actuation.TendonTable`) with the moment arms as the
Jacobian: each step exactly minimizes the energy with the lengths linearized (an active-set
walk over the slack / elastic / yielded pieces of the tendons) within the joint ranges, then a
line search per digit (the digits do not interact). Each tendon's tension is :math:`k \sigma`
(the wire's capped). An SMA tendon's tension is therefore the module's (and MuJoCo's,
:mod:`cyjplan.sim.actuation`), :math:`\max(k (l - l^0_e),\ \min(k (l - l^0_e + y_e), F_e))^+`:
the slider sits on its stop until the wire's pull beats the tendon's, so the stop and the wire
never pull together (the stop's term starts where the yielded wire's ends).

``hand.actuation.equilibrium`` is the hand's solver; the executed-path reconstruction
(:mod:`cyjplan.schedule.executed`) uses it. Units: [m], [rad], [N], [N.m/rad].
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

_clip = getattr(np, "_core", np.core).umath.clip
"""The ufunc ``np.clip`` calls (same answers, without its Python wrapper)."""
_any, _all = np.logical_or.reduce, np.logical_and.reduce
_max, _min = np.maximum.reduce, np.minimum.reduce
"""``ndarray.any``, ``.all``, ``.max``, ``.min`` on 1-D arrays, as the ufuncs (same answers)."""

try:  # a private numpy module: without it, np.linalg.solve (the same answers, slower)
    from numpy.linalg import _umath_linalg

    _solve1 = _umath_linalg.solve1
except (ImportError, AttributeError):  # pragma: no cover
    _solve1 = None  # type: ignore[assignment]
"""The LAPACK kernel ``np.linalg.solve`` calls for one right-hand side (same answers, without
its per-call checks, a third of a small solve's time), or None."""


class Actuated(Protocol):
    """What the solver needs of an actuation model (:class:`~cyjplan.tendons.actuation.Actuation`).

    Attributes:
        hand: The hand (``tendons``, ``joint_angles``, ``neutral``, ``q_names``, bounds).
        tendon_stiffness: In [N/m].
        digits: The digits, thumb to little.
        channels: Per channel a record with its ``digit``.
        table: The vectorised tendon lengths (``lengths``, ``lengths_and_jacobian``).
        zero_length: The channels' zero lengths, in [m].
        motor_index: Channel indices of the motors.
        sma_index: Channel indices of the SMAs.
    """

    hand: Any
    tendon_stiffness: float
    digits: tuple[str, ...]
    channels: tuple[Any, ...]
    zero_length: NDArray[np.float64]
    motor_index: NDArray[np.intp]
    sma_index: NDArray[np.intp]

    @property
    def table(self) -> Any: ...  # noqa: D102

_ZERO = np.zeros(1)

FRICTION = 1e-5
"""Stiffness that keeps an unloaded joint where it was, in [N.m/rad] (see module docstring)."""

STEP_TOLERANCE = 1e-6
"""The equilibrium is converged when a Gauss-Newton step is below this [rad]."""


class Equilibrium:
    """The quasi-static pose of the hand for given actuator states (module docstring).

    Args:
        actuation: The hand's actuation model.
        friction: :data:`FRICTION` [N.m/rad].
    """

    def __init__(self, actuation: Actuated, friction: float = FRICTION):
        self.act = actuation
        self.hand = actuation.hand
        self.k = actuation.tendon_stiffness
        self.friction = friction
        tendons = self.hand.tendons
        self.spring_rest = tendons.spring_lengths(self.hand.joint_angles(self.hand.neutral()))
        records = tendons.springs
        self.spring_k = np.array([s.stiffness for s in records])
        self.spring_t0 = np.array([s.preload for s in records])
        # the energy is a sum over the digits (every term acts on one digit): a line search
        # per digit keeps a poor step on one digit from holding back the others
        digits = list(actuation.digits)
        channel_digit = [digits.index(c.digit) for c in actuation.channels]
        self.term_digit = np.array(channel_digit + channel_digit)
        self.spring_digit = np.array([digits.index(s.name.split("_")[0]) for s in records])
        self.coordinate_digit = np.array([digits.index(n.split("_")[0])
                                          for n in self.hand.q_names])
        self.n_digits = len(digits)
        self._eye = np.eye(self.hand.nq)
        # per digit, its coordinates' indices, padded with one past the last (a zero)
        members = [np.flatnonzero(self.coordinate_digit == d) for d in range(self.n_digits)]
        self._digit_table = np.full((self.n_digits, max(len(m) for m in members)),
                                    self.hand.nq)
        for d, m in enumerate(members):
            self._digit_table[d, :len(m)] = m

    # Every actuated tendon contributes two one-sided elastic terms, a *stop* (the motor's
    # nut, or the SMA module's end stop) and a *wire* (an SMA wire, whose pull is capped at
    # the force its austenite holds). With s = l(q) - allowed length, a term's energy is
    # k/2 s^2 for 0 < s < cap, F (s - cap/2) beyond the cap (the wire yields), 0 when slack.

    def _pieces(self, q, allowed, need_jacobian: bool):
        table = self.act.table
        n = table.channels
        if need_jacobian:
            lengths, jacobian = table.lengths_and_jacobian(q)
        else:
            lengths, jacobian = table.lengths(q), None
        stretch = np.concatenate([lengths[:n] - allowed[0], lengths[:n] - allowed[1]])
        springs = lengths[n:] - self.spring_rest + self.spring_t0 / self.spring_k
        return stretch, springs, jacobian

    def _energy(self, q, previous, stretch, springs, cap, force) -> NDArray[np.float64]:
        """The potential energy of each digit [J]."""
        s = np.maximum(stretch, 0.0)
        elastic = np.minimum(s, cap)
        d = q - previous
        terms = 0.5 * self.k * elastic**2 + force * (s - elastic)
        out = np.bincount(self.term_digit, terms, self.n_digits).astype(float, copy=False)
        out += np.bincount(self.spring_digit, 0.5 * self.spring_k * springs**2, self.n_digits)
        out += np.bincount(self.coordinate_digit, 0.5 * self.friction * d**2, self.n_digits)
        return out

    def _step(self, q, previous, stretch, springs, jacobian, cap, force, lower, upper,
              capped):
        """The minimizer, within the joint ranges, of the energy with linearized lengths.

        The tendon and spring lengths are linearized at ``q``. The model is convex and
        piecewise quadratic in the step (each term slack, elastic or yielded); an active-set
        walk finds it: Newton's step for the present pieces, taken only up to the first point
        where a term changes piece, until no term changes. (The model's Hessian and gradient
        are rebuilt only when the pieces change; a term that cannot reach an edge is not
        tested for crossing it.)
        """
        n = self.act.table.channels
        R = np.concatenate((jacobian[:n], jacobian[:n]))
        S = jacobian[n:]
        nq = len(q)
        base_H = (S.T * self.spring_k) @ S + self.friction * self._eye
        base_g = S.T @ (self.spring_k * springs) + self.friction * (q - previous)
        k_stretch = self.k * stretch
        low, high = lower + 1e-12, upper - 1e-12
        step = np.zeros(nq)
        pieces = None
        H, g = base_H, base_g
        with np.errstate(all="ignore"):  # a singular model: NaN, then numpy's own solve
            for _ in range(60):
                s = stretch + R @ step
                taut = (s > 0.0) & (s < cap)
                yielded = s >= cap
                key = (taut.tobytes(), yielded.tobytes())
                if key != pieces:
                    pieces = key
                    H, g = self._model(R, taut, yielded, base_H, base_g, k_stretch, force)
                gradient = g + H @ step  # the model's gradient at the present step
                at = q + step
                free = ~(((at <= low) & (gradient > 0)) | ((at >= high) & (gradient < 0)))
                direction = _newton(H, gradient, free, nq)
                if _max(np.abs(direction)) < 1e-13:
                    break
                rate = R @ direction
                t = _first_crossing(s, rate, cap, capped)
                new = _clip(q + step + t * direction, lower, upper) - q
                if _max(np.abs(new - step)) < 1e-13:
                    break
                step = new
        return step

    def _model(self, R, taut, yielded, base_H, base_g, k_stretch, force):
        """The linearized model's Hessian and gradient at zero step for these pieces."""
        if _any(taut):
            Rt = R[taut]
            H = base_H + (Rt.T * self.k) @ Rt
            g = base_g + Rt.T @ k_stretch[taut]
        else:
            H, g = base_H, base_g
        if _any(yielded):
            g = g + R[yielded].T @ force[yielded]
        return H, g

    def _line_search(self, q, previous, step, energy, active, allowed, cap, forces, lower,
                     upper):
        """Per digit, the step fraction whose energy is no higher (0: none), halving from 1.

        Also the full step's ``(scale, pose, stretch, springs, Jacobian, energy)`` (the first
        trial), or None. The pending digits are tried at the trial fraction, the others where
        they stay: a digit's energy depends on its own coordinates only.
        """
        alpha = np.zeros(self.n_digits)
        pending = active.copy()
        trial_alpha = 1.0
        first = None
        while _any(pending) and trial_alpha >= 1e-4:
            scale = np.where(pending, trial_alpha, alpha)[self.coordinate_digit]
            trial = _clip(q + scale * step, lower, upper)
            t_stretch, t_springs, t_jacobian = self._pieces(trial, allowed, first is None)
            t_energy = self._energy(trial, previous, t_stretch, t_springs, cap, forces)
            if first is None:
                first = (scale, trial, t_stretch, t_springs, t_jacobian, t_energy)
            accept = pending & (t_energy <= energy + 1e-15)
            alpha[accept] = trial_alpha
            pending &= ~accept
            trial_alpha *= 0.5
        return alpha, first

    def solve(
        self,
        guess: NDArray[np.float64],
        previous: NDArray[np.float64],
        motor_x: NDArray[np.float64],
        sma_y: NDArray[np.float64],
        sma_force: NDArray[np.float64],
        iterations: int = 60,
        bounds: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Equilibrium configuration [rad] and the 32 tendon tensions [N].

        Gauss-Newton on the tendon lengths: each step exactly minimizes the energy with the
        lengths linearized (so tendons going taut or slack within the step are accounted
        for), then a backtracking line search on the true energy.

        Args:
            guess: Starting configuration [rad].
            previous: The previous sample's configuration (friction anchor) [rad].
            motor_x: Nut positions [m], motor channel order (15).
            sma_y: Effective SMA contractions [m], SMA channel order (17).
            sma_force: Tension each SMA wire holds [N] (17).
            iterations: Gauss-Newton iterations at most.
            bounds: Lower and upper bounds of the coordinates [rad] (default: the joint
                ranges), e.g. with a grasped object's stops (:func:`object_stops`).
        """
        lower, upper = bounds if bounds is not None else (self.hand.lower, self.hand.upper)
        act = self.act
        zero = act.zero_length
        n = len(zero)
        stop = np.full(n, np.inf)
        wire = np.full(n, np.inf)
        force = np.zeros(n)
        stop[act.motor_index] = zero[act.motor_index] - motor_x
        wire[act.sma_index] = np.where(sma_y > 0.0, zero[act.sma_index] - sma_y, np.inf)
        force[act.sma_index] = np.where(sma_y > 0.0, sma_force, 0.0)
        stop[act.sma_index] = zero[act.sma_index] + force[act.sma_index] / self.k
        forces = np.concatenate([np.zeros(n), force])
        cap = np.concatenate([np.full(n, np.inf), force / self.k])
        capped = np.flatnonzero(cap < np.inf)
        q = _clip(np.array(guess, dtype=float), lower, upper)
        stretch, springs, jacobian = self._pieces(q, (stop, wire), True)
        energy = self._energy(q, previous, stretch, springs, cap, forces)
        active = np.ones(self.n_digits, dtype=bool)  # digits still converging
        for _ in range(iterations):
            step = self._step(q, previous, stretch, springs, jacobian, cap, forces, lower, upper,
                              capped)
            size = np.concatenate((np.abs(step), _ZERO))[self._digit_table].max(axis=1)
            active &= size >= STEP_TOLERANCE
            if not _any(active):
                break
            alpha, first = self._line_search(q, previous, step, energy, active, (stop, wire),
                                             cap, forces, lower, upper)
            # a digit with no descent has converged to within the kinks' resolution
            active &= alpha > 0.0
            if not _any(active):
                break
            scale = alpha[self.coordinate_digit]
            if first is not None and _all(scale == first[0]):  # the full step, as evaluated
                _, trial, stretch, springs, jacobian, energy = first
                moved = _max(np.abs(trial - q))
                q = trial
            else:
                trial = _clip(q + scale * step, lower, upper)
                moved = _max(np.abs(trial - q))
                q = trial
                stretch, springs, jacobian = self._pieces(q, (stop, wire), True)
                energy = self._energy(q, previous, stretch, springs, cap, forces)
            if moved < STEP_TOLERANCE:
                break
        s = np.maximum(stretch, 0.0)
        tension = self.k * np.minimum(s, cap)
        return q, tension[:n] + tension[n:]


def _newton(H: NDArray[np.float64], gradient: NDArray[np.float64], free: NDArray[np.bool_],
            nq: int) -> NDArray[np.float64]:
    """Newton's direction [rad] of the model on the ``free`` coordinates (0 on the others)."""
    direction = np.zeros(nq)
    if _all(free):
        Hf, gf = H, gradient
    elif _any(free):
        Hf, gf = H[free][:, free], gradient[free]
    else:
        return direction
    if _solve1 is not None:  # a singular model: NaN (the caller ignores the FP errors)
        solved = _solve1(Hf, gf, signature="dd->d")  # np.linalg.solve's kernel, no checks
    else:
        solved = np.full(len(gf), np.nan)
    if not _all(np.isfinite(solved)):
        try:
            solved = np.linalg.solve(Hf, gf)
        except np.linalg.LinAlgError:
            solved = np.linalg.lstsq(Hf, gf, rcond=None)[0]
    direction[free] = -solved
    return direction


def _first_crossing(s: NDArray[np.float64], rate: NDArray[np.float64],
                    cap: NDArray[np.float64], capped: NDArray[np.intp]) -> float:
    """The fraction in (0, 1] of the direction where the first term changes piece.

    ``s`` are the terms' stretches [m], ``rate`` their change along the direction [m], ``cap``
    where each yields [m] (inf: never) and ``capped`` the indices of the finite caps.
    """
    first = 1.0
    moving = rate != 0.0
    t = (0.0 - s[moving]) / rate[moving]
    crossing = (t > 1e-12) & (t < 1.0)
    if _any(crossing):
        first = min(first, float(_min(t[crossing])))
    edge = capped[rate[capped] != 0.0]
    if len(edge):
        t = (cap[edge] - s[edge]) / rate[edge]
        crossing = (t > 1e-12) & (t < 1.0)
        if _any(crossing):
            first = min(first, float(_min(t[crossing])))
    return first
