"""The Celery application, configured from :mod:`app.core.settings`.

Delivery guarantees (see ``docs/operations.md``):

* ``task_acks_late`` + ``task_reject_on_worker_lost``: a message is acknowledged
  only after its task returned, and a pool process that dies mid-task gives the
  message back to the broker (brokers that support it: Redis).
* ``worker_prefetch_multiplier = 1``: a worker process reserves one job at a
  time, so a long solve never holds other jobs hostage.
* Time limits per message (``app.core.dispatch.enqueue_job``): soft limit = the
  job's ``time_limit_s`` (the task marks the job failed), hard limit = soft +
  :data:`app.core.broker.HARD_LIMIT_GRACE_S` (the pool process is killed).
* Redis ``visibility_timeout`` (:data:`app.core.broker.VISIBILITY_TIMEOUT_S`) is longer than the
  longest task the dispatcher accepts (:data:`app.core.broker.LONGEST_TASK_S`), so Redis never
  re-delivers a message whose task is still running.

None of this is what keeps jobs alive when a whole worker machine dies: the SQL
``jobs`` table is the authority, running jobs heartbeat into it and the reaper
(:mod:`workers.reaper`) re-enqueues those whose heartbeat went stale, on any
broker. Tasks are idempotent (claim by compare-and-set, results upserted).

Brokers and result backends: :mod:`app.core.broker` (the same configuration as the
producer, :mod:`app.core.dispatch`).
"""
from __future__ import annotations

import logging
import os
import threading

from celery import Celery
from celery.signals import task_postrun, task_prerun, worker_process_init, worker_process_shutdown

from app.core import db
from app.core.broker import celery_config
from app.core.db import database

from .config import WorkerSettings, load_worker_settings
from .liveness import WorkerBeat
from .runner import worker_name


def make_celery(settings: WorkerSettings | None = None) -> Celery:
    """A Celery app for ``settings`` (default: from the environment)."""
    settings = settings or load_worker_settings()
    celery = Celery("fairway", include=["workers.tasks"])
    celery.conf.update(celery_config(settings))
    return celery


@worker_process_init.connect
def _fresh_connections(**_kwargs) -> None:  # pragma: no cover - runs in pool processes
    """A forked pool process must not reuse the parent's database connections.

    The parent (the worker's main process) holds connections of its reaper;
    ``dispose(close=False)`` drops them from the child's pools without closing
    them (closing would end the parent's PostgreSQL sessions).
    """
    # The parent's reaper thread may have held the cache lock at the moment of
    # the fork: the child's copy would stay locked forever. Take a fresh one.
    db._lock = threading.Lock()
    inherited = list(db._databases.values())
    db._databases.clear()
    for d in inherited:
        d.engine.dispose(close=False)


#: This pool process's row in ``workers`` (``workers.liveness``); None outside a worker's pool.
_beat = None


@worker_process_init.connect
def _start_worker_beat(**_kwargs) -> None:  # pragma: no cover - runs in pool processes
    """Announce this pool process in ``workers`` and keep its row beating."""
    global _beat

    settings = load_worker_settings()
    preload = os.environ.get(PRELOAD_ENV) == "1"
    _beat = WorkerBeat(database(settings), worker_name(), settings.queue, settings.heartbeat_interval_s,
                       state="warming" if preload else "idle").start()
    if preload:
        threading.Thread(target=_preload_kernels, name="fairway-preload", daemon=True).start()


#: Set by ``fairway worker`` once it has warmed the cache: pool processes then load the squat kernels at start.
PRELOAD_ENV = "FAIRWAY_WORKER_PRELOAD"


def _preload_kernels() -> None:  # pragma: no cover - runs in pool processes
    """Load the seed study's kernels from the on-disk cache (seconds) before the first job needs them;
    the process says ``warming`` meanwhile. A job arriving first waits for numba's compile lock only."""
    from solvers.warmup import squat_study  # noqa: PLC0415 worker boot stays light: kernels load after the cache is warmed, while the beat says warming

    try:
        squat_study()
    except Exception:
        logging.getLogger(__name__).warning("kernel preload failed", exc_info=True)
    if _beat is not None and _beat.state == "warming":
        _beat.set("idle")


def task_job_id(task_name: str, args) -> str | None:
    """The job a Fairway task works on (its first argument; the chord callback's second)."""
    if not task_name.startswith("fairway.") or not args:
        return None
    return str(args[1] if task_name == "fairway.aggregate_campaign" and len(args) > 1 else args[0])


@task_prerun.connect
def _busy(sender=None, args=None, **_kwargs) -> None:
    if _beat is not None:
        _beat.set("busy", task_job_id(getattr(sender, "name", ""), args or ()))


@task_postrun.connect
def _idle(**_kwargs) -> None:
    if _beat is not None:
        _beat.set("idle")


@worker_process_shutdown.connect
def _forget_worker(**_kwargs) -> None:  # pragma: no cover - runs in pool processes
    if _beat is not None:
        _beat.stop()


app = make_celery()
#: The queue this process sends jobs to and consumes them from (``FAIRWAY_QUEUE``).
QUEUE = app.conf.task_default_queue
