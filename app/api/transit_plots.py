"""Figures of a succeeded transit plan (``app.plots.transit``), as SVG or PNG.

* ``GET /v1/transit-plans/{id}/plots/clearance.<svg|png>``: the net clearance along the route
  against departure time, a heat map (legs x departures) from the ``plot_data`` row the worker
  stored;
* ``GET /v1/transit-plans/{id}/plots/p-touch.<svg|png>``: the probability of touch and the
  minimum net clearance against departure time, the criterion's two limits drawn and the tidal
  windows shaded, from the stored departures.

Same key and tenancy as the plan (another organisation's id is a 404); a plan that has not
succeeded is a 409 ``/problems/plan-not-finished``; a plan whose clearance row was not stored a
409 ``/problems/plot-unavailable``.
"""
from __future__ import annotations

from fastapi import APIRouter, Depends
from fastapi.responses import Response
from sqlalchemy.orm import Session

from ..core import transits
from ..core.kinds import KINDS
from ..core.models import PlotDatum
from ..plots import FORMATS, MEDIA_TYPES
from ..plots.transit import clearance_data, p_touch_data
from ..problems import Problem, responses
from .deps import Principal, current_principal, get_session
from .plot_responses import image, plot_bytes
from .transit_plans import succeeded_plan

router = APIRouter(prefix=KINDS[transits.KIND].path, tags=["transit plans"])


def _route(fmt: str, name: str, summary: str, endpoint) -> None:
    router.add_api_route(
        f"/{{job_id}}/plots/{name}.{fmt}", endpoint, methods=["GET"], name=f"transit_plot_{name}_{fmt}",
        summary=f"{summary} ({fmt.upper()})", response_class=Response,
        responses={200: {"content": {MEDIA_TYPES[fmt]: {}}, "description": f"The figure as {fmt.upper()}"},
                   **responses(401, 404, 409)},
    )


def _add_routes(fmt: str) -> None:
    def clearance(job_id: str, principal: Principal = Depends(current_principal),
                  session: Session = Depends(get_session)) -> Response:
        job = succeeded_plan(session, principal.org_id, job_id)
        row = session.get(PlotDatum, (job.id, PlotDatum.TRANSIT_CLEARANCE))
        if row is None:
            raise Problem(409, f"transit plan {job.id} stored no clearance per leg (run by a worker that did not "
                               "store plot data)", slug="plot-unavailable",
                          title="Figure not available for this result")
        name = (job.result or {}).get("transit", "")
        return image(plot_bytes(lambda: clearance_data(row.payload, name), fmt), fmt)

    def p_touch(job_id: str, principal: Principal = Depends(current_principal),
                session: Session = Depends(get_session)) -> Response:
        job = succeeded_plan(session, principal.org_id, job_id)
        result = job.result or {}
        criterion = result.get("criterion") or (job.request or {}).get("criterion") or {}
        departures = transits.all_departures(session, job)
        return image(plot_bytes(lambda: p_touch_data(departures, result.get("windows") or [], criterion,
                                                     result.get("transit", "")), fmt), fmt)

    _route(fmt, "clearance", "Net clearance along the route against departure time (heat map)", clearance)
    _route(fmt, "p-touch", "Probability of touch against departure time, criterion and tidal windows", p_touch)


for _fmt in FORMATS:
    _add_routes(_fmt)
