"""Worker-side settings: the service settings plus the heartbeat and reaper clocks.

Environment variables (``FAIRWAY_`` prefix, seconds):

``FAIRWAY_HEARTBEAT_TIMEOUT_S`` (service setting, default 120)
    a running job whose heartbeat is older than this is re-queued by the reaper.
``FAIRWAY_HEARTBEAT_INTERVAL_S`` (default 10)
    how often a running job's heartbeat thread writes ``jobs.heartbeat_at``;
    must be well below the timeout (the solver may hold the GIL for a while).
``FAIRWAY_REAPER_INTERVAL_S`` (default 15)
    how often each reaper scans the jobs table.
``FAIRWAY_QUEUE`` (service setting, default ``fairway``)
    the broker queue the jobs go through; deployments sharing one Redis use
    different names.
``FAIRWAY_SHUTDOWN_GRACE_S`` (default 3)
    on a worker's cold shutdown (``fairway serve`` stopping, SIGQUIT) running
    jobs get this long to finish; then they are given back (queued again, the
    attempt not counted) for the next worker.
``FAIRWAY_QUEUED_TIMEOUT_S`` (default 600)
    a queued job not picked up for this long (counted from its creation or its
    last dispatch) is sent to the broker again (a lost message, a broker that
    was down at submission). A duplicate message is harmless: the task claims
    the row by compare-and-set and skips a job it cannot claim.
"""
from __future__ import annotations

from pydantic import Field, model_validator

from app.core.settings import Settings


class WorkerSettings(Settings):
    shutdown_grace_s: float = Field(
        default=3.0, ge=0, description="On a worker's (cold) shutdown, running jobs get this long to finish, s."
    )
    heartbeat_interval_s: float = Field(default=10.0, gt=0, description="Heartbeat period of a running job, s.")
    reaper_interval_s: float = Field(default=15.0, gt=0, description="Period of the reaper's scan, s.")
    queued_timeout_s: float = Field(
        default=600.0, gt=0, description="A queued job waiting this long is dispatched again, s."
    )

    @model_validator(mode="after")
    def _interval_below_timeout(self):
        if self.heartbeat_interval_s * 2 > self.heartbeat_timeout_s:
            raise ValueError(
                "heartbeat_interval_s: must be at most half of heartbeat_timeout_s "
                f"({self.heartbeat_interval_s:g} s vs {self.heartbeat_timeout_s} s)"
            )
        return self


def load_worker_settings(**overrides) -> WorkerSettings:
    return WorkerSettings(**overrides)
