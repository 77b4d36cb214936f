"""Intact-stability criteria applied to a righting-lever (GZ) curve.

:func:`is_code_2008_fishing` checks the IMO 2008 IS Code (res. MSC.267(85))
part B, 2.1.3 general criteria recommended for decked seagoing fishing vessels
of 24 m and over: the part A 2.2.1-2.2.3 righting-lever criteria with the
initial metacentric height raised to 0.35 m (single-deck vessels):

==========  =================================================  ==========
criterion   requirement                                         required
==========  =================================================  ==========
area_0_30   area under GZ from 0 to 30 deg                      0.055 m rad
area_0_40   area under GZ from 0 to 40 deg or phi_f if less     0.090 m rad
area_30_40  area under GZ from 30 deg to 40 deg or phi_f         0.030 m rad
gz_30       GZ at an angle of heel >= 30 deg (largest there)    0.20 m
phi_max     angle of the maximum GZ                              25 deg
gm0         initial metacentric height GM0                      0.35 m
==========  =================================================  ==========

phi_f is the downflooding angle (lower edges of openings that cannot be
closed weathertight immersed). Same figures: 46 CFR 28.570 (US fishing
vessels), whose wording matches the IS Code's. Not evaluated here: the severe
wind and rolling (weather) criterion of part B 2.1.4, which needs the windage
area and roll parameters of the vessel.

Angles are radians inside (``heel_rad``), GZ in metres, areas in m rad.
Areas integrate a shape-preserving cubic (PCHIP) through the given points,
so the curve need not be sampled exactly at 30 and 40 degrees; the maximum
(angle and value) is the best sample refined by a parabola through it and its
neighbours. Sample at 5 degrees or finer for results to ~1e-3. "GZ at an
angle >= 30 deg" is the largest GZ of the given curve at or beyond 30 deg
(the wording of A 2.2.2), not capped at the downflooding angle.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..errors import InputError
from .stability import gz_curve

DEG = math.pi / 180.0


@dataclass(frozen=True)
class Criterion:
    """One criterion: ``attained >= required`` passes; ``margin`` is
    ``attained / required - 1`` (negative when failed)."""

    name: str
    clause: str
    description: str
    required: float
    attained: float
    unit: str

    @property
    def passed(self) -> bool:
        return bool(self.attained >= self.required)

    @property
    def margin(self) -> float:
        return self.attained / self.required - 1.0


@dataclass(frozen=True)
class CriteriaReport:
    """All criteria of a code for one GZ curve and GM."""

    code: str
    criteria: tuple[Criterion, ...]
    downflooding_rad: float | None = None

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.criteria)

    @property
    def governing(self) -> Criterion:
        """The criterion with the smallest margin."""
        return min(self.criteria, key=lambda c: c.margin)

    def __getitem__(self, name: str) -> Criterion:
        for c in self.criteria:
            if c.name == name:
                return c
        raise KeyError(name)

    def to_rows(self) -> list[dict]:
        return [
            {"name": c.name, "clause": c.clause, "description": c.description, "required": c.required,
             "attained": c.attained, "unit": c.unit, "pass": c.passed, "margin": c.margin}
            for c in self.criteria
        ]

    def to_dict(self) -> dict:
        g = self.governing
        return {"code": self.code, "passed": self.passed, "governing": g.name, "governing_margin": g.margin,
                "downflooding_rad": self.downflooding_rad, "criteria": self.to_rows()}

    def markdown(self, digits: int = 3) -> str:
        lines = ["| criterion | required | attained | pass | margin |", "|---|---|---|---|---|"]
        for c in self.criteria:
            lines.append(
                f"| {c.description} | {c.required:.{digits}f} {c.unit} | {c.attained:.{digits}f} {c.unit} | "
                f"{'yes' if c.passed else 'NO'} | {100 * c.margin:+.1f}% |"
            )
        return "\n".join(lines)


def _curve_arrays(gz_curve):
    if hasattr(gz_curve, "heel_rad") and hasattr(gz_curve, "gz_m"):
        heel, gz = gz_curve.heel_rad, gz_curve.gz_m
    else:
        try:
            heel, gz = gz_curve
        except (TypeError, ValueError):
            raise InputError("gz_curve",
                             "must be a GZ curve (heel_rad, gz_m) or an object with those attributes") from None
    try:
        heel = np.asarray(heel, dtype=float).ravel()
        gz = np.asarray(gz, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InputError("gz_curve", "heel_rad and gz_m must be numeric arrays") from None
    if heel.shape != gz.shape:
        raise InputError("gz_curve", f"heel_rad and gz_m differ in length ({heel.size} vs {gz.size})")
    if heel.size < 4:
        raise InputError("gz_curve.heel_rad", "needs at least 4 points")
    if not (np.all(np.isfinite(heel)) and np.all(np.isfinite(gz))):
        raise InputError("gz_curve", "contains NaN or infinite values")
    if np.any(np.diff(heel) <= 0):
        raise InputError("gz_curve.heel_rad", "must be strictly increasing")
    if abs(heel[0]) > 1e-9:
        raise InputError("gz_curve.heel_rad", f"must start at 0 (upright), starts at {heel[0]:g} rad")
    return heel, gz


def _max_on(heel: np.ndarray, gz: np.ndarray, f, lo: float) -> tuple[float, float]:
    """(angle, value) of the largest GZ at heel >= lo: the best sample (with
    the interpolated value at ``lo`` itself), refined by the vertex of the
    parabola through it and its neighbours when it is an interior peak."""
    m = heel > lo
    xs = np.concatenate([[lo], heel[m]])
    ys = np.concatenate([[float(f(lo))], gz[m]])
    i = int(np.argmax(ys))
    x, y = float(xs[i]), float(ys[i])
    if 0 < i < len(xs) - 1:
        x0, x1, x2 = xs[i - 1], xs[i], xs[i + 1]
        y0, y1, y2 = ys[i - 1], ys[i], ys[i + 1]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
        if a < 0:
            xv = -b / (2 * a)
            if x0 <= xv <= x2:
                c = y1 - a * x1 * x1 - b * x1
                x, y = float(xv), float(a * xv * xv + b * xv + c)
    return x, y


def is_code_2008_fishing(gz_curve, gm_m: float | None = None, downflooding_rad: float | None = None) -> CriteriaReport:
    """IS Code 2008 part B 2.1.3 intact criteria for a fishing vessel (L >= 24 m).

    Parameters
    ----------
    gz_curve : ``(heel_rad, gz_m)`` arrays (heel from 0, increasing, radians;
        righting lever in metres, positive righting) or an object with
        ``heel_rad`` and ``gz_m`` attributes (and optionally ``gm_m``).
    gm_m : initial metacentric height GM0 (m), corrected for free surfaces;
        taken from ``gz_curve.gm_m`` when not given.
    downflooding_rad : downflooding angle phi_f (rad); None = no opening
        floods before 40 deg.

    The curve must reach at least min(40 deg, phi_f). Returns a
    :class:`CriteriaReport` listing required, attained, pass and margin.
    """
    heel, gz = _curve_arrays(gz_curve)
    if gm_m is None:
        gm_m = getattr(gz_curve, "gm_m", None)
        if gm_m is None:
            raise InputError("gm_m", "is required (initial metacentric height, m)")
    try:
        gm = float(gm_m)
    except (TypeError, ValueError):
        raise InputError("gm_m", f"must be a number, got {gm_m!r}") from None
    if not math.isfinite(gm):
        raise InputError("gm_m", "must be finite")
    if downflooding_rad is not None:
        try:
            phi_f = float(downflooding_rad)
        except (TypeError, ValueError):
            raise InputError("downflooding_rad", f"must be a number, got {downflooding_rad!r}") from None
        if not (math.isfinite(phi_f) and 0.0 < phi_f <= math.pi / 2):
            raise InputError("downflooding_rad", f"must be in (0, pi/2] rad, got {downflooding_rad!r}")
    else:
        phi_f = math.inf
    phi40 = min(40.0 * DEG, phi_f)
    need = max(phi40, 30.0 * DEG)
    if heel[-1] < need - 1e-9:
        raise InputError("gz_curve.heel_rad", f"must reach at least {math.degrees(need):.1f} deg, reaches "
                                              f"{math.degrees(heel[-1]):.1f} deg")

    f = PchipInterpolator(heel, gz)
    a30 = float(f.integrate(0.0, 30.0 * DEG))
    a40 = float(f.integrate(0.0, phi40))
    a3040 = float(f.integrate(30.0 * DEG, phi40)) if phi40 > 30.0 * DEG else 0.0
    gz30 = _max_on(heel, gz, f, 30.0 * DEG)[1]
    phi_max_deg = math.degrees(_max_on(heel, gz, f, 0.0)[0])

    f_note = "" if math.isinf(phi_f) else f" (phi_f = {math.degrees(phi_f):.1f} deg)"
    crit = (
        Criterion("area_0_30", "A 2.2.1", "area under GZ 0-30 deg", 0.055, a30, "m rad"),
        Criterion("area_0_40", "A 2.2.1", "area under GZ 0-40 deg or phi_f" + f_note, 0.090, a40, "m rad"),
        Criterion("area_30_40", "A 2.2.1", "area under GZ 30-40 deg or phi_f" + f_note, 0.030, a3040, "m rad"),
        Criterion("gz_30", "A 2.2.2", "GZ at heel >= 30 deg", 0.20, gz30, "m"),
        Criterion("phi_max", "A 2.2.3", "angle of maximum GZ", 25.0, phi_max_deg, "deg"),
        Criterion("gm0", "B 2.1.3", "initial GM0 (fishing vessel)", 0.35, gm, "m"),
    )
    return CriteriaReport(code="IS Code 2008 B/2.1.3 (fishing vessels, L >= 24 m)", criteria=crit,
                          downflooding_rad=None if math.isinf(phi_f) else phi_f)


def limiting_kg_m(mesh, draft_m: float, kg_lo_m: float, kg_hi_m: float, heel_rad=None,
                  downflooding_rad: float | None = None, free_trim: bool = True, tol_m: float = 1e-3,
                  criteria=is_code_2008_fishing) -> tuple[float, str]:
    """Highest KG (m above keel) at which ``criteria`` are all met, at the
    displacement of the upright even-keel ``draft_m``, by bisection between
    ``kg_lo_m`` (must pass) and ``kg_hi_m`` (must fail) on full GZ curves
    (:func:`solvers.hull.stability.gz_curve`, 0-90 deg in 2.5 deg steps by
    default). Returns ``(kg_m, name of the criterion that limits it)``.
    Cost: about log2((hi - lo)/tol) GZ curves (10 for 1 m at 1 mm)."""
    lo, hi = float(kg_lo_m), float(kg_hi_m)
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InputError("kg_hi_m", f"must be finite and above kg_lo_m, got {kg_lo_m!r}, {kg_hi_m!r}")
    if not (math.isfinite(tol_m) and tol_m > 0 and (hi - lo) / tol_m <= 1e6):
        raise InputError("tol_m", "must be positive and at least 1e-6 of the KG bracket")
    phi = np.radians(np.arange(0.0, 90.0 + 1e-9, 2.5)) if heel_rad is None else np.asarray(heel_rad, float)

    def report(kg):
        return criteria(gz_curve(mesh, kg, phi, draft_m=draft_m, free_trim=free_trim),
                        downflooding_rad=downflooding_rad)

    if not report(lo).passed:
        raise InputError("kg_lo_m", f"the criteria are not met at KG {lo:g} m: no limiting KG in the bracket")
    r_hi = report(hi)
    if r_hi.passed:
        raise InputError("kg_hi_m", f"the criteria are still met at KG {hi:g} m: raise kg_hi_m")
    while hi - lo > tol_m:
        mid = 0.5 * (lo + hi)
        r = report(mid)
        if r.passed:
            lo = mid
        else:
            hi, r_hi = mid, r
    return lo, r_hi.governing.name
