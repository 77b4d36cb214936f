"""Structured quadrilateral panels on a hull.

The closed hull (ship frame) is put in the water frame (trim, z = 0 at the
waterline), clipped below the waterline and to the port half (y > 0), and
cut by stations (planes x = const). Each station's half-section is chained
from the keel / centreline to the waterline (sections with several parts,
e.g. a bulb separate from the stem, are joined along the centreplane y = 0;
the centreplane panels this makes are dropped; parts that meet on the
centreplane, as where a bulb's underside pinches against the stem, follow
each other end to start), resampled by arc length to
the same number of points (sharp corners such as a chine or a box bilge are
kept as points), and neighbouring stations are joined into quads. Stations
are square to the keel (planes of constant ship-frame x, also at trim). Where
a stem or a stern counter meets the waterline between two stations (aft of
a bulb, forward of a stern overhang) and the halves would leave a gap there
above :data:`WATERLINE_GAP_TOL`, the nearest station is moved just inside
that end of the waterline's centreline, so that the halves meet. Where a
section degenerates (a pointed end) quads collapse to triangles. An end
station with real section area (an immersed transom) is closed by a flat
face. The port half is mirrored to starboard. The wetted mesh's closure
(:func:`wetted_closure`, checked by :func:`check_closed` against
:data:`CLOSURE_TOL`) is recorded in its quality metadata.

Densities: :data:`MESH_DENSITIES` gives target panel counts (both sides) on
the wetted hull: ``coarse`` 600, ``medium`` 1500, ``fine`` 3500. At
``medium`` the panels reproduce the mesh hydrostatics (volume, wetted area)
to about 1 % on the catalogue ships. :data:`MAX_PANELS` bounds any request.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..errors import InputError, LimitError, require_finite, require_positive_finite
from .checks import drop_unused, normalise_faces, weld
from .clip import _chain_compact, _plane_section_nb, clip_below
from .hydrostatics import _cross, _pairwise_sum, to_water_frame
from .mesh import Mesh

#: Target panel counts (both sides) on the wetted hull of a ship.
MESH_DENSITIES: dict[str, int] = {"coarse": 600, "medium": 1500, "fine": 3500}

#: Largest panel count any panelling request may produce (both sides).
MAX_PANELS: int = 20_000

#: Sharp corners of a section (turning angle above this) are kept as points.
CORNER_ANGLE_RAD: float = math.radians(35.0)

#: Largest closure defect of a wetted mesh (:func:`wetted_closure`, m^2 per
#: m^2 of wetted area): ten times what panel_wetted_hull gives on the
#: catalogue hulls, well below a panelling with a fold or a gap (1e-3 and
#: more); the measurements are in docs/hulls.md.
CLOSURE_TOL: float = 3e-4


def resolve_density(panel_size_m: float | None, n_panels: int | None,
                    density: str | None = None) -> tuple[float | None, int | None]:
    if density is not None:
        if density not in MESH_DENSITIES:
            raise InputError("mesh", f"unknown mesh density {density!r}; known: {', '.join(MESH_DENSITIES)}")
        return None, MESH_DENSITIES[density]
    if panel_size_m is not None and n_panels is not None:
        raise InputError("panel_size_m", "give panel_size_m or n_panels, not both")
    if panel_size_m is not None:
        return require_positive_finite("panel_size_m", panel_size_m), None
    if n_panels is not None:
        try:
            n = int(n_panels)
        except (TypeError, ValueError):
            raise InputError("n_panels", f"must be an integer, got {n_panels!r}") from None
        if n < 16:
            raise InputError("n_panels", f"must be at least 16, got {n}")
        if n > MAX_PANELS:
            raise LimitError("n_panels", f"{n} panels requested, more than the limit {MAX_PANELS}")
        return None, n
    return None, MESH_DENSITIES["medium"]


def panel_wetted_hull(hull_mesh: Mesh, draft_m: float, panel_size_m: float | None = None,
                      n_panels: int | None = None, trim_rad: float = 0.0, *, symmetric_half: bool = False) -> Mesh:
    """Structured panels on the wetted hull below the waterline, water frame.

    ``hull_mesh``: closed, outward hull in the ship frame. ``draft_m``:
    midship draught; ``trim_rad`` positive by the head. Give a panel size
    (m) or a target count (both sides); neither means ``medium``. Returns a
    :class:`Mesh` in the water frame (z = 0 at the waterline, negative
    below) with outward normals; both sides, or with ``symmetric_half`` only
    the port half (y >= 0) with ``meta["symmetry"] = "y"``. The waterplane
    itself is not panelled (the mesh is open at z = 0). ``meta`` carries the
    station/girth counts and :func:`panel_quality` statistics, with
    ``quality["closure"]`` the :func:`wetted_closure`; a panelling that
    does not close (above :data:`CLOSURE_TOL`) says so in
    ``meta["warnings"]``, and :func:`check_closed` (which the double-body
    solver applies to these meshes) refuses it; it is not refused here.
    Off the design condition (600 panels, trim -0.01..0.01 rad, 0.8..1.1 T)
    the catalogue hulls and the FHR model close to at most 2.8e-5 (the
    stations are square to the keel, so a transom stays one station at any
    trim, and where the stem or a stern counter would leave a gap a station
    is moved onto the end of the waterline's centreline).
    A hull with no freeboard (the kcs-model mesh is cut at its waterline)
    trimmed or sunk gets its deck under water: that is warned of, and the
    deck is panelled as the hull surface it is.
    """
    hull_mesh = getattr(hull_mesh, "mesh", hull_mesh)  # a HullGeometry will do
    if not isinstance(hull_mesh, Mesh):
        raise InputError("hull_mesh", "must be a solvers.hull.mesh.Mesh (or a HullGeometry)")
    draft_m = require_finite("draft_m", draft_m)
    trim_rad = require_finite("trim_rad", trim_rad)
    size, count = resolve_density(panel_size_m, n_panels)
    wm = Mesh(to_water_frame(hull_mesh.vertices, draft_m, 0.0, trim_rad), hull_mesh.faces, hull_mesh.name)
    wet = clip_below(wm, (0.0, 0.0, 1.0), 0.0).mesh
    if wet.n_panels == 0 or _encloses_no_volume(wet):
        raise InputError("draft_m", f"draft {draft_m:g} m does not immerse the hull")
    if np.all(wm.vertices[:, 2] < 0):
        raise InputError("draft_m", f"draft {draft_m:g} m is above the deck: the hull is fully submerged")
    # stations square to the keel (planes of constant ship-frame x): a transom
    # square to the keel stays one station plane at any trim
    out = _structured(wet, size, count, "wetted", station_axis=(math.cos(trim_rad), -math.sin(trim_rad)))
    out.meta.update({"frame": "water", "draft_m": float(draft_m), "trim_rad": float(trim_rad)})
    out = _finish(out, symmetric_half, f"{hull_mesh.name} wetted T={draft_m:g} m")
    awash = _deck_awash_x(hull_mesh.vertices, wm.vertices)
    if awash is not None:
        out.meta["warnings"].append("the deck is awash: the hull's highest points are under "
                                    f"water from x = {awash[0]:.4g} "
                                    f"to {awash[1]:.4g} m (water frame); the panels include the deck there (a hull "
                                    "cut at its waterline has no freeboard to trim or sink into)")
    closure = wetted_closure(out)
    out.meta["quality"]["closure"] = closure
    if not closure <= CLOSURE_TOL:
        out.meta["warnings"].append(f"the wetted panels are not closed: closure {closure:.2g} above {CLOSURE_TOL:g} "
                                    "(a gap or folded panels); the double-body solver refuses this mesh")
    return out


def _deck_awash_x(ship_vertices: np.ndarray, water_vertices: np.ndarray) -> tuple[float, float] | None:
    """Water-frame x range (m) of the hull's highest vertices (within 1e-6
    of the height of the ship-frame top) that lie below the waterline, or
    None: a flat deck or lid is awash there."""
    z = ship_vertices[:, 2]
    top = float(z.max())
    high = z >= top - 1e-6 * max(top - float(z.min()), 1e-300)
    wet = high & (water_vertices[:, 2] < 0.0)
    if not np.any(wet):
        return None
    x = water_vertices[wet, 0]
    return float(x.min()), float(x.max())


def wetted_closure(mesh: Mesh) -> float:
    """Closure defect of a wetted mesh in the water frame (m^2 / m^2):
    |x, y components of sum_j A_j n_j| over sum_j A_j.

    A surface whose only opening is the flat waterplane z = 0 (or a closed
    body) has zero vector area apart from the lid's, which is along z, so
    this is zero up to round-off and panelling error; gaps and folded
    (inward-facing) panels make it finite. For a port half
    (``meta["symmetry"] == "y"``, open on the centreplane by design) the x
    component alone."""
    va = (mesh.normals * mesh.areas[:, None]).sum(axis=0)
    area = float(mesh.areas.sum())
    half = (mesh.meta or {}).get("symmetry") == "y"
    gap = abs(float(va[0])) if half else math.hypot(float(va[0]), float(va[1]))
    return gap / area if area > 0 else math.inf


def check_closed(mesh: Mesh, field: str = "mesh", tol: float = CLOSURE_TOL) -> Mesh:
    """``mesh`` if its :func:`wetted_closure` is at most ``tol`` (default
    :data:`CLOSURE_TOL`), else :class:`InputError` on ``field``: a wetted
    mesh that is not closed is a net source for a panel method, and its
    forces are meaningless."""
    c = wetted_closure(mesh)
    if not c <= tol:
        raise InputError(field, f"the wetted panels are not closed: |x, y components of sum(A n)| is {c:.2g} of the "
                                f"wetted area {float(mesh.areas.sum()):.4g} m^2, above {tol:g} (a gap or folded, "
                                "inward-facing panels; the waterplane z = 0 is the only opening allowed)")
    return mesh


def _surface_area(vert: np.ndarray, faces: np.ndarray) -> float:
    """``Mesh(vert, faces).surface_area`` (m^2) to the last bit: the panel
    areas |(c2 - c0) x (c3 - c1)| / 2 in one numba pass, summed in numpy's
    pairwise order."""
    return float(_pairwise_sum(_panel_areas(vert, faces), 0, len(faces)))


@njit(cache=True)
def _panel_areas(vert, faces):
    """Areas of :attr:`Mesh.areas`: the norm of half the diagonals' cross product."""
    out = np.empty(faces.shape[0])
    for k in range(faces.shape[0]):
        c0, c1, c2 = _cross(vert[faces[k, 2], 0] - vert[faces[k, 0], 0], vert[faces[k, 2], 1] - vert[faces[k, 0], 1],
                            vert[faces[k, 2], 2] - vert[faces[k, 0], 2], vert[faces[k, 3], 0] - vert[faces[k, 1], 0],
                            vert[faces[k, 3], 1] - vert[faces[k, 1], 1], vert[faces[k, 3], 2] - vert[faces[k, 1], 2])
        x, y, z = 0.5 * c0, 0.5 * c1, 0.5 * c2
        out[k] = math.sqrt(x * x + y * y + z * z)
    return out


def _encloses_no_volume(wet: Mesh) -> bool:
    """``0 <= wet.volume < 1e-12`` (m^3): the clipped hull holds no water.

    The divergence-theorem volume is estimated first in one numba pass (the
    formula of :attr:`Mesh.volume`, same corners, area vectors and
    centroids); ``wet.volume`` itself is evaluated only when the estimate
    lies within 1e-9 of the summed term magnitudes of that interval, so the
    decision is the one ``wet.volume`` gives."""
    vol, mag = _volume_estimate(wet.vertices, wet.faces)
    margin = 1e-9 * mag
    if vol - margin >= 1e-12 or vol + margin < 0.0:
        return False
    v = wet.volume
    return v >= 0 and abs(v) < 1e-12


@njit(cache=True)
def _volume_estimate(vert, faces):
    """(sum over panels of area vector . centroid / 3, sum of the magnitudes
    of the terms / 3); area vectors and centroids as :class:`Mesh` has them."""
    tot = 0.0
    mag = 0.0
    c = np.empty((4, 3))
    g = np.empty((2, 3))
    t = np.empty(2)
    for k in range(faces.shape[0]):
        for j in range(4):
            for q in range(3):
                c[j, q] = vert[faces[k, j], q]
        d0, d1, d2 = _cross(c[2, 0] - c[0, 0], c[2, 1] - c[0, 1], c[2, 2] - c[0, 2],
                            c[3, 0] - c[1, 0], c[3, 1] - c[1, 1], c[3, 2] - c[1, 2])
        a0, a1, a2 = 0.5 * d0, 0.5 * d1, 0.5 * d2
        tri = faces[k, 3] == faces[k, 2]
        for s in range(1 if tri else 2):  # split along 0-2 (s = 0) and 1-3 (s = 1)
            i0, i1, i2, i3 = s, s + 1, (s + 2) % 4, (s + 3) % 4
            for h in range(2):
                ib, ic = (i1, i2) if h == 0 else (i2, i3)
                x0, x1, x2 = _cross(c[ib, 0] - c[i0, 0], c[ib, 1] - c[i0, 1], c[ib, 2] - c[i0, 2],
                                    c[ic, 0] - c[i0, 0], c[ic, 1] - c[i0, 1], c[ic, 2] - c[i0, 2])
                t[h] = 0.5 * math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
            tt = t[0] + t[1]
            for q in range(3):
                if tt > 0:
                    g[s, q] = ((c[i0, q] + c[i1, q] + c[i2, q]) / 3.0 * t[0]
                               + (c[i0, q] + c[i2, q] + c[i3, q]) / 3.0 * t[1]) / tt
                else:
                    g[s, q] = (c[0, q] + c[1, q] + c[2, q] + c[3, q]) / 4.0
        if tri:
            x, y, z = g[0, 0], g[0, 1], g[0, 2]
        else:
            x, y, z = 0.5 * (g[0, 0] + g[1, 0]), 0.5 * (g[0, 1] + g[1, 1]), 0.5 * (g[0, 2] + g[1, 2])
        tot += a0 * x + a1 * y + a2 * z
        mag += abs(a0 * x) + abs(a1 * y) + abs(a2 * z)
    return tot / 3.0, mag / 3.0


def panel_hull(hull_mesh: Mesh, panel_size_m: float | None = None, n_panels: int | None = None, *,
               bulwark=None, deck_edge_m: np.ndarray | None = None, symmetric_half: bool = False) -> Mesh:
    """Structured panels on the whole closed hull up to and including the
    deck, ship frame (seakeeping, water on deck). With a
    :class:`~solvers.hull.geometry.Bulwark` (or a list of them, one per well) and the port deck edge points,
    the bulwark is added as a single sheet of panels (normal outboard) on
    both sides, marked in ``meta["bulwark_panels"]`` (indices)."""
    hull_mesh = getattr(hull_mesh, "mesh", hull_mesh)
    size, count = resolve_density(panel_size_m, n_panels)
    top = float(hull_mesh.vertices[:, 2].max())
    lifted = hull_mesh.translated(dz=-(top + 1e-6 * max(top, 1.0)))
    out = _structured(lifted, size, count, "hull")
    out = Mesh(out.vertices + np.array([0.0, 0.0, top + 1e-6 * max(top, 1.0)]), out.faces, out.name, out.meta)
    out.meta["frame"] = "ship"
    half = _finish(out, True, f"{hull_mesh.name} hull")
    if bulwark is not None and deck_edge_m is not None:
        bulwarks = bulwark if isinstance(bulwark, (list, tuple)) else [bulwark]
        bw = _bulwark_panels(bulwarks[0], np.asarray(deck_edge_m, float), out.meta["panel_size_m"])
        for b in bulwarks[1:]:
            bw = bw + _bulwark_panels(b, np.asarray(deck_edge_m, float), out.meta["panel_size_m"])
        n0 = half.n_panels
        half = Mesh(np.vstack([half.vertices, bw.vertices]), np.vstack([half.faces, bw.faces + len(half.vertices)]),
                    half.name, half.meta)
        half.meta["bulwark_panels_half"] = [n0, half.n_panels]
    if symmetric_half:
        return half
    full = half + half.mirrored(1)
    full.meta.update(half.meta)
    full.meta["symmetry"] = None
    if "bulwark_panels_half" in half.meta:
        a, b = half.meta["bulwark_panels_half"]
        full.meta["bulwark_panels"] = list(range(a, b)) + list(range(half.n_panels + a, half.n_panels + b))
    full.meta["quality"] = panel_quality(full)
    return full


def _bulwark_panels(bulwark, deck_edge: np.ndarray, size: float) -> Mesh:
    x = deck_edge[:, 0]
    nx = max(2, int(math.ceil(bulwark.length_m / size)))
    xs = np.linspace(bulwark.x_aft_m, bulwark.x_fore_m, nx + 1)
    y = np.interp(xs, x, deck_edge[:, 1])
    z = np.interp(xs, x, deck_edge[:, 2])
    if bulwark.top_m is not None:
        top = np.interp(xs, bulwark.top_m[:, 0], bulwark.top_m[:, 2])
    else:
        top = z + bulwark.height_m
    nz = max(1, int(math.ceil(float(np.max(top - z)) / size)))
    s = np.linspace(0.0, 1.0, nz + 1)
    zz = z[:, None] + s[None, :] * (top - z)[:, None]
    v = np.column_stack([np.repeat(xs, nz + 1), np.repeat(y, nz + 1), zz.ravel()])
    idx = np.arange(len(v)).reshape(nx + 1, nz + 1)
    # (+z) x (+x) = +y: the normal points outboard on the port side
    f = np.column_stack([idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()])
    return Mesh(v, f, "bulwark")


def _finish(half: Mesh, symmetric_half: bool, name: str) -> Mesh:
    meta = dict(half.meta)
    if symmetric_half:
        m = Mesh(half.vertices, half.faces, name, meta)
        m.meta["symmetry"] = "y"
        m.meta["quality"] = panel_quality(m)
        return m
    full, _ = weld(half + half.mirrored(1))
    full = Mesh(full.vertices, full.faces, name, meta)
    full.meta["symmetry"] = None
    full.meta["quality"] = panel_quality(full)
    return full


def _structured(body: Mesh, size: float | None, count: int | None, what: str,
                station_axis: tuple[float, float] = (1.0, 0.0)) -> Mesh:
    """Port-half structured panels of the part of ``body`` below z = 0 (which
    must already lie below z = 0), z kept as is. Stations are the planes
    ``cx x + cz z = const`` for ``station_axis = (cx, cz)`` (a unit vector;
    the default, planes x = const; a trimmed hull's are square to its keel)."""
    cx, cz = station_axis
    half = clip_below(body, (0.0, -1.0, 0.0), 0.0).mesh  # keep y > 0
    # station coordinate of every vertex
    x_v = half.vertices @ np.array([cx, 0.0, cz])
    face_x = x_v[half.faces]  # (n, 4) corner station coordinate
    xmin, xmax = float(face_x.min()), float(face_x.max())
    length = xmax - xmin
    area_half = _surface_area(half.vertices, half.faces)  # = half.surface_area
    if count is not None:
        size = math.sqrt(area_half / (0.5 * count))
    nx = max(2, int(math.ceil(length / size)))
    if count is not None:
        ns = max(2, int(round(0.5 * count / nx)))
        est = 2 * nx * ns
    else:
        est = int(2 * area_half / size**2)
    if est > MAX_PANELS:
        raise LimitError("panel_size_m", f"about {est} panels for panel size {size:.4g} m, more "
                                         f"than the limit {MAX_PANELS}")
    # stations, refined towards the ends (spacing halves there)
    s = np.linspace(0.0, 1.0, nx + 1)
    xs = xmin + length * (s - 0.5 * np.sin(2 * np.pi * s) / (2 * np.pi))
    eps = 1e-6 * length
    xs[0] += eps
    xs[-1] -= eps
    # each station cuts only the faces spanning it; distances as clip_below's
    tol = 1e-9 * (1.0 + float(np.abs(half.vertices).max()))
    flat, bounds = _faces_spanning(face_x, xs)
    curves, lost = _section_curves(half.vertices, half.faces, x_v, xs, flat, bounds, tol)
    # a station at an end of the waterline's centreline where the halves
    # would not meet there (a stem aft of a bulb or a forefoot, a stern
    # counter ahead of an overhang, at trim or another draught); just inside
    # the end the section's last point is on the waterline within eps of the
    # centreplane (just beyond it, or at the end itself, the section may lose
    # its upper part where the stem or counter meets the waterline above a
    # bulb neck or a skeg)
    gaps = [_top_gap(curves[k], curves[k + 1], tol) for k in range(len(xs) - 1)]
    limit = WATERLINE_GAP_TOL * 2.0 * area_half
    if max(gaps) > limit:
        used = np.unique(half.faces)  # the clipped mesh keeps the vertices it cut away
        for target in _waterline_end_targets(half.vertices[used], x_v[used], eps, tol):
            k = int(np.searchsorted(xs, target)) - 1  # target in [xs[k], xs[k + 1])
            # the pair's gap anew: the other end's move may have changed its curves
            if not (0 <= k <= len(xs) - 2 and _top_gap(curves[k], curves[k + 1], tol) > limit):
                continue
            j = _move_station_to(xs, target, eps)
            if j is not None:
                fj, bj = _faces_spanning(face_x, xs[j:j + 1])
                (curves[j],), (lost[j],) = _section_curves(half.vertices, half.faces, x_v, xs[j:j + 1], fj, bj, tol)
    skipped = 0.0
    for v in lost:
        skipped += v
    girths = [c[1][-1] if c is not None else 0.0 for c in curves]
    if count is None:
        ns = max(2, int(math.ceil(max(girths) / size)))
        if 2 * nx * ns > MAX_PANELS:
            raise LimitError("panel_size_m", f"{2 * nx * ns} panels for panel size {size:.4g} m, more "
                                             f"than the limit {MAX_PANELS}")
    pts = _resample_all(curves, ns, xs)  # (nx+1, ns+1, 3)
    pts[:, :, 0] = (xs[:, None] - cz * pts[:, :, 2]) / cx  # points on their station planes
    idx = np.arange(pts.shape[0] * pts.shape[1]).reshape(pts.shape[:2])
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    faces = [np.column_stack([a, b, c, d])]
    verts = [pts.reshape(-1, 3)]
    n_v = len(verts[0])
    # flat end faces where the end section has area (immersed transom, blunt ends)
    # (a pointed end instead is put on the centreplane, so that both sides meet there)
    for end, sign in ((0, -1.0), (-1, 1.0)):
        p = pts[end]
        sec_area = _half_section_area(p)
        if sec_area > 0.25 * size**2:
            ev, ef = _end_face(p, size, sign)
            ev[:, 0] = (xs[end] - cz * ev[:, 2]) / cx
            faces.append(ef + n_v)
            verts.append(ev)
            n_v += len(ev)
        else:
            verts[0].reshape(pts.shape)[end, :, 1] = 0.0
    m = Mesh(np.vstack(verts), np.vstack(faces), what)
    m, _ = weld(m, tol_rel=1e-9)
    f, degenerate = normalise_faces(m.faces)
    m = Mesh(m.vertices, f)
    tol = 1e-7 * max(length, 1.0)
    on_centre = np.all(np.abs(m.vertices[m.faces][:, :, 1]) < tol, axis=1)
    small = m.areas <= 1e-10 * size**2
    m = m.extract(~(degenerate | on_centre | small))
    m = drop_unused(m)
    meta = {"n_stations": int(nx + 1), "n_girth": int(ns), "panel_size_m": float(size), "warnings": []}
    if skipped > 0:
        kept = sum(_half_section_area(p) for p in pts)
        frac = skipped / (skipped + kept)
        meta["skipped_section_area_fraction"] = float(frac)
        meta["warnings"].append(f"section parts off the centreplane (separate appendages or skegs) not panelled: "
                                f"{frac:.2%} of the section area")
    return Mesh(m.vertices, m.faces, what, meta)


#: A station is moved onto an end of the waterline's centreline only where
#: the stations as laid out would leave a gap there above this share of the
#: wetted area (a tenth of :data:`CLOSURE_TOL`): below it the mesh closes
#: well inside the rule, and a moved station costs mesh convergence
#: (docs/hulls.md).
WATERLINE_GAP_TOL: float = 0.1 * CLOSURE_TOL


def _waterline_end_targets(vertices: np.ndarray, x_v: np.ndarray, eps: float, tol: float) -> list[float]:
    """Station coordinates ``eps`` inside the two ends of the waterline's
    centreline (its first and last corners with y = 0 and z = 0: a stem,
    a stern counter or a transom's centre), foremost first; none if the
    waterline never meets the centreplane. ``vertices`` (water frame) and
    ``x_v`` (station coordinates) are those of the surface's corners; a
    corner within ``tol`` of a plane is on it."""
    ends = (np.abs(vertices[:, 2]) <= tol) & (np.abs(vertices[:, 1]) <= tol)
    if not np.any(ends):
        return []
    sw = x_v[ends]
    return [float(sw.max()) - eps, float(sw.min()) + eps]


def _top_gap(lower, upper, tol: float) -> float:
    """Projected area (m^2) of the triangle two neighbouring section curves
    leave open between the port and starboard halves: one's last point on
    the waterline off the centreplane (y > tol), the other's on the
    centreplane below the waterline (z < -tol); 0 otherwise.

    Why it opens: the quads joining the stations run from the one's
    waterline point to the other's centreplane point, and their mirror
    images do not meet that edge."""
    if lower is None or upper is None:
        return 0.0
    a, b = lower[0][-1], upper[0][-1]
    for wl, cp in ((a, b), (b, a)):
        if abs(wl[1]) <= tol and wl[0] > tol and abs(cp[0]) <= tol and cp[1] < -tol:
            return float(wl[0] * -cp[1])
    return 0.0


def _move_station_to(xs: np.ndarray, target: float, eps: float) -> int | None:
    """Move, in place, the interior station nearest ``target`` onto it (the
    end stations, the hull's extremities, never move: a neighbour does), and
    return its index; None, and nothing moved, if ``target`` is within
    ``eps`` of an end or outside."""
    if not xs[0] + eps < target < xs[-1] - eps:
        return None
    j = int(np.argmin(np.abs(xs - target)))
    j = min(max(j, 1), len(xs) - 2)
    if not xs[j - 1] < target < xs[j + 1]:
        return None
    xs[j] = target
    return j


def _faces_spanning(face_x: np.ndarray, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each station x in ``xs`` the indices (increasing) of the faces
    whose corners' x (``face_x``, (n, 4)) reach from at most x to at least
    x: station k's are ``flat[bounds[k]:bounds[k + 1]]``."""
    lo = np.ascontiguousarray(face_x.min(axis=1))
    hi = np.ascontiguousarray(face_x.max(axis=1))
    xs = np.ascontiguousarray(xs, dtype=float)
    if not np.all(np.diff(xs) > 0):  # not increasing: station by station
        sel = [np.nonzero((lo <= xi) & (hi >= xi))[0] for xi in xs]
        return (np.concatenate(sel) if sel else np.zeros(0, np.int64)).astype(np.int64), \
            np.concatenate([[0], np.cumsum([len(q) for q in sel])]).astype(np.int64)
    return _faces_spanning_nb(lo, hi, xs)


@njit(cache=True)
def _faces_spanning_nb(lo, hi, xs):
    """:func:`_faces_spanning` for increasing ``xs``: station k is spanned
    by face f iff lo[f] <= xs[k] <= hi[f], i.e. first <= k < last below."""
    first = np.searchsorted(xs, lo, side="left")
    last = np.searchsorted(xs, hi, side="right")
    n_st = len(xs)
    count = np.zeros(n_st + 1, np.int64)
    for f in range(len(lo)):
        for k in range(first[f], last[f]):
            count[k + 1] += 1
    bounds = np.cumsum(count)
    fill = bounds[:-1].copy()
    flat = np.empty(bounds[-1], np.int64)
    for f in range(len(lo)):
        for k in range(first[f], last[f]):
            flat[fill[k]] = f
            fill[k] += 1
    return flat, bounds


def _section_curves(vertices, faces, x_v, xs, flat, bounds, tol):
    """:func:`_section_curve` at every station (faces of station k:
    ``faces[flat[bounds[k]:bounds[k + 1]]]``): (curves, lost areas)."""
    ok, yz, sl, offs, lost = _section_curves_nb(np.ascontiguousarray(vertices, dtype=float),
                                                np.ascontiguousarray(x_v, dtype=float),
                                                np.ascontiguousarray(xs, dtype=float), np.ascontiguousarray(faces),
                                                flat, bounds, float(tol))
    curves = [(yz[offs[k]:offs[k + 1]], sl[offs[k]:offs[k + 1]]) if ok[k] else None for k in range(len(xs))]
    return curves, lost.tolist()


@njit(cache=True)
def _section_curves_nb(v, x_v, xs, faces, flat, bounds, tol):
    """:func:`_section_curves`: (found, yz and arc lengths of all stations
    one after the other, their offsets, lost areas)."""
    n_st = len(xs)
    cap = 4 * len(flat) + 2 * n_st  # a section has at most two cut points per face triangle
    yz_all = np.empty((cap, 2))
    sl_all = np.empty(cap)
    offs = np.zeros(n_st + 1, np.int64)
    ok = np.zeros(n_st, np.bool_)
    lost = np.zeros(n_st)
    for k in range(n_st):
        o = offs[k]
        offs[k + 1] = o
        nf = bounds[k + 1] - bounds[k]
        if nf == 0:
            continue
        fs = np.empty((nf, 4), np.int64)
        for q in range(nf):
            for j in range(4):
                fs[q, j] = faces[flat[bounds[k] + q], j]
        found, yz, sl, lo = _section_curve_nb(v, x_v, xs[k], fs, tol)
        lost[k] = lo
        if found:
            ok[k] = True
            m = len(sl)
            for q in range(m):
                yz_all[o + q, 0] = yz[q, 0]
                yz_all[o + q, 1] = yz[q, 1]
                sl_all[o + q] = sl[q]
            offs[k + 1] = o + m
    return ok, yz_all, sl_all, offs, lost


def _section_curve(vertices: np.ndarray, faces: np.ndarray, x_v: np.ndarray, xi: float, tol: float):
    """Half-section of the port-half surface (``faces`` on ``vertices``) by
    the station plane x_v = ``xi`` (``x_v``: station coordinate of every vertex; the distances
    x_v - xi are those of :func:`~solvers.hull.clip.clip_below`):
    ((points (m, 2) as (y, z), cumulative arc length (m,)) chained keel ->
    waterline, or None; the area of the loops left out, m^2). ``tol``:
    length below which points coincide (m).

    The cut is :func:`~solvers.hull.clip.plane_section`, chained as
    :func:`~solvers.hull.clip.chain_segments` does; chains of one point are
    dropped; a chain of more than two points whose ends both lie off the
    half surface's boundary (y = 0, z = 0) is a loop off the centreplane (a
    separate appendage): not panelled, its area counted. The open chains
    are joined by increasing z of their first point (ties in chain order),
    except that a chain starting within ``tol`` of another's last point
    follows that one (:func:`_follow_ends`); y within ``tol`` of the
    centreplane set to 0, points within ``tol`` of their predecessor
    dropped."""
    if len(faces) == 0:
        return None, 0.0
    ok, yz, sl, lost = _section_curve_nb(np.ascontiguousarray(vertices, dtype=float),
                                         np.ascontiguousarray(x_v, dtype=float), float(xi),
                                         np.ascontiguousarray(faces, dtype=np.int64), float(tol))
    return ((yz, sl) if ok else None), lost


@njit(cache=True)
def _section_curve_nb(v, x_v, xi, faces, tol):
    """:func:`_section_curve` in one pass: (found, yz, arc length, lost area)."""
    d = np.empty(len(x_v))  # only the corners of ``faces`` are read
    for r in range(faces.shape[0]):
        for q in range(4):
            d[faces[r, q]] = x_v[faces[r, q]] - xi
    pts, seg = _plane_section_nb(v, d, faces)
    none = np.zeros((0, 2))
    if len(seg) == 0:
        return False, none, np.zeros(0), 0.0
    ids, bounds = _chain_compact(seg[:, 0].copy(), seg[:, 1].copy(), len(pts))
    # each chain without repeated consecutive points (all three coordinates)
    kept = np.empty(len(ids), np.int64)
    cstart = np.empty(len(bounds), np.int64)
    nk = 0
    for c in range(len(bounds) - 1):
        cstart[c] = nk
        for q in range(bounds[c], bounds[c + 1]):
            p = ids[q]
            if q > bounds[c]:
                r = ids[q - 1]
                if pts[p, 0] == pts[r, 0] and pts[p, 1] == pts[r, 1] and pts[p, 2] == pts[r, 2]:
                    continue
            kept[nk] = p
            nk += 1
    cstart[len(bounds) - 1] = nk
    lost = 0.0
    open_c = np.empty(len(bounds), np.int64)
    n_open = 0
    for c in range(len(bounds) - 1):
        k0, k1 = cstart[c], cstart[c + 1]
        m = k1 - k0
        if m < 2:
            continue
        pa, pb = kept[k0], kept[k1 - 1]
        on_boundary = (abs(pts[pa, 1]) <= tol or abs(pts[pb, 1]) <= tol
                       or abs(pts[pa, 2]) <= tol or abs(pts[pb, 2]) <= tol)
        if m > 2 and not on_boundary:  # a loop off the centreplane: its area (shoelace)
            term = np.empty(m)
            for q in range(m):
                i, j = kept[k0 + q], kept[k0 + (q + 1) % m]
                term[q] = pts[i, 1] * pts[j, 2] - pts[j, 1] * pts[i, 2]
            lost += 0.5 * abs(_pairwise_sum(term, 0, m))
            continue
        # insert by (ends on the waterline, first z), after equal keys (a
        # stable sort): the side shell's chain, which reaches the waterline,
        # comes last even where a sliver at the keel starts above its first
        # point (a bulb's underside touching the centreplane, off by more
        # than tol from the side's start)
        wl = abs(pts[pb, 2]) <= tol
        q = n_open
        while q > 0:
            prev = open_c[q - 1]
            prev_wl = abs(pts[kept[cstart[prev + 1] - 1], 2]) <= tol
            prev_after = prev_wl > wl or (prev_wl == wl and pts[kept[cstart[prev]], 2] > pts[pa, 2])
            if not prev_after:
                break
            open_c[q] = prev
            q -= 1
        open_c[q] = c
        n_open += 1
    if n_open == 0:
        return False, none, np.zeros(0), lost
    open_c = _follow_ends(pts, kept, cstart, open_c[:n_open], tol)
    total = 0
    for q in range(n_open):
        total += cstart[open_c[q] + 1] - cstart[open_c[q]]
    yz = np.empty((total, 2))
    r = 0
    for q in range(n_open):
        for k in range(cstart[open_c[q]], cstart[open_c[q] + 1]):
            yz[r, 0] = pts[kept[k], 1]
            yz[r, 1] = pts[kept[k], 2]
            if abs(yz[r, 0]) < tol:
                yz[r, 0] = 0.0
            r += 1
    # drop points within tol of their predecessor (in the joined list), in place
    nk = 1 if total > 0 else 0
    py, pz = (yz[0, 0], yz[0, 1]) if total > 0 else (0.0, 0.0)
    for q in range(1, total):
        dy = yz[q, 0] - py
        dz = yz[q, 1] - pz
        py, pz = yz[q, 0], yz[q, 1]
        if math.sqrt(dy * dy + dz * dz) > tol:
            yz[nk, 0] = py
            yz[nk, 1] = pz
            nk += 1
    if nk < 2:
        return False, none, np.zeros(0), lost
    yz = yz[:nk]
    sl = np.empty(nk)
    sl[0] = 0.0
    for q in range(1, nk):
        dy = yz[q, 0] - yz[q - 1, 0]
        dz = yz[q, 1] - yz[q - 1, 1]
        sl[q] = sl[q - 1] + math.sqrt(dy * dy + dz * dz)
    return True, yz, sl, lost


@njit(cache=True)
def _follow_ends(pts, kept, cstart, order, tol):
    """The open chains ``order`` (sorted by first z) re-ordered so that a
    chain whose first point lies within ``tol`` of another chain's last
    point comes right after it: a section that touches the centreplane
    between two of its parts (a pinch, as where a bulb meets the stem) is
    one curve cut in two there, and the parts must follow each other
    whatever their first z (by first z alone the lower part could come
    after the waterline end, and the resampled curve would run back down
    to the keel: folded panels). Runs of linked chains are emitted in the
    order of their first chain; where no chain links, the order is kept.
    Of several chains starting at one end point the first in ``order``
    follows."""
    n = len(order)
    succ = np.full(n, -1, np.int64)
    has_pred = np.zeros(n, np.bool_)
    for i in range(n):
        pe = kept[cstart[order[i] + 1] - 1]
        for j in range(n):
            if j == i or has_pred[j]:
                continue
            ps = kept[cstart[order[j]]]
            dy = pts[ps, 1] - pts[pe, 1]
            dz = pts[ps, 2] - pts[pe, 2]
            if math.sqrt(dy * dy + dz * dz) <= tol:
                succ[i] = j
                has_pred[j] = True
                break
    out = np.empty(n, np.int64)
    used = np.zeros(n, np.bool_)
    r = 0
    for stage in range(2):  # runs from chains without predecessor, then what is left (links in a cycle)
        for i in range(n):
            if used[i] or (stage == 0 and has_pred[i]):
                continue
            j = i
            while j != -1 and not used[j]:
                out[r] = order[j]
                used[j] = True
                r += 1
                j = succ[j]
    return out


def _resample_all(curves, ns: int, xs: np.ndarray) -> np.ndarray:
    """:func:`_resample` of every station's curve: (n_stations, ns + 1, 3)."""
    return np.array([_resample(c, ns, xi) for c, xi in zip(curves, xs, strict=True)])


def _resample(curve, ns: int, xi: float) -> np.ndarray:
    """``ns + 1`` points (x = xi, y, z) along a section curve, equal arc
    lengths apart, the one nearest each sharp corner (turning angle above
    CORNER_ANGLE_RAD) moved onto it; the keel point ns + 1 times if None."""
    if curve is None:
        return np.zeros((ns + 1, 3)) + np.array([xi, 0.0, 0.0])
    yz, sl = curve
    out, near = _resample_nb(yz, sl, int(ns), float(xi), CORNER_ANGLE_RAD)
    if near:  # a turning angle within round-off of the corner angle: decide it as numpy does
        return _resample_arrays(curve, ns, xi)
    return out


@njit(cache=True)
def _resample_nb(yz, sl, ns, xi, corner):
    """:func:`_resample_arrays` in one pass: (points, True if some turning
    angle lies within 1e-12 rad of ``corner``, where atan2 here and numpy's
    might decide the corner test differently)."""
    m = len(sl)
    total = sl[m - 1]
    t = np.empty(ns + 1)
    step = total / ns
    for j in range(ns + 1):
        t[j] = (j / ns) * total if step == 0 else j * step
    t[ns] = total
    near = False
    if m > 2 and total > 0:
        for k in range(1, m - 1):
            a1 = math.atan2(yz[k, 1] - yz[k - 1, 1], yz[k, 0] - yz[k - 1, 0])
            a2 = math.atan2(yz[k + 1, 1] - yz[k, 1], yz[k + 1, 0] - yz[k, 0])
            turn = abs((a2 - a1 + np.pi) % (2 * np.pi) - np.pi)
            if abs(turn - corner) <= 1e-12:
                near = True
            if turn > corner:
                j = 0
                best = abs(t[0] - sl[k])
                for q in range(1, ns + 1):
                    e = abs(t[q] - sl[k])
                    if e < best:
                        best = e
                        j = q
                if 0 < j < ns:
                    t[j] = sl[k]
        for q in range(1, ns + 1):  # sort (insertion: only the moved points are out of place)
            val = t[q]
            r = q - 1
            while r >= 0 and t[r] > val:
                t[r + 1] = t[r]
                r -= 1
            t[r + 1] = val
    out = np.empty((ns + 1, 3))
    for j in range(ns + 1):
        out[j, 0] = xi
        out[j, 1] = _interp1(t[j], sl, yz[:, 0])
        out[j, 2] = _interp1(t[j], sl, yz[:, 1])
    return out, near


@njit(cache=True)
def _interp1(x, xp, fp):
    """``np.interp(x, xp, fp)`` for increasing ``xp`` (numpy's formula and
    its end, exact-node and NaN rules)."""
    n = len(xp)
    if x != x:
        return x
    if x < xp[0]:
        return fp[0]
    if x > xp[n - 1]:
        return fp[n - 1]
    if n == 1:
        return fp[0]
    lo, hi = 0, n - 1  # the last j with xp[j] <= x
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    j = hi if xp[hi] <= x else lo
    if j == n - 1 or xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (x - xp[j]) + fp[j]
    if r != r:
        r = slope * (x - xp[j + 1]) + fp[j + 1]
        if r != r and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


def _resample_arrays(curve, ns: int, xi: float) -> np.ndarray:
    """:func:`_resample` by numpy array operations (the reference)."""
    yz, sl = curve
    total = sl[-1]
    t = np.linspace(0.0, total, ns + 1)
    if len(yz) > 2 and total > 0:
        d1 = np.diff(yz, axis=0)
        ang1 = np.arctan2(d1[:-1, 1], d1[:-1, 0])
        ang2 = np.arctan2(d1[1:, 1], d1[1:, 0])
        turn = np.abs((ang2 - ang1 + np.pi) % (2 * np.pi) - np.pi)
        for k in np.nonzero(turn > CORNER_ANGLE_RAD)[0] + 1:
            j = int(np.argmin(np.abs(t - sl[k])))
            if 0 < j < ns:
                t[j] = sl[k]
        t = np.sort(t)
    y = np.interp(t, sl, yz[:, 0])
    z = np.interp(t, sl, yz[:, 1])
    return np.column_stack([np.full(ns + 1, xi), y, z])


def _half_section_area(p: np.ndarray) -> float:
    """Area between the half-section points (keel -> waterline) and the centreplane."""
    y, z = p[:, 1], p[:, 2]
    yy = np.concatenate([y, [0.0]])
    zz = np.concatenate([z, [z[-1]]])
    return 0.5 * abs(float(np.sum(yy * np.roll(zz, -1) - np.roll(yy, -1) * zz)))


def _end_face(p: np.ndarray, size: float, sign: float) -> tuple[np.ndarray, np.ndarray]:
    """Flat face at an end station (an immersed transom), normal ``sign`` * x.

    A Coons patch on the half-section: its bottom side is the section curve
    from the keel to the point nearest the bilge corner (lowest, widest), its
    outer side the rest of the curve up to the waterline; the other two sides
    are the waterline (top) and the centreline (inner). The curve points are
    the hull panels' own station points, so the face closes the hull without
    gaps."""
    ns = len(p) - 1
    y, z = p[:, 1], p[:, 2]
    corner = np.array([y.max(), z.min()])
    m = int(np.argmin(np.hypot(y[1:ns] - corner[0], z[1:ns] - corner[1]))) + 1 if ns > 1 else 1
    x = p[0, 0]
    bottom = p[: m + 1]                       # u: 0 -> 1
    right = p[m:]                             # v: 0 -> 1
    top_start = np.array([x, 0.0, z[-1]])
    u = np.linspace(0.0, 1.0, m + 1)
    v = np.linspace(0.0, 1.0, ns - m + 1)
    top = top_start + u[:, None] * (p[-1] - top_start)
    left = p[0] + v[:, None] * (top_start - p[0])
    U, V = u[:, None, None], v[None, :, None]
    q = ((1 - V) * bottom[:, None, :] + V * top[:, None, :] + (1 - U) * left[None, :, :] + U * right[None, :, :]
         - ((1 - U) * (1 - V) * p[0] + U * (1 - V) * p[m] + (1 - U) * V * top_start + U * V * p[-1]))
    q[..., 0] = x
    idx = np.arange((m + 1) * (ns - m + 1)).reshape(m + 1, ns - m + 1)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    cc, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    # (along the bottom, ~ +y) x (upwards, ~ +z) = +x
    f = np.column_stack([a, b, cc, d]) if sign > 0 else np.column_stack([d, cc, b, a])
    del size
    return q.reshape(-1, 3), f


def panel_quality(mesh: Mesh) -> dict:
    """Panel statistics: count, triangles, aspect ratio (longest edge over
    area / longest edge; 1 for a square, ~1.15 equilateral triangle),
    size (sqrt of area, m) spread."""
    c = mesh.vertices[mesh.faces]
    e = np.linalg.norm(np.roll(c, -1, axis=1) - c, axis=2)
    emax = e.max(axis=1)
    a = mesh.areas
    with np.errstate(divide="ignore", invalid="ignore"):
        aspect = np.where(a > 0, emax**2 / a, np.inf)
    size = np.sqrt(a)
    return {
        "n_panels": int(mesh.n_panels),
        "n_triangles": int(mesh.is_triangle.sum()),
        "aspect_ratio_mean": float(np.mean(aspect)),
        "aspect_ratio_p95": float(np.percentile(aspect, 95)),
        "aspect_ratio_max": float(np.max(aspect)),
        "size_min_m": float(size.min()),
        "size_median_m": float(np.median(size)),
        "size_max_m": float(size.max()),
        "size_spread": float(size.max() / max(size.min(), 1e-300)),
        "area_m2": float(a.sum()),
    }
