"""The census of live worker processes, from their heartbeat rows in ``workers`` (written by
``workers.liveness``): what ``/healthz`` and the dashboard banner read."""
from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timedelta

from sqlalchemy import func, select

from .db import Database
from .models import WorkerProcess, utcnow

workers = WorkerProcess.__table__


@dataclass(frozen=True)
class Census:
    """Live pool processes of one queue, by state."""

    warming: int = 0
    idle: int = 0
    busy: int = 0

    @property
    def alive(self) -> int:
        return self.warming + self.idle + self.busy

    @property
    def status(self) -> str:
        """``ok``; ``warming up`` (every live process compiling); ``degraded`` (none alive: jobs wait)."""
        if self.alive == 0:
            return "degraded"
        if self.warming == self.alive:
            return "warming up"
        return "ok"


def alive(timeout_s: float, now: datetime):
    """The rows whose beat is at most ``timeout_s`` old at ``now`` (a ``where`` clause)."""
    return workers.c.beat_at >= now - timedelta(seconds=timeout_s)


def census(db: Database, queue: str, timeout_s: float, conn=None) -> Census:
    """How many live processes serve ``queue``, by state (on ``conn`` when given: a request's own
    read connection, no second checkout)."""
    query = select(workers.c.state, func.count()).where(
        workers.c.queue == queue, alive(timeout_s, utcnow())).group_by(workers.c.state)
    if conn is not None:
        rows = conn.execute(query).all()
    else:
        with db.engine.connect() as own:
            rows = own.execute(query).all()
    return Census(**{state: int(n) for state, n in rows})
