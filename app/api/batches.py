"""``/v1/batches``: submit a list of study requests at once, follow them together."""
from __future__ import annotations

from collections import Counter

from fastapi import APIRouter, Depends, Request
from pydantic import ValidationError
from sqlalchemy.orm import Session

from .. import idempotency
from ..core import campaigns, jobs, transits
from ..core.kinds import JobKind
from ..core.models import Batch, utcnow
from ..core.settings import Settings
from ..problems import Problem, field_errors, responses, validation_problem
from ..schemas.batches import BatchCreated, BatchOut, BatchRequest
from ..schemas.squat import SquatStudyRequest
from .deps import Principal, current_principal, get_session, get_settings, idempotency_key

router = APIRouter(prefix="/v1/batches", tags=["batches"])


@router.post(
    "",
    status_code=202,
    response_model=BatchCreated,
    summary="Submit up to FAIRWAY_MAX_BATCH_SIZE requests; each gets a job id",
    responses={202: {"headers": {"Location": {"schema": {"type": "string"}}}}, **responses(401, 413, 422, 503)},
)
def create_batch(
    body: BatchRequest,
    request: Request,
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
    settings: Settings = Depends(get_settings),
    key: str | None = Depends(idempotency_key),
):
    if len(body.requests) > settings.max_batch_size:
        raise validation_problem("requests", f"at most {settings.max_batch_size} requests in a batch")
    req_hash = idempotency.request_hash("POST", request.url.path, body.model_dump(mode="json"))
    replay = idempotency.lookup(session, principal.org_id, key, req_hash)
    if replay is not None:
        return replay

    # squat studies: parsed here; seakeeping campaigns and transit plans: validated by the library when
    # their job is made
    parsed: list[SquatStudyRequest | tuple[str, dict]] = []
    errors: list[dict[str, str]] = []
    for i, item in enumerate(body.requests):
        if item.kind in (JobKind.SEAKEEPING_CAMPAIGN, JobKind.TRANSIT_PLAN):
            parsed.append((item.kind, item.request))
            continue
        try:
            parsed.append(SquatStudyRequest.model_validate(item.request))
        except ValidationError as exc:
            errors.extend(field_errors(list(exc.errors()), f"requests.{i}.request"))
    if errors:
        raise Problem(422, "; ".join(f"{e['field']}: {e['rule']}" for e in errors), errors=errors)

    batch = Batch(org_id=principal.org_id, size=len(parsed), created_at=utcnow())
    session.add(batch)
    session.flush()
    created = []
    for i, req in enumerate(parsed):
        prefix = f"requests.{i}.request."
        if isinstance(req, SquatStudyRequest):
            job = jobs.new_squat_job(session, principal.org_id, req, settings, prefix=prefix)
        elif req[0] == JobKind.TRANSIT_PLAN:
            job = transits.new_transit_job(session, principal.org_id, req[1], settings, prefix=prefix)
        else:
            job = campaigns.new_campaign_job(session, principal.org_id, req[1], settings, prefix=prefix)
        job.batch_id, job.batch_index = batch.id, i
        created.append(job)
    session.flush()
    answer = {
        "id": batch.id,
        "jobs": [{"index": j.batch_index, "id": j.id, "kind": j.kind, "status": j.status} for j in created],
    }
    response, fresh = idempotency.commit_answer(
        session, principal.org_id, key, req_hash, 202, answer, {"Location": f"/v1/batches/{batch.id}"}
    )
    if fresh:
        jobs.enqueue(created)
    return response


@router.get("/{batch_id}", response_model=BatchOut, summary="A batch's jobs and their states",
            responses=responses(401, 404))
def get_batch(batch_id: str, principal: Principal = Depends(current_principal),
              session: Session = Depends(get_session)):
    batch = session.get(Batch, batch_id)
    if batch is None or batch.org_id != principal.org_id:
        raise Problem(404, f"no batch with id {batch_id!r}")
    out = [jobs.job_out(j, with_result=False) for j in batch.jobs]
    return {
        "id": batch.id,
        "created_at": batch.created_at,
        "size": batch.size,
        "counts": dict(Counter(j["status"] for j in out)),
        "jobs": out,
    }
