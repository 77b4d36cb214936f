"""``POST /v1/jobs/{id}/cancel`` for any squat study or seakeeping campaign."""
from __future__ import annotations

from fastapi import APIRouter, Depends
from sqlalchemy.orm import Session

from ..core import jobs
from ..problems import responses
from ..schemas.common import JobOut
from .deps import Principal, current_principal, get_session

router = APIRouter(prefix="/v1/jobs", tags=["jobs"])


@router.post(
    "/{job_id}/cancel",
    response_model=JobOut,
    summary="Cancel a queued or running job (no-op when already cancelled; 409 when finished)",
    responses=responses(401, 404, 409),
)
def cancel(job_id: str, principal: Principal = Depends(current_principal), session: Session = Depends(get_session)):
    return jobs.job_out(jobs.cancel_job(session, principal.org_id, job_id))
