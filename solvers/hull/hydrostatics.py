"""Hydrostatics of a closed hull mesh at any draught, heel and trim.

Frames and signs (docs/conventions.md): ship frame x forward from midship,
y to port, z up from the keel; heel positive to starboard (starboard side
down), trim positive by the head (bow down). ``draft_m`` is the draught at
midship on the centreline: the waterplane passes through the ship-frame
point (0, 0, draft_m), inclined by the heel and trim. The *water frame*
is the ship frame rotated by heel (about x) then trim (about the new y) and
shifted so that this point is the origin; z = 0 is the waterplane.

All volume integrals are exact for the polyhedron (divergence theorem with
fields that vanish on the lid z = 0, so only the wetted facets are needed);
waterplane integrals are exact by Green's theorem over the cut polygons.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

from ..errors import InputError, require_finite
from .clip import ClipResult, clip_below, triangle_faces
from .mesh import Mesh


def rotation(heel_rad: float = 0.0, trim_rad: float = 0.0) -> np.ndarray:
    """Ship frame -> water frame rotation: heel about x (starboard down for
    heel > 0), then trim about y (bow down for trim > 0)."""
    c, s = math.cos(heel_rad), math.sin(heel_rad)
    rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    c, s = math.cos(trim_rad), math.sin(trim_rad)
    ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return ry @ rx


def to_water_frame(points: np.ndarray, draft_m: float, heel_rad: float = 0.0, trim_rad: float = 0.0) -> np.ndarray:
    """Ship-frame points -> water frame (z = 0 at the waterplane)."""
    r = rotation(heel_rad, trim_rad)
    return (np.asarray(points, float) - np.array([0.0, 0.0, draft_m])) @ r.T


def to_ship_frame(points: np.ndarray, draft_m: float, heel_rad: float = 0.0, trim_rad: float = 0.0) -> np.ndarray:
    r = rotation(heel_rad, trim_rad)
    return np.asarray(points, float) @ r + np.array([0.0, 0.0, draft_m])


@dataclass
class Hydrostatics:
    """Hydrostatic particulars at one floating position. SI units.

    Centres of buoyancy (``lcb_m``, ``tcb_m``, ``vcb_m``) are in the ship
    frame (x from midship, y to port, z above the keel). Waterplane
    quantities are in the waterplane's own axes (water-frame x, y; identical
    to the ship's at even keel and upright): ``sf_m3`` = int x dA and
    ``if_m4`` = int x^2 dA about midship; ``it_m4`` = int (y - tcf)^2 dA about
    the centreline of flotation; ``il_m4`` = int (x - lcf)^2 dA about the
    LCF. ``km_m = vcb_m + bm_m`` and ``gm_m = km_m - kg_m`` are the initial
    (small-angle) transverse values about the current position.
    """

    draft_m: float
    heel_rad: float
    trim_rad: float
    displacement_m3: float
    lcb_m: float
    tcb_m: float
    vcb_m: float
    waterplane_area_m2: float
    lcf_m: float
    tcf_m: float
    sf_m3: float
    if_m4: float
    it_m4: float
    il_m4: float
    bm_m: float
    bml_m: float
    km_m: float
    kml_m: float
    wetted_area_m2: float
    lwl_m: float
    bwl_m: float
    kg_m: float | None = None
    gm_m: float | None = None
    gml_m: float | None = None

    def to_dict(self) -> dict:
        d = asdict(self)
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def waterplane_integrals(seg_xy: np.ndarray) -> dict:
    """Area and moments of the region bounded by counter-clockwise segments.

    ``seg_xy``: (k, 2, 2) segment end points (x, y). Returns a, sx = int x dA,
    sy = int y dA, ixx = int x^2 dA, iyy = int y^2 dA, ixy = int x y dA.
    Exact (Green's theorem, Simpson's rule exact for the cubic integrands).
    """
    p0, p1 = seg_xy[:, 0], seg_xy[:, 1]
    pm = 0.5 * (p0 + p1)
    x0, y0, x1, y1, xm, ym = p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1], pm[:, 0], pm[:, 1]
    dx, dy = x1 - x0, y1 - y0

    def simpson(f0, fm, f1):
        return (f0 + 4.0 * fm + f1) / 6.0

    return {
        "a": float(np.sum(dy * 0.5 * (x0 + x1))),
        "sx": float(np.sum(dy * simpson(x0**2, xm**2, x1**2)) / 2.0),
        "sy": float(-np.sum(dx * simpson(y0**2, ym**2, y1**2)) / 2.0),
        "ixx": float(np.sum(dy * simpson(x0**3, xm**3, x1**3)) / 3.0),
        "iyy": float(-np.sum(dx * simpson(y0**3, ym**3, y1**3)) / 3.0),
        "ixy": float(np.sum(dy * simpson(x0**2 * y0, xm**2 * ym, x1**2 * y1)) / 2.0),
    }


def volume_integrals(wet: Mesh) -> dict:
    """Volume and first moments of the body bounded by the wetted facets
    ``wet`` (water frame, below z = 0) and the lid z = 0. Exact for flat facets.

    Per triangle (quads split along 0-2): the vector area a = (e1 x e2)/2
    and, with the edge midpoints (exact for quadratics), v = a_z mean(z),
    mx = a_z mean(x z), my = a_z mean(y z), mz = a_z mean(z^2 / 2); summed
    as numpy sums them (pairwise), so the figures are those of the plain
    array expressions to the last bit."""
    terms = _volume_terms(wet.vertices, np.ascontiguousarray(triangle_faces(wet)))
    return {k: float(_pairwise_sum(terms[q], 0, terms.shape[1]))
            for q, k in enumerate(("v", "mx", "my", "mz", "wetted"))}


@njit(cache=True, inline="always")
def _cross(u0, u1, u2, w0, w1, w2):
    """u x w, componentwise (the operations of the written-out formula, so
    that the kernels calling it keep their results to the last bit)."""
    return u1 * w2 - u2 * w1, u2 * w0 - u0 * w2, u0 * w1 - u1 * w0


@njit(cache=True)
def _volume_terms(vert, tri):
    """(5, n) per-triangle terms of :func:`volume_integrals` (v, mx, my, mz, wetted area)."""
    n = tri.shape[0]
    out = np.empty((5, n))
    t = np.empty((3, 3))
    m = np.empty((3, 3))
    for k in range(n):
        for j in range(3):
            for c in range(3):
                t[j, c] = vert[tri[k, j], c]
        c0, c1, c2 = _cross(t[1, 0] - t[0, 0], t[1, 1] - t[0, 1], t[1, 2] - t[0, 2],
                            t[2, 0] - t[0, 0], t[2, 1] - t[0, 1], t[2, 2] - t[0, 2])
        a0, a1, a2 = 0.5 * c0, 0.5 * c1, 0.5 * c2
        for j in range(3):
            for c in range(3):
                m[j, c] = 0.5 * (t[j, c] + t[(j + 1) % 3, c])
        out[0, k] = a2 * ((t[0, 2] + t[1, 2] + t[2, 2]) / 3.0)
        out[1, k] = a2 * ((m[0, 0] * m[0, 2] + m[1, 0] * m[1, 2] + m[2, 0] * m[2, 2]) / 3.0)
        out[2, k] = a2 * ((m[0, 1] * m[0, 2] + m[1, 1] * m[1, 2] + m[2, 1] * m[2, 2]) / 3.0)
        out[3, k] = a2 * ((0.5 * m[0, 2] * m[0, 2] + 0.5 * m[1, 2] * m[1, 2] + 0.5 * m[2, 2] * m[2, 2]) / 3.0)
        out[4, k] = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    return out


@njit(cache=True)
def _pairwise_sum(a, lo, n):
    """Sum of a[lo:lo + n] in numpy's own order (pairwise halves down to
    blocks of at most 128, each with eight accumulators): equal to
    ``np.sum`` of that contiguous slice. Without recursion (an explicit
    stack), so that other modules' cached kernels can call it."""
    if n <= 128:
        return _block_sum(a, lo, n)
    s_lo = np.empty(64, np.int64)
    s_n = np.empty(64, np.int64)
    s_state = np.empty(64, np.int64)
    s_left = np.empty(64)
    top = 0
    s_lo[0], s_n[0], s_state[0] = lo, n, 0
    value = 0.0
    while top >= 0:
        m = s_n[top]
        if m <= 128:
            value = _block_sum(a, s_lo[top], m)
            top -= 1
            continue
        half = m // 2
        half -= half % 8
        if s_state[top] == 0:  # left half first
            s_state[top] = 1
            top += 1
            s_lo[top], s_n[top], s_state[top] = s_lo[top - 1], half, 0
        elif s_state[top] == 1:  # left done (value): then the right half
            s_left[top] = value
            s_state[top] = 2
            top += 1
            s_lo[top], s_n[top], s_state[top] = s_lo[top - 1] + half, m - half, 0
        else:
            value = s_left[top] + value
            top -= 1
    return value


@njit(cache=True)
def _block_sum(a, lo, n):
    """numpy's pairwise sum of a block of at most 128 (eight accumulators)."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    while i < n - (n % 8):
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


def clip_at_waterline(mesh: Mesh, draft_m: float, heel_rad: float = 0.0, trim_rad: float = 0.0) -> ClipResult:
    """The hull in the water frame clipped at z = 0 (wetted part + waterplane cut)."""
    wm = Mesh(to_water_frame(mesh.vertices, draft_m, heel_rad, trim_rad), mesh.faces, mesh.name)
    return clip_below(wm, (0.0, 0.0, 1.0), 0.0)


def hydrostatics(mesh: Mesh, draft_m: float, heel_rad: float = 0.0, trim_rad: float = 0.0,
                 kg_m: float | None = None) -> Hydrostatics:
    """Hydrostatic particulars of the closed, outward-oriented hull ``mesh``
    (ship frame) floating at midship draught ``draft_m`` with ``heel_rad``
    and ``trim_rad``. ``kg_m`` (centre of gravity above the keel) adds GM."""
    draft_m = require_finite("draft_m", draft_m)
    heel_rad = require_finite("heel_rad", heel_rad)
    trim_rad = require_finite("trim_rad", trim_rad)
    cut = clip_at_waterline(mesh, draft_m, heel_rad, trim_rad)
    if len(cut.segments) == 0 and cut.mesh.n_panels == mesh.n_panels:
        raise InputError("draft_m", f"the waterline at draft {draft_m:g} m (heel {heel_rad:g} "
                                    f"rad, trim {trim_rad:g} rad) "
                                    "lies above the whole hull: it is submerged, there is no waterplane")
    return _from_cut(cut, draft_m, heel_rad, trim_rad, kg_m)


def _from_cut(cut: ClipResult, draft_m, heel_rad, trim_rad, kg_m) -> Hydrostatics:
    vi = volume_integrals(cut.mesh)
    vol = vi["v"]
    if vol <= 0:
        raise InputError("draft_m", f"the waterline at draft {draft_m:g} m (heel {heel_rad:g} rad, trim {trim_rad:g} "
                                    "rad) does not immerse the hull")
    seg = cut.segment_points[:, :, :2]
    wp = waterplane_integrals(seg) if len(seg) else dict(a=0.0, sx=0.0, sy=0.0, ixx=0.0, iyy=0.0, ixy=0.0)
    b_w = np.array([vi["mx"], vi["my"], vi["mz"]]) / vol
    b_s = to_ship_frame(b_w[None, :], draft_m, heel_rad, trim_rad)[0]
    a = wp["a"]
    nan = float("nan")
    lcf = wp["sx"] / a if a > 0 else nan
    tcf = wp["sy"] / a if a > 0 else nan
    it = wp["iyy"] - a * tcf**2 if a > 0 else 0.0
    il = wp["ixx"] - a * lcf**2 if a > 0 else 0.0
    bm = it / vol
    bml = il / vol
    km = float(b_s[2] + bm)
    kml = float(b_s[2] + bml)
    if len(seg):
        pts = seg.reshape(-1, 2)
        lwl, bwl = float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1]))
    else:
        lwl = bwl = 0.0
    h = Hydrostatics(
        draft_m=float(draft_m), heel_rad=float(heel_rad), trim_rad=float(trim_rad),
        displacement_m3=vol, lcb_m=float(b_s[0]), tcb_m=float(b_s[1]), vcb_m=float(b_s[2]),
        waterplane_area_m2=a, lcf_m=lcf, tcf_m=tcf, sf_m3=wp["sx"], if_m4=wp["ixx"],
        it_m4=it, il_m4=il, bm_m=bm, bml_m=bml, km_m=km, kml_m=kml,
        wetted_area_m2=vi["wetted"], lwl_m=lwl, bwl_m=bwl,
    )
    if kg_m is not None:
        h.kg_m = float(kg_m)
        h.gm_m = km - h.kg_m
        h.gml_m = kml - h.kg_m
    return h


def draft_for_displacement(mesh: Mesh, displacement_m3: float, heel_rad: float = 0.0, trim_rad: float = 0.0,
                           tol_m3: float | None = None) -> float:
    """Midship draught (m) at which ``mesh`` displaces ``displacement_m3``.

    Safeguarded Newton on the waterplane area (dV/dT = A_w cos(heel) cos(trim)
    for an even change), bracketed by bisection between keel and deck."""
    target = float(displacement_m3)
    total = mesh.volume
    if not 0 < target < total:
        raise InputError("displacement_m3", "must be between 0 and the hull's enclosed volume "
                                            f"{total:.6g} m^3, got {target:g}")
    z = mesh.vertices[:, 2]
    lo, hi = float(z.min()), float(z.max())
    span = hi - lo
    # the waterplane through (0, 0, T) inclined: widen the bracket by the slope
    ext = np.abs(mesh.vertices[:, :2]).max(axis=0)
    pad = (ext[0] * abs(math.tan(trim_rad)) + ext[1] * abs(math.tan(heel_rad))
           if abs(heel_rad) < 1.5 and abs(trim_rad) < 1.5 else None)
    if pad is None:
        raise InputError("heel_rad", "draft_for_displacement needs |heel| and |trim| below 1.5 rad; "
                                     "use stability.equilibrium")
    lo -= pad + 1e-9 * span
    hi += pad + 1e-9 * span
    tol = tol_m3 if tol_m3 is not None else 1e-10 * total
    t = lo + (hi - lo) * target / total
    for _ in range(100):
        cut = clip_at_waterline(mesh, t, heel_rad, trim_rad)
        vi = volume_integrals(cut.mesh)
        r = vi["v"] - target
        if abs(r) <= tol:
            return t
        if r > 0:
            hi = t
        else:
            lo = t
        seg = cut.segment_points[:, :, :2]
        a = waterplane_integrals(seg)["a"] if len(seg) else 0.0
        slope = a * math.cos(heel_rad) * math.cos(trim_rad)
        tn = t - r / slope if slope > 0 else 0.5 * (lo + hi)
        if not lo < tn < hi:
            tn = 0.5 * (lo + hi)
        if hi - lo < 1e-13 * span:
            return tn
        t = tn
    return t
