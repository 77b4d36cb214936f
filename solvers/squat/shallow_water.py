"""Steady non-linear shallow-water flow past a ship in a canal (depth-averaged).

The far field of a ship in shallow water is depth-uniform (Tuck 1966): in
the ship's frame the total potential Phi(x, y) carries the flux of a water
column of depth H, with

    div(H grad Phi) = 0,      H = h(y) - tau(x, y) + (1 - alpha) zeta,
    zeta = (U^2 - |grad Phi|^2) / (2 g)                         (Bernoulli),

``tau`` the hull's thickness in the column (its draught under the
waterplane, a submerged bulb's thickness ahead of it), ``alpha`` the
fraction of the column under the waterplane (no free surface there) and
``zeta`` the free-surface elevation elsewhere. Far upstream and downstream
Phi = -U x (the ship sails in +x); banks and walls carry no flux. Unlike
the linear theory this keeps the drop of the water level in the confined
section, its feedback on the flow (blockage), and the local narrowing
between hull and bank; the flow chokes at the critical (Schijf) speed.
``free_surface=False`` holds the lid rigid (zeta = 0 in H): the same
model's zero-Froude limit, linear in U.

Pressure is depth-uniform (hydrostatic about the local head): the dynamic
pressure p = rho/2 (U^2 - |grad Phi|^2) acts on the hull's bottom under the
waterplane (F3, F5) and, through its horizontal gradient, on the hull's
volume (F1, F2, F4, F6, the Lagally form of Beck, Newman & Tuck 1975).
Signs and reference point as :meth:`solvers.squat.double_body.FlowSolution.forces`.

Numerics: cell-centred finite volumes on a tensor grid, uniform over the
hull and stretched geometrically to the truncation; hull thickness and
waterplane fraction by ray casting the wetted surface on a sub-grid of each
cell; Newton's method with the exact sparse Jacobian, started from the
rigid-lid solution. Literature: Tuck (1966) JFM 26; Debaillon (2010)
J. Ship Res. 54(2) and Alderf et al. (2011) IJNMF 65 (depth-averaged squat
models with the hull as a moving obstacle); docs/squat-free-surface.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit
from threadpoolctl import threadpool_limits

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError

#: Sub-samples per cell side for the hull's thickness and waterplane fraction.
SUBSAMPLES = 4
#: Geometric growth of the cells from the hull region to the truncation.
STRETCH_RATIO = 1.12
NEWTON_RTOL = 1e-10
NEWTON_MAX_ITER = 40
GMRES_RTOL = 1e-8
#: Largest local |u|^2 / (g H) accepted in a free-surface cell (the flow must stay subcritical).
MAX_LOCAL_FROUDE2 = 0.98
#: The shallow fringe of a sloped bank (cells shallower than half the deepest,
#: where U^2 / (g h) exceeds this) keeps its still-water depth: the stream there
#: is locally supercritical at any ship speed, and carries a negligible flux.
FRINGE_FROUDE2 = 0.5


class ChokedFlowError(RuntimeError):
    """No subcritical steady solution: the speed is at or beyond the section's critical speed."""


@dataclass(frozen=True)
class ShallowWaterGrid:
    """Resolution and truncation of the depth-averaged flow (m, counts).

    ``cells_per_lpp`` cells along the ship's length over the hull,
    ``cells_per_beam`` across its beam; beyond the hull the cells grow by
    :data:`STRETCH_RATIO` up to ``truncation_lpp`` ship lengths ahead and
    astern (and abeam in open water)."""

    cells_per_lpp: int = 100
    cells_per_beam: int = 12
    truncation_lpp: float = 4.0

    def __post_init__(self):
        for name, lo, hi in (("cells_per_lpp", 20, 800), ("cells_per_beam", 4, 80)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= hi:
                raise InputError(f"free_surface.{name}", f"must be an integer in [{lo}, {hi}], got {v!r}")
        t = self.truncation_lpp
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or not 1.0 <= t <= 20.0:
            raise InputError("free_surface.truncation_lpp", f"must be a number in [1, 20] ship lengths, got {t!r}")

    def to_dict(self) -> dict:
        return {"cells_per_lpp": int(self.cells_per_lpp), "cells_per_beam": int(self.cells_per_beam),
                "truncation_lpp": float(self.truncation_lpp)}


def _stretched_faces(lo_fine: float, hi_fine: float, step: float, lo: float, hi: float, max_step: float) -> np.ndarray:
    """Cell faces: uniform ``step`` on [lo_fine, hi_fine], growing outward to lo and hi."""
    n = max(1, int(math.ceil((hi_fine - lo_fine) / step)))
    core = np.linspace(lo_fine, hi_fine, n + 1)
    d = (hi_fine - lo_fine) / n

    def grow(start: float, end: float, sign: float) -> list[float]:
        out, x, s = [], start, d
        while sign * (end - x) > 1e-9 * d:
            s = min(s * STRETCH_RATIO, max_step)
            x = x + sign * s
            if sign * (end - x) < 0.5 * s:  # merge a sliver into the last cell
                x = end
            out.append(x)
        return out

    left = grow(lo_fine, lo, -1.0)[::-1]
    right = grow(hi_fine, hi, 1.0)
    return np.array(left + list(core) + right)


@njit(cache=True)
def _raster(tri, xs, ys, thick, cross):
    """Accumulate sign(n_z) z over the triangles a vertical line through each
    sample (xs[i], ys[j]) pierces (the body's thickness), and the count."""
    nx, ny = xs.size, ys.size
    for t in range(tri.shape[0]):
        x0, y0, z0 = tri[t, 0, 0], tri[t, 0, 1], tri[t, 0, 2]
        x1, y1, z1 = tri[t, 1, 0], tri[t, 1, 1], tri[t, 1, 2]
        x2, y2, z2 = tri[t, 2, 0], tri[t, 2, 1], tri[t, 2, 2]
        det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)  # 2 x projected area, sign of n_z
        if abs(det) < 1e-300:
            continue
        sgn = 1.0 if det > 0 else -1.0
        i0 = np.searchsorted(xs, min(x0, x1, x2))
        i1 = np.searchsorted(xs, max(x0, x1, x2))
        j0 = np.searchsorted(ys, min(y0, y1, y2))
        j1 = np.searchsorted(ys, max(y0, y1, y2))
        for i in range(i0, min(i1, nx)):
            px = xs[i]
            for j in range(j0, min(j1, ny)):
                py = ys[j]
                a = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) / det
                b = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) / det
                c = 1.0 - a - b
                if a >= 0.0 and b >= 0.0 and c >= 0.0:
                    thick[i, j] += sgn * (a * z0 + b * z1 + c * z2)
                    cross[i, j] += 1


def _triangles(mesh) -> np.ndarray:
    v, f = mesh.vertices, mesh.faces
    t1 = v[f[:, [0, 1, 2]]]
    quad = f[:, 3] != f[:, 2]
    t2 = v[f[quad][:, [0, 2, 3]]]
    return np.ascontiguousarray(np.concatenate([t1, t2]))


@dataclass
class HullFootprint:
    """Hull thickness ``tau_m`` (m) and waterplane fraction ``alpha`` per grid
    cell, from the wetted surface (water frame, open at z = 0) shifted to the
    track ``offset_m``."""

    tau_m: np.ndarray
    alpha: np.ndarray


def hull_footprint(wetted_mesh, xf: np.ndarray, yf: np.ndarray, offset_m: float, k: int = SUBSAMPLES) -> HullFootprint:
    """Ray-cast the wetted surface on k x k samples per cell (faces ``xf``, ``yf``)."""
    def samples(faces):
        w = np.diff(faces)
        t = (np.arange(k) + 0.5) / k
        s = (faces[:-1, None] + w[:, None] * t[None, :]).ravel()
        return s + 1e-9 * math.sqrt(2.0) * np.max(w)  # off any panel edge through a grid line

    xs, ys = samples(xf), samples(yf)
    tri = _triangles(wetted_mesh).copy()
    tri[:, :, 1] += offset_m
    thick = np.zeros((xs.size, ys.size))
    cross = np.zeros((xs.size, ys.size), dtype=np.int64)
    _raster(tri, xs, ys, thick, cross)
    nx, ny = xf.size - 1, yf.size - 1
    tau = np.maximum(thick, 0.0).reshape(nx, k, ny, k).mean(axis=(1, 3))
    alpha = (cross % 2).astype(float).reshape(nx, k, ny, k).mean(axis=(1, 3))
    return HullFootprint(tau, alpha)


@dataclass
class ShallowWaterFlow:
    """One steady solution: cell centres ``x_m``, ``y_m`` (canal coordinates),
    potential ``phi_m2_s``, velocity ``u_m_s``, ``v_m_s``, free-surface
    elevation ``zeta_m`` (+ up; the equivalent head p/(rho g) under the
    hull), depth ``depth_m``, waterplane fraction ``alpha``, forces F1..F6
    (signs of FlowSolution.forces), Newton ``iterations`` and the largest
    local Froude number squared in a free-surface cell."""

    x_m: np.ndarray
    y_m: np.ndarray
    phi_m2_s: np.ndarray
    u_m_s: np.ndarray
    v_m_s: np.ndarray
    zeta_m: np.ndarray
    depth_m: np.ndarray
    alpha: np.ndarray
    forces: np.ndarray
    iterations: int
    max_local_froude2: float
    free_surface: bool
    meta: dict = field(default_factory=dict)


class ShallowWaterSolver:
    """Depth-averaged flow past one wetted hull in one canal section.

    ``bed_depth(y)`` gives the still-water depth h(y) (m, >= 0) across the
    section ``[y_lo, y_hi]`` (canal coordinates, + to port); ``lpp_m``,
    ``beam_m`` set the grid (:class:`ShallowWaterGrid`). The hull (the
    wetted surface, water frame) is placed at ``offset_m``."""

    def __init__(self, wetted_mesh, bed_depth, y_lo_m: float, y_hi_m: float, lpp_m: float, beam_m: float,
                 offset_m: float, grid: ShallowWaterGrid | None = None, g_m_s2: float = G_M_S2,
                 extent_m: tuple[float, float, float, float] | None = None):
        self.grid = grid or ShallowWaterGrid()
        self.g = float(g_m_s2)
        self.offset_m = float(offset_m)
        v = wetted_mesh.vertices
        # the grid follows ``extent_m`` (x0, x1, y0, y1 of the hull) when given, so that
        # every attitude of one hull shares one grid
        hx0, hx1, hy0, hy1 = extent_m or (v[:, 0].min(), v[:, 0].max(), v[:, 1].min(), v[:, 1].max())
        hx0, hx1 = float(hx0), float(hx1)
        hy0, hy1 = float(hy0) + offset_m, float(hy1) + offset_m
        dx = lpp_m / self.grid.cells_per_lpp
        dy = beam_m / self.grid.cells_per_beam
        trunc = self.grid.truncation_lpp * lpp_m
        pad_x = 2.0 * dx
        self.xf = _stretched_faces(hx0 - pad_x, hx1 + pad_x, dx, hx0 - trunc, hx1 + trunc, max(lpp_m / 4, dx))
        lo = offset_m - trunc if not math.isfinite(y_lo_m) else y_lo_m
        hi = offset_m + trunc if not math.isfinite(y_hi_m) else y_hi_m
        fine_lo, fine_hi = max(lo, hy0 - beam_m), min(hi, hy1 + beam_m)
        max_dy = max(dy, min(lpp_m / 8, (hi - lo) / 40))
        self.yf = _stretched_faces(fine_lo, fine_hi, dy, lo, hi, max_dy)
        self.x = 0.5 * (self.xf[1:] + self.xf[:-1])
        self.y = 0.5 * (self.yf[1:] + self.yf[:-1])
        self.dx = np.diff(self.xf)
        self.dy = np.diff(self.yf)
        ny = self.y.size
        # still-water depth: mean over sub-samples of each cell (sloped banks)
        k = SUBSAMPLES
        t = (np.arange(k) + 0.5) / k
        ys = (self.yf[:-1, None] + self.dy[:, None] * t[None, :]).ravel()
        self.h = np.asarray(bed_depth(ys), float).reshape(ny, k).mean(axis=1)
        self.foot = hull_footprint(wetted_mesh, self.xf, self.yf, offset_m)
        self._build_operators()

    @property
    def shape(self) -> tuple[int, int]:
        return self.x.size, self.y.size

    def _build_operators(self):
        nx, ny = self.shape
        n = nx * ny
        idx = np.arange(n).reshape(nx, ny)
        dyy = np.broadcast_to(self.dy, (nx, ny))
        dxx = np.broadcast_to(self.dx[:, None], (nx, ny))
        # interior faces: x-faces between (i, j) and (i+1, j); y-faces between (i, j) and (i, j+1)
        a_x, b_x = idx[:-1, :].ravel(), idx[1:, :].ravel()
        cx = (dyy[:-1, :] / (0.5 * (dxx[:-1, :] + dxx[1:, :]))).ravel()  # face length / centre distance
        a_y, b_y = idx[:, :-1].ravel(), idx[:, 1:].ravel()
        cy = (dxx[:, :-1] / (0.5 * (dyy[:, :-1] + dyy[:, 1:]))).ravel()
        self._fa = np.concatenate([a_x, a_y])
        self._fb = np.concatenate([b_x, b_y])
        self._fc = np.concatenate([cx, cy])
        nf = self._fa.size
        rows = np.arange(nf)
        # Grad_f: (nf x n) Phi_b - Phi_a; Avg_f: (nf x n) mean of the two cells' H
        self._grad_f = sp.csr_matrix((np.r_[np.ones(nf), -np.ones(nf)], (np.r_[rows, rows], np.r_[self._fb, self._fa])),
                                     shape=(nf, n))
        self._avg_f = sp.csr_matrix((np.full(2 * nf, 0.5), (np.r_[rows, rows], np.r_[self._fb, self._fa])),
                                    shape=(nf, n))
        # divergence: net inflow into each cell = sum over faces (+ into a, - into b) of flux
        self._div = self._grad_f.T.tocsr()
        # Dirichlet ends x = xf[0], xf[-1]: Phi = -U x there, half-cell distance
        self._end_cells = np.r_[idx[0, :], idx[-1, :]]
        self._end_c = np.r_[self.dy / (0.5 * self.dx[0]), self.dy / (0.5 * self.dx[-1])]
        self._end_x = np.r_[np.full(ny, self.xf[0]), np.full(ny, self.xf[-1])]
        # centred differences at the cells (one-sided at the edges) for velocity
        self._ddx = _diff_matrix(self.x, axis=0, other=ny)
        self._ddy = _diff_matrix(self.y, axis=1, other=nx)
        self._h_cells = np.broadcast_to(self.h[None, :], (nx, ny)).ravel()
        self._tau = self.foot.tau_m.ravel()
        self._free = 1.0 - self.foot.alpha.ravel()
        self._area = (dxx * dyy).ravel()
        self._min_depth = 1e-3 * float(np.max(self.h))

    def _set_speed(self, U: float) -> None:
        """Free-surface cells at ship speed U: off the hull and not in a bank's shallow fringe."""
        h = self._h_cells
        deep = (h >= 0.5 * float(np.max(h))) | (self.g * h * FRINGE_FROUDE2 >= U * U)
        self._active = self._free * deep

    def _depth(self, u2: np.ndarray, U: float, free_surface: bool) -> np.ndarray:
        H = self._h_cells - self._tau
        if free_surface:
            H = H + self._active * (U * U - u2) / (2.0 * self.g)
        return H

    def _velocity(self, phi):
        return self._ddx @ phi, self._ddy @ phi

    def _residual_parts(self, phi, U, free_surface):
        u, v = self._velocity(phi)
        H = np.maximum(self._depth(u * u + v * v, U, free_surface), self._min_depth)
        Hf = self._avg_f @ H
        flux = self._fc * Hf * (self._grad_f @ phi)  # from a to b
        r = self._div @ flux  # (b gets +flux, a -flux): net inflow
        end_flux = self._end_c * H[self._end_cells] * (phi[self._end_cells] + U * self._end_x)
        np.add.at(r, self._end_cells, end_flux)
        return r, u, v, H, Hf

    def _jacobian(self, phi, U, free_surface, u, v, H, Hf):
        gphi = self._grad_f @ phi
        A = self._div @ sp.diags(self._fc * Hf) @ self._grad_f
        ends = sp.csr_matrix((self._end_c * H[self._end_cells], (self._end_cells, self._end_cells)), shape=A.shape)
        J = A + ends
        if free_surface:
            # dH = -(free/g)(u du + v dv)
            C = sp.diags(-self._active * u / self.g) @ self._ddx + sp.diags(-self._active * v / self.g) @ self._ddy
            J = J + self._div @ sp.diags(self._fc * gphi) @ self._avg_f @ C
            endv = (phi[self._end_cells] + U * self._end_x) * self._end_c
            J = J + sp.csr_matrix((endv, (self._end_cells, self._end_cells)), shape=A.shape) @ C
        return J.tocsc()

    def lid_factor(self):
        """Sparse LU of the rigid-lid operator (the Jacobian without free surface)."""
        if getattr(self, "_lid_lu", None) is None:
            nx, ny = self.shape
            phi = np.zeros(nx * ny)
            _, u, v, H, Hf = self._residual_parts(phi, 0.0, False)
            self._lid_lu = spla.splu(self._jacobian(phi, 0.0, False, u, v, H, Hf), permc_spec="MMD_AT_PLUS_A")
        return self._lid_lu

    def _linear_solve(self, J, r, preconditioner):
        """J^-1 r by GMRES preconditioned with an LU of a nearby rigid-lid
        operator, then with this grid's own if that one is not near enough."""
        for lu in (preconditioner, self.lid_factor()):
            M = spla.LinearOperator(J.shape, matvec=lu.solve)
            # one BLAS thread: the Krylov vectors are short, and threads spin on each dot product
            with threadpool_limits(1, user_api="blas"):
                x, info = spla.gmres(J, r, M=M, rtol=GMRES_RTOL, atol=0.0, restart=60, maxiter=10)
            if info == 0:
                return x
            if lu is self.lid_factor():
                break
        raise ChokedFlowError(f"the linearised flow did not converge (GMRES info {info})")

    def solve(self, speed_m_s: float, free_surface: bool = True, rho_kg_m3: float = RHO_SEA_WATER_KG_M3,
              phi0: np.ndarray | None = None, preconditioner=None) -> ShallowWaterFlow:
        """Steady flow at ship speed ``speed_m_s``; raises :class:`ChokedFlowError`
        when no subcritical solution is found (at or beyond the critical speed).
        ``preconditioner``: an LU (``.solve``) of a nearby grid's rigid-lid
        operator of the same shape (default this one's, :meth:`lid_factor`)."""
        U = float(speed_m_s)
        nx, ny = self.shape
        self._set_speed(U)
        M = preconditioner if preconditioner is not None else self.lid_factor()
        if phi0 is None:
            phi = np.broadcast_to(-U * self.x[:, None], (nx, ny)).ravel().copy()
        else:
            phi = np.array(phi0, float)
        scale = U * float(np.max(self.h)) * float(np.sum(self.dy))  # the canal's flux
        it = 0
        r, u, v, H, Hf = self._residual_parts(phi, U, free_surface)
        norm = float(np.max(np.abs(r)))
        while norm > NEWTON_RTOL * scale:
            if it >= NEWTON_MAX_ITER:
                raise ChokedFlowError(f"Newton did not converge at U = {U:g} m/s (residual {norm / scale:.1e})")
            J = self._jacobian(phi, U, free_surface, u, v, H, Hf)
            step = self._linear_solve(J, r, M)
            lam = 1.0
            while True:  # backtracking on the residual
                trial = phi - lam * step
                rt, ut, vt, Ht, Hft = self._residual_parts(trial, U, free_surface)
                nt = float(np.max(np.abs(rt)))
                if nt < norm or lam < 1e-3:
                    break
                lam *= 0.5
            if not nt < norm:
                raise ChokedFlowError(f"no subcritical solution at U = {U:g} m/s (residual stalls at {nt / scale:.1e})")
            phi, r, u, v, H, Hf, norm = trial, rt, ut, vt, Ht, Hft, nt
            it += 1
        u2 = u * u + v * v
        raw_depth = self._depth(u2, U, free_surface)
        fr2 = np.where(self._active > 0.5, u2 / (self.g * np.maximum(raw_depth, self._min_depth)), 0.0)
        fmax = float(np.max(fr2))
        if free_surface and (fmax >= MAX_LOCAL_FROUDE2 or np.any((raw_depth <= self._min_depth) & (self._active > 0))):
            raise ChokedFlowError(f"the flow is locally critical at U = {U:g} m/s (|u|^2/gH up to {fmax:.2f})")
        p = 0.5 * rho_kg_m3 * (U * U - u2)
        return ShallowWaterFlow(
            x_m=self.x, y_m=self.y, phi_m2_s=phi.reshape(nx, ny), u_m_s=u.reshape(nx, ny), v_m_s=v.reshape(nx, ny),
            zeta_m=(p / (rho_kg_m3 * self.g)).reshape(nx, ny), depth_m=H.reshape(nx, ny),
            alpha=self.foot.alpha, forces=self._forces(p), iterations=it, max_local_froude2=fmax,
            free_surface=bool(free_surface),
        )

    def _forces(self, p: np.ndarray) -> np.ndarray:
        """F1..F3 (N), F4..F6 (N m) about midship on the waterline at the track."""
        nx, ny = self.shape
        dpdx, dpdy = self._ddx @ p, self._ddy @ p
        a, tau, alpha = self._area, self._tau, self.foot.alpha.ravel()
        xc = np.broadcast_to(self.x[:, None], (nx, ny)).ravel()
        yc = np.broadcast_to(self.y[None, :], (nx, ny)).ravel() - self.offset_m
        pz = alpha * p * a  # upward push on the bottom under the waterplane
        fx = -tau * dpdx * a
        fy = -tau * dpdy * a
        f1, f2, f3 = float(fx.sum()), float(fy.sum()), float(pz.sum())
        f4 = float(np.sum(yc * pz) - np.sum(0.5 * tau * tau * dpdy * a))
        f5 = float(np.sum(xc * pz))  # bow up
        f6 = float(np.sum(xc * fy - yc * fx))
        return np.array([f1, f2, f3, f4, f5, f6])


def _diff_matrix(c: np.ndarray, axis: int, other: int) -> sp.csr_matrix:
    """d/dc on the tensor grid (centred inside, one-sided at the two ends)."""
    m = c.size
    rows, cols, vals = [], [], []
    for i in range(m):
        lo, hi = max(i - 1, 0), min(i + 1, m - 1)
        w = 1.0 / (c[hi] - c[lo])
        rows += [i, i]
        cols += [hi, lo]
        vals += [w, -w]
    d1 = sp.csr_matrix((vals, (rows, cols)), shape=(m, m))
    eye = sp.identity(other, format="csr")
    return (sp.kron(d1, eye) if axis == 0 else sp.kron(eye, d1)).tocsr()
