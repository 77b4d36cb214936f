"""``/v1/seakeeping-campaigns``: submit (202 + Location), show, list, cells, limits, and their files.

Files of a succeeded campaign (``Content-Disposition: attachment``; 409
``campaign-not-finished`` before, 404 for another organisation's id):

* ``cells.csv``: one row per cell in cell order, the columns of
  ``fairway campaign run --out``'s ``cells.csv`` (``solvers.stats.campaign.to_csv``:
  every non-object field of the summaries, units in the names, lists joined
  with ";", floats round-trip exact); the per-criterion verdicts
  (``criteria``) are in the JSON only.
* ``limits.csv``: one row per (KG, Tz, heading) line, as the CLI's ``limits.csv``.
* ``result.json``: the campaign as ``GET /v1/seakeeping-campaigns/{id}`` shows
  it, with every cell summary under ``cells``.
"""
from __future__ import annotations

import json
from typing import Any

from fastapi import APIRouter, Body, Depends, Query, Request
from fastapi.responses import Response
from sqlalchemy.orm import Session

from solvers.stats.campaign import to_csv

from ..core import campaigns, jobs
from ..core.kinds import KINDS
from ..core.settings import Settings
from ..problems import responses
from ..schemas.common import JobCreated, JobOut
from ..schemas.seakeeping import CAMPAIGN_BODY_DOC, EXAMPLE_CAMPAIGN, CampaignCellPage, CampaignLimits
from .deps import Principal, current_principal, get_session, get_settings, idempotency_key, page_size
from .job_views import accept_job, add_job_views

KIND = campaigns.KIND
router = APIRouter(prefix=KINDS[KIND].path, tags=["seakeeping campaigns"])


@router.post(
    "",
    status_code=202,
    response_model=JobCreated,
    summary="Submit a seakeeping campaign (answered at once; poll the Location)",
    responses={202: {"headers": {"Location": {"schema": {"type": "string"}}}}, **responses(401, 413, 422, 503)},
)
def create_seakeeping_campaign(
    request: Request,
    body: dict[str, Any] = Body(description=CAMPAIGN_BODY_DOC, examples=[EXAMPLE_CAMPAIGN]),
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
    settings: Settings = Depends(get_settings),
    key: str | None = Depends(idempotency_key),
):
    return accept_job(session, principal.org_id, key, ("POST", request.url.path), body,
                      lambda: campaigns.new_campaign_job(session, principal.org_id, body, settings),
                      KINDS[KIND].path)


add_job_views(router, KIND)


@router.get(
    "/{job_id}/cells",
    response_model=CampaignCellPage,
    summary="A succeeded campaign's cell summaries in cell order (filters, keyset pages)",
    responses=responses(401, 404, 409, 422),
)
def list_campaign_cells(
    job_id: str,
    kg_m: float | None = Query(default=None, description="Only cells of this KG, m"),
    hs_m: float | None = Query(default=None, description="Only cells of this Hs, m"),
    tz_s: float | None = Query(default=None, description="Only cells of this Tz, s"),
    heading_deg: float | None = Query(default=None, description="Only cells of this heading, deg"),
    page_token: str | None = Query(default=None, max_length=500, description="next_page_token of the previous page"),
    size: int = Depends(page_size),
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
):
    job = jobs.get_job(session, principal.org_id, job_id, KIND)
    filters = {"kg_m": kg_m, "hs_m": hs_m, "tz_s": tz_s, "heading_deg": heading_deg}
    return campaigns.list_cells(session, job, page_size=size, page_token=page_token, filters=filters)


@router.get(
    "/{job_id}/limits",
    response_model=CampaignLimits,
    summary="A succeeded campaign's operational limits (largest Hs per Tz and heading, safe headings)",
    responses=responses(401, 404, 409),
)
def get_campaign_limits(job_id: str, principal: Principal = Depends(current_principal),
                        session: Session = Depends(get_session)):
    return campaigns.limits(jobs.get_job(session, principal.org_id, job_id, KIND))


# ------------------------------------------------------------------ files (CSV, JSON)

def all_cells(session: Session, job) -> list[dict[str, Any]]:
    """Every cell summary of a succeeded campaign, in cell order (409 before)."""
    cells, token = [], None
    while True:
        page = campaigns.list_cells(session, job, page_size=1000, page_token=token, filters={})
        cells += page["items"]
        token = page["next_page_token"]
        if token is None:
            return cells


def _columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every non-object field of the rows in first-seen order (a cell without a statistic leaves it empty)."""
    cols: list[str] = []
    for row in rows:
        cols.extend(k for k, v in row.items() if k not in cols and not isinstance(v, dict))
    return cols


def _file(body: str, media_type: str, job_id: str, name: str) -> Response:
    return Response(body, media_type=media_type,
                    headers={"Content-Disposition": f'attachment; filename="seakeeping-campaign-{job_id}-{name}"'})


def _csv_route(path: str, summary: str, description: str):
    return router.get(path, response_class=Response, summary=summary,
                      responses={200: {"content": {"text/csv": {}}, "description": description},
                                 **responses(401, 404, 409)})


@_csv_route("/{job_id}/cells.csv", "A succeeded campaign's cell summaries as CSV", "One row per cell")
def campaign_cells_csv(job_id: str, principal: Principal = Depends(current_principal),
                       session: Session = Depends(get_session)) -> Response:
    cells = all_cells(session, jobs.get_job(session, principal.org_id, job_id, KIND))
    return _file(to_csv(cells, _columns(cells)), "text/csv; charset=utf-8", job_id, "cells.csv")


@_csv_route("/{job_id}/limits.csv", "A succeeded campaign's operational limits as CSV",
            "One row per (KG, Tz, heading) line")
def campaign_limits_csv(job_id: str, principal: Principal = Depends(current_principal),
                        session: Session = Depends(get_session)) -> Response:
    rows = campaigns.limits(jobs.get_job(session, principal.org_id, job_id, KIND)).get("limits") or []
    return _file(to_csv(rows, _columns(rows)), "text/csv; charset=utf-8", job_id, "limits.csv")


@router.get(
    "/{job_id}/result.json", response_class=Response,
    summary="A succeeded campaign (request, result, limits) with every cell summary, as a file",
    responses={200: {"content": {"application/json": {}}, "description": "The campaign and its cells"},
               **responses(401, 404, 409)},
)
def campaign_result_json(job_id: str, principal: Principal = Depends(current_principal),
                         session: Session = Depends(get_session)) -> Response:
    job = jobs.get_job(session, principal.org_id, job_id, KIND)
    cells = all_cells(session, job)
    body = {**JobOut.model_validate(jobs.job_out(job)).model_dump(mode="json"), "cells": cells}
    return _file(json.dumps(body, indent=1), "application/json", job_id, "result.json")
