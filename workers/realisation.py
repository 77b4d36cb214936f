"""One realisation of a seakeeping campaign, the ``fairway.run_campaign_realisation`` task's work.

The task runs under the coordinator's lease (``workers/seakeeping.py``): :func:`run` joins it
with a fenced beat (a cancelled or taken-over job costs a message and no work), skips a
realisation already stored, :func:`simulate` runs the engine while a heartbeat thread beats the
job, ``seakeeping.save_realisation`` stores the record (and realisation 0's time history) with the
fenced progress, and :class:`workers.runner.Outcome` turns an exception into the job's outcome,
naming the cell and realisation. A database error stores nothing and fails nothing: the
aggregator sends the missing realisation again.
"""
from __future__ import annotations

import logging

from sqlalchemy.exc import SQLAlchemyError

from app.core.campaigns import cache_dir
from app.core.db import database
from app.core.vessels import api_field
from solvers.seakeeping import campaign as campaign_lib
from solvers.seakeeping.campaign import RAMP_S

from .config import load_worker_settings
from .heartbeat import Heartbeat
from .jobstate import JobCancelled, Lease, LeaseLost
from .plot_data import HISTORY_REALISATION, time_history_name, time_history_payload
from .runner import Outcome
from .seakeeping import job_campaign, save_realisation, stored_keys, wait

log = logging.getLogger(__name__)


def run(job_id: str, attempt: int, worker: str, cell_index: int, realisation_index: int,
        soft_limit_s: int | None = None) -> str:
    """Realisation ``realisation_index`` of cell ``cell_index`` under attempt ``attempt`` of ``worker``;
    returns what happened (the chord member's result)."""
    settings = load_worker_settings()
    lease = Lease(database(settings), job_id, int(attempt), worker)
    cell_index, realisation_index = int(cell_index), int(realisation_index)
    where = f"cell {cell_index}, realisation {realisation_index}"
    try:
        lease.beat()
    except JobCancelled:
        return "cancelled"
    except LeaseLost:
        return "lost"
    if (cell_index, realisation_index) in stored_keys(lease.db, job_id):
        return wait(lease, "stored already")
    with Outcome(lease, what="campaign", where=where, field=api_field,
                 time_limit=f"time limit of {soft_limit_s} s per realisation exceeded") as outcome:
        try:
            campaign = job_campaign(lease.db, settings, job_id)
            record, plot_rows = simulate(lease, campaign, cell_index, realisation_index, settings)
            save_realisation(lease, cell_index, realisation_index, campaign.seed_for(cell_index, realisation_index),
                             record, plot_rows)
        except SQLAlchemyError:  # database hiccup: the aggregator sends missing realisations again
            log.exception("campaign %s: %s not stored", job_id, where)
            return wait(lease, "not stored")
        return wait(lease, "stored")
    return outcome.status


def simulate(lease, campaign, cell_index: int, realisation_index: int, settings) -> tuple[dict, dict[str, dict] | None]:
    """The engine's record of one realisation (hydrodynamics from the shared cache), beating ``lease``
    meanwhile, and for realisation :data:`~workers.plot_data.HISTORY_REALISATION` its time-history
    ``plot_data`` row ({name: payload}; None for the others). Raises JobCancelled / LeaseLost when
    the heartbeat found the attempt lost."""
    sims: list = []
    with Heartbeat(lease, settings.heartbeat_interval_s) as hb:
        on_result = sims.append if realisation_index == HISTORY_REALISATION else None
        record = campaign_lib.run_campaign_realisation(campaign, cell_index, realisation_index,
                                                       cache_dir=cache_dir(settings), on_result=on_result)
        hb.check()
    if not sims:
        return record, None
    # realisation 0: the engine's own run, kept for the time-history figure
    return record, {time_history_name(cell_index): time_history_payload(sims[0], RAMP_S)}
