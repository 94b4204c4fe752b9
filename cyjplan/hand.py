"""The CYJ Hand-0 as a Pinocchio model: :func:`load_hand` and :class:`Hand`."""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from .exceptions import InvalidInput, ModelError, UnknownName
from .model.inertia import segment_rotation
from .model.spec import DIGITS, Box, Capsule, HandSpec, load_spec
from .paths import robot_dir
from .tendons.actuation import Actuation
from .tendons.actuation_spec import ActuationSpec, default_actuation_spec
from .tendons.channels import Channel
from .tendons.model import TendonModel

Q_MARGIN = 2.0 * np.pi
"""How far beyond a joint's range a configuration may go [rad] (:meth:`Hand.check_q`)."""

_REFERENCE_FRAMES = {
    "local": pin.LOCAL,
    "world": pin.WORLD,
    "local_world_aligned": pin.LOCAL_WORLD_ALIGNED,
}


class Hand:
    """The hand: Pinocchio model, collision model, joint and frame names.

    Configuration vectors ``q`` are in the model's own coordinates: 17 when coupled (each DIP
    is a mimic joint following its PIP, Eq. 1), 21 when uncoupled. All angles in [rad], all
    positions in [m], expressed in the palm frame (x distal, y radial, z dorsal).

    Attributes:
        spec: The hand specification everything is derived from.
        coupled: Whether DIP = k PIP is built into the model.
        model: The ``pinocchio.Model``.
        collision_model: A ``pinocchio.GeometryModel`` of capsules and the palm box, with the
            collision pairs that can touch (adjacent links excluded).
        urdf_path: The URDF the model was built from.
        mjcf_path: The matching MuJoCo model.
        actuation_spec: The actuator side (default: ``robots/cyj_hand0/actuation.toml``):
            channels and routing, springs, tendon, motor and SMA modules, pin map, PWM period.
    """

    def __init__(
        self,
        spec: HandSpec,
        urdf_path: Path,
        mjcf_path: Path,
        coupled: bool = True,
        actuation_spec: ActuationSpec | None = None,
    ):
        self.spec = spec
        self.actuation_spec = actuation_spec or default_actuation_spec()
        self.coupled = coupled
        self.urdf_path = urdf_path
        self.mjcf_path = mjcf_path
        try:
            self.model = pin.buildModelFromUrdf(str(urdf_path), mimic=coupled)
        except (RuntimeError, ValueError) as e:
            raise ModelError(f"Pinocchio cannot build {urdf_path}: {e}") from e
        self.data = self.model.createData()
        self.joint_names: tuple[str, ...] = spec.joint_names
        self._expansion = self._build_expansion()
        coordinates = [n for n in self.joint_names if not (coupled and self._is_mimic(n))]
        # q_names[i] names coordinate q[i] (Pinocchio orders them by its tree traversal).
        self.q_names: tuple[str, ...] = tuple(sorted(coordinates, key=self._q_index))
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.lower.flags.writeable = False
        self.upper.flags.writeable = False
        self._q_low, self._q_high = self.lower - Q_MARGIN, self.upper + Q_MARGIN
        self.frame_names: tuple[str, ...] = tuple(
            [link.name for link in spec.links] + list(spec.site_names)
        )
        self._frame_ids = {name: self.model.getFrameId(name) for name in self.frame_names}
        self.collision_model = self._build_collision_model()
        self._self_data: pin.GeometryData | None = None  # built on the first self query
        self._self_names: list[tuple[str, str]] | None = None
        self._self_nearest = 0
        # coal completes some shape data on a shape's first distance query, which moves
        # later GJK answers by ~1e-6 m: query once here so that no result depends on
        # whether anything ran before it in the process
        pin.computeDistances(self.model, self.model.createData(), self.collision_model,
                             self.collision_model.createData(), pin.neutral(self.model))

    # ---- names and coordinates -------------------------------------------------------------
    @property
    def nq(self) -> int:
        """Number of configuration coordinates (17 coupled, 21 uncoupled)."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Number of velocity coordinates (equal to :attr:`nq`)."""
        return int(self.model.nv)

    @property
    def digits(self) -> tuple[str, ...]:
        """The five digits, thumb to little."""
        return DIGITS

    def digit_joints(self, digit: str) -> tuple[str, ...]:
        """The joint names of one digit (all of them, mimic DIP included)."""
        if digit not in DIGITS:
            raise UnknownName("digit", digit, DIGITS)
        return tuple(n for n in self.joint_names if n.startswith(f"{digit}_"))

    def _is_mimic(self, name: str) -> bool:
        return any(j.name == name and j.mimic is not None for j in self.spec.joints)

    def _build_expansion(self) -> np.ndarray:
        """Matrix E (21 x nq) with full joint angles = E q (the coupling, Eq. 1)."""
        E = np.zeros((len(self.joint_names), self.model.nq))
        for row, joint in enumerate(self.spec.joints):
            if self.coupled and joint.mimic is not None:
                source, k = joint.mimic
                E[row, self._q_index(source)] = k
            else:
                E[row, self._q_index(joint.name)] = 1.0
        return E

    def _q_index(self, name: str) -> int:
        if not self.model.existJointName(name):
            raise UnknownName("joint", name, self.joint_names)
        return int(self.model.joints[self.model.getJointId(name)].idx_q)

    @property
    def coupling_matrix(self) -> np.ndarray:
        """E (21 x nv): joint velocities of all 21 joints = E v, in :attr:`joint_names` order."""
        return self._expansion.copy()

    def joint_index(self, name: str) -> int:
        """Index of joint ``name`` in ``q``. A coupled DIP has none: use its PIP."""
        if name not in self.joint_names:
            raise UnknownName("joint", name, self.joint_names)
        if name not in self.q_names:
            raise UnknownName("configuration coordinate", name, self.q_names)
        return self._q_index(name)

    def check_q(self, q: np.ndarray) -> np.ndarray:
        """Return ``q`` as a float array of shape (nq,), or raise :class:`InvalidInput`.

        ``q`` must be real numbers [rad], finite, within :data:`Q_MARGIN` of the joint limits.
        """
        try:
            given = np.asarray(q)
            if given.dtype.kind not in "biuf":
                raise TypeError(f"dtype {given.dtype}")
            array = np.asarray(given, dtype=float)
        except (TypeError, ValueError, OverflowError) as e:
            raise InvalidInput(f"q must be an array of ({self.nq},) real numbers [rad], got "
                               f"{type(q).__name__}: {e}") from e
        if array.shape != (self.nq,):
            raise InvalidInput(f"q must have shape ({self.nq},), got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise InvalidInput(f"q has non-finite values: {array}")
        outside = (array < self._q_low) | (array > self._q_high)
        if np.any(outside):
            i = int(np.flatnonzero(outside)[0])
            low, high = self._q_low[i], self._q_high[i]
            raise InvalidInput(f"q[{i}] ({self.q_names[i]}) = {array[i]!r} rad is outside the "
                               f"allowed {low:.3f}..{high:.3f} rad (the joint's range widened "
                               "by 2 pi)")
        return array

    def joint_angles(self, q: np.ndarray) -> np.ndarray:
        """All 21 joint angles [rad] in :attr:`joint_names` order (coupled DIPs computed)."""
        return self._expansion @ self.check_q(q)

    def joint_values(self, q: np.ndarray) -> dict[str, float]:
        """``{joint name: angle [rad]}`` for all 21 joints."""
        return dict(zip(self.joint_names, self.joint_angles(q).tolist(), strict=True))

    def q_from_joints(self, values: Mapping[str, float]) -> np.ndarray:
        """Build ``q`` from ``{joint name: angle [rad]}``; joints not named are 0.

        In the coupled model a DIP value must equal k times its PIP (within 1e-9 rad) or be
        left out.
        """
        q = np.zeros(self.nq)
        for name, value in values.items():
            if name not in self.joint_names:
                raise UnknownName("joint", name, self.joint_names)
            if name in self.q_names:
                q[self._q_index(name)] = float(value)
        full = self._expansion @ q
        for name, value in values.items():
            row = self.joint_names.index(name)
            if abs(full[row] - float(value)) > 1e-9:
                raise InvalidInput(
                    f"{name}={value:.6g} rad breaks the coupling DIP = {self.spec.coupling_k} PIP"
                    f" (expected {full[row]:.6g})"
                )
        return q

    def neutral(self) -> np.ndarray:
        """The open hand: all joints at 0 [rad]."""
        return np.zeros(self.nq)

    @property
    def pose_names(self) -> tuple[str, ...]:
        """Names of the poses defined in the spec."""
        return tuple(self.spec.poses)

    def pose(self, name: str) -> np.ndarray:
        """Configuration of a named pose of the spec (``open``, ``fist``, ...)."""
        if name not in self.spec.poses:
            raise UnknownName("pose", name, self.pose_names)
        values = dict(self.spec.poses[name])
        if self.coupled:
            values = {n: v for n, v in values.items() if n in self.q_names}
        else:
            for joint in self.spec.joints:
                if joint.mimic is not None and joint.name not in values:
                    values[joint.name] = joint.mimic[1] * values.get(joint.mimic[0], 0.0)
        return self.q_from_joints(values)

    def within_limits(self, q: np.ndarray, tolerance: float = 1e-7) -> bool:
        """Whether every joint (DIPs included) is within its range, ``tolerance`` in [rad]."""
        angles = self.joint_angles(q)
        lower = np.array([j.lower for j in self.spec.joints])
        upper = np.array([j.upper for j in self.spec.joints])
        return bool(np.all(angles >= lower - tolerance) and np.all(angles <= upper + tolerance))

    # ---- kinematics --------------------------------------------------------------------------
    def frame_id(self, name: str) -> int:
        """Pinocchio frame index of a named frame (link or site)."""
        try:
            return self._frame_ids[name]
        except KeyError:
            raise UnknownName("frame", name, self.frame_names) from None

    def fk(self, q: np.ndarray) -> dict[str, pin.SE3]:
        """Placements of every named frame (links and sites) in the palm frame [m]."""
        q = self.check_q(q)
        pin.framesForwardKinematics(self.model, self.data, q)
        return {name: self.data.oMf[fid].copy() for name, fid in self._frame_ids.items()}

    def frame_placement(self, q: np.ndarray, frame: str) -> pin.SE3:
        """Placement of one named frame in the palm frame [m]."""
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, self.check_q(q))
        return self.data.oMf[fid].copy()

    def frame_jacobian(
        self, q: np.ndarray, frame: str, reference: str = "local_world_aligned"
    ) -> np.ndarray:
        """Frame Jacobian (6 x nv), linear rows first, [m/rad] and [rad/rad].

        Args:
            q: Configuration [rad].
            frame: A name from :attr:`frame_names`.
            reference: ``"local"``, ``"world"`` or ``"local_world_aligned"``.
        """
        fid = self.frame_id(frame)
        if reference not in _REFERENCE_FRAMES:
            raise UnknownName("reference frame", reference, _REFERENCE_FRAMES)
        q = self.check_q(q)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        return pin.getFrameJacobian(self.model, self.data, fid, _REFERENCE_FRAMES[reference])

    # ---- tendons ----------------------------------------------------------------------------
    @cached_property
    def tendons(self) -> TendonModel:
        """The 32 channels and the springs routed through this hand (:mod:`cyjplan.tendons`)."""
        return TendonModel(self.spec, self.actuation_spec)

    @cached_property
    def actuation(self) -> Actuation:
        """The hand's actuation model (:class:`~cyjplan.tendons.actuation.Actuation`), built once.

        Zero lengths [m], roles, antagonists, holding tensions [N], the vectorised tendon table,
        the equilibrium solver, and the spec's motor and SMA parameters, tendon stiffness
        [N/m], springs, pin map and PWM period [s].
        """
        return Actuation(self)

    @property
    def channels(self) -> tuple[Channel, ...]:
        """The 32 actuator channels: 15 motor (flexors) then 17 SMA."""
        return self.tendons.channels

    def channel(self, name: str) -> Channel:
        """The channel called ``name``; :class:`UnknownName` lists the valid ones."""
        return self.tendons.channel(name)

    def tendon_lengths(self, q: np.ndarray) -> np.ndarray:
        """Length of every channel's tendon (its MJCF site path) [m], (32,), channel order."""
        return self.tendons.lengths(self.joint_angles(q))

    def moment_arms(self, q: np.ndarray) -> np.ndarray:
        """R = d(tendon length)/dq [m/rad], (32, nv): M E, the coupling's chain rule."""
        return self.tendons.jacobian(self.joint_angles(q)) @ self._expansion

    # ---- collision ---------------------------------------------------------------------------
    def _build_collision_model(self) -> pin.GeometryModel:
        geometry = pin.GeometryModel()
        index: dict[str, int] = {}
        for link in self.spec.links:
            if link.shape is None:
                continue
            frame = self.model.frames[self.model.getFrameId(link.name)]
            if isinstance(link.shape, Capsule):
                start, end = np.array(link.shape.start), np.array(link.shape.end)
                shape = coal.Capsule(link.shape.radius, link.shape.length)
                local = pin.SE3(segment_rotation(start, end), 0.5 * (start + end))
            elif isinstance(link.shape, Box):
                shape = coal.Box(*link.shape.size)
                local = pin.SE3(np.eye(3), np.array(link.shape.center))
            obj = pin.GeometryObject(
                f"{link.name}_collision", frame.parentJoint, self.model.getFrameId(link.name),
                frame.placement * local, shape,
            )
            index[link.name] = geometry.addGeometryObject(obj)
        excluded = set(self.spec.excluded_pairs())
        names = sorted(index)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                if (a, b) not in excluded:
                    geometry.addCollisionPair(pin.CollisionPair(index[a], index[b]))
        return geometry

    def self_distances(self, q: np.ndarray) -> dict[tuple[str, str], float]:
        """Signed distance [m] of every checked link pair (negative = penetration)."""
        data = self._self_query(q)
        return {pair: float(result.min_distance)
                for pair, result in zip(self._pair_names(), data.distanceResults, strict=True)}

    def min_self_distance(self, q: np.ndarray) -> tuple[float, tuple[str, str]]:
        """Smallest self distance [m] over the checked pairs, and that pair (the first one)."""
        data = self._self_query(q)
        k = self._self_nearest
        return float(data.distanceResults[k].min_distance), self._pair_names()[k]

    def _self_query(self, q: np.ndarray) -> pin.GeometryData:
        """Every checked pair's distance at ``q``, in geometry data kept for these queries.

        Its pairs start from GJK's default guess every time (no cached guess), so a result
        is the one fresh data gives, bit for bit, whatever was asked before.
        """
        q = self.check_q(q)
        geometry = self.collision_model
        data = self._self_data
        if data is None or len(data.distanceResults) != len(geometry.collisionPairs):
            data = geometry.createData()
            with warnings.catch_warnings():  # coal marks the flag deprecated; it still decides
                warnings.simplefilter("ignore", DeprecationWarning)
                for request in data.distanceRequests:
                    request.enable_cached_gjk_guess = False
            self._self_data, self._self_names = data, None
        self._self_nearest = int(pin.computeDistances(self.model, self.data, geometry, data, q))
        return data

    def _pair_names(self) -> list[tuple[str, str]]:
        """The checked pairs' link names, ``collision_model``'s order."""
        if self._self_names is None:
            objects = self.collision_model.geometryObjects
            self._self_names = [
                (objects[p.first].name.removesuffix("_collision"),
                 objects[p.second].name.removesuffix("_collision"))
                for p in self.collision_model.collisionPairs]
        return self._self_names

    def __repr__(self) -> str:
        kind = "coupled" if self.coupled else "uncoupled"
        return f"Hand({self.spec.name!r}, {kind}, nq={self.nq})"


def load_hand(coupled: bool = True) -> Hand:
    """Load the CYJ Hand-0.

    Args:
        coupled: Build DIP = k PIP (Eq. 1) into the model as mimic joints (nq = 17); with
            False every joint is independent (nq = 21).
    """
    folder = robot_dir("cyj_hand0")
    spec = load_spec(folder / "hand.toml")
    actuation = default_actuation_spec()  # robots/cyj_hand0/actuation.toml, read once
    return Hand(spec, folder / f"{spec.name}.urdf", folder / f"{spec.name}.xml", coupled,
                actuation)
