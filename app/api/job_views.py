"""The read side every job kind shares: ``GET {prefix}/{id}`` and ``GET {prefix}`` (filtered, keyset pages)."""
from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated

from fastapi import APIRouter, Depends, Query, Request
from pydantic import BeforeValidator
from sqlalchemy import and_
from sqlalchemy.orm import Session, joinedload
from starlette.concurrency import run_in_threadpool

from .. import idempotency
from ..auth import api_key_header, authenticate, authenticate_with
from ..core import jobs
from ..core.kinds import KINDS, JobKind, JobStatus
from ..core.models import ApiKey, Job
from ..problems import responses, validation_problem
from ..schemas.common import JobOut, JobPage
from ..schemas.common import JobStatus as StatusFilter
from .deps import page_size
from .health import workers_census


def _iso_8601(value):
    """Query times are ISO 8601 text (the spec's date-time): refuse the bare numbers pydantic would
    read as Unix times."""
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return value
        raise ValueError("must be an ISO 8601 date-time with a time zone (e.g. 2026-01-31T12:00:00Z)")
    return value


IsoDateTime = Annotated[datetime | None, BeforeValidator(_iso_8601)]


def _aware(value: datetime | None, field: str) -> datetime | None:
    if value is None:
        return None
    if value.tzinfo is None:
        raise validation_problem(field, "must carry a time zone (e.g. 2026-01-31T12:00:00Z)")
    try:  # the columns hold UTC: an offset that pushes the instant past year 1 or 9999 cannot be compared
        return value.astimezone(UTC)
    except OverflowError:
        raise validation_problem(field, "must lie between 0001-01-01 and 9999-12-31 in UTC") from None


def accept_job(session: Session, org_id, key: str | None, method_path: tuple[str, str], payload: dict,
               create, location_prefix: str):
    """The write side every job kind shares: replay an Idempotency-Key's first
    answer, or create the job (``create()`` returns the committed-to-be row),
    record the 202 answer with its Location, and enqueue it once committed."""
    req_hash = idempotency.request_hash(*method_path, payload)
    replay = idempotency.lookup(session, org_id, key, req_hash)
    if replay is not None:
        return replay
    job = create()
    response, fresh = idempotency.commit_answer(
        session, org_id, key, req_hash, 202,
        {"id": job.id, "status": job.status},
        {"Location": f"{location_prefix}/{job.id}"},
    )
    if fresh:
        jobs.enqueue([job])
    return response


def note_waiting(request: Request, outs: list[dict], session: Session) -> list[dict]:
    """Set ``progress.stage`` of the queued jobs in ``outs`` from the workers' census (one query on the
    request's read session, only when a job is queued): 'warming up' or 'no worker running'."""
    queued = [o for o in outs if o["status"] == JobStatus.QUEUED]
    if queued:
        status = workers_census(request, session.connection()).status
        stage = {"warming up": "warming up", "degraded": "no worker running"}.get(status)
        for o in queued:
            o["progress"]["stage"] = stage
    return outs


def add_job_views(router: APIRouter, kind: JobKind) -> None:
    """Add the show and list routes for jobs of ``kind`` (named by its registry label, e.g. 'squat study')."""
    label = KINDS[kind].label

    async def show(job_id: str, request: Request, key: str | None = Depends(api_key_header)):
        # The hottest route (clients poll it), so written for speed: one thread-pool hop, one
        # session on an autocommit connection (no BEGIN / ROLLBACK), and one statement for the
        # key check, the job and its offsets (api_keys LEFT JOIN jobs LEFT JOIN offsets): on
        # PostgreSQL two round trips (the pool's pre-ping and that statement) instead of six.
        # The key checks are authenticate()'s (auth.authenticate_with); the response is
        # validated in the event loop.
        onclause = and_(Job.id == job_id, Job.org_id == ApiKey.org_id, Job.kind == kind)
        options = tuple(joinedload(getattr(Job, name)) for name in KINDS[kind].loads)

        def read() -> dict:
            with request.app.state.db.read_session() as session:
                _, job = authenticate_with(session, key, Job, onclause, *options)
                if job is None:
                    raise jobs.job_not_found(job_id, kind)
                return note_waiting(request, [jobs.job_out(job)], session)[0]

        return await run_in_threadpool(read)

    async def list_(
        request: Request,
        status: StatusFilter | None = Query(default=None),
        vessel: str | None = Query(default=None, max_length=200,
                                   description="Catalogue name or vessel id as submitted"),
        created_after: Annotated[IsoDateTime, Query(description="ISO 8601 with time zone")] = None,
        created_before: Annotated[IsoDateTime, Query(description="ISO 8601 with time zone")] = None,
        page_token: str | None = Query(default=None, max_length=500,
                                       description="next_page_token of the previous page"),
        size: int = Depends(page_size),
        key: str | None = Depends(api_key_header),
    ):
        # Like show: the key check and the page in one thread-pool hop and one autocommit session
        # (pre-ping, key, page: three round trips; with Depends(current_principal) +
        # Depends(get_session) + a sync route it was five round trips and five hops).

        def read() -> dict:
            with request.app.state.db.read_session() as session:
                principal = authenticate(session, key)
                page = jobs.list_jobs(
                    session, principal.org_id, kind, page_size=size, page_token=page_token, status=status,
                    vessel=vessel, created_after=_aware(created_after, "created_after"),
                    created_before=_aware(created_before, "created_before"))
                note_waiting(request, page["items"], session)
                return page

        return await run_in_threadpool(read)

    router.add_api_route(
        "/{job_id}", show, methods=["GET"], response_model=JobOut, name=f"get_{kind}",
        summary=f"A {label}'s status, progress and result", responses=responses(401, 404),
    )
    router.add_api_route(
        "", list_, methods=["GET"], response_model=JobPage, name=f"list_{kind}",
        summary=f"List {label}s, newest first (filters, keyset pages)", responses=responses(401, 422),
    )
