"""Free-surface squat: the 3-D double body with a non-linear shallow-water free surface.

A composite of two solutions of the same steady flow (matched asymptotics,
Van Dyke 1975; Tuck 1966 for the shallow-water outer flow):

* the **inner** 3-D double-body panel solution (rigid still-water plane:
  :class:`~solvers.squat.double_body.DoubleBodySolver`, or the panelled
  canal for sections), exact as F_nh -> 0 and carrying the hull's 3-D near
  field (bulb, bilge, keel clearance, the bank's image);
* the **outer** non-linear depth-averaged flow
  (:mod:`solvers.squat.shallow_water`) with its free surface: the drop of
  the water level in the confined section, the local narrowing between hull
  and bank, blockage and choking towards the critical (Schijf) speed;
* minus their **common part**, the same depth-averaged flow with a rigid
  lid (linear in U^2), which the double body already contains.

    F(U) = U^2 F_db(1 m/s) + F_sw(U) - U^2 F_sw,lid(1 m/s)

Each is solved with the wetted hull at its sunk and trimmed attitude (the
double body re-panelled, the depth-averaged hull re-cast), and sinkage and
trim are iterated, rho g (A_w s + S_f t) = -F3, rho g (S_f s + I_f t) = -F5,
until both change by less than :data:`FEEDBACK_RTOL`. Speeds are accepted
below :func:`speed_limit_m_s`; docs/squat-free-surface.md has the
derivation, validity and validation.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError
from ..hull.clip import clip_below
from ..hull.hydrostatics import to_water_frame
from ..hull.mesh import Mesh
from ..hull.panelling import panel_wetted_hull
from .canal import RectangularCanal, SectionCanal
from .double_body import DoubleBodySolver
from .hydraulics import schijf_critical_speed_m_s
from .panelled_canal import PanelledCanalSolver
from .shallow_water import ChokedFlowError, ShallowWaterFlow, ShallowWaterGrid, ShallowWaterSolver
from .squat import ShipParticulars, sinkage_trim

#: Speeds are accepted up to this fraction of the section's critical (Schijf) speed.
CRITICAL_SPEED_FRACTION = 0.9
#: ... and up to this depth Froude number (on the mean depth): beyond it the
#: non-dispersive shallow-water flow misses the transcritical physics.
MAX_DEPTH_FROUDE = 0.8
FEEDBACK_RTOL = 0.005
MAX_FEEDBACK_ITERATIONS = 15
#: The patch must reach this many decay lengths past the hull (open water
#: abeam L / beta, ahead and astern min(L, beta W / pi) / beta ... see
#: :meth:`FreeSurfaceSquatSolver.check_patch`).
DECAY_LENGTHS = 2.0


def _section(canal) -> tuple[float, float, float, float, object]:
    """(wetted area m^2, waterline breadth m, mean depth m, [y_lo, y_hi], h(y)) of a finite canal."""
    if isinstance(canal, RectangularCanal):
        if not math.isfinite(canal.depth_m):
            raise InputError("canal.depth_m", "the free-surface method needs a finite depth (shallow water); "
                                              "use method double_body in deep water")
        h, W = canal.depth_m, canal.width_m
        area = h * W if math.isfinite(W) else math.inf
        return area, W, h, (-0.5 * W, 0.5 * W), (lambda y: np.full_like(np.asarray(y, float), h))
    if isinstance(canal, SectionCanal):
        p = canal.points_y_z_m
        return canal.area_m2, canal.width_m, canal.depth_for_froude_m, (float(p[0, 0]), float(p[-1, 0])), canal.depth_at
    raise InputError("canal", "must be a RectangularCanal or SectionCanal")


def midship_area_m2(hull_mesh, draft_m: float, lpp_m: float) -> float:
    """Largest immersed sectional area of the hull upright at ``draft_m`` (m^2)."""
    from .slender_body import sectional_curves  # noqa: PLC0415 slender_body builds its numba ufuncs at import (0.2 s); only the midship area needs it

    return float(np.max(sectional_curves(hull_mesh, draft_m, lpp_m, n_stations=101).area_m2))


def section_limits(hull_mesh, ship: ShipParticulars, canal, g_m_s2: float = G_M_S2) -> tuple[float, float]:
    """(critical speed, speed limit) in m/s of ``ship`` in ``canal``: Schijf's
    limiting speed (sqrt(g h) in open water, inf in deep water) and the
    accepted limit, the lower of CRITICAL_SPEED_FRACTION x that and
    MAX_DEPTH_FROUDE on the mean depth."""
    if not math.isfinite(canal.depth_m):
        return math.inf, math.inf
    area, breadth, mean_depth, _, _ = _section(canal)
    if math.isfinite(area):
        crit = schijf_critical_speed_m_s(area, breadth, midship_area_m2(hull_mesh, ship.draft_m, ship.lpp_m), g_m_s2)
    else:
        crit = math.sqrt(g_m_s2 * mean_depth)
    return crit, min(CRITICAL_SPEED_FRACTION * crit, MAX_DEPTH_FROUDE * math.sqrt(g_m_s2 * mean_depth))


@dataclass
class FreeSurfaceFlow:
    """Free-surface squat at one offset and speed: composite ``forces``
    (F1..F3 N, F4..F6 N m, signs of FlowSolution.forces) at ``speed_m_s``,
    with the parts ``forces_double_body`` (U^2 F_db) and
    ``forces_free_surface`` (F_sw - U^2 F_sw,lid); the converged
    ``sinkage_m`` (down) and ``trim_rad`` (by the head), the feedback
    ``iterations`` and their ``history`` [(s, t), ...], and the
    depth-averaged ``flow`` at the final attitude (elevations)."""

    offset_m: float
    speed_m_s: float
    forces: np.ndarray
    forces_double_body: np.ndarray
    forces_free_surface: np.ndarray
    sinkage_m: float
    trim_rad: float
    iterations: int
    history: list
    flow: ShallowWaterFlow


class FreeSurfaceSquatSolver:
    """Free-surface squat of one hull in one canal (module docstring).

    ``hull_mesh``: the closed hull, ship frame (x from midship, z up from
    the keel); ``draft_m`` its midship draught at rest; ``ship`` the
    waterplane particulars for the feedback; ``n_panels`` the double-body
    panel count; ``grid`` the depth-averaged resolution."""

    def __init__(self, hull_mesh, draft_m: float, ship: ShipParticulars, canal, n_panels: int,
                 grid: ShallowWaterGrid | None = None, rho_kg_m3: float = RHO_SEA_WATER_KG_M3,
                 g_m_s2: float = G_M_S2):
        self.hull_mesh = hull_mesh
        self.draft_m = float(draft_m)
        self.ship = ship
        self.canal = canal
        self.n_panels = int(n_panels)
        self.grid = grid or ShallowWaterGrid()
        self.rho = float(rho_kg_m3)
        self.g = float(g_m_s2)
        self.area_m2, self.breadth_m, self.mean_depth_m, self.y_range_m, self.bed_depth = _section(canal)
        self.critical_speed_m_s, self.speed_limit_m_s = section_limits(hull_mesh, ship, canal, g_m_s2)
        self.timings_s: dict[str, float] = {"double_body": 0.0, "shallow_water": 0.0, "panelling": 0.0}
        self.n_unknowns = 0
        v = np.asarray(hull_mesh.vertices)
        self._extent = (float(v[:, 0].min()), float(v[:, 0].max()), float(v[:, 1].min()), float(v[:, 1].max()))
        self._lid_lu = (None, None)  # (offset, LU of its depth-averaged rigid-lid operator): the preconditioner

    def check_speed(self, speed_m_s: float, field: str = "speed_m_s") -> float:
        U = float(speed_m_s)
        lim = self.speed_limit_m_s
        if not U < lim:
            raise InputError(field, f"{U:g} m/s is at or above the free-surface method's limit {lim:.4g} m/s "
                                    f"(the lower of {CRITICAL_SPEED_FRACTION:g} x the critical (Schijf) speed "
                                    f"{self.critical_speed_m_s:.4g} m/s and depth Froude number {MAX_DEPTH_FROUDE:g})")
        self.check_patch(U)
        return U

    def check_patch(self, speed_m_s: float) -> None:
        """Refuse a truncation that cannot hold the disturbance at this speed:
        it decays over L / beta abeam in open water and over
        min(L, beta W / pi) / beta ahead and astern (beta = sqrt(1 - F_nh^2))."""
        L = self.ship.lpp_m
        fr2 = speed_m_s ** 2 / (self.g * self.mean_depth_m)
        beta = math.sqrt(max(1.0 - fr2, 1e-12))
        W = self.breadth_m
        along = min(L, beta * W / math.pi) / beta if math.isfinite(W) else L / beta
        need = DECAY_LENGTHS * along
        if not math.isfinite(W):
            need = max(need, DECAY_LENGTHS * L / beta)
        have = self.grid.truncation_lpp * L
        if have < need:
            raise InputError("free_surface.truncation_lpp",
                             f"{self.grid.truncation_lpp:g} ship lengths cannot hold the free-surface disturbance at "
                             f"{speed_m_s:g} m/s (depth Froude {math.sqrt(fr2):.3f}): at least {need / L:.2f} needed")

    # --- one attitude -----------------------------------------------------------------------
    def _meshes(self, sinkage_m: float, trim_rad: float):
        T = self.draft_m + sinkage_m
        panels = panel_wetted_hull(self.hull_mesh, T, n_panels=self.n_panels, trim_rad=trim_rad)
        wm = Mesh(to_water_frame(self.hull_mesh.vertices, T, 0.0, trim_rad), self.hull_mesh.faces, self.hull_mesh.name)
        fine = clip_below(wm, (0.0, 0.0, 1.0), 0.0).mesh
        return panels, fine

    def _double_body_forces(self, panels, offset_m: float) -> np.ndarray:
        if isinstance(self.canal, RectangularCanal):
            solver = DoubleBodySolver(panels, self.canal)
        else:
            solver = PanelledCanalSolver(panels, self.canal)
        sol = solver.solve(offset_m=offset_m, speed_m_s=1.0)
        self.n_unknowns = int(solver.n_unknowns)
        return sol.forces(self.rho)

    def forces_at(self, offset_m: float, speed_m_s: float, sinkage_m: float, trim_rad: float):
        """Composite forces at one attitude: (total, double-body part, free-surface part, flow)."""
        U = float(speed_m_s)
        t0 = time.perf_counter()
        panels, fine = self._meshes(sinkage_m, trim_rad)
        t1 = time.perf_counter()
        f_db = U * U * self._double_body_forces(panels, offset_m)
        t2 = time.perf_counter()
        sw = ShallowWaterSolver(fine, self.bed_depth, *self.y_range_m, self.ship.lpp_m, self.ship.beam_m,
                                offset_m, self.grid, self.g, extent_m=self._extent)
        at, lu = self._lid_lu
        if at != offset_m:
            lu = sw.lid_factor()
            self._lid_lu = (offset_m, lu)
        lid = sw.solve(U, free_surface=False, rho_kg_m3=self.rho, preconditioner=lu)
        try:
            flow = sw.solve(U, free_surface=True, rho_kg_m3=self.rho, phi0=lid.phi_m2_s.ravel(), preconditioner=lu)
        except ChokedFlowError as exc:
            raise ChokedFlowError(f"no subcritical free-surface flow at {U:g} m/s and offset {offset_m:g} m "
                                  f"(sinkage {sinkage_m:.3g} m): {exc}") from None
        t3 = time.perf_counter()
        self.timings_s["panelling"] += t1 - t0
        self.timings_s["double_body"] += t2 - t1
        self.timings_s["shallow_water"] += t3 - t2
        f_fs = flow.forces - lid.forces
        return f_db + f_fs, f_db, f_fs, flow

    # --- feedback ---------------------------------------------------------------------------
    def solve(self, offset_m: float, speed_m_s: float, start: tuple[float, float] = (0.0, 0.0), *,
              enforce_limit: bool = True) -> FreeSurfaceFlow:
        """Squat at ``offset_m`` (m, + to port) and ``speed_m_s`` with sinkage
        and trim fed back: the attitude x = (s, t) is re-solved until the
        re-solve G(x) reproduces it within FEEDBACK_RTOL (s and t each);
        the next attitude is Broyden's secant step on G(x) - x (the plain
        step x <- G(x) first), so that 2-4 re-solves suffice.
        ``enforce_limit=False`` (validation only) skips :meth:`check_speed`."""
        U = self.check_speed(speed_m_s) if enforce_limit else float(speed_m_s)
        sh = self.ship
        x = np.array([float(start[0]), float(start[1])])
        B = -np.eye(2)  # Jacobian estimate of R(x) = G(x) - x
        prev = None
        history = []
        for it in range(1, MAX_FEEDBACK_ITERATIONS + 1):
            f, f_db, f_fs, flow = self.forces_at(offset_m, U, float(x[0]), float(x[1]))
            gx = np.array(sinkage_trim(f[2], f[4], sh.waterplane_area_m2, sh.sf_m3, sh.if_m4, self.rho, self.g))
            history.append((float(gx[0]), float(gx[1])))
            res = gx - x
            # trim is judged by what it does at the perpendiculars, (L/2) dt, against the larger of
            # its own (L/2) t and the sinkage: a near-zero trim's relative change is re-panelling noise
            t_floor = 2.0 * abs(gx[0]) / sh.lpp_m
            if abs(res[0]) <= FEEDBACK_RTOL * abs(gx[0]) and abs(res[1]) <= FEEDBACK_RTOL * max(abs(gx[1]), t_floor):
                return FreeSurfaceFlow(offset_m=float(offset_m), speed_m_s=U, forces=f, forces_double_body=f_db,
                                       forces_free_surface=f_fs, sinkage_m=float(gx[0]), trim_rad=float(gx[1]),
                                       iterations=it, history=history, flow=flow)
            if prev is not None:
                dx, dr = x - prev[0], res - prev[1]
                denom = float(dx @ dx)
                if denom > 0:
                    B = B + np.outer(dr - B @ dx, dx) / denom
            prev = (x.copy(), res.copy())
            try:
                step = -np.linalg.solve(B, res)
            except np.linalg.LinAlgError:
                step = res
            x = x + step
        raise InputError("speed_m_s", f"sinkage and trim did not settle within {MAX_FEEDBACK_ITERATIONS} re-solves at "
                                      f"{U:g} m/s, offset {offset_m:g} m (last {x[0]:.4g} m, {x[1]:.3g} rad)")
