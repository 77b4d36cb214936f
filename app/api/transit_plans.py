"""``/v1/transit-plans``: submit (202 + Location), show, list, departures, and their files.

Files of a succeeded plan (``Content-Disposition: attachment``; 409
``plan-not-finished`` before, 404 for another organisation's id):

* ``departures.csv``: one row per departure in time order, the fields of
  ``GET .../departures`` (``index``, ``departure_utc``, ``p_touch``,
  ``expected_touches``, ``min_net_ukc_m``, ``limiting_leg``,
  ``limiting_keel_point``, ``limiting_time_utc``, ``touch_leg``, ``go``);
  floats round-trip exact, null empty, booleans ``true``/``false``;
* ``windows.csv``: ``open_utc``, ``close_utc``, ``duration_s`` per tidal window;
* ``legs.csv``: one row per leg (:func:`leg_rows`);
* ``result.json``: the plan as ``GET /v1/transit-plans/{id}`` shows it, with
  every departure under ``departures``.
"""
from __future__ import annotations

import json
from typing import Any

from fastapi import APIRouter, Body, Depends, Query, Request
from fastapi.responses import Response
from sqlalchemy.orm import Session

from solvers.stats.campaign import to_csv
from solvers.transit import parse_utc

from ..core import jobs, transits
from ..core.kinds import KINDS
from ..core.settings import Settings
from ..problems import responses
from ..schemas.common import JobCreated, JobOut
from ..schemas.transits import EXAMPLE_TRANSIT, TRANSIT_BODY_DOC, TransitDeparturePage
from .deps import Principal, current_principal, get_session, get_settings, idempotency_key, page_size
from .job_views import accept_job, add_job_views

KIND = transits.KIND
PATH = KINDS[KIND].path
router = APIRouter(prefix=PATH, tags=["transit plans"])


@router.post(
    "",
    status_code=202,
    response_model=JobCreated,
    summary="Submit a transit plan (answered at once; poll the Location)",
    responses={202: {"headers": {"Location": {"schema": {"type": "string"}}}}, **responses(401, 413, 422, 503)},
)
def create_transit_plan(
    request: Request,
    body: dict[str, Any] = Body(description=TRANSIT_BODY_DOC, examples=[EXAMPLE_TRANSIT]),
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
    settings: Settings = Depends(get_settings),
    key: str | None = Depends(idempotency_key),
):
    return accept_job(session, principal.org_id, key, ("POST", request.url.path), body,
                      lambda: transits.new_transit_job(session, principal.org_id, body, settings), PATH)


add_job_views(router, KIND)


def succeeded_plan(session: Session, org_id: str, job_id: str):
    """The organisation's plan; 404 if not theirs, 409 unless it has succeeded."""
    job = jobs.get_job(session, org_id, job_id, KIND)
    transits.require_succeeded(job)
    return job


@router.get(
    "/{job_id}/departures",
    response_model=TransitDeparturePage,
    summary="A succeeded plan's departures in time order (filter go, keyset pages)",
    responses=responses(401, 404, 409, 422),
)
def list_transit_departures(
    job_id: str,
    go: bool | None = Query(default=None, description="Only departures that go (true) or do not (false)"),
    page_token: str | None = Query(default=None, max_length=500, description="next_page_token of the previous page"),
    size: int = Depends(page_size),
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
):
    job = jobs.get_job(session, principal.org_id, job_id, KIND)
    return transits.list_departures(session, job, page_size=size, page_token=page_token, go=go)


# ------------------------------------------------------------------ files (CSV, JSON)

DEPARTURE_COLUMNS = ("index", "departure_utc", "p_touch", "expected_touches", "min_net_ukc_m", "limiting_leg",
                     "limiting_keel_point", "limiting_time_utc", "touch_leg", "go")
LEG_COLUMNS = ("index", "name", "length_m", "speed_m_s", "duration_s", "entry_s", "offset_m", "charted_depth_m",
               "allowance_m", "tide_lag_s", "window_min_net_ukc_m", "window_max_net_ukc_m", "squat_method",
               "squat_mesh", "squat_levels_m", "sinkage_m", "trim_rad", "heel_rad", "sinkage_max_m", "hs_m", "tp_s",
               "heading_deg", "wave_depth_ratios", "sigma_bow_m", "sigma_stern_m", "sigma_bilge_port_m",
               "sigma_bilge_starboard_m", "tz_bow_s", "tz_stern_s", "tz_bilge_port_s", "tz_bilge_starboard_s")


def leg_rows(result: dict[str, Any]) -> list[dict[str, Any]]:
    """One flat row per leg of a plan's result: the leg's data, the lowest and highest of its minimum
    net clearance over the departures, the squat per solved tide level (``squat_levels_m`` and the
    sinkage, trim, heel and deepest-point sinkage there, lists in level order) and the wave response
    per depth ratio (standard deviation ``sigma_<point>_m`` and zero-crossing period ``tz_<point>_s``
    of each keel point's vertical motion)."""
    rows = []
    for i, leg in enumerate(result.get("legs") or []):
        sq = leg.get("squat") or {}
        solved = [(z, r) for z, r in zip(sq.get("levels_m") or [], sq.get("results") or [], strict=False)
                  if "refused" not in r]
        row = {"index": i, **{k: leg.get(k) for k in LEG_COLUMNS[1:12] if k in leg},
               "squat_method": sq.get("method"), "squat_mesh": sq.get("mesh"),
               "squat_levels_m": [z for z, _ in solved]}
        for k in ("sinkage_m", "trim_rad", "heel_rad", "sinkage_max_m"):
            row[k] = [r.get(k) for _, r in solved]
        waves, wr = leg.get("waves") or {}, leg.get("wave_response") or {}
        row.update(hs_m=waves.get("hs_m"), tp_s=waves.get("tp_s"), heading_deg=waves.get("heading_deg"),
                   wave_depth_ratios=["inf" if r is None else r for r in wr.get("depth_ratios") or []])
        for p in ("bow", "stern", "bilge_port", "bilge_starboard"):
            row[f"sigma_{p}_m"] = (wr.get("sigma_m") or {}).get(p)
            row[f"tz_{p}_s"] = (wr.get("tz_s") or {}).get(p)
        rows.append(row)
    return rows


def window_rows(result: dict[str, Any]) -> list[dict[str, Any]]:
    return [{"open_utc": w["open_utc"], "close_utc": w["close_utc"],
             "duration_s": parse_utc("close_utc", w["close_utc"]) - parse_utc("open_utc", w["open_utc"])}
            for w in result.get("windows") or []]


def _file(body: str, media_type: str, job_id: str, name: str) -> Response:
    return Response(body, media_type=media_type,
                    headers={"Content-Disposition": f'attachment; filename="transit-plan-{job_id}-{name}"'})


def _csv(rows: list[dict], columns, job_id: str, name: str) -> Response:
    return _file(to_csv(rows, list(columns)), "text/csv; charset=utf-8", job_id, name)


def _csv_route(path: str, summary: str, description: str):
    return router.get(path, response_class=Response, summary=summary,
                      responses={200: {"content": {"text/csv": {}}, "description": description},
                                 **responses(401, 404, 409)})


@_csv_route("/{job_id}/departures.csv", "A succeeded plan's departures as CSV", "One row per departure")
def transit_departures_csv(job_id: str, principal: Principal = Depends(current_principal),
                           session: Session = Depends(get_session)) -> Response:
    job = succeeded_plan(session, principal.org_id, job_id)
    return _csv(transits.all_departures(session, job), DEPARTURE_COLUMNS, job_id, "departures.csv")


@_csv_route("/{job_id}/windows.csv", "A succeeded plan's tidal windows as CSV", "One row per window")
def transit_windows_csv(job_id: str, principal: Principal = Depends(current_principal),
                        session: Session = Depends(get_session)) -> Response:
    job = succeeded_plan(session, principal.org_id, job_id)
    return _csv(window_rows(job.result or {}), ("open_utc", "close_utc", "duration_s"), job_id, "windows.csv")


@_csv_route("/{job_id}/legs.csv", "A succeeded plan's legs (squat per tide level, wave response) as CSV",
            "One row per leg")
def transit_legs_csv(job_id: str, principal: Principal = Depends(current_principal),
                     session: Session = Depends(get_session)) -> Response:
    job = succeeded_plan(session, principal.org_id, job_id)
    return _csv(leg_rows(job.result or {}), LEG_COLUMNS, job_id, "legs.csv")


@router.get(
    "/{job_id}/result.json", response_class=Response,
    summary="A succeeded plan (request, result) with every departure, as a file",
    responses={200: {"content": {"application/json": {}}, "description": "The plan and its departures"},
               **responses(401, 404, 409)},
)
def transit_result_json(job_id: str, principal: Principal = Depends(current_principal),
                        session: Session = Depends(get_session)) -> Response:
    job = succeeded_plan(session, principal.org_id, job_id)
    body = {**JobOut.model_validate(jobs.job_out(job)).model_dump(mode="json"),
            "departures": transits.all_departures(session, job)}
    return _file(json.dumps(body, indent=1, allow_nan=False), "application/json", job_id, "result.json")
