"""Closed triangle meshes of the catalog's shapes, built deterministically from their sizes.

Every generator takes sizes in [m] and returns a watertight, outward-oriented
:class:`trimesh.Trimesh` (not yet moved to its centre of mass; :mod:`cyjplan.objects.build`
does that). Shapes made of two parts (a mug and its handle, a mallet's head and its handle) are
one closed surface: the handle is a tube swept along its path whose end rings *are* the
boundary of a patch cut out of the body's surface of revolution, so no boolean operation (and
no mesh-boolean dependency) is needed and the handle of the mug is a true loop (genus 1).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import trimesh

from ..exceptions import ModelError


@dataclass(frozen=True)
class _Revolution:
    """A surface of revolution about z: vertex index of every (profile point, column)."""

    vertices: np.ndarray
    faces: np.ndarray
    index: np.ndarray  # (profile points, sections) vertex index; axis points repeat one index
    sections: int
    closed_loop: bool


def _revolution(
    profile: np.ndarray, sections: int, skip: set[tuple[int, int]] | None = None
) -> _Revolution:
    """Revolve a (radius, z) profile about z.

    Args:
        profile: Points (radius, z) in [m]. Either open, starting and ending on the axis
            (radius 0) and going from the bottom outwards, up and back in (a solid), or a
            closed loop with every radius > 0 (a ring, e.g. a disk with a hole), listed
            counter-clockwise in the (radius, z) half-plane.
        sections: Number of columns around the axis; column j is at angle 2 pi j / sections.
        skip: (segment, column) quads to leave out, segment i joining profile points i, i+1.

    Returns:
        The vertices, faces and index table.
    """
    profile = np.asarray(profile, dtype=float)
    skip = skip or set()
    on_axis = profile[:, 0] <= 0.0
    closed_loop = not on_axis[0]
    if closed_loop and on_axis.any():
        raise ModelError("a closed revolve profile must stay off the axis")
    if not closed_loop and not (on_axis[0] and on_axis[-1] and not on_axis[1:-1].any()):
        raise ModelError("an open revolve profile starts and ends on the axis, and only there")
    angles = 2.0 * np.pi * np.arange(sections) / sections
    cos, sin = np.cos(angles), np.sin(angles)
    vertices: list[np.ndarray] = []
    index = np.zeros((len(profile), sections), dtype=np.int64)
    count = 0
    for i, (radius, z) in enumerate(profile):
        if on_axis[i]:
            vertices.append(np.array([[0.0, 0.0, z]]))
            index[i] = count
            count += 1
        else:
            ring = np.column_stack([radius * cos, radius * sin, np.full(sections, z)])
            vertices.append(ring)
            index[i] = count + np.arange(sections)
            count += sections
    faces: list[tuple[int, int, int]] = []
    segments = len(profile) if closed_loop else len(profile) - 1
    for i in range(segments):
        i1 = (i + 1) % len(profile)
        for j in range(sections):
            if (i, j) in skip:
                continue
            j1 = (j + 1) % sections
            v00, v01, v10, v11 = index[i, j], index[i, j1], index[i1, j], index[i1, j1]
            if on_axis[i]:
                faces.append((v00, v11, v10))
            elif on_axis[i1]:
                faces.append((v00, v01, v10))
            else:
                faces.append((v00, v01, v11))
                faces.append((v00, v11, v10))
    return _Revolution(
        np.vstack(vertices), np.array(faces, dtype=np.int64), index, sections, closed_loop
    )


def _patch_loop(rev: _Revolution, rows: Sequence[int], cols: Sequence[int]) -> list[int]:
    """Vertex indices around the boundary of the patch rows x cols, in one cyclic order."""
    r0, r1 = rows[0], rows[-1]
    loop = [rev.index[r0, c] for c in cols]
    loop += [rev.index[r, cols[-1]] for r in rows[1:-1]]
    loop += [rev.index[r1, c] for c in reversed(cols)]
    loop += [rev.index[r, cols[0]] for r in reversed(rows[1:-1])]
    return [int(v) for v in loop]


def _patch_quads(rows: Sequence[int], cols: Sequence[int]) -> set[tuple[int, int]]:
    return {(r, c) for r in rows[:-1] for c in cols[:-1]}


def _tube_faces(rings: Sequence[Sequence[int]]) -> list[tuple[int, int, int]]:
    faces = []
    for ring, nxt in zip(rings[:-1], rings[1:], strict=True):
        k = len(ring)
        for i in range(k):
            i1 = (i + 1) % k
            faces.append((ring[i], ring[i1], nxt[i1]))
            faces.append((ring[i], nxt[i1], nxt[i]))
    return faces


def _superellipse(angles: np.ndarray, half_u: float, half_v: float, power: float = 4.0):
    """Points of |u/a|^p + |v/b|^p = 1 at the given polar angles."""
    cos, sin = np.cos(angles), np.sin(angles)
    radius = (np.abs(cos / half_u) ** power + np.abs(sin / half_v) ** power) ** (-1.0 / power)
    return radius * cos, radius * sin


def _finish(vertices: np.ndarray, faces: np.ndarray, what: str) -> trimesh.Trimesh:
    """Make a mesh, orient it outwards and check it is one closed, consistent surface."""
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
    if not (mesh.is_watertight and mesh.is_winding_consistent):
        raise ModelError(f"generated {what} mesh is not closed and consistently oriented")
    if mesh.volume < 0.0:
        mesh = trimesh.Trimesh(vertices=vertices, faces=faces[:, ::-1], process=False)
    return mesh


def _orient_parts(
    vertices: np.ndarray, body: np.ndarray, parts: Sequence[np.ndarray], what: str
) -> trimesh.Trimesh:
    """Join a body with tube parts, flipping each part whose winding disagrees with the body."""
    faces = body
    for part in parts:
        for candidate in (part, part[:, ::-1]):
            joined = np.vstack([faces, candidate])
            mesh = trimesh.Trimesh(vertices=vertices, faces=joined, process=False)
            if mesh.is_winding_consistent:
                faces = joined
                break
        else:
            raise ModelError(f"cannot orient the parts of the generated {what} mesh")
    return _finish(vertices, faces, what)


def revolve(profile: np.ndarray, sections: int = 64) -> trimesh.Trimesh:
    """A solid (or ring) of revolution about z.

    Args:
        profile: (radius, z) points in [m], see :func:`_revolution`.
        sections: Columns around the axis (a multiple of 4 keeps the extents exact).

    Returns:
        The closed mesh.
    """
    rev = _revolution(profile, sections)
    return _finish(rev.vertices, rev.faces, "revolve")


def cylinder(diameter: float, length: float, sections: int = 64) -> trimesh.Trimesh:
    """A solid cylinder along z, centred at the origin; sizes in [m]."""
    r, h = 0.5 * diameter, 0.5 * length
    return revolve(np.array([[0.0, -h], [r, -h], [r, h], [0.0, h]]), sections)


def annulus(
    outer_diameter: float, inner_diameter: float, thickness: float, sections: int = 128
) -> trimesh.Trimesh:
    """A flat disk with a central hole (a CD), axis z, centred; sizes in [m]."""
    ro, ri, h = 0.5 * outer_diameter, 0.5 * inner_diameter, 0.5 * thickness
    return revolve(np.array([[ri, -h], [ro, -h], [ro, h], [ri, h]]), sections)


def sphere(diameter: float, subdivisions: int = 4) -> trimesh.Trimesh:
    """An icosphere of the given diameter [m] (vertices on the sphere)."""
    mesh = trimesh.creation.icosphere(subdivisions=subdivisions, radius=0.5 * diameter)
    return _finish(np.asarray(mesh.vertices), np.asarray(mesh.faces), "sphere")


def box(size: Sequence[float]) -> trimesh.Trimesh:
    """A box with the given (x, y, z) edge lengths [m], centred at the origin."""
    mesh = trimesh.creation.box(extents=np.asarray(size, dtype=float))
    return _finish(np.asarray(mesh.vertices), np.asarray(mesh.faces), "box")


def extrude_star(outline: np.ndarray, thickness: float) -> trimesh.Trimesh:
    """A flat solid: a 2-D outline extruded along z, centred on z = 0.

    Args:
        outline: (x, y) points [m], counter-clockwise, star-shaped with respect to the origin
            (every segment from the origin to the outline stays inside), which makes a fan
            from the origin a valid triangulation of the caps.
        thickness: Extrusion length along z [m].

    Returns:
        The closed mesh.
    """
    outline = np.asarray(outline, dtype=float)
    k = len(outline)
    h = 0.5 * thickness
    bottom = np.column_stack([outline, np.full(k, -h)])
    top = np.column_stack([outline, np.full(k, h)])
    vertices = np.vstack([bottom, top, [[0.0, 0.0, -h], [0.0, 0.0, h]]])
    cb, ct = 2 * k, 2 * k + 1
    faces = []
    for i in range(k):
        i1 = (i + 1) % k
        faces += [(ct, k + i, k + i1), (cb, i1, i), (i, i1, k + i1), (i, k + i1, k + i)]
    return _finish(vertices, np.array(faces, dtype=np.int64), "extrusion")


def rounded_rectangle(
    size_x: float, size_y: float, corner_radius: float, corner_sections: int = 8
) -> np.ndarray:
    """Counter-clockwise outline (k, 2) [m] of a rectangle with rounded corners, centred."""
    hx, hy, r = 0.5 * size_x - corner_radius, 0.5 * size_y - corner_radius, corner_radius
    points = []
    for (cx, cy), start in (((hx, hy), 0.0), ((-hx, hy), 90.0), ((-hx, -hy), 180.0),
                            ((hx, -hy), 270.0)):
        for a in np.radians(start + np.linspace(0.0, 90.0, corner_sections + 1)):
            points.append((cx + r * np.cos(a), cy + r * np.sin(a)))
    return np.array(points)


def plate(
    size_x: float, size_y: float, thickness: float, corner_radius: float
) -> trimesh.Trimesh:
    """A flat plate with rounded corners (a credit card), thickness along z; sizes in [m]."""
    return extrude_star(rounded_rectangle(size_x, size_y, corner_radius), thickness)


def key(
    bow_diameter: float,
    length: float,
    blade_width: float,
    thickness: float,
    tip_length: float,
    sections: int = 48,
) -> trimesh.Trimesh:
    """A flat key: a round bow at the origin and a blade along +x with a pointed tip.

    Args:
        bow_diameter: Diameter of the round bow [m].
        length: Overall length from the bow's far edge to the blade's tip [m].
        blade_width: Width of the blade [m].
        thickness: Thickness along z [m].
        tip_length: Length of the tip's taper [m].
        sections: Points on the full circle of the bow.

    Returns:
        The closed mesh (the outline is star-shaped about the bow's centre).
    """
    r = 0.5 * bow_diameter
    w = 0.5 * blade_width
    end = length - r
    start = np.arcsin(w / r)
    arc = np.linspace(start, 2.0 * np.pi - start, sections + 1)
    outline = [(r * np.cos(a), r * np.sin(a)) for a in arc]
    outline += [(end - tip_length, -w), (end, -0.25 * w), (end, 0.25 * w), (end - tip_length, w)]
    return extrude_star(np.array(outline), thickness)


def mug(
    outer_diameter: float,
    height: float,
    wall: float,
    base: float,
    handle_width: float,
    handle_thickness: float,
    handle_gap: float,
    handle_z: Sequence[float],
    handle_bend_radius: float,
    sections: int = 96,
) -> trimesh.Trimesh:
    """A mug: an open cup of revolution with a C-shaped handle on +x (a loop, genus 1).

    Args:
        outer_diameter: Outer diameter of the cup [m].
        height: Height of the cup, base at z = 0 [m].
        wall: Wall thickness [m].
        base: Thickness of the bottom [m].
        handle_width: Width of the handle across the loop (along y) [m].
        handle_thickness: Thickness of the handle's bar (radial at the grip, vertical at the
            roots) [m].
        handle_gap: Clear radial gap between the cup and the handle's grip [m]; the opening a
            finger goes through is this by the distance between the roots.
        handle_z: Heights of the lower and upper handle roots' centres [m].
        handle_bend_radius: Radius of the handle's centre line at its two bends [m].
        sections: Columns around the cup.

    Returns:
        The closed mesh.
    """
    radius = 0.5 * outer_diameter
    half_t = 0.5 * handle_thickness
    z_low, z_high = handle_z
    chamfer = min(0.002, 0.5 * base)
    profile = np.array([
        [0.0, 0.0], [radius - chamfer, 0.0], [radius, chamfer],
        [radius, z_low - half_t], [radius, z_low], [radius, z_low + half_t],
        [radius, z_high - half_t], [radius, z_high], [radius, z_high + half_t],
        [radius, height], [radius - wall, height], [radius - wall, base], [0.0, base],
    ])
    low_rows, high_rows = [3, 4, 5], [6, 7, 8]
    step = 2.0 * np.pi / sections
    half_cols = max(1, int(round(np.arcsin(min(1.0, 0.5 * handle_width / radius)) / step)))
    cols = [(c % sections) for c in range(-half_cols, half_cols + 1)]
    skip = _patch_quads(low_rows, cols) | _patch_quads(high_rows, cols)
    rev = _revolution(profile, sections, skip)
    low_loop = _patch_loop(rev, low_rows, cols)
    # The upper root is the lower one seen from the other end of the tube: same columns, rows
    # mirrored (the tube's frame turns by 180 degrees from root to root).
    high_loop = _patch_loop(rev, high_rows[::-1], cols)

    # Local (u, v) coordinates of the loop at the lower root: u along y, v along z.
    local = rev.vertices[low_loop]
    polar = np.arctan2(local[:, 2] - z_low, local[:, 1])
    u_ring, v_ring = _superellipse(polar, 0.5 * handle_width, half_t)

    # Centre line in the xz-plane: out, bend up, straight up, bend in, back to the cup.
    x_grip = radius + handle_gap + half_t
    bend = handle_bend_radius
    if x_grip - bend < radius or z_high - z_low < 2.0 * bend:
        raise ModelError("mug handle: the bend radius does not fit between the roots")
    stations = _mug_path(radius, x_grip, z_low, z_high, bend, spacing=0.003)
    rings: list[Sequence[int]] = [low_loop]
    vertices = [rev.vertices]
    count = len(rev.vertices)
    y_axis = np.array([0.0, 1.0, 0.0])
    for position, tangent in stations:
        normal = np.cross(tangent, y_axis)
        ring = position + np.outer(u_ring, y_axis) + np.outer(v_ring, normal)
        vertices.append(ring)
        rings.append(list(range(count, count + len(ring))))
        count += len(ring)
    rings.append(high_loop)
    all_vertices = np.vstack(vertices)
    tube = np.array(_tube_faces(rings), dtype=np.int64)
    return _orient_parts(all_vertices, rev.faces, [tube], "mug")


def _mug_path(
    x_root: float, x_grip: float, z_low: float, z_high: float, bend: float, spacing: float
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Interior stations (position, unit tangent) of the handle's centre line, root excluded."""
    def point(x: float, z: float) -> np.ndarray:
        return np.array([x, 0.0, z])

    straight_out = x_grip - bend - x_root
    vertical = (z_high - z_low) - 2.0 * bend
    quarter = 0.5 * np.pi * bend

    def out(s: float):
        return point(x_root + s, z_low), np.array([1.0, 0.0, 0.0])

    def bend_up(s: float):
        a = s / bend
        centre = (x_grip - bend, z_low + bend)
        return (point(centre[0] + bend * np.sin(a), centre[1] - bend * np.cos(a)),
                np.array([np.cos(a), 0.0, np.sin(a)]))

    def up(s: float):
        return point(x_grip, z_low + bend + s), np.array([0.0, 0.0, 1.0])

    def bend_in(s: float):
        a = s / bend
        centre = (x_grip - bend, z_high - bend)
        return (point(centre[0] + bend * np.cos(a), centre[1] + bend * np.sin(a)),
                np.array([-np.sin(a), 0.0, np.cos(a)]))

    def back(s: float):
        return point(x_grip - bend - s, z_high), np.array([-1.0, 0.0, 0.0])

    pieces = [(straight_out, out), (quarter, bend_up), (vertical, up), (quarter, bend_in),
              (straight_out, back)]
    total = sum(length for length, _ in pieces)
    count = max(4, int(np.ceil(total / spacing)))
    stations = []
    for s in np.linspace(0.0, total, count + 1)[1:-1]:
        for length, piece in pieces:
            if s <= length or piece is back:
                stations.append(piece(min(s, length)))
                break
            s -= length
    return stations


def mallet(
    head_diameter: float,
    head_length: float,
    handle_diameter: float,
    handle_length: float,
    chamfer: float = 0.0015,
    sections: int = 48,
) -> trimesh.Trimesh:
    """A mallet: a cylindrical head along x on top of a round handle along -z.

    Args:
        head_diameter: Diameter of the head [m].
        head_length: Length of the head along x [m].
        handle_diameter: Diameter of the handle [m].
        handle_length: Length of the handle below the head [m].
        chamfer: Edge chamfer of the head's faces and the handle's end [m].
        sections: Columns around the head; the handle's ring has as many points as the patch
            of the head it grows from.

    Returns:
        The closed mesh; the head's axis is the x axis, the handle hangs along -z.
    """
    rh, hl = 0.5 * head_diameter, 0.5 * head_length
    rr = 0.5 * handle_diameter
    rows_s = np.array([-rr, -0.5 * rr, 0.0, 0.5 * rr, rr])
    profile = np.array(
        [[0.0, -hl], [rh - chamfer, -hl], [rh, -hl + chamfer]]
        + [[rh, s] for s in rows_s]
        + [[rh, hl - chamfer], [rh - chamfer, hl], [0.0, hl]]
    )
    rows = list(range(3, 3 + len(rows_s)))
    step = 2.0 * np.pi / sections
    half_cols = max(1, int(round(np.arcsin(min(1.0, rr / rh)) / step)))
    cols = [(c % sections) for c in range(-half_cols, half_cols + 1)]
    rev = _revolution(profile, sections, _patch_quads(rows, cols))
    # Head frame (revolve about z') -> mallet frame: z' -> x, x' -> -z, y' -> y.
    v = rev.vertices
    head = np.column_stack([v[:, 2], v[:, 1], -v[:, 0]])
    loop = _patch_loop(rev, rows, cols)
    local = head[loop]
    polar = np.arctan2(local[:, 1], local[:, 0])
    ring_u, ring_v = np.cos(polar), np.sin(polar)

    vertices = [head]
    rings: list[Sequence[int]] = [loop]
    count = len(head)
    z_top = -rh - 0.002
    z_end = -rh - handle_length
    heights = np.linspace(z_top, z_end + chamfer, max(2, int(np.ceil(handle_length / 0.02))))
    radii = [rr] * len(heights) + [rr - chamfer]
    heights = np.append(heights, z_end)
    for z, r in zip(heights, radii, strict=True):
        ring = np.column_stack([r * ring_u, r * ring_v, np.full(len(loop), z)])
        vertices.append(ring)
        rings.append(list(range(count, count + len(ring))))
        count += len(ring)
    centre = count
    vertices.append(np.array([[0.0, 0.0, z_end]]))
    last = rings[-1]
    cap = [(centre, last[i], last[(i + 1) % len(last)]) for i in range(len(last))]
    tube = np.array(_tube_faces(rings) + cap, dtype=np.int64)
    return _orient_parts(np.vstack(vertices), rev.faces, [tube], "mallet")
