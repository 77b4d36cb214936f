"""Job kinds and statuses, and one registry entry per kind (:data:`KINDS`).

The values are the strings stored in ``jobs.kind`` and ``jobs.status`` (a
``StrEnum`` member equals its string, so rows read back compare with them).
Dispatch takes the task name from the registry, the API its label, path and
result, the workers their task names. Import-light: the standard library only
(the dispatcher and the CLI import it).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

#: Longest time limit (s) a job may ask for; the dispatcher refuses more.
LONGEST_TASK_S = 12 * 3600


class JobKind(StrEnum):
    SQUAT_STUDY = "squat_study"
    SEAKEEPING_CAMPAIGN = "seakeeping_campaign"
    TRANSIT_PLAN = "transit_plan"


class JobStatus(StrEnum):
    """queued -> running -> succeeded | failed; running -> queued (a retry); queued | running ->
    cancelled (the API). A worker never overwrites cancelled."""

    QUEUED = "queued"
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"


#: Statuses a job leaves only by being cancelled or run.
ACTIVE_STATUSES = (JobStatus.QUEUED, JobStatus.RUNNING)
#: Statuses a job never leaves.
TERMINAL_STATUSES = (JobStatus.SUCCEEDED, JobStatus.FAILED, JobStatus.CANCELLED)


def _stored_result(job) -> Any:
    """``jobs.result`` as the worker wrote it (a campaign's counts, limits and matrices; a plan's summary)."""
    return job.result


def _squat_result(job) -> dict[str, Any]:
    """The solver's summary (n_panels, ship, method, timings_s, ...) with the per-offset results."""
    return {**(job.result or {}), "offsets": [r.payload for r in job.offset_results]}


@dataclass(frozen=True)
class KindSpec:
    """What the service knows of one job kind."""

    kind: JobKind
    #: Name of the Celery task that runs a job of this kind (sent by name: ``app.core.dispatch``).
    task: str
    #: Human name, e.g. in "no squat study with id ..." and the API's route summaries.
    label: str
    #: The API's collection of these jobs.
    path: str
    #: A succeeded job's ``result`` in the API's answer (the job row, its relationships loaded).
    result: Callable[[Any], Any] = _stored_result
    #: Relationships of ``Job`` :attr:`result` reads (loaded with the row on the read path).
    loads: tuple[str, ...] = ()
    #: Longest time limit of one attempt, s (each kind's own time-limit function caps at it).
    max_time_limit_s: int = LONGEST_TASK_S


KINDS: dict[JobKind, KindSpec] = {spec.kind: spec for spec in (
    KindSpec(JobKind.SQUAT_STUDY, "fairway.run_squat_study", "squat study", "/v1/squat-studies",
             result=_squat_result, loads=("offset_results",)),
    KindSpec(JobKind.SEAKEEPING_CAMPAIGN, "fairway.run_seakeeping_campaign", "seakeeping campaign",
             "/v1/seakeeping-campaigns"),
    KindSpec(JobKind.TRANSIT_PLAN, "fairway.run_transit_plan", "transit plan", "/v1/transit-plans"),
)}
