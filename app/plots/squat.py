"""Figures of a squat study: allowable speed, sinkage and side force versus speed and track offset.

Input: a succeeded squat study as the service shows it (``GET
/v1/squat-studies/{id}``: ``request`` and ``result``, with ``result.offsets``
one dict per offset as :func:`solvers.squat.run_squat_study` returns them),
or the solver's own answer (``results`` instead of ``offsets``, the request
fields echoed). The per-offset forces and sinkages are at the study's
reference speed ``result.speed_m_s`` (1 m/s); the linear (double-body) model
scales every force and sinkage with U^2, and Tuck's shallow-water factor
1/sqrt(1 - F_nh^2), F_nh = U / sqrt(g h), is shown beside it as the
conservative estimate (as ``solvers.squat.squat`` and the paper's Figs 10-16
do). h is the canal depth (rectangular) or the section's mean depth A/W.

Figures (data function -> :class:`~app.plots.figure.PlotData`, figure
function -> ``matplotlib.figure.Figure``):

* :func:`allowable_speed_data`: the headline, allowable speed versus track
  offset for the required keel clearance (Fairway's deepest frame-box corner
  with the shallow-water factor), with the speeds at which Tuck (1966),
  ICORELS (1980) and Huuska/Guliev (1976) predict the same squat (found with
  ``scipy.optimize.brentq`` on s(U) = h - T - K_min; the formulas themselves
  are in :mod:`solvers.squat.empirical`, which has no inversion);
* :func:`sinkage_speed_data`: sinkage versus speed per offset, linear and
  with the shallow-water factor (the paper's Figs 10-13);
* :func:`sinkage_offset_data`: sinkage amidships and of the deepest corner
  versus offset at one speed (Figs 14-15);
* :func:`side_force_data`: side force F2 and yaw moment F6 versus offset at
  one speed (Fig 16);
* :func:`pressure_data`: the pressure coefficient Cp = 1 - |v|^2 / U^2 on
  the wetted panels at one offset, port side, starboard side and bottom
  views (Figs 6-9), from the panels the worker stores in ``plot_data``
  (``workers/plot_data.py``). Cp does not depend on the speed in the
  linear double-body model.

Signs (docs/conventions.md): offsets and F2 positive to port, F6 positive
turning the bow to port, sinkage positive down (drawn downwards).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from scipy.optimize import brentq

from solvers.constants import G_M_S2
from solvers.errors import InputError
from solvers.hull.mesh import Mesh
from solvers.squat import MAX_DEPTH_FROUDE, RectangularCanal, empirical, make_canal, shallow_water_factor
from solvers.squat.free_surface import CRITICAL_SPEED_FRACTION
from solvers.squat.free_surface import MAX_DEPTH_FROUDE as FS_MAX_DEPTH_FROUDE

from .figure import KNOT_M_S, Panel, Patches, PlotData, PlotUnavailable, Series, draw

FAIRWAY = "Fairway panel method (double body)"
FAIRWAY_FREE_SURFACE = "Fairway free surface (double body + depth-averaged flow)"
FAIRWAY_LIFTING = "Fairway lifting (double body + Kutta wake)"
LINEAR = "linear, U^2"
SHALLOW = "with shallow-water factor"
#: offsets drawn in their own colour (tab10); more offsets cycle
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple",
          "tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan")
N_SPEEDS = 41
#: speed of the offset figures when the caller names none and no allowable speed is known (the paper's 5 m/s)
DEFAULT_SPEED_M_S = 5.0


@dataclass(frozen=True)
class SquatStudyView:
    """What the figures need of a stored squat study.

    ``offsets``: per-offset result dicts sorted by ``offset_m``;
    ``reference_speed_m_s``: the speed they hold (1 m/s); ``froude_depth_m``:
    h of F_nh (inf in deep water); ``static_clearance_m``: h - T under the
    ship for a rectangular canal (None for a section, whose bed varies
    across the track); ``required_ukc_m``: K_min or None."""

    vessel: str
    method: str
    mesh: str
    n_panels: int | None
    offsets: tuple[dict, ...]
    ship: dict
    canal: dict
    reference_speed_m_s: float
    froude_depth_m: float
    static_clearance_m: float | None
    required_ukc_m: float | None

    @classmethod
    def from_study(cls, result: dict[str, Any], request: dict[str, Any] | None = None) -> SquatStudyView:
        request = request or {}
        rows = result.get("offsets", result.get("results"))
        if not rows:
            raise PlotUnavailable("the result has no per-offset values")
        canal_def = result.get("canal") or request.get("canal")
        ship = result.get("ship")
        if not canal_def or not isinstance(ship, dict) or any(
                k not in ship for k in ("lpp_m", "beam_m", "draft_m", "displacement_m3")):
            raise PlotUnavailable("the stored result has no ship particulars or canal (stored by an older worker)")
        canal = make_canal(canal_def)
        static = canal.depth_m - ship["draft_m"] if isinstance(canal, RectangularCanal) else None
        kmin = result.get("required_ukc_m", request.get("required_ukc_m", request.get("required_keel_clearance_m")))
        return cls(
            vessel=str(result.get("vessel") or request.get("vessel") or ""),
            method=str(result.get("method") or ""),
            mesh=str(result.get("mesh") or request.get("mesh") or ""),
            n_panels=result.get("n_panels"),
            offsets=tuple(sorted(rows, key=lambda r: float(r["offset_m"]))),
            ship=dict(ship),
            canal=dict(canal_def),
            reference_speed_m_s=float(result.get("speed_m_s", 1.0)),
            froude_depth_m=float(canal.depth_for_froude_m),
            static_clearance_m=None if static is None or not math.isfinite(static) else float(static),
            required_ukc_m=None if kmin is None else float(kmin),
        )

    @property
    def free_surface(self) -> bool:
        return self.method == "free_surface"

    @property
    def source(self) -> str:
        """The method as the legends name it."""
        return {"free_surface": FAIRWAY_FREE_SURFACE, "lifting": FAIRWAY_LIFTING}.get(self.method, FAIRWAY)

    @property
    def offsets_m(self) -> tuple[float, ...]:
        return tuple(float(r["offset_m"]) for r in self.offsets)

    @property
    def speed_cap_m_s(self) -> float:
        """U at F_nh = MAX_DEPTH_FROUDE (inf in deep water): the model's limit."""
        h = self.froude_depth_m
        return MAX_DEPTH_FROUDE * math.sqrt(G_M_S2 * h) if math.isfinite(h) else math.inf

    def scale(self, speed_m_s: float) -> float:
        """(U / U_ref)^2: the linear scaling of forces and sinkages."""
        return (speed_m_s / self.reference_speed_m_s) ** 2

    def factor(self, speed_m_s: float, field: str = "speed_m_s") -> float:
        """Tuck's shallow-water factor at U (InputError naming ``field`` at F_nh >= 0.7)."""
        return shallow_water_factor(speed_m_s, self.froude_depth_m, field=field)

    def notes(self) -> tuple[str, ...]:
        panels = f", {self.n_panels} panels" if self.n_panels else ""
        h = self.froude_depth_m
        depth = f"h = {h:g} m" if math.isfinite(h) else "deep water"
        return (f"{self.vessel}: Lpp {self.ship['lpp_m']:g} m, B {self.ship['beam_m']:g} m, "
                f"T {self.ship['draft_m']:g} m; {depth}; {self.source}, {self.mesh} mesh{panels}.",)


def linear_view(result: dict, request: dict | None = None) -> SquatStudyView:
    """The view of a study whose values the figure scales with U^2 (and Tuck's factor): the
    double body's. PlotUnavailable for a free-surface study, whose values hold at its own speed
    only (its sinkage is not proportional to U^2)."""
    view = SquatStudyView.from_study(result, request)
    if view.free_surface:
        raise PlotUnavailable("a free-surface study holds its values at its own speed only (sinkage is not "
                              "proportional to U^2); this figure scales the double body's: see the free-surface "
                              "and allowable-speed figures")
    return view


def _color(i: int) -> str:
    return COLORS[i % len(COLORS)]


def _speed_grid(view: SquatStudyView, n: int = N_SPEEDS) -> list[float]:
    cap = view.speed_cap_m_s
    top = 0.999 * cap if math.isfinite(cap) else 2.0 * DEFAULT_SPEED_M_S
    return [top * i / (n - 1) for i in range(n)]


def default_speed_m_s(view: SquatStudyView) -> float:
    """Speed of the offset figures when none is asked for: the lowest allowable speed of the
    study if it has one (> 0), else 5 m/s, kept below the model's F_nh limit."""
    given = [r.get("allowable_speed_m_s") for r in view.offsets]
    speeds = [float(u) for u in given if u is not None and u > 0]
    u = min(speeds) if speeds else DEFAULT_SPEED_M_S
    return min(u, 0.95 * view.speed_cap_m_s)


def _check_speed(view: SquatStudyView, speed_m_s: float | None) -> float:
    if speed_m_s is None:
        return default_speed_m_s(view)
    u = float(speed_m_s)
    if not math.isfinite(u) or u <= 0:
        raise InputError("speed_m_s", "must be a finite number > 0")
    view.factor(u)  # F_nh limit
    return u


# --------------------------------------------------------------------------------------
# empirical estimates for the allowable-speed figure
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EmpiricalAllowableSpeed:
    """Speed (m/s) at which ``formula`` predicts the squat that leaves K_min under the keel;
    ``limited_by``: 'keel_clearance', 'depth_froude' (no root below the cap) or 'static_clearance'."""

    formula: str
    where: str
    channel: str
    allowable_speed_m_s: float
    limited_by: str


def empirical_allowable_speeds(view: SquatStudyView) -> list[EmpiricalAllowableSpeed]:
    """Tuck (1966) and ICORELS (1980) in open water of the canal's depth, and Huuska/Guliev (1976)
    with the canal's blockage (vertical banks): the U with s(U) = h - T - K_min (brentq).

    Empty for a section canal (the bed under the ship varies), deep water or no K_min. The
    formulas' squat grows monotonically with U, so a sign change on (0, U_cap) brackets the
    only root."""
    kmin = view.required_ukc_m
    if kmin is None or view.static_clearance_m is None or not math.isfinite(view.froude_depth_m):
        return []
    ship = view.ship
    L, B, T, vol = ship["lpp_m"], ship["beam_m"], ship["draft_m"], ship["displacement_m3"]
    h = view.froude_depth_m
    width = float(view.canal.get("width_m", "inf"))
    margin = view.static_clearance_m - kmin
    cap = view.speed_cap_m_s
    candidates = [
        (empirical.tuck, math.inf, "open water"),
        (empirical.icorels, math.inf, "open water"),
        (empirical.huuska_guliev, width, "canal"),
    ]
    out = []
    for formula, w, channel in candidates:
        if channel == "canal" and not math.isfinite(w):
            continue

        def squat(u: float, formula=formula, w=w):
            case = empirical.SquatCase(lpp_m=L, beam_m=B, draft_m=T, block_coefficient=vol / (L * B * T),
                                       speed_m_s=u, depth_m=h, channel_width_m=w)
            return formula(case)

        try:
            est = squat(cap)
        except InputError:
            continue
        if margin <= 0:
            u, why = 0.0, "static_clearance"
        elif est.sinkage_max_m <= margin:
            u, why = cap, "depth_froude"
        else:
            u = brentq(lambda v: squat(v).sinkage_max_m - margin, 0.0, cap, xtol=1e-6, rtol=1e-10)
            why = "keel_clearance"
        out.append(EmpiricalAllowableSpeed(est.name, est.where, channel, float(u), why))
    return out


# --------------------------------------------------------------------------------------
# data
# --------------------------------------------------------------------------------------
def allowable_speed_data(result: dict, request: dict | None = None) -> PlotData:
    """Allowable speed (m/s, knots on the right axis) versus track offset (m) for the required
    keel clearance: Fairway's per-offset ``allowable_speed_m_s`` (deepest frame-box corner,
    shallow-water factor, capped at F_nh = 0.7), the empirical formulas' speeds (offset-free
    lines) and the model's F_nh = 0.7 limit. PlotUnavailable without a required keel clearance."""
    view = SquatStudyView.from_study(result, request)
    if view.required_ukc_m is None or any("allowable_speed_m_s" not in r for r in view.offsets):
        raise PlotUnavailable("the study was run without required_ukc_m: no allowable speed")
    x = view.offsets_m
    span = (min(x), max(x)) if len(x) > 1 else (x[0] - 1.0, x[0] + 1.0)
    # null (JSON has no infinity): no keel-clearance limit at that offset, e.g. in deep water
    speeds = [math.inf if r["allowable_speed_m_s"] is None else float(r["allowable_speed_m_s"])
              for r in view.offsets]
    unbounded = sum(not math.isfinite(u) for u in speeds)  # deep water: no keel-clearance limit
    how = "solved at each speed (bracketing search)" if view.free_surface else SHALLOW
    series = [Series(f"{view.source}: deepest corner, {how}", x,
                     tuple(u if math.isfinite(u) else math.nan for u in speeds), view.source, "markers", _color(0))]
    styles = ("dashed", "dashed", "dashed")
    colors = ("tab:green", "tab:red", "tab:purple")
    for i, e in enumerate(empirical_allowable_speeds(view)):
        label = f"{e.formula}, {e.channel}, {e.where} squat"
        if e.limited_by == "depth_froude":
            label += " (no limit below F_nh 0.7)"
        series.append(Series(label, span, (e.allowable_speed_m_s,) * 2, e.formula, styles[i % 3], colors[i % 3]))
    cap = view.speed_cap_m_s
    if math.isfinite(cap) and not view.free_surface:
        series.append(Series(f"model limit F_nh = 0.7 ({cap:.2f} m/s)", span, (cap, cap),
                             "solvers.squat.MAX_DEPTH_FROUDE", "dotted", "0.4"))
    limit = result.get("speed_limit_m_s")
    if view.free_surface and limit is not None:
        series.append(Series(f"speed limit ({limit:.2f} m/s: the lower of {CRITICAL_SPEED_FRACTION:g} x the critical "
                             f"(Schijf) speed and F_nh = {FS_MAX_DEPTH_FROUDE:g})", span,
                             (limit, limit), "solvers.squat.free_surface.section_limits", "dotted", "0.4"))
    kmin = view.required_ukc_m
    panel = Panel(f"required keel clearance {kmin:g} m", "track offset from the canal centre line (+ port)", "m",
                  "allowable speed", "m/s", tuple(series), y_knots=True)
    notes = view.notes() + ("Empirical formulas ignore the track offset; Tuck gives the midship sinkage only.",)
    if unbounded:
        notes += (f"{unbounded} offset(s) without a finite allowable speed (no bed under the keel): not drawn.",)
    return PlotData(f"Allowable speed versus track offset: {view.vessel}", (panel,), notes)


SINKAGE_QUANTITIES = {
    "midship": ("sinkage_m", "sinkage amidships"),
    "deepest": ("sinkage_max_m", "sinkage of the deepest frame-box corner"),
}


def sinkage_speed_data(result: dict, request: dict | None = None, *, quantity: str = "midship",
                       n_speeds: int = N_SPEEDS) -> PlotData:
    """Sinkage (m, positive down) versus speed (m/s) per offset: linear (U^2) and with the
    shallow-water factor, up to F_nh = 0.7. ``quantity``: 'midship' (Figs 10-11) or 'deepest'
    (corner of the L x B x T frame box, Figs 12-13)."""
    if quantity not in SINKAGE_QUANTITIES:
        raise InputError("quantity", f"must be one of {', '.join(SINKAGE_QUANTITIES)}, got {quantity!r}")
    key, what = SINKAGE_QUANTITIES[quantity]
    view = linear_view(result, request)
    speeds = _speed_grid(view, n_speeds)
    linear, shallow = [], []
    for i, r in enumerate(view.offsets):
        y = float(r["offset_m"])
        s1 = float(r[key])
        lin = tuple(s1 * view.scale(u) for u in speeds)
        fac = tuple(v * view.factor(u) for v, u in zip(lin, speeds, strict=True))
        linear.append(Series(f"{FAIRWAY}, offset {y:g} m", tuple(speeds), lin, FAIRWAY, color=_color(i)))
        shallow.append(Series(f"{FAIRWAY}, offset {y:g} m", tuple(speeds), fac, FAIRWAY, color=_color(i)))
    kmin = view.required_ukc_m
    if key == "sinkage_max_m" and kmin is not None and view.static_clearance_m is not None:
        margin = view.static_clearance_m - kmin
        line = Series(f"squat leaving K_min = {kmin:g} m: h - T - K_min = {margin:.2f} m", (speeds[0], speeds[-1]),
                      (margin, margin), "request", "dotted", "0.4")
        linear.append(line)
        shallow.append(line)
    panels = (
        Panel(LINEAR, "speed", "m/s", f"{what} (+ down)", "m", tuple(linear), invert_y=True),
        Panel(SHALLOW + " 1/sqrt(1 - F_nh^2)", "speed", "m/s", f"{what} (+ down)", "m", tuple(shallow),
              invert_y=True),
    )
    return PlotData(f"{what[0].upper()}{what[1:]} versus speed: {view.vessel}", panels, view.notes())


def sinkage_offset_data(result: dict, request: dict | None = None, *, speed_m_s: float | None = None) -> PlotData:
    """Sinkage amidships and of the deepest corner (m, + down) versus track offset (m) at
    ``speed_m_s`` (default :func:`default_speed_m_s`), linear and with the shallow-water factor
    (Figs 14-15). InputError on ``speed_m_s`` <= 0 or at F_nh >= 0.7."""
    view = linear_view(result, request)
    u = _check_speed(view, speed_m_s)
    k, fac = view.scale(u), view.factor(u)
    x = view.offsets_m
    panels = []
    for key, what in SINKAGE_QUANTITIES.values():
        lin = tuple(float(r[key]) * k for r in view.offsets)
        panels.append(Panel(what, "track offset from the canal centre line (+ port)", "m", "sinkage (+ down)", "m", (
            Series(f"{FAIRWAY}, {LINEAR}", x, lin, FAIRWAY, "markers", _color(0)),
            Series(f"{FAIRWAY}, {SHALLOW}", x, tuple(v * fac for v in lin), FAIRWAY, "markers", _color(1)),
        ), invert_y=True))
    return PlotData(f"Sinkage versus track offset at {u:.2f} m/s ({u / KNOT_M_S:.1f} kn): {view.vessel}",
                    tuple(panels), view.notes())


def side_force_data(result: dict, request: dict | None = None, *, speed_m_s: float | None = None) -> PlotData:
    """Side force F2 (kN, + to port) and yaw moment F6 (MN m, + bow to port) versus track offset
    (m) at ``speed_m_s`` (default :func:`default_speed_m_s`), linear and with the shallow-water
    factor (Fig 16). A lifting study's are the potential part with the Kutta wake (ship's axes),
    and a third series adds the cross-flow drag (``F2_total_N``, ``F6_total_Nm``, also U^2)."""
    view = linear_view(result, request)
    u = _check_speed(view, speed_m_s)
    k, fac = view.scale(u), view.factor(u)
    x = view.offsets_m
    panels = []
    src = view.source
    lifting = view.method == "lifting"
    for key, total, what, unit, div in (("F2_N", "F2_total_N", "side force F2 (+ port)", "kN", 1e3),
                                        ("F6_Nm", "F6_total_Nm", "yaw moment F6 (+ bow to port)", "MN m", 1e6)):
        lin = tuple(float(r[key]) * k / div for r in view.offsets)
        series = [Series(f"{src}, {LINEAR}", x, lin, src, "markers", _color(0)),
                  Series(f"{src}, {SHALLOW}", x, tuple(v * fac for v in lin), src, "markers", _color(1))]
        if lifting:
            series.append(Series(f"{src} + cross-flow drag, {LINEAR}", x,
                                 tuple(float(r[total]) * k / div for r in view.offsets), src, "markers", _color(2)))
        panels.append(Panel(what.split(" (")[0], "track offset from the canal centre line (+ port)", "m", what, unit,
                            tuple(series)))
    notes = view.notes()
    drift = result.get("drift_deg", view.offsets[0].get("drift_deg"))
    if lifting and drift is not None:
        notes += (f"Drift {float(drift):g} deg (+ bow to port), forces in the ship's axes.",)
    return PlotData(f"Side force and yaw moment versus track offset at {u:.2f} m/s ({u / KNOT_M_S:.1f} kn): "
                    f"{view.vessel}", tuple(panels), notes)


#: views of the pressure figure: (title, normal component picking the panel, axes (x, y) of the drawing,
#: their labels); a panel goes to the view its outward normal points to most (port +y, starboard -y, bottom -z)
PRESSURE_VIEWS = (
    ("port side (panels facing port)", (1, 1.0), (0, 2), ("x (+ forward)", "z (water frame, + up)")),
    ("starboard side (panels facing starboard)", (1, -1.0), (0, 2), ("x (+ forward)", "z (water frame, + up)")),
    ("bottom (panels facing down), plan view: port up", (2, -1.0), (0, 1), ("x (+ forward)", "y (+ port)")),
)
#: Cp colour range: these percentiles of the offset's panel values (a few panels at the bow and stern
#: stagnation points would otherwise wash the scale out); values outside take the end colours
CP_PERCENTILES = (1.0, 99.0)


def _offset_index(view: SquatStudyView, request: dict, offset_m: float | None) -> int:
    """Index in the request's ``offsets_m`` of ``offset_m`` (default the first submitted);
    InputError naming ``offset_m`` when it is none of the study's offsets."""
    submitted = [float(y) for y in (request or {}).get("offsets_m", view.offsets_m)]
    if offset_m is None:
        return 0
    y = float(offset_m)
    for i, s in enumerate(submitted):
        if abs(s - y) <= 1e-6 * max(1.0, abs(s)):
            return i
    raise InputError("offset_m", f"must be one of the study's offsets ({', '.join(f'{s:g}' for s in submitted)} m), "
                                 f"got {y:g}")


def pressure_data(result: dict, request: dict | None, panels: dict | None, cp_rows: dict[int, dict], *,
                  offset_m: float | None = None) -> PlotData:
    """Cp on the hull at ``offset_m`` (one of the study's offsets; default the first submitted):
    three panels of coloured polygons (port side, starboard side, bottom; water frame, m) with a
    common colour bar. ``panels`` the stored ``squat-panels`` row, ``cp_rows`` {offset_index:
    ``squat-cp/<i>`` row}. PlotUnavailable when the study's worker stored no panels."""
    view = SquatStudyView.from_study(result, request)
    i = _offset_index(view, request or {}, offset_m)
    if view.method == "lifting":
        raise PlotUnavailable("a lifting study stores no hull pressure data (see its forces and Y', N')")
    if not panels or i not in cp_rows:
        raise PlotUnavailable("the study holds no hull pressure data (run by a worker that did not store panels)")
    mesh = Mesh(np.asarray(panels["vertices_m"], dtype=float), np.asarray(panels["faces"], dtype=int))
    cp = np.asarray([math.nan if v is None else v for v in cp_rows[i]["cp"]], dtype=float)
    if cp.shape != (mesh.n_panels,):
        raise PlotUnavailable(f"{cp.size} stored Cp values for {mesh.n_panels} panels")
    y = float(cp_rows[i]["offset_m"])
    finite = cp[np.isfinite(cp)]
    lo, hi = (float(v) for v in np.percentile(finite, CP_PERCENTILES))
    normals = mesh.normals
    choice = np.argmax(np.stack([sign * normals[:, axis] for _, (axis, sign), _, _ in PRESSURE_VIEWS]), axis=0)
    corners = mesh.vertices[mesh.faces]  # (n, 4, 3); triangles repeat their last corner
    out = []
    for k, (title, _, (a, b), (xl, yl)) in enumerate(PRESSURE_VIEWS):
        idx = np.flatnonzero(choice == k)
        polys = tuple(tuple((float(p[a]), float(p[b])) for p in corners[j]) for j in idx)
        patches = Patches(polys, tuple(float(v) for v in cp[idx]), "pressure coefficient Cp = 1 - |v|^2/U^2", "",
                          FAIRWAY, lo, hi)
        out.append(Panel(f"{title}, {idx.size} panels", xl, "m", yl, "m", (), patches=patches))
    notes = view.notes() + (
        f"Track offset {y:g} m (+ port). Cp of the steady double-body flow (speed-independent in the linear model). "
        "Axes not to scale.",
        f"Colour scale: percentiles {CP_PERCENTILES[0]:g}-{CP_PERCENTILES[1]:g} of the panels' Cp "
        f"[{lo:.3f}, {hi:.3f}]; all panels [{float(finite.min()):.3f}, {float(finite.max()):.3f}].")
    return PlotData(f"Hull pressure coefficient at offset {y:g} m: {view.vessel}", tuple(out), notes, n_cols=1,
                    width_in=10.0)


def free_surface_data(result: dict, request: dict | None = None, *, offset_m: float | None = None) -> PlotData:
    """Free-surface elevation (+ up) of a free-surface study at ``offset_m`` (one of the study's
    offsets; default the first submitted), at the study's speed: along both sides of the hull
    (the water next to the waterline, port and starboard, versus x + forward) and across the
    section at midship (versus y + port; a gap under the hull). Millimetres when the largest
    elevation is under 0.1 m (model scale), else metres. PlotUnavailable for a double-body
    study (a rigid still-water plane has no elevation)."""
    view = SquatStudyView.from_study(result, request)
    i = _offset_index(view, request or {}, offset_m)
    y = ((request or {}).get("offsets_m") or view.offsets_m)[i]
    row = next((r for r in view.offsets if abs(float(r["offset_m"]) - float(y)) <= 1e-6 * max(1.0, abs(y))), None)
    lines = None if row is None else row.get("free_surface_elevation")
    if not lines:
        how = "lifting (the double body's rigid still-water plane)" if view.method == "lifting" else \
            "double_body (rigid still-water plane)"
        raise PlotUnavailable(f"the study was run with method {how}: no free-surface elevation; submit it with "
                              "method free_surface")
    values = [z for z in (*lines["port_m"], *lines["starboard_m"], *lines["midship_m"]) if z is not None]
    unit, k = ("m", 1.0) if max((abs(z) for z in values), default=0.0) >= 0.1 else ("mm", 1e3)

    def scaled(zs):
        return tuple(None if z is None else z * k for z in zs)

    source = view.source
    x = tuple(lines["x_m"])
    along = Panel("along the hull (water beside the waterline)", "x (+ forward, from midship)", "m",
                  "elevation (+ up)", unit, (
                      Series(f"{source}: port side", x, scaled(lines["port_m"]), source, color=_color(0)),
                      Series(f"{source}: starboard side", x, scaled(lines["starboard_m"]), source, "dashed",
                             _color(1))))
    across = Panel(f"across the section at midship (x = {lines['midship_x_m']:.3g} m), gap: the hull",
                   "y (+ port, canal centre line 0)", "m", "elevation (+ up)", unit, (
                       Series(f"{source}: midship section", tuple(lines["midship_y_m"]), scaled(lines["midship_m"]),
                              source, color=_color(2)),))
    u = view.reference_speed_m_s
    notes = view.notes() + (
        f"Track offset {float(y):g} m (+ port), speed {u:.3g} m/s ({u / KNOT_M_S:.2f} kn), F_nh "
        f"{u / math.sqrt(G_M_S2 * view.froude_depth_m):.3f}; the drop of the level beside the hull is the "
        "return flow's.",)
    return PlotData(f"Free-surface elevation at offset {float(y):g} m: {view.vessel}", (along, across), notes)


#: figure name (as in the URLs) -> data function; those taking ``speed_m_s`` are in SPEED_FIGURES
DATA = {
    "allowable-speed": allowable_speed_data,
    "sinkage-speed": sinkage_speed_data,
    "sinkage-offset": sinkage_offset_data,
    "side-force": side_force_data,
}
SPEED_FIGURES = ("sinkage-offset", "side-force")


# --------------------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------------------
def allowable_speed_figure(result: dict, request: dict | None = None) -> Figure:
    return draw(allowable_speed_data(result, request))


def sinkage_speed_figure(result: dict, request: dict | None = None, *, quantity: str = "midship") -> Figure:
    return draw(sinkage_speed_data(result, request, quantity=quantity))


def sinkage_offset_figure(result: dict, request: dict | None = None, *, speed_m_s: float | None = None) -> Figure:
    return draw(sinkage_offset_data(result, request, speed_m_s=speed_m_s))


def side_force_figure(result: dict, request: dict | None = None, *, speed_m_s: float | None = None) -> Figure:
    return draw(side_force_data(result, request, speed_m_s=speed_m_s))


def free_surface_figure(result: dict, request: dict | None = None, *, offset_m: float | None = None) -> Figure:
    return draw(free_surface_data(result, request, offset_m=offset_m))
