"""Large-angle static stability: GZ curve at constant displacement.

For each heel angle the hull is floated at the given displacement: the
waterplane's depth (sinkage) is solved by safeguarded Newton on the
waterplane area, and with ``free_trim=True`` the trim is solved too so that
the centre of buoyancy lies vertically below the centre of gravity in the
longitudinal direction (Newton on the longitudinal lever with GM_L as
derivative). With ``free_trim=False`` the trim stays zero (fixed trim, the
classic cross-curve convention; slightly conservative for ships whose
sheer or flare shift B longitudinally when heeled).

Frames: the water frame is the ship frame rotated by heel about x (positive
to starboard, starboard side down) then trim about y (positive by the head)
about the upright-waterline midship point (0, 0, T0), and shifted down by
the sinkage. GZ is the righting lever, y_G - y_B in the water frame:
positive when the buoyancy force and weight make a moment that turns the
ship back upright. The mesh must be closed up to the deck (deck-edge
immersion and emergence of the bilge then come out of the clipping). Hulls
capped at the waterline (kcs-model) have no topside: their GZ past a few
degrees is meaningless.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, require_finite, require_positive_finite
from .clip import clip_below
from .hydrostatics import draft_for_displacement, hydrostatics, rotation, volume_integrals, waterplane_integrals
from .mesh import Mesh

MAX_HEEL_ANGLES = 721


@dataclass
class Equilibrium:
    """Floating position at one heel: sinkage_m (down, from the upright
    reference waterline), trim_rad, and the centres in the water frame."""

    heel_rad: float
    trim_rad: float
    sinkage_m: float
    gz_m: float
    b_water_m: np.ndarray
    g_water_m: np.ndarray
    displacement_m3: float
    waterplane_area_m2: float
    iterations: int


@dataclass
class GZCurve:
    """Righting levers at constant displacement.

    ``heel_rad``, ``gz_m``, ``trim_rad``, ``sinkage_m`` arrays; ``kg_m``,
    ``lcg_m`` the centre of gravity (ship frame), ``displacement_m3``.
    """

    heel_rad: np.ndarray
    gz_m: np.ndarray
    trim_rad: np.ndarray
    sinkage_m: np.ndarray
    displacement_m3: float
    kg_m: float
    lcg_m: float
    draft_m: float
    free_trim: bool
    gm_m: float
    meta: dict = field(default_factory=dict)

    def interpolant(self):
        from scipy.interpolate import PchipInterpolator  # noqa: PLC0415 scipy.interpolate adds 0.1-0.15 s to every `import solvers.hull`; only a GZ interpolant needs it
        return PchipInterpolator(self.heel_rad, self.gz_m)

    def gz_at(self, heel_rad):
        """GZ (m) at any heel inside the computed range (monotone cubic interpolation)."""
        return self.interpolant()(heel_rad)

    def area_m_rad(self, from_rad: float, to_rad: float) -> float:
        """Area under the GZ curve between two heels, m rad (dynamic stability
        / displacement). Integrates the monotone cubic interpolant of the
        samples: use a spacing of 5 degrees or less (:func:`gz_area_m_rad`
        recomputes at Gauss points instead)."""
        lo, hi = float(self.heel_rad[0]), float(self.heel_rad[-1])
        if not (lo - 1e-12 <= from_rad <= hi + 1e-12 and lo - 1e-12 <= to_rad <= hi + 1e-12):
            raise InputError("heel_rad", f"area limits must lie in the computed range {lo:g}..{hi:g} rad")
        return float(self.interpolant().integrate(from_rad, to_rad))

    @property
    def max_gz_m(self) -> float:
        return float(np.max(self.gz_m))

    @property
    def heel_at_max_gz_rad(self) -> float:
        return float(self.heel_rad[int(np.argmax(self.gz_m))])

    @property
    def vanishing_angle_rad(self) -> float | None:
        """First heel past the maximum where GZ falls to zero (None if it
        stays positive over the computed range); refined by root finding when
        the curve was built by :func:`gz_curve`."""
        return self.meta.get("vanishing_angle_rad")

    def to_dict(self) -> dict:
        return {
            "heel_rad": self.heel_rad.tolist(), "gz_m": self.gz_m.tolist(), "trim_rad": self.trim_rad.tolist(),
            "sinkage_m": self.sinkage_m.tolist(), "displacement_m3": self.displacement_m3, "kg_m": self.kg_m,
            "lcg_m": self.lcg_m, "draft_m": self.draft_m, "free_trim": self.free_trim, "gm_m": self.gm_m,
            "max_gz_m": self.max_gz_m, "heel_at_max_gz_rad": self.heel_at_max_gz_rad,
            "vanishing_angle_rad": self.vanishing_angle_rad,
        }


class _Floater:
    """Evaluate the floating hull at (heel, trim, sinkage) about o = (0, 0, T0)."""

    def __init__(self, mesh: Mesh, draft0_m: float, kg_m: float, lcg_m: float):
        self.faces = mesh.faces
        self.rel = mesh.vertices - np.array([0.0, 0.0, draft0_m])
        self.g_rel = np.array([lcg_m, 0.0, kg_m - draft0_m])
        self.radius = float(np.linalg.norm(self.rel, axis=1).max())
        self.length = float(np.ptp(mesh.vertices[:, 0]))

    def evaluate(self, heel, trim, sink):
        r = rotation(heel, trim)
        q = self.rel @ r.T
        q[:, 2] -= sink
        cut = clip_below(Mesh(q, self.faces), (0.0, 0.0, 1.0), 0.0)
        vi = volume_integrals(cut.mesh)
        seg = cut.segment_points[:, :, :2]
        wp = waterplane_integrals(seg) if len(seg) else dict(a=0.0, sx=0.0, ixx=0.0)
        g = r @ self.g_rel - np.array([0.0, 0.0, sink])
        return vi, wp, g

    def solve_sinkage(self, heel, trim, sink0, volume):
        lo, hi = -self.radius, self.radius
        s = min(max(sink0, lo), hi)
        tol = 1e-10 * volume
        for it in range(1, 80):
            vi, wp, g = self.evaluate(heel, trim, s)
            res = vi["v"] - volume
            if abs(res) <= tol:
                return s, vi, wp, g, it
            if res > 0:
                hi = s
            else:
                lo = s
            a = wp["a"]
            sn = s - res / a if a > 0 else 0.5 * (lo + hi)
            if not lo < sn < hi:
                sn = 0.5 * (lo + hi)
            if hi - lo < 1e-13 * self.radius:
                return sn, vi, wp, g, it
            s = sn
        return s, vi, wp, g, it


def _equilibrium(floater: _Floater, heel, volume, free_trim, trim0=0.0, sink0=0.0) -> Equilibrium:
    trim = trim0 if free_trim else 0.0
    total_it = 0
    for _ in range(40):
        s, vi, wp, g, it = floater.solve_sinkage(heel, trim, sink0, volume)
        total_it += it
        sink0 = s
        b = np.array([vi["mx"], vi["my"], vi["mz"]]) / vi["v"]
        if not free_trim:
            break
        lever = b[0] - g[0]
        if abs(lever) <= 1e-9 * floater.length:
            break
        a = wp["a"]
        if a <= 0:
            break
        lcf = wp["sx"] / a
        bml = (wp["ixx"] - a * lcf * lcf) / vi["v"]
        gml = bml + b[2] - g[2]
        if gml <= 0:
            raise InputError("kg_m", "no longitudinal stability (GM_L <= 0) while solving the free trim")
        step = -lever / gml
        trim += float(np.clip(step, -0.2, 0.2))
    gz = float(g[1] - b[1])
    return Equilibrium(heel, trim, s, gz, b, g, vi["v"], wp["a"], total_it)


def gz_curve(mesh: Mesh, kg_m: float, heel_rad, displacement_m3: float | None = None,
             draft_m: float | None = None, free_trim: bool = True, lcg_m: float | None = None) -> GZCurve:
    """GZ curve of the closed hull ``mesh`` (ship frame) at constant displacement.

    Give ``displacement_m3`` or the upright even-keel ``draft_m`` that
    defines it. ``kg_m``: centre of gravity above the keel. ``lcg_m``:
    longitudinal centre of gravity (default: the upright even-keel LCB, so
    the ship floats upright without trim). ``heel_rad``: increasing angles
    (0 to pi allowed). ``free_trim``: solve trim at each heel (default) or
    keep it zero.
    """
    kg_m = require_finite("kg_m", kg_m)
    heel = np.atleast_1d(np.asarray(heel_rad, dtype=float))
    if heel.size == 0 or heel.size > MAX_HEEL_ANGLES:
        raise InputError("heel_rad", f"give 1 to {MAX_HEEL_ANGLES} heel angles")
    if not np.all(np.isfinite(heel)) or np.any(np.diff(heel) <= 0) or heel.min() < -math.pi or heel.max() > math.pi:
        raise InputError("heel_rad", "heel angles must be finite, strictly increasing, within -pi..pi")
    if (displacement_m3 is None) == (draft_m is None):
        raise InputError("displacement_m3", "give displacement_m3 or draft_m (one of them)")
    if displacement_m3 is None:
        draft_m = require_positive_finite("draft_m", draft_m)
        displacement_m3 = hydrostatics(mesh, draft_m).displacement_m3
    else:
        displacement_m3 = require_positive_finite("displacement_m3", displacement_m3)
        draft_m = draft_for_displacement(mesh, displacement_m3)
    h0 = hydrostatics(mesh, draft_m, kg_m=kg_m)
    if lcg_m is None:
        lcg_m = h0.lcb_m
    fl = _Floater(mesh, draft_m, kg_m, float(lcg_m))
    out = []
    trim = sink = 0.0
    for phi in heel:
        e = _equilibrium(fl, float(phi), displacement_m3, free_trim, trim, sink)
        trim, sink = e.trim_rad, e.sinkage_m
        out.append(e)
    gz = np.array([e.gz_m for e in out])
    curve = GZCurve(heel_rad=heel, gz_m=gz, trim_rad=np.array([e.trim_rad for e in out]),
                    sinkage_m=np.array([e.sinkage_m for e in out]), displacement_m3=float(displacement_m3),
                    kg_m=kg_m, lcg_m=float(lcg_m), draft_m=float(draft_m), free_trim=bool(free_trim), gm_m=h0.gm_m)
    curve.meta["vanishing_angle_rad"] = _vanishing(fl, curve, out)
    return curve


def _vanishing(fl: _Floater, curve: GZCurve, states) -> float | None:
    gz, heel = curve.gz_m, curve.heel_rad
    k0 = int(np.argmax(gz))
    for k in range(k0, len(gz) - 1):
        if gz[k] > 0 >= gz[k + 1]:
            from scipy.optimize import brentq  # noqa: PLC0415 scipy.optimize adds 0.1-0.15 s to every `import solvers.hull`; only the vanishing angle needs it
            st = states[k]

            def f(phi, st=st):
                return _equilibrium(fl, phi, curve.displacement_m3, curve.free_trim, st.trim_rad, st.sinkage_m).gz_m

            return float(brentq(f, heel[k], heel[k + 1], xtol=1e-7))
    return None


def gz_area_m_rad(mesh: Mesh, kg_m: float, from_rad: float, to_rad: float, displacement_m3: float | None = None,
                  draft_m: float | None = None, free_trim: bool = True, lcg_m: float | None = None,
                  n_gauss: int = 8) -> float:
    """Area under the GZ curve from ``from_rad`` to ``to_rad`` (m rad) by
    Gauss-Legendre quadrature on freshly computed levers (piecewise smooth
    curves: split the interval at deck-edge immersion for full accuracy)."""
    x, w = np.polynomial.legendre.leggauss(int(n_gauss))
    a, b = float(from_rad), float(to_rad)
    nodes = 0.5 * (b - a) * x + 0.5 * (a + b)
    order = np.argsort(nodes)
    c = gz_curve(mesh, kg_m, nodes[order], displacement_m3=displacement_m3, draft_m=draft_m,
                 free_trim=free_trim, lcg_m=lcg_m)
    return float(0.5 * (b - a) * np.sum(w[order] * c.gz_m))
