"""Body of a squat-study job: the stored request -> ``solvers.squat.run_squat_study``.

The request is what the API stored (``app.schemas.squat.SquatStudyRequest``
dumped as JSON, plus ``vessel_ref``: ``{"catalogue": name}`` or ``{"id": id}``),
the vessel is loaded by ``app.core.vessels.load_job_vessel``. The solver reports progress after
each offset; each offset's result is upserted into ``squat_offset_results``
(key (job_id, offset_index), so a re-run after a lost worker replaces rows
instead of adding them). The panels and each offset's pressure coefficient go
to ``plot_data`` for the pressure figure (``workers/plot_data.py``), never
into ``jobs.result``.
"""
from __future__ import annotations

import logging
import math
from typing import Any

import solvers.squat
from app.core.canal import canal_for_solver
from app.core.db import database
from app.core.models import Job
from app.core.vessels import api_field, load_job_vessel
from solvers.errors import InputError

from .plot_data import save_rows, squat_panel_rows, wetted_panels
from .runner import JobContext, JobFailure

#: Quantities every offset's result must give as finite numbers (the keel clearances and the
#: allowable speed are legitimately null in infinitely deep water, hence not listed).
FINITE_RESULTS = ("F1_N", "F2_N", "F3_N", "F4_Nm", "F5_Nm", "F6_Nm", "sinkage_m", "trim_rad", "heel_rad",
                  "sinkage_fore_m", "sinkage_aft_m", "sinkage_heel_m", "sinkage_max_m", "shallow_water_factor",
                  "depth_froude")


def resolve_vessel(ctx: JobContext):
    """The loaded vessel the request names (``app.core.vessels.load_job_vessel``: a catalogue
    vessel, or the organisation's own vessel with its uploaded mesh)."""
    with database(ctx.settings).session() as session:
        job = session.get_one(Job, ctx.job_id)
        return load_job_vessel(session, job, ctx.settings)


def solver_arguments(ctx: JobContext) -> dict[str, Any]:
    """Keyword arguments of ``run_squat_study`` (without ``progress``) from the request."""
    req = ctx.request
    return {
        "vessel": resolve_vessel(ctx),
        "canal": canal_for_solver(req["canal"]),
        "offsets_m": [float(y) for y in req["offsets_m"]],
        "gm_m": req.get("gm_m"),
        "required_ukc_m": req.get("required_ukc_m", req.get("required_keel_clearance_m")),  # the latter: older jobs
        "mesh": req.get("mesh", "medium"),
        # requests stored before the method existed are double-body studies
        "method": req.get("method", "double_body"),
        "free_surface": req.get("free_surface"),  # the grid with the schema's defaults filled in, or None
        "speeds_m_s": req.get("speeds_m_s"),
        "drift_deg": float(req.get("drift_deg", 0.0)),  # degrees, + bow to port (method lifting only)
    }


def run(ctx: JobContext) -> dict[str, Any]:
    """Run the study, store each offset's result, return the rest of the solver's answer."""
    kwargs = solver_arguments(ctx)
    offsets_m = kwargs["offsets_m"]
    ctx.progress(0, len(offsets_m))
    try:  # panels for the pressure figure (free-surface and lifting studies give none: no pressure figure)
        answer = solvers.squat.run_squat_study(**kwargs, progress=ctx.progress, include_panels=True)
    except InputError as exc:  # name the field as the request does (offsets_m.2, speeds_m_s.0)
        raise InputError(api_field(exc.field), exc.rule) from exc
    results = answer.get("results")
    if not isinstance(results, list) or len(results) != len(offsets_m):
        raise RuntimeError(
            f"solver returned {len(results) if isinstance(results, list) else 'no'} results "
            f"for {len(offsets_m)} offsets"
        )
    check_finite(results)
    for i, (offset_m, payload) in enumerate(zip(offsets_m, results, strict=True)):
        ctx.lease.save_offset_result(i, offset_m, payload)
    _save_panels(ctx, kwargs["vessel"], kwargs["mesh"], offsets_m, answer.pop("panels", None))
    ctx.progress(len(offsets_m), len(offsets_m))
    return {k: v for k, v in answer.items() if k != "results"}


def check_finite(results: list[dict]) -> None:
    """JobFailure naming the first quantity of :data:`FINITE_RESULTS` an offset's result, or one of
    its ``at_speeds`` rows, gives as null (the solver's JSON for NaN or infinity): a study must not
    succeed with it."""
    for i, payload in enumerate(results):
        rows = [(f"offsets_m.{i}", payload)]
        rows += [(f"offsets_m.{i} and speeds_m_s.{j}", row) for j, row in enumerate(payload.get("at_speeds") or ())]
        for where, row in rows:
            for key in FINITE_RESULTS:
                v = row.get(key, 0.0)
                if v is None or (isinstance(v, float) and not math.isfinite(v)):
                    raise JobFailure(
                        f"the solver gave a non-finite {key} at {where}: the canal or the vessel is outside "
                        "what the squat model resolves (check the dimensions and the canal section)")


def _save_panels(ctx: JobContext, vessel, mesh: str, offsets_m, panels) -> None:
    """Store the panels and per-offset Cp for the pressure figure; a mismatch is logged, never
    fails the study (the figure then answers plot-unavailable)."""
    if not panels:
        return
    try:
        rows = squat_panel_rows(wetted_panels(vessel, mesh), offsets_m, panels["by_offset"])
    except ValueError as exc:
        logging.getLogger(__name__).warning("squat study %s: pressure figure data not stored: %s", ctx.job_id, exc)
        return
    save_rows(ctx.lease, rows)
