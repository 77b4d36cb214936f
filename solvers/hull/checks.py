"""Mesh checks and repairs: welding, degenerate and duplicate facets,
closedness, orientation, plausible units.

:func:`check_mesh` only diagnoses; :func:`clean_mesh` repairs what can be
repaired safely (welds vertices, drops degenerate and duplicate facets,
flips an inward-facing mesh, mirrors a symmetric half) and says so in the
:class:`MeshReport`; what cannot be repaired (holes, non-manifold edges,
inconsistent orientation, implausible size) raises
``InputError("hull.mesh", ...)`` naming the problem.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..errors import InputError
from .clip import chain_ids
from .mesh import Mesh

#: Vertices closer than this fraction of the bounding-box diagonal are one vertex.
WELD_TOLERANCE_REL: float = 1e-7

#: A ship hull whose length differs from the stated Lpp by more than this
#: factor (either way) is taken as a unit mistake.
UNITS_RATIO_LIMIT: float = 3.0

#: Longest / shortest plausible hull when no Lpp is stated, metres.
PLAUSIBLE_LENGTH_M: tuple[float, float] = (0.2, 600.0)


@dataclass
class MeshReport:
    """What the reader and checks found and did. Lengths in metres."""

    source: str = ""
    n_facets_read: int = 0
    n_facets: int = 0
    n_vertices: int = 0
    n_vertices_merged: int = 0
    n_degenerate_removed: int = 0
    n_duplicate_removed: int = 0
    normals_flipped: bool = False
    closed: bool = False
    symmetric_half: bool = False
    half_mirrored: bool = False
    open_top: bool = False
    top_closed: bool = False
    n_open_edges: int = 0
    n_nonmanifold_edges: int = 0
    consistent_orientation: bool = True
    volume_m3: float = 0.0
    extent_m: list = field(default_factory=list)
    units: str = "m"
    scale: float = 1.0
    messages: list = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)

    def say(self, msg: str) -> None:
        self.messages.append(msg)


def weld(mesh: Mesh, tol_rel: float = WELD_TOLERANCE_REL) -> tuple[Mesh, int]:
    """Merge vertices closer than ``tol_rel`` x bounding-box diagonal; drop unused ones.

    Returns the welded mesh and how many vertices were merged away.
    """
    v = mesh.vertices
    if len(v) == 0:
        return mesh, 0
    lo, hi = v.min(axis=0), v.max(axis=0)
    diag = float(np.linalg.norm(hi - lo)) or 1.0
    tol = tol_rel * diag
    key = np.round((v - lo) / tol).astype(np.int64)
    used = np.unique(mesh.faces)
    _, first, inverse = np.unique(key[used], axis=0, return_index=True, return_inverse=True)
    remap = np.full(len(v), -1, dtype=np.int64)
    remap[used] = inverse.ravel()
    new_v = v[used][first]
    merged = len(v) - len(new_v)
    return Mesh(new_v, remap[mesh.faces], mesh.name, dict(mesh.meta)), merged


def drop_unused(mesh: Mesh) -> Mesh:
    """The mesh without vertices that no face uses (faces renumbered)."""
    used, inverse = np.unique(mesh.faces, return_inverse=True)
    return Mesh(mesh.vertices[used], inverse.reshape(mesh.faces.shape), mesh.name, dict(mesh.meta))


def normalise_faces(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop repeated corners: quads with a repeated vertex become ``[a, b, c, c]``
    triangles. Returns (faces, degenerate mask) where degenerate faces have
    fewer than three distinct vertices."""
    f = faces
    out = f.copy()
    srt = np.sort(f, axis=1)
    nd = 1 + np.sum(srt[:, 1:] != srt[:, :-1], axis=1)
    degenerate = nd < 3
    already = (f[:, 2] == f[:, 3]) & (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])
    for r in np.nonzero((nd == 3) & ~already)[0]:  # quads with one corner repeated: rare
        seen = []
        for idx in f[r]:
            if not seen or idx != seen[-1]:
                seen.append(idx)
        if len(seen) > 3 and seen[-1] == seen[0]:
            seen = seen[:-1]
        if len(seen) != 3:  # e.g. [a, b, a, c]: keep a triangle of distinct corners
            seen = list(dict.fromkeys(f[r]))[:3]
        out[r] = [seen[0], seen[1], seen[2], seen[2]]
    return out, degenerate


def _edges(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = faces
    b = np.roll(faces, -1, axis=1)
    e = np.stack([a, b], axis=2).reshape(-1, 2)
    e = e[e[:, 0] != e[:, 1]]
    return e, np.sort(e, axis=1)


def edge_stats(mesh: Mesh) -> dict:
    """Open, non-manifold and orientation-inconsistent edges of a mesh."""
    n = len(mesh.vertices)
    directed, undirected = _edges(mesh.faces)
    ukey = undirected[:, 0] * n + undirected[:, 1]
    uniq, counts = np.unique(ukey, return_counts=True)
    dkey = directed[:, 0] * n + directed[:, 1]
    _, dcounts = np.unique(dkey, return_counts=True)
    open_keys = uniq[counts == 1]
    open_edges = np.column_stack([open_keys // n, open_keys % n])
    return {
        "open_edges": open_edges,
        "n_nonmanifold": int(np.sum(counts > 2)),
        "consistent": bool(np.all(dcounts == 1)),
    }


def face_components(mesh: Mesh) -> np.ndarray:
    """Connected piece index of every face (faces sharing an edge are connected)."""
    f = mesh.faces
    nf, nv = len(f), len(mesh.vertices)
    a, b = f.ravel(), np.roll(f, -1, axis=1).ravel()
    face = np.repeat(np.arange(nf), 4)
    real = a != b
    key = np.minimum(a, b)[real] * nv + np.maximum(a, b)[real]
    face = face[real]
    order = np.argsort(key, kind="stable")
    key, face = key[order], face[order]
    pair = np.nonzero(key[1:] == key[:-1])[0]
    g = coo_matrix((np.ones(len(pair)), (face[pair], face[pair + 1])), shape=(nf, nf))
    return connected_components(g, directed=False)[1]


def orient_consistently(mesh: Mesh, field: str = "hull.mesh") -> tuple[Mesh, int]:
    """Flip facets so that neighbours agree (each shared edge run in opposite
    directions), each connected piece oriented like its lowest-numbered
    facet. Returns (mesh, number of facets flipped); a non-orientable surface
    raises InputError. The outward/inward choice is made afterwards from the
    enclosed volume (:func:`clean_mesh`)."""
    f = mesh.faces
    nf, nv = len(f), len(mesh.vertices)
    a = f
    b = np.roll(f, -1, axis=1)
    face = np.repeat(np.arange(nf), 4)
    a, b = a.ravel(), b.ravel()
    real = a != b
    a, b, face = a[real], b[real], face[real]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    forward = a < b
    key = lo * nv + hi
    order = np.argsort(key, kind="stable")
    key, face, forward = key[order], face[order], forward[order]
    pair = np.nonzero(key[1:] == key[:-1])[0]
    f1, f2 = face[pair], face[pair + 1]
    rel = (forward[pair] == forward[pair + 1]).astype(np.int64)  # 1: must flip one of the two
    # double cover: node 2k = facet k as is, 2k + 1 = facet k flipped
    rows = np.concatenate([2 * f1, 2 * f1 + 1])
    cols = np.concatenate([2 * f2 + rel, 2 * f2 + 1 - rel])
    g = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(2 * nf, 2 * nf))
    _, comp = connected_components(g, directed=False)
    c0, c1 = comp[0::2], comp[1::2]
    if np.any(c0 == c1):
        raise InputError(field, f"{mesh.name}: the surface is not orientable (e.g. a Moebius-like facet loop)")
    flip = c0 > c1
    if not flip.any():
        return mesh, 0
    m = mesh.flipped()
    faces = np.where(flip[:, None], m.faces, mesh.faces)
    return Mesh(mesh.vertices, faces, mesh.name, dict(mesh.meta)), int(flip.sum())


def check_mesh(mesh: Mesh, report: MeshReport | None = None) -> MeshReport:
    """Diagnose ``mesh`` (no repair): closedness, symmetric half (open only
    at y = 0), open top (open only at its highest plane z = z_max, e.g. a
    wetted surface ending at the waterline), orientation, volume.

    For an open mesh whose holes all lie in the planes y = 0 and z = z_max
    the volume is that of the body closed by those planes (flux of the field
    (x, 0, 0), which has none through either plane)."""
    r = report or MeshReport(source=mesh.name)
    r.n_facets = mesh.n_panels
    r.n_vertices = len(mesh.vertices)
    st = edge_stats(mesh)
    oe = st["open_edges"]
    r.n_open_edges = len(oe)
    r.n_nonmanifold_edges = st["n_nonmanifold"]
    r.consistent_orientation = st["consistent"]
    r.closed = len(oe) == 0
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    r.extent_m = [float(x) for x in (hi - lo)]
    tol = 1e-6 * float(np.linalg.norm(hi - lo))
    r.symmetric_half = r.open_top = False
    if r.closed:
        r.volume_m3 = mesh.volume
        return r
    ends = mesh.vertices[oe]  # (k, 2, 3)
    on_centre = np.all(np.abs(ends[:, :, 1]) <= tol, axis=1)
    on_top = np.all(np.abs(ends[:, :, 2] - hi[2]) <= tol, axis=1)
    if np.all(on_centre | on_top):
        r.symmetric_half = bool(np.any(on_centre & ~on_top)) or bool(np.all(on_centre))
        r.open_top = bool(np.any(on_top & ~on_centre))
        r.volume_m3 = float(np.sum(mesh.area_vectors[:, 0] * mesh.centers[:, 0]))
    else:
        r.volume_m3 = float("nan")
    return r


def close_top(mesh: Mesh, field: str = "hull.mesh") -> tuple[Mesh, int]:
    """Close the holes of an outward mesh that lie in its top plane with flat
    lids (normal +z): a fan of triangles from each hole's centroid, which
    must see the whole boundary (a star-shaped waterplane). Returns the mesh
    and the number of lid triangles."""
    f = mesh.faces
    a, b = f.ravel(), np.roll(f, -1, axis=1).ravel()
    real = a != b
    a, b = a[real], b[real]
    n = len(mesh.vertices)
    directed = set(zip(a.tolist(), b.tolist(), strict=True))
    # boundary edges are those whose reverse is absent; the lid runs them reversed
    nxt = {}
    for u, w in zip(a.tolist(), b.tolist(), strict=True):
        if (w, u) not in directed:
            nxt[w] = u
    loops = chain_ids(np.array(list(nxt.items()), dtype=np.int64))
    verts = [mesh.vertices]
    faces = [mesh.faces]
    n_new = n
    n_tri = 0
    for loop in loops:
        ids = np.array(loop, dtype=np.int64)
        p = mesh.vertices[ids]
        c = p.mean(axis=0)
        q = np.roll(p, -1, axis=0)
        cross = (p[:, 0] - c[0]) * (q[:, 1] - c[1]) - (p[:, 1] - c[1]) * (q[:, 0] - c[0])
        if np.any(cross < -1e-12 * np.abs(cross).max()):
            raise InputError(field, f"{mesh.name}: the opening at the top (z = {c[2]:.4g} m) is "
                                    "not star-shaped about its "
                                    "centroid; close the mesh before importing it")
        verts.append(c[None, :])
        ci = n_new
        n_new += 1
        tri = np.column_stack([np.full(len(ids), ci), ids, np.roll(ids, -1), np.roll(ids, -1)])
        faces.append(tri)
        n_tri += len(ids)
    return Mesh(np.vstack(verts), np.vstack(faces), mesh.name, dict(mesh.meta)), n_tri


def clean_mesh(mesh: Mesh, report: MeshReport | None = None, *, mirror_half: bool = True,
               expected_length_m: float | None = None, field: str = "hull.mesh") -> tuple[Mesh, MeshReport]:
    """Repair ``mesh`` and report: weld, drop degenerate/duplicate facets,
    flip inward normals, mirror a symmetric half. Raises ``InputError(field)``
    for holes, non-manifold or inconsistently oriented meshes and for an
    implausible size (unit mistake)."""
    r = report or MeshReport(source=mesh.name)
    if not r.n_facets_read:
        r.n_facets_read = mesh.n_panels
    m, merged = weld(mesh)
    r.n_vertices_merged = merged
    faces, degenerate = normalise_faces(m.faces)
    m = Mesh(m.vertices, faces, m.name, dict(m.meta))
    diag = float(np.linalg.norm(np.ptp(m.vertices, axis=0))) or 1.0
    zero = (m.areas <= 1e-14 * diag**2) & ~degenerate
    if zero.any():
        # needle facets (distinct but collinear vertices) may be what keeps the surface closed:
        # drop them only if that opens no hole
        if (len(edge_stats(m.extract(~(degenerate | zero)))["open_edges"])
                <= len(edge_stats(m.extract(~degenerate))["open_edges"])):
            degenerate |= zero
        else:
            r.say(f"kept {int(zero.sum())} zero-area facets (collinear vertices) that close the surface")
    srt = np.sort(m.faces, axis=1)
    _, first = np.unique(srt, axis=0, return_index=True)
    dup = np.ones(len(srt), bool)
    dup[first] = False
    dup &= ~degenerate
    r.n_degenerate_removed = int(degenerate.sum())
    r.n_duplicate_removed = int(dup.sum())
    if r.n_degenerate_removed:
        r.say(f"removed {r.n_degenerate_removed} degenerate facets (zero area or repeated vertices)")
    if r.n_duplicate_removed:
        r.say(f"removed {r.n_duplicate_removed} duplicate facets")
    m = m.extract(~(degenerate | dup))
    m = drop_unused(m)
    if m.n_panels == 0:
        raise InputError(field, f"{mesh.name}: no valid facets left after removing degenerate ones")
    check_mesh(m, r)
    if r.n_nonmanifold_edges:
        raise InputError(field, f"{mesh.name}: {r.n_nonmanifold_edges} edges shared by more than two "
                                "facets (non-manifold surface)")
    if not r.consistent_orientation:
        m, n_flip = orient_consistently(m, field)
        r.say(f"{n_flip} facets were oriented against their neighbours: flipped to agree")
        check_mesh(m, r)
        if not r.consistent_orientation:  # pragma: no cover - guarded by orient_consistently
            raise InputError(field, f"{mesh.name}: facets are not consistently oriented")
    if not r.closed and not (r.symmetric_half or r.open_top):
        oe = edge_stats(m)["open_edges"]
        p = m.vertices[oe[0]].mean(axis=0)
        raise InputError(field, (f"{mesh.name}: mesh is open: {len(oe)} boundary edges not on the centre plane y = 0 "
                                 f"nor on the top plane (first near x={p[0]:.4g}, y={p[1]:.4g}, z={p[2]:.4g}); "
                                 "a hull must be closed, or open only at y = 0 (a half) or at "
                                 "its top (a wetted surface)"))
    piece = face_components(m)
    n_pieces = int(piece.max()) + 1
    if n_pieces == 1:
        if r.volume_m3 < 0:
            m = m.flipped()
            r.normals_flipped = True
            r.volume_m3 = -r.volume_m3
            r.say("facet normals pointed into the hull (negative enclosed volume): all facets flipped to point outward")
    else:
        # separate bodies (e.g. a rudder apart from the hull): orient each by its own volume
        vol = np.bincount(piece, weights=m.area_vectors[:, 0] * m.centers[:, 0], minlength=n_pieces)
        inward = vol < 0
        if inward.any():
            flip = inward[piece]
            faces = np.where(flip[:, None], m.flipped().faces, m.faces)
            m = Mesh(m.vertices, faces, m.name, dict(m.meta))
            r.normals_flipped = True
            r.say(f"{int(inward.sum())} of {n_pieces} separate bodies had inward normals: flipped to point outward")
        r.volume_m3 = float(np.abs(vol).sum())
        r.say(f"{n_pieces} separate bodies; overlapping bodies would count their common volume twice")
    if r.volume_m3 == 0:
        raise InputError(field, f"{mesh.name}: encloses no volume")
    if r.symmetric_half and mirror_half:
        side = np.sign(np.mean(m.vertices[:, 1]))
        m = m + m.mirrored(1)
        m, _ = weld(m)
        r.half_mirrored = True
        r.say(f"half hull open at y = 0 ({'port' if side > 0 else 'starboard'} side) mirrored to a whole hull")
        open_top = r.open_top
        check_mesh(m, r)
        r.open_top = r.open_top or open_top
        if not r.closed and not r.open_top:
            raise InputError(field, f"{mesh.name}: mirrored half hull is still open")
    if r.open_top and not r.closed:
        ztop = float(m.vertices[:, 2].max())
        m, n_lid = close_top(m, field)
        r.top_closed = True
        r.say(f"open at its top plane z = {ztop:.6g} m (a surface ending at the waterline): closed by a flat lid of "
              f"{n_lid} triangles; hydrostatics are valid up to that plane only")
        check_mesh(m, r)
        r.open_top = True
        if not r.closed:
            raise InputError(field, f"{mesh.name}: still open after closing the top")
    check_units(m, expected_length_m, r, field)
    return m, r


def check_units(mesh: Mesh, expected_length_m: float | None, report: MeshReport | None = None,
                field: str = "hull.mesh") -> None:
    """Refuse a hull whose length is implausible for its stated Lpp (or for a ship)."""
    length = float(np.ptp(mesh.vertices[:, 0]))
    if expected_length_m:
        ratio = length / expected_length_m
        if ratio > UNITS_RATIO_LIMIT or ratio < 1.0 / UNITS_RATIO_LIMIT:
            hint = ""
            for name, f in (("mm", 1000.0), ("cm", 100.0), ("in", 39.37), ("ft", 3.281)):
                if abs(np.log(ratio / f)) < 0.4:
                    hint = f"; the file is probably in {name} (set units: {name!r})"
            for _unit, f in (("mm", 1e-3),):
                if abs(np.log(ratio / f)) < 0.4:
                    hint = "; the file is probably 1000x too small (in km?) or the scale is wrong"
            raise InputError(field, f"{mesh.name}: hull length {length:.6g} m is {ratio:.4g} x the stated lpp "
                                    f"{expected_length_m:g} m{hint}")
    else:
        lo, hi = PLAUSIBLE_LENGTH_M
        if not lo <= length <= hi:
            raise InputError(field, f"{mesh.name}: hull length {length:.6g} m is outside the plausible "
                                    f"{lo:g}-{hi:g} m; wrong units or scale?")
    if report is not None:
        report.extent_m = [float(x) for x in np.ptp(mesh.vertices, axis=0)]
