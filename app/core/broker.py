"""Broker settings shared by the producer (:mod:`app.core.dispatch`) and the workers' Celery app.

Brokers: ``FAIRWAY_BROKER_URL`` (e.g. ``redis://host:6379/0``); unset, the
embedded server-less broker: kombu's SQLAlchemy transport on a SQLite file
``<FAIRWAY_HOME>/broker.db`` (the measurements behind that choice are in
``docs/operations.md``). Result backend (needed only for chords):
``FAIRWAY_RESULT_BACKEND``; unset, Redis when the broker is Redis, else
Celery's database backend on ``<FAIRWAY_HOME>/celery-results.db`` (SQLite) or
the service database. Nothing here imports Celery.
"""
from __future__ import annotations

from typing import Any

from .kinds import LONGEST_TASK_S
from .settings import Settings

#: Seconds between the soft limit (task fails the job) and the hard limit (process killed).
HARD_LIMIT_GRACE_S = 30
#: Redis re-delivers an unacknowledged message after this long (s): must exceed LONGEST_TASK_S.
VISIBILITY_TIMEOUT_S = LONGEST_TASK_S + 2 * 3600


def embedded_broker_url(settings: Settings) -> str:
    """The server-less broker: kombu's SQLAlchemy transport on SQLite in HOME."""
    return f"sqla+sqlite:///{settings.home / 'broker.db'}"


def broker_url(settings: Settings) -> str:
    return settings.broker_url or embedded_broker_url(settings)


def is_embedded(settings: Settings) -> bool:
    return not settings.broker_url


def result_backend_url(settings: Settings) -> str:
    """Result backend URL (chords need one; Fairway's own job state is in SQL)."""
    if settings.result_backend:
        return settings.result_backend
    b = broker_url(settings)
    if b.startswith(("redis://", "rediss://")):
        return b
    db = settings.database_url_resolved
    if db.startswith("sqlite"):
        return f"db+sqlite:///{settings.home / 'celery-results.db'}"
    return f"db+{db}"


def transport_options(settings: Settings) -> dict:
    b = broker_url(settings)
    if b.startswith(("redis://", "rediss://")):
        return {"visibility_timeout": VISIBILITY_TIMEOUT_S}
    if b.startswith("sqla+sqlite"):
        settings.home.mkdir(parents=True, exist_ok=True)
        # The transport hands its options to create_engine() (so no ``polling_interval``:
        # an idle worker polls every 1 s); give SQLite a busy timeout.
        return {"connect_args": {"timeout": 30}}
    return {}


def celery_config(settings: Settings) -> dict[str, Any]:
    """The Celery configuration of ``settings``: the workers' app and the producer use the same."""
    return dict(
        broker_url=broker_url(settings),
        broker_transport_options=transport_options(settings),
        broker_connection_retry_on_startup=True,
        result_backend=result_backend_url(settings),
        result_extended=False,
        task_ignore_result=True,  # job state lives in SQL; chords opt in per task
        task_acks_late=True,
        task_reject_on_worker_lost=True,
        task_acks_on_failure_or_timeout=True,
        worker_prefetch_multiplier=1,
        # Pool processes start as fresh interpreters: the worker's main process runs a
        # reaper thread, and a fork while that thread holds a lock (SQLAlchemy,
        # psycopg) leaves the child deadlocked on it.
        worker_pool_start_method="spawn",
        worker_cancel_long_running_tasks_on_connection_loss=True,
        worker_hijack_root_logger=False,
        task_default_queue=settings.queue,
        task_serializer="json",
        accept_content=["json"],
        result_serializer="json",
        timezone="UTC",
        enable_utc=True,
    )
