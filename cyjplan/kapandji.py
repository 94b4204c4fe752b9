"""The Kapandji opposition test: the thumb pad on 10 points of the hand (:func:`kapandji`).

Kapandji's score (Kapandji 1986; the paper, Fig. 18) counts how far along the hand the thumb
tip reaches: 1 radial side of the index proximal phalanx, 2 of its middle phalanx, 3-6 the
index, middle, ring and little finger tips, 7-9 the little finger's DIP, PIP and MCP creases,
10 the distal palmar crease. The targets are the sites ``kapandji_1`` .. ``kapandji_10`` of
the model; each is solved by iterating the QP differential IK with:

- a contact task putting ``thumb_distal_pad`` on the target point with the pad's normal
  against the surface's outward normal, *relative to the target link* (the target finger may
  flex to meet the thumb, as a human's does); the position dominates (:data:`NORMAL_COST`):
  it is what the test checks, the normal only turns the pad towards the target;
- only the thumb and the target finger free (the other digits stay open);
- joint ranges, joint speed and collision limits (every link pair kept at least
  :data:`SAFETY_DISTANCE` apart, i.e. at most that much overlap where the pad touches).

The IK is local, so it starts from several configurations: four fixed thumb postures with the
other digits open, and the collision-free random configurations of the free joints that put
the pad nearest the target, facing it (:func:`sampled_starts`, seeded: the result is
deterministic). The best result is kept.

A position passes when the pad is within :data:`PAD_TOLERANCE` of the target, no pair of
links overlaps by :data:`MAX_PENETRATION` or more, and the configuration is within its ranges
(the DIP = k PIP coupling is exact in the coupled model). The result also reports how far the
pad's normal is from facing the target (``normal_angle``).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .exceptions import UnknownName
from .hand import Hand
from .ik import (
    Bounds,
    CollisionLimit,
    Configuration,
    ConfigurationLimit,
    Limit,
    PostureTask,
    Task,
    VelocityLimit,
    converge,
)
from .ik.tasks.contact_task import skew

#: Largest accepted distance of the thumb pad from the target [m].
PAD_TOLERANCE = 2e-3
#: Largest accepted overlap of any two links [m].
MAX_PENETRATION = 1e-3
#: Signed distance the collision limit keeps between every pair [m] (a slight overlap is
#: allowed where the pad presses on the target surface).
SAFETY_DISTANCE = -0.5e-3
#: Slack on the joint ranges [rad]: the URDF stores the limits rounded to ~1e-8 rad.
LIMIT_TOLERANCE = 1e-6
#: The thumb's contact frame.
PAD = "thumb_distal_pad"
#: Standoff [m] along the target normal the pad first aims at, before closing in.
APPROACH = 15e-3
#: Cost of the contact task's normal error [cost]: 1 mm of pad position error weighs as much
#: as about 20 deg of normal error. (With 10 times more the normal wins over several mm of
#: position and the IK settles short of targets that it can reach facing them within 35 deg.)
NORMAL_COST = 3e-3
#: Random configurations of the free joints drawn per position to seed the IK.
SAMPLES = 2000
#: How many of the best collision-free samples seed the IK.
SAMPLED_STARTS = 6
#: Standoff [m] of the point the samples are ranked by (just off the target surface).
SAMPLE_STANDOFF = 3e-3
#: Weight [m] of the normal error (unitless) in the rank of a sample.
SAMPLE_NORMAL_WEIGHT = 10e-3

POSITIONS = tuple(range(1, 11))
#: The positions the documented thumb design reaches (robots/cyj_hand0/README.md); the test
#: suite holds the design to them.
EXPECTED_PASSING = POSITIONS


@dataclass(frozen=True)
class Target:
    """One Kapandji position.

    Attributes:
        position: 1-10.
        frame: The target site's name (``kapandji_<position>``).
        link: The link the site is on.
        normal: Outward surface normal at the site, in the link's axes.
        digit: The finger that may move to meet the thumb (None for the palm).
        description: What the position is.
    """

    position: int
    frame: str
    link: str
    normal: tuple[float, float, float]
    digit: str | None
    description: str


_PALMAR = (0.0, 0.0, -1.0)
_RADIAL = (0.0, 1.0, 0.0)
TARGETS: dict[int, Target] = {
    t.position: t
    for t in (
        Target(1, "kapandji_1", "index_proximal", _RADIAL, "index",
               "radial side of the index proximal phalanx"),
        Target(2, "kapandji_2", "index_middle", _RADIAL, "index",
               "radial side of the index middle phalanx"),
        Target(3, "kapandji_3", "index_distal", _PALMAR, "index", "index fingertip"),
        Target(4, "kapandji_4", "middle_distal", _PALMAR, "middle", "middle fingertip"),
        Target(5, "kapandji_5", "ring_distal", _PALMAR, "ring", "ring fingertip"),
        Target(6, "kapandji_6", "little_distal", _PALMAR, "little", "little fingertip"),
        Target(7, "kapandji_7", "little_distal", _PALMAR, "little", "little finger DIP crease"),
        Target(8, "kapandji_8", "little_middle", _PALMAR, "little", "little finger PIP crease"),
        Target(9, "kapandji_9", "little_proximal", _PALMAR, "little",
               "little finger MCP crease"),
        Target(10, "kapandji_10", "palm", _PALMAR, None, "distal palmar crease"),
    )
}


@dataclass(frozen=True)
class KapandjiResult:
    """The outcome of one position.

    Attributes:
        position: 1-10.
        target: The target frame name.
        q: The configuration found [rad] (model coordinates).
        joint_values: All 21 joint angles by name [rad].
        pad_distance: Distance of ``thumb_distal_pad`` from the target [m].
        normal_angle: Angle between the pad's normal and the target's inward normal [rad]
            (0 when the pad faces the target squarely).
        min_distance: Smallest signed distance over all checked link pairs [m].
        closest_pair: The pair with that distance.
        within_limits: Whether every joint is within its range.
        passed: Whether the position meets all three criteria.
    """

    position: int
    target: str
    q: np.ndarray = field(repr=False)
    joint_values: dict[str, float] = field(repr=False)
    pad_distance: float
    normal_angle: float
    min_distance: float
    closest_pair: tuple[str, str]
    within_limits: bool
    passed: bool

    def as_dict(self) -> dict:
        """JSON-ready record: joint values [rad] by name, the target frame, the checks."""
        return {
            "position": self.position,
            "target": self.target,
            "passed": self.passed,
            "pad_distance_m": self.pad_distance,
            "normal_angle_rad": self.normal_angle,
            "min_distance_m": self.min_distance,
            "closest_pair": list(self.closest_pair),
            "within_limits": self.within_limits,
            "joint_values_rad": self.joint_values,
        }


class RelativeContactTask(Task):
    r"""Put a hand contact frame on a point of another (possibly moving) hand link.

    With :math:`p, n` the pad's point and outward normal and :math:`p_t, n_t` the target's
    (both attached to the hand), and a standoff :math:`s` [m] along the target normal (to
    approach the surface from outside; 0 for contact):

    .. math::

        e = \begin{bmatrix} p - p_t - s\, n_t \\ n + n_t \end{bmatrix}, \qquad
        J = \begin{bmatrix} J_p - J_{p_t} + s [n_t]_\times J_{\omega, t} \\
            -[n]_\times J_\omega - [n_t]_\times J_{\omega, t} \end{bmatrix}

    (linear and angular Jacobians in palm axes).

    Attributes:
        standoff: The standoff :math:`s` [m].
    """

    def __init__(
        self,
        frame: str,
        target_frame: str,
        target_normal: tuple[float, float, float],
        *,
        local_normal: tuple[float, float, float] = _PALMAR,
        position_cost: float = 1.0,
        normal_cost: float = NORMAL_COST,
        lm_damping: float = 0.0,
        gain: float = 1.0,
    ):
        """Define the task.

        Args:
            frame: The contact frame (e.g. ``"thumb_distal_pad"``).
            target_frame: The target site.
            target_normal: Outward normal of the target surface in the target's axes.
            local_normal: Outward normal of the contact in its frame's axes.
            position_cost: [cost/m].
            normal_cost: [cost] (the normal error is unitless).
            lm_damping: Levenberg-Marquardt damping scale (unitless).
            gain: Task gain in (0, 1].
        """
        super().__init__(gain=gain, lm_damping=lm_damping)
        self.frame = frame
        self.target_frame = target_frame
        self.target_normal = np.asarray(target_normal, dtype=float)
        self.local_normal = np.asarray(local_normal, dtype=float)
        self._weights = np.array([position_cost] * 3 + [normal_cost] * 3, dtype=float)
        self.standoff = 0.0

    def weights(self) -> np.ndarray:
        """Costs: 3 position [cost/m], 3 normal [cost]."""
        return self._weights

    def _normals(self, configuration: Configuration) -> tuple[np.ndarray, np.ndarray]:
        return (
            configuration.frame_rotation(self.frame) @ self.local_normal,
            configuration.frame_rotation(self.target_frame) @ self.target_normal,
        )

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        """Point error [m] and normal error (unitless), shape (6,)."""
        normal, target_normal = self._normals(configuration)
        error = np.empty(6)
        error[:3] = (
            configuration.frame_position(self.frame)
            - configuration.frame_position(self.target_frame)
            - self.standoff * target_normal
        )
        error[3:] = normal + target_normal
        return error

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        """Jacobian (6 x nv) of :meth:`compute_error`."""
        normal, target_normal = self._normals(configuration)
        J_pad = configuration.frame_jacobian(self.frame)
        J_target = configuration.frame_jacobian(self.target_frame)
        J = np.empty((6, configuration.nv))
        J[:3] = J_pad[:3] - J_target[:3] + self.standoff * skew(target_normal) @ J_target[3:]
        J[3:] = -skew(normal) @ J_pad[3:] - skew(target_normal) @ J_target[3:]
        return J

    def __repr__(self) -> str:
        return f"RelativeContactTask({self.frame!r} -> {self.target_frame!r})"


class FrozenJoints(Limit):
    """Keep some coordinates where they are (zero displacement)."""

    def __init__(self, hand: Hand, free: list[int]):
        """Freeze every coordinate of ``hand`` except the indices in ``free``."""
        self.upper = np.zeros(hand.nv)
        self.upper[free] = np.inf
        self.lower = -self.upper

    def compute_qp_bounds(self, configuration: Configuration, dt: float) -> Bounds:
        """Zero bounds on the frozen coordinates, none on the free ones [rad]."""
        return Bounds(self.lower, self.upper)


def _free_coordinates(hand: Hand, digit: str | None) -> list[int]:
    names = [n for n in hand.digit_joints("thumb") if n in hand.q_names]
    if digit is not None:
        names += [n for n in hand.digit_joints(digit) if n in hand.q_names]
    return [hand.joint_index(n) for n in names]


def _thumb_starts(hand: Hand) -> list[np.ndarray]:
    """Start configurations of the thumb (fractions of each range)."""
    thumb = [hand.joint_index(n) for n in hand.digit_joints("thumb") if n in hand.q_names]
    starts = []
    for fractions in ((0.5, 0.3, 0.5, 0.3, 0.3), (0.8, 0.5, 0.8, 0.4, 0.4),
                      (0.3, 0.2, 0.2, 0.2, 0.2), (0.9, 0.8, 0.9, 0.6, 0.5)):
        q = hand.neutral()
        q[thumb] = hand.lower[thumb] + np.array(fractions) * (hand.upper - hand.lower)[thumb]
        starts.append(q)
    return starts


def sampled_starts(
    hand: Hand, position: int, count: int = SAMPLED_STARTS, samples: int = SAMPLES
) -> list[np.ndarray]:
    """Collision-free random configurations that put the pad near a target, facing it.

    Draws ``samples`` configurations of the thumb and the target finger uniformly in their
    ranges (the other digits open; the generator is seeded with the position, so the draw is
    the same every time), ranks them by the pad's distance from the point
    :data:`SAMPLE_STANDOFF` off the target along its normal plus :data:`SAMPLE_NORMAL_WEIGHT`
    times the normal error, and returns the first ``count`` free of self-collision.

    Args:
        hand: The hand.
        position: 1-10.
        count: Number of configurations returned (fewer if not enough are collision-free).
        samples: Number of configurations drawn.
    """
    if position not in TARGETS:
        raise UnknownName("Kapandji position", position, [str(p) for p in POSITIONS])
    target = TARGETS[position]
    free = _free_coordinates(hand, target.digit)
    rng = np.random.default_rng(position)
    draws = np.zeros((samples, hand.nq))
    draws[:, free] = rng.uniform(hand.lower[free], hand.upper[free], (samples, len(free)))
    data = hand.model.createData()
    pad, site = hand.frame_id(PAD), hand.frame_id(target.frame)
    local_normal, target_normal = np.array(_PALMAR), np.array(target.normal)
    rank = np.empty(samples)
    for i, q in enumerate(draws):
        pin.framesForwardKinematics(hand.model, data, q)
        normal = data.oMf[pad].rotation @ local_normal
        outward = data.oMf[site].rotation @ target_normal
        offset = (data.oMf[pad].translation - data.oMf[site].translation
                  - SAMPLE_STANDOFF * outward)
        rank[i] = np.linalg.norm(offset) + SAMPLE_NORMAL_WEIGHT * np.linalg.norm(normal + outward)
    starts = []
    for i in np.argsort(rank, kind="stable"):
        if hand.min_self_distance(draws[i])[0] > 0.0:
            starts.append(draws[i])
            if len(starts) == count:
                break
    return starts


def _starts(hand: Hand, position: int) -> Iterator[np.ndarray]:
    """The fixed thumb starts, then (only if still needed) the sampled ones."""
    yield from _thumb_starts(hand)
    yield from sampled_starts(hand, position)


def evaluate(hand: Hand, position: int, q: np.ndarray) -> KapandjiResult:
    """Check a configuration against the criteria of one position."""
    target = TARGETS[position]
    placements = hand.fk(q)
    pad_distance = float(
        np.linalg.norm(placements[PAD].translation - placements[target.frame].translation)
    )
    normal = placements[PAD].rotation @ np.array(_PALMAR)
    inward = -(placements[target.frame].rotation @ np.array(target.normal))
    normal_angle = float(np.arccos(np.clip(normal @ inward, -1.0, 1.0)))
    distance, pair = hand.min_self_distance(q)
    inside = hand.within_limits(q, tolerance=LIMIT_TOLERANCE)
    passed = pad_distance <= PAD_TOLERANCE and distance > -MAX_PENETRATION and inside
    return KapandjiResult(
        position, target.frame, np.array(q), hand.joint_values(q), pad_distance, normal_angle,
        distance, pair, inside, passed,
    )


def solve_position(hand: Hand, position: int, steps: int = 300) -> KapandjiResult:
    """Solve one Kapandji position; returns the best configuration found and its checks.

    Args:
        hand: The hand.
        position: 1-10.
        steps: Largest number of IK steps per start configuration.
    """
    if position not in TARGETS:
        raise UnknownName("Kapandji position", position, [str(p) for p in POSITIONS])
    target = TARGETS[position]
    task = RelativeContactTask(PAD, target.frame, target.normal)
    posture = PostureTask(cost=1e-3)
    posture.set_target(hand.neutral())
    limits: list[Limit] = [
        ConfigurationLimit(hand, gain=0.5),
        VelocityLimit(hand, velocity=0.05),
        FrozenJoints(hand, _free_coordinates(hand, target.digit)),
        CollisionLimit(hand, safety_distance=SAFETY_DISTANCE, influence_distance=8e-3),
    ]

    def approach(step: int, configuration: Configuration) -> None:
        task.standoff = APPROACH * float(np.clip(1.0 - (step - steps / 4) / (steps / 4), 0, 1))

    best: KapandjiResult | None = None
    for start in _starts(hand, position):
        reached = converge(
            Configuration(hand, start), [task, posture], 1.0, damping=1e-8, limits=limits,
            max_steps=steps, tolerance=1e-7, min_steps=steps // 2 + 1,
            bounds=(hand.lower, hand.upper), before_step=approach, safety_break=False,
        )
        result = evaluate(hand, position, reached.q)
        if best is None or (result.passed, -result.pad_distance) > (
            best.passed, -best.pad_distance
        ):
            best = result
        if best.passed and best.pad_distance < 5e-4:
            break
    assert best is not None
    return best


def kapandji(hand: Hand, positions: tuple[int, ...] = POSITIONS) -> list[KapandjiResult]:
    """Solve the Kapandji test; one result per position (see :func:`solve_position`)."""
    return [solve_position(hand, p) for p in positions]
