"""``/v1/squat-studies``: submit (202 + Location), show, list."""
from __future__ import annotations

from fastapi import APIRouter, Depends, Request
from sqlalchemy.orm import Session

from ..core import jobs
from ..core.kinds import KINDS, JobKind
from ..core.settings import Settings
from ..problems import responses
from ..schemas.common import JobCreated
from ..schemas.squat import SquatStudyRequest
from .deps import Principal, current_principal, get_session, get_settings, idempotency_key
from .job_views import accept_job, add_job_views

KIND = JobKind.SQUAT_STUDY
router = APIRouter(prefix=KINDS[KIND].path, tags=["squat studies"])


@router.post(
    "",
    status_code=202,
    response_model=JobCreated,
    summary="Submit a squat study (answered at once; poll the Location)",
    responses={202: {"headers": {"Location": {"schema": {"type": "string"}}}}, **responses(401, 413, 422, 503)},
)
def create_squat_study(
    body: SquatStudyRequest,
    request: Request,
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
    settings: Settings = Depends(get_settings),
    key: str | None = Depends(idempotency_key),
):
    return accept_job(session, principal.org_id, key, ("POST", request.url.path), body.model_dump(mode="json"),
                      lambda: jobs.new_squat_job(session, principal.org_id, body, settings), KINDS[KIND].path)


add_job_views(router, KIND)
