"""``GET /v1/squat-studies/{id}/result.csv`` and ``result.json``: a succeeded study's result as a file.

* ``result.csv``: one row per offset (in the submitted order), one
  column per field of the per-offset result (``offset_m``, ``F1_N`` ...
  ``allowable_speed_m_s``), units in the column names, values at the
  study's reference speed (``result.speed_m_s``, 1 m/s) except the
  ``*_at_allowable_*`` ones. Numbers are written with ``repr`` (round-trip
  exact).
* ``result.json``: the study exactly as ``GET /v1/squat-studies/{id}``
  shows it (request and result).

Both are ``Content-Disposition: attachment``; same key, tenancy (404) and 409
as the figures (:mod:`app.api.plots`).
"""
from __future__ import annotations

import csv
import io
import json
from typing import Any

from fastapi import APIRouter, Depends
from fastapi.responses import Response
from sqlalchemy.orm import Session

from ..core.kinds import KINDS, JobKind
from ..problems import responses
from ..schemas.common import JobOut
from .deps import Principal, current_principal, get_session
from .plots import succeeded_squat_study

router = APIRouter(prefix=KINDS[JobKind.SQUAT_STUDY].path, tags=["squat studies"])


def result_columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every field of the rows, in first-seen order, ``offset_m`` first."""
    cols: list[str] = ["offset_m"]
    for row in rows:
        cols.extend(k for k in row if k not in cols)
    return cols


def result_csv(study: dict[str, Any]) -> str:
    rows = study["result"]["offsets"]
    cols = result_columns(rows)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for row in rows:
        w.writerow(["" if row.get(c) is None else (repr(row[c]) if isinstance(row[c], float) else row[c])
                    for c in cols])
    return buf.getvalue()


def _attachment(job_id: str, ext: str) -> dict[str, str]:
    return {"Content-Disposition": f'attachment; filename="squat-study-{job_id}.{ext}"'}


@router.get(
    "/{job_id}/result.csv", response_class=Response, summary="A succeeded squat study's per-offset results as CSV",
    responses={200: {"content": {"text/csv": {}}, "description": "One row per offset"}, **responses(401, 404, 409)},
)
def squat_result_csv(job_id: str, principal: Principal = Depends(current_principal),
                     session: Session = Depends(get_session)) -> Response:
    study = succeeded_squat_study(session, principal.org_id, job_id)
    return Response(result_csv(study), media_type="text/csv; charset=utf-8", headers=_attachment(job_id, "csv"))


@router.get(
    "/{job_id}/result.json", response_class=Response, summary="A succeeded squat study (request and result) as a file",
    responses={200: {"content": {"application/json": {}}, "description": "The study"}, **responses(401, 404, 409)},
)
def squat_result_json(job_id: str, principal: Principal = Depends(current_principal),
                      session: Session = Depends(get_session)) -> Response:
    study = succeeded_squat_study(session, principal.org_id, job_id)
    # serialised by the same model as GET /v1/squat-studies/{id}, so the file is that answer
    body = json.dumps(JobOut.model_validate(study).model_dump(mode="json"), indent=1)
    return Response(body, media_type="application/json", headers=_attachment(job_id, "json"))
