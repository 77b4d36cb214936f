"""WAMIT GDF (geometric data file) reader and writer, low-order format.

Layout (WAMIT User Manual, section 6.1)::

    header text line
    ULEN  GRAV
    ISX   ISY
    NPAN
    x1 y1 z1  x2 y2 z2  x3 y3 z3  x4 y4 z4      (free format, 12 numbers a panel)
    ...

Vertices are counter-clockwise seen from the fluid, so the right-hand normal
points into the fluid as in :class:`~solvers.hull.mesh.Mesh`. ``ISX = 1``
means the geometry is symmetric about x = 0 and only x >= 0 (or one half)
is given; ``ISY = 1`` likewise about y = 0. The reader mirrors those halves
so the returned mesh is whole. A triangle repeats a vertex, as in Mesh.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ...errors import InputError
from ..mesh import Mesh
from ._io import MAX_FACETS


def parse_gdf(data: bytes, name: str = "gdf", field: str = "hull.mesh") -> Mesh:
    """Parse GDF bytes into a :class:`Mesh`, mirroring the ISX/ISY symmetry halves."""
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise InputError(field, f"{name}: GDF file is not ASCII text") from None
    lines = text.splitlines()
    if len(lines) < 4:
        raise InputError(field, f"{name}: GDF needs a header and ULEN/GRAV, ISX/ISY, NPAN lines")
    try:
        ulen = float(lines[1].split()[0])
        isx, isy = (int(float(t)) for t in lines[2].split()[:2])
        npan = int(lines[3].split()[0])
    except (ValueError, IndexError):
        raise InputError(field, f"{name}: GDF lines 2-4 must hold ULEN GRAV / ISX ISY / NPAN") from None
    if npan <= 0:
        raise InputError(field, f"{name}: GDF NPAN must be positive, got {npan}")
    if npan > MAX_FACETS:
        raise InputError(field, f"{name}: GDF announces {npan} panels, more than the limit {MAX_FACETS}")
    if isx not in (0, 1) or isy not in (0, 1):
        raise InputError(field, f"{name}: GDF ISX and ISY must be 0 or 1, got {isx} {isy}")
    tokens = " ".join(lines[4:]).split()
    if len(tokens) < 12 * npan:
        raise InputError(field, f"{name}: GDF truncated: NPAN = {npan} needs {12 * npan} "
                                f"coordinates, found {len(tokens)}")
    try:
        xyz = np.array(tokens[: 12 * npan], dtype=float).reshape(npan, 4, 3)
    except ValueError:
        raise InputError(field, f"{name}: non-numeric vertex coordinate in GDF") from None
    if not np.all(np.isfinite(xyz)):
        raise InputError(field, f"{name}: vertex coordinates contain NaN or infinite values")
    mesh = Mesh(xyz.reshape(-1, 3), np.arange(4 * npan).reshape(npan, 4), name)
    # panels given with a repeated vertex are triangles: normalise to [a, b, c, c]
    mesh = _normalise_triangles(mesh)
    mesh = Mesh(mesh.vertices, mesh.faces, name, {"gdf_ulen": ulen, "gdf_isx": isx, "gdf_isy": isy})
    if isy:
        mesh = mesh + mesh.mirrored(1)
    if isx:
        mesh = mesh + mesh.mirrored(0)
    return mesh


def _normalise_triangles(mesh: Mesh) -> Mesh:
    v = mesh.vertices[mesh.faces]
    f = mesh.faces.copy()
    for k in range(4):  # a corner equal to the next one is dropped
        same = np.all(v[:, k] == v[:, (k + 1) % 4], axis=1) & ~(f[:, 2] == f[:, 3])
        if not same.any():
            continue
        rows = np.nonzero(same)[0]
        order = [j for j in range(4) if j != k]
        tri = f[rows][:, order]
        f[rows] = np.column_stack([tri, tri[:, 2]])
        v = mesh.vertices[f]
    return Mesh(mesh.vertices, f, mesh.name)


def write_gdf(mesh: Mesh, path, ulen: float = 1.0, grav: float = 9.81) -> Path:
    """Write ``mesh`` as a GDF file with ISX = ISY = 0 (whole geometry)."""
    p = Path(path)
    c = mesh.vertices[mesh.faces]
    out = [f"fairway {mesh.name}", f"{ulen:g} {grav:g}", "0 0", f"{mesh.n_panels}"]
    out.extend(" ".join(f"{a:.9g} {b:.9g} {cc:.9g}" for a, b, cc in quad) for quad in c)
    p.write_text("\n".join(out) + "\n")
    return p
