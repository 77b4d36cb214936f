"""Squat of each offset at a list of ship speeds (``speeds_m_s``), speeds in m/s.

``double_body``: the flow is linear in U and every force scales with U^2
(:mod:`solvers.squat.squat`), so one offset's forces at 1 m/s give the
sinkage, trim, heel, the sinkage at the perpendiculars and the deepest
corner and the keel clearance at every speed without another solve
(:func:`at_speeds`). ``free_surface``: sinkage is not proportional to U^2,
so each speed is solved (:func:`free_surface_at_speeds`, the start attitude
chained from the previous speed), at most :data:`MAX_FREE_SURFACE_SPEEDS`.
Every speed must be below the section's speed limit (``speed_limit_m_s``,
:func:`check_below_limit`), and for the double body keep the depth Froude
number below :data:`~solvers.squat.squat.MAX_DEPTH_FROUDE`.
"""
from __future__ import annotations

from ..errors import InputError, require_positive_finite
from .shallow_water import ChokedFlowError
from .squat import shallow_water_factor, squat_at_speed, squat_from_forces

#: Longest ``speeds_m_s`` list of a double-body study (each speed is a few microseconds; the bound keeps answers small).
MAX_SPEEDS = 50
#: Longest ``speeds_m_s`` list of a free-surface study (each speed is a solve of seconds to a minute per offset).
MAX_FREE_SURFACE_SPEEDS = 10
#: Largest speed accepted, m/s (about 97 kn: above any displacement ship; beyond it the numbers only overflow).
MAX_SPEED_M_S = 50.0
#: The fields of a :class:`~solvers.squat.squat.SquatResult` reported at each speed.
SPEED_FIELDS = ("speed_m_s", "sinkage_m", "trim_rad", "heel_rad", "sinkage_fore_m", "sinkage_aft_m",
                "sinkage_heel_m", "sinkage_max_m", "keel_clearance_m", "keel_clearance_corrected_m",
                "shallow_water_factor", "depth_froude", "F2_N", "F6_Nm")


def _field(i: int) -> str:
    return f"speeds_m_s[{i}]"


def check_speeds(speeds_m_s, depth_froude_m: float, method: str = "double_body") -> list[float]:
    """The speeds as floats (none: an empty list); InputError naming ``speeds_m_s`` for a list
    too long for ``method``, or ``speeds_m_s[i]`` for a speed not in (0, MAX_SPEED_M_S] or, for
    the double body, at or above the depth Froude limit. The section's speed limit is
    :func:`check_below_limit` (it needs the hull's midship area)."""
    if speeds_m_s is None:
        return []
    if isinstance(speeds_m_s, (str, bytes)) or not hasattr(speeds_m_s, "__len__"):
        raise InputError("speeds_m_s", "must be a list of speeds in m/s")
    cap = MAX_FREE_SURFACE_SPEEDS if method == "free_surface" else MAX_SPEEDS
    if len(speeds_m_s) > cap:
        rule = f"at most {cap} speeds"
        if method == "free_surface":
            rule += (f" with method free_surface (each speed is a free-surface solve per offset; "
                     f"method double_body takes up to {MAX_SPEEDS})")
        raise InputError("speeds_m_s", rule)
    out = []
    for i, u in enumerate(speeds_m_s):
        u = require_positive_finite(_field(i), u)
        if u > MAX_SPEED_M_S:
            raise InputError(_field(i), f"must be at most {MAX_SPEED_M_S:g} m/s, got {u:g}")
        if method != "free_surface":
            shallow_water_factor(u, depth_froude_m, field=_field(i))
        out.append(u)
    return out


def check_below_limit(speeds_m_s: list[float], critical_speed_m_s: float, speed_limit_m_s: float) -> None:
    """InputError naming ``speeds_m_s[i]`` for the first speed at or above the section's
    ``speed_limit_m_s`` (:func:`solvers.squat.free_surface.section_limits`)."""
    for i, u in enumerate(speeds_m_s):
        if not u < speed_limit_m_s:
            raise InputError(_field(i), f"{u:g} m/s is at or above the section's speed limit (speed_limit_m_s) "
                                        f"{speed_limit_m_s:.4g} m/s, 0.9 x the critical (Schijf) speed "
                                        f"{critical_speed_m_s:.4g} m/s or less")


def check_free_surface_speeds(solver, speeds_m_s: list[float]) -> None:
    """The free-surface solver's own refusal of each speed (its speed limit, a patch long enough
    for the disturbance at that speed), naming ``speeds_m_s[i]``."""
    for i, u in enumerate(speeds_m_s):
        solver.check_speed(u, field=_field(i))


def _row(result) -> dict:
    r = result.to_dict()
    return {k: r[k] for k in SPEED_FIELDS}


def at_speeds(forces_unit, ship, depth_m: float, offset_m: float, speeds_m_s: list[float], rho: float, g: float,
              bed_depth_m: float | None = None) -> list[dict]:
    """Double body: one JSON-able dict of :data:`SPEED_FIELDS` per speed, from the forces at 1 m/s
    (arguments as :func:`~solvers.squat.squat.squat_from_forces`)."""
    return [_row(squat_from_forces(forces_unit, ship, depth_m, offset_m, u, rho, g, None, bed_depth_m))
            for u in speeds_m_s]


def free_surface_at_speeds(solver, offset_m: float, speeds_m_s: list[float], bed_depth_m: float,
                           start_speed_m_s: float, start: tuple[float, float]) -> list[dict]:
    """Free surface: one dict of :data:`SPEED_FIELDS` per speed, each speed SOLVED by ``solver``
    (a :class:`~solvers.squat.free_surface.FreeSurfaceSquatSolver`) at ``offset_m``. Each solve
    starts from the previous speed's converged (sinkage m, trim rad), scaled by the square of the
    speed ratio; the first from ``start`` at ``start_speed_m_s`` (the offset's own solve)."""
    rows = []
    u_prev, (s, t) = float(start_speed_m_s), start
    for i, u in enumerate(speeds_m_s):
        k = (u / u_prev) ** 2
        try:
            flow = solver.solve(offset_m, u, start=(s * k, t * k))
        except ChokedFlowError as exc:  # locally critical below the section's limit: a stated refusal
            raise InputError(_field(i), str(exc)) from None
        except InputError as exc:
            raise InputError(_field(i), exc.rule) from None
        u_prev, s, t = u, flow.sinkage_m, flow.trim_rad
        rows.append(_row(squat_at_speed(flow.forces, solver.ship, solver.mean_depth_m, offset_m, u, solver.rho,
                                        solver.g, bed_depth_m)))
    return rows
