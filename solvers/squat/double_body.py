"""Steady double-body potential flow about a hull: inner Dirichlet (Morino).

Flow model (docs/physics.md part B): the ship moves at speed U along +x;
in the ship-fixed water frame the onset flow is V = (-U, 0, 0). The
still-water plane z = 0 is a rigid wall (low Froude number), so the wetted
hull is mirrored in it (the *double body*); a rectangular canal's bed and
walls are mirrors too, through the Green function of
:mod:`solvers.squat.green`, so only the wetted hull is panelled.

Unknowns: the perturbation potential phi (= -mu, the doublet strength of
the inner Dirichlet formulation, inner potential zero) at the panel
centroids. Sources sigma = dphi/dn = -V.n are known. Green's identity taken
just inside the body gives, for every panel i,

    sum_j D_ij phi_j = sum_j S_ij sigma_j,
    S_ij = int_j G dS,  D_ij = int_j dG/dn_y dS,  G = (images of 1/r)/(4 pi),

with D_ii = -1/2 (self solid angle from inside). The surface velocity is
the tangential onset plus the surface gradient of phi (weighted least
squares over the nearest centroids, mirrored ones included), the normal
component being zero; pressure by Bernoulli p = rho/2 (U^2 - |v|^2), zero
far ahead.

Speed (docs/performance.md): the hull's own block (with still-water, bed
and depth images) is assembled and LU-factorised once per study, its smooth
Green-function remainder from a cached table; each track offset adds only
the wall-image blocks (by adaptive cross approximation when the walls are
far) and is solved by GMRES preconditioned with that LU. On a
port/starboard symmetric hull only the port rows are integrated (the
starboard rows are their mirrors', :attr:`DoubleBodySolver.mirror_map`),
and own-block columns beyond 5 h are the log modes alone; both give the
full assembly's matrices to round-off.

Panel limit :data:`MAX_PANELS` bounds the dense work (memory 16 N^2 bytes
per matrix).
"""
from __future__ import annotations

import math
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numba
import numpy as np
from numba import njit, prange
from scipy.sparse import coo_matrix, csr_matrix, diags
from scipy.spatial import cKDTree

from ..constants import RHO_SEA_WATER_KG_M3
from ..errors import InputError, LimitError
from ..hull.mesh import Mesh
from ..hull.panelling import CLOSURE_TOL, check_closed
from .canal import RectangularCanal
from .far_walls import aca_s_and_d, far_wall_blocks, periodic_wall_low_rank
from .green import (
    RHO_MODAL,
    GreenKind,
    column_table,
    green_params,
    near_image_maps,
    own_family_far_s,
    own_family_log_s,
    own_family_table_s,
    remainder_w,
    wall_family_far_s,
)
from .kernels import MID_RATIO, gauss_nodes, gauss_sd_nodes, panel_arrays, panel_centers, panel_sd_q
from .mirror import LAPACK_LOCK, DenseOwnBlock, MirrorSymmetricOwnBlock

MAX_PANELS = 8000
FAR_RATIO = 5.0
_TABLES: dict = {}  # (depth, zmin) -> column table, reused across solvers
LOW_RANK_TOL = 1e-9  # relative Frobenius tolerance of the far-wall cross approximation
# cross approximation given up beyond rank n / LOW_RANK_FRACTION (2 r n kernel
# evaluations then no longer save much on n^2, and GMRES slows)
LOW_RANK_FRACTION = 10


class PanelSet(NamedTuple):
    """Source panels as the assembly kernels take them: the arrays of
    :func:`~solvers.squat.kernels.panel_arrays` (corners, triangle flags,
    centroids, normals, areas m^2, sizes m) and their 2 x 2 Gauss nodes
    (:func:`~solvers.squat.kernels.gauss_nodes`)."""
    P: np.ndarray
    tri: np.ndarray
    C: np.ndarray
    N: np.ndarray
    A: np.ndarray
    SZ: np.ndarray
    GQ: np.ndarray


def panel_set(P, tri, C, N, A, SZ) -> PanelSet:
    return PanelSet(P, tri, C, N, A, SZ, gauss_nodes(P, N, A))


class GreenShare(NamedTuple):
    """The share of the Green function an assembly sums: ``kind`` a
    :class:`~solvers.squat.green.GreenKind` (int), depth ``h`` and width
    ``W`` (m, 0 if infinite), offset ``y0`` (m), regularisation constants
    ``c_h``, ``c_w``; ``part`` 0 none of the remainder, 1 the
    offset-independent share, 2 the offset-dependent one; ``delta`` (m) the
    central-difference step of the remainder's normal derivative;
    ``wall_near`` the wall images integrated over the panels; ``tab``,
    ``zmin`` the tabulated direct column (:func:`~solvers.squat.green.column_table`)
    or a (1, 1, 1, 3) placeholder; ``skip_far_images`` far own-family columns
    as their log modes alone."""
    kind: int
    h: float
    W: float
    y0: float
    c_h: float
    c_w: float
    part: int
    delta: float
    wall_near: bool
    tab: np.ndarray
    zmin: float
    skip_far_images: bool


@njit(cache=True, nogil=True, inline="always")
def _own_family(g):
    """True when the share is the offset-independent part of a finite-depth Green function."""
    return g.part == 1 and (g.kind == GreenKind.DEPTH or g.kind == GreenKind.CANAL)


@njit(cache=True, nogil=True, inline="always")
def _images_sd(x0, x1, x2, j, sid, pan, maps, far_ratio, wk):
    """Sum over the image maps of panel j's (S, D) at the mapped field point
    (no 1/(4 pi)): point source and dipole beyond ``far_ratio`` sizes, the
    Gauss nodes between MID_RATIO and far_ratio, the exact panel integrals
    nearer (as :func:`~solvers.squat.kernels.panel_sd_q`); the self term of
    the identity map (``sid == j``) is the inside solid angle."""
    c0, c1, c2 = pan.C[j, 0], pan.C[j, 1], pan.C[j, 2]
    n0, n1, n2 = pan.N[j, 0], pan.N[j, 1], pan.N[j, 2]
    far2 = (far_ratio * pan.SZ[j]) ** 2
    mid2 = (MID_RATIO * pan.SZ[j]) ** 2
    s = 0.0
    d = 0.0
    for k in range(maps.shape[0]):
        xm1 = maps[k, 0] * x1 + maps[k, 1]
        xm2 = maps[k, 2] * x2 + maps[k, 3]
        dx = x0 - c0
        dy = xm1 - c1
        dz = xm2 - c2
        r2 = dx * dx + dy * dy + dz * dz
        if r2 > far2:
            r = math.sqrt(r2)
            sk = pan.A[j] / r
            dk = pan.A[j] * (dx * n0 + dy * n1 + dz * n2) / (r2 * r)
        elif r2 > mid2:
            sk, dk = gauss_sd_nodes(x0, xm1, xm2, pan.GQ, j, n0, n1, n2)
        else:
            wk[4, 0] = x0
            wk[4, 1] = xm1
            wk[4, 2] = xm2
            sk, dk = panel_sd_q(wk[4], pan.P[j], pan.tri[j], pan.C[j], pan.N[j], pan.A[j], pan.SZ[j], far_ratio,
                                wk[0:4])
        if k == 0 and sid == j:
            dk = -2.0 * math.pi
        s += sk
        d += dk
    return s, d


@njit(cache=True, nogil=True, inline="always")
def _remainder_sd(x0, x1, x2, j, pan, g, wk):
    """The smooth remainder at panel j's centroid by
    :func:`~solvers.squat.green.remainder_w`, and its difference across
    +-``g.delta`` along the source normal (the caller divides by 2 delta);
    no area, no 1/(4 pi)."""
    c0, c1, c2 = pan.C[j, 0], pan.C[j, 1], pan.C[j, 2]
    n0, n1, n2 = pan.N[j, 0], pan.N[j, 1], pan.N[j, 2]
    delta = g.delta
    wk[4, 0] = x0
    wk[4, 1] = x1
    wk[4, 2] = x2
    wk[5, 0] = c0
    wk[5, 1] = c1
    wk[5, 2] = c2
    wk[6, 0] = c0 + delta * n0
    wk[6, 1] = c1 + delta * n1
    wk[6, 2] = c2 + delta * n2
    wk[7, 0] = c0 - delta * n0
    wk[7, 1] = c1 - delta * n1
    wk[7, 2] = c2 - delta * n2
    r0 = remainder_w(wk[4], wk[5], g.kind, g.h, g.W, g.y0, g.c_h, g.c_w, g.part, g.wall_near)
    rp = remainder_w(wk[4], wk[6], g.kind, g.h, g.W, g.y0, g.c_h, g.c_w, g.part, g.wall_near)
    rm = remainder_w(wk[4], wk[7], g.kind, g.h, g.W, g.y0, g.c_h, g.c_w, g.part, g.wall_near)
    return r0, rp - rm


@njit(cache=True, nogil=True, inline="always")
def _pair(x0, x1, x2, j, sid, pan, maps, far_ratio, g, wk):
    """(S, D) of source panel j at field point (x0, x1, x2): the image maps
    (:func:`_images_sd`) plus the share ``g`` of the Green-function
    remainder, in closed form where it is smooth and far, else by
    :func:`_remainder_sd`; 1/(4 pi) included. ``sid``: the panel the field
    point is the centroid of, for the self term, or -1; ``wk`` (8, 3)
    scratch. Scalars are read from the panel arrays directly: an array view
    per pair costs more than the point-source formula itself."""
    inv4pi = 1.0 / (4.0 * math.pi)
    c0, c1, c2 = pan.C[j, 0], pan.C[j, 1], pan.C[j, 2]
    n0, n1, n2 = pan.N[j, 0], pan.N[j, 1], pan.N[j, 2]
    aj = pan.A[j]
    if _own_family(g) and g.skip_far_images:
        # column beyond RHO_MODAL h and every near image beyond far_ratio panel
        # sizes: the near images would be point sources that own_family_far
        # subtracts again, so the log mode(s) alone are the same sum
        ex = x0 - c0
        ey = x1 - c1
        if ex * ex + ey * ey > (far_ratio * pan.SZ[j]) ** 2:
            r0, dr, ok = own_family_log_s(x0, x1, c0, c1, n0, n1, g.kind, g.h, g.W)
            if ok:
                return aj * r0 * inv4pi, aj * dr * inv4pi
    s, d = _images_sd(x0, x1, x2, j, sid, pan, maps, far_ratio, wk)
    if _own_family(g):
        r0, dr, ok = own_family_far_s(x0, x1, x2, c0, c1, c2, n0, n1, n2, g.kind, g.h, g.W)
        if not ok and g.tab.shape[0] > 1:
            r0, dr, ok = own_family_table_s(x0, x1, x2, c0, c1, c2, n0, n1, n2, g.kind, g.h, g.W, g.tab, g.zmin)
        if ok:
            return (s + aj * r0) * inv4pi, (d + aj * dr) * inv4pi
    if g.part == 2 and g.kind == GreenKind.CANAL and not g.wall_near:
        r0, dr, ok = wall_family_far_s(x0, x1, c0, c1, n0, n1, g.h, g.W, g.y0)
        if ok:
            return (s + aj * r0) * inv4pi, (d + aj * dr) * inv4pi
    if g.part > 0:
        r0, diff = _remainder_sd(x0, x1, x2, j, pan, g, wk)
        s += aj * r0
        d += aj * diff / (2.0 * g.delta)
    return s * inv4pi, d * inv4pi


@njit(cache=True, parallel=True, nogil=True)
def _assemble(fx, self_idx, pan, maps, own_first, far_ratio, g, S, D):
    """Fill S (m) and D (-) for field points fx against the panels ``pan``
    (:class:`PanelSet`) for the Green-function share ``g``
    (:class:`GreenShare`); ``maps`` rows (sy, ty, sz, tz) act on the field
    point, row 0 is the identity when ``own_first``. Parallel over field
    points (each row summed in the same order as on one thread)."""
    for i in prange(fx.shape[0]):
        wk = np.empty((8, 3))
        x0, x1, x2 = fx[i, 0], fx[i, 1], fx[i, 2]
        sid = self_idx[i] if own_first else -1
        for j in range(pan.C.shape[0]):
            S[i, j], D[i, j] = _pair(x0, x1, x2, j, sid, pan, maps, far_ratio, g, wk)


@njit(cache=True, nogil=True)
def _assemble_serial(fx, self_idx, pan, maps, own_first, far_ratio, g, S, D):
    """:func:`_assemble` on one thread: for single rows and columns (cross
    approximation), where starting the thread pool costs more than the work."""
    wk = np.empty((8, 3))
    for i in range(fx.shape[0]):
        x0, x1, x2 = fx[i, 0], fx[i, 1], fx[i, 2]
        sid = self_idx[i] if own_first else -1
        for j in range(pan.C.shape[0]):
            S[i, j], D[i, j] = _pair(x0, x1, x2, j, sid, pan, maps, far_ratio, g, wk)


def _mirror_symmetric(maps: np.ndarray) -> bool:
    """True if the image maps (rows sy, ty, sz, tz) are invariant under the
    port/starboard flip, i.e. contain (sy, -ty, sz, tz) with every row."""
    key = {tuple(r) for r in np.round(maps, 12).tolist()}
    return all((r[0], -r[1] + 0.0, r[2], r[3]) in key for r in key)


def check_wetted_mesh(mesh: Mesh, field: str = "mesh", unbounded: bool = False,
                      closure_tol: float | None = None) -> Mesh:
    """Validate a wetted hull for the double-body solver; drop zero-area panels.

    Closure: the mesh must be closed but for the waterplane, the x and y
    components of sum_j A_j n_j at most ``closure_tol`` times the wetted
    area (:func:`solvers.hull.panelling.check_closed`), else
    :class:`InputError` on ``field``; a gap or folded panels make the hull
    a net source and its forces meaningless. Without ``closure_tol`` the
    rule is :data:`solvers.hull.panelling.CLOSURE_TOL` (3e-4; good hulls
    give 1e-5 or less, see there), for every mesh.
    ``closure_tol=math.inf`` turns it off.
    """
    if not isinstance(mesh, Mesh):
        raise InputError(field, "must be a solvers.hull.mesh.Mesh")
    if mesh.n_panels == 0:
        raise InputError(field, "has no panels")
    keep = mesh.areas > 1e-10 * mesh.areas.max()
    if not keep.all():
        mesh = mesh.extract(keep)
    if mesh.n_panels > MAX_PANELS:
        raise LimitError(field, f"{mesh.n_panels} panels, more than the solver limit {MAX_PANELS}")
    if not unbounded:
        zmax = float(mesh.centers[:, 2].max())
        scale = float(np.ptp(mesh.vertices, axis=0).max())
        if zmax > 1e-6 * scale:
            raise InputError(field, "must be the wetted part in the water frame (all panels below z = 0)")

    check_closed(mesh, field, CLOSURE_TOL if closure_tol is None else float(closure_tol))
    return mesh


@njit(cache=True)
def _ls_weights_nb(basis, w):
    """Rows 0, 1 of the weighted least-squares pseudo-inverse (gradient
    weights); ok=False when the (scaled) normal matrix is near singular."""
    m, p = basis.shape
    M = np.zeros((p, p))
    for a in range(p):
        for b in range(p):
            acc = 0.0
            for q in range(m):
                acc += basis[q, a] * w[q] * basis[q, b]
            M[a, b] = acc
    scale = np.empty(p)
    for a in range(p):
        scale[a] = math.sqrt(M[a, a])
        if scale[a] <= 0.0:
            return np.zeros((2, m)), False
    Ms = np.empty((p, p))
    for a in range(p):
        for b in range(p):
            Ms[a, b] = M[a, b] / (scale[a] * scale[b])
    if _cond_above(Ms, 1e10):
        return np.zeros((2, m)), False
    rhs = np.empty((p, m))
    for a in range(p):
        for q in range(m):
            rhs[a, q] = basis[q, a] * w[q] / scale[a]
    sol = np.linalg.solve(Ms, rhs)
    out = np.empty((2, m))
    for a in range(2):
        for q in range(m):
            out[a, q] = sol[a, q] / scale[a]
    return out, True


@njit(cache=True, nogil=True)
def _ls_fit(ci, t1, t2, cc, good, ng, quadratic):
    """Least-squares gradient weights (2, ng) in the tangents t1, t2 of the
    values at centroids cc[good[:ng]] less the value at ci, and the fit's
    largest weight sum times the stencil's rms radius (a stencil that does
    not span the tangent plane shows as large weights); ok=False if
    singular."""
    u = np.empty(ng)
    v = np.empty(ng)
    w = np.empty(ng)
    r2sum = 0.0
    for q in range(ng):
        su = 0.0
        sv = 0.0
        for a in range(3):
            d = cc[good[q], a] - ci[a]
            su += d * t1[a]
            sv += d * t2[a]
        u[q] = su
        v[q] = sv
        r2 = su * su + sv * sv
        w[q] = 1.0 / max(r2, 1e-300)
        r2sum += r2
    hloc = np.sqrt(r2sum / ng)
    ok = False
    coef = np.zeros((2, ng))
    if quadratic and ng >= 6:
        basis = np.empty((ng, 5))
        for q in range(ng):
            basis[q, 0] = u[q]
            basis[q, 1] = v[q]
            basis[q, 2] = 0.5 * u[q] * u[q]
            basis[q, 3] = u[q] * v[q]
            basis[q, 4] = 0.5 * v[q] * v[q]
        coef, ok = _ls_weights_nb(basis, w)
        # a near-degenerate stencil (collinear rows at pointed ends)
        # shows as large weights: fall back to the linear fit
        if ok and _weight_size(coef, hloc) > 8.0:
            ok = False
    if not ok:
        basis = np.empty((ng, 2))
        for q in range(ng):
            basis[q, 0] = u[q]
            basis[q, 1] = v[q]
        coef, ok = _ls_weights_nb(basis, w)
    return coef, ok, _weight_size(coef, hloc)


@njit(cache=True, nogil=True)
def _weight_size(coef, hloc):
    s0 = 0.0
    s1 = 0.0
    for q in range(coef.shape[1]):
        s0 += abs(coef[0, q])
        s1 += abs(coef[1, q])
    return max(s0, s1) * hloc


@njit(cache=True, nogil=True)
def _ls_stencils(c, nrm, cc, nn, owner, idx, k, quadratic):
    """Sparse (row, col, value) triplets of the least-squares surface
    gradient operator (see SurfaceGradient)."""
    n = c.shape[0]
    kq = idx.shape[1]
    cap = n * 3 * 2 * max(kq, 3)
    rows = np.empty(cap, dtype=np.int64)
    cols = np.empty(cap, dtype=np.int64)
    vals = np.empty(cap)
    nz = 0
    t1 = np.empty(3)
    t2 = np.empty(3)
    cand = np.empty(kq, dtype=np.int64)
    degenerate = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        n0, n1, n2 = nrm[i, 0], nrm[i, 1], nrm[i, 2]
        # tangents t1 = n x ref (ref = z, or x near horizontal panels), t2 = n x t1
        if abs(n2) < 0.9:
            t1[0], t1[1], t1[2] = n1 * 1.0 - n2 * 0.0, n2 * 0.0 - n0 * 1.0, n0 * 0.0 - n1 * 0.0
        else:
            t1[0], t1[1], t1[2] = n1 * 0.0 - n2 * 0.0, n2 * 1.0 - n0 * 0.0, n0 * 0.0 - n1 * 1.0
        s = 0.0
        for a in range(3):
            s += t1[a] * t1[a]
        s = np.sqrt(s)
        for a in range(3):
            t1[a] /= s
        t2[0], t2[1], t2[2] = n1 * t1[2] - n2 * t1[1], n2 * t1[0] - n0 * t1[2], n0 * t1[1] - n1 * t1[0]
        ncand = 0
        for jj in range(kq):
            j = idx[i, jj]
            if j == i:
                continue
            dot = 0.0
            dot += nn[j, 0] * n0
            dot += nn[j, 1] * n1
            dot += nn[j, 2] * n2
            if dot > 0.5:
                cand[ncand] = j
                ncand += 1
        ng = min(k, ncand)
        if ng < 3:  # a corner: the best-aligned candidates
            dots = np.empty(kq)
            for jj in range(kq):
                j = idx[i, jj]
                dots[jj] = -np.inf if j == i else np.sum(nn[j] * nrm[i])
            order = np.argsort(-dots)
            ng = 0
            for jj in order[:3]:
                cand[ng] = idx[i, jj]
                ng += 1
            ncand = ng
        coef, ok, size = _ls_fit(c[i], t1, t2, cc, cand, ng, quadratic)
        if (not ok or size > 8.0) and ncand > ng:
            # the k nearest lie along a line (a row of slivers): every
            # candidate in the cone, if that spans the plane better
            coef2, ok2, size2 = _ls_fit(c[i], t1, t2, cc, cand, ncand, quadratic)
            if ok2 and (not ok or size2 < size):
                coef, ok, ng, size = coef2, ok2, ncand, size2
        if not ok or size > 8.0:  # no fit that spans the plane (as the quadratic fit's test above)
            degenerate[i] = True
            continue
        for q in range(ng):
            for a in range(3):
                g = t1[a] * coef[0, q] + t2[a] * coef[1, q]
                rows[nz] = 3 * i + a
                cols[nz] = owner[cand[q]]
                vals[nz] = g
                nz += 1
                rows[nz] = 3 * i + a
                cols[nz] = i
                vals[nz] = -g
                nz += 1
    return rows[:nz], cols[:nz], vals[:nz], degenerate


@njit(cache=True)
def _cond_above(Ms, limit):
    """``np.linalg.cond(Ms) > limit`` for a symmetric positive semi-definite
    ``Ms``, the SVD taken only when cheap two-sided bounds do not settle it:
    with Ms = L L^T (Cholesky), ||Ms^-1||_2 = ||L^-1||_2^2 lies in
    [||L^-1||_F^2 / p, ||L^-1||_F^2] and ||Ms||_2 in [||Ms||_F / sqrt(p),
    ||Ms||_F]; a factor 2 either side covers round-off in the bounds and in
    the SVD."""
    p = Ms.shape[0]
    L = np.zeros((p, p))
    for j in range(p):
        s = Ms[j, j]
        for q in range(j):
            s -= L[j, q] * L[j, q]
        if not s > 0.0:
            return np.linalg.cond(Ms) > limit
        L[j, j] = math.sqrt(s)
        for i in range(j + 1, p):
            s = Ms[i, j]
            for q in range(j):
                s -= L[i, q] * L[j, q]
            L[i, j] = s / L[j, j]
    # ||L^-1||_F^2 by forward substitution, column by column
    inv_f2 = 0.0
    x = np.empty(p)
    for col in range(p):
        for i in range(p):
            s = 1.0 if i == col else 0.0
            for q in range(i):
                s -= L[i, q] * x[q]
            x[i] = s / L[i, i]
            inv_f2 += x[i] * x[i]
    ms_f = 0.0
    for a in range(p):
        for b in range(p):
            ms_f += Ms[a, b] * Ms[a, b]
    ms_f = math.sqrt(ms_f)
    upper = ms_f * inv_f2
    lower = upper / (p * math.sqrt(p))
    if upper < 0.5 * limit:
        return False
    if lower > 2.0 * limit:
        return True
    return np.linalg.cond(Ms) > limit


class EdgeGradient:
    """Green-Gauss surface gradient of panel values on the mesh's edges.

    On panel i (area a_i, unit normal n_i, edges t_e counter-clockwise about
    n_i) ``g_i = (1/a_i) sum_e phi_e t_e x n_i``, phi_e the mean of the
    values of the panels that share edge e (its own value on an edge it
    alone has: the waterline, whose mirror in z = 0 carries the same value,
    or a hanging node). ``cut_pairs`` (port, starboard) panels meeting at
    the wake's trailing edge do not share that edge: each keeps its own
    value, so the jump across the cut stays a jump.

    Why not the least-squares fit of :class:`SurfaceGradient` for the
    lifting flow (:mod:`solvers.squat.lifting`): each interior edge value enters its two panels with opposite
    t_e, so sum_i a_i n_i x g_i telescopes to the line integral of phi
    round the surface's open edges, exactly (discrete Stokes theorem); with
    the jump across the cut that is the Kutta-Joukowski lift
    rho U sum(jump dz) that the wake's circulation carries. And the edge
    value is shared by panels on both sides of a sharp edge (keel, stem,
    sternpost, skeg), so the flow round it is seen; the least-squares
    stencil keeps only neighbours within 60 degrees of n_i, one-sided there
    (docs/validation/lifting.md, section 6). ``apply(values)``: (n, 3)."""

    def __init__(self, mesh: Mesh, cut_pairs=()):
        V, F = mesh.vertices, np.asarray(mesh.faces, dtype=np.int64)
        nrm, area = mesh.normals, mesh.areas
        n = len(F)
        if F.shape[1] == 3:
            F = np.column_stack([F, F[:, 2]])  # a triangle as a quad with a repeated corner
        pts = V[F]
        vec_area = 0.5 * np.sum(np.cross(pts, np.roll(pts, -1, axis=1)), axis=1)
        F = np.where((np.einsum("ij,ij->i", vec_area, nrm) < 0)[:, None], F[:, ::-1], F)  # counter-clockwise about n
        a_ids, b_ids = F.ravel(), np.roll(F, -1, axis=1).ravel()
        real = a_ids != b_ids  # a repeated corner is no edge
        P = np.repeat(np.arange(n), 4)[real]
        ab = np.column_stack([a_ids[real], b_ids[real]])
        _, edge = np.unique(np.sort(ab, axis=1), axis=0, return_inverse=True)
        edge = edge.ravel()
        ne = int(edge.max()) + 1
        owners = np.bincount(edge, minlength=ne)
        # each side's edge value as weights on the panels: the mean over the edge's owners
        mean = coo_matrix((1.0 / owners[edge], (edge, P)), shape=(ne, n)).tocsr()
        own = owners[edge] == 1
        cut = np.asarray(cut_pairs, dtype=np.int64).reshape(-1, 2)
        if len(cut):
            order = np.argsort(edge, kind="stable")
            first = np.searchsorted(edge[order], np.arange(ne))
            two = np.nonzero(owners == 2)[0]
            r0, r1 = order[first[two]], order[first[two] + 1]
            key = np.minimum(P[r0], P[r1]) * n + np.maximum(P[r0], P[r1])
            hit = np.isin(key, np.min(cut, axis=1) * n + np.max(cut, axis=1))
            own[r0[hit]] = True
            own[r1[hit]] = True
        own_value = coo_matrix((np.ones(int(own.sum())), (np.nonzero(own)[0], P[own])), shape=(len(P), n))
        keep = coo_matrix((np.where(own, 0.0, 1.0), (np.arange(len(P)), edge)), shape=(len(P), ne)).tocsr()
        value = (keep @ mean + own_value).tocsr()  # (sides, n)
        t = V[ab[:, 1]] - V[ab[:, 0]]
        w = np.cross(t, nrm[P]) / area[P][:, None]
        rows = coo_matrix((w.ravel(), ((3 * P[:, None] + np.arange(3)).ravel(), np.repeat(np.arange(len(P)), 3))),
                          shape=(3 * n, len(P))).tocsr()
        self.operator = (rows @ value).tocsr()

    def apply(self, values: np.ndarray) -> np.ndarray:
        return (self.operator @ np.asarray(values)).reshape(-1, 3)


class SurfaceGradient:
    """Least-squares surface gradient of panel values.

    For panel i the ``k`` nearest centroids whose normals lie within 60
    degrees of n_i (plus, for a double body, the mirror images of the
    panels in z = 0 carrying the same values) give a weighted (1/d^2) linear
    fit in the tangent plane. A stencil whose fit has large weights (its
    points along a line: a row of sliver panels) takes every candidate in
    the cone instead, and if that does not span the plane either, the
    panel takes the :class:`EdgeGradient` row. ``apply(values)`` returns
    (n, 3) gradients."""

    def __init__(self, mesh: Mesh, mirror_z: bool = True, k: int = 10, quadratic: bool = True, centers=None):
        self.quadratic = bool(quadratic)
        c = panel_centers(mesh) if centers is None else np.asarray(centers, float)
        nrm = mesh.normals
        n = len(c)
        if mirror_z:
            cc = np.vstack([c, c * np.array([1.0, 1.0, -1.0])])
            nn = np.vstack([nrm, nrm * np.array([1.0, 1.0, -1.0])])
            owner = np.concatenate([np.arange(n), np.arange(n)])
        else:
            cc, nn, owner = c, nrm, np.arange(n)
        kq = min(3 * k + 1, len(cc))
        dist, idx = cKDTree(cc).query(c, k=kq)
        rows, cols, vals, degenerate = _ls_stencils(np.ascontiguousarray(c), np.ascontiguousarray(nrm),
                                                    np.ascontiguousarray(cc),
                                        np.ascontiguousarray(nn), owner.astype(np.int64),
                                        np.ascontiguousarray(idx, dtype=np.int64), int(k), self.quadratic)

        self.operator = csr_matrix((vals, (rows, cols)), shape=(3 * n, n))
        #: panels whose stencil does not span the tangent plane even with every
        #: candidate (a row of slivers, a singular fit): they take the edge gradient
        self.degenerate = np.nonzero(degenerate)[0]
        if len(self.degenerate) and self._has_edges(mesh):
            pick = np.zeros(3 * n)
            pick[(3 * self.degenerate[:, None] + np.arange(3)).ravel()] = 1.0
            self.operator = (self.operator + diags(pick) @ EdgeGradient(mesh).operator).tocsr()

    @staticmethod
    def _has_edges(mesh) -> bool:
        """True when the mesh's panels share vertices (edges to take values across)."""
        return len(np.unique(mesh.faces)) < mesh.faces.size

    def apply(self, values: np.ndarray) -> np.ndarray:
        return (self.operator @ np.asarray(values)).reshape(-1, 3)


class FlowSolution:
    """Potential, velocity and pressure on the panels for one onset flow.

    ``phi_m2_s`` perturbation potential, ``velocity_m_s`` (n, 3) total
    fluid velocity in the water frame, ``cp`` = 1 - |v|^2/U^2, and
    ``pressure_pa(rho)`` = rho/2 (U^2 - |v|^2)."""

    def __init__(self, mesh: Mesh, speed_m_s: float, phi, velocity, centers=None):
        self.mesh = mesh
        self.centers_m = panel_centers(mesh) if centers is None else centers
        self.speed_m_s = float(speed_m_s)
        self.phi_m2_s = phi
        self.velocity_m_s = velocity

    @property
    def cp(self) -> np.ndarray:
        return 1.0 - np.sum(self.velocity_m_s**2, axis=1) / self.speed_m_s**2

    def pressure_pa(self, rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> np.ndarray:
        return 0.5 * rho_kg_m3 * (self.speed_m_s**2 - np.sum(self.velocity_m_s**2, axis=1))

    def forces(self, rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> np.ndarray:
        """F1..F3 (N) and F4..F6 (N m) about the origin (midship on the
        waterline) over the real hull: F = -int p n dS, M = -int p (r x n) dS.

        Signs as docs/conventions.md and the squat paper's Table 2: F1..F3
        along +x, +y, +z; F4 and F6 right-handed about +x and +z (F4 > 0
        heels to starboard, F6 > 0 turns the bow to port); F5 positive
        **bow up**, which is minus the right-handed moment about +y (a
        right-handed moment about +y, the port direction, turns the bow down)."""
        p = self.pressure_pa(rho_kg_m3)
        a = self.mesh.areas
        n = self.mesh.normals
        r = self.centers_m
        f = -(p * a) @ n
        mom = -(p * a) @ np.cross(r, n)
        mom[1] = -mom[1]
        return np.concatenate([f, mom])


class DoubleBodySolver:
    """Double-body Morino solver for one wetted hull in one canal.

    ``mesh``: wetted hull, water frame, normals into the fluid. ``canal``: a
    :class:`~solvers.squat.canal.RectangularCanal` (width and/or depth may be
    inf; None means open deep water), with the hull's centre line at
    ``offset_m`` from the canal centre line (positive to port, +y).
    ``unbounded=True`` drops the still-water mirror too (a closed body in an
    infinite fluid; for verification).

    The offset-independent part (the hull with its surface, bed and depth
    images) is assembled and factorised once; every offset only adds the
    wall images (see :meth:`solve`)."""

    def __init__(self, mesh: Mesh, canal=None, unbounded: bool = False, far_ratio: float = FAR_RATIO):
        self.unbounded = bool(unbounded)
        self.mesh = check_wetted_mesh(mesh, unbounded=self.unbounded)
        if canal is None:
            canal = RectangularCanal(math.inf, math.inf)
        if not isinstance(canal, RectangularCanal):
            raise InputError("canal", "the image solver needs a rectangular canal (use "
                                      "PanelledCanalSolver for sections)")
        self.canal = canal
        self.far_ratio = float(far_ratio)
        self.timings_s: dict[str, float] = {}
        self._timing_lock = threading.Lock()  # offsets may be solved on several threads (solve_offsets)
        self._arrays = panel_arrays(self.mesh)
        kind, h, W, c_h, c_w = green_params(canal.depth_m, canal.width_m)
        if self.unbounded:
            kind = GreenKind.OPEN
        self._gp = (kind, h, W, c_h, c_w)
        scales = [s for s in (h, W) if s > 0]
        self._delta = 1e-4 * min(scales) if scales else 1.0
        self._own = None
        self._grad = None
        self.use_table = True  # tabulated Green-function column (False: evaluate per pair)
        # far-wall blocks, and the own block's wall-period columns, by cross
        # approximation (False: full assembly)
        self.use_low_rank = True
        self.use_symmetry = True  # port/starboard mirror rows copied, not integrated (False: all rows)
        # far columns of the own block: the log modes alone, not five point images added and subtracted again
        self.use_far_log_modes = True
        self._mirror = False  # not yet looked for
        self._panel_set = None

    def _add_timing(self, key: str, value: float) -> None:
        with self._timing_lock:
            self.timings_s[key] = self.timings_s.get(key, 0) + value

    @property
    def n_panels(self) -> int:
        return self.mesh.n_panels

    @property
    def n_unknowns(self) -> int:
        return self.mesh.n_panels

    def _assemble_part(self, maps: np.ndarray, part: int, offset_m: float, own_first: bool, wall_near: bool = True):
        """(S, D) of one share of the images, whole matrices (see :meth:`_assemble_block`)."""
        return self._assemble_block(maps, part, offset_m, own_first, wall_near).full()

    def _assemble_block(self, maps: np.ndarray, part: int, offset_m: float, own_first: bool, wall_near: bool = True,
                        kind: int | None = None):
        """(S, D) of one share of the images, as a
        :class:`~solvers.squat.mirror.MirrorSymmetricOwnBlock` or
        :class:`~solvers.squat.mirror.DenseOwnBlock`. When the hull is port/starboard
        symmetric and so is the share (the offset-independent part always; the
        walls at offset 0), only the rows of the port panels (and any panel
        that is its own mirror) are integrated; each starboard row is the
        mirror's row with the columns mirrored, S[m(i), j] = S[i, m(j)]
        (the same integrals, up to round-off); the symmetric block keeps only
        those rows and solves by symmetric and antisymmetric halves."""
        n = self.n_panels
        C = self._arrays[2]
        kind = self._gp[0] if kind is None else kind
        maps = np.ascontiguousarray(maps, dtype=float).reshape(-1, 4)
        mirror = self.mirror_map if (self.use_symmetry and _mirror_symmetric(maps)
                                     and (kind == GreenKind.OPEN or part == 1 or offset_m == 0.0)) else None
        rows = np.arange(n) if mirror is None else np.nonzero(C[:, 1] >= C[mirror, 1])[0]
        if mirror is not None and not MirrorSymmetricOwnBlock.applies(rows, mirror):
            mirror, rows = None, np.arange(n)
        S = np.empty((len(rows), n))
        D = np.empty((len(rows), n))
        _assemble(np.ascontiguousarray(C[rows]), rows, self._panels(), maps, own_first, self.far_ratio,
                  self.green_share(part, offset_m, wall_near, kind), S, D)
        if mirror is None:
            return DenseOwnBlock(S, D)
        return MirrorSymmetricOwnBlock(rows, mirror, S, D)

    def _panels(self) -> PanelSet:
        """The hull's panels with their Gauss nodes, built once."""
        if self._panel_set is None:
            self._panel_set = panel_set(*self._arrays)
        return self._panel_set

    def green_share(self, part: int, offset_m: float, wall_near: bool = True, kind: int | None = None,
                    table: bool = True) -> GreenShare:
        """The :class:`GreenShare` of this canal for one share ``part`` of the
        remainder (0 none) at ``offset_m``; ``kind`` overrides the canal's
        (:class:`~solvers.squat.green.GreenKind`); ``table`` False: no
        tabulated column."""
        kind0, h, W, c_h, c_w = self._gp
        kind = kind0 if kind is None else kind
        tab, zmin = self._table(part) if table else (np.zeros((1, 1, 1, 3)), 0.0)
        return GreenShare(int(kind), float(h), float(W), float(offset_m), float(c_h), float(c_w),
                          int(part) if kind > 0 else 0, float(self._delta), bool(wall_near), tab, float(zmin),
                          bool(self.use_far_log_modes))

    @property
    def mirror_map(self) -> np.ndarray | None:
        """Index of each panel's port/starboard mirror image (y -> -y), or None
        if the mesh is not symmetric (centroids, normals and areas matched to
        1e-9 of the panel size)."""
        if self._mirror is False:
            P, tri, C, N, A, SZ = self._arrays
            tol = 1e-9 * float(SZ.max())
            flip = np.array([1.0, -1.0, 1.0])
            d, j = cKDTree(C).query(C * flip)
            ok = (np.all(d <= tol) and np.all(np.abs(N[j] - N * flip) <= 1e-9)
                  and np.all(np.abs(A[j] - A) <= 1e-9 * A) and np.array_equal(j[j], np.arange(len(j))))
            self._mirror = j if ok else None
        return self._mirror

    def _table(self, part: int):
        """Tabulated direct column for the offset-independent remainder
        (finite depth), or an empty placeholder."""
        kind, h, W, c_h, c_w = self._gp
        if part != 1 or kind not in (GreenKind.DEPTH, GreenKind.CANAL) or not self.use_table:
            return np.zeros((1, 1, 1, 3)), 0.0
        zmin = float(self._arrays[2][:, 2].min()) * (1.0 + 1e-9) - 1e-9
        key = (h, round(zmin, 9))
        if key not in _TABLES:
            if len(_TABLES) > 8:
                _TABLES.clear()
            t = time.perf_counter()
            _TABLES[key] = column_table(h, c_h, zmin)
            self.timings_s["column_table"] = time.perf_counter() - t
        return _TABLES[key], zmin

    def _wall_gap_m(self, offset_m: float) -> float:
        """Smallest distance from a panel centroid to a wall, m."""
        W = self.canal.width_m
        y = self._arrays[2][:, 1] + offset_m
        return min(float((0.5 * W - y).min()), float((y + 0.5 * W).min()))

    def walls_are_near(self, offset_m: float) -> bool:
        """True when some wall image comes within far_ratio panel sizes of
        the hull (then the wall images are integrated over the panels)."""
        W = self.canal.width_m
        y = self._arrays[2][:, 1] + offset_m  # canal coordinates
        gap = min(float((0.5 * W - y).min()), float((y + 0.5 * W).min()))
        return 2.0 * gap < self.far_ratio * float(self._arrays[5].max())

    def own_block(self):
        """The hull plus its offset-independent images (S0, D0) as an
        operator with ``rhs(sigma)`` = S0 sigma and ``solve(v)`` = D0^-1 v
        (:mod:`solvers.squat.mirror`), assembled once and cached."""
        if self._own is None:
            t = time.perf_counter()
            own, _ = near_image_maps(self.canal.depth_m, self.canal.width_m, 0.0, self.unbounded)
            kind, h, W = self._gp[:3]
            part = 1 if kind in (GreenKind.DEPTH, GreenKind.CANAL) else 0
            periodic = None
            if kind == GreenKind.CANAL and self.use_low_rank:
                # the wall-period columns of the direct family are far and
                # smooth: the direct column as in an infinitely wide canal,
                # plus that periodic part in low rank
                P, tri, C, N, A, SZ = self._arrays
                periodic = periodic_wall_low_rank(C, N, A, h, W, LOW_RANK_TOL,
                                                  max(8, self.n_panels // LOW_RANK_FRACTION))
            if periodic is None:
                self._own = self._assemble_block(own, part, 0.0, True)
            else:
                self._own = self._assemble_block(own, part, 0.0, True, kind=GreenKind.DEPTH)
                self._own.add_low_rank(*periodic)
            self.timings_s["assemble_own"] = time.perf_counter() - t
        return self._own

    def own_matrices(self):
        """(S0, D0): hull plus its offset-independent images, whole matrices."""
        return self.own_block().full()

    def wall_matrices(self, offset_m: float):
        """(S_w, D_w): the offset-dependent wall images (None without walls)."""
        if not math.isfinite(self.canal.width_m):
            return None
        _, walls = near_image_maps(self.canal.depth_m, self.canal.width_m, offset_m, self.unbounded)
        near = self.walls_are_near(offset_m)
        t = time.perf_counter()
        out = None
        if not near and self.use_low_rank:
            if self._gp[0] == GreenKind.CANAL:
                # far walls: log modes by cross approximation, the evanescent
                # modes of the nearest wall-image columns as a sparse part
                out = self._far_walls(offset_m)
            elif self._wall_gap_m(offset_m) * 2.0 >= RHO_MODAL * self._gp[1]:
                # smooth far walls (log modes only): cross approximation
                out = self._wall_low_rank(offset_m)
        if out is None:
            out = self._assemble_part(walls if near else walls[:0], 2, offset_m, False, near)
        self._add_timing("assemble_walls", time.perf_counter() - t)
        return out

    def _far_walls(self, offset_m: float):
        """Far walls of a finite canal (:func:`solvers.squat.far_walls.far_wall_blocks`)."""
        P, tri, C, N, A, SZ = self._arrays
        kind, h, W, c_h, c_w = self._gp
        n = self.n_panels
        out = far_wall_blocks(C, N, A, h, W, float(offset_m), c_h, self._delta, LOW_RANK_TOL,
                              max(8, n // LOW_RANK_FRACTION))
        if out is not None:
            with self._timing_lock:
                self.timings_s["wall_rank"] = max(self.timings_s.get("wall_rank", 0), max(o.rank for o in out))
        return out

    def _block(self, rows: np.ndarray, cols: np.ndarray, offset_m: float, which: int) -> np.ndarray:
        """Rows x cols of the far-wall part (which 0: S, 1: D)."""
        P, tri, C, N, A, SZ = self._arrays
        S = np.empty((len(rows), len(cols)))
        D = np.empty((len(rows), len(cols)))
        c = np.ascontiguousarray
        pan = panel_set(c(P[cols]), c(tri[cols]), c(C[cols]), c(N[cols]), c(A[cols]), c(SZ[cols]))
        share = self.green_share(2, offset_m, False, table=False)._replace(skip_far_images=True)
        _assemble_serial(c(C[rows]), np.full(len(rows), -1), pan, np.zeros((0, 4)), False, self.far_ratio, share, S, D)
        return S if which == 0 else D

    def _wall_low_rank(self, offset_m: float):
        """Far walls: the wall blocks are smooth over the hull, so adaptive
        cross approximation (partial pivoting, relative tolerance
        LOW_RANK_TOL in the Frobenius norm) builds them from a few rows and
        columns. None if the rank would exceed n / LOW_RANK_FRACTION (then
        assemble fully)."""
        n = self.n_panels
        all_idx = np.arange(n)
        out = aca_s_and_d(lambda which, i: self._block(np.array([i]), all_idx, offset_m, which)[0],
                          lambda which, j: self._block(all_idx, np.array([j]), offset_m, which)[:, 0],
                          n, LOW_RANK_TOL, max(8, n // LOW_RANK_FRACTION))
        if out is None:
            return None
        with self._timing_lock:
            self.timings_s["wall_rank"] = max(self.timings_s.get("wall_rank", 0), max(o.rank for o in out))
        return tuple(out)

    def gradient(self) -> SurfaceGradient:
        if self._grad is None:
            with LAPACK_LOCK:  # built once, and its fits call LAPACK (see mirror.LAPACK_LOCK)
                if self._grad is None:
                    self._grad = SurfaceGradient(self.mesh, mirror_z=not self.unbounded, centers=self._arrays[2])
        return self._grad

    def solve_potential(self, sigma: np.ndarray, offset_m: float = 0.0) -> np.ndarray:
        """phi on the panels for source strengths sigma = dphi/dn (m/s)."""
        own = self.own_block()
        wall = self.wall_matrices(offset_m)
        t = time.perf_counter()
        if not own.factorised:
            own.factorise()
            self.timings_s["lu"] = time.perf_counter() - t
        if wall is None:
            phi = own.solve(own.rhs(sigma))
        else:
            # the wall images are a smooth, modest perturbation of D0: GMRES
            # preconditioned by the LU of D0 (reused across offsets) converges
            # in a few iterations; dense solve if it does not
            Sw, Dw = wall
            phi = self._gmres(own, Dw, own.rhs(sigma) + Sw @ sigma)
        self._add_timing("solve", time.perf_counter() - t)
        return phi

    def _gmres(self, own, Dw, rhs, rtol: float = 1e-10, max_iter: int = 60):
        """Right-preconditioned GMRES for (D0 + Dw) x = rhs with M = D0
        (``own.solve``), so that (D0 + Dw) M^-1 v = v + Dw M^-1 v: no product
        with D0 itself."""
        n = len(rhs)
        beta = float(np.linalg.norm(rhs))
        if beta == 0:
            return np.zeros(n)
        V = np.zeros((max_iter + 1, n))
        H = np.zeros((max_iter + 1, max_iter))
        V[0] = rhs / beta
        for k in range(max_iter):
            z = own.solve(V[k])
            w = V[k] + Dw @ z
            for i in range(k + 1):
                H[i, k] = V[i] @ w
                w -= H[i, k] * V[i]
            H[k + 1, k] = np.linalg.norm(w)
            e1 = np.zeros(k + 2)
            e1[0] = beta
            y, *_ = np.linalg.lstsq(H[: k + 2, : k + 1], e1, rcond=None)
            res = np.linalg.norm(H[: k + 2, : k + 1] @ y - e1)
            if res <= rtol * beta or H[k + 1, k] <= 1e-14 * beta:
                self._add_timing("gmres_iterations", k + 1)
                return own.solve(V[: k + 1].T @ y)
            V[k + 1] = w / H[k + 1, k]
        return np.linalg.solve(own.full()[1] + (Dw.dense() if hasattr(Dw, "dense") else Dw), rhs)

    def solve(self, offset_m: float = 0.0, speed_m_s: float = 1.0) -> FlowSolution:
        """Flow at ship speed U (m/s) along +x at lateral ``offset_m``."""
        U = float(speed_m_s)
        onset = np.array([-U, 0.0, 0.0])
        n = self.mesh.normals
        sigma = -(n @ onset)
        phi = self.solve_potential(sigma, offset_m)
        g = self.gradient().apply(phi)
        vt = onset - (n @ onset)[:, None] * n
        return FlowSolution(self.mesh, U, phi, vt + g, self._arrays[2])

    def solve_offsets(self, offsets_m, speed_m_s: float = 1.0, threads: int | None = None):
        """:meth:`solve` at each offset (m), yielded in order. The offsets are
        independent once the own block is factorised: their wall blocks
        (cross approximation: serial loops in nogil kernels) and GMRES solves
        run on ``threads`` Python threads (default :func:`offset_threads`),
        the gradient operator beside the first wall blocks. Same numbers as
        :meth:`solve` one offset after another."""
        offsets = [float(y) for y in offsets_m]
        own = self.own_block()  # its parallel assembly also starts numba's threading layer
        threads = offset_threads(len(offsets)) if threads is None else max(1, min(int(threads), len(offsets)))
        if threads <= 1:
            for y in offsets:
                yield self.solve(y, speed_m_s)
            return
        _ = self.mirror_map  # cached before the threads read it
        if not own.factorised:
            t = time.perf_counter()
            own.factorise()
            self.timings_s["lu"] = time.perf_counter() - t
        with ThreadPoolExecutor(threads) as pool:
            pool.submit(self.gradient)  # first: beside the first offsets' wall blocks
            yield from pool.map(lambda y: self.solve(y, speed_m_s), offsets)


def offset_threads(n_offsets: int) -> int:
    """Threads over the offsets of a study: numba's thread count (NUMBA_NUM_THREADS,
    the machine's cores by default), at most one per offset; 1 unless numba's
    threading layer lets several Python threads launch parallel kernels at
    once (omp or tbb; the workqueue layer does not)."""
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel kernel run yet: layer unknown
        return 1
    if layer not in ("omp", "tbb"):
        return 1
    return max(1, min(numba.get_num_threads(), n_offsets))


def added_mass(mesh: Mesh, rho_kg_m3: float = RHO_SEA_WATER_KG_M3, unbounded: bool = False) -> np.ndarray:
    """Double-body (rigid still-water plane, i.e. zero-frequency) added mass
    of a wetted hull in deep open water, kg (and kg m, kg m^2), for the
    modes whose normal velocity is symmetric about z = 0: surge (1), sway (2)
    and yaw (6). Returns the 3x3 matrix over (1, 2, 6),
    m_ij = -rho int_S phi_j n_i dS on the real wetted hull. With
    ``unbounded=True`` the mesh is a closed body in an infinite fluid."""
    solver = DoubleBodySolver(mesh, None, unbounded=unbounded)
    m = solver.mesh
    n = m.normals
    r = solver._arrays[2]
    modes = np.column_stack([n[:, 0], n[:, 1], r[:, 0] * n[:, 1] - r[:, 1] * n[:, 0]])
    own = solver.own_block()
    phis = own.solve(own.rhs(modes))
    return -rho_kg_m3 * (modes * m.areas[:, None]).T @ phis
