"""Approximate convex decomposition of a concave mesh by CoACD, cached on disk.

CoACD (Wei et al., "Approximate convex decomposition for 3D meshes with collision-aware
concavity and tree search", SIGGRAPH 2022) cuts a mesh into convex hulls whose concavity stays
under a threshold, so that contacts on the hulls lie near the real surface. It takes seconds to
minutes, so the hulls are stored under ``~/.cache/cyjplan/coacd`` (or ``$CYJPLAN_CACHE``), keyed
by a hash of the mesh and the settings: the second call for the same mesh reads them back.

CoACD is optional: ``pip install "cyjplan[coacd]"``.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np
import trimesh

from ..exceptions import MissingExtra

#: CoACD's concavity threshold (relative to the mesh size): lower gives more, tighter parts.
THRESHOLD = 0.05
_VERSION = 2  # bump when the stored format or the call changes


def cache_dir() -> Path:
    """Where decompositions are stored: ``$CYJPLAN_CACHE/coacd`` or ``~/.cache/cyjplan/coacd``."""
    root = os.environ.get("CYJPLAN_CACHE")
    return (Path(root) if root else Path.home() / ".cache" / "cyjplan") / "coacd"


def mesh_key(mesh: trimesh.Trimesh, threshold: float) -> str:
    """Hash of the mesh's vertices (to 0.1 um) and triangles and of the settings."""
    digest = hashlib.sha256(f"v{_VERSION} threshold {threshold:.6g}".encode())
    digest.update(np.round(np.asarray(mesh.vertices, dtype=float), 7).tobytes())
    digest.update(np.asarray(mesh.faces, dtype=np.int64).tobytes())
    return digest.hexdigest()[:32]


def coacd_hulls(mesh: trimesh.Trimesh, threshold: float = THRESHOLD,
                cache: bool = True) -> tuple[np.ndarray, ...]:
    """Vertices [m] of the convex hulls CoACD cuts ``mesh`` into (mesh frame).

    Args:
        mesh: A closed mesh [m].
        threshold: CoACD's concavity threshold.
        cache: Read and write the on-disk cache (:func:`cache_dir`).

    Returns:
        One (k, 3) array of hull vertices per part.

    Raises:
        MissingExtra: CoACD is not installed.
    """
    path = cache_dir() / f"{mesh_key(mesh, threshold)}.npz"
    if cache and path.is_file():
        with np.load(path) as stored:
            return tuple(stored[f"arr_{i}"] for i in range(len(stored.files)))
    try:
        import coacd
    except ImportError as error:
        raise MissingExtra("coacd", "a convex decomposition by CoACD") from error
    coacd.set_log_level("error")
    parts = coacd.run_coacd(coacd.Mesh(np.asarray(mesh.vertices, dtype=float),
                                       np.asarray(mesh.faces, dtype=np.int64)),
                            threshold=threshold, seed=0)
    hulls = tuple(np.asarray(vertices, dtype=float) for vertices, _ in parts)
    if cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        temporary = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez_compressed(temporary, *hulls)
        temporary.replace(path)  # atomic: a concurrent reader sees all or nothing
    return hulls
