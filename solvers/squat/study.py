"""A squat study: one ship, one canal, several track offsets.

:func:`run_squat_study` is what the CLI (``fairway squat --json``) and the
service call; its JSON-able answer is documented there. Offsets are the
lateral position of the ship's centre line from the canal centre line
(rectangular canal) or in the section's own y coordinate (polyline
section), positive to port.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError, require_finite, require_positive_finite
from ..hull.panelling import MESH_DENSITIES, panel_wetted_hull
from ..hull.vessel import Vessel, load_vessel
from .canal import RectangularCanal, check_offset, make_canal
from .double_body import DoubleBodySolver
from .free_surface import FreeSurfaceSquatSolver, section_limits
from .lifting import WAKE_LENGTH_LPP, check_drift, lifting_study
from .panelled_canal import PanelledCanalSolver
from .shallow_water import ChokedFlowError, ShallowWaterGrid
from .speeds import at_speeds, check_below_limit, check_free_surface_speeds, check_speeds, free_surface_at_speeds
from .squat import ShipParticulars, shallow_water_factor, squat_at_speed, squat_from_forces

MAX_OFFSETS = 1000
METHODS = ("double_body", "free_surface", "lifting")
#: Bracketing tolerance of the free-surface allowable-speed search (m/s).
ALLOWABLE_SPEED_TOL_M_S = 0.02
#: Points per elevation line in a free-surface result (the grid is resampled to at most this many).
MAX_ELEVATION_POINTS = 200
#: Clearance rule for the allowable-speed curve: hull side at least this
#: fraction of the beam from the wall (the study itself only refuses a hull
#: that touches a wall).
WALL_MARGIN_BEAM_FRACTION = 0.25


def _vessel(vessel):
    if isinstance(vessel, Vessel):
        return vessel
    return load_vessel(vessel)


def _offsets(offsets_m) -> list[float]:
    if isinstance(offsets_m, (int, float)):
        offsets_m = [offsets_m]
    try:
        vals = list(offsets_m)
    except TypeError:
        raise InputError("offsets_m", "must be a list of numbers") from None
    if not vals:
        raise InputError("offsets_m", "must contain at least one offset")
    if len(vals) > MAX_OFFSETS:
        raise InputError("offsets_m", f"at most {MAX_OFFSETS} offsets")
    return [check_offset(f"offsets_m[{i}]", v) for i, v in enumerate(vals)]


def prepare(vessel, canal, offsets_m, speed_m_s, gm_m, required_ukc_m, mesh, method="double_body", speeds_m_s=None):
    """Validate every input (the section's speed limit, which needs the hull's midship area, is
    checked by the study); returns (vessel, canal, offsets, ship particulars, speed)."""
    if method not in METHODS:
        raise InputError("method", f"must be one of {', '.join(METHODS)}, got {method!r}")
    speed = require_positive_finite("speed_m_s", speed_m_s)
    if mesh not in MESH_DENSITIES:
        raise InputError("mesh", f"must be one of {', '.join(MESH_DENSITIES)}, got {mesh!r}")
    canal = make_canal(canal)
    offsets = _offsets(offsets_m)
    if required_ukc_m is not None:
        try:
            ukc = float(required_ukc_m)
        except (TypeError, ValueError):
            raise InputError("required_ukc_m", f"must be a number, got {required_ukc_m!r}") from None
        if not math.isfinite(ukc) or ukc < 0:
            raise InputError("required_ukc_m", "must be a finite number >= 0")
    v = _vessel(vessel)
    T, B = v.draft_m, v.beam_m
    gm = gm_m if gm_m is not None else v.gm_m
    if gm is None:
        raise InputError("gm_m", "is required (the vessel definition gives no GM or KG)")
    gm = require_positive_finite("gm_m", gm)
    if isinstance(canal, RectangularCanal):
        if canal.depth_m <= T:
            raise InputError("canal.depth_m", f"must be greater than the draught {T:g} m, got {canal.depth_m:g}")
        if canal.width_m <= B:
            raise InputError("canal.width_m", f"must be greater than the beam {B:g} m, got {canal.width_m:g}")
        for i, y in enumerate(offsets):
            if abs(y) + 0.5 * B >= 0.5 * canal.width_m:
                raise InputError(
                    f"offsets_m[{i}]",
                    f"offset {y:g} m puts the hull side (B/2 = {0.5 * B:g} m) into the wall at "
                    f"{0.5 * canal.width_m:g} m",
                )
        depth_fr = canal.depth_m
    else:
        p = canal.points_y_z_m
        for i, y in enumerate(offsets):
            ys = np.linspace(y - 0.5 * B, y + 0.5 * B, 41)
            if ys[0] <= p[0, 0] or ys[-1] >= p[-1, 0]:
                raise InputError(f"offsets_m[{i}]", f"offset {y:g} m puts the hull outside the section")
            dmin = float(np.min(canal.depth_at(ys)))
            if dmin <= T:
                raise InputError(
                    f"offsets_m[{i}]",
                    f"at offset {y:g} m the bed under the hull is {dmin:g} m deep, not more than the draught {T:g} m",
                )
        depth_fr = canal.depth_for_froude_m
    if method != "free_surface":
        shallow_water_factor(speed, depth_fr)
    check_speeds(speeds_m_s, depth_fr, method)
    hs = v.upright_hydrostatics()  # T is v.draft_m: load_vessel has them when GM or KG is given
    ship = ShipParticulars(
        lpp_m=v.lpp_m, beam_m=B, draft_m=T, waterplane_area_m2=hs.waterplane_area_m2, sf_m3=hs.sf_m3,
        if_m4=hs.if_m4, displacement_m3=hs.displacement_m3, gm_m=gm,
    )
    return v, canal, offsets, ship, speed


def run_squat_study(vessel, canal, offsets_m, speed_m_s=1.0, gm_m=None, required_ukc_m=None, mesh="medium",
                    progress=None, *, speeds_m_s=None, include_panels: bool = False,
                    rho_kg_m3: float = RHO_SEA_WATER_KG_M3, g_m_s2: float = G_M_S2, method: str = "double_body",
                    free_surface: dict | None = None, drift_deg: float = 0.0,
                    wake_length_lpp: float | None = None) -> dict:
    """Squat of ``vessel`` in ``canal`` at each track offset.

    ``vessel``: catalogue name, vessel file path, definition dict or
    :class:`~solvers.hull.vessel.Vessel`. ``canal``: ``{"width_m": W,
    "depth_m": h}`` (either float('inf') or "inf") or ``{"points_y_z_m":
    [[y, z], ...]}``. ``offsets_m``: centre-line offsets (m, + to port).
    ``speed_m_s``: ship speed. ``gm_m``: for heel (default the vessel's).
    ``required_ukc_m``: adds the allowable speed per offset. ``mesh``:
    coarse | medium | fine (double-body panels). ``speeds_m_s``: more
    speeds, each offset's ``at_speeds`` (:mod:`solvers.squat.speeds`: the
    double body's one solve scaled by U^2, or each speed solved with the free
    surface). ``progress(done, total)`` is called after each offset.

    ``method``: ``"double_body"`` (rigid still-water plane, solved once at
    1 m/s and scaled by U^2, Tuck's factor beside) or ``"free_surface"``
    (:mod:`solvers.squat.free_surface`: solved at the speed itself with
    sinkage and trim fed back; ``free_surface`` may set the depth-averaged
    grid, :class:`~solvers.squat.shallow_water.ShallowWaterGrid`) or
    ``"lifting"`` (:mod:`solvers.squat.lifting`: the double body with a Kutta
    wake from the stern, at ``drift_deg`` (positive bow to port, forces in
    the ship's axes; ``wake_length_lpp`` optional), rectangular canals; the
    cross-flow drag reported apart, see :func:`~solvers.squat.lifting.lifting_study`).

    Returns a JSON-able dict: ``method``, ``n_panels``, ``n_unknowns``,
    ``timings_s``, ``critical_speed_m_s`` (Schijf), ``speed_limit_m_s``,
    ``results`` (one dict per offset with offset_m, F1_N..F3_N,
    F4_Nm..F6_Nm, sinkage_m, trim_rad, heel_rad, sinkage_fore_m,
    sinkage_aft_m, sinkage_heel_m, sinkage_max_m, keel_clearance_m,
    keel_clearance_corrected_m, shallow_water_factor, depth_froude, method,
    critical_speed_m_s, speed_limit_m_s, feedback_iterations, and with
    ``required_ukc_m`` allowable_speed_m_s, allowable_speed_limited_by,
    side_force_at_allowable_N, yaw_moment_at_allowable_Nm,
    allowable_speed_tolerance_m_s; free-surface results add
    ``free_surface_elevation``), plus the inputs echoed and the ship
    particulars used. Sign conventions: :mod:`solvers.squat.squat`.
    """
    t0 = time.perf_counter()
    v, canal, offsets, ship, speed = prepare(vessel, canal, offsets_m, speed_m_s, gm_m, required_ukc_m, mesh, method,
                                             speeds_m_s)
    speeds = [float(u) for u in speeds_m_s or ()]  # each checked by prepare
    if free_surface is not None and method != "free_surface":
        raise InputError("free_surface", "applies to method free_surface only")
    if method != "lifting":
        if require_finite("drift_deg", drift_deg) != 0.0:
            raise InputError("drift_deg", "a drift angle needs method lifting (the others have no circulation)")
        if wake_length_lpp is not None:
            raise InputError("wake_length_lpp", "applies to method lifting only")
    if method == "free_surface":
        out = _free_surface_study(v, canal, offsets, ship, speed, speeds, required_ukc_m, mesh, progress,
                                  free_surface, rho_kg_m3, g_m_s2)
    elif method == "lifting":
        drift, wake = check_drift(drift_deg, WAKE_LENGTH_LPP if wake_length_lpp is None else wake_length_lpp)
        out = lifting_study(v, canal, offsets, ship, speed, speeds, drift, wake, required_ukc_m, mesh, progress,
                            _limits(v, canal, ship, g_m_s2), rho_kg_m3, g_m_s2)
    else:
        out = _double_body_study(v, canal, offsets, ship, speed, speeds, required_ukc_m, mesh, progress,
                                 include_panels, rho_kg_m3, g_m_s2)
    out["timings_s"]["total"] = time.perf_counter() - t0
    out.update({
        "vessel": v.name, "canal": canal.to_dict(), "speed_m_s": speed, "speeds_m_s": speeds, "mesh": mesh,
        "rho_kg_m3": rho_kg_m3,
        "ship": {
            "lpp_m": ship.lpp_m, "beam_m": ship.beam_m, "draft_m": ship.draft_m, "gm_m": ship.gm_m,
            "displacement_m3": ship.displacement_m3, "waterplane_area_m2": ship.waterplane_area_m2,
            "sf_m3": ship.sf_m3, "if_m4": ship.if_m4,
        },
        "required_ukc_m": None if required_ukc_m is None else float(required_ukc_m),
    })
    return out


def run_lifting_study(vessel, canal, offsets_m, drift_deg: float = 0.0, speed_m_s: float = 1.0, gm_m=None,
                      required_ukc_m=None, mesh: str = "medium", wake_length_lpp: float = WAKE_LENGTH_LPP,
                      progress=None, *, rho_kg_m3: float = RHO_SEA_WATER_KG_M3, g_m_s2: float | None = None) -> dict:
    """:func:`solvers.squat.study.run_squat_study` with ``method="lifting"``:
    squat, side force and yaw moment with the Kutta wake at ``drift_deg``."""
    return run_squat_study(vessel, canal, offsets_m, speed_m_s, gm_m, required_ukc_m, mesh, progress,
                           rho_kg_m3=rho_kg_m3, g_m_s2=G_M_S2 if g_m_s2 is None else g_m_s2, method="lifting",
                           drift_deg=drift_deg, wake_length_lpp=wake_length_lpp)


def _bed_depth(canal, y: float, beam_m: float) -> float:
    """Water depth under the hull (m): the shallowest bed point under its beam."""
    if isinstance(canal, RectangularCanal):
        return canal.depth_m
    return float(np.min(canal.depth_at(np.linspace(y - 0.5 * beam_m, y + 0.5 * beam_m, 41))))


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _limits(v, canal, ship, g_m_s2) -> tuple[float, float]:
    """(critical Schijf speed, speed limit), m/s; inf where unbounded."""
    return section_limits(v.hull.mesh, ship, canal, g_m_s2)


def _double_body_study(v, canal, offsets, ship, speed, speeds, required_ukc_m, mesh, progress, include_panels,
                       rho_kg_m3, g_m_s2) -> dict:
    t = time.perf_counter()
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[mesh])
    timings = {"panelling": time.perf_counter() - t}

    if isinstance(canal, RectangularCanal):
        solver = DoubleBodySolver(wet, canal)
        description = "double-body Morino, canal by image Green function (hull panelled only)"
        depth_fr = canal.depth_m
    else:
        solver = PanelledCanalSolver(wet, canal)
        description = "double-body Morino, canal bed and banks panelled (sources)"
        depth_fr = canal.depth_for_froude_m
    critical, limit = _limits(v, canal, ship, g_m_s2)
    if not speed < limit:
        raise InputError("speed_m_s", f"{speed:g} m/s is at or above {limit:.4g} m/s, "
                                      f"0.9 x the section's critical (Schijf) speed {critical:.4g} m/s")
    check_below_limit(speeds, critical, limit)
    results = []
    panels = []
    if isinstance(solver, DoubleBodySolver):  # the offsets on several threads (solve_offsets)
        solutions = solver.solve_offsets(offsets, 1.0)
    else:
        solutions = (solver.solve(offset_m=y, speed_m_s=1.0) for y in offsets)
    for k, (y, sol) in enumerate(zip(offsets, solutions, strict=True)):
        f = sol.forces(rho_kg_m3)
        bed = _bed_depth(canal, y, ship.beam_m)
        r = squat_from_forces(f, ship, depth_fr, y, speed, rho_kg_m3, g_m_s2, required_ukc_m, bed,
                              speed_cap_m_s=limit)
        r.critical_speed_m_s = critical
        r.speed_limit_m_s = limit
        results.append(r.to_dict())
        if speeds:
            results[-1]["at_speeds"] = at_speeds(f, ship, depth_fr, y, speeds, rho_kg_m3, g_m_s2, bed)
        if include_panels:
            panels.append({"cp": sol.cp.tolist(), "velocity_m_s": sol.velocity_m_s.tolist()})
        if progress is not None:
            progress(k + 1, len(offsets))
    stats = {}
    for k, val in solver.timings_s.items():
        if k in ("gmres_iterations", "wall_rank"):
            stats[k] = int(val)  # counts, not seconds
        else:
            timings[k] = float(val)
    out = {
        "method": "double_body",
        "method_description": description,
        "n_panels": int(solver.n_panels),
        "n_unknowns": int(solver.n_unknowns),
        "critical_speed_m_s": _finite_or_none(critical),
        "speed_limit_m_s": _finite_or_none(limit),
        "timings_s": timings,
        "solver_stats": stats,
        "results": results,
    }
    if include_panels:
        out["panels"] = {"centers_m": wet.centers.tolist(), "normals": wet.normals.tolist(), "by_offset": panels}
    return out


def _free_surface_study(v, canal, offsets, ship, speed, speeds, required_ukc_m, mesh, progress, grid_spec,
                        rho_kg_m3, g_m_s2) -> dict:
    grid = _grid(grid_spec, ShallowWaterGrid)
    solver = FreeSurfaceSquatSolver(v.hull.mesh, v.draft_m, ship, canal, MESH_DENSITIES[mesh], grid, rho_kg_m3, g_m_s2)
    solver.check_speed(speed)
    check_free_surface_speeds(solver, speeds)
    depth_fr = solver.mean_depth_m
    results = []
    start = (0.0, 0.0)
    for k, y in enumerate(offsets):
        try:
            flow = solver.solve(y, speed, start=start)
        except ChokedFlowError as exc:  # locally critical below the section's limit: a stated refusal
            raise InputError("speed_m_s", str(exc)) from None
        start = (flow.sinkage_m, flow.trim_rad)  # the next offset starts from this attitude
        bed = _bed_depth(canal, y, ship.beam_m)
        r = squat_at_speed(flow.forces, ship, depth_fr, y, speed, rho_kg_m3, g_m_s2, bed)
        r.method = "free_surface"
        r.critical_speed_m_s = solver.critical_speed_m_s
        r.speed_limit_m_s = solver.speed_limit_m_s
        r.feedback_iterations = flow.iterations
        if required_ukc_m is not None:
            _free_surface_allowable(solver, r, y, bed - ship.draft_m, float(required_ukc_m), start)
        d = r.to_dict()
        d["free_surface_elevation"] = elevation_lines(flow.flow)
        if speeds:
            d["at_speeds"] = free_surface_at_speeds(solver, y, speeds, bed, speed, (flow.sinkage_m, flow.trim_rad))
        results.append(d)
        if progress is not None:
            progress(k + 1, len(offsets))
    return {
        "method": "free_surface",
        "method_description": "3-D double body (Morino) with a non-linear depth-averaged free surface, "
                              "sinkage and trim fed back",
        "n_panels": int(MESH_DENSITIES[mesh]),
        "n_unknowns": int(solver.n_unknowns),
        "free_surface": grid.to_dict(),
        "critical_speed_m_s": _finite_or_none(solver.critical_speed_m_s),
        "speed_limit_m_s": _finite_or_none(solver.speed_limit_m_s),
        "timings_s": {k: float(val) for k, val in solver.timings_s.items()},
        "solver_stats": {},
        "results": results,
    }


def _grid(spec, cls):
    if spec is None:
        return cls()
    if not isinstance(spec, dict):
        raise InputError("free_surface", "must be an object with cells_per_lpp, cells_per_beam, truncation_lpp")
    extra = set(spec) - {"cells_per_lpp", "cells_per_beam", "truncation_lpp"}
    if extra:
        raise InputError("free_surface." + sorted(extra)[0], "unknown key; allowed: cells_per_lpp, cells_per_beam, "
                                                              "truncation_lpp")
    return cls(**spec)


def _free_surface_allowable(solver, r, y: float, static_clearance_m: float, required_ukc_m: float, start) -> None:
    """Allowable speed at offset y by a bracketing search over speed (the
    free-surface sinkage is not proportional to U^2): the largest U below the
    speed limit with static clearance - s_max(U) >= required, bracketed to
    ALLOWABLE_SPEED_TOL_M_S. The next speed is Newton's step on
    log s_max(log U), the local exponent from the last two speeds (2 at
    first: s_max ~ U^2), nudged inside the bracket to close it. Sets the
    allowable fields of ``r``."""
    sh = solver.ship
    margin = static_clearance_m - required_ukc_m
    top = solver.speed_limit_m_s * (1.0 - 1e-6)
    tol = ALLOWABLE_SPEED_TOL_M_S
    r.allowable_speed_tolerance_m_s = tol
    if margin <= 0:
        r.allowable_speed_m_s, r.allowable_speed_limited_by = 0.0, "static_clearance"
        r.side_force_at_allowable_N = r.yaw_moment_at_allowable_Nm = 0.0
        return
    state = {"u": r.speed_m_s, "s": start[0], "t": start[1]}

    def s_max(U):
        """Deepest-corner sinkage at U (m) and the result; inf where the flow chokes."""
        k = (U / state["u"]) ** 2  # start from the last attitude scaled as U^2
        try:
            flow = solver.solve(y, U, start=(state["s"] * k, state["t"] * k))
        except (ChokedFlowError, InputError):
            return math.inf, None
        state.update(u=U, s=flow.sinkage_m, t=flow.trim_rad)
        res = squat_at_speed(flow.forces, sh, solver.mean_depth_m, y, U, solver.rho, solver.g,
                             static_clearance_m + sh.draft_m)
        return res.sinkage_max_m, res

    lo, hi, res_lo = 0.0, math.inf, None
    last = (r.speed_m_s, r.sinkage_max_m)
    u = min(r.speed_m_s * math.sqrt(margin / max(r.sinkage_max_m, 1e-12)), top)
    while hi - lo > tol:
        sm, res = s_max(u)
        if sm <= margin:
            lo, res_lo = u, res
            if u >= top:
                break
        else:
            hi = u
        if 0 < sm < math.inf:
            n = 2.0
            if last[1] > 0 and abs(u - last[0]) > 1e-9 * u:
                n = min(max(math.log(sm / last[1]) / math.log(u / last[0]), 1.0), 50.0)
            last = (u, sm)
            nxt = u * (margin / sm) ** (1.0 / n)
        else:
            nxt = 0.5 * (lo + min(hi, top))
        nxt = min(nxt, top)
        if nxt - lo < 0.5 * tol:
            nxt = lo + 0.9 * tol  # close the bracket from above
        if hi - nxt < 0.5 * tol:
            nxt = hi - 0.9 * tol
        if not lo < nxt < hi:
            nxt = 0.5 * (lo + min(hi, top))
        u = nxt
    if lo >= top:
        r.allowable_speed_m_s, r.allowable_speed_limited_by = lo, "speed_limit"
    else:
        r.allowable_speed_m_s, r.allowable_speed_limited_by = lo, "keel_clearance"
    r.side_force_at_allowable_N = 0.0 if res_lo is None else res_lo.F2_N
    r.yaw_moment_at_allowable_Nm = 0.0 if res_lo is None else res_lo.F6_Nm


def elevation_lines(flow, max_points: int = MAX_ELEVATION_POINTS) -> dict:
    """Free-surface elevation (m, + up) along both sides of the hull (the
    first free-surface cell outside the waterline at each station, port and
    starboard) and across the section at midship (free-surface cells only,
    None under the hull), from a :class:`~solvers.squat.shallow_water.ShallowWaterFlow`."""
    alpha, zeta = flow.alpha, flow.zeta_m
    wet = alpha >= 0.5
    cols = np.flatnonzero(wet.any(axis=1))
    port, stbd = [], []
    for i in cols:
        js = np.flatnonzero(wet[i])
        jp, jsb = min(js[-1] + 1, zeta.shape[1] - 1), max(js[0] - 1, 0)
        port.append(float(zeta[i, jp]))
        stbd.append(float(zeta[i, jsb]))
    step = max(1, int(math.ceil(len(cols) / max_points)))
    i_mid = int(np.argmin(np.abs(flow.x_m)))
    across = [None if alpha[i_mid, j] > 0.0 else float(zeta[i_mid, j]) for j in range(zeta.shape[1])]
    return {
        "x_m": [float(flow.x_m[i]) for i in cols[::step]],
        "port_m": port[::step],
        "starboard_m": stbd[::step],
        "midship_x_m": float(flow.x_m[i_mid]),
        "midship_y_m": [float(y) for y in flow.y_m],
        "midship_m": across,
    }


def allowable_speed_curve(vessel, canal, required_ukc_m, n_offsets: int = 25, gm_m=None, mesh="medium",
                          margin_beam_fraction: float = WALL_MARGIN_BEAM_FRACTION, progress=None) -> dict:
    """Allowable speed versus offset on a uniform grid of ``n_offsets`` from
    the centre line to the largest offset with the hull side at least
    ``margin_beam_fraction`` x B from the wall (rectangular canals).

    Each point: allowable_speed_m_s (keel clearance with the shallow-water
    factor, see :func:`solvers.squat.squat.allowable_speed`) and the side
    force and yaw moment at that speed."""
    v = _vessel(vessel)
    c = make_canal(canal)
    if not isinstance(c, RectangularCanal):
        raise InputError("canal", "the allowable-speed curve needs a rectangular canal")
    n = int(n_offsets)
    if n < 2 or n > MAX_OFFSETS:
        raise InputError("n_offsets", f"must be between 2 and {MAX_OFFSETS}")
    _, ymax = c.offset_limits_m(v.beam_m, margin_beam_fraction * v.beam_m)
    if not math.isfinite(ymax):
        ymax = 2.0 * v.beam_m
    if ymax < 0:
        raise InputError("canal.width_m", "the canal is too narrow for the wall clearance rule")
    offsets = list(np.linspace(0.0, ymax, n))
    study = run_squat_study(v, c, offsets, 1.0, gm_m, required_ukc_m, mesh, progress)
    study["wall_margin_m"] = margin_beam_fraction * v.beam_m
    study["curve"] = [
        {k: r[k] for k in ("offset_m", "allowable_speed_m_s", "allowable_speed_limited_by",
                           "side_force_at_allowable_N", "yaw_moment_at_allowable_Nm")}
        for r in study["results"]
    ]
    return study
