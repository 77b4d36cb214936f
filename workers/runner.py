"""One attempt of one job: claim, heartbeat, run the body, record the outcome.

``run_job(job_id, body, task_id=...)`` is what every Celery task calls. The
body receives a :class:`JobContext` (the job's request, the lease and a
``progress`` callback) and returns the summary to store. Outcomes:

* body returns            -> ``succeeded``
* ``InputError``          -> ``failed``, ``error = "input error: <field>: <rule>"``
* :class:`JobFailure`     -> ``failed``, ``error`` its message (a stated reason, e.g. a non-finite result)
* soft time limit         -> ``failed``, ``error = "time limit of N s exceeded"``
* any other exception     -> ``failed``, ``error`` = :func:`internal_error` (the exception's own text
  can carry solver internals: it stays in the log, with the traceback)
* cancelled by the API    -> stays ``cancelled`` (the body stops at its next progress call)
* lost to another attempt -> nothing written (the other attempt owns the job)
* worker shutting down    -> ``queued`` again, attempt not counted, message re-sent
  (the cold shutdown SIGTERMs the pool process; billiard raises SystemExit in it)
* body returns :data:`DETACHED` -> stays ``running``, waiting (``Lease.wait``): the
  body handed the work to other tasks that finish the job under the same lease
  (a campaign's chord, ``workers/seakeeping.py``)

The exceptions' part of this is :class:`Outcome`, which the campaign's own tasks
(a realisation, the aggregation) use as well.
"""
from __future__ import annotations

import logging
import os
import socket
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from celery.exceptions import SoftTimeLimitExceeded
from sqlalchemy import select

from app.core import dispatch
from app.core.db import database
from app.core.kinds import JobStatus
from app.core.models import Job
from solvers.errors import InputError

from .config import WorkerSettings, load_worker_settings
from .heartbeat import Heartbeat
from .jobstate import JobCancelled, Lease, LeaseLost, claim

log = logging.getLogger(__name__)


def worker_name() -> str:
    """``host:pid`` of this process (the pool process running the task)."""
    return f"{socket.gethostname()}:{os.getpid()}"


@dataclass
class JobContext:
    job_id: str
    request: dict[str, Any]
    lease: Lease
    heartbeat: Heartbeat
    settings: WorkerSettings

    def progress(self, done: int, total: int) -> None:
        """Record progress; raises JobCancelled / LeaseLost when this attempt must stop."""
        self.heartbeat.check()
        self.lease.progress(done, total)


Body = Callable[[JobContext], "dict | None"]


class JobFailure(Exception):
    """The job cannot succeed for a reason worth telling the user (the message is shown as is)."""


def internal_error(job_id: str, where: str = "") -> str:
    """The error shown for an unexpected exception: stable text naming the job, never the exception's."""
    at = f" ({where})" if where else ""
    return (f"internal error{at}: the computation failed unexpectedly; the worker log has the details "
            f"under job {job_id}")

#: Returned by a body whose job other tasks finish under its lease (the job stays running).
DETACHED = object()


class Outcome:
    """Context manager: how an exception of a task's work under ``lease`` becomes the job's outcome
    (module docstring); :attr:`status` says what happened ("cancelled", "lost", "failed"; empty
    while the block has raised nothing).

    ``where`` (the part of the job this task runs: ``cell 0, realisation 1``) is named in every
    reason, ``stage`` (a step of the job: ``aggregation``) in stated and internal ones; ``time_limit``
    is the reason for a soft time limit (None: an unexpected exception like any other);
    ``field`` maps an input error's field to the request's terms; ``give_back=False`` lets a
    stopping pool process leave the job as it is (the reaper takes it back).
    """

    def __init__(self, lease: Lease, *, what: str = "job", where: str = "", stage: str = "",
                 time_limit: str | None = None, field: Callable[[str], str] = str, give_back: bool = True):
        self.lease = lease
        self.what = what
        self.where = where
        self.stage = stage
        self.time_limit = time_limit
        self.field = field
        self.give_back = give_back
        self.status = ""

    def __enter__(self) -> Outcome:
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc is None or not isinstance(exc, Exception):
            if isinstance(exc, SystemExit) and self.give_back:  # billiard turns SIGTERM into SystemExit
                _give_back(self.lease, self.lease.job_id)
            return False
        job = f"{self.what} {self.lease.job_id}"
        at = f" ({self.where})" if self.where else ""
        if isinstance(exc, JobCancelled):
            log.info("%s cancelled: attempt %d stopped%s", job, self.lease.attempt, at)
            self.status = "cancelled"
            return True
        if isinstance(exc, LeaseLost):
            log.warning("%s", exc)
            self.status = "lost"
            return True
        reason = self._reason(exc)
        try:
            self.lease.fail(reason)
        except (JobCancelled, LeaseLost) as lost:
            log.info("%s failed (%s) but was taken over: %s", job, reason, lost)
            self.status = "lost"
            return True
        log.info("%s failed: %s", job, reason)
        self.status = "failed"
        return True

    def _reason(self, exc: Exception) -> str:
        at = f" ({self.where})" if self.where else ""
        place = self.where or self.stage
        if isinstance(exc, InputError):
            return f"input error: {self.field(exc.field)}: {exc.rule}{at}"
        if isinstance(exc, JobFailure):
            return f"{exc} ({place})" if place else str(exc)
        if isinstance(exc, SoftTimeLimitExceeded) and self.time_limit is not None:
            return f"{self.time_limit}{at}"
        log.error("%s %s failed%s", self.what, self.lease.job_id, f" ({place})" if place else "",
                  exc_info=(type(exc), exc, exc.__traceback__))
        return internal_error(self.lease.job_id, place)


def run_job(job_id: str, body: Body, *, task_id: str | None = None,
            settings: WorkerSettings | None = None) -> str:
    """Run one attempt of ``job_id``; return what happened (for the Celery result / logs)."""
    settings = settings or load_worker_settings()
    db = database(settings)
    got = claim(db, job_id, worker_name(), task_id, settings.heartbeat_timeout_s)
    if got.lease is None:
        log.info("job %s not run: %s", job_id, got.why)
        return f"skipped: {got.why}"
    lease = got.lease
    with db.engine.connect() as conn:
        job = conn.execute(select(Job.request, Job.time_limit_s).where(Job.id == job_id)).one()
    log.info("job %s attempt %d started on %s", job_id, lease.attempt, lease.worker)
    with Outcome(lease, time_limit=f"time limit of {job.time_limit_s} s exceeded") as outcome:
        with Heartbeat(lease, settings.heartbeat_interval_s) as hb:
            summary = body(JobContext(job_id, dict(job.request), lease, hb, settings))
            hb.check()
        if summary is DETACHED:  # held by nobody until one of its tasks starts: waiting, not lost
            lease.wait()
            log.info("job %s attempt %d handed to its tasks", job_id, lease.attempt)
            return "detached"
        lease.succeed(summary)
        log.info("job %s succeeded", job_id)
        return JobStatus.SUCCEEDED
    return outcome.status


def _give_back(lease: Lease, job_id: str) -> None:
    """Shutdown: release the job and send it again so that the next worker starts it at once."""
    try:
        lease.release()
        with lease.db.engine.connect() as conn:
            kind, time_limit_s = conn.execute(select(Job.kind, Job.time_limit_s).where(Job.id == job_id)).one()
        dispatch.send(job_id, kind, time_limit_s)
        log.warning("job %s given back on shutdown (attempt %d not counted)", job_id, lease.attempt)
    except (JobCancelled, LeaseLost):
        pass
    except dispatch.DispatchError as exc:  # queued; a reaper re-sends it
        log.warning("job %s given back but not re-sent: %s", job_id, exc)
