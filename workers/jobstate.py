"""Status transitions of the ``jobs`` table, each one an atomic compare-and-set.

The SQL row is the authority for a job's status and progress; Celery messages
only say "look at job X". Several workers, duplicate messages and several
reapers may touch the same row at once, so every transition is a single
``UPDATE ... WHERE <expected state>`` and whoever's UPDATE matched owns the
outcome:

``claim``  queued (or running with a stale heartbeat and held) -> running; attempts += 1.
           Returns a :class:`Lease` naming the attempt.
``Lease``  fenced writes of one attempt: heartbeat, progress, per-offset results,
           succeeded / failed. A write that matches no row means the attempt lost
           the job (cancelled by the API -> :class:`JobCancelled`; re-queued by a
           reaper or claimed by another worker -> :class:`LeaseLost`).
``Lease.release``   running -> queued, attempt not counted (worker shutting down).
``Lease.wait``      running, no task holds it now (a campaign whose realisations
                    are queued): ``waiting_since`` set; any beat of a task clears it.
``requeue_stale``   running with a stale heartbeat -> queued (or failed once the
                    attempts are used up or the attempt overran its time limit).
                    Only a *held* job's stale heartbeat is a lost lease and costs
                    an attempt; a *waiting* one is left alone while the queue moves
                    (waiting is not a fault) and re-queued free of charge when the
                    queue has stalled (its messages were lost).
``redispatch_due``  queued for too long -> queued with a fresh dispatch time.

Meaning of ``heartbeat_at``: for a running job the last sign of life of its
attempt (a task beating, or the moment its last task ended and it began to
wait); for a queued job the time it was last (re-)dispatched by a reaper
(null until then: ``created_at`` counts).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import timedelta

from sqlalchemy import and_, func, or_, select, update
from sqlalchemy.engine import Connection

from app.core.db import Database, upsert
from app.core.kinds import JobStatus
from app.core.models import Job, SquatOffsetResult, utcnow

from .liveness import held_by_dead, queue_stalled

jobs = Job.__table__
offset_results = SquatOffsetResult.__table__

#: Longest reason stored in ``jobs.error``, characters.
MAX_ERROR_CHARS = 2000


class JobCancelled(Exception):
    """The job was cancelled (by the API) while this attempt ran."""


class LeaseLost(Exception):
    """Another attempt owns the job now (a reaper re-queued it, another worker claimed it)."""


def jsonable(value):
    """``value`` with numpy scalars/arrays made plain and non-finite floats as None.

    JSON has no NaN or infinity (PostgreSQL's json type rejects them); a solver
    that means "no limit" must say so in its own terms, not with ``inf``.
    """
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy array / scalar
        return jsonable(value.tolist())
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    return value


def _reason(text: str) -> str:
    return text if len(text) <= MAX_ERROR_CHARS else text[: MAX_ERROR_CHARS - 3] + "..."


@dataclass(frozen=True)
class Lease:
    """Attempt ``attempt`` of job ``job_id`` by ``worker``; every write is fenced by all three."""

    db: Database
    job_id: str
    attempt: int
    worker: str

    def _fence(self):
        return and_(
            jobs.c.id == self.job_id,
            jobs.c.status == JobStatus.RUNNING,
            jobs.c.attempts == self.attempt,
            jobs.c.worker == self.worker,
        )

    def _fenced_update(self, conn: Connection, **values) -> None:
        n = conn.execute(update(jobs).where(self._fence()).values(**values)).rowcount
        if n != 1:
            raise self._why_lost(conn)

    def _why_lost(self, conn: Connection) -> Exception:
        row = conn.execute(
            select(jobs.c.status, jobs.c.attempts, jobs.c.worker).where(jobs.c.id == self.job_id)
        ).first()
        if row is None:
            return LeaseLost(f"job {self.job_id} no longer exists")
        if row.status == JobStatus.CANCELLED:
            return JobCancelled(f"job {self.job_id} was cancelled")
        return LeaseLost(
            f"job {self.job_id} is {row.status} at attempt {row.attempts} by {row.worker}; "
            f"attempt {self.attempt} by {self.worker} stops"
        )

    def _write(self, **values) -> None:
        with self.db.engine.begin() as conn:
            self._fenced_update(conn, **values)

    def beat(self) -> None:
        """Refresh the heartbeat: a task holds the job (raises JobCancelled / LeaseLost)."""
        self._write(heartbeat_at=utcnow(), waiting_since=None)

    def progress(self, done: int, total: int) -> None:
        """Record ``done`` of ``total`` units of work and beat."""
        self._write(progress_done=int(done), progress_total=int(total), heartbeat_at=utcnow(), waiting_since=None)

    def wait(self) -> None:
        """This task ends but the job goes on in tasks still queued: it waits, held by nobody."""
        now = utcnow()
        self._write(heartbeat_at=now, waiting_since=now)

    def save_offset_result(self, offset_index: int, offset_m: float, payload: dict) -> None:
        """Upsert the result for one offset, in one transaction with a fenced heartbeat.

        Idempotent: a re-run (or a duplicate message) overwrites the row keyed
        (job_id, offset_index) instead of adding one.
        """
        values = {
            "job_id": self.job_id,
            "offset_index": int(offset_index),
            "offset_m": float(offset_m),
            "payload": jsonable(payload),
        }
        with self.db.engine.begin() as conn:
            self._fenced_update(conn, heartbeat_at=utcnow())
            upsert(conn, offset_results, values, ["job_id", "offset_index"])

    def succeed(self, summary: dict | None = None) -> None:
        now = utcnow()
        values = {"status": JobStatus.SUCCEEDED, "finished_at": now, "heartbeat_at": now, "error": None,
                  "progress_done": jobs.c.progress_total}
        if summary is not None:
            values["result"] = jsonable(summary)
        self._write(**values)

    def release(self) -> None:
        """Give the job back (the worker is shutting down): queued again, this attempt not counted."""
        self._write(status=JobStatus.QUEUED, attempts=jobs.c.attempts - 1, worker=None, started_at=None,
                    heartbeat_at=utcnow(), waiting_since=None)

    def fail(self, reason: str) -> None:
        now = utcnow()
        self._write(status=JobStatus.FAILED, error=_reason(reason), finished_at=now, heartbeat_at=now)


@dataclass(frozen=True)
class Claim:
    """The outcome of :func:`claim`: a lease, or why there is none."""

    lease: Lease | None
    why: str = ""


def claim(db: Database, job_id: str, worker: str, task_id: str | None, heartbeat_timeout_s: float) -> Claim:
    """Start an attempt of ``job_id`` if it is queued (or running but abandoned).

    A job whose attempts are used up is failed here with its last reason.
    """
    now = utcnow()
    stale_before = now - timedelta(seconds=heartbeat_timeout_s)
    claimable = or_(
        jobs.c.status == JobStatus.QUEUED,
        and_(jobs.c.status == JobStatus.RUNNING, jobs.c.heartbeat_at < stale_before, jobs.c.waiting_since.is_(None)),
    )
    with db.engine.begin() as conn:
        row = conn.execute(
            update(jobs)
            .where(jobs.c.id == job_id, claimable, jobs.c.attempts < jobs.c.max_attempts)
            .values(status=JobStatus.RUNNING, attempts=jobs.c.attempts + 1, started_at=now, heartbeat_at=now,
                    finished_at=None, worker=worker, celery_task_id=task_id, progress_done=0,
                    waiting_since=None)
            .returning(jobs.c.attempts)
        ).first()
        if row is not None:
            return Claim(Lease(db, job_id, int(row.attempts), worker))
        current = conn.execute(
            select(jobs.c.status, jobs.c.attempts, jobs.c.max_attempts, jobs.c.worker).where(jobs.c.id == job_id)
        ).first()
        if current is None:
            return Claim(None, "no such job")
        if current.attempts >= current.max_attempts:
            n = conn.execute(
                update(jobs)
                .where(jobs.c.id == job_id, claimable, jobs.c.attempts >= jobs.c.max_attempts)
                .values(status=JobStatus.FAILED, finished_at=now,
                        error=f"gave up after {current.attempts} attempts (worker lost)")
            ).rowcount
            if n:
                return Claim(None, f"attempts used up ({current.attempts}); job failed")
        return Claim(None, f"job is {current.status} (attempt {current.attempts} by {current.worker})")


@dataclass(frozen=True)
class Redispatch:
    job_id: str
    kind: str
    time_limit_s: int


def requeue_stale(db: Database, heartbeat_timeout_s: float, grace_s: float, queue: str = "fairway",
                  idle_for_s: float = 20.0) -> tuple[list[Redispatch], list[str]]:
    """Take back running jobs whose heartbeat is older than ``heartbeat_timeout_s``.

    A *held* job (a task was running it: ``waiting_since`` null, or a dead
    process's row in ``workers`` names it) lost its lease: it is re-queued
    (returned for dispatch) unless its attempts are used up or the attempt
    outlived its time limit + ``grace_s`` (the hard limit killed it), then
    failed with the reason. A *waiting* job is not at fault: it stays as it is
    while ``queue`` moves, and is re-queued with the attempt not counted once
    every live process of ``queue`` has been idle for ``idle_for_s`` (its
    messages are gone). Returns (to dispatch, failed ids).
    """
    now = utcnow()
    stale_before = now - timedelta(seconds=heartbeat_timeout_s)
    stale = and_(jobs.c.status == JobStatus.RUNNING, jobs.c.heartbeat_at < stale_before)
    out: list[Redispatch] = []
    failed: list[str] = []
    with db.engine.connect() as conn:
        rows = conn.execute(
            select(jobs.c.id, jobs.c.kind, jobs.c.attempts, jobs.c.max_attempts, jobs.c.worker,
                   jobs.c.started_at, jobs.c.heartbeat_at, jobs.c.time_limit_s, jobs.c.waiting_since).where(stale)
        ).all()
    stalled = None
    for r in rows:
        lost_by = r.worker if r.waiting_since is None else held_by_dead(db, r.id, heartbeat_timeout_s)
        if lost_by is None:  # waiting in the queue
            if stalled is None:
                stalled = queue_stalled(db, queue, heartbeat_timeout_s, idle_for_s)
            if not stalled:
                continue
            values = dict(status=JobStatus.QUEUED, attempts=jobs.c.attempts - 1, heartbeat_at=now, worker=None,
                          started_at=None, waiting_since=None)
            where = and_(jobs.c.id == r.id, jobs.c.attempts == r.attempts, stale, jobs.c.waiting_since.isnot(None))
        else:
            overran = (r.started_at is not None
                       and (now - r.started_at).total_seconds() > r.time_limit_s + grace_s)
            if overran or r.attempts >= r.max_attempts:
                if overran:
                    reason = (f"time limit of {r.time_limit_s} s exceeded (attempt {r.attempts} on "
                              f"{lost_by} killed)")
                else:
                    reason = (f"gave up after {r.attempts} attempts: worker {lost_by} lost "
                              f"(no heartbeat since {r.heartbeat_at:%Y-%m-%dT%H:%M:%SZ})")
                values = dict(status=JobStatus.FAILED, error=_reason(reason), finished_at=now)
            else:
                values = dict(status=JobStatus.QUEUED, heartbeat_at=now, worker=None, waiting_since=None)
            where = and_(jobs.c.id == r.id, jobs.c.attempts == r.attempts, stale)
        with db.engine.begin() as conn:
            won = conn.execute(update(jobs).where(where).values(**values)).rowcount
        if won:
            (failed.append(r.id) if values["status"] == JobStatus.FAILED
             else out.append(Redispatch(r.id, r.kind, r.time_limit_s)))
    return out, failed


def redispatch_due(db: Database, queued_timeout_s: float) -> list[Redispatch]:
    """Queued jobs not picked up for ``queued_timeout_s``: claim a new dispatch time, return them."""
    now = utcnow()
    due = and_(
        jobs.c.status == JobStatus.QUEUED,
        func.coalesce(jobs.c.heartbeat_at, jobs.c.created_at) < now - timedelta(seconds=queued_timeout_s),
    )
    with db.engine.connect() as conn:
        rows = conn.execute(select(jobs.c.id, jobs.c.kind, jobs.c.time_limit_s).where(due)).all()
    out = []
    for r in rows:
        with db.engine.begin() as conn:
            won = conn.execute(update(jobs).where(jobs.c.id == r.id, due).values(heartbeat_at=now)).rowcount
        if won:
            out.append(Redispatch(r.id, r.kind, r.time_limit_s))
    return out

