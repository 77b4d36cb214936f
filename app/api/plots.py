"""``GET /v1/squat-studies/{id}/plots/<figure>.<svg|png>``: figures of a succeeded squat study.

Figures (``app.plots.squat``): ``allowable-speed``, ``sinkage-speed``
(``?quantity=midship|deepest``), ``sinkage-offset`` and ``side-force``
(``?speed_m_s=U``, default the study's lowest allowable speed, else 5 m/s),
``pressure`` (``?offset_m=Y``, one of the study's offsets, default the first
submitted: Cp on the hull from the ``plot_data`` rows the worker stored),
``free-surface`` (``?offset_m=Y`` likewise: the elevation along the hull and
across midship of a ``method: free_surface`` study; a double-body study's is
a 409 plot-unavailable).
Same key and tenancy as the study (another organisation's id is a 404); a
study that has not succeeded is a 409 ``/problems/study-not-succeeded``; a
figure the result cannot give (no required keel clearance for the allowable
speed) a 409 ``/problems/plot-unavailable``; a speed at or above the model's
F_nh = 0.7 a 422 on ``speed_m_s``.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any, Literal

from fastapi import APIRouter, Depends, Query
from fastapi.responses import Response
from sqlalchemy import select
from sqlalchemy.orm import Session

from ..core import jobs
from ..core.kinds import KINDS, JobKind, JobStatus
from ..core.models import PlotDatum
from ..plots import FORMATS, MEDIA_TYPES
from ..plots.squat import DATA, free_surface_data, pressure_data
from ..problems import Problem, responses
from . import campaign_plots, transit_plots
from .deps import Principal, current_principal, get_session
from .plot_responses import image, plot_bytes

KIND = JobKind.SQUAT_STUDY
squat_router = APIRouter(prefix=KINDS[KIND].path, tags=["squat studies"])
#: what app.main includes: the squat figures here, the campaign figures (app.api.campaign_plots) and the
#: transit-plan figures (app.api.transit_plots)
router = APIRouter()


def succeeded_squat_study(session: Session, org_id: str, job_id: str) -> dict[str, Any]:
    """The organisation's squat study as ``GET /v1/squat-studies/{id}`` shows it; 404 if not
    theirs, 409 unless it has succeeded."""
    job = jobs.get_job(session, org_id, job_id, KIND)
    if job.status != JobStatus.SUCCEEDED:
        raise Problem(409, f"squat study {job.id} is {job.status}; its result exists once it has succeeded",
                      slug="study-not-succeeded", title="Study has no result yet")
    return jobs.job_out(job)


def _no_params() -> dict[str, Any]:
    return {}


def _quantity(
    quantity: Literal["midship", "deepest"] = Query(
        default="midship", description="midship: sinkage amidships; deepest: deepest corner of the L x B x T box"),
) -> dict[str, Any]:
    return {"quantity": quantity}


def _speed(
    speed_m_s: float | None = Query(
        default=None, gt=0, description="Ship speed, m/s (below F_nh = 0.7); default the lowest allowable speed, "
                                        "else 5 m/s"),
) -> dict[str, Any]:
    return {"speed_m_s": speed_m_s}


FIGURES: dict[str, tuple[Callable[..., dict[str, Any]], str]] = {
    "allowable-speed": (_no_params, "Allowable speed versus track offset for the required keel clearance"),
    "sinkage-speed": (_quantity, "Sinkage versus speed per offset, linear and with the shallow-water factor"),
    "sinkage-offset": (_speed, "Sinkage amidships and of the deepest corner versus offset at one speed"),
    "side-force": (_speed, "Side force and yaw moment versus offset at one speed"),
}


def figure_bytes(study: dict[str, Any], name: str, fmt: str, **params: Any) -> bytes:
    """The figure ``name`` of a study (the ``GET`` answer's dict) as ``fmt`` bytes; 409 if unavailable."""
    return plot_bytes(lambda: DATA[name](study["result"], study["request"], **params), fmt)


def squat_pressure_rows(session: Session, job_id: str) -> tuple[dict | None, dict[int, dict]]:
    """(``squat-panels`` payload or None, {offset_index: ``squat-cp/<i>`` payload}) of a study."""
    pre = PlotDatum.SQUAT_CP_PREFIX
    rows = session.execute(select(PlotDatum.name, PlotDatum.payload).where(
        PlotDatum.job_id == job_id, PlotDatum.name.like("squat-%"))).all()
    panels = next((p for n, p in rows if n == PlotDatum.SQUAT_PANELS), None)
    cps = {int(n[len(pre):]): p for n, p in rows if n.startswith(pre)}
    return panels, cps


def _add_route(name: str, fmt: str) -> None:
    params_dep, summary = FIGURES[name]

    def endpoint(
        job_id: str,
        params: dict[str, Any] = Depends(params_dep),
        principal: Principal = Depends(current_principal),
        session: Session = Depends(get_session),
    ) -> Response:
        study = succeeded_squat_study(session, principal.org_id, job_id)
        return image(figure_bytes(study, name, fmt, **params), fmt)

    squat_router.add_api_route(
        f"/{{job_id}}/plots/{name}.{fmt}", endpoint, methods=["GET"], name=f"squat_plot_{name}_{fmt}",
        summary=f"{summary} ({fmt.upper()})", response_class=Response,
        responses={200: {"content": {MEDIA_TYPES[fmt]: {}}, "description": f"The figure as {fmt.upper()}"},
                   **responses(401, 404, 409, 422)},
    )


def _pressure(session: Session, job_id: str, study: dict[str, Any], offset_m: float | None):
    panels, cps = squat_pressure_rows(session, job_id)
    return pressure_data(study["result"], study["request"], panels, cps, offset_m=offset_m)


def _free_surface(session: Session, job_id: str, study: dict[str, Any], offset_m: float | None):
    return free_surface_data(study["result"], study["request"], offset_m=offset_m)


#: figures of one offset (``?offset_m=``): name -> (data from session, job id, study, offset; summary)
OFFSET_FIGURES: dict[str, tuple[Callable[..., Any], str]] = {
    "pressure": (_pressure, "Pressure coefficient on the hull at one offset, side and bottom views"),
    "free-surface": (_free_surface, "Free-surface elevation at one offset along both sides of the hull and "
                                    "across the midship section (method free_surface)"),
}


def _add_offset_route(name: str, fmt: str) -> None:
    make, summary = OFFSET_FIGURES[name]

    def endpoint(
        job_id: str,
        offset_m: float | None = Query(default=None, description="Track offset, m (+ port): one of the study's "
                                                                  "offsets; default the first submitted"),
        principal: Principal = Depends(current_principal),
        session: Session = Depends(get_session),
    ) -> Response:
        study = succeeded_squat_study(session, principal.org_id, job_id)
        return image(plot_bytes(lambda: make(session, job_id, study, offset_m), fmt), fmt)

    squat_router.add_api_route(
        f"/{{job_id}}/plots/{name}.{fmt}", endpoint, methods=["GET"], name=f"squat_plot_{name}_{fmt}",
        summary=f"{summary} ({fmt.upper()})", response_class=Response,
        responses={200: {"content": {MEDIA_TYPES[fmt]: {}}, "description": f"The figure as {fmt.upper()}"},
                   **responses(401, 404, 409, 422)},
    )


for _name in FIGURES:
    for _fmt in FORMATS:
        _add_route(_name, _fmt)
for _name in OFFSET_FIGURES:
    for _fmt in FORMATS:
        _add_offset_route(_name, _fmt)

router.include_router(squat_router)
router.include_router(campaign_plots.router)
router.include_router(transit_plots.router)
