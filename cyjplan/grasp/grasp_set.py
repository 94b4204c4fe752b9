"""Many grasps of one object in one posture as arrays: :class:`GraspSet`.

A set is what a dataset stores and a batch planner returns: ``q (B, nq)`` [rad], ``wrist (B, 4,
4)`` (the palm frame in the object frame, [m]), ``quality (B,)`` (Ferrari-Canny epsilon, L1),
``capacity (B,)`` (the largest mass the actuators hold [kg]), ``feasible (B,)`` and
``force_closure (B,)``, with the posture, the object and the joint names; optionally the
motion's pre-grasp and squeeze states. It saves to ``.npz`` (no pickles) and exports to
DexGraspNet's and DexGraspBench's layouts (:meth:`GraspSet.to_dexgraspnet`,
:meth:`GraspSet.to_dexgraspbench`; the layouts: ``docs/viewer.md``).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import InvalidInput
from .grasp import Grasp
from .grasp_format import GraspFormatError, ObjectReference, motion_states

FORMAT = "cyjplan.grasp_set"
VERSION = 1
_ARRAYS = ("q", "wrist", "quality", "capacity", "feasible", "force_closure")
_STATE_ARRAYS = ("pregrasp_q", "pregrasp_wrist", "squeeze_q", "squeeze_wrist")


class GraspEntry(NamedTuple):
    """One grasp of a :class:`GraspSet`.

    Attributes:
        q: Hand configuration [rad].
        wrist: Palm frame in the object frame, 4x4 [m].
        quality: Ferrari-Canny epsilon (L1).
        capacity: Largest mass the actuators hold [kg].
        feasible: Whether the actuators hold the object's mass.
        force_closure: Whether the contacts reach force closure.
    """

    q: np.ndarray
    wrist: np.ndarray
    quality: float
    capacity: float
    feasible: bool
    force_closure: bool


def _frozen(values: Any, dtype: Any = float) -> np.ndarray:
    out = np.array(values, dtype=dtype)
    out.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class GraspSet:
    """B grasps of one object in one posture (module docstring). Arrays are read-only.

    Attributes:
        posture: The posture id.
        object: The object held.
        q_names: Names of ``q``'s columns.
        q: Configurations (B, nq) [rad].
        wrist: Palm frames in the object frame (B, 4, 4) [m].
        quality: Ferrari-Canny epsilons (L1) (B,).
        capacity: Largest masses held (B,) [kg].
        feasible: Whether the actuators hold the object (B,).
        force_closure: Whether the contacts reach force closure (B,).
        pregrasp_q, pregrasp_wrist, squeeze_q, squeeze_wrist: The motion's pre-grasp and
            squeeze states, (B, nq) [rad] and (B, 4, 4) [m], or None.
    """

    posture: str
    object: ObjectReference
    q_names: tuple[str, ...]
    q: np.ndarray
    wrist: np.ndarray
    quality: np.ndarray
    capacity: np.ndarray
    feasible: np.ndarray
    force_closure: np.ndarray
    pregrasp_q: np.ndarray | None = field(default=None)
    pregrasp_wrist: np.ndarray | None = field(default=None)
    squeeze_q: np.ndarray | None = field(default=None)
    squeeze_wrist: np.ndarray | None = field(default=None)

    def __post_init__(self) -> None:
        count, nq = np.shape(self.q) if np.ndim(self.q) == 2 else (-1, -1)
        shapes = {"q": (count, len(self.q_names)), "wrist": (count, 4, 4), "quality": (count,),
                  "capacity": (count,), "feasible": (count,), "force_closure": (count,),
                  "pregrasp_q": (count, nq), "squeeze_q": (count, nq),
                  "pregrasp_wrist": (count, 4, 4), "squeeze_wrist": (count, 4, 4)}
        for name, shape in shapes.items():
            value = getattr(self, name)
            if value is None and name in _STATE_ARRAYS:
                continue
            dtype = bool if name in ("feasible", "force_closure") else float
            value = _frozen(value, dtype)
            if value.shape != shape:
                raise InvalidInput(f"GraspSet.{name}: expected shape {shape}, got {value.shape}")
            object.__setattr__(self, name, value)
        object.__setattr__(self, "q_names", tuple(self.q_names))
        if (self.pregrasp_q is None) != (self.squeeze_q is None):
            raise InvalidInput("GraspSet: give both the pre-grasp and the squeeze states or none")

    @classmethod
    def from_grasps(cls, grasps: Sequence[Grasp], q_names: Sequence[str],
                    obj: ObjectReference | Any = None, motions: Sequence[Any] | None = None,
                    scale: float | None = None) -> GraspSet:
        """A set of grasps of one object in one posture.

        Args:
            grasps: The grasps (at least one).
            q_names: Names of ``q``'s coordinates (``hand.q_names``).
            obj: The object (a :class:`~cyjplan.objects.GraspObject`, a reference or a
                catalogue name); the catalogue object the grasps name if None.
            motions: One motion per grasp (:func:`cyjplan.plan_motion`), for the pre-grasp
                and squeeze states.
            scale: The scale ``obj`` was read from its mesh file with [m per file unit]
                (None: found from the file, :meth:`ObjectReference.of`).
        """
        if not grasps:
            raise InvalidInput("GraspSet.from_grasps needs at least one grasp")
        if len({(g.posture, g.object) for g in grasps}) != 1:
            raise InvalidInput("a GraspSet holds grasps of one object in one posture")
        reference = obj if isinstance(obj, ObjectReference) else ObjectReference.of(
            grasps[0].object if obj is None else obj, scale)
        states: dict[str, Any] = {}
        if motions is not None:
            if len(motions) != len(grasps):
                raise InvalidInput(f"{len(motions)} motions for {len(grasps)} grasps")
            picked = [motion_states(m) for m in motions]
            for state in ("pregrasp", "squeeze"):
                states[f"{state}_q"] = [p[state][0] for p in picked]
                states[f"{state}_wrist"] = [p[state][1] for p in picked]
        return cls(grasps[0].posture, reference, tuple(q_names),
                   q=np.array([g.q for g in grasps]), wrist=np.array([g.wrist for g in grasps]),
                   quality=np.array([g.quality.epsilon_l1 for g in grasps]),
                   capacity=np.array([g.max_object_mass for g in grasps]),
                   feasible=np.array([g.feasible for g in grasps], dtype=bool),
                   force_closure=np.array([g.force_closure for g in grasps], dtype=bool),
                   **{k: np.array(v) for k, v in states.items()})

    # ---- a sequence of grasps ----------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.q)

    def __getitem__(self, index: Any) -> Any:
        """One :class:`GraspEntry` for an integer; a :class:`GraspSet` for a slice or mask."""
        if isinstance(index, int | np.integer):
            i = int(index)
            return GraspEntry(self.q[i], self.wrist[i], float(self.quality[i]),
                              float(self.capacity[i]), bool(self.feasible[i]),
                              bool(self.force_closure[i]))
        arrays: dict[str, Any] = {
            name: (None if getattr(self, name) is None else getattr(self, name)[index])
            for name in _ARRAYS + _STATE_ARRAYS}
        return GraspSet(self.posture, self.object, self.q_names, **arrays)

    @property
    def best_index(self) -> int:
        """Index of the best grasp: force closure and feasible first, then the largest quality."""
        score = np.stack([self.force_closure & self.feasible, self.quality])
        return int(np.lexsort(score[::-1])[-1])

    def best(self) -> GraspEntry:
        """The best grasp (:attr:`best_index`)."""
        return self[self.best_index]

    # ---- files -------------------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        """Write the set as ``.npz`` (no pickled objects: ``np.load`` reads it as is)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        header = {"format": FORMAT, "version": VERSION, "posture": self.posture,
                  "object": self.object.to_dict(), "q_names": list(self.q_names)}
        arrays = {name: getattr(self, name) for name in _ARRAYS + _STATE_ARRAYS
                  if getattr(self, name) is not None}
        with path.open("wb") as stream:
            np.savez(stream, header=np.array(json.dumps(header)), **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> GraspSet:
        """Read a set written by :meth:`save`.

        Raises:
            GraspFormatError: The file is unreadable or not the format.
        """
        try:
            with np.load(path, allow_pickle=False) as data:
                contents = {name: data[name] for name in data.files}
            header = json.loads(str(contents.pop("header")))
        except (OSError, ValueError, KeyError) as e:
            raise GraspFormatError("", f"cannot read {path} as a grasp set: {e}") from e
        if header.get("format") != FORMAT or header.get("version") != VERSION:
            raise GraspFormatError("header", f"expected {FORMAT!r} version {VERSION}")
        missing = [name for name in _ARRAYS if name not in contents]
        if missing:
            raise GraspFormatError(missing[0], "missing")
        try:
            return cls(header["posture"], ObjectReference.from_dict(header["object"]),
                       tuple(header["q_names"]), **contents)
        except (InvalidInput, TypeError, KeyError) as e:
            raise GraspFormatError("header", str(e)) from e

    # ---- other layouts -----------------------------------------------------------------------
    def _file_frame(self, wrist: np.ndarray) -> np.ndarray:
        """Wrist poses in the scaled mesh file's frame (the object frame minus its offset)."""
        out = np.array(wrist)
        out[:, :3, 3] -= np.asarray(self.object.frame_offset)
        return out

    def to_dexgraspnet(self, folder: str | Path) -> Path:
        """Write DexGraspNet's per-object file ``<object>_<scale>.npy``; returns its path.

        A dict (``np.load(path, allow_pickle=True).item()``, numpy alone) with ``trans (B,
        3)`` [m] and ``rot (B, 3, 3)``: the palm frame in the mesh file's frame scaled to
        metres; ``joint_angles (B, nq)`` [rad] in ``joint_names`` order; ``scale`` (the mesh
        file's scale to [m]); ``quality``, ``capacity``, ``feasible`` arrays.
        """
        wrist = self._file_frame(self.wrist)
        scale = f"{self.object.scale:.4f}".replace(".", "_")
        path = Path(folder) / f"{self.object.name}_{scale}.npy"
        path.parent.mkdir(parents=True, exist_ok=True)
        np.save(path, _record({"trans": wrist[:, :3, 3].copy(), "rot": wrist[:, :3, :3].copy(),
                       "joint_angles": np.array(self.q), "scale": float(self.object.scale),
                       "joint_names": list(self.q_names), "quality": np.array(self.quality),
                       "capacity": np.array(self.capacity), "feasible": np.array(self.feasible),
                       "object": self.object.name, "posture": self.posture}))
        return path

    def to_dexgraspbench(self, folder: str | Path) -> list[Path]:
        """Write DexGraspBench's files ``<folder>/<object>/<i>.npy``, one per grasp.

        Each a dict with ``obj_path``, ``obj_scale``, ``obj_pose`` (7: position [m],
        quaternion w x y z: the identity, the world being the mesh file's frame) and
        ``pregrasp_qpos``, ``grasp_qpos``, ``squeeze_qpos`` (7 + nq: the palm's position and
        quaternion (w x y z) in that frame, then the joints [rad]).

        Raises:
            InvalidInput: The set has no pre-grasp and squeeze states (build it with
                ``motions``).
        """
        if self.pregrasp_q is None or self.squeeze_q is None:
            raise InvalidInput("DexGraspBench needs pre-grasp and squeeze states: build the "
                               "set with GraspSet.from_grasps(..., motions=...)")
        states = {"pregrasp": (self.pregrasp_q, self.pregrasp_wrist), "grasp": (self.q, self.wrist),
                  "squeeze": (self.squeeze_q, self.squeeze_wrist)}
        qpos = {name: np.hstack([_poses7(self._file_frame(np.asarray(w))), q])
                for name, (q, w) in states.items()}
        out = []
        for i in range(len(self)):
            path = Path(folder) / self.object.name / f"{i}.npy"
            path.parent.mkdir(parents=True, exist_ok=True)
            np.save(path, _record({"obj_path": self.object.mesh,
                                   "obj_scale": float(self.object.scale),
                                   "obj_pose": np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
                                   **{f"{name}_qpos": v[i] for name, v in qpos.items()}}))
            out.append(path)
        return out


def _record(values: dict[str, Any]) -> np.ndarray:
    """A dict as the 0-d object array ``np.save`` writes it as (``.item()`` reads it back)."""
    out = np.empty((), dtype=object)
    out[()] = values
    return out


def _poses7(wrist: np.ndarray) -> np.ndarray:
    """(B, 7) position [m] and quaternion (w, x, y, z) of (B, 4, 4) poses."""
    out = np.zeros((len(wrist), 7))
    for i, pose in enumerate(wrist):
        x, y, z, w = pin.Quaternion(pose[:3, :3]).coeffs()
        out[i] = [*pose[:3, 3], w, x, y, z]
    return out
