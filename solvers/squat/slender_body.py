"""Slender-body shallow-water squat of a ship in open water or a rectangular canal.

An estimate independent of the 3-D panel method (:mod:`solvers.squat.double_body`):
the linear shallow-water slender-body theory of Tuck, written for any
sectional-area curve and any canal width by the method of images.

References
----------
* Tuck, E.O. (1966) Shallow-water flows past slender bodies. *J. Fluid
  Mech.* 26(1), 81-95: open shallow water, the far field is 2-D in the
  horizontal plane and the ship a line of sources; sinkage and trim.
* Tuck, E.O. (1967) Sinkage and trim in shallow water of finite width.
  *Schiffstechnik* 14, 92-94: the same in a rectangular canal (wall images).
* Beck, R.F., Newman, J.N. & Tuck, E.O. (1975) Hydrodynamic forces on ships
  in dredged channels. *J. Ship Res.* 19(3), 166-171: the off-centre ship,
  side force from the walls' images (Lagally / Froude-Krylov form).
* Tuck, E.O. & Taylor, P.J. (1970) Shallow water problems in ship
  hydrodynamics, 8th ONR Symp.: C_s about 1.46 for merchant hulls.
The formulas below are derived here from those statements of the theory
(the papers' own equation numbers were not available to check).

Theory: depth h, speed U, F = U/sqrt(g h), beta = sqrt(1 - F^2); the ship is a
line of 2-D sources of strength U S'(x)/h in the stretched plane X = x/beta, the
canal walls are summed as images in closed form, and the pressure on the centre
line gives F3 = int B p dx (N, up), F5 = int x B p dx (N m, bow up) and the side
force F2 (N, to port) of the wall images. ``transom="open"`` (default) lets the
flow leave the transom, ``"closed"`` closes the body over ``transom_closure_m``
(a sensitivity estimate). The derivation: docs/derivations/slender-body.md.

Validity: slender (B, T << L), shallow (h of the order of B, << L), linear
(small blockage S/(W h), keel clearance not small compared with T so that
the inner flow is not choked: the theory knows nothing of the flow under
the keel), subcritical F < ~0.7 (:data:`solvers.squat.squat.MAX_DEPTH_FROUDE`;
beta -> 0 at F = 1). Nonlinear blockage (the return flow through the
reduced section W h - S) is absent: it adds a relative O(S/(W h)) to
the canal's effect.

Units SI; ship frame x forward from midship; offsets of the ship's centre
line from the canal centre line, positive to port (as :mod:`solvers.squat.squat`);
sinkage positive down, trim positive by the head.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import vectorize

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError, require_finite, require_positive_finite
from ..hull.clip import chain_segments, plane_section
from ..hull.hydrostatics import clip_at_waterline
from .green import _ln_ratio, _ln_sinh2
from .squat import checked_depth_froude, sinkage_trim

MAX_STATIONS = 5000  # stations of a sectional-area curve (work ~ stations^2)
GAUSS_POINTS = 4  # Gauss-Legendre points per station interval for the smooth parts
TRANSOM_MODES = ("open", "closed")


@vectorize(["float64(float64, float64)"], cache=True)
def _ln_sinh2_v(a, b):
    """ln(sinh^2 a + sin^2 b) = 2 ln|sinh(a + ib)| elementwise (green._ln_sinh2)."""
    return _ln_sinh2(a, b)


@vectorize(["float64(float64)"], cache=True)
def _ln_sinhc2_v(a):
    """ln(sinh^2 a / a^2) elementwise, smooth through 0 (green._ln_ratio)."""
    return _ln_ratio(a, 0.0)


@dataclass(frozen=True)
class SectionalCurves:
    """Immersed sectional area S(x) (m^2) and waterline breadth B(x) (m) at
    stations ``x_m`` (m, ship frame, strictly increasing), both taken
    piecewise linear between stations and zero outside [x_m[0], x_m[-1]]
    (so a nonzero end value is a jump: a transom, see ``transom``)."""

    x_m: np.ndarray
    area_m2: np.ndarray
    beam_m: np.ndarray
    lpp_m: float

    def __post_init__(self):
        x = np.asarray(self.x_m, float)
        s = np.asarray(self.area_m2, float)
        b = np.asarray(self.beam_m, float)
        if x.ndim != 1 or len(x) < 3 or s.shape != x.shape or b.shape != x.shape:
            raise InputError("curves", "x_m, area_m2 and beam_m must be 1-D arrays of the same length >= 3")
        if len(x) > MAX_STATIONS:
            raise InputError("curves.x_m", f"at most {MAX_STATIONS} stations, got {len(x)}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(s)) and np.all(np.isfinite(b))):
            raise InputError("curves", "must be finite")
        if np.any(np.diff(x) <= 0):
            raise InputError("curves.x_m", "must be strictly increasing")
        if np.any(s < 0) or np.any(b < 0):
            raise InputError("curves", "area_m2 and beam_m must be >= 0")
        require_positive_finite("curves.lpp_m", self.lpp_m)
        object.__setattr__(self, "x_m", x)
        object.__setattr__(self, "area_m2", s)
        object.__setattr__(self, "beam_m", b)

    @property
    def volume_m3(self) -> float:
        return float(np.trapezoid(self.area_m2, self.x_m))

    @property
    def waterplane_area_m2(self) -> float:
        return float(np.trapezoid(self.beam_m, self.x_m))

    @property
    def sf_m3(self) -> float:
        """int x B dx about midship, exact for piecewise-linear B."""
        return float(_poly_lin_integral(self.x_m, self.beam_m, 1))

    @property
    def if_m4(self) -> float:
        """int x^2 B dx about midship, exact for piecewise-linear B."""
        return float(_poly_lin_integral(self.x_m, self.beam_m, 2))

    def closed_transom(self, closure_m: float) -> SectionalCurves:
        """The curves with the aft end closed linearly to S = B = 0 over
        ``closure_m`` behind the first station (no change if already 0)."""
        closure_m = require_positive_finite("transom_closure_m", closure_m)
        if self.area_m2[0] == 0.0 and self.beam_m[0] == 0.0:
            return self
        return SectionalCurves(np.concatenate([[self.x_m[0] - closure_m], self.x_m]),
                               np.concatenate([[0.0], self.area_m2]), np.concatenate([[0.0], self.beam_m]),
                               self.lpp_m)


def _poly_lin_integral(x, f, power):
    """int x^power f(x) dx for f piecewise linear on nodes x (exact)."""
    x0, x1 = x[:-1], x[1:]
    f0, f1 = f[:-1], f[1:]
    m = (f1 - f0) / (x1 - x0)
    c = f0 - m * x0  # f = c + m x on each interval
    p = power
    return np.sum(c * (x1 ** (p + 1) - x0 ** (p + 1)) / (p + 1) + m * (x1 ** (p + 2) - x0 ** (p + 2)) / (p + 2))


def sectional_curves(hull_mesh, draft_m: float, lpp_m: float, n_stations: int = 400) -> SectionalCurves:
    """S(x) and B(x) of a closed, outward-oriented hull mesh (ship frame, z
    up from the keel) floating upright at even keel at ``draft_m``, by
    cutting the wetted part with ``n_stations`` planes x = const (cosine
    spacing, denser at the ends, first and last a 1e-6 L inside the ends).

    Each section chain is closed along the waterline (exact: the lid is
    flat); B(x) is the breadth spanned by the chains' waterline ends.
    A submerged loop (bulb ahead of the stem) adds area but no breadth."""
    draft_m = require_positive_finite("draft_m", draft_m)
    lpp_m = require_positive_finite("lpp_m", lpp_m)
    if not isinstance(n_stations, (int, np.integer)) or not 3 <= n_stations <= MAX_STATIONS:
        raise InputError("n_stations", f"must be an integer in [3, {MAX_STATIONS}], got {n_stations!r}")
    wet = clip_at_waterline(hull_mesh, draft_m).mesh
    v = wet.vertices
    if wet.n_panels == 0 or v[:, 2].min() >= 0.0:
        raise InputError("draft_m", f"the hull is not immersed at draft {draft_m:g} m")
    used = np.unique(wet.faces)
    xmin, xmax = float(v[used, 0].min()), float(v[used, 0].max())
    eps = 1e-6 * (xmax - xmin)
    t = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n_stations)))
    x = xmin + eps + (xmax - xmin - 2 * eps) * t
    area = np.zeros(n_stations)
    beam = np.zeros(n_stations)
    tol = 1e-9 * lpp_m
    for i, xi in enumerate(x):
        pts, seg = plane_section(v, wet.faces, v[:, 0] - xi)
        if len(seg) == 0:
            continue
        for ch in chain_segments(seg, pts):
            if len(ch) < 2:
                continue
            y, z = ch[:, 1], ch[:, 2]
            area[i] += 0.5 * abs(float(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z)))
            if abs(z[0]) <= tol and abs(z[-1]) <= tol:
                beam[i] += abs(float(y[-1] - y[0]))
    return SectionalCurves(x, area, beam, lpp_m)


# --------------------------------------------------------------------------------------
# exact integrals of (a0 + a1 t + a2 t^2) ln|t|
# --------------------------------------------------------------------------------------
def _xlogx_antiderivatives(t):
    """Antiderivatives of ln|t|, t ln|t|, t^2 ln|t| (0 at t = 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        lt = np.where(t == 0.0, 0.0, np.log(np.abs(np.where(t == 0.0, 1.0, t))))
    return t * lt - t, 0.5 * t * t * lt - 0.25 * t * t, t ** 3 * lt / 3.0 - t ** 3 / 9.0


def _weighted_log_integrals(x, f, nodes, weight_x: bool):
    """For each node c: int w(x) ln|x - c| dx over [x0, x_n], w = f or x f,
    f piecewise linear on ``x`` (exact). Returns (len(nodes),)."""
    p, q = x[:-1][None, :], x[1:][None, :]
    f0, f1 = f[:-1][None, :], f[1:][None, :]
    m = (f1 - f0) / (q - p)
    c = nodes[:, None]
    A = f0 + m * (c - p)  # f = A + m t, t = x - c
    if weight_x:  # x f = (c + t)(A + m t)
        a0, a1, a2 = c * A, A + c * m, m
    else:
        a0, a1, a2 = A, m, 0.0 * m
    I1, J1, K1 = _xlogx_antiderivatives(q - c)
    I0, J0, K0 = _xlogx_antiderivatives(p - c)
    return np.sum(a0 * (I1 - I0) + a1 * (J1 - J0) + a2 * (K1 - K0), axis=1)


def _gauss(x, n=GAUSS_POINTS):
    """Gauss-Legendre points and weights on every interval of ``x``."""
    g, w = np.polynomial.legendre.leggauss(n)
    mid, half = 0.5 * (x[1:] + x[:-1]), 0.5 * (x[1:] - x[:-1])
    return (mid[:, None] + half[:, None] * g[None, :]).ravel(), (half[:, None] * w[None, :]).ravel()


def _slope_jumps(x, s):
    """Nodes and the jumps of dS/dx at them for S piecewise linear on x and
    zero outside (end nodes carry the end slopes; sum of jumps 0)."""
    slope = np.diff(s) / np.diff(x)
    ds = np.diff(np.concatenate([[0.0], slope, [0.0]]))
    return x, ds


# --------------------------------------------------------------------------------------
# forces
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SlenderBodyForces:
    """Forces at one speed and offset (signs of :mod:`solvers.squat.squat`):
    ``F3_N`` up, ``F5_Nm`` bow up, ``F2_N`` to port; ``F3_walls_N`` and
    ``F5_walls_Nm`` the walls' share (canal minus open water)."""

    offset_m: float
    speed_m_s: float
    depth_froude: float
    F2_N: float
    F3_N: float
    F5_Nm: float
    F3_walls_N: float
    F5_walls_Nm: float


def _check_flow(depth_m, width_m, offset_m, speed_m_s, curves, g):
    h = require_positive_finite("depth_m", depth_m)
    W = require_positive_finite("width_m", width_m, allow_inf=True)
    y0 = require_finite("offset_m", offset_m)
    U = require_positive_finite("speed_m_s", speed_m_s)
    fr = checked_depth_froude(U, h, g, "speed_m_s", "linear shallow-water theory")
    if math.isfinite(W):
        half_b = 0.5 * float(np.max(curves.beam_m))
        if abs(y0) + half_b >= 0.5 * W:
            raise InputError("offset_m", f"|offset| + B/2 = {abs(y0) + half_b:g} m must be "
                                         f"less than W/2 = {0.5 * W:g} m")
    return h, W, y0, U, fr


def slender_body_forces(curves: SectionalCurves, depth_m: float, width_m: float = math.inf, offset_m: float = 0.0,
                        speed_m_s: float = 1.0, *, transom: str = "open", transom_closure_m: float | None = None,
                        rho_kg_m3: float = RHO_SEA_WATER_KG_M3, g_m_s2: float = G_M_S2) -> SlenderBodyForces:
    """Tuck's linear shallow-water slender-body forces (module docstring) on
    a ship with ``curves`` in water of ``depth_m`` (m), in a rectangular
    canal of ``width_m`` (m; ``math.inf`` for open water) with its centre
    line ``offset_m`` (m, + to port) from the canal's, at ``speed_m_s``.

    ``transom``: "open" (default) or "closed" (then ``transom_closure_m``,
    the closing length behind the aft station, m, is required)."""
    if transom not in TRANSOM_MODES:
        raise InputError("transom", f"must be one of {', '.join(TRANSOM_MODES)}, got {transom!r}")
    if transom == "closed":
        if transom_closure_m is None:
            raise InputError("transom_closure_m", "is required with transom='closed'")
        curves = curves.closed_transom(transom_closure_m)
    h, W, y0, U, fr = _check_flow(depth_m, width_m, offset_m, speed_m_s, curves, g_m_s2)
    beta = math.sqrt(1.0 - fr * fr)
    x, S, B = curves.x_m, curves.area_m2, curves.beam_m
    nodes, ds = _slope_jumps(x, S)
    # pressure p(x) = C * sum_i ds_i G_i(x);  C = -rho U^2 / (2 pi h beta)
    C = -rho_kg_m3 * U * U / (2.0 * math.pi * h * beta)
    # own line, singular part ln|x - xi| (ln beta drops: sum ds = 0), exactly
    f3 = C * float(ds @ _weighted_log_integrals(x, B, nodes, False))
    f5 = C * float(ds @ _weighted_log_integrals(x, B, nodes, True))
    f2 = 0.0
    f3w = f5w = 0.0
    if math.isfinite(W):
        k = math.pi / (2.0 * W)
        xg, wg = _gauss(x)
        bg = np.interp(xg, x, B)
        sg = np.interp(xg, x, S)
        a = k * (xg[:, None] - nodes[None, :]) / beta  # (n_gauss, n_nodes)
        # direct family minus the open-water log: 0.5 ln(sinh^2 a / a^2) (+ ln k, drops)
        g_dir = 0.5 * _ln_sinhc2_v(a) @ ds
        # mirrored family at eta = 2 y0 - W (canal coordinates)
        b = k * (2.0 * y0 - W)
        g_mir = 0.5 * _ln_sinh2_v(a, np.full_like(a, b)) @ ds
        pw = C * (g_dir + g_mir)  # the walls' pressure on the ship's line
        f3w = float(np.sum(wg * bg * pw))
        f5w = float(np.sum(wg * xg * bg * pw))
        # d/dy of ln|sinh(a + i b)| with db/dy = k: k sin 2b / (cosh 2a - cos 2b), overflow-safe
        e = np.exp(-2.0 * np.abs(a))
        dg = (k * 2.0 * math.sin(2.0 * b) * e / (1.0 + e * e - 2.0 * math.cos(2.0 * b) * e)) @ ds
        dpdy = C * dg
        f2 = float(-np.sum(wg * sg * dpdy))
        f3 += f3w
        f5 += f5w
    return SlenderBodyForces(offset_m=y0, speed_m_s=U, depth_froude=fr, F2_N=f2, F3_N=f3, F5_Nm=f5,
                             F3_walls_N=f3w, F5_walls_Nm=f5w)


@dataclass(frozen=True)
class SlenderBodySquat:
    """Midship sinkage ``sinkage_m`` (down) and ``trim_rad`` (by the head)
    from :class:`SlenderBodyForces` with the curves' own waterplane;
    ``sinkage_coefficient`` C_s = s L^2 sqrt(1 - F^2)/(V F^2) (L = Lpp,
    V = int S dx; Tuck's open-water C_s when the water is open)."""

    forces: SlenderBodyForces
    sinkage_m: float
    trim_rad: float
    sinkage_coefficient: float


def slender_body_squat(curves: SectionalCurves, depth_m: float, width_m: float = math.inf, offset_m: float = 0.0,
                       speed_m_s: float = 1.0, *, transom: str = "open", transom_closure_m: float | None = None,
                       rho_kg_m3: float = RHO_SEA_WATER_KG_M3, g_m_s2: float = G_M_S2) -> SlenderBodySquat:
    """Sinkage and trim from :func:`slender_body_forces` (same arguments),
    rho g (A_w s + S_f t) = -F3, rho g (S_f s + I_f t) = -F5, with the
    waterplane of the (unclosed) curves."""
    f = slender_body_forces(curves, depth_m, width_m, offset_m, speed_m_s, transom=transom,
                            transom_closure_m=transom_closure_m, rho_kg_m3=rho_kg_m3, g_m_s2=g_m_s2)
    s, t = sinkage_trim(f.F3_N, f.F5_Nm, curves.waterplane_area_m2, curves.sf_m3, curves.if_m4, rho_kg_m3, g_m_s2)
    fr2 = f.depth_froude ** 2
    cs = s * curves.lpp_m ** 2 * math.sqrt(1.0 - fr2) / (curves.volume_m3 * fr2)
    return SlenderBodySquat(forces=f, sinkage_m=s, trim_rad=t, sinkage_coefficient=cs)


def one_dimensional_canal_force_n(curves: SectionalCurves, depth_m: float, width_m: float, speed_m_s: float = 1.0,
                                  rho_kg_m3: float = RHO_SEA_WATER_KG_M3, g_m_s2: float = G_M_S2) -> float:
    """F3 (N, up) of the narrow-canal limit W << L of the same linear theory:
    the return flow u = U S(x)/(W h beta^2) uniform across the canal,
    p = -rho U u, F3 = int B p dx (Tuck 1967's one-dimensional limit)."""
    h = require_positive_finite("depth_m", depth_m)
    W = require_positive_finite("width_m", width_m)
    U = require_positive_finite("speed_m_s", speed_m_s)
    checked_depth_froude(U, h, g_m_s2, "speed_m_s", "linear shallow-water theory")
    b2 = 1.0 - U * U / (g_m_s2 * h)
    xg, wg = _gauss(curves.x_m)
    sb = np.interp(xg, curves.x_m, curves.area_m2) * np.interp(xg, curves.x_m, curves.beam_m)
    return float(-rho_kg_m3 * U * U / (W * h * b2) * np.sum(wg * sb))
