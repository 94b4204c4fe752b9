r"""Tendons through the hand model: anchor sites derived from the spec, lengths, moment arms.

:mod:`~cyjplan.tendons.channels` describes each tendon as joint crossings (Eq. 9-10) in a
joint's plane. :class:`TendonModel` puts those crossings into a
:class:`~cyjplan.model.spec.HandSpec`: one site per anchor, on the right link, so that the
tendon, as straight segments between its sites (a MuJoCo spatial tendon), is exactly the
channel map's Eq. (9) plus a constant.

**The plane of a crossing.** For joint :math:`j` with unit axis :math:`a` (in its joint
frame, which is the child link's frame at zero angle), the crossing lies in the plane through
the joint origin perpendicular to :math:`a`. In it, *along* is the child link's direction
(towards its next joint, else along its capsule, else its x axis) projected into the plane,
and the *flexor side* is :math:`n = a \times \text{along}`: where a positive joint angle turns
the child (palmar for a finger's flexion joints, radial for its ab/ad). A routing's anchor
points :meth:`~cyjplan.tendons.routing.JointRouting.anchor_points` ``(x, y)`` become
``x along + y side`` with side :math:`+n` (``"flexor"``) or :math:`-n` (``"extensor"``): the
parent anchor in the parent link, the child anchor in the child link. Rotating the child by
:math:`\theta` about :math:`a` then puts the two at exactly the distance of Eq. (9).

A *roll* (the thumb CMC rotation, about the metacarpal's own axis) has the child's direction
along the axis: there *along* is the child's palmar direction (:math:`-z`) projected into the
plane, and the plane moves along the axis to the start of the child's capsule, so that the
child anchor is a hole in the bone rather than in the joint.

**Joints a tendon does not list.** A tendon must not change length with a joint it does not
cross in the channel map. Between two listed crossings, for each joint it passes without
acting on it (the thumb CMC rotation, for the thumb's middle and distal flexors and
extensors), the tendon runs through a site on that joint's axis (at the joint origin, fixed
to the child link): a point on the axis keeps its distance to every point of either link.
The path starts at the first crossing's parent anchor: a finger flexor's first anchor is on
the MCP knuckle, which turns with ab/ad, so its length does not depend on ab/ad (the run
from the forearm is outside the model; a palm guide before it would have to lie on the ab/ad
axis, which would force the tendon back on itself).

**Length.** The site path's length is the sum of the crossings' Eq. (9) segments and of
segments between sites that no listed joint separates, which are constant:

.. math::

    L_c(\theta) = \sum_{\text{crossings}} l_{c,j}(\theta_j) + L_{c,0}, \qquad
    \frac{\partial L_c}{\partial \theta} = M_c(\theta),

so the moment arms are those of :func:`~cyjplan.tendons.channels.moment_arms_full`. In model
coordinates :math:`R = M E` with the coupling :math:`\theta = E q`.

Units: [m], [rad], [N], [N.m].
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ModelError, UnknownName
from ..model.mjcf import SpatialTendon, TendonSite
from ..model.spec import JOINT_NAMES, Box, Capsule, HandSpec, Joint
from .actuation_spec import ActuationSpec, Channel, Spring, default_actuation_spec
from .crossings import Crossing, check_angles

_DEGENERATE = 0.25
"""A link direction whose projection into a joint's plane is shorter than this (its angle
to the axis below 14.5 deg) counts as along the axis: the joint is a roll."""

_PALMAR = np.array([0.0, 0.0, -1.0])
_X = np.array([1.0, 0.0, 0.0])


def rpy_matrix(rpy: Sequence[float]) -> NDArray[np.float64]:
    """Rotation of URDF roll-pitch-yaw angles, :math:`R_z(y) R_y(p) R_x(r)`.

    Args:
        rpy: Roll, pitch, yaw in [rad].

    Returns:
        The 3x3 rotation matrix.
    """
    cr, sr = math.cos(rpy[0]), math.sin(rpy[0])
    cp, sp = math.cos(rpy[1]), math.sin(rpy[1])
    cy, sy = math.cos(rpy[2]), math.sin(rpy[2])
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


@dataclass(frozen=True)
class CrossingPlane:
    r"""The plane in which tendons cross a joint, in the joint frame (= child frame at zero).

    Attributes:
        joint: The joint's name.
        origin: Point of the joint axis the plane passes through, in [m].
        axis: Unit joint axis.
        along: Unit direction of the child link in the plane.
        flexor_side: Unit :math:`a \times` along: where a positive joint angle turns the child.
        roll: Whether the child link points along the axis (the plane's *along* is then its
            palmar direction).
    """

    joint: str
    origin: tuple[float, float, float]
    axis: tuple[float, float, float]
    along: tuple[float, float, float]
    flexor_side: tuple[float, float, float]
    roll: bool

    def point(self, x: float, y: float, side: str) -> NDArray[np.float64]:
        """The point ``x`` along and ``y`` towards ``side`` (``"flexor"``/``"extensor"``), [m]."""
        sign = 1.0 if side == "flexor" else -1.0
        return (
            np.array(self.origin)
            + x * np.array(self.along)
            + y * sign * np.array(self.flexor_side)
        )


def _unit(vector: NDArray[np.float64]) -> NDArray[np.float64]:
    return vector / np.linalg.norm(vector)


def _as_tuple(vector: NDArray[np.float64]) -> tuple[float, float, float]:
    return (float(vector[0]), float(vector[1]), float(vector[2]))


def _child_direction(spec: HandSpec, joint: Joint) -> NDArray[np.float64]:
    """Direction of the child link in its own frame: to its next joint, its capsule, or x."""
    for following in spec.joints:
        if following.parent == joint.child and np.linalg.norm(following.xyz) > 1e-9:
            return _unit(np.array(following.xyz))
    shape = spec.link(joint.child).shape
    if isinstance(shape, Capsule) and shape.length > 1e-9:
        return _unit(np.subtract(shape.end, shape.start))
    return _X.copy()


def crossing_plane(spec: HandSpec, joint_name: str) -> CrossingPlane:
    """The crossing plane of a joint of ``spec`` (see the module docstring).

    Args:
        spec: The hand.
        joint_name: One of ``spec.joint_names``.

    Returns:
        The plane, in the joint frame.
    """
    joints = {joint.name: joint for joint in spec.joints}
    if joint_name not in joints:
        raise UnknownName("joint", joint_name, spec.joint_names)
    joint = joints[joint_name]
    axis = _unit(np.array(joint.axis))

    def project(vector: NDArray[np.float64]) -> NDArray[np.float64]:
        return vector - float(vector @ axis) * axis

    along = project(_child_direction(spec, joint))
    roll = bool(np.linalg.norm(along) < _DEGENERATE)
    origin = np.zeros(3)
    if roll:
        along = project(_PALMAR)
        if np.linalg.norm(along) < _DEGENERATE:
            along = project(_X)
        shape = spec.link(joint.child).shape
        if isinstance(shape, Capsule):
            origin = float(np.array(shape.start) @ axis) * axis
    along = _unit(along)
    side = np.cross(axis, along)
    return CrossingPlane(
        joint_name, _as_tuple(origin), _as_tuple(axis), _as_tuple(along), _as_tuple(side), roll
    )


@dataclass(frozen=True)
class TendonPath:
    """A tendon as sites on the hand's links.

    Attributes:
        name: The channel or spring name.
        sites: The anchors in order, proximal end first (each a
            :class:`~cyjplan.model.mjcf.TendonSite`, positions in its link frame [m]).
        roles: Per site, ``(joint, role)``: role ``"parent"`` / ``"child"`` for the anchors
            before / after a listed crossing of ``joint``, ``"axis"`` for the pass through the
            axis of a joint the tendon does not act on.
        constant_length: Length of the segments no listed joint separates, in [m].
    """

    name: str
    sites: tuple[TendonSite, ...]
    roles: tuple[tuple[str, str], ...]
    constant_length: float


class TendonModel:
    """The 32 channels and the springs routed through a hand spec.

    Joint-angle arguments ``theta`` are the 21 joint angles in [rad] in ``spec.joint_names``
    order (``Hand.joint_names``), shape ``(..., 21)``.

    Args:
        spec: The hand.
        actuation_spec: The channels and springs (default: ``actuation.toml``'s).

    Attributes:
        spec: The hand.
        actuation_spec: The actuation spec the channels and springs come from.
        channels: The channel records, in :func:`~cyjplan.tendons.channels.channels` order.
        springs: The spring records.
        paths: ``{tendon name: TendonPath}`` for every channel and spring.
    """

    def __init__(self, spec: HandSpec, actuation_spec: ActuationSpec | None = None):
        if set(spec.joint_names) != set(JOINT_NAMES):
            raise ModelError(
                f"the tendons route across the joints {JOINT_NAMES}; the spec has "
                f"{spec.joint_names}"
            )
        self.spec = spec
        self.actuation_spec = actuation_spec or default_actuation_spec()
        self.channels: tuple[Channel, ...] = self.actuation_spec.channels
        self.springs: tuple[Spring, ...] = self.actuation_spec.springs
        self._tables = self.actuation_spec.tables
        # spec order -> JOINT_NAMES order (the layout of the crossing tables)
        self._order = np.array([spec.joint_names.index(name) for name in JOINT_NAMES])
        self._identity = bool(np.all(self._order == np.arange(len(JOINT_NAMES))))
        self._joints = {joint.name: joint for joint in spec.joints}
        self._links = {link.name: link for link in spec.links}
        self._placements = self._zero_placements()
        self._planes = {name: crossing_plane(spec, name) for name in spec.joint_names}
        paths = [self._path(record.name, record.crossings) for record in self.channels]
        paths += [self._path(record.name, record.crossings) for record in self.springs]
        self.paths: Mapping[str, TendonPath] = MappingProxyType({p.name: p for p in paths})
        if len(self.paths) != len(paths):
            raise ModelError("channel and spring names must be unique")
        names = [site.name for path in paths for site in path.sites]
        clash = set(names) & set(spec.site_names)
        if len(set(names)) != len(names) or clash:
            raise ModelError(f"tendon site names must be unique (clash: {sorted(clash)})")
        self._channel_constants = np.array(
            [self.paths[c.name].constant_length for c in self.channels]
        )
        self._spring_constants = np.array(
            [self.paths[s.name].constant_length for s in self.springs]
        )

    # ---- geometry ---------------------------------------------------------------------------
    def _zero_placements(self) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """``{link: (R, p)}`` of every link frame in the palm frame at zero joint angles."""
        root = self.spec.links[0].name
        placements = {root: (np.eye(3), np.zeros(3))}
        for joint in self.spec.joints:
            if joint.parent not in placements:
                raise ModelError(f"joint {joint.name} comes before its parent {joint.parent}")
            R, p = placements[joint.parent]
            placements[joint.child] = (R @ rpy_matrix(joint.rpy), p + R @ np.array(joint.xyz))
        return placements

    def _palm_point(self, site: TendonSite) -> NDArray[np.float64]:
        R, p = self._placements[site.body]
        return p + R @ np.array(site.position)

    def _between(self, distal: Joint, proximal: Joint) -> list[Joint]:
        """Joints from ``proximal``'s child down to ``distal``'s parent, proximal first."""
        skipped: list[Joint] = []
        link = distal.parent
        while link != proximal.child:
            joint = next((j for j in self.spec.joints if j.child == link), None)
            if joint is None:
                raise ModelError(
                    f"{distal.name} is not distal to {proximal.name}: a tendon's crossings "
                    "must lie on one chain"
                )
            skipped.append(joint)
            link = joint.parent
        return skipped[::-1]

    def _path(self, name: str, crossings: tuple[Crossing, ...]) -> TendonPath:
        index = {joint: i for i, joint in enumerate(self.spec.joint_names)}
        ordered = sorted(crossings, key=lambda crossing: index[crossing[0]])
        sites: list[TendonSite] = []
        roles: list[tuple[str, str]] = []
        previous: Joint | None = None
        for joint_name, routing in ordered:
            joint = self._joints[joint_name]
            if previous is not None:
                for skipped in self._between(joint, previous):
                    sites.append(TendonSite(f"{name}.{skipped.name}.axis", skipped.child,
                                            (0.0, 0.0, 0.0)))
                    roles.append((skipped.name, "axis"))
            plane = self._planes[joint_name]
            (x1, y1), (x2, y2) = routing.anchor_points()
            parent = np.array(joint.xyz) + rpy_matrix(joint.rpy) @ plane.point(x1, y1,
                                                                               routing.side)
            child = plane.point(x2, y2, routing.side)
            sites.append(TendonSite(f"{name}.{joint_name}.parent", joint.parent,
                                    _as_tuple(parent)))
            sites.append(TendonSite(f"{name}.{joint_name}.child", joint.child, _as_tuple(child)))
            roles += [(joint_name, "parent"), (joint_name, "child")]
            segment = float(np.linalg.norm(self._palm_point(sites[-1])
                                           - self._palm_point(sites[-2])))
            if abs(segment - float(routing.length(0.0))) > 1e-12:
                raise ModelError(f"{name}: the {joint_name} anchors do not reproduce Eq. (9)")
            previous = joint
        constant = 0.0
        for i in range(len(sites) - 1):
            if roles[i][1] == "parent":  # the crossing segment itself, counted by Eq. (9)
                continue
            constant += float(np.linalg.norm(self._palm_point(sites[i + 1])
                                             - self._palm_point(sites[i])))
        return TendonPath(name, tuple(sites), tuple(roles), constant)

    def crossing_plane(self, joint: str) -> CrossingPlane:
        """The crossing plane of ``joint`` (in its joint frame)."""
        if joint not in self._planes:
            raise UnknownName("joint", joint, self.spec.joint_names)
        return self._planes[joint]

    def sites(self) -> tuple[TendonSite, ...]:
        """Every tendon site, channel by channel then spring by spring."""
        return tuple(site for path in self.paths.values() for site in path.sites)

    def site_depth(self, site: TendonSite) -> float | None:
        """How deep a site lies inside its link's collision shape, in [m].

        Returns:
            Positive inside, 0 on the surface, negative outside; None if the link has no
            shape (the MCP knuckle, ``thumb_abduction`` and ``thumb_flexion`` housings).
        """
        shape = self._links[site.body].shape
        point = np.array(site.position)
        if isinstance(shape, Capsule):
            start, end = np.array(shape.start), np.array(shape.end)
            segment = end - start
            t = float(np.clip((point - start) @ segment / max(segment @ segment, 1e-18), 0, 1))
            return shape.radius - float(np.linalg.norm(point - start - t * segment))
        if isinstance(shape, Box):
            return float(np.min(np.array(shape.size) / 2 - np.abs(point - np.array(shape.center))))
        return None

    # ---- names ------------------------------------------------------------------------------
    @cached_property
    def channel_names(self) -> tuple[str, ...]:
        """Names of :attr:`channels`, in order."""
        return tuple(c.name for c in self.channels)

    @cached_property
    def spring_names(self) -> tuple[str, ...]:
        """Names of :attr:`springs`, in order."""
        return tuple(s.name for s in self.springs)

    def channel(self, name: str) -> Channel:
        """The channel called ``name``.

        Raises:
            UnknownName: With the valid channel names.
        """
        for record in self.channels:
            if record.name == name:
                return record
        raise UnknownName("channel", name, self.channel_names)

    def path(self, name: str) -> TendonPath:
        """The site path of a channel or spring.

        Raises:
            UnknownName: With the valid tendon names.
        """
        if name not in self.paths:
            raise UnknownName("tendon", name, tuple(self.paths))
        return self.paths[name]

    def travel(self, name: str) -> float:
        """Length change of a channel or spring over its joints' spec ranges, in [m].

        Each crossing is monotone over its range (:meth:`JointRouting.travel` checks), so
        the largest length change is the sum of the crossings' travels.
        """
        crossings: dict[str, tuple[Crossing, ...]] = {c.name: c.crossings for c in self.channels}
        crossings.update({s.name: s.crossings for s in self.springs})
        if name not in crossings:
            raise UnknownName("tendon", name, tuple(crossings))
        return sum(
            routing.travel(self._joints[joint].lower, self._joints[joint].upper)
            for joint, routing in crossings[name]
        )

    # ---- kinematics ---------------------------------------------------------------------------
    def _internal(self, theta: ArrayLike) -> NDArray[np.float64]:
        array = np.asarray(theta, dtype=float)
        check_angles(array, "the spec's joint")
        return array if self._identity else array[..., self._order]

    def _spec_columns(self, matrix: NDArray[np.float64]) -> NDArray[np.float64]:
        if self._identity:
            return matrix
        out = np.empty_like(matrix)
        out[..., self._order] = matrix
        return out

    def lengths(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Site-path length of every channel, in [m], shape ``(..., 32)``."""
        return self._tables.channels.lengths(self._internal(theta)) + self._channel_constants

    def jacobian(self, theta: ArrayLike) -> NDArray[np.float64]:
        r""":math:`M = \partial L / \partial \theta`, [m/rad], shape ``(..., 32, 21)``."""
        return self._spec_columns(self._tables.channels.jacobian(self._internal(theta)))

    def spring_lengths(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Site-path length of every spring, in [m], shape ``(..., n_springs)``."""
        return self._tables.springs.lengths(self._internal(theta)) + self._spring_constants

    def spring_jacobian(self, theta: ArrayLike) -> NDArray[np.float64]:
        r""":math:`M_s = \partial L_s / \partial \theta`, [m/rad], ``(..., n_springs, 21)``."""
        return self._spec_columns(self._tables.springs.jacobian(self._internal(theta)))

    def spring_tensions(self, theta: ArrayLike) -> NDArray[np.float64]:
        r"""Spring tensions :math:`\max(0, t_0 + k (l - l(0)))`, in [N]."""
        return self._tables.spring_tensions(self._internal(theta))

    def spring_torques(self, theta: ArrayLike) -> NDArray[np.float64]:
        r"""Joint torques of the springs :math:`-M_s^T t_s`, in [N.m], shape ``(..., 21)``."""
        return self._spec_columns(self._tables.spring_torques(self._internal(theta)))

    # ---- MJCF -------------------------------------------------------------------------------
    def mjcf_tendons(self) -> tuple[SpatialTendon, ...]:
        """The channels and springs as MuJoCo spatial tendons (channels first).

        A spring's ``springlength`` is its open-hand length minus preload / stiffness, so
        MuJoCo's spring force :math:`k (L - L_{spring})` is the spring law's tension while the
        spring is taut.
        """
        out = [
            SpatialTendon(c.name, c.kind, self.paths[c.name].sites) for c in self.channels
        ]
        zero = np.zeros(len(JOINT_NAMES))
        for spring, length in zip(self.springs, self.spring_lengths(zero), strict=True):
            if spring.stiffness > 0.0:
                rest = float(length) - spring.preload / spring.stiffness
                out.append(
                    SpatialTendon(spring.name, "spring", self.paths[spring.name].sites,
                                  spring.stiffness, rest)
                )
            else:
                out.append(SpatialTendon(spring.name, "spring", self.paths[spring.name].sites))
        return tuple(out)

    def __repr__(self) -> str:
        return (
            f"TendonModel({self.spec.name!r}, {len(self.channels)} channels, "
            f"{len(self.springs)} springs, {len(self.sites())} sites)"
        )

