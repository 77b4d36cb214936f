"""Figures of a succeeded seakeeping campaign (``app.plots.seakeeping``), as SVG or PNG.

* ``GET /v1/seakeeping-campaigns/{id}/cells/{cell_index}/plots/time-history.<svg|png>``:
  realisation 0 of the cell (the ``plot_data`` row the worker stored);
* ``.../cells/{cell_index}/plots/weibull.<svg|png>``: the Weibull fit of the
  cell's water-volume maxima pooled over its realisations;
* ``GET /v1/seakeeping-campaigns/{id}/plots/table1.<svg|png>?quantity=...``:
  the Table-1 heat maps of ``jobs.result["matrices"]``;
* ``GET /v1/seakeeping-campaigns/{id}/plots/polar.<svg|png>``: safe headings
  per sea state from ``jobs.result["limits"]["polar"]``.

Same key and tenancy as the campaign (another organisation's id is a 404); a
campaign that has not succeeded is a 409 ``/problems/campaign-not-finished``
(as its cells and limits); a cell index the campaign does not have a 404; a
figure the stored data cannot give (no time history stored, fewer than five
water-on-deck occurrences) a 409 ``/problems/plot-unavailable``.
"""
from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, Depends, Path, Query
from fastapi.responses import Response
from sqlalchemy import select
from sqlalchemy.orm import Session

from ..core import campaigns, jobs
from ..core.kinds import KINDS
from ..core.models import CampaignCell, CampaignRealisation, Job, PlotDatum
from ..plots import FORMATS, MEDIA_TYPES
from ..plots.seakeeping import polar_data, table1_data, time_history_data, weibull_data
from ..problems import Problem, responses
from .deps import Principal, current_principal, get_session
from .plot_responses import image, plot_bytes

router = APIRouter(prefix=KINDS[campaigns.KIND].path, tags=["seakeeping campaigns"])


def succeeded_campaign(session: Session, org_id: str, job_id: str) -> Job:
    """The organisation's campaign; 404 if not theirs, 409 unless it has succeeded."""
    job = jobs.get_job(session, org_id, job_id, campaigns.KIND)
    campaigns._require_succeeded(job)
    return job


def campaign_cell(session: Session, job: Job, cell_index: int) -> dict[str, Any]:
    """The cell's summary as ``GET .../cells`` shows it; 404 for an index the campaign does not have."""
    row = session.get(CampaignCell, (job.id, cell_index))
    if row is None:
        raise Problem(404, f"campaign {job.id} has no cell {cell_index}")
    return campaigns.cell_out(row)


def _route(path: str, fmt: str, name: str, summary: str, endpoint) -> None:
    router.add_api_route(
        path, endpoint, methods=["GET"], name=f"campaign_plot_{name}_{fmt}", summary=f"{summary} ({fmt.upper()})",
        response_class=Response,
        responses={200: {"content": {MEDIA_TYPES[fmt]: {}}, "description": f"The figure as {fmt.upper()}"},
                   **responses(401, 404, 409, 422)},
    )


CELL_INDEX = Path(ge=0, le=10**6, description="The cell's index, as in GET .../cells")


def _add_routes(fmt: str) -> None:
    def time_history(job_id: str, cell_index: int = CELL_INDEX, principal: Principal = Depends(current_principal),
                     session: Session = Depends(get_session)) -> Response:
        job = succeeded_campaign(session, principal.org_id, job_id)
        cell = campaign_cell(session, job, cell_index)
        row = session.get(PlotDatum, (job.id, f"{PlotDatum.TIME_HISTORY_PREFIX}{cell_index}"))
        if row is None:
            raise Problem(409, f"campaign {job.id} stored no time history of cell {cell_index} (run by a worker "
                               "that did not store plot data)", slug="plot-unavailable",
                          title="Figure not available for this result")
        return image(plot_bytes(lambda: time_history_data(row.payload, cell), fmt), fmt)

    def weibull(job_id: str, cell_index: int = CELL_INDEX, principal: Principal = Depends(current_principal),
                session: Session = Depends(get_session)) -> Response:
        job = succeeded_campaign(session, principal.org_id, job_id)
        cell = campaign_cell(session, job, cell_index)
        records = session.scalars(select(CampaignRealisation.record).where(
            CampaignRealisation.job_id == job.id, CampaignRealisation.cell_index == cell_index)
            .order_by(CampaignRealisation.realisation_index)).all()
        maxima = [m for rec in records for m in (rec.get("water_maxima_m3") or [])]
        return image(plot_bytes(lambda: weibull_data(cell, maxima), fmt), fmt)

    def table1(job_id: str,
               quantity: Literal["roll_extreme_deg", "zr_extreme_m", "vm_m3"] = Query(
                   default="roll_extreme_deg", description="Colour of the cells: roll_extreme_deg (Ochi 3-h roll "
                   "extreme), zr_extreme_m (relative deck motion extreme) or vm_m3 (design water volume)"),
               principal: Principal = Depends(current_principal),
               session: Session = Depends(get_session)) -> Response:
        job = succeeded_campaign(session, principal.org_id, job_id)
        matrices = (job.result or {}).get("matrices") or []
        return image(plot_bytes(lambda: table1_data(matrices, quantity), fmt), fmt)

    def polar(job_id: str, principal: Principal = Depends(current_principal),
              session: Session = Depends(get_session)) -> Response:
        job = succeeded_campaign(session, principal.org_id, job_id)
        limits = (job.result or {}).get("limits") or {}
        criteria = (job.request or {}).get("criteria") or {}
        return image(plot_bytes(lambda: polar_data(limits, criteria), fmt), fmt)

    cell = "/{job_id}/cells/{cell_index}/plots"
    _route(f"{cell}/time-history.{fmt}", fmt, "time_history", "Time histories of realisation 0 of one cell: wave, "
           "heave, pitch, roll, water on deck", time_history)
    _route(f"{cell}/weibull.{fmt}", fmt, "weibull", "Weibull fit of one cell's water-volume maxima (least squares "
           "and maximum likelihood)", weibull)
    _route(f"/{{job_id}}/plots/table1.{fmt}", fmt, "table1", "Table-1 heat map per table and loading (headings x "
           "sea states), capsized cells marked", table1)
    _route(f"/{{job_id}}/plots/polar.{fmt}", fmt, "polar", "Polar diagram of safe headings per sea state with the "
           "limiting criterion", polar)


for _fmt in FORMATS:
    _add_routes(_fmt)
