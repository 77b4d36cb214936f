"""The reaper: takes back jobs whose worker died and re-sends jobs the broker lost.

Runs as a thread in ``fairway serve`` and in every ``fairway worker`` (any
number of reapers may run: every transition is a compare-and-set on the row,
see :mod:`workers.jobstate`, so one job is re-enqueued by one reaper only).
Every ``FAIRWAY_REAPER_INTERVAL_S`` it

1. re-queues running jobs whose heartbeat is older than
   ``FAIRWAY_HEARTBEAT_TIMEOUT_S`` while a task held them (worker SIGKILLed,
   machine lost, pool process killed) and sends them again; fails them instead,
   with the reason, when their attempts (``jobs.max_attempts``) are used up or
   the attempt overran its time limit. A job merely waiting for its queued
   tasks (a campaign behind a long queue) is not touched while the queue moves,
   and re-sent with the attempt not counted when it has stalled (every live
   worker idle: the messages were lost);
2. re-sends queued jobs not picked up within ``FAIRWAY_QUEUED_TIMEOUT_S``;
3. on the embedded broker, deletes delivered messages from its SQLite file;
4. forgets ``workers`` rows of processes dead for a day (``workers.liveness``).

It works the same on every broker: it does not depend on the broker giving
back the unacknowledged message of a dead worker.
"""
from __future__ import annotations

import logging
import threading
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sqlalchemy import create_engine, text

from app.core import dispatch
from app.core.broker import HARD_LIMIT_GRACE_S, embedded_broker_url, is_embedded
from app.core.db import database

from .config import WorkerSettings, load_worker_settings
from .jobstate import redispatch_due, requeue_stale
from .liveness import forget_dead

if TYPE_CHECKING:
    from sqlalchemy.engine import Engine

log = logging.getLogger(__name__)


@dataclass
class ReapReport:
    requeued: list[str] = field(default_factory=list)
    redispatched: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    pruned: int = 0


_broker_engines: dict[str, Engine] = {}


def prune_embedded_broker(settings: WorkerSettings) -> int:
    """Delete delivered messages from the embedded broker's SQLite file; return how many.

    kombu's SQLAlchemy transport marks a delivered message invisible and never
    looks at it again (it does not re-deliver), so the rows only grow the file.
    """
    url = embedded_broker_url(settings).removeprefix("sqla+")
    engine = _broker_engines.get(url)
    if engine is None:
        engine = _broker_engines[url] = create_engine(url, connect_args={"timeout": 30})
    try:
        with engine.begin() as conn:
            return conn.execute(text("DELETE FROM kombu_message WHERE visible = 0")).rowcount
    except Exception as exc:  # the transport has not created its tables yet
        if "no such table" in str(exc):
            return 0
        raise


def idle_for_s(settings: WorkerSettings) -> float:
    """How long every worker must have been idle before a waiting job counts as lost, s: two
    heartbeat periods (a worker between two tasks is idle for milliseconds)."""
    return 2 * settings.heartbeat_interval_s


def reap_once(settings: WorkerSettings | None = None) -> ReapReport:
    """One scan of the jobs table; returns the ids it acted on."""
    settings = settings or load_worker_settings()
    db = database(settings)
    report = ReapReport()
    requeue, report.failed = requeue_stale(db, settings.heartbeat_timeout_s, HARD_LIMIT_GRACE_S,
                                           queue=settings.queue, idle_for_s=idle_for_s(settings))
    for job_id in report.failed:
        log.warning("reaper: job %s failed (worker lost, attempts used up or time limit)", job_id)
    due = redispatch_due(db, settings.queued_timeout_s)
    for items, done in ((requeue, report.requeued), (due, report.redispatched)):
        for r in items:
            try:
                dispatch.send(r.job_id, r.kind, r.time_limit_s)
            except dispatch.DispatchError as exc:  # stays queued: the next scans retry
                log.warning("reaper: %s", exc)
                continue
            done.append(r.job_id)
    if is_embedded(settings):
        report.pruned = prune_embedded_broker(settings)
    forget_dead(db)
    if report.requeued or report.redispatched:
        log.warning("reaper: re-queued %s, re-sent %s", report.requeued, report.redispatched)
    return report


class Reaper:
    """A daemon thread calling :func:`reap_once` every ``reaper_interval_s``."""

    def __init__(self, settings: WorkerSettings | None = None):
        self.settings = settings or load_worker_settings()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="fairway-reaper", daemon=True)

    def _run(self) -> None:
        while not self._stop.wait(self.settings.reaper_interval_s):
            try:
                reap_once(self.settings)
            except Exception:  # database briefly unavailable: try again next time
                log.exception("reaper scan failed")

    def start(self) -> Reaper:
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        self._stop.set()
        self._thread.join(timeout_s)
