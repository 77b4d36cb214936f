"""Parametric container-ship hull designed from its sectional area curve and
design waterline.

Use::

    from solvers.hull.parametric.container import build, design
    hull = build({"lpp_m": 364.9, "beam_m": 57.0, "draft_m": 17.0, "depth_m": 30.0,
                  "block_coefficient": 0.687, "waterplane_coefficient": 0.8126,
                  "midship_coefficient": 0.984,
                  "lcb_m": -5.65, "lcf_m": -16.44, "if_m4": 1.38e8})
    hull.meta["coefficients"]        # targets, design-curve and mesh values
    d = design(params)               # the exact curves: d.sectional_area_m2(x_m) ...

Frame and units (docs/conventions.md): ship frame, x forward from midship
(Lpp/2), y to port, z up from the keel; metres. ``lcb_m`` / ``lcf_m`` are x of
the centre of buoyancy / flotation (negative = aft of midship); ``if_m4`` is
the waterplane second moment int x^2 dA about midship (not about the LCF).

Inputs (the parameter table), the method (curves, fit, sections, bulb and
stem fillet, mesh) and the assumptions and limits: docs/hulls-container.md.
Bad input raises ``InputError("hull.<key>", rule)``; more than 200,000 panels
raise LimitError. Bulb defaults from Kracht (1978).
"""
from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq, least_squares, minimize
from scipy.special import betainc, gammaln

from ...errors import InputError, LimitError, require_finite, require_positive_finite
from ...validate import integer, known_keys, number
from ..geometry import HullGeometry
from ..mesh import Mesh

FIELD = "hull"

#: Exponent ranges of the section families: superellipse (fuller than an
#: ellipse) and wineglass (finer, hollow at the keel).
N_MAX = 60.0
P_MAX = 200.0
C_ELLIPSE = math.pi / 4
#: Smooth-maximum exponent that joins the main section and the bulb ellipse.
UNION_EXPONENT = 8.0
#: Slope of the stem fillet's profile at the DWL over its slope where it leaves
#: the bulb ellipse (1: a straight raked forefoot; 0 would meet the DWL
#: vertically, which a station-structured panelling cannot resolve).
STEM_RAKE_RATIO = 1.0
#: Stations of the hull mesh on the bulb nose ahead of the FP.
NOSE_STATIONS = 16
#: Forebody sections fuller than this (area / (2 b (T - z_k))) take the rest of
#: their area from the bulb ellipse, the superellipse staying at this fullness.
BULB_CAP_COEFFICIENT = 0.92
#: ... but only within this fraction of Lpp aft of the FP.
BULB_MAX_EXTENT_RATIO = 0.2
#: Fullest section the DWL fit allows under it (superellipse n about 13).
SECTION_COEFFICIENT_MAX = 0.99
#: Weight of the targets against the shape regularisation in the curve fit.
TARGET_WEIGHT = 1e4
#: Relative accuracy the fit must reach (LCB, LCF: fraction of Lpp).
FIT_TOLERANCE = 1e-4
#: Largest mesh the generator makes.
MAX_PANELS = 200_000

BULB_DEFAULTS = {"length_ratio": 0.025, "area_ratio": 0.08, "height_ratio": 0.7}
TRANSOM_DEFAULTS = {"immersion_ratio": 0.08, "width_ratio": 0.4, "section_coefficient": 0.9,
                    "keel_rise_ratio": 0.25}
MESH_DEFAULTS = {"n_stations": 120, "n_girth": 40, "n_topside": 10, "n_deck": 8}
# nominal (alpha, beta) of the runs, the regularisation target of the fit
SAC_NOMINAL = (2.0, 1.5)
DWL_NOMINAL = (2.0, 1.0)

#: input key -> internal name of the three form coefficients (same keys as the
#: other parametric families)
COEFFICIENT_KEYS = {"block_coefficient": "cb", "waterplane_coefficient": "cwp", "midship_coefficient": "cm"}

_KNOWN = {"lpp_m", "beam_m", "draft_m", "depth_m", *COEFFICIENT_KEYS, "lcb_m", "lcf_m", "if_m4",
          "bulb", "transom", "flare_ratio", "name", *MESH_DEFAULTS}


# --------------------------------------------------------------------------- curves
def _beta_moment(alpha: float, beta: float, k: int) -> float:
    """E[s^k] of the Beta(alpha, beta) distribution."""
    r = 1.0
    for i in range(k):
        r *= (alpha + i) / (alpha + beta + i)
    return r


@dataclass(frozen=True)
class Run:
    """One end of a curve: ``1 - (1 - end) I_s(alpha, beta)`` over ``length``
    (fraction of Lpp), s = 0 at the shoulder, 1 at the end."""

    length: float
    end: float
    alpha: float
    beta: float

    def value(self, s):
        return 1.0 - (1.0 - self.end) * betainc(self.alpha, self.beta, np.clip(s, 0.0, 1.0))

    def moments(self, u0: float, du: float) -> np.ndarray:
        """int u^k f du, k = 0, 1, 2, for u = u0 + du s, s in [0, 1]."""
        q = 1.0 - self.end
        g = [1.0 / (k + 1) - q * (1.0 - _beta_moment(self.alpha, self.beta, k + 1)) / (k + 1)
             for k in range(3)]
        ell = abs(du)
        return ell * np.array([g[0],
                               u0 * g[0] + du * g[1],
                               u0 * u0 * g[0] + 2 * u0 * du * g[1] + du * du * g[2]])


@dataclass(frozen=True, eq=False)
class NoseShape:
    """The part of a curve ahead of the FP: f = end * nu(t), t = (u - 1)/length
    in [0, 1], nu(0) = 1, nu(1) = 0; ``nu`` tabulated at ``t`` (piecewise
    linear) and its moments int t^k nu dt (k = 0, 1, 2) exact for that
    interpolant, so that the curve's moments are exactly its integrals."""

    length: float  # fraction of Lpp
    t: np.ndarray
    nu: np.ndarray
    moments: np.ndarray = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "moments", _piecewise_linear_moments(self.t, self.nu))


def _piecewise_linear_moments(t: np.ndarray, f: np.ndarray) -> np.ndarray:
    """int t^k f dt, k = 0, 1, 2, of the piecewise-linear interpolant of (t, f)."""
    a, b = t[:-1], t[1:]
    fa, fb = f[:-1], f[1:]
    h = b - a
    out = []
    for k in range(3):
        # int over [a, b] of t^k (fa (b - t) + fb (t - a)) / h
        ik1 = (b ** (k + 1) - a ** (k + 1)) / (k + 1)
        ik2 = (b ** (k + 2) - a ** (k + 2)) / (k + 2)
        out.append(float(np.sum((fa * (b * ik1 - ik2) + fb * (ik2 - a * ik1)) / h)))
    return np.array(out)


@dataclass(frozen=True)
class EndedCurve:
    """f(u), u = x/Lpp + 1/2: aft run, flat 1, fore run, optional nose ahead of u = 1."""

    aft: Run
    fore: Run
    nose: NoseShape | None = None

    @property
    def u_aft(self) -> float:
        return self.aft.length

    @property
    def u_fore(self) -> float:
        return 1.0 - self.fore.length

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        f = np.ones_like(u)
        m = u < self.u_aft
        f[m] = self.aft.value(1.0 - u[m] / self.aft.length)
        m = u > self.u_fore
        f[m] = self.fore.value(np.where(u[m] >= 1.0, 1.0, (u[m] - self.u_fore) / self.fore.length))
        m = u > 1.0
        if self.nose is not None:
            t = np.clip((u[m] - 1.0) / self.nose.length, 0.0, 1.0)
            f[m] = self.fore.end * np.interp(t, self.nose.t, self.nose.nu)
        else:
            f[m] = 0.0
        f[u < 0] = 0.0
        return f

    def moments(self) -> np.ndarray:
        """int u^k f(u) du over the whole curve, k = 0, 1, 2."""
        ua, uf = self.u_aft, self.u_fore
        m = self.aft.moments(ua, -ua) + self.fore.moments(uf, 1.0 - uf)
        m = m + np.array([uf - ua, (uf**2 - ua**2) / 2, (uf**3 - ua**3) / 3])
        if self.nose is not None:  # u = 1 + lam t
            lam, e = self.nose.length, self.fore.end
            n0, n1, n2 = self.nose.moments
            m = m + lam * e * np.array([n0, n0 + lam * n1, n0 + 2 * lam * n1 + lam * lam * n2])
        return m


def _curve(p, ends, nose=None) -> EndedCurve:
    la, lf, aa, af, ba, bf = p
    return EndedCurve(Run(la, ends[0], aa, ba), Run(lf, ends[1], af, bf), nose)


def _measures(c: EndedCurve) -> dict:
    m0, m1, m2 = c.moments()
    return {"m0": m0, "xc": m1 / m0 - 0.5, "i2": m2 - m1 + m0 / 4}


def _scales(targets: dict) -> dict:
    return {k: (abs(v) if k != "xc" else 1.0) for k, v in targets.items()}


_SHAPE_BOUNDS = ([0.05, 0.05, 1.0, 1.0, 0.6, 0.6], [0.5, 0.5, 6.0, 6.0, 4.0, 4.0])


def _solve_shape(targets: dict, ends, nominal, nose, floor=None):
    """Fit the six shape parameters (run lengths, alphas, betas); returns
    (curve, missed target keys).

    First SLSQP: minimise the squared relative deviation of (alpha, beta)
    from ``nominal`` subject to the targets as equality constraints (and
    the curve >= f_min at the points u of ``floor`` = (u, f_min)); fast and
    exact. If that misses, weighted least squares (targets x TARGET_WEIGHT,
    the floor as a penalty), whose compromise is what an error reports."""
    a0, b0 = nominal
    scale = _scales(targets)
    starts = ([0.3, 0.35, a0, a0, b0, b0], [0.2, 0.3, a0, a0, b0, b0], [0.45, 0.45, a0, a0, b0, b0])

    def misses(p):
        got = _measures(_curve(p, ends, nose))
        return [k for k, v in targets.items() if abs(got[k] - v) / scale[k] > FIT_TOLERANCE]

    def floor_ok(p):
        return floor is None or np.all(_curve(p, ends, nose)(floor[0]) >= floor[1] - FIT_TOLERANCE)

    def deviation(p):
        return float(((p[2] - a0) / a0) ** 2 + ((p[3] - a0) / a0) ** 2 + ((p[4] - b0) / b0) ** 2
                     + ((p[5] - b0) / b0) ** 2)

    def equalities(p):
        got = _measures(_curve(p, ends, nose))
        return np.array([(got[k] - v) / scale[k] for k, v in targets.items()])

    cons = [{"type": "eq", "fun": equalities}]
    if floor is not None:
        cons.append({"type": "ineq", "fun": lambda p: _curve(p, ends, nose)(floor[0]) - floor[1]})
    bounds = list(zip(*_SHAPE_BOUNDS, strict=True))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for start in starts:
            sol = minimize(deviation, start, method="SLSQP", bounds=bounds, constraints=cons,
                           options={"ftol": 1e-14, "maxiter": 60})  # successes take 10-30
            x = np.clip(sol.x, *_SHAPE_BOUNDS)
            if not misses(x) and floor_ok(x):
                return _curve(x, ends, nose), []

    def residuals(p):
        c = _curve(p, ends, nose)
        r = TARGET_WEIGHT * equalities(p)
        r = np.concatenate([r, [(p[2] - a0) / a0, (p[3] - a0) / a0, (p[4] - b0) / b0, (p[5] - b0) / b0]])
        if floor is not None:
            r = np.concatenate([r, TARGET_WEIGHT * np.maximum(floor[1] - c(floor[0]), 0.0)])
        return r

    best, bad = None, list(targets)
    for start in starts:
        sol = least_squares(residuals, start, bounds=_SHAPE_BOUNDS, xtol=1e-12, ftol=1e-12, gtol=1e-12,
                            max_nfev=400)
        if best is None or sol.cost < best.cost:
            best = sol
        bad = misses(best.x)
        if not bad and floor_ok(best.x):
            break
    if not bad and not floor_ok(best.x):
        bad = ["floor"]
    return _curve(best.x, ends, nose), bad


def _fit(targets: dict, ends, nominal, nose, fields: dict, floor=None) -> EndedCurve:
    """Fit a curve's run lengths and (alpha, beta) to ``targets`` (keys among
    ``m0`` = int f du, ``xc`` = centroid u - 1/2, ``i2`` = int (u - 1/2)^2 f du).
    When the family cannot meet them all, the input blamed is the last one in
    the order m0, xc, i2 without which the rest can be met."""
    curve, bad = _solve_shape(targets, ends, nominal, nose, floor)
    if not bad:
        return curve
    order = [k for k in ("m0", "xc", "i2") if k in targets]
    if floor is not None:
        free, bad_free = _solve_shape(targets, ends, nominal, nose)
        if not bad_free:  # the targets alone are reachable: the floor (the SAC) is the conflict
            gap = floor[1] - free(floor[0])
            x = (floor[0][int(np.argmax(gap))] - 0.5)
            raise InputError(FIELD, "the waterline that meets " + ", ".join(fields[k][1] for k in order)
                             + " is too narrow for the sectional areas of block_coefficient and lcb_m "
                             f"(worst at x = {x:.4f} Lpp from midship): the SAC and DWL do not fit each "
                             "other; bring lcb_m and lcf_m (or the coefficients) into a usual relation")
    culprit = order[0]
    for n_keep in range(len(order) - 1, 0, -1):
        sub = {k: targets[k] for k in order[:n_keep]}
        if not _solve_shape(sub, ends, nominal, nose)[1]:
            culprit = order[n_keep]
            break
    got = _measures(curve)
    field_, name, unscale = fields[culprit]
    given = ", ".join(fields[k][1] for k in order if k != culprit)
    raise InputError(field_, f"{name} = {unscale(targets[culprit]):.6g} cannot be reached by the container-ship "
                     f"curve family together with {given} (closest {unscale(got[culprit]):.6g})")


# --------------------------------------------------------------------------- sections
def _section_coefficient(n):
    """Area of the unit superellipse quadrant, Gamma(1+1/n)^2 / Gamma(1+2/n)."""
    n = np.asarray(n, dtype=float)
    return np.exp(2.0 * gammaln(1.0 + 1.0 / n) - gammaln(1.0 + 2.0 / n))


def _wineglass_coefficient(p):
    """Area of the unit wineglass quadrant Y = (1 - H^2)^p: sqrt(pi)/2 Gamma(p+1)/Gamma(p+3/2)."""
    p = np.asarray(p, dtype=float)
    return 0.5 * math.sqrt(math.pi) * np.exp(gammaln(p + 1.0) - gammaln(p + 1.5))


def _bisect_log(fun, c, lo: float, hi: float, increasing: bool):
    """Vectorised bisection in log of the parameter for fun(parameter) = c."""
    c = np.asarray(c, dtype=float)
    a = np.full(c.shape, math.log(lo))
    b = np.full(c.shape, math.log(hi))
    for _ in range(60):
        mid = 0.5 * (a + b)
        below = (fun(np.exp(mid)) < c) == increasing
        a = np.where(below, mid, a)
        b = np.where(below, b, mid)
    return np.exp(0.5 * (a + b))


def _n_for_coefficient(c):
    """Superellipse exponent n in [2, N_MAX] with quadrant area ``c`` (>= pi/4)."""
    return _bisect_log(_section_coefficient, c, 2.0, N_MAX, True)


def _shape_for_coefficient(c):
    """Section shape for quadrant areas ``c``: (n, p) with the superellipse
    exponent n where c >= pi/4 and the wineglass exponent p below (NaN elsewhere)."""
    c = np.asarray(c, dtype=float)
    full = c >= C_ELLIPSE
    n = np.full(c.shape, np.nan)
    p = np.full(c.shape, np.nan)
    n[full] = _n_for_coefficient(c[full])
    p[~full] = _bisect_log(_wineglass_coefficient, c[~full], 0.5, P_MAX, False)
    return n, p


def _unit_section(n: float, p: float, m: int):
    """Dense points (Y, H), H = 1 - eta, from the keel (0, 1) to the waterline (1, 0)
    of the superellipse Y^n + H^n = 1 (n given; sampled as H(Y) and Y(H) branches
    meeting on Y = H) or of the wineglass Y = (1 - H^2)^p (p given; clustered at
    the keel)."""
    if not math.isnan(n):
        c = 2.0 ** (-1.0 / n)
        y1 = np.linspace(0.0, c, m)
        h1 = (1.0 - y1**n) ** (1.0 / n)
        h2 = np.linspace(c, 0.0, m)[1:]
        y2 = (1.0 - h2**n) ** (1.0 / n)
        return np.concatenate([y1, y2]), np.concatenate([h1, h2])
    eta = np.linspace(0.0, 1.0, 2 * m - 1) ** 2
    h = 1.0 - eta
    return (1.0 - h * h) ** p, h


def _smooth_max(a, b):
    k = UNION_EXPONENT
    return (a**k + b**k) ** (1.0 / k)


def _resample(y, z, n_points: int):
    """n_points along the polyline (y, z), evenly spaced in arc length."""
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    if s[-1] <= 0:
        return np.full(n_points, y[0]), np.full(n_points, z[0])
    t = np.linspace(0.0, s[-1], n_points)
    return np.interp(t, s, y), np.interp(t, s, z)


def _half_area(y, z) -> float:
    """int y dz along a polyline from keel to waterline (half-section area)."""
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(z)))


# --------------------------------------------------------------------------- design
@dataclass(frozen=True)
class Bulb:
    """Bulb body in zeta = (z - zc)/rz (keel at zeta = -1, DWL at
    ``zeta_top``): half-breadth ry q(zeta) at the FP and
    ry sqrt(q(zeta)^2 - t^2) at t = (x - FP)/length ahead of it, with the
    profile function q (the bulb's forward extent at that height over its
    length) the ellipse sqrt(1 - zeta^2) up to ``zeta_fillet`` and above it
    the stem fillet, a parabola q_f + m d + c d^2 (d = zeta - zeta_fillet)
    with the ellipse's slope m at the start (C1) and STEM_RAKE_RATIO m at
    the DWL, where q = 0: the bulb fairs into the stem without a notch."""

    length_m: float
    area_ratio: float
    height_ratio: float
    area_m2: float  # A_BT, both sides (the whole FP section)
    ry_m: float  # half-breadth scale at the FP
    rz_m: float  # half-height of the elliptic part
    zc_m: float  # centre height above the keel
    zeta_top: float  # DWL
    zeta_fillet: float  # where the fillet leaves the ellipse
    q_fillet: float  # q there, sqrt(1 - zeta_fillet^2)

    def _fillet(self):
        """(start, length, q there, slope there, curvature term) of the fillet
        q = q_f + m d + c d^2, d = zeta - zeta_fillet."""
        z1, q1 = self.zeta_fillet, self.q_fillet
        h = self.zeta_top - z1
        m = -z1 / q1  # the ellipse's slope at the start
        return z1, h, q1, m, m * (STEM_RAKE_RATIO - 1.0) / (2.0 * h)

    def q(self, zeta):
        """Profile function q(zeta) (0 outside [-1, zeta_top])."""
        zeta = np.asarray(zeta, dtype=float)
        q = np.zeros_like(zeta)
        z1, h, q1, m, c = self._fillet()
        ell = (zeta >= -1.0) & (zeta <= z1)
        q[ell] = np.sqrt(np.maximum(1.0 - zeta[ell] ** 2, 0.0))
        fil = (zeta > z1) & (zeta < self.zeta_top)
        d = zeta[fil] - z1
        q[fil] = np.maximum(q1 + m * d + c * d * d, 0.0)
        return q

    def zeta_range(self, t):
        """(lowest, highest) zeta with q(zeta) >= t, for 0 <= t <= 1."""
        t = np.asarray(t, dtype=float)
        z1, h, q1, m, c = self._fillet()
        lo = -np.sqrt(np.maximum(1.0 - t * t, 0.0))
        r = q1 - np.minimum(t, q1)  # c d^2 + m d + r = 0, smaller root
        if abs(c) > 1e-12:
            d = (-m - np.sqrt(np.maximum(m * m - 4.0 * c * r, 0.0))) / (2.0 * c)
        else:
            d = -r / m
        hi = np.where(t >= q1, np.sqrt(np.maximum(1.0 - t * t, 0.0)), z1 + np.minimum(d, h))
        return lo, hi

    def nose_section(self, t: float, n_points: int, m_dense: int = 400):
        """Half-section (y, z) of the bulb at t = (x - FP)/length, keel side to
        top, ``n_points`` evenly spaced in arc length (one point at the tip)."""
        lo, hi = (float(v) for v in self.zeta_range(t))
        s = 0.5 * (1.0 - np.cos(np.pi * np.linspace(0.0, 1.0, m_dense)))
        zeta = lo + (hi - lo) * s
        y = self.ry_m * np.sqrt(np.maximum(self.q(zeta) ** 2 - t * t, 0.0))
        y[0] = y[-1] = 0.0
        return _resample(y, self.zc_m + self.rz_m * zeta, n_points)


def _fillet_start(zeta_top: float) -> float:
    """zeta where the fillet (a parabola in zeta from the ellipse's slope m there
    to STEM_RAKE_RATIO m at the DWL, q = 0) leaves the ellipse:
    zeta (zeta_top - zeta)/(1 - zeta^2) = 2/(1 + STEM_RAKE_RATIO)."""
    k = 2.0 / (1.0 + STEM_RAKE_RATIO)
    return brentq(lambda z: z * (zeta_top - z) / (1.0 - z * z) - k, 1e-9, 1.0 - 1e-12)


def _make_bulb(length_m: float, area_ratio: float, height_ratio: float, area_m2: float, draft_m: float,
               n_table: int = 401) -> tuple[Bulb, NoseShape]:
    """Bulb of FP section area ``area_m2`` (ry solved for it) and the shape nu(t)
    of its sectional area ahead of the FP (int sqrt(q^2 - t^2) dzeta, normalised)."""
    rz = 0.5 * height_ratio * draft_m
    zeta_top = (draft_m - rz) / rz
    zf = _fillet_start(zeta_top)
    unit = Bulb(length_m, area_ratio, height_ratio, area_m2, 1.0, rz, rz, zeta_top, zf, math.sqrt(1.0 - zf * zf))
    t = 0.5 * (1.0 - np.cos(np.pi * np.linspace(0.0, 1.0, n_table)))
    lo, hi = unit.zeta_range(t)
    s = 0.5 * (1.0 - np.cos(np.pi * np.linspace(0.0, 1.0, 2001)))
    zeta = lo[:, None] + (hi - lo)[:, None] * s[None, :]
    w = np.sqrt(np.maximum(unit.q(zeta) ** 2 - t[:, None] ** 2, 0.0))
    j = np.trapezoid(w, zeta, axis=1)  # int sqrt(q^2 - t^2) dzeta
    ry = area_m2 / (2.0 * rz * j[0])
    bulb = Bulb(length_m, area_ratio, height_ratio, area_m2, ry, rz, rz, zeta_top, zf, unit.q_fillet)
    nu = j / j[0]
    nu[-1] = 0.0
    return bulb, NoseShape(0.0, t, nu)


@dataclass(frozen=True)
class Transom:
    immersion_ratio: float
    width_ratio: float
    section_coefficient: float
    keel_rise_ratio: float


@dataclass(frozen=True)
class ContainerHullDesign:
    """The exact design: curves, section rules and their integral properties.

    Curves take ship-frame x (m): ``sectional_area_m2(x)`` (both sides, below
    the DWL), ``half_breadth_m(x)`` (DWL), ``keel_height_m(x)``,
    ``deck_half_breadth_m(x)``.
    """

    lpp_m: float
    beam_m: float
    draft_m: float
    depth_m: float
    cm: float
    sac: EndedCurve
    dwl: EndedCurve
    bulb: Bulb | None
    transom: Transom
    flare_ratio: float
    targets: dict = field(default_factory=dict)

    # --- curves in x ---------------------------------------------------------
    def _u(self, x_m):
        return np.asarray(x_m, dtype=float) / self.lpp_m + 0.5

    @property
    def midship_area_m2(self) -> float:
        return self.cm * self.beam_m * self.draft_m

    @property
    def x_aft_m(self) -> float:
        return -0.5 * self.lpp_m

    @property
    def x_fore_m(self) -> float:
        """Foremost point: the bulb nose, or the FP."""
        return 0.5 * self.lpp_m + (self.bulb.length_m if self.bulb else 0.0)

    def sectional_area_m2(self, x_m):
        return self.midship_area_m2 * self.sac(self._u(x_m))

    def half_breadth_m(self, x_m):
        return 0.5 * self.beam_m * self.dwl(np.minimum(self._u(x_m), 1.0))

    def keel_height_m(self, x_m):
        return self.draft_m * _keel_rise(self._u(x_m), self.transom)

    def deck_half_breadth_m(self, x_m):
        w = self.dwl(np.minimum(self._u(x_m), 1.0))
        return 0.5 * self.beam_m * w ** (1.0 / (1.0 + self.flare_ratio))

    # --- integral properties of the design curves ---------------------------------
    def coefficients(self) -> dict:
        L, B, T = self.lpp_m, self.beam_m, self.draft_m
        s0, s1, s2 = self.sac.moments()
        w0, w1, w2 = self.dwl.moments()
        vol = L * self.midship_area_m2 * s0
        aw = L * B * w0
        lcf = L * (w1 / w0 - 0.5)
        out = {
            "volume_m3": vol, "block_coefficient": vol / (L * B * T), "prismatic_coefficient": s0,
            "midship_coefficient": self.cm,
            "lcb_m": L * (s1 / s0 - 0.5),
            "waterplane_area_m2": aw, "waterplane_coefficient": w0, "lcf_m": lcf, "sf_m3": aw * lcf,
            "if_m4": B * L**3 * (w2 - w1 + w0 / 4),
            "midship_area_m2": self.midship_area_m2,
        }
        return {k: float(v) for k, v in out.items()}


def _keel_rise(u, transom: Transom):
    """Keel height z_k / T at u: (1 - T_tr/T) (1 - u/r)^2 over the aft r Lpp, else 0."""
    s = np.clip(1.0 - np.asarray(u, dtype=float) / transom.keel_rise_ratio, 0.0, 1.0)
    return (1.0 - transom.immersion_ratio) * s * s


def _check_keel_rise(sac: EndedCurve, cm: float, tr: Transom, lpp_m: float) -> None:
    """Even a full-breadth waterline cannot carry the SAC's area above a keel that
    rises under the full sections: refuse such a keel_rise_ratio, saying how far
    it may go."""
    def worst(t: Transom):
        u = np.linspace(0.0, t.keel_rise_ratio, 200)
        need = sac(u) * cm / (1.0 - _keel_rise(u, t))
        return u[int(np.argmax(need))], float(need.max())

    u, need = worst(tr)
    if need <= SECTION_COEFFICIENT_MAX:
        return
    ok = [r for r in np.arange(tr.keel_rise_ratio, 0.049, -0.01)
          if worst(Transom(tr.immersion_ratio, tr.width_ratio, tr.section_coefficient, r))[1]
          <= SECTION_COEFFICIENT_MAX]
    hint = f"; at most about {ok[0]:.2f} fits" if ok else ""
    raise InputError(f"{FIELD}.transom.keel_rise_ratio",
                     f"the keel rising over {tr.keel_rise_ratio:g} Lpp reaches under sections too full for it "
                     f"(at x = {(u - 0.5) * lpp_m:.4g} m the section would need coefficient {need:.4f} even at "
                     f"full beam){hint}")


def _json_scalar(o):
    if isinstance(o, np.generic):  # numpy scalars from a notebook
        return o.item()
    raise TypeError(type(o).__name__)


def _params_key(params: dict) -> str:
    try:
        return json.dumps(params, sort_keys=True, allow_nan=True, default=_json_scalar)
    except (TypeError, ValueError):
        raise InputError(FIELD, "parameters must be plain JSON values (numbers, booleans, objects)") from None


def _options(field_: str, value, defaults: dict, allowed: dict) -> dict:
    if value is True or value is None:
        return dict(defaults)
    if not isinstance(value, dict):
        raise InputError(field_, f"must be true or an object with keys {', '.join(sorted(allowed))}, got {value!r}")
    known_keys(field_, value, allowed)
    out = dict(defaults)
    out.update(value)
    return out


def validate(params: dict) -> dict:
    """Checked, completed parameters (all defaults filled in). Raises InputError."""
    known_keys(FIELD, params, _KNOWN)
    for k in ("lpp_m", "beam_m", "draft_m", "depth_m", *COEFFICIENT_KEYS, "lcb_m", "lcf_m"):
        if k not in params:
            raise InputError(f"{FIELD}.{k}", "is required for the container hull")
    def f(k):
        return f"{FIELD}.{k}"
    p: dict = {}
    for k in ("lpp_m", "beam_m", "draft_m", "depth_m"):
        if isinstance(params[k], bool):
            raise InputError(f(k), f"must be a number, got {params[k]!r}")
        p[k] = require_positive_finite(f(k), params[k])
    L, B, T, D = p["lpp_m"], p["beam_m"], p["draft_m"], p["depth_m"]
    if D <= T:
        raise InputError(f("depth_m"), f"must exceed the draught {T:g} m, got {D:g}")
    if not 3.0 <= L / B <= 12.0:
        raise InputError(f("beam_m"), f"Lpp/B must lie in [3, 12] for a container ship, got {L / B:.3g}")
    if not 1.5 <= B / T <= 6.0:
        raise InputError(f("draft_m"), f"B/T must lie in [1.5, 6] for a container ship, got {B / T:.3g}")
    CB, CWP, CM = (f(k) for k in COEFFICIENT_KEYS)
    p["cb"] = number(CB, params["block_coefficient"], 0.4, 0.9, lo_open=True, hi_open=True, lenient=True)
    p["cwp"] = number(CWP, params["waterplane_coefficient"], 0.6, 0.98, lo_open=True, hi_open=True, lenient=True)
    p["cm"] = number(CM, params["midship_coefficient"], 0.85, 0.998, lenient=True)
    if p["cb"] >= p["cm"]:
        raise InputError(CB, f"must be less than midship_coefficient {p['cm']:g} (prismatic coefficient "
                         f"C_b/C_m < 1), got {p['cb']:g}")
    if p["cb"] > p["cwp"] * p["cm"]:
        raise InputError(CB, f"{p['cb']:g} exceeds waterplane_coefficient x midship_coefficient = "
                         f"{p['cwp'] * p['cm']:.4g}: the prismatic coefficient C_b/C_m may not exceed the "
                         f"waterplane coefficient (sections fuller on average than the midship section)")
    for k in ("lcb_m", "lcf_m"):
        x = require_finite(f(k), params[k])
        if isinstance(params[k], bool) or abs(x) > 0.1 * L:
            raise InputError(f(k), f"must lie within +-10% Lpp (+-{0.1 * L:g} m) of midship, got {params[k]!r}")
        p[k] = x
    aw = p["cwp"] * L * B
    if params.get("if_m4") is not None:
        if isinstance(params["if_m4"], bool):
            raise InputError(f("if_m4"), f"must be a number, got {params['if_m4']!r}")
        i = require_positive_finite(f("if_m4"), params["if_m4"])
        lo, hi = aw * p["lcf_m"] ** 2, aw * L * L / 4
        if not lo < i < hi:
            raise InputError(f("if_m4"), f"must lie between A_w lcf^2 = {lo:.4g} and A_w Lpp^2/4 = {hi:.4g} m^4 "
                             f"(second moment about midship), got {i:.4g}")
        p["if_m4"] = i
    else:
        p["if_m4"] = None

    bulb = params.get("bulb", True)
    if bulb is False:
        p["bulb"] = None
    else:
        allowed = {"length_m", "area_ratio", "height_ratio"}
        o = _options(f("bulb"), bulb, {"length_m": BULB_DEFAULTS["length_ratio"] * L,
                                       "area_ratio": BULB_DEFAULTS["area_ratio"],
                                       "height_ratio": BULB_DEFAULTS["height_ratio"]}, {k: 1 for k in allowed})
        p["bulb"] = {
            "length_m": number(f("bulb.length_m"), o["length_m"], 0.0, 0.06 * L, lo_open=True, lenient=True),
            "area_ratio": number(f("bulb.area_ratio"), o["area_ratio"], 0.0, 0.2, lo_open=True, lenient=True),
            "height_ratio": number(f("bulb.height_ratio"), o["height_ratio"], 0.3, 0.9, lenient=True),
        }
    transom = params.get("transom", True)
    if transom is False:
        raise InputError(f("transom"), "this family has a transom stern; give true or its parameters")
    o = _options(f("transom"), transom, TRANSOM_DEFAULTS, TRANSOM_DEFAULTS)
    p["transom"] = {
        "immersion_ratio": number(f("transom.immersion_ratio"), o["immersion_ratio"], 0.02, 0.4, lenient=True),
        "width_ratio": number(f("transom.width_ratio"), o["width_ratio"], 0.1, 0.95, lenient=True),
        "section_coefficient": number(f("transom.section_coefficient"), o["section_coefficient"], 0.5, 0.99,
                                      lenient=True),
        "keel_rise_ratio": number(f("transom.keel_rise_ratio"), o["keel_rise_ratio"], 0.05, 0.45, lenient=True),
    }
    p["flare_ratio"] = number(f("flare_ratio"), params.get("flare_ratio", 0.5), 0.0, 2.0, lenient=True)
    p["n_stations"] = integer(f("n_stations"), params.get("n_stations", MESH_DEFAULTS["n_stations"]), 20, 1000)
    p["n_girth"] = integer(f("n_girth"), params.get("n_girth", MESH_DEFAULTS["n_girth"]), 6, 200)
    p["n_topside"] = integer(f("n_topside"), params.get("n_topside", MESH_DEFAULTS["n_topside"]), 1, 100)
    p["n_deck"] = integer(f("n_deck"), params.get("n_deck", MESH_DEFAULTS["n_deck"]), 1, 100)
    name = params.get("name", "container")
    if not isinstance(name, str):
        raise InputError(f("name"), f"must be a string, got {name!r}")
    p["name"] = name
    n_est = 2 * (p["n_stations"] + 12) * (p["n_girth"] + p["n_topside"] + p["n_deck"]) \
        + 2 * (p["n_girth"] + p["n_topside"]) * p["n_deck"]
    if n_est > MAX_PANELS:
        raise LimitError(f("n_stations"), f"the mesh would have about {n_est} panels, more than the limit {MAX_PANELS}")
    return p


def _design(p: dict) -> ContainerHullDesign:
    L, B, T = p["lpp_m"], p["beam_m"], p["draft_m"]
    cm = p["cm"]
    am = cm * B * T
    tr = Transom(**p["transom"])
    a_tr = tr.section_coefficient * tr.width_ratio * tr.immersion_ratio / cm
    bulb = None
    a_b, nose = 0.0, None
    if p["bulb"] is not None:
        b = p["bulb"]
        abt = b["area_ratio"] * am
        bulb, shape = _make_bulb(b["length_m"], b["area_ratio"], b["height_ratio"], abt, T)
        width = 2.0 * bulb.ry_m * float(bulb.q(np.linspace(-1.0, bulb.zeta_top, 2001)).max())
        if width > 0.5 * B:
            raise InputError(f"{FIELD}.bulb.area_ratio", f"gives a bulb {width:.3g} m wide, more than half the beam; "
                             "lower area_ratio or raise height_ratio")
        a_b = b["area_ratio"]
        nose = NoseShape(b["length_m"] / L, shape.t, shape.nu)
    cp_field = (f"{FIELD}.block_coefficient", "block_coefficient", lambda v: v * cm)
    sac = _fit({"m0": p["cb"] / cm, "xc": p["lcb_m"] / L}, (a_tr, a_b), SAC_NOMINAL, nose,
               {"m0": cp_field, "xc": (f"{FIELD}.lcb_m", "lcb_m", lambda v: v * L)})
    _check_keel_rise(sac, cm, tr, L)
    dwl_targets = {"m0": p["cwp"], "xc": p["lcf_m"] / L}
    fields = {"m0": (f"{FIELD}.waterplane_coefficient", "waterplane_coefficient", lambda v: v),
              "xc": (f"{FIELD}.lcf_m", "lcf_m", lambda v: v * L)}
    if p["if_m4"] is not None:
        dwl_targets["i2"] = p["if_m4"] / (B * L**3)
        fields["i2"] = (f"{FIELD}.if_m4", "if_m4", lambda v: v * B * L**3)
    # the DWL must be wide enough for every section under it: w >= a C_m T / ((T - z_k) c_max)
    # (not in the bulb's reach at the bow, where the bulb carries the excess)
    u = np.linspace(0.0, 1.0 - (BULB_MAX_EXTENT_RATIO if bulb is not None else 0.0), 241)
    depth = 1.0 - _keel_rise(u, tr)  # (T - z_k)/T
    floor = (u, sac(u) * cm / (depth * SECTION_COEFFICIENT_MAX))
    dwl = _fit(dwl_targets, (tr.width_ratio, 0.0), DWL_NOMINAL, None, fields, floor)
    targets = {"block_coefficient": p["cb"], "waterplane_coefficient": p["cwp"], "midship_coefficient": cm,
               "lcb_m": p["lcb_m"], "lcf_m": p["lcf_m"], "if_m4": p["if_m4"],
               "volume_m3": p["cb"] * L * B * T, "waterplane_area_m2": p["cwp"] * L * B,
               "sf_m3": p["cwp"] * L * B * p["lcf_m"]}
    return ContainerHullDesign(L, B, T, p["depth_m"], cm, sac, dwl, bulb, tr, p["flare_ratio"], targets)


# --------------------------------------------------------------------------- stations
def _station_u(n_stations: int) -> np.ndarray:
    """Station positions u in [0, 1], three times denser at the ends than amidships."""
    t = np.linspace(0.0, 1.0, n_stations + 1)
    return t - 0.5 * np.sin(2.0 * np.pi * t) / (2.0 * np.pi)


def _sections(d: ContainerHullDesign, x: np.ndarray, n_girth: int, m_dense: int = 200):
    """Below-waterline section polylines (y, z), (n_x, n_girth + 1), keel to DWL,
    each with exactly the design area; plus the exponents n and the bulb
    ellipse half-breadths r_y (0 where the section is a plain superellipse)."""
    T = d.draft_m
    area = d.sectional_area_m2(x)
    b = d.half_breadth_m(x)
    zk = d.keel_height_m(x)
    depth = T - zk
    n = np.full(len(x), np.nan)
    pw = np.full(len(x), np.nan)
    ry = np.zeros(len(x))
    live = b > 1e-6 * d.beam_m  # a station narrower than this is the stem
    c = np.zeros(len(x))
    c[live] = area[live] / (2.0 * b[live] * depth[live])
    c_lo, c_hi = float(_wineglass_coefficient(P_MAX)), float(_section_coefficient(N_MAX))
    bulb = d.bulb
    # the bulb carries area from the FP aft to the first forebody station whose
    # section no fuller than the cap can carry alone
    with_bulb = np.zeros(len(x), bool)
    if bulb is not None:
        fore = np.nonzero(live & (x > (0.5 - BULB_MAX_EXTENT_RATIO) * d.lpp_m))[0][::-1]  # FP -> aft
        for j in fore:
            if c[j] <= BULB_CAP_COEFFICIENT:
                break
            with_bulb[j] = True
    plain = live & ~with_bulb
    bad = plain & ((c < c_lo) | (c > c_hi))
    if np.any(bad):
        j = int(np.nonzero(bad)[0][0])
        raise InputError(FIELD, f"the station at x = {x[j]:.4g} m needs section coefficient {c[j]:.4g} "
                         f"(area {area[j]:.4g} m^2 under a waterline {2 * b[j]:.4g} m wide, {depth[j]:.4g} m deep), "
                         f"outside the section family's range [{c_lo:.3g}, {c_hi:.3g}]: the SAC and DWL do not "
                         "fit each other there (change block_coefficient, lcb_m, waterplane_coefficient, lcf_m or "
                         "if_m4, add a bulb or change the transom)")
    n[plain], pw[plain] = _shape_for_coefficient(c[plain])
    n[with_bulb] = _n_for_coefficient(BULB_CAP_COEFFICIENT)
    ys = np.zeros((len(x), n_girth + 1))
    zs = np.zeros((len(x), n_girth + 1))
    for j in range(len(x)):
        if not live[j]:  # stem (FP) or degenerate: ellipse (if any) and the centreline
            if bulb is not None:
                ys[j], zs[j] = _fp_section(bulb, T, n_girth)
                ry[j] = bulb.ry_m
            else:
                zs[j] = np.linspace(zk[j], T, n_girth + 1)
            continue
        Y, H = _unit_section(n[j], pw[j], m_dense)
        y = b[j] * Y
        z = zk[j] + depth[j] * (1.0 - H)
        if with_bulb[j]:
            ry[j] = _solve_bulb_breadth(y, z, bulb, area[j], x[j], d.beam_m)
            y = _smooth_max(y, _bulb_y(z, ry[j], bulb))
        ys[j], zs[j] = _resample(y, z, n_girth + 1)
    return ys, zs, n, pw, ry


def _bulb_y(z, ry, bulb: Bulb):
    """Half-breadth of the bulb body (scale ``ry``) at heights z: ry q(zeta)."""
    return ry * bulb.q((np.asarray(z, dtype=float) - bulb.zc_m) / bulb.rz_m)


def _solve_bulb_breadth(y, z, bulb: Bulb, area: float, x: float, beam: float) -> float:
    """Half-breadth of the bulb ellipse that, joined to the main section (y, z),
    gives the section ``area`` (both sides)."""
    def excess(ry):
        return 2.0 * _half_area(_smooth_max(y, _bulb_y(z, ry, bulb)), z) - area

    hi = 0.5 * beam
    if excess(0.0) > 0 or excess(hi) < 0:
        raise InputError(f"{FIELD}.bulb", f"the station at x = {x:.4g} m cannot carry the design area {area:.4g} m^2 "
                         "with a bulb narrower than the beam: change the bulb height_ratio or the coefficients")
    return brentq(excess, 0.0, hi, xtol=1e-10 * beam)


def _fp_section(bulb: Bulb, T: float, n_girth: int):
    """FP section: the bulb body ry q(zeta) from the keel up to the DWL, where the
    fillet meets the stem. Returns (y, z), n_girth + 1 points evenly in arc length."""
    y, z = bulb.nose_section(0.0, n_girth + 1)
    z[-1] = T
    return y, z


# --------------------------------------------------------------------------- mesh
def _assemble(d: ContainerHullDesign, p: dict):
    L, T, D = d.lpp_m, d.draft_m, d.depth_m
    ng, nt, nd = p["n_girth"], p["n_topside"], p["n_deck"]
    u = _station_u(p["n_stations"])
    x = L * (u - 0.5)
    ys, zs, n_exp, p_exp, ry = _sections(d, x, ng)
    b = d.half_breadth_m(x)
    bd = d.deck_half_breadth_m(x)
    b[-1] = bd[-1] = 0.0  # the FP station is the stem (w(1) = 0)
    zeta = np.linspace(0.0, 1.0, nt + 1)[1:]
    yt = b[:, None] + (bd - b)[:, None] * zeta[None, :] ** 2
    zt = np.broadcast_to(T + (D - T) * zeta, yt.shape)
    Y = np.hstack([ys, yt])  # (n_x, R)
    Z = np.hstack([zs, zt])
    Y[:, -1] = bd  # exactly the deck edge, so that deck, side and transom share vertices
    Z[:, -1] = D
    nx, R = Y.shape
    # nose stations ahead of the FP: the bulb section on the girth rows, the
    # topside rows collapsed at its top
    if d.bulb is not None and d.bulb.length_m > 0:
        bulb = d.bulb
        n_nose = NOSE_STATIONS
        tt = 0.5 * (1.0 - np.cos(np.pi * np.arange(1, n_nose + 1) / n_nose))  # denser at the FP and the tip
        xn = 0.5 * L + bulb.length_m * tt
        yn = np.zeros((n_nose, R))
        zn = np.empty((n_nose, R))
        for q, t in enumerate(tt):
            yn[q, : ng + 1], zn[q, : ng + 1] = bulb.nose_section(float(t), ng + 1)
        yn[-1, :] = 0.0
        zn[-1, :] = bulb.zc_m  # the tip
        zn[:, ng + 1:] = zn[:, [ng]]
        Y = np.vstack([Y, yn])
        Z = np.vstack([Z, zn])
        x = np.concatenate([x, xn])
    X = np.broadcast_to(x[:, None], Y.shape)
    nx_all = len(x)
    side = np.stack([X, Y, Z], axis=-1).reshape(-1, 3)
    idx = np.arange(nx_all * R).reshape(nx_all, R)
    j, i = np.meshgrid(np.arange(nx_all - 1), np.arange(R - 1), indexing="ij")
    f_side = np.stack([idx[j, i], idx[j, i + 1], idx[j + 1, i + 1], idx[j + 1, i]], axis=-1).reshape(-1, 4)
    # deck over the main stations (AP..FP), centreline to deck edge, z = D
    kk = np.linspace(0.0, 1.0, nd + 1)
    deck = np.stack([np.broadcast_to(x[:nx, None], (nx, nd + 1)), bd[:, None] * kk[None, :],
                     np.full((nx, nd + 1), D)], axis=-1).reshape(-1, 3)
    off = len(side)
    di = off + np.arange(nx * (nd + 1)).reshape(nx, nd + 1)
    j, q = np.meshgrid(np.arange(nx - 1), np.arange(nd), indexing="ij")
    f_deck = np.stack([di[j, q], di[j + 1, q], di[j + 1, q + 1], di[j, q + 1]], axis=-1).reshape(-1, 4)
    # transom at the AP (flat, normal -x)
    off2 = off + len(deck)
    tr, f_tr = _transom(Y[0], Z[0], d, kk, ng)
    tr[:, 0] = x[0]
    f_tr = f_tr + off2
    port_v = np.vstack([side, deck, tr])
    port_v[np.abs(port_v[:, 1]) < 1e-9 * L, 1] = 0.0
    port_f = np.vstack([f_side, f_deck, f_tr])
    # mirror: starboard copy with reversed faces, then weld coincident vertices
    star_v = port_v * np.array([1.0, -1.0, 1.0])
    star_f = port_f[:, [0, 3, 2, 1]] + len(port_v)  # reversed from the same corner: mirrored triangulation
    verts = np.vstack([port_v, star_v])
    faces = np.vstack([port_f, star_f])
    # weld exact duplicates only (the construction makes shared points bit-identical;
    # a tolerance would merge the close but distinct points of thin panels)
    verts = verts + 0.0  # -0.0 -> 0.0
    _, first, inv = np.unique(verts, axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    verts = verts[first]
    faces = inv[faces]
    faces = _clean_faces(faces, verts)
    deck_edge = np.column_stack([x[:nx], bd, np.full(nx, D)])
    mesh = Mesh(verts, faces, name=p["name"])
    stations = {"x_m": x[:nx], "half_breadth_m": b, "keel_height_m": d.keel_height_m(x[:nx]),
                "superellipse_n": n_exp, "wineglass_p": p_exp, "bulb_half_breadth_m": ry,
                "section_area_m2": 2.0 * np.array(
                    [_half_area(ys[q], zs[q]) for q in range(nx)])}
    return mesh, deck_edge, stations


def _transom(ys, zs, d: ContainerHullDesign, kk: np.ndarray, n_girth: int):
    """Port half of the flat transom bounded by the AP section (``ys``, ``zs``,
    keel to deck edge), the centreline and the deck's aft edge (fractions
    ``kk`` of the deck half-breadth). Below the section's 45-degree point the
    face is cut in vertical columns (one per girth point of the flat bottom),
    above it in horizontal rows; a zipper strip joins the two, so no panel is
    a sliver along the flat transom bottom. Returns (points (y, z) as
    (n, 3) with x = 0, faces with normal -x)."""
    R = len(ys)
    zk, b = zs[0], ys[n_girth]
    depth = d.draft_m - zk
    diag = ys / b >= 1.0 - (zs - zk) / depth
    ib = int(np.argmax(diag[1:n_girth + 1])) + 1 if np.any(diag[1:n_girth + 1]) else n_girth
    ib = min(ib, n_girth)
    nd = len(kk) - 1
    pts: list = []

    def add(y, z):
        pts.append((0.0, y, z))
        return len(pts) - 1

    S = [add(ys[i], zs[i]) for i in range(R)]
    Lr = [add(ys[i], zs[ib]) for i in range(ib)] + [S[ib]]  # top line of the columns
    G = [[add(ys[r] * kk[q], zs[r]) for q in range(nd)] + [S[r]] for r in range(ib + 1, R)]
    faces = []
    for i in range(ib):  # columns
        faces.append([S[i], Lr[i], Lr[i + 1], S[i + 1]])
    for r in range(len(G) - 1):  # rows
        lo, hi = G[r], G[r + 1]
        for q in range(nd):
            faces.append([lo[q], hi[q], hi[q + 1], lo[q + 1]])
    # zipper between the column tops Lr (ib segments) and the first row G[0] (nd segments)
    A, B = Lr, G[0]
    fa = ys[:ib + 1] / ys[ib]
    fb = kk
    i = j = 0
    while i < ib or j < nd:
        if j == nd or (i < ib and fa[i + 1] <= fb[j + 1]):
            faces.append([A[i], B[j], A[i + 1], A[i + 1]])
            i += 1
        else:
            faces.append([A[i], B[j], B[j + 1], B[j + 1]])
            j += 1
    return np.array(pts, dtype=float), np.array(faces, dtype=np.int64)


def _clean_faces(faces: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """Quads with a repeated corner -> [a, b, c, c]; drop faces with < 3 distinct
    corners and the zero-thickness faces lying wholly on the centreline."""
    on_cl = verts[:, 1] == 0.0
    keep = ~np.all(on_cl[faces], axis=1)
    faces = faces[keep]
    same = faces == np.roll(faces, -1, axis=1)  # corner k equals corner k+1
    n_same = same.sum(axis=1)
    out = faces.copy()
    tri = n_same == 1
    for r in np.nonzero(tri)[0]:
        k = int(np.nonzero(same[r])[0][0])
        c = [faces[r, (k + 1 + s) % 4] for s in range(3)]  # the three distinct corners in order
        out[r] = [c[0], c[1], c[2], c[2]]
    good = (n_same <= 1) & (out[:, 0] != out[:, 2]) & ((out[:, 1] != out[:, 3]) | tri)
    return out[good]


# --------------------------------------------------------------------------- public
@lru_cache(maxsize=32)
def _design_cached(key: str) -> ContainerHullDesign:
    return _design(validate(json.loads(key)))


def design(params: dict) -> ContainerHullDesign:
    """The exact design (curves and coefficients) for ``params``; cached."""
    return _design_cached(_params_key(params))


@lru_cache(maxsize=16)
def _build_cached(key: str):
    p = validate(json.loads(key))
    d = _design_cached(key)
    mesh, deck_edge, stations = _assemble(d, p)
    # realised values from the section polygons (trapezoid along x) and the mesh volume
    x = stations["x_m"]
    design_c = d.coefficients()
    realised = {
        "volume_main_m3": float(np.trapezoid(stations["section_area_m2"], x)),
        "waterplane_area_m2": float(np.trapezoid(2.0 * stations["half_breadth_m"], x)),
        "enclosed_volume_m3": mesh.volume,
    }
    return p, d, mesh, deck_edge, stations, design_c, realised


def build(params: dict) -> HullGeometry:
    """Closed container-ship hull (ship frame, outward normals) for ``params``.

    ``meta`` carries ``design`` (the :class:`ContainerHullDesign`, exact
    curves), ``coefficients`` (``target`` / ``design``: what was asked and what
    the design curves give, keys ``volume_m3``, ``block_coefficient``,
    ``prismatic_coefficient``, ``midship_coefficient``, ``lcb_m``,
    ``waterplane_area_m2``, ``waterplane_coefficient``, ``lcf_m``, ``sf_m3``,
    ``if_m4``), ``stations`` (per meshed station AP -> FP: ``x_m``,
    ``half_breadth_m`` (DWL), ``keel_height_m``, ``superellipse_n`` /
    ``wineglass_p`` (NaN where the other family is used),
    ``bulb_half_breadth_m`` and ``section_area_m2`` of the meshed polygon),
    ``realised`` (trapezoid integrals of the meshed sections, bulb nose
    excluded, and the enclosed volume up to the deck) and ``params`` (the
    validated parameters with defaults filled in).
    """
    p, d, mesh, deck_edge, stations, design_c, realised = _build_cached(_params_key(params))
    m = Mesh(mesh.vertices.copy(), mesh.faces.copy(), mesh.name, {"source": "parametric:container"})
    meta = {
        "family": "container",
        "design": d,
        "coefficients": {"target": dict(d.targets), "design": dict(design_c)},
        "stations": {k: v.copy() for k, v in stations.items()},
        "realised": dict(realised),
        "params": {k: (dict(v) if isinstance(v, dict) else v) for k, v in p.items()},
    }
    return HullGeometry(mesh=m, lpp_m=d.lpp_m, beam_m=d.beam_m, depth_m=d.depth_m,
                        design_draft_m=d.draft_m, name=p["name"], deck_edge_m=deck_edge.copy(), meta=meta)
