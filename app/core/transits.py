"""Transit plans on the service side: accept (validate, cost, store), and read back departures.

The definition is the library's (``solvers.transit.load_transit``,
``docs/transits.md``); the service adds one rule, as for campaigns:
``vessel`` must be a catalogue name or one of the organisation's vessel ids
(never a file path or an inline definition, which could name a server file).
Every rule of the library, the tide-dependent ones included (a zero-length
leg, a leg too shallow at the highest tide of the window, a tide series not
covering the window plus the transit, a zero departure step), is checked
before anything is stored and answers 422 naming the field in dotted form
(``route.2.length_m``). Then the squat solver's own cheap input checks
(``solvers.squat.study.prepare``, no panelling: 100 legs in 0.03 s) on each
leg at the highest tide level of its lattice: a leg refused there (the depth
Froude number at or above the double body's limit, the hull outside the
section, a speed at or above the section's speed limit from Schijf's critical
speed, which needs the hull's midship area: tens of ms a leg) is refused at
every level, which would fail the job, so it is a 422 on
``route.i.speed_m_s`` (or the leg's field) now. What only the solve finds
(the free-surface method's refusals) still fails the job. The stored request is the definition as submitted
with ``vessel_ref`` (``{"catalogue": name}`` or ``{"id": id}``, hidden from
answers).

Budget and time limit (seconds), from what the plan will solve:

* squat: one solve per leg and tide level of the lattice (levels leaving
  less than ``DRY_MARGIN_M`` of water under the keel are not solved); at most
  :data:`MAX_SQUAT_SOLVES` in a plan (422 on ``squat.tide_step_m`` beyond,
  naming the count). A level counts ``MESH_WORK[mesh]`` units, times
  :data:`SECTION_WORK` for a polyline section (its banks are panelled: about
  5 s a coarse level against 1-2 s for a rectangle, docs/performance.md),
  and for ``method: free_surface`` the free-surface units of
  :func:`app.core.jobs.squat_offset_work` for one speed;
* wave response: one Capytaine table per depth ratio of
  ``hydrodynamics.depth_ratios`` (all of them counted when any leg has waves:
  an upper bound), :data:`HYDRO_DEPTH_S` seconds each at 300 panels and 12
  frequencies, scaled by (panels / 300)^2 x n_omega / 12 (measured 27 s a
  depth ratio on a loaded 2-core machine, docs/performance.md);

``time_limit_s = min(12 h, FAIRWAY_JOB_BASE_TIME_S + plans x (FAIRWAY_JOB_TIME_PER_UNIT_S
x squat units + hydro seconds))``, ``plans`` = 1, or 1 + ``MAX_RESOLVES`` with a
``max_draught`` (each re-plan solves the route again at a deeper draught): a runaway guard (60 s a coarse unit
against the 1-5 s measured), not an estimate. ``progress`` counts legs fully
solved (squat, and the wave response of a leg with waves) of the route's legs.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from solvers.errors import InputError
from solvers.hull.vessel import load_vessel
from solvers.squat.free_surface import section_limits
from solvers.squat.speeds import check_below_limit
from solvers.squat.study import prepare
from solvers.transit import load_transit
from solvers.transit.plan import LEVEL_MARGIN_M, MAX_RESOLVES
from solvers.transit.squat_grid import DRY_MARGIN_M, canal_at_level, lattice

from . import vessels
from .campaigns import campaign_source
from .errors import Conflict
from .jobs import DEFAULT_GRID_CELLS, FEEDBACK_SOLVES, MESH_WORK, add_queued
from .kinds import KINDS, JobKind, JobStatus
from .models import Job, TransitDeparture
from .pagination import decode_index_token, encode_index_token
from .settings import Settings

KIND = JobKind.TRANSIT_PLAN
MAX_TIME_LIMIT_S = KINDS[KIND].max_time_limit_s
#: Most squat solves (leg x tide level) one plan may ask for.
MAX_SQUAT_SOLVES = 2000
#: Work of a squat level in a polyline section relative to a rectangular canal (panelled banks).
SECTION_WORK = 3
#: Seconds allowed for one Capytaine table (one depth ratio) at 300 panels and 12 frequencies.
HYDRO_DEPTH_S = 600


def cache_dir(settings: Settings):
    """Where per-leg solves are cached (``FAIRWAY_HOME/cache/transit``), shared by the CLI and the workers."""
    return settings.home / "cache" / "transit"


def transit_source(session: Session, org_id: str, request: dict[str, Any], settings: Settings) -> dict[str, Any]:
    """The definition ``load_transit`` takes for a stored (or being accepted) request: ``vessel`` the
    catalogue name, or the organisation's stored definition with its mesh as the stored file's path."""
    return campaign_source(session, org_id, request, settings)  # the same vessel rule and resolution


def load_request(session: Session, org_id: str, request: dict[str, Any], settings: Settings):
    """``load_transit`` on a request with its ``vessel_ref`` (raises ``InputError`` with the library's field)."""
    return load_transit(transit_source(session, org_id, request, settings))


def squat_solves(transit) -> list[int]:
    """Per leg, the tide levels the plan will solve the squat at (the lattice of
    ``solvers.transit.plan.TransitPlan._solve_squat`` without the dry levels)."""
    tmax = max(transit.draught_fore_m, transit.draught_aft_m)
    out = []
    for i, leg in enumerate(transit.legs):
        lo, hi = transit.tide_range_m(i)
        levels = lattice(lo - LEVEL_MARGIN_M, hi + LEVEL_MARGIN_M, transit.squat.tide_step_m)
        out.append(int(sum(leg.charted_depth_m + z - tmax > DRY_MARGIN_M for z in levels)))
    return out


def check_legs_squat(transit) -> None:
    """The squat solver's cheap refusals of each leg at the top of its tide lattice (module
    docstring), as ``InputError`` naming the leg's field (``route[i].speed_m_s``)."""
    v = load_vessel(transit.vessel)
    v = replace(v, draft_m=transit.draught_mean_m, gm_m=transit.gm_m, kg_m=None)  # as squat_grid.solve_level
    tmax = max(transit.draught_fore_m, transit.draught_aft_m)
    for i, leg in enumerate(transit.legs):
        p = f"route[{i}]"
        lo, hi = transit.tide_range_m(i)
        top = float(lattice(lo - LEVEL_MARGIN_M, hi + LEVEL_MARGIN_M, transit.squat.tide_step_m)[-1])
        if leg.charted_depth_m + top - tmax <= DRY_MARGIN_M:
            fld = p + ".canal." + ("depth_m" if "depth_m" in leg.canal else "points_y_z_m")
            raise InputError(fld, f"at the highest tide level solved ({top:g} m) the water "
                                  f"({leg.charted_depth_m + top:.3f} m) leaves less than {DRY_MARGIN_M:g} m under the "
                                  f"deepest draught {tmax:g} m")
        try:
            v_leg, canal, _, ship, _ = prepare(v, canal_at_level(leg.canal, top), [leg.offset_m], leg.speed_m_s,
                                               transit.gm_m, None, transit.squat.mesh, transit.squat.method)
            # the section's Schijf limit is highest at the highest water: refused there, refused at every level
            check_below_limit([leg.speed_m_s], *section_limits(v_leg.hull.mesh, ship, canal))
        except InputError as exc:
            sub = {"speed_m_s": "speed_m_s", "speeds_m_s[0]": "speed_m_s", "offsets_m[0]": "offset_m"}.get(
                exc.field, exc.field)
            raise InputError(f"{p}.{sub}",
                             f"leg {leg.name!r} at the highest tide level ({top:g} m): {exc.rule}") from None


def squat_level_work(transit, leg) -> float:
    """Work units of one squat level of ``leg`` (module docstring)."""
    w = MESH_WORK[transit.squat.mesh]
    if transit.squat.method == "free_surface":
        grid = transit.squat.free_surface or {}
        cells = grid.get("cells_per_lpp", 100) * grid.get("cells_per_beam", 12)
        w = FEEDBACK_SOLVES * (w + (cells / DEFAULT_GRID_CELLS) ** 1.5)
    return w * (SECTION_WORK if "points_y_z_m" in leg.canal else 1)


def hydro_seconds(transit) -> float:
    """Seconds allowed for the wave response tables (module docstring)."""
    if not any(leg.waves is not None for leg in transit.legs):
        return 0.0
    h = transit.hydro
    return len(h.depth_ratios) * HYDRO_DEPTH_S * (h.panels / 300.0) ** 2 * h.n_omega / 12.0


def transit_time_limit_s(transit, settings: Settings) -> int:
    """``jobs.time_limit_s`` of a plan, s (module docstring)."""
    units = sum(n * squat_level_work(transit, leg) for n, leg in zip(squat_solves(transit), transit.legs, strict=True))
    # the maximum draught re-plans the whole route at up to MAX_RESOLVES draughts, each as costly as the plan
    plans = 1 + (MAX_RESOLVES if transit.max_draught_departure_s is not None else 0)
    t = settings.job_base_time_s + plans * (settings.job_time_per_unit_s * units + hydro_seconds(transit))
    return int(min(MAX_TIME_LIMIT_S, t))


def new_transit_job(session: Session, org_id: str, body: dict[str, Any], settings: Settings, *,
                    prefix: str = "") -> Job:
    """A queued transit-plan job (added to the session, not committed). Raises 422 problems naming the
    field (``prefix`` + the definition's dotted field, e.g. ``route.0.length_m``)."""
    ref = vessels.definition_vessel_ref(session, org_id, body, "a transit definition", prefix)
    try:
        transit = load_request(session, org_id, {**body, "vessel_ref": ref}, settings)
        check_legs_squat(transit)
    except InputError as exc:
        raise InputError(prefix + vessels.api_field(exc.field),
                                 vessels.without_server_paths(exc.rule, settings)) from None
    solves = sum(squat_solves(transit))
    if solves > MAX_SQUAT_SOLVES:
        raise InputError(f"{prefix}squat.tide_step_m", (
            f"the plan needs {solves} squat solves (legs x tide levels of the lattice), more than the "
            f"{MAX_SQUAT_SOLVES} allowed: a coarser tide_step_m, fewer legs or a shorter window"))
    stored = dict(body)
    stored["vessel_ref"] = ref
    return add_queued(session, org_id, KIND, stored, len(transit.legs), settings,
                      transit_time_limit_s(transit, settings))


# ------------------------------------------------------------------ reading back

def require_succeeded(job: Job) -> None:
    if job.status != JobStatus.SUCCEEDED:
        raise Conflict(f"transit plan {job.id} is {job.status}: its departures exist once it has succeeded",
                       code="plan-not-finished", title="Transit plan not finished")


def departure_out(row: TransitDeparture) -> dict[str, Any]:
    return {"index": row.departure_index, **row.payload}


def list_departures(session: Session, job: Job, *, page_size: int, page_token: str | None,
                    go: bool | None = None) -> dict[str, Any]:
    """A page of a succeeded plan's departures in time order (keyset on the index); ``go`` keeps one verdict."""
    require_succeeded(job)
    q = select(TransitDeparture).where(TransitDeparture.job_id == job.id)
    if go is not None:
        q = q.where(TransitDeparture.go == go)
    if page_token:
        q = q.where(TransitDeparture.departure_index > decode_index_token("d", page_token))
    rows = list(session.scalars(q.order_by(TransitDeparture.departure_index).limit(page_size + 1)))
    token = None
    if len(rows) > page_size:
        rows = rows[:page_size]
        token = encode_index_token("d", rows[-1].departure_index)
    return {"items": [departure_out(r) for r in rows], "next_page_token": token}


def all_departures(session: Session, job: Job) -> list[dict[str, Any]]:
    """Every departure of a succeeded plan, in time order (409 before)."""
    require_succeeded(job)
    rows = session.scalars(select(TransitDeparture).where(TransitDeparture.job_id == job.id)
                           .order_by(TransitDeparture.departure_index))
    return [departure_out(r) for r in rows]
