"""Double-body flow in a canal of arbitrary cross-section: bed and banks panelled.

The canal (a :class:`~solvers.squat.canal.SectionCanal` polyline, or a
rectangular canal turned into one) is uniform along x; its bed, banks and
two end caps are panelled and, with the hull, mirrored in the still-water
plane z = 0, closing one fluid box. The perturbation potential is the
Morino unknown on every panel, hull and canal alike (sigma = -V.n on the
hull, 0 on the canal), its free constant fixed by a zero area-weighted mean
over the canal. The canal panelling is a quadtree graded by the distance to
the hull (:func:`canal_cells`), truncated one section width beyond the
hull's ends; at most ``max_canal_panels`` (:data:`MAX_CANAL_PANELS`) canal
panels, else :class:`~solvers.errors.LimitError` on ``canal`` before any
matrix is built. Method, the choices and their measurements:
docs/derivations/panelled-canal.md; validation: docs/validation/panelled_canal.md.
"""
from __future__ import annotations

import math
import time

import numpy as np
from numba import njit, prange
from scipy.spatial import cKDTree

from ..errors import InputError, LimitError, require_positive_finite
from ..hull.mesh import Mesh
from .canal import RectangularCanal, SectionCanal
from .double_body import MAX_PANELS, DoubleBodySolver, FlowSolution
from .kernels import panel_arrays, panel_sd_q

#: growth of the base canal panel length along x away from the ship
GROWTH = 1.25
#: longest base canal panel along x, in base panel sizes
MAX_ASPECT = 4.0
#: canal panel bound (raised as LimitError beyond it)
MAX_CANAL_PANELS = 3000
#: canal panel side / distance to the hull, automatic start and coarsest value
DEFAULT_DISTANCE_RATIO = 1.0
MAX_DISTANCE_RATIO = 4.0
#: coarsening factor per step of the automatic panelling
COARSEN = 1.2
#: default truncation beyond the hull's ends, in max(section width, depth)
TRUNCATION_WIDTHS = 1.0
#: point (far-field) panel kernels only beyond this many panel sizes in the
#: blocks that involve the canal (docs/derivations/panelled-canal.md)
CANAL_FAR_RATIO = 20.0
#: no canal panel side below this fraction of the base panel size
MIN_PANEL_FRACTION = 1.0 / 256.0


@njit(cache=True, parallel=True, nogil=True)
def _influence(fx, self_idx, P, tri, C, N, A, SZ, maps, far_ratio, S, D):
    """Source (S) and doublet (D) potentials, 1/(4 pi) included, at field
    points fx of every panel with its images ``maps`` (rows sy, ty, sz, tz
    acting on the field point). The doublet of a panel at its own centroid
    (``self_idx[i] == j``) is the fluid-side limit -2 pi / (4 pi) = -1/2."""
    m = fx.shape[0]
    n = C.shape[0]
    inv4pi = 1.0 / (4.0 * math.pi)
    for i in prange(m):
        xm = np.empty(3)
        qs = np.empty((4, 3))
        for j in range(n):
            s = 0.0
            d = 0.0
            for k in range(maps.shape[0]):
                xm[0] = fx[i, 0]
                xm[1] = maps[k, 0] * fx[i, 1] + maps[k, 1]
                xm[2] = maps[k, 2] * fx[i, 2] + maps[k, 3]
                sk, dk = panel_sd_q(xm, P[j], tri[j], C[j], N[j], A[j], SZ[j], far_ratio, qs)
                if k == 0 and self_idx[i] == j:
                    dk = -2.0 * math.pi
                s += sk
                d += dk
            S[i, j] = s * inv4pi
            D[i, j] = d * inv4pi


def _gauss_points(mesh: Mesh):
    """2 x 2 Gauss points of every (bilinear) panel, 4 consecutive rows per
    panel."""
    c = mesh.vertices[mesh.faces]
    g = 0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)
    pts = []
    for u in g:
        for v in g:
            pts.append((1 - u) * (1 - v) * c[:, 0] + u * (1 - v) * c[:, 1] + u * v * c[:, 2] + (1 - u) * v * c[:, 3])
    return np.stack(pts, axis=1).reshape(-1, 3)


def hull_samples(mesh: Mesh) -> np.ndarray:
    """Points on the hull for distance queries: vertices, centroids, edge
    mid-points and 2 x 2 Gauss points of every panel."""
    c = mesh.vertices[mesh.faces]
    pts = [mesh.vertices, c.mean(axis=1), _gauss_points(mesh)]
    pts += [0.5 * (c[:, k] + c[:, (k + 1) % 4]) for k in range(4)]
    return np.concatenate(pts)


def _base_stations(x_lo: float, x_hi: float, size_m: float, x_trunc_m: float) -> np.ndarray:
    """Uniform stations of about ``size_m`` over [x_lo, x_hi], then growing
    by GROWTH per panel (up to MAX_ASPECT x size) out to +-x_trunc."""
    n = max(2, int(math.ceil((x_hi - x_lo) / size_m)))
    core = np.linspace(x_lo, x_hi, n + 1)
    sides = []
    for start, sign in ((x_hi, 1.0), (x_lo, -1.0)):
        out, x, step = [], start, core[1] - core[0]
        while sign * x < x_trunc_m * (1 - 1e-9):
            step = min(step * GROWTH, MAX_ASPECT * size_m)
            x = x + sign * step
            if x_trunc_m - sign * x < 0.3 * step:
                x = sign * x_trunc_m
            out.append(x)
        sides.append(np.array(out))
    return np.concatenate([sides[1][::-1], core, sides[0]])


def canal_cells(points_y_z_m: np.ndarray, hull_points_m: np.ndarray, size_m: float, distance_ratio: float,
                x_trunc_m: float, max_cells: int) -> tuple[np.ndarray, np.ndarray]:
    """Graded canal panels as cells ``(x0, x1, segment, s0, s1)`` (metres;
    s arc length along the polyline segment) of the section polyline
    (points in the ship's y, z), refined until each side is at most
    ``distance_ratio`` x the distance of the cell centre to the nearest
    hull point (docs/derivations/panelled-canal.md). Returns the cells and the base
    x stations. Raises LimitError beyond ``max_cells``."""
    a, b = points_y_z_m[:-1], points_y_z_m[1:]
    length = np.hypot(*(b - a).T)
    x_lo, x_hi = hull_points_m[:, 0].min() - 0.5 * size_m, hull_points_m[:, 0].max() + 0.5 * size_m
    n_x = math.ceil((x_hi - x_lo) / size_m) + 2 * math.ceil(max(x_trunc_m - x_hi, 0.0) / (MAX_ASPECT * size_m))
    n_base = n_x * int(np.sum(np.ceil(length / size_m)))
    if n_base > max_cells:  # before allocating anything
        raise LimitError("canal", f"base canal panels of {size_m:g} m need at least {n_base} panels, more than "
                                  f"{max_cells}; use a larger panel_size_m or a shorter truncation_lpp")
    tree = cKDTree(hull_points_m)
    x = _base_stations(x_lo, x_hi, size_m, x_trunc_m)
    tangent = (b - a) / length[:, None]
    base = []
    for k, lk in enumerate(length):
        sb = np.linspace(0.0, lk, max(1, int(math.ceil(lk / size_m))) + 1)
        for s0, s1 in zip(sb[:-1], sb[1:], strict=True):
            base += [(x0, x1, k, s0, s1) for x0, x1 in zip(x[:-1], x[1:], strict=True)]
    cells, done, n_done = np.array(base, dtype=float), [], 0
    h_min = MIN_PANEL_FRACTION * size_m
    while len(cells):
        k = cells[:, 2].astype(int)
        centre = np.column_stack([0.5 * (cells[:, 0] + cells[:, 1]),
                                  a[k] + 0.5 * (cells[:, 3] + cells[:, 4])[:, None] * tangent[k]])
        lim = np.maximum(distance_ratio * tree.query(centre)[0], h_min) * (1 + 1e-9)
        sx = cells[:, 1] - cells[:, 0] > lim
        ss = cells[:, 4] - cells[:, 3] > lim
        keep = ~(sx | ss)
        done.append(cells[keep])
        n_done += int(keep.sum())
        c, sx, ss = cells[~keep], sx[~keep], ss[~keep]
        xm = 0.5 * (c[:, 0] + c[:, 1])
        left = c.copy()
        left[sx, 1] = xm[sx]
        right = c[sx].copy()
        right[:, 0] = xm[sx]
        out = []
        for part, split in ((left, ss), (right, ss[sx])):
            sm = 0.5 * (part[split, 3] + part[split, 4])
            lower = part.copy()
            lower[split, 4] = sm
            upper = part[split].copy()
            upper[:, 3] = sm
            out += [lower, upper]
        cells = np.concatenate(out)
        if n_done + len(cells) > max_cells:
            raise LimitError("canal", f"the graded canal panelling needs more than {max_cells} canal panels "
                                      f"(panel/distance ratio {distance_ratio:g}); the hull is too close to the "
                                      f"bed or banks for the panel budget, or use a coarser panel_size_m")
    return np.concatenate(done), x


def canal_mesh(section: SectionCanal, hull: Mesh, size_m: float, distance_ratio: float, x_trunc_m: float,
               offset_m: float = 0.0, max_cells: int = MAX_CANAL_PANELS) -> Mesh:
    """Graded source panels on the bed and banks (:func:`canal_cells`) plus
    the two end caps, ship water frame (the section's y shifted by -offset
    so the ship's centre line is y = 0; ``hull`` in that frame), normals
    into the water. LimitError beyond ``max_cells`` panels in all."""
    p = section.points_y_z_m - np.array([offset_m, 0.0])
    cells, x = canal_cells(p, hull_samples(hull), size_m, distance_ratio, x_trunc_m, max_cells)
    a, b = p[:-1], p[1:]
    tangent = (b - a) / np.hypot(*(b - a).T)[:, None]
    k = cells[:, 2].astype(int)

    def corner(xc, s):
        yz = a[k] + s[:, None] * tangent[k]
        return np.column_stack([xc, yz])

    v = np.stack([corner(cells[:, 0], cells[:, 3]), corner(cells[:, 0], cells[:, 4]),
                  corner(cells[:, 1], cells[:, 4]), corner(cells[:, 1], cells[:, 3])], axis=1)
    n = len(cells)
    mesh = Mesh(v.reshape(-1, 3), np.arange(4 * n).reshape(n, 4), "canal")
    # orient into the water: the bed normal of a left-to-right polyline is (-dz, dy)
    want = np.column_stack([-tangent[k, 1], tangent[k, 0]])
    if np.sum(mesh.normals[:, 1:] * want) < 0:
        mesh = mesh.flipped()
    g = _girth_points(p, size_m)
    for xe, sign in ((x[-1], -1.0), (x[0], 1.0)):
        mesh = mesh + _end_cap(g, xe, sign, size_m)
    if mesh.n_panels > max_cells:
        raise LimitError("canal", f"{mesh.n_panels} canal panels with the end caps, more than {max_cells}")
    return mesh


def _girth_points(points: np.ndarray, ds_m: float) -> np.ndarray:
    out = [points[0]]
    for a, b in zip(points[:-1], points[1:], strict=True):
        k = max(1, int(math.ceil(np.hypot(*(b - a)) / ds_m)))
        for t in np.linspace(0, 1, k + 1)[1:]:
            out.append(a + t * (b - a))
    return np.array(out)


def _end_cap(g: np.ndarray, x_m: float, normal_x: float, ds_m: float) -> Mesh:
    """The canal cross-section at x = x_m as panels (normal along normal_x):
    vertical strips between consecutive girth points and the waterline."""
    verts, faces = [], []
    for (y0, z0), (y1, z1) in zip(g[:-1], g[1:], strict=True):
        if abs(y1 - y0) < 1e-9 * max(abs(y0), abs(y1), 1.0):
            continue
        nz = max(1, int(math.ceil(max(-z0, -z1) / ds_m)))
        for k in range(nz):
            lo, hi = k / nz, (k + 1) / nz
            quad = [(y0, z0 * (1 - lo)), (y1, z1 * (1 - lo)), (y1, z1 * (1 - hi)), (y0, z0 * (1 - hi))]
            base = len(verts)
            verts += [(x_m, yy, zz) for yy, zz in quad]
            faces.append([base, base + 1, base + 2, base + 3])
    cap = Mesh(np.array(verts), np.array(faces), "canal end")
    cap = cap.extract(cap.areas > 0)
    wrong = cap.normals[:, 0] * normal_x < 0
    if wrong.any():
        cap = Mesh(cap.vertices, np.where(wrong[:, None], cap.flipped().faces, cap.faces), cap.name)
    return cap


class PanelledCanalSolver:
    """Double-body Morino flow with the canal panelled (module docstring).

    ``mesh``: wetted hull, water frame. ``canal``: SectionCanal or
    RectangularCanal (finite width and depth). ``panel_size_m``: base canal
    panel size over the ship (default min(depth/2, width/8, Lpp/8),
    coarsened to fit the bound), refined near the hull to
    ``distance_ratio`` x the distance to it (default: from 1, coarsened to
    fit). ``truncation_lpp``: canal length each side of midship in ship
    lengths (default: the hull's ends plus max(section width, depth)).
    ``far_ratio``: the hull-hull kernels' point-form distance (as
    DoubleBodySolver); ``canal_far_ratio`` the same for blocks with canal
    panels. ``max_canal_panels``: the bound (default MAX_CANAL_PANELS).

    After :meth:`solve`: ``n_canal_panels``, ``panel_size_used_m``,
    ``distance_ratio_used`` of that offset's panelling; the solution
    carries ``canal_mesh`` and ``canal_phi_m2_s``."""

    def __init__(self, mesh: Mesh, canal, panel_size_m: float | None = None,
                 truncation_lpp: float | None = None, far_ratio: float = 5.0,
                 distance_ratio: float | None = None, max_canal_panels: int | None = None,
                 canal_far_ratio: float = CANAL_FAR_RATIO):
        if isinstance(canal, RectangularCanal):
            if not (math.isfinite(canal.width_m) and math.isfinite(canal.depth_m)):
                raise InputError("canal", "a panelled canal needs finite width and depth")
            w, h = canal.width_m, canal.depth_m
            canal = SectionCanal([[-w / 2, 0.0], [-w / 2, -h], [w / 2, -h], [w / 2, 0.0]])
        if not isinstance(canal, SectionCanal):
            raise InputError("canal", "must be a SectionCanal or RectangularCanal")
        self.section = canal
        self.hull = DoubleBodySolver(mesh, None, far_ratio=far_ratio)
        self.mesh = self.hull.mesh
        self.far_ratio = far_ratio
        self.canal_far_ratio = float(canal_far_ratio)
        lpp = float(np.ptp(self.mesh.vertices[:, 0]))
        self.lpp_m = lpp
        self._auto_size = panel_size_m is None
        if panel_size_m is None:
            size = min(0.5 * canal.depth_m, lpp / 8.0, canal.width_m / 8.0)
        else:
            size = require_positive_finite("panel_size_m", panel_size_m)
        self.panel_size_m = float(size)
        if truncation_lpp is None:
            x_end = float(np.max(np.abs(self.mesh.vertices[:, 0])))
            self.x_trunc_m = x_end + TRUNCATION_WIDTHS * max(canal.width_m, canal.depth_m)
        else:
            self.x_trunc_m = require_positive_finite("truncation_lpp", truncation_lpp) * lpp
            if self.x_trunc_m <= float(np.max(np.abs(self.mesh.vertices[:, 0]))):
                raise InputError("truncation_lpp", "the canal must extend beyond the hull's ends")
        self.truncation_lpp = self.x_trunc_m / lpp
        if distance_ratio is not None:
            distance_ratio = require_positive_finite("distance_ratio", distance_ratio)
        self.distance_ratio = distance_ratio
        if max_canal_panels is not None and (isinstance(max_canal_panels,
                                                        bool) or not float(max_canal_panels).is_integer()
                                             or max_canal_panels < 1):
            raise InputError("max_canal_panels", f"must be a positive integer, got {max_canal_panels!r}")
        budget = MAX_CANAL_PANELS if max_canal_panels is None else int(max_canal_panels)
        self.max_canal_panels = min(budget, MAX_PANELS - self.mesh.n_panels)
        if self.max_canal_panels < 1:
            raise LimitError("mesh", f"{self.mesh.n_panels} hull panels leave no canal panels within {MAX_PANELS}")
        self._maps = np.array([[1.0, 0.0, 1.0, 0.0], [1.0, 0.0, -1.0, 0.0]])
        self.timings_s: dict[str, float] = {}
        self.canal_mesh(0.0)  # refuses a panelling beyond the bound before any work

    @property
    def n_panels(self) -> int:
        return self.mesh.n_panels

    @property
    def n_unknowns(self) -> int:
        """Hull + canal unknowns of the last panelling (the canal panelling
        follows the offset)."""
        return self.mesh.n_panels + self.n_canal_panels

    def canal_mesh(self, offset_m: float) -> Mesh:
        """The graded canal panelling at ``offset_m``; sets
        ``n_canal_panels``, ``panel_size_used_m`` and
        ``distance_ratio_used``. What was left automatic (``panel_size_m``,
        ``distance_ratio``) is coarsened by COARSEN per step until the
        panelling fits ``max_canal_panels`` (ratio up to
        MAX_DISTANCE_RATIO, base size up to max(depth, width / 4));
        LimitError when it cannot."""
        size = self.panel_size_m
        ratio = DEFAULT_DISTANCE_RATIO if self.distance_ratio is None else self.distance_ratio
        size_max = max(self.section.depth_m, 0.25 * self.section.width_m)
        while True:
            try:
                m = canal_mesh(self.section, self.mesh, size, ratio, self.x_trunc_m, offset_m,
                               self.max_canal_panels)
                break
            except LimitError:
                more_ratio = self.distance_ratio is None and ratio < MAX_DISTANCE_RATIO
                more_size = self._auto_size and size < size_max
                if not (more_ratio or more_size):
                    raise
                ratio = min(ratio * COARSEN, MAX_DISTANCE_RATIO) if more_ratio else ratio
                size = min(size * COARSEN, size_max) if more_size else size
        self.n_canal_panels = m.n_panels
        self.panel_size_used_m = size
        self.distance_ratio_used = ratio
        return m

    def _block(self, field_pts, self_idx, arrays):
        P, tri, C, N, A, SZ = arrays
        m = len(field_pts)
        S = np.empty((m, len(C)))
        D = np.empty((m, len(C)))
        _influence(np.ascontiguousarray(field_pts), np.ascontiguousarray(self_idx, dtype=np.int64),
                   P, tri, C, N, A, SZ, self._maps, self.canal_far_ratio, S, D)
        return S, D

    def solve(self, offset_m: float = 0.0, speed_m_s: float = 1.0) -> FlowSolution:
        t0 = time.perf_counter()
        U = float(speed_m_s)
        onset = np.array([-U, 0.0, 0.0])
        cmesh = self.canal_mesh(offset_m)
        ca = panel_arrays(cmesh)
        ha = self.hull._arrays
        hc, hn = ha[2], ha[3]
        n, m = len(hc), len(ca[2])
        S_hh, D_hh = self.hull.own_matrices()
        none_h, none_c = -np.ones(n), -np.ones(m)
        _, D_hc = self._block(hc, none_h, ca)  # canal doublets at the hull
        S_ch, D_ch = self._block(ca[2], none_c, ha)  # hull sources and doublets at the canal
        _, D_cc = self._block(ca[2], np.arange(m), ca)
        t1 = time.perf_counter()
        sigma = -(hn @ onset)
        # Neumann problem in a closed box: phi is fixed up to a constant;
        # fix it by mean(phi over the canal, area-weighted) = 0, added to
        # every equation (zero at the solution)
        a = ca[4]
        fix = np.outer(np.ones(n + m), np.concatenate([np.zeros(n), a / a.sum()]))
        A = np.block([[D_hh, D_hc], [D_ch, D_cc]]) + fix
        rhs = np.concatenate([S_hh @ sigma, S_ch @ sigma])
        sol = np.linalg.solve(A, rhs)
        phi = sol[:n]
        g = self.hull.gradient().apply(phi)
        vt = onset - (hn @ onset)[:, None] * hn
        t2 = time.perf_counter()
        self.timings_s["assemble"] = self.timings_s.get("assemble", 0.0) + (t1 - t0)
        self.timings_s["solve"] = self.timings_s.get("solve", 0.0) + (t2 - t1)
        out = FlowSolution(self.mesh, U, phi, vt + g, hc)
        out.canal_mesh = cmesh
        out.canal_phi_m2_s = sol[n:]
        return out
