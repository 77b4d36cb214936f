"""Wall-image blocks of the canal Green function when the walls are far.

When no wall image comes within a few panel sizes of the hull (the usual
case: a ship well clear of the banks), the offset-dependent part of the
Green function (:mod:`solvers.squat.green`, the mirrored wall-image family)
is, pair by pair,

    R_w = L(xi, eta) + E,
    L   = -ln(sinh^2(k xi) + sin^2(k eta)) / h,   k = pi / 2W,
    E   = the evanescent (K0) modes of the wall-image columns within 5 h,

with xi = x - x', eta = y + y' + 2 y0 - W (water frame, canal centre at
y = -y0). L is smooth over the whole hull (its singularities are the wall
images, beyond the walls), so its blocks are of low rank and are built by
adaptive cross approximation from a few rows and columns; E is non-zero
only for the few pairs near the wall nearest the ship and is kept as a
sparse matrix. Both S (the source integral, A_j R / 4 pi) and D (its
derivative along the source normal) are returned as :class:`LowRankPlusSparse`
operators, equal to the full assembly within the cross-approximation
tolerance.

The same holds for the offset-independent wall images, the columns
y' + 2 W m (m != 0) of the direct family: seen from the hull they are at
least 2 W - B away, so the own block is assembled as for an infinitely wide
canal (direct column only) plus this periodic part in low rank
(:func:`periodic_wall_low_rank`).
"""
from __future__ import annotations

import math
from functools import partial

import numpy as np
from numba import njit, prange
from scipy.sparse import csr_matrix

from .green import RHO_MODAL, _ln_ratio, _wall_log_mode, ln_ratio_grad, remainder_w, wall_column_near, wall_log_pair


class LowRank:
    """M ~= U V^T (n x r, n x r): supports ``@`` with vectors and ``dense()``."""

    def __init__(self, U: np.ndarray, V: np.ndarray):
        self.U, self.V = U, V

    @property
    def rank(self) -> int:
        return self.U.shape[1]

    def __matmul__(self, x):
        return self.U @ (self.V.T @ x)

    def dense(self) -> np.ndarray:
        return self.U @ self.V.T


class LowRankPlusSparse:
    """M = low-rank part + sparse part: ``@`` with vectors, ``dense()``, ``rank``."""

    def __init__(self, low: LowRank, sparse):
        self.low, self.sparse = low, sparse

    @property
    def rank(self) -> int:
        return self.low.rank

    def __matmul__(self, x):
        return self.low @ x + self.sparse @ x

    def dense(self) -> np.ndarray:
        return self.low.dense() + self.sparse.toarray()


def aca(row, col, n: int, tol: float, max_rank: int):
    """Adaptive cross approximation with partial pivoting (Bebendorf 2000)
    of the n x n matrix given by ``row(i)`` and ``col(j)``; None when the
    tolerance (relative, Frobenius norm) is not reached within ``max_rank``."""
    U = np.zeros((n, max_rank))
    V = np.zeros((n, max_rank))
    k = 0
    norm2 = 0.0
    used = np.zeros(n, dtype=bool)
    i = 0
    for _ in range(max_rank):
        used[i] = True
        r = row(i) - V[:, :k] @ U[i, :k]
        j = int(np.argmax(np.abs(r)))
        if abs(r[j]) <= 1e-300:
            free = np.flatnonzero(~used)
            if len(free) == 0:
                break
            i = int(free[0])
            continue
        v = r / r[j]
        c = col(j) - U[:, :k] @ V[j, :k]
        cross = float((c @ U[:, :k]) @ (v @ V[:, :k])) if k else 0.0
        nu, nv = float(c @ c), float(v @ v)
        norm2 += nu * nv + 2.0 * cross
        U[:, k] = c
        V[:, k] = v
        k += 1
        if nu * nv <= tol * tol * max(norm2, 1e-300):
            return LowRank(U[:, :k].copy(), V[:, :k].copy())
        cand = np.abs(c)
        cand[used] = -1.0
        i = int(np.argmax(cand))
    return None


def aca_s_and_d(row, col, n: int, tol: float, max_rank: int):
    """(S, D) as :class:`LowRank` by :func:`aca`, ``row(which, i)`` and
    ``col(which, j)`` giving row i and column j of S (which 0) or D (which 1);
    None if either needs more than ``max_rank``."""
    out = []
    for which in (0, 1):
        low = aca(partial(row, which), partial(col, which), n, tol, max_rank)
        if low is None:
            return None
        out.append(low)
    return out


def _block_s_and_d(block, C, N, A, tol: float, max_rank: int):
    """:func:`aca_s_and_d` of the hull's own panels, rows and columns from
    ``block(field_points, centroids, normals, areas, which, out)``."""
    n = len(C)

    def row(which, i):
        r = np.empty((1, n))
        block(C[i:i + 1], C, N, A, which, r)
        return r[0]

    def col(which, j):
        c = np.empty((n, 1))
        block(C, C[j:j + 1], N[j:j + 1], A[j:j + 1], which, c)
        return c[:, 0]

    return aca_s_and_d(row, col, n, tol, max_rank)


@njit(cache=True, nogil=True)
def _log_block(fx, C, N, A, h, W, y0, which, out):
    """Rows fx (field points) x columns (panels C, N, A) of the log part:
    S (which 0, m) or D (which 1, -), 1/(4 pi) included."""
    inv4pi = 1.0 / (4.0 * math.pi)
    for i in range(fx.shape[0]):
        for j in range(C.shape[0]):
            xi = fx[i, 0] - C[j, 0]
            eta = fx[i, 1] + C[j, 1] + 2.0 * y0 - W
            val, dval = wall_log_pair(xi, eta, N[j, 0], N[j, 1], h, W)
            out[i, j] = A[j] * (val if which == 0 else dval) * inv4pi


@njit(cache=True, nogil=True)
def _near_pairs(C, h, W, y0):
    """CSR pattern (indptr, cols) of the pairs with a wall-image column
    within RHO_MODAL h. Candidates from the panels sorted by y: a pair is
    near only if y_i + y_j lies within RHO_MODAL h of W - 2 y0 + 2 W m."""
    n = C.shape[0]
    order = np.argsort(C[:, 1])
    ys = C[order, 1]
    r = RHO_MODAL * h
    base = W - 2.0 * y0
    counts = np.zeros(n, dtype=np.int64)
    cap = 1024
    cols = np.empty(cap, dtype=np.int64)
    nnz = 0
    mlo = math.floor((2.0 * ys[0] - base - r) / (2.0 * W))
    mhi = math.ceil((2.0 * ys[-1] - base + r) / (2.0 * W))
    buf = np.empty(n * (mhi - mlo + 1), dtype=np.int64)  # a panel may fall in every period's window
    for i in range(n):
        nb = 0
        for m in range(mlo, mhi + 1):
            centre = base + 2.0 * W * m - C[i, 1]
            a = np.searchsorted(ys, centre - r)
            b = np.searchsorted(ys, centre + r)
            for q in range(a, b):
                j = order[q]
                if wall_column_near(C[i, 0] - C[j, 0], C[i, 1] + C[j, 1] + 2.0 * y0 - W, h, W):
                    buf[nb] = j
                    nb += 1
        if nnz + nb > cap:
            while nnz + nb > cap:
                cap *= 2
            grown = np.empty(cap, dtype=np.int64)
            grown[:nnz] = cols[:nnz]
            cols = grown
        # distinct wall periods give distinct candidates only if 2W > 2 r;
        # keep each j once and in order
        srt = np.sort(buf[:nb])
        k = 0
        for q in range(nb):
            if q == 0 or srt[q] != srt[q - 1]:
                cols[nnz + k] = srt[q]
                k += 1
        counts[i] = k
        nnz += k
    indptr = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        indptr[i + 1] = indptr[i] + counts[i]
    return indptr, cols[:nnz].copy()


@njit(cache=True, parallel=True, nogil=True)
def _fill_near(C, N, A, h, W, y0, c_h, delta, indptr, cols, vs, vd):
    """Evanescent part E of the wall remainder (remainder minus log mode)
    at the pairs (indptr, cols); D by central differences along the source
    normal, as the full assembly does."""
    inv4pi = 1.0 / (4.0 * math.pi)
    n = C.shape[0]
    for i in prange(n):
        x = C[i]
        cp = np.empty(3)
        cm = np.empty(3)
        for q in range(indptr[i], indptr[i + 1]):
            j = cols[q]
            for a in range(3):
                cp[a] = C[j, a] + delta * N[j, a]
                cm[a] = C[j, a] - delta * N[j, a]
            e0 = remainder_w(x, C[j], 3, h, W, y0, c_h, 0.0, 2, False) \
                - _wall_log_mode(x[0] - C[j, 0], x[1] + C[j, 1] + 2.0 * y0 - W, h, W)[0]
            ep = remainder_w(x, cp, 3, h, W, y0, c_h, 0.0, 2, False) \
                - _wall_log_mode(x[0] - cp[0], x[1] + cp[1] + 2.0 * y0 - W, h, W)[0]
            em = remainder_w(x, cm, 3, h, W, y0, c_h, 0.0, 2, False) \
                - _wall_log_mode(x[0] - cm[0], x[1] + cm[1] + 2.0 * y0 - W, h, W)[0]
            vs[q] = A[j] * e0 * inv4pi
            vd[q] = A[j] * (ep - em) / (2.0 * delta) * inv4pi


def far_wall_blocks(C: np.ndarray, N: np.ndarray, A: np.ndarray, h: float, W: float, y0: float, c_h: float,
                    delta: float, tol: float, max_rank: int):
    """(S_w, D_w) of the far walls (finite depth h and width W, offset y0)
    for panel centroids C, normals N and areas A, as
    :class:`LowRankPlusSparse`; None when the log part's rank would exceed
    ``max_rank`` (then assemble in full)."""
    n = len(C)
    C = np.ascontiguousarray(C, dtype=float)
    N = np.ascontiguousarray(N, dtype=float)
    A = np.ascontiguousarray(A, dtype=float)
    out = _block_s_and_d(lambda fx, c, nn, a, which, o: _log_block(fx, c, nn, a, h, W, y0, which, o), C, N, A,
                         tol, max_rank)
    if out is None:
        return None
    indptr, cols = _near_pairs(C, h, W, float(y0))
    nnz = int(indptr[-1])
    vs = np.empty(nnz)
    vd = np.empty(nnz)
    if nnz:
        _fill_near(C, N, A, h, W, y0, c_h, delta, indptr, cols, vs, vd)
    e_s = csr_matrix((vs, cols, indptr), shape=(n, n))
    e_d = csr_matrix((vd, cols, indptr), shape=(n, n))
    return LowRankPlusSparse(out[0], e_s), LowRankPlusSparse(out[1], e_d)


@njit(cache=True, nogil=True)
def _periodic_pair(x0, x1, c0, c1, n0, n1, h, W):
    """Columns m != 0 of the direct wall-image family at one pair and the
    derivative along the source normal: the closed-form log sum less the
    direct column's own log, -(ln((sinh^2 a + sin^2 b)/(a^2 + b^2)) + 2 ln k) / h
    (a = k xi, b = k eta, k = pi / 2W; derivative analytic) without its
    constant -2 ln(k) / h. The period columns' evanescent modes are not
    included: :func:`periodic_wall_low_rank` is used only when every period
    column is beyond RHO_MODAL h of the hull, where they are below 1e-8."""
    k = math.pi / (2.0 * W)
    a = k * (x0 - c0)
    b = k * (x1 - c1)
    val = -_ln_ratio(a, b) / h  # the constant -2 ln(k) / h is added exactly by the caller
    fa, fb = ln_ratio_grad(a, b)
    # d/dc: a = k (x0 - c0), b = k (x1 - c1)
    dval = (fa * k * n0 + fb * k * n1) / h
    return val, dval


@njit(cache=True, nogil=True)
def _periodic_block(fx, C, N, A, h, W, which, out):
    """Rows fx x columns (C, N, A) of the periodic part: S (which 0, m) or
    D (which 1, -), 1/(4 pi) included."""
    inv4pi = 1.0 / (4.0 * math.pi)
    for i in range(fx.shape[0]):
        for j in range(C.shape[0]):
            v, dv = _periodic_pair(fx[i, 0], fx[i, 1], C[j, 0], C[j, 1], N[j, 0], N[j, 1], h, W)
            out[i, j] = A[j] * (v if which == 0 else dv) * inv4pi


def periodic_wall_low_rank(C: np.ndarray, N: np.ndarray, A: np.ndarray, h: float, W: float, tol: float,
                           max_rank: int):
    """(S_p, D_p): the offset-independent wall images other than the direct
    column (finite depth h and width W) as :class:`LowRank` n x n
    operators, or None when a period column comes within RHO_MODAL h of the
    hull (its evanescent modes would then matter; they make the part too
    rough for a low rank, and cross approximation fails after max_rank
    rows: such narrow canals are assembled in full at once) or the rank
    would exceed ``max_rank``."""
    C = np.ascontiguousarray(C, dtype=float)
    N = np.ascontiguousarray(N, dtype=float)
    A = np.ascontiguousarray(A, dtype=float)
    n = len(C)
    if 2.0 * W - float(np.ptp(C[:, 1])) < RHO_MODAL * h:
        return None
    out = _block_s_and_d(lambda fx, c, nn, a, which, o: _periodic_block(fx, c, nn, a, h, W, which, o), C, N, A,
                         tol, max_rank)
    if out is None:
        return None
    # the constant -2 ln(k) / h of every S entry, exactly, as one more rank
    const = -2.0 * math.log(math.pi / (2.0 * W)) / h / (4.0 * math.pi)
    s_low = LowRank(np.column_stack([out[0].U, np.ones(n)]), np.column_stack([out[0].V, const * A]))
    return s_low, out[1]
