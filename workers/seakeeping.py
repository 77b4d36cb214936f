"""A seakeeping campaign on Celery: a coordinator, one task per realisation, a chord to aggregate.

Three tasks (names in ``workers/tasks.py``), all working on the SQL rows:

``fairway.run_seakeeping_campaign`` (the job's own message, :func:`run` via ``runner.run_job``)
    claims the job (attempt N by worker W), loads and checks the campaign,
    computes each loading's hydrodynamic database once (cached in
    ``FAIRWAY_HOME/cache/hydrodb``, shared by the realisation tasks), then sends
    a chord: one realisation task per realisation **not yet stored**,
    callback :func:`aggregate`. It returns :data:`workers.runner.DETACHED`:
    the job stays ``running``; the chord finishes it. With nothing left to run
    it aggregates at once.
``fairway.run_campaign_realisation`` (job, attempt, worker, cell, realisation)
    (``workers.realisation.run``) runs under the coordinator's lease (every write fenced by job status
    ``running``, attempt N and worker W): first a fenced heartbeat, so a
    cancelled job or one taken over by another attempt costs a message and no
    work; a realisation already stored is not run again. While it simulates
    a heartbeat thread beats the job row. The record is upserted on (job,
    cell, realisation) in one transaction with the fenced progress update
    (``progress_done`` = rows stored); realisation 0 also stores its
    downsampled time history in ``plot_data`` (``workers/plot_data.py``).
``fairway.aggregate_campaign`` (chord callback)
    with every realisation stored: ``summarise_cell`` per cell (upserted into
    ``campaign_cells``), ``campaign_limits`` and the Table-1 matrices into
    ``jobs.result``, job ``succeeded``. A realisation missing while the lease
    still holds (its task hit a database error) is sent again in a new chord,
    at most :data:`MAX_ROUNDS` rounds.

Failures: bad input found by the engine, an exception in a realisation or
its soft time limit fail the whole job with the reason and the cell
(``input error: <field>: <rule>``, ``time limit of N s per realisation
exceeded (cell c, realisation r)``; ``workers.runner.Outcome``, as for any
job); the remaining tasks then find the lease lost and skip. Cancel: the
API's status change stops every queued realisation at its first fenced
write; a running one finishes its simulation but cannot store it; stored
realisations are kept.

What a *stale* campaign means: ``heartbeat_at`` is refreshed by whichever
realisation task of the current attempt runs; when the coordinator and each
realisation end, the job is marked *waiting* (``jobs.waiting_since``: held by
no task) until the next task's first beat. Stale and held (a task of it was
running: the job not waiting, or a dead process's ``workers`` row names it) =
that task's worker died; the reaper re-queues the job as for any job (an
attempt counted), the next coordinator (attempt N+1) sends only the
realisations not stored, so a crashed worker costs the realisations it was
running, and the old attempt's leftover messages skip (lease lost). Stale and
waiting = its realisations are queued behind other work: no fault, the job
is left alone while any live worker of the queue is busy or warming; only
when every live worker has been idle for a while (the messages were lost: a
broker restarted empty) is it re-queued, the attempt not counted
(``workers.jobstate.requeue_stale``). A worker shut down cold gives the job
back at once (queued, attempt not counted, coordinator re-sent), like a
squat study.
"""
from __future__ import annotations

import logging
import time
from typing import Any

from celery import chord
from sqlalchemy import func, select
from sqlalchemy.exc import SQLAlchemyError

from app.core.broker import HARD_LIMIT_GRACE_S
from app.core.campaigns import cache_dir, load_request, realisation_time_limit_s
from app.core.db import database, upsert
from app.core.kinds import JobStatus
from app.core.models import CampaignCell, CampaignRealisation, Job, utcnow
from app.core.models import CampaignRealisation as R
from app.core.vessels import api_field
from solvers.errors import InputError
from solvers.seakeeping.campaign import _model_for
from solvers.seakeeping.version import engine_version
from solvers.stats.campaign import campaign_limits, summarise_cell, table1_matrices

from . import plot_data
from .celery_app import QUEUE, app
from .config import load_worker_settings
from .heartbeat import Heartbeat
from .jobstate import JobCancelled, Lease, LeaseLost, jsonable
from .runner import DETACHED, JobContext, JobFailure, Outcome

log = logging.getLogger(__name__)

#: Chord rounds under one lease before the aggregator gives up on missing realisations.
MAX_ROUNDS = 3
REALISATION_TASK = "fairway.run_campaign_realisation"
AGGREGATE_TASK = "fairway.aggregate_campaign"

_CAMPAIGNS: dict[str, Any] = {}
_CAMPAIGN_CACHE_SIZE = 4


# ------------------------------------------------------------------ helpers

def job_campaign(db, settings, job_id: str):
    """The job's validated :class:`solvers.seakeeping.campaign.Campaign`, cached in this process."""
    campaign = _CAMPAIGNS.get(job_id)
    if campaign is None:
        with db.session() as session:
            job = session.get(Job, job_id)
            if job is None:
                raise LookupError(f"job {job_id} no longer exists")
            campaign = load_request(session, job.org_id, dict(job.request), settings)
        if len(_CAMPAIGNS) >= _CAMPAIGN_CACHE_SIZE:
            _CAMPAIGNS.pop(next(iter(_CAMPAIGNS)))
        _CAMPAIGNS[job_id] = campaign
    return campaign


def _this_engine(record_column):
    """SQL: the stored record was made by this engine (``solvers.seakeeping.version``)."""
    return record_column["engine_version"].as_string() == engine_version()


def stored_keys(db, job_id: str) -> set[tuple[int, int]]:
    """(cell_index, realisation_index) of the job's realisations stored by this engine version; a
    row of another version (a job resumed after an upgrade) counts as missing and is recomputed."""
    with db.engine.connect() as conn:
        rows = conn.execute(select(R.cell_index, R.realisation_index)
                            .where(R.job_id == job_id, _this_engine(R.record))).all()
    return {(int(c), int(r)) for c, r in rows}


def missing_realisations(db, job_id: str, campaign) -> list[tuple[int, int]]:
    have = stored_keys(db, job_id)
    return [(c.index, r) for c in campaign.cells for r in range(campaign.realisations_per_cell)
            if (c.index, r) not in have]


def save_realisation(lease, cell_index: int, realisation_index: int, seed, record: dict,
                     plot_rows: dict[str, dict] | None = None) -> None:
    """Upsert one realisation's row (and its ``plot_rows``, {name: payload} of ``plot_data``) and set
    the job's progress to the rows stored, in one transaction fenced by the lease."""
    table = CampaignRealisation.__table__
    values = {"job_id": lease.job_id, "cell_index": int(cell_index), "realisation_index": int(realisation_index),
              "seed": jsonable(seed), "record": jsonable(record), "created_at": utcnow()}
    done = (select(func.count()).select_from(table)
            .where(table.c.job_id == lease.job_id, _this_engine(table.c.record)).scalar_subquery())
    with lease.db.engine.begin() as conn:
        upsert(conn, table, values, ["job_id", "cell_index", "realisation_index"])
        for name, payload in (plot_rows or {}).items():
            plot_data.write_row(conn, lease.job_id, name, payload)
        lease._fenced_update(conn, heartbeat_at=utcnow(), progress_done=done)


def _realisation_signature(job_id: str, lease, cell_index: int, realisation_index: int, soft_s: int):
    return app.signature(REALISATION_TASK,
                         args=[job_id, lease.attempt, lease.worker, cell_index, realisation_index, soft_s],
                         queue=QUEUE, soft_time_limit=soft_s, time_limit=soft_s + HARD_LIMIT_GRACE_S)


def send_round(lease, campaign, settings, missing: list[tuple[int, int]], round_: int) -> None:
    """Send one chord: a task per missing realisation, then :func:`aggregate` (round ``round_``)."""
    soft = realisation_time_limit_s(campaign.duration_s, settings)
    header = [_realisation_signature(lease.job_id, lease, c, r, soft) for c, r in missing]
    callback = app.signature(AGGREGATE_TASK, args=[lease.job_id, lease.attempt, lease.worker, round_], queue=QUEUE)
    # Result backends without native chords (the embedded default: Celery's database backend) poll
    # with ``celery.chord_unlock``, which by default retries for ever; a chord whose member died with
    # its worker never completes, so the polling is bounded by the job's time limit.
    interval_s = 1.0 if len(header) <= 50 else 5.0
    max_retries = int(_job_time_limit_s(lease) / interval_s) + 10
    chord(header)(callback, interval=interval_s, max_retries=max_retries)
    log.info("campaign %s attempt %d round %d: %d realisation(s) sent", lease.job_id, lease.attempt, round_,
             len(missing))


def _job_time_limit_s(lease) -> int:
    with lease.db.engine.connect() as conn:
        return int(conn.execute(select(Job.time_limit_s).where(Job.id == lease.job_id)).scalar_one())


def summarise(lease, campaign) -> dict[str, Any]:
    """Cell summaries (upserted into ``campaign_cells``), limits and matrices from the stored realisations,
    all of this engine version (JobFailure otherwise: never pooled across versions)."""
    t0 = time.perf_counter()
    with lease.db.engine.connect() as conn:
        rows = conn.execute(select(R.cell_index, R.realisation_index, R.record).where(R.job_id == lease.job_id)
                            .order_by(R.cell_index, R.realisation_index)).all()
    engine = engine_version()
    others = sorted({str(rec.get("engine_version")) for _c, _r, rec in rows if rec.get("engine_version") != engine})
    if others:
        raise JobFailure(f"stored realisations of engine version(s) {', '.join(others)} are not this engine's "
                           f"({engine}): not aggregated (a new attempt recomputes them)")
    by_cell: dict[int, list[dict]] = {}
    for c, _r, rec in rows:
        by_cell.setdefault(int(c), []).append(rec)
    summaries = [summarise_cell(campaign, cell, by_cell.get(cell.index, [])) for cell in campaign.cells]
    limits = campaign_limits(campaign, summaries)
    matrices = table1_matrices(campaign, summaries)
    table = CampaignCell.__table__
    with lease.db.engine.begin() as conn:
        lease._fenced_update(conn, heartbeat_at=utcnow())
        for cell, s in zip(campaign.cells, summaries, strict=True):
            upsert(conn, table, {"job_id": lease.job_id, "cell_index": cell.index, "kg_m": cell.kg_m,
                                 "hs_m": cell.hs_m, "tz_s": cell.tz_s, "heading_deg": cell.heading_deg,
                                 "summary": jsonable(s)}, ["job_id", "cell_index"])
    records = [rec for _c, _r, rec in rows]
    return {
        "n_cells": len(campaign.cells),
        "realisations_per_cell": campaign.realisations_per_cell,
        "n_realisations": len(records),
        "total_simulated_s": campaign.total_simulated_s,
        "engine_version": engine,
        "limits": jsonable(limits),
        "matrices": jsonable(matrices),
        "timings_s": {"realisations_wall": float(sum(rec.get("wall_s") or 0.0 for rec in records)),
                      "aggregate": time.perf_counter() - t0},
    }


# ------------------------------------------------------------------ coordinator (the job's own task)

def run(ctx: JobContext):
    """Coordinator: check the campaign, warm the hydrodynamic cache, send the chord (module docstring)."""
    db = database(ctx.settings)
    _CAMPAIGNS.pop(ctx.job_id, None)  # a new attempt reads the row afresh
    try:
        campaign = job_campaign(db, ctx.settings, ctx.job_id)
    except InputError as exc:
        raise InputError(api_field(exc.field), exc.rule) from exc
    total = campaign.n_realisations
    missing = missing_realisations(db, ctx.job_id, campaign)
    ctx.progress(total - len(missing), total)
    if not missing:
        return summarise(ctx.lease, campaign)
    if campaign.options.get("hydrodynamics"):
        _warm_hydrodynamics(ctx, campaign, missing)
    ctx.heartbeat.check()
    send_round(ctx.lease, campaign, ctx.settings, missing, 1)
    return DETACHED


def _warm_hydrodynamics(ctx: JobContext, campaign, missing) -> None:
    """Build the model of each loading still to run once, so that its hydrodynamic database is on disk
    before the realisation tasks (in other processes) need it."""
    kgs = sorted({campaign.cell(c).kg_m for c, _ in missing})
    for i, kg in enumerate(kgs):
        _model_for(campaign, kg, cache_dir(ctx.settings))
        ctx.heartbeat.check()
        log.info("campaign %s: hydrodynamics of loading %d/%d ready", ctx.job_id, i + 1, len(kgs))


# ------------------------------------------------------------------ between tasks

def wait(lease, outcome: str) -> str:
    """This task is done and the campaign goes on in queued tasks: mark it waiting (``Lease.wait``),
    so that a long queue ahead of them costs no attempt; return ``outcome``."""
    try:
        lease.wait()
    except (JobCancelled, LeaseLost):
        pass
    except SQLAlchemyError:  # the job then looks held: a stale heartbeat costs an attempt, as before
        log.warning("campaign %s: not marked waiting", lease.job_id, exc_info=True)
    return outcome


# ------------------------------------------------------------------ chord callback

def aggregate(job_id: str, attempt: int, worker: str, round_: int) -> str:
    """Chord callback: finish the campaign, or send the missing realisations again (module docstring)."""
    settings = load_worker_settings()
    db = database(settings)
    lease = Lease(db, job_id, int(attempt), worker)
    with Outcome(lease, what="campaign", stage="aggregation", field=api_field, give_back=False) as outcome:
        lease.beat()
        campaign = job_campaign(db, settings, job_id)
        missing = missing_realisations(db, job_id, campaign)
        if missing:
            if round_ >= MAX_ROUNDS:
                lease.fail(f"{len(missing)} realisation(s) not stored after {round_} rounds "
                           f"(first: cell {missing[0][0]}, realisation {missing[0][1]})")
                return JobStatus.FAILED
            send_round(lease, campaign, settings, missing, round_ + 1)
            return wait(lease, "resent")
        with Heartbeat(lease, settings.heartbeat_interval_s) as hb:
            summary = summarise(lease, campaign)
            hb.check()
        lease.succeed(summary)
        log.info("campaign %s succeeded", job_id)
        return JobStatus.SUCCEEDED
    return "lost" if outcome.status == "cancelled" else outcome.status  # not aggregated, whoever took it
