"""Hand jobs to the workers: send-only, by task name; the API's and the reaper's only door into Celery.

Messages go through a producer (:func:`producer`): a Celery app with the
workers' broker configuration (:func:`app.core.broker.celery_config`) and no
tasks, so nothing of ``workers`` is imported. Import-light: nothing heavy (no
solver, no Celery) is imported until a function is called. The SQL ``jobs``
row is the authority: :func:`enqueue_job` only sends a message naming the job;
the task reads everything else from the row.
"""
from __future__ import annotations

import logging
import threading

from .kinds import KINDS, LONGEST_TASK_S, JobKind

log = logging.getLogger(__name__)

_producer = None  # the Celery app of :func:`producer`, built on first use
_producer_lock = threading.Lock()


def producer():
    """The Celery app messages are sent with (built once from the environment's settings): the
    workers' broker, transport options and queue (``task_default_queue``), no tasks."""
    global _producer
    with _producer_lock:
        if _producer is None:
            from celery import Celery  # noqa: PLC0415 import-light module: Celery only when sending

            from .broker import celery_config  # noqa: PLC0415 import-light module: Celery only when sending
            from .settings import load_settings  # noqa: PLC0415 import-light module: settings (pydantic) only when sending

            app = Celery("fairway", set_as_current=False)
            app.conf.update(celery_config(load_settings()))
            _producer = app
        return _producer


#: How long :func:`broker_ok` waits for the broker, s.
BROKER_CHECK_TIMEOUT_S = 2.0


class DispatchError(RuntimeError):
    """The job could not be handed to the broker (it stays queued; the reaper retries)."""


def time_limits(time_limit_s: int) -> tuple[int, int]:
    """(soft, hard) Celery time limits in s for a job allowed ``time_limit_s``."""
    from .broker import HARD_LIMIT_GRACE_S  # noqa: PLC0415 import-light module: Celery only when sending

    t = int(time_limit_s)
    if t <= 0 or t > LONGEST_TASK_S:
        raise ValueError(f"time_limit_s: must be in 1..{LONGEST_TASK_S} s, got {time_limit_s!r}")
    return t, t + HARD_LIMIT_GRACE_S


def send(job_id: str, kind: str, time_limit_s: int) -> str:
    """Publish the job's message; return the Celery task id. Raises :class:`DispatchError`.

    The task id is the job id, so one :func:`revoke_job` reaches every message ever sent for
    the job (the API's, the reaper's re-sends, a give-back on shutdown).
    """
    try:
        task = KINDS[JobKind(kind)].task
    except ValueError:
        raise ValueError(f"kind: must be one of {sorted(k.value for k in JobKind)}, got {kind!r}") from None
    soft, hard = time_limits(time_limit_s)
    app = producer()

    try:
        result = app.send_task(
            task,
            args=[job_id],
            task_id=job_id,
            queue=app.conf.task_default_queue,
            soft_time_limit=soft,
            time_limit=hard,
            retry=True,
            retry_policy={"max_retries": 2, "interval_start": 0.1, "interval_step": 0.5, "interval_max": 1.0},
        )
    except Exception as exc:  # broker down or unreachable
        raise DispatchError(f"broker refused job {job_id}: {exc}") from exc
    return result.id


def enqueue_job(job_id: str, kind: str, time_limit_s: int) -> None:
    """Send job ``job_id`` (already committed as ``queued``) to the workers.

    ``kind`` is ``jobs.kind``; ``time_limit_s`` the job's time limit (soft
    Celery limit; the hard limit is 30 s later). Unknown kind or a time limit
    out of range raise ``ValueError``. A broker outage is logged, not raised:
    the row stays ``queued`` and the reaper re-dispatches it once it has waited
    ``FAIRWAY_QUEUED_TIMEOUT_S`` (the workers' reaper).
    """
    try:
        send(job_id, kind, time_limit_s)
    except DispatchError as exc:
        log.warning("%s; the reaper will re-dispatch it", exc)


def revoke_job(job_id: str) -> bool:
    """Revoke the messages of cancelled job ``job_id``; True if the revoke was broadcast.

    Live workers then discard the job's queued message unread. A task already running is not
    interrupted: it stops at its next progress call or heartbeat, finding the job cancelled.
    The embedded SQLite transport has no broadcast (its workers run no remote control): there
    nothing is sent and the task's claim refuses the cancelled job. Broker errors are raised.
    """
    app = producer()
    with app.connection_for_write() as conn:
        if not conn.supports_exchange_type("fanout"):
            return False
        # fail within the timeout when the broker is down (the broadcast alone retries for seconds)
        conn.ensure_connection(max_retries=1, interval_start=0, timeout=BROKER_CHECK_TIMEOUT_S)
        app.control.revoke(job_id, connection=conn)
    return True


def broker_ok() -> bool:
    """True if the broker answers within :data:`BROKER_CHECK_TIMEOUT_S` (for ``/healthz``)."""
    app = producer()
    try:
        with app.connection_for_write() as conn:
            conn.ensure_connection(max_retries=1, interval_start=0, timeout=BROKER_CHECK_TIMEOUT_S)
            channel = conn.default_channel
            # Virtual transports (Redis, SQLAlchemy) connect lazily: ask for the
            # queue length so that the broker is really reached.
            size = getattr(channel, "_size", None)
            if size is not None:
                try:
                    size(app.conf.task_default_queue)
                finally:
                    # kombu's SQLAlchemy channel never closes its session (its pooled connection
                    # goes back only when the channel is freed): give it back now. See
                    # app.api.health.broker_ok. Redis channels have no session.
                    session = getattr(channel, "_session", None)
                    if session is not None:
                        session.close()
        return True
    except Exception as exc:
        log.warning("broker check failed: %s", exc)
        return False
