"""Objects to grasp: a catalog of real-sized household objects and any mesh a user brings.

>>> from cyjplan import objects
>>> bottle = objects.load("bottle_550ml")   # mesh in [m], origin at the centre of mass
>>> points, distances, normals = bottle.closest_points([[0.05, 0.0, 0.0]])

:func:`load` and :func:`catalog` read ``objects/catalog.toml`` and its generated meshes
(``python -m cyjplan.objects.build``); :func:`from_mesh` reads an OBJ / STL / PLY file.
"""

from .catalog import CatalogEntry, catalog, catalog_entry, load, objects_dir
from .grasp_object import GraspObject
from .handle import Handle, find_handle, on_mesh
from .mesh_import import UP_CHOICES, from_mesh, up_rotation
from .proximity import SurfacePoints
from .stability import RestingPose, is_round, resting_pose, standing_margin, stands

__all__ = [
    "CatalogEntry",
    "GraspObject",
    "Handle",
    "RestingPose",
    "SurfacePoints",
    "UP_CHOICES",
    "catalog",
    "catalog_entry",
    "find_handle",
    "from_mesh",
    "is_round",
    "load",
    "objects_dir",
    "on_mesh",
    "resting_pose",
    "standing_margin",
    "stands",
    "up_rotation",
]
