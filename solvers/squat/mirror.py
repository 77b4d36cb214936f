"""The own block of a port/starboard symmetric hull, from its port rows.

On a hull symmetric about its centre plane y = 0, with images that are
symmetric too (still-water plane, bed, and the wall images of the direct
column: everything that does not depend on the track offset), the influence
matrices satisfy S[m(i), j] = S[i, m(j)] and D[m(i), j] = D[i, m(j)], m the
panel's mirror image. Only the rows of the port panels (and of any panel
that is its own mirror) are assembled; the equations split into a symmetric
and an antisymmetric half,

    x = x_s + x_a,  x_s(m(i)) = x_s(i),  x_a(m(i)) = -x_a(i),

    symmetric:      (D[p, q] + D[p, m(q)]) x_s(q) + D[p, z] x_s(z) = v_s(p)
    antisymmetric:  (D[p, q] - D[p, m(q)]) x_a(q)                  = v_a(p),

p, q over the port panels, z over the self-mirror panels. Two LU
factorisations of about N/2 unknowns cost a quarter of one of N, and each
solve reads half the factors. Exact: the same equations, up to round-off.
"""
from __future__ import annotations

import threading

import numpy as np
from scipy.linalg import lu_factor, lu_solve

#: Held around scipy's LAPACK calls (and numba's, which go to the same library):
#: two threads in scipy's bundled OpenBLAS at once (getrs, scipy 1.17.1 with
#: OpenBLAS 0.3.30) corrupt the heap. numpy's own OpenBLAS (0.3.31) is safe.
LAPACK_LOCK = threading.RLock()


class MirrorSymmetricOwnBlock:
    """(S0, D0) of a symmetric hull held as its port rows.

    ``rows``: indices of the assembled rows (port panels and self-mirror
    panels), ``mirror``: mirror index of every panel, ``S_half``/``D_half``:
    the rows ``rows`` of S0 (m) and D0 (-) against all panels.
    :meth:`rhs` is S0 @ sigma, :meth:`solve` is D0^-1 v (factorised on first
    use), :meth:`full` the whole matrices (for callers that need them)."""

    def __init__(self, rows: np.ndarray, mirror: np.ndarray, S_half: np.ndarray, D_half: np.ndarray):
        self.rows = np.asarray(rows)
        self.mirror = np.asarray(mirror)
        self.S_half, self.D_half = S_half, D_half
        self.n = len(self.mirror)
        if not self.applies(self.rows, self.mirror):
            raise ValueError("rows must hold exactly one panel of every mirror pair plus the self-mirror panels")
        self_mirror = self.mirror[self.rows] == self.rows
        self._p = self.rows[~self_mirror]
        self._mp = self.mirror[self._p]
        self._z = self.rows[self_mirror]
        self._pos = np.full(self.n, -1)
        self._pos[self.rows] = np.arange(len(self.rows))
        self._lu_s = self._lu_a = None
        self._full = None

    @classmethod
    def applies(cls, rows: np.ndarray, mirror: np.ndarray) -> bool:
        """True if ``rows`` hold one panel of each mirror pair and every
        self-mirror panel (what the split needs)."""
        rows = np.asarray(rows)
        n = len(mirror)
        inrows = np.zeros(n, dtype=bool)
        inrows[rows] = True
        pair = mirror[rows] != rows
        return bool(not np.any(inrows[mirror[rows[pair]]]) and 2 * int(pair.sum()) + int((~pair).sum()) == n)

    def add_low_rank(self, S_low, D_low) -> None:
        """Add mirror-symmetric low-rank parts (objects with U, V: M = U V^T,
        n x n) to S0 and D0, before factorising."""
        if self._lu_s is not None:
            raise RuntimeError("add_low_rank after factorise")
        self.S_half += S_low.U[self.rows] @ S_low.V.T
        self.D_half += D_low.U[self.rows] @ D_low.V.T
        self._full = None

    @property
    def factorised(self) -> bool:
        return self._lu_s is not None

    def factorise(self) -> None:
        """LU of the symmetric and antisymmetric halves (once)."""
        if self._lu_s is not None:
            return
        p, mp, z = self._p, self._mp, self._z
        dp = self.D_half[self._pos[p]]
        dz = self.D_half[self._pos[z]]
        n_p = len(p)
        ms = np.empty((n_p + len(z), n_p + len(z)))
        direct, mirrored = dp[:, p], dp[:, mp]
        ms[:n_p, :n_p] = direct + mirrored
        ms[:n_p, n_p:] = dp[:, z]
        ms[n_p:, :n_p] = dz[:, p] + dz[:, mp]
        ms[n_p:, n_p:] = dz[:, z]
        ma = direct - mirrored
        with LAPACK_LOCK:
            self._lu_s = lu_factor(ms, overwrite_a=True, check_finite=False)
            self._lu_a = lu_factor(ma, overwrite_a=True, check_finite=False) if n_p else None

    def rhs(self, sigma: np.ndarray) -> np.ndarray:
        """S0 @ sigma (sigma of shape (n,) or (n, k))."""
        sigma = np.asarray(sigma)
        out = np.empty((self.n,) + sigma.shape[1:])
        out[self.mirror[self.rows]] = self.S_half @ sigma[self.mirror]
        out[self.rows] = self.S_half @ sigma
        return out

    def solve(self, v: np.ndarray) -> np.ndarray:
        """D0^-1 v (v of shape (n,) or (n, k))."""
        self.factorise()
        v = np.asarray(v)
        p, mp, z = self._p, self._mp, self._z
        n_p = len(p)
        vs = np.concatenate([0.5 * (v[p] + v[mp]), v[z]])
        with LAPACK_LOCK:
            xs = lu_solve(self._lu_s, vs, check_finite=False)
        x = np.empty(v.shape)
        x[z] = xs[n_p:]
        if n_p:
            va = 0.5 * (v[p] - v[mp])
            with LAPACK_LOCK:
                xa = lu_solve(self._lu_a, va, check_finite=False)
            x[p] = xs[:n_p] + xa
            x[mp] = xs[:n_p] - xa
        return x

    def full(self) -> tuple[np.ndarray, np.ndarray]:
        """(S0, D0) as whole n x n matrices, built once (the panelled canal
        asks for them at every offset); not to be modified."""
        if self._full is None:
            out = []
            for half in (self.S_half, self.D_half):
                m = np.empty((self.n, self.n))
                m[self.mirror[self.rows]] = half[:, self.mirror]
                m[self.rows] = half
                out.append(m)
            self._full = (out[0], out[1])
        return self._full


class DenseOwnBlock:
    """(S0, D0) as whole matrices, with the same interface as
    :class:`MirrorSymmetricOwnBlock` (an asymmetric hull or images)."""

    def __init__(self, S: np.ndarray, D: np.ndarray):
        self.S, self.D = S, D
        self.n = len(S)
        self._lu = None

    def add_low_rank(self, S_low, D_low) -> None:
        """Add low-rank parts (M = U V^T) to S0 and D0, before factorising."""
        if self._lu is not None:
            raise RuntimeError("add_low_rank after factorise")
        self.S += S_low.U @ S_low.V.T
        self.D += D_low.U @ D_low.V.T

    @property
    def factorised(self) -> bool:
        return self._lu is not None

    def factorise(self) -> None:
        if self._lu is None:
            with LAPACK_LOCK:
                self._lu = lu_factor(self.D, check_finite=False)

    def rhs(self, sigma: np.ndarray) -> np.ndarray:
        return self.S @ np.asarray(sigma)

    def solve(self, v: np.ndarray) -> np.ndarray:
        self.factorise()
        with LAPACK_LOCK:
            return lu_solve(self._lu, np.asarray(v), check_finite=False)

    def full(self) -> tuple[np.ndarray, np.ndarray]:
        return self.S, self.D
