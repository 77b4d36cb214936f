"""Celery tasks: thin wrappers, one per job kind, around :func:`workers.runner.run_job`.

Time limits come with each message (``app.core.dispatch``); acks are late and a
lost pool process rejects its message (``workers.celery_app``). Tasks never
raise for a job's own failure: the outcome is in the ``jobs`` row.
"""
from __future__ import annotations

from app.core.kinds import KINDS, JobKind

from .celery_app import app
from .runner import run_job


@app.task(name=KINDS[JobKind.SQUAT_STUDY].task, bind=True)
def run_squat_study(self, job_id: str) -> str:
    from . import squat  # noqa: PLC0415 worker boot stays light: the job modules load solvers (numba) on the first task or in _preload_kernels

    return run_job(job_id, squat.run, task_id=self.request.id)


@app.task(name=KINDS[JobKind.SEAKEEPING_CAMPAIGN].task, bind=True)
def run_seakeeping_campaign(self, job_id: str) -> str:
    from . import seakeeping  # noqa: PLC0415 worker boot stays light: the job modules load solvers (numba) on the first task or in _preload_kernels

    return run_job(job_id, seakeeping.run, task_id=self.request.id)


@app.task(name=KINDS[JobKind.TRANSIT_PLAN].task, bind=True)
def run_transit_plan(self, job_id: str) -> str:
    from . import transit  # noqa: PLC0415 worker boot stays light: the job modules load solvers (numba) on the first task or in _preload_kernels

    return run_job(job_id, transit.run, task_id=self.request.id)


@app.task(name="fairway.run_campaign_realisation", ignore_result=False)
def run_campaign_realisation(job_id: str, attempt: int, worker: str, cell_index: int, realisation_index: int,
                             soft_limit_s: int) -> str:
    """One realisation of a campaign (a chord member: its result, a short string, is kept for the chord)."""
    from . import realisation  # noqa: PLC0415 worker boot stays light: the job modules load solvers (numba) on the first task or in _preload_kernels

    return realisation.run(job_id, attempt, worker, cell_index, realisation_index, soft_limit_s)


@app.task(name="fairway.aggregate_campaign")
def aggregate_campaign(_results, job_id: str, attempt: int, worker: str, round_: int) -> str:
    """A campaign's chord callback (``workers.seakeeping.aggregate``)."""
    from . import seakeeping  # noqa: PLC0415 worker boot stays light: the job modules load solvers (numba) on the first task or in _preload_kernels

    return seakeeping.aggregate(job_id, attempt, worker, round_)

