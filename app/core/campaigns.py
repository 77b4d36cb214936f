"""Seakeeping campaigns on the service side: accept (validate, cost, store), and read back cells and limits.

The definition is the library's (``solvers.seakeeping.campaign.load_campaign``,
``docs/service.md``); the service adds one rule: ``vessel`` must be a catalogue
name or one of the organisation's vessel ids (never a file path or an inline
definition, which could name a server file). The stored request is the
normalised definition (``Campaign.to_dict()``: defaults filled in, Hs ranges
expanded, always as ``tables``) with ``vessel`` as submitted and
``vessel_ref`` (``{"catalogue": name}`` or ``{"id": id}``, hidden from answers).

Time limits (seconds), derived from the campaign:

* one realisation task: ``soft = FAIRWAY_JOB_BASE_TIME_S + REALISATION_S_PER_SIMULATED_S * duration_s``
  (hard = soft + 30 s). ``REALISATION_S_PER_SIMULATED_S`` = 2: the engine may
  run at half real time; measured 5 to 15 times real time on the test
  settings (600 panels, no hydrodynamics, dt 0.1 s) and about 2 times on the
  paper's (1200 panels, hydrodynamics) at dt 0.05 s (2.5 times the steps of the default 0.125 s), so the limit catches a
  runaway, it is not an estimate. The base covers interpreter start, model
  build and numba compilation in a fresh pool process.
* the job (``jobs.time_limit_s``: the coordinator task's limit and the
  reaper's "attempt overran" test): ``min(12 h, base + loadings x
  HYDRODB_WARMUP_S (with hydrodynamics) + realisations x soft)``, i.e. every
  realisation run one after another on one worker.
"""
from __future__ import annotations

from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from solvers.errors import InputError
from solvers.seakeeping.campaign import load_campaign

from . import vessels
from .errors import Conflict
from .jobs import add_queued
from .kinds import KINDS, JobKind, JobStatus
from .models import CampaignCell, Job
from .pagination import decode_index_token, encode_index_token
from .settings import Settings

KIND = JobKind.SEAKEEPING_CAMPAIGN
#: Seconds of wall time a realisation may take per simulated second (time limit, above).
REALISATION_S_PER_SIMULATED_S = 2.0
#: Time allowed to compute one loading's hydrodynamic database (Capytaine) before the realisations start, s.
HYDRODB_WARMUP_S = 1800
MAX_TIME_LIMIT_S = KINDS[KIND].max_time_limit_s
#: Two cells' coordinates closer than this are the same in the ``cells`` filters (m, s, deg).
FILTER_TOLERANCE = 1e-6


def realisation_time_limit_s(duration_s: float, settings: Settings) -> int:
    """Soft Celery limit of one realisation task, s (module docstring)."""
    return int(settings.job_base_time_s + REALISATION_S_PER_SIMULATED_S * float(duration_s))


def campaign_time_limit_s(campaign, settings: Settings) -> int:
    """``jobs.time_limit_s`` of a campaign, s (module docstring)."""
    n_loadings = len({c.kg_m for c in campaign.cells})
    warm = n_loadings * HYDRODB_WARMUP_S if campaign.options.get("hydrodynamics") else 0
    per = realisation_time_limit_s(campaign.duration_s, settings)
    return int(min(MAX_TIME_LIMIT_S, settings.job_base_time_s + warm + campaign.n_realisations * per))


def cache_dir(settings: Settings):
    """Where hydrodynamic databases are cached (``FAIRWAY_HOME/cache/hydrodb``), shared by all workers."""
    return settings.home / "cache" / "hydrodb"


def campaign_source(session: Session, org_id: str, request: dict[str, Any], settings: Settings) -> dict[str, Any]:
    """The definition ``load_campaign`` takes for a stored (or being accepted) request.

    ``vessel`` becomes what the library loads: the catalogue name, or the
    organisation's stored definition with its mesh reference turned into the
    stored file's path (only the service makes that path).
    """
    ref = request.get("vessel_ref") or {}
    src = {k: v for k, v in request.items() if k != "vessel_ref"}
    if "catalogue" in ref:
        if ref["catalogue"] not in vessels.catalogue_names():  # load_vessel also reads paths: names only
            raise InputError("vessel", f"catalogue vessel {ref['catalogue']!r} no longer exists")
        src["vessel"] = ref["catalogue"]
    elif "id" in ref:
        row = vessels.get_own_vessel(session, org_id, ref["id"])
        if row is None:
            raise InputError("vessel", f"vessel {ref['id']!r} no longer exists")
        src["vessel"] = vessels.definition_for_solver(row.definition, settings)
    else:
        raise InputError("vessel", "the request names no resolved vessel (vessel_ref)")
    return src


def load_request(session: Session, org_id: str, request: dict[str, Any], settings: Settings):
    """``load_campaign`` on a request with its ``vessel_ref`` (raises ``InputError`` with the library's field)."""
    return load_campaign(campaign_source(session, org_id, request, settings))


def new_campaign_job(session: Session, org_id: str, body: dict[str, Any], settings: Settings, *,
                     prefix: str = "") -> Job:
    """A queued campaign job (added to the session, not committed). Raises 422 problems naming the field
    (``prefix`` + the request's dotted field, e.g. ``sea_states.1.hs_m``); a campaign over the budget is a
    422 whose rule gives the figure and the limit."""
    ref = vessels.definition_vessel_ref(session, org_id, body, "a campaign definition", prefix)
    try:
        campaign = load_request(session, org_id, {**body, "vessel_ref": ref}, settings)
    except InputError as exc:
        raise InputError(prefix + vessels.api_field(exc.field), exc.rule) from None
    stored = campaign.to_dict()
    stored["vessel"] = body["vessel"]
    stored["vessel_ref"] = ref
    return add_queued(session, org_id, KIND, stored, campaign.n_realisations, settings,
                      campaign_time_limit_s(campaign, settings))


def _require_succeeded(job: Job) -> None:
    if job.status != JobStatus.SUCCEEDED:
        raise Conflict(f"campaign {job.id} is {job.status}: cells and limits exist once it has succeeded",
                       code="campaign-not-finished", title="Campaign not finished")


def cell_out(row: CampaignCell) -> dict[str, Any]:
    return {"index": row.cell_index, "kg_m": row.kg_m, "hs_m": row.hs_m, "tz_s": row.tz_s,
            "heading_deg": row.heading_deg, **{k: v for k, v in row.summary.items() if k not in (
                "index", "kg_m", "hs_m", "tz_s", "heading_deg")}}


def list_cells(session: Session, job: Job, *, page_size: int, page_token: str | None,
               filters: dict[str, float | None]) -> dict[str, Any]:
    """A page of a succeeded campaign's cell summaries in cell order (keyset on the cell index)."""
    _require_succeeded(job)
    q = select(CampaignCell).where(CampaignCell.job_id == job.id)
    for name, value in filters.items():
        if value is not None:
            col = getattr(CampaignCell, name)
            q = q.where(func.abs(col - float(value)) <= FILTER_TOLERANCE)
    if page_token:
        q = q.where(CampaignCell.cell_index > decode_index_token("k", page_token))
    rows = list(session.scalars(q.order_by(CampaignCell.cell_index).limit(page_size + 1)))
    token = None
    if len(rows) > page_size:
        rows = rows[:page_size]
        token = encode_index_token("k", rows[-1].cell_index)
    return {"items": [cell_out(r) for r in rows], "next_page_token": token}


def limits(job: Job) -> dict[str, Any]:
    """The operational limits of a succeeded campaign (``solvers.stats.campaign.campaign_limits``)."""
    _require_succeeded(job)
    return (job.result or {}).get("limits") or {}
