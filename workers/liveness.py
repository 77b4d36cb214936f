"""Worker liveness: every pool process keeps a heartbeat row in the ``workers`` table.

A pool process (the process that runs tasks, named ``host:pid`` like the
leases it takes) writes its row when it starts, on every state change
(``warming`` while it compiles the kernels, ``busy`` with a job id while a task
runs, ``idle`` between tasks) and every ``FAIRWAY_HEARTBEAT_INTERVAL_S``. A row
whose beat is older than ``FAIRWAY_HEARTBEAT_TIMEOUT_S`` is a dead process. The
rows are in the service database, so this works on the embedded default
(SQLite) and on PostgreSQL alike, whatever the broker.

Readers: ``/healthz`` and the dashboard banner (:func:`app.core.census.census`), ``fairway
status`` (:func:`processes`), and the reaper, which tells a job that is only
waiting in the queue from one whose worker died (:func:`held_by_dead`,
:func:`queue_stalled`).
"""
from __future__ import annotations

import logging
import os
import socket
import threading
from datetime import timedelta

from sqlalchemy import delete, func, select

from app.core.census import alive, workers
from app.core.db import Database, upsert
from app.core.models import utcnow

log = logging.getLogger(__name__)


#: Rows of processes dead this long are deleted by the reaper, s.
FORGET_DEAD_AFTER_S = 24 * 3600


class WorkerBeat:
    """The heartbeat row of this process: :meth:`start`, :meth:`set` the state, :meth:`stop`.

    The beating thread stops by itself when the process's parent (the worker's
    main process, which hands it tasks) has died: an orphaned pool process takes
    no new task, so it must not look alive.
    """

    def __init__(self, db: Database, name: str, queue: str, interval_s: float, state: str = "idle"):
        self.db = db
        self.name = name
        self.queue = queue
        self.interval_s = float(interval_s)
        self.state = state
        self.job_id: str | None = None
        self._parent = os.getppid()
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name="fairway-worker-beat", daemon=True)

    def _write(self, *, state_changed: bool) -> None:
        now = utcnow()
        host, _, pid = self.name.rpartition(":")
        values = {"name": self.name, "queue": self.queue, "host": host or socket.gethostname(),
                  "pid": int(pid) if pid.isdigit() else os.getpid(), "state": self.state,
                  "job_id": self.job_id, "started_at": now, "state_since": now, "beat_at": now}
        keep = {"started_at"} if state_changed else {"started_at", "state_since"}
        with self.db.engine.begin() as conn:
            upsert(conn, workers, values, ["name"], keep=keep)

    def set(self, state: str, job_id: str | None = None) -> None:
        """Change the state (written at once; a database error is logged, the next beat retries)."""
        with self._lock:
            self.state, self.job_id = state, job_id
            try:
                self._write(state_changed=True)
            except Exception:
                log.warning("worker row %s not written", self.name, exc_info=True)

    def _run(self) -> None:
        while not self._stop.wait(self.interval_s):
            if os.getppid() != self._parent:
                log.warning("worker %s: parent process gone, no more heartbeats", self.name)
                return
            with self._lock:
                try:
                    self._write(state_changed=False)
                except Exception:  # database hiccup: a live process misses a beat, not more
                    log.warning("worker row %s: beat failed", self.name, exc_info=True)

    def start(self) -> WorkerBeat:
        self.started_at = utcnow()
        self.set(self.state, self.job_id)
        self._thread.start()
        return self

    def stop_when_replaced(self, timeout_s: float = 120.0) -> threading.Thread:
        """Keep beating until another live row of this queue and host, started since this one,
        says a pool process took over (then :meth:`stop`), or ``timeout_s``: the worker's own
        ``warming`` row must not vanish before its pool processes' rows appear (a census of 0
        alive in between)."""
        started = self.started_at
        host = self.name.rpartition(":")[0]

        def wait() -> None:
            deadline = utcnow() + timedelta(seconds=timeout_s)
            while utcnow() < deadline and not self._stop.is_set():
                try:
                    with self.db.engine.connect() as conn:
                        taken = conn.execute(select(func.count()).where(
                            workers.c.queue == self.queue, workers.c.host == host, workers.c.name != self.name,
                            workers.c.started_at >= started,
                            alive(2 * self.interval_s, utcnow()))).scalar()
                except Exception:
                    taken = 0
                if taken:
                    break
                self._stop.wait(min(self.interval_s, 0.5))
            self.stop()

        t = threading.Thread(target=wait, name="fairway-worker-handover", daemon=True)
        t.start()
        return t

    def stop(self) -> None:
        """Stop beating and delete the row (the process is exiting cleanly)."""
        self._stop.set()
        try:
            with self.db.engine.begin() as conn:
                conn.execute(delete(workers).where(workers.c.name == self.name))
        except Exception:
            log.warning("worker row %s not deleted", self.name, exc_info=True)


def processes(db: Database, timeout_s: float) -> list[dict]:
    """Every row, live ones first, with ``alive`` and ``beat_age_s`` (for ``fairway status``)."""
    now = utcnow()
    with db.engine.connect() as conn:
        rows = conn.execute(select(workers).order_by(workers.c.queue, workers.c.name)).mappings().all()
    out = [{**r, "beat_age_s": (now - r["beat_at"]).total_seconds()} for r in rows]
    for r in out:
        r["alive"] = r["beat_age_s"] <= timeout_s
    return sorted(out, key=lambda r: not r["alive"])


def held_by_dead(db: Database, job_id: str, timeout_s: float) -> str | None:
    """The name of a dead process that was running a task of ``job_id``, or None."""
    with db.engine.connect() as conn:
        return conn.execute(select(workers.c.name).where(
            workers.c.job_id == job_id, workers.c.state == "busy", ~alive(timeout_s, utcnow())).limit(1)
        ).scalar()


def queue_stalled(db: Database, queue: str, timeout_s: float, idle_for_s: float) -> bool:
    """True when ``queue`` has live processes and every one has been idle for ``idle_for_s``.

    A job waiting in a queue that is stalled so has lost its messages (a broker
    restarted empty): nothing else would ever run it. With no live process, or
    one busy or warming, the queue is only slow.
    """
    now = utcnow()
    with db.engine.connect() as conn:
        live = conn.execute(select(workers.c.state, workers.c.state_since).where(
            workers.c.queue == queue, alive(timeout_s, now))).all()
    limit = now - timedelta(seconds=idle_for_s)
    return bool(live) and all(state == "idle" and since <= limit for state, since in live)


def forget_dead(db: Database, after_s: float = FORGET_DEAD_AFTER_S) -> int:
    """Delete rows of processes dead for ``after_s``; return how many."""
    with db.engine.begin() as conn:
        return conn.execute(delete(workers).where(
            workers.c.beat_at < utcnow() - timedelta(seconds=after_s))).rowcount

