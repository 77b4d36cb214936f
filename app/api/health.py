"""``GET /healthz``: 200 when the database and the broker answer, else 503 problem+json.

A 200 also says whether jobs can run: ``status`` is ``ok``, ``warming up``
(every live worker process is still compiling the kernels: jobs wait a little)
or ``degraded`` (no live worker: jobs wait until one starts), with the
``workers`` census from their heartbeat rows (``app.core.census``). The API
itself is healthy in all three, so a liveness probe keeps it running.
"""
from __future__ import annotations

import logging
import threading
import time

from fastapi import APIRouter, Request
from sqlalchemy import text

from ..core.census import census
from ..problems import Problem, responses

log = logging.getLogger("fairway.api")
router = APIRouter(tags=["health"])


def database_ok(request: Request) -> bool:
    try:
        with request.app.state.db.engine.connect() as conn:
            conn.execute(text("SELECT 1"))
        return True
    except Exception as exc:
        log.warning("database check failed: %s", exc)
        return False


_broker_lock = threading.Lock()
_broker_last: tuple[float, bool] | None = None  # (time.monotonic() when the last check began, answer)


def broker_ok() -> bool:
    """``app.core.dispatch.broker_ok()``; a missing or failing check counts as down.

    One check at a time per process, and callers that waited for a check begun after they
    arrived take its answer (a burst of probes costs one or two checks; a lone call always
    checks afresh), so probes never multiply broker connections. Each check opens one (on
    the embedded broker, a session of kombu's SQLAlchemy transport holding a pooled
    connection); twice in an in-process benchmark with 10 concurrent callers, before this
    and the session close in ``app.core.dispatch.broker_ok``, that pool (15 connections) was
    exhausted: ``/healthz`` waited 30 s and answered 503 on a healthy service. Not
    reproduced since (with or without either change), cause not established."""
    global _broker_last
    arrived = time.monotonic()
    with _broker_lock:
        if _broker_last is not None and _broker_last[0] >= arrived:
            return _broker_last[1]
        began = time.monotonic()
        from ..core.dispatch import broker_ok as check  # noqa: PLC0415 late-bound: resolved per call so tests can swap app.core.dispatch in sys.modules (tests/service/_api_support.py)

        try:
            ok = bool(check())
        except Exception as exc:
            log.warning("broker check raised: %s", exc)
            ok = False
        _broker_last = (began, ok)
        return ok


def workers_census(request: Request, conn=None):
    """The live worker processes of this service's queue (``app.core.census.census``; on ``conn``,
    a request's own connection, when given)."""
    settings = request.app.state.settings
    return census(request.app.state.db, settings.queue, settings.heartbeat_timeout_s, conn)


@router.get("/healthz", summary="Liveness of the database and the broker; whether workers run jobs",
            responses=responses(503))
def healthz(request: Request) -> dict:
    checks = {"database": database_ok(request), "broker": broker_ok()}
    if not all(checks.values()):
        down = ", ".join(k for k, ok in checks.items() if not ok)
        raise Problem(503, f"not answering: {down}", slug="unhealthy", title="Service unhealthy")
    c = workers_census(request)
    return {"status": c.status, "database": "ok", "broker": "ok",
            "workers": {"alive": c.alive, "busy": c.busy, "idle": c.idle, "warming": c.warming}}
