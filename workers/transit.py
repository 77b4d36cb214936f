"""Body of a transit-plan job: the stored request -> ``solvers.transit.TransitPlan``.

The request is the definition the API accepted (``app.core.transits``) with
``vessel_ref``; :func:`app.core.transits.transit_source` turns it back into what
the library loads. Every per-leg solve is cached under
``FAIRWAY_HOME/cache/transit`` (shared with ``fairway transit`` and the
other workers), so a re-run after a lost worker, or another plan with another
window or tide within the solved levels, solves nothing again. Progress is
the legs fully solved; each solve also checks the lease (a cancelled plan
stops at its next solve). On success the departures are written to
``transit_departures`` (replacing a previous attempt's rows), the minimum net
clearance per leg and departure to ``plot_data`` (``transit-clearance``, for
the heat map) and the rest of the answer (legs, windows, max draught,
solves, timings, counts) to ``jobs.result``, all in one fenced transaction.
"""
from __future__ import annotations

import time
from typing import Any

import numpy as np
from sqlalchemy import delete

from app.core.db import database
from app.core.models import Job, PlotDatum, TransitDeparture, utcnow
from app.core.transits import cache_dir, transit_source
from app.core.vessels import api_field
from solvers.errors import InputError
from solvers.transit import TransitPlan

from .jobstate import jsonable
from .plot_data import transit_clearance_payload, write_row
from .runner import JobContext


def solver_source(ctx: JobContext) -> dict[str, Any]:
    """The definition ``load_transit`` takes, the vessel resolved (``app.core.transits.transit_source``)."""
    with database(ctx.settings).session() as session:
        job = session.get_one(Job, ctx.job_id)
        return transit_source(session, job.org_id, dict(job.request), ctx.settings)


def summary(answer: dict[str, Any]) -> dict[str, Any]:
    """``jobs.result``: the plan's answer without its departures, with their counts."""
    deps = answer["departures"]
    out = {k: v for k, v in answer.items() if k != "departures"}
    out["n_departures"] = len(deps)
    out["n_go"] = sum(bool(d["go"]) for d in deps)
    return out


def run(ctx: JobContext) -> dict[str, Any]:
    """Solve the plan's legs (or read them from the cache), evaluate every departure, store them."""
    source = solver_source(ctx)
    t0 = time.perf_counter()
    try:
        plan = TransitPlan(source, cache_dir=cache_dir(ctx.settings), progress=lambda what: ctx.heartbeat.check(),
                           legs_progress=ctx.progress)
        answer = plan.result()
    except InputError as exc:  # name the field as the request does (route.2.speed_m_s)
        raise InputError(api_field(exc.field), exc.rule) from exc
    answer["timings_s"]["total"] = time.perf_counter() - t0
    ev = plan.evaluate()
    add_window_clearances(answer, ev)
    save(ctx, answer["departures"], transit_clearance_payload(plan.transit, ev))
    return summary(answer)


def add_window_clearances(answer: dict[str, Any], evaluation: dict) -> None:
    """Each leg's ``window_min_net_ukc_m`` and ``window_max_net_ukc_m``: the lowest and highest over
    the departures of the leg's minimum static net clearance (m; null where not solvable)."""
    net = np.asarray(evaluation["leg_min_net_ukc_m"], dtype=float)
    for j, leg in enumerate(answer["legs"]):
        col = net[:, j]
        lo, hi = float(np.min(col)), float(np.max(col))
        leg["window_min_net_ukc_m"] = lo if np.isfinite(lo) else None
        leg["window_max_net_ukc_m"] = hi if np.isfinite(hi) else None


def save(ctx: JobContext, departures: list[dict], clearance: dict) -> None:
    """Replace the job's departure rows and its clearance row, fenced by the lease."""
    table = TransitDeparture.__table__
    rows = [{"job_id": ctx.job_id, "departure_index": i, "go": bool(d["go"]), "payload": jsonable(d)}
            for i, d in enumerate(departures)]
    with ctx.lease.db.engine.begin() as conn:
        ctx.lease._fenced_update(conn, heartbeat_at=utcnow())
        conn.execute(delete(table).where(table.c.job_id == ctx.job_id))
        if rows:
            conn.execute(table.insert(), rows)
        write_row(conn, ctx.job_id, PlotDatum.TRANSIT_CLEARANCE, clearance)
