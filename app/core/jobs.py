"""Jobs on the API side: create (validated, committed, then enqueued), show, list, cancel.

Time limit of a squat study (seconds, one attempt)::

    time_limit_s = min(MAX_TIME_LIMIT_S,
                       job_base_time_s + job_time_per_unit_s * MESH_WORK[mesh] * len(offsets_m))

with ``MESH_WORK = {coarse: 1, medium: 6, fine: 34}``: (N / N_coarse)^2 for the
panel counts N of ``solvers.hull.panelling.MESH_DENSITIES`` (600, 1500, 3500),
the work of the dense influence matrices. The two settings are
``FAIRWAY_JOB_BASE_TIME_S`` (120: start-up, vessel load, numba compilation)
and ``FAIRWAY_JOB_TIME_PER_UNIT_S`` (60). Measured on one core: the DTC at
two offsets took 2.2 s coarse (608 panels) and 4.3 s medium (1530 panels) in
all, so the limit is a runaway guard with a wide margin, not an estimate.
``MAX_TIME_LIMIT_S`` (12 h) is the longest time the dispatcher accepts.

A ``method: free_surface`` study solves each offset at the speed itself,
re-panelling the hull at each sinkage and trim, so an offset's units are::

    FEEDBACK_SOLVES * speeds * (MESH_WORK[mesh] + (cells / DEFAULT_GRID_CELLS)^1.5)

``FEEDBACK_SOLVES`` (16) the solver's most re-solves (15) and the rigid-lid one,
``speeds`` 1 + len(speeds_m_s) (each of them solved), plus
``SPEED_SEARCH_SPEEDS`` (10) with a required keel clearance (the allowable
speed's bracketing search to 0.02 m/s below a speed limit of a few m/s),
``cells`` = cells_per_lpp x cells_per_beam of the depth-averaged
grid (its sparse solve grows faster than the cell count; the default grid's
about one coarse double body). Measured on a loaded 2-core machine:
fishing-24 in 30 m x 3.5 m, coarse, grid 40 x 6 x 3, 2 offsets in 27 s (3
re-solves each; limit 2 211 s), one offset with the clearance (limited by
the speed limit: two speeds) in 13 s.

A ``method: lifting`` study's offset counts ``LIFTING_WORK * MESH_WORK[mesh]``
units: the double body plus the Kutta wake's columns (its own and their wall
images per offset) measured at 2.25-2.42 x the double-body study
(docs/performance.md, DTC medium, 4 offsets), rounded up to 3.
"""
from __future__ import annotations

import logging
from datetime import datetime
from typing import TYPE_CHECKING, Any, cast

from sqlalchemy import CursorResult, select, update
from sqlalchemy.orm import Session

from solvers.errors import InputError

from . import vessels
from .errors import Conflict, DomainError, NotFound
from .kinds import ACTIVE_STATUSES, KINDS, TERMINAL_STATUSES, JobKind, JobStatus
from .models import Job, utcnow
from .pagination import paginate, split_page
from .settings import Settings

if TYPE_CHECKING:  # the API's request model; the core reads its fields only
    from ..schemas.squat import SquatStudyRequest

log = logging.getLogger("fairway.api")

MESH_WORK = {"coarse": 1, "medium": 6, "fine": 34}
KIND = JobKind.SQUAT_STUDY
MAX_TIME_LIMIT_S = KINDS[KIND].max_time_limit_s


FEEDBACK_SOLVES = 16
SPEED_SEARCH_SPEEDS = 10
#: Cells of the default free-surface grid (``FreeSurfaceGrid``: 100 per ship length x 12 per beam).
DEFAULT_GRID_CELLS = 100 * 12
LIFTING_WORK = 3


def squat_offset_work(body: SquatStudyRequest) -> float:
    """Work units of one offset of ``body`` (module docstring)."""
    if body.method == "lifting":
        return LIFTING_WORK * MESH_WORK[body.mesh]
    if body.method != "free_surface":
        return MESH_WORK[body.mesh]
    grid = body.free_surface
    cells = DEFAULT_GRID_CELLS if grid is None else grid.cells_per_lpp * grid.cells_per_beam
    speeds = 1 + len(body.speeds_m_s or ()) + (0 if body.required_ukc_m is None else SPEED_SEARCH_SPEEDS)
    return FEEDBACK_SOLVES * speeds * (MESH_WORK[body.mesh] + (cells / DEFAULT_GRID_CELLS) ** 1.5)


def squat_time_limit_s(body: SquatStudyRequest, settings: Settings) -> int:
    t = settings.job_base_time_s + settings.job_time_per_unit_s * squat_offset_work(body) * len(body.offsets_m)
    return int(min(MAX_TIME_LIMIT_S, t))


def _prefixed(prefix: str, field: str) -> str:
    return f"{prefix}{field}" if prefix else field


def check_squat_request(
    session: Session, org_id: str, ref: dict[str, str], body: SquatStudyRequest, settings: Settings, prefix: str = ""
) -> None:
    """Checks that depend on the settings, then the solver's own cheap input checks."""
    if len(body.offsets_m) > settings.max_offsets:
        raise InputError(_prefixed(prefix, "offsets_m"), f"at most {settings.max_offsets} offsets")

    try:
        vessels.squat_solver_checks(session, org_id, ref, body, settings)
    except DomainError:
        raise
    except ValueError as exc:  # InputError names the field
        field = getattr(exc, "field", "body")
        rule = getattr(exc, "rule", str(exc))
        raise InputError(_prefixed(prefix, field), rule) from None


def new_squat_job(
    session: Session, org_id: str, body: SquatStudyRequest, settings: Settings, *, prefix: str = ""
) -> Job:
    """A queued squat-study job (added to the session, not committed). Raises 422 problems."""
    ref = vessels.resolve_ref(session, org_id, body.vessel, field=_prefixed(prefix, "vessel"))
    check_squat_request(session, org_id, ref, body, settings, prefix)
    request = body.model_dump(mode="json")
    request["vessel_ref"] = ref
    return add_queued(session, org_id, KIND, request, len(body.offsets_m), settings,
                      squat_time_limit_s(body, settings))


def add_queued(session: Session, org_id: str, kind: JobKind, request: dict[str, Any], progress_total: int,
               settings: Settings, time_limit_s: int) -> Job:
    """A new queued job of ``kind`` added to ``session`` and flushed (its id assigned), not committed."""
    job = Job.queued(org_id, kind, request, progress_total, settings.job_max_attempts, time_limit_s)
    session.add(job)
    session.flush()
    return job


def enqueue(jobs: list[Job]) -> None:
    """Hand committed jobs to the workers. Failures leave them queued (the reaper retries)."""
    from app.core.dispatch import enqueue_job  # noqa: PLC0415 late-bound: resolved per call so tests can swap app.core.dispatch in sys.modules (tests/service/_api_support.py)

    for job in jobs:
        try:
            enqueue_job(job.id, job.kind, job.time_limit_s)
        except Exception:  # the row is committed: the reaper re-enqueues it
            log.exception("enqueue of job %s failed; left queued", job.id)


def job_out(job: Job, *, with_result: bool = True) -> dict[str, Any]:
    out: dict[str, Any] = {
        "id": job.id,
        "kind": job.kind,
        "status": job.status,
        "progress": {"done": job.progress_done, "total": job.progress_total},
        "created_at": job.created_at,
        "started_at": job.started_at,
        "finished_at": job.finished_at,
        "attempts": job.attempts,
        "batch_id": job.batch_id,
        "error": job.error if job.status == JobStatus.FAILED else None,
        "request": {k: v for k, v in job.request.items() if k != "vessel_ref"},
        "result": None,
    }
    if with_result and job.status == JobStatus.SUCCEEDED:
        # a campaign's cells and a plan's departures are paged at their own routes
        out["result"] = KINDS[JobKind(job.kind)].result(job)
    return out


def get_job(session: Session, org_id: str, job_id: str, kind: JobKind | None = None) -> Job:
    """The organisation's job, else 404 (another organisation's job is not found either)."""
    job = session.get(Job, job_id)
    if job is None or job.org_id != org_id or (kind is not None and job.kind != kind):
        raise job_not_found(job_id, kind)
    return job


def job_not_found(job_id: str, kind: JobKind | None = None) -> NotFound:
    """The 404 of a job the caller's organisation does not have (of that ``kind``)."""
    spec = KINDS.get(kind) if kind else None
    what = spec.label if spec else "job"
    return NotFound(f"no {what} with id {job_id!r}")


def list_jobs(
    session: Session,
    org_id: str,
    kind: JobKind,
    *,
    page_size: int,
    page_token: str | None,
    status: str | None = None,
    vessel: str | None = None,
    created_after: datetime | None = None,
    created_before: datetime | None = None,
) -> dict[str, Any]:
    q = select(Job).where(Job.org_id == org_id, Job.kind == kind)
    if status:
        q = q.where(Job.status == status)
    if vessel:
        q = q.where(Job.request["vessel"].as_string() == vessel)
    if created_after:
        q = q.where(Job.created_at > created_after)
    if created_before:
        q = q.where(Job.created_at < created_before)
    rows = list(session.scalars(paginate(q, Job, page_size, page_token)))
    rows, token = split_page(rows, page_size)
    return {"items": [job_out(j, with_result=False) for j in rows], "next_page_token": token}


def cancel_job(session: Session, org_id: str, job_id: str) -> Job:
    """Cancel a queued or running job (compare-and-set, so a worker finishing now wins or loses cleanly).

    Cancelling a cancelled job is a no-op; a succeeded or failed one is a 409. The job's Celery
    message is then revoked (``app.core.dispatch.revoke_job``); workers check the status between
    offsets and never overwrite ``cancelled``.
    """
    job = get_job(session, org_id, job_id)
    now = utcnow()
    # An UPDATE runs on a cursor (rowcount); Session.execute is annotated with the base Result.
    res = cast(CursorResult[Any], session.execute(
        update(Job)
        .where(Job.id == job.id, Job.status.in_(ACTIVE_STATUSES))
        .values(status=JobStatus.CANCELLED, finished_at=now)
        .execution_options(synchronize_session=False)
    ))
    session.commit()
    session.refresh(job)
    if res.rowcount == 0 and job.status in TERMINAL_STATUSES and job.status != JobStatus.CANCELLED:
        raise Conflict(f"job {job.id} already {job.status}; it cannot be cancelled", code="job-finished")
    if res.rowcount:
        from app.core.dispatch import revoke_job  # noqa: PLC0415 late-bound: resolved per call so tests can swap app.core.dispatch in sys.modules (tests/service/_api_support.py)

        try:
            revoke_job(job.id)
        except Exception:  # broker down: the cancel stands, the worker sees the cancelled status
            log.exception("revoke of job %s failed (the worker still sees the cancelled status)", job.id)
    return job
