"""Worker liveness rows and the reaper's reading of them, on a migrated SQLite database (no broker, no
processes): a job waiting in the queue behind a busy worker costs no attempt, a job whose worker died
does; the census ``/healthz`` and ``fairway status`` read."""
from __future__ import annotations

from datetime import timedelta

from sqlalchemy import update

from app.core.census import census
from app.core.models import WorkerProcess, utcnow
from tests.service.test_workers import age, new_job, row
from workers import liveness
from workers.jobstate import claim, requeue_stale
from workers.runner import DETACHED, run_job

TIMEOUT_S = 10  # the heartbeat timeout of test_workers' settings


def worker(db, name: str, state: str, job_id: str | None = None) -> liveness.WorkerBeat:
    """A worker process's row (written once; no beating thread)."""
    beat = liveness.WorkerBeat(db, name, "fairway", 1.0)
    beat.set(state, job_id)
    return beat


def age_worker(db, name: str, **columns_s) -> None:
    now = utcnow()
    with db.engine.begin() as conn:
        conn.execute(update(WorkerProcess).where(WorkerProcess.name == name).values(
            {k: now - timedelta(seconds=v) for k, v in columns_s.items()}))


def detached_job(db, settings) -> str:
    """A job whose coordinator handed the work to queued tasks (a campaign after its chord was sent)."""
    job_id = new_job(db)
    assert run_job(job_id, lambda ctx: DETACHED, settings=settings) == "detached"
    return job_id


def reap(db):
    return requeue_stale(db, TIMEOUT_S, 30, queue="fairway", idle_for_s=2)


def test_waiting_behind_a_busy_worker_costs_no_attempt(db, settings):
    """Issue 18 item 14: campaigns queued behind a long realisation were re-queued with attempts 2."""
    other = new_job(db)
    worker(db, "host:1", "busy", other)  # the one worker, busy with a long task of another job
    waiting = detached_job(db, settings)
    assert row(db, waiting).waiting_since is not None
    age(db, waiting, heartbeat_at=TIMEOUT_S + 60)  # nothing of it has run for a minute past the timeout
    for _ in range(3):
        assert reap(db) == ([], [])
    r = row(db, waiting)
    assert (r.status, r.attempts) == ("running", 1)
    # a duplicate coordinator message does not take it over either
    assert claim(db, waiting, "host:9", None, TIMEOUT_S).lease is None


def test_a_task_starting_ends_the_wait_and_its_death_costs_an_attempt(db, settings):
    from workers.jobstate import Lease

    job_id = detached_job(db, settings)
    r = row(db, job_id)
    lease = Lease(db, job_id, r.attempts, r.worker)
    lease.beat()  # a realisation task starts on host:2 ...
    worker(db, "host:2", "busy", job_id)
    assert row(db, job_id).waiting_since is None
    age(db, job_id, heartbeat_at=TIMEOUT_S + 1)  # ... and its process is SIGKILLed
    age_worker(db, "host:2", beat_at=TIMEOUT_S + 1)
    to_send, failed = reap(db)
    assert [d.job_id for d in to_send] == [job_id] and failed == []
    assert (row(db, job_id).status, row(db, job_id).attempts) == ("queued", 1)
    assert claim(db, job_id, "host:3", None, TIMEOUT_S).lease.attempt == 2  # counted


def test_a_dead_process_that_ran_a_waiting_job_is_a_lost_lease(db, settings):
    """Two realisations at once: one ends (the job marked waiting), the other's process dies."""
    job_id = detached_job(db, settings)
    worker(db, "host:2", "busy", job_id)
    age_worker(db, "host:2", beat_at=TIMEOUT_S + 1)
    age(db, job_id, heartbeat_at=TIMEOUT_S + 1)
    assert [d.job_id for d in reap(db)[0]] == [job_id]
    assert row(db, job_id).attempts == 1


def test_a_stalled_queue_re_sends_a_waiting_job_without_counting(db, settings):
    """Every live worker idle for a while and the job still waiting: its messages were lost."""
    job_id = detached_job(db, settings)
    worker(db, "host:1", "idle")
    age(db, job_id, heartbeat_at=TIMEOUT_S + 1)
    assert reap(db) == ([], [])  # idle only just now: it may be between two tasks
    age_worker(db, "host:1", state_since=3)
    to_send, failed = reap(db)
    assert [d.job_id for d in to_send] == [job_id] and failed == []
    r = row(db, job_id)
    assert (r.status, r.attempts, r.waiting_since) == ("queued", 0, None)
    assert claim(db, job_id, "host:1", None, TIMEOUT_S).lease.attempt == 1


def test_no_live_worker_leaves_waiting_jobs_alone(db, settings):
    job_id = detached_job(db, settings)
    worker(db, "host:1", "idle")
    age_worker(db, "host:1", beat_at=TIMEOUT_S + 1, state_since=TIMEOUT_S + 1)  # dead, and idle when it died
    age(db, job_id, heartbeat_at=TIMEOUT_S + 1)
    assert reap(db) == ([], [])


def test_a_held_job_without_worker_rows_is_lost_as_before(db):
    job_id = new_job(db)
    claim(db, job_id, "w1", None, TIMEOUT_S)
    age(db, job_id, heartbeat_at=TIMEOUT_S + 1)
    assert [d.job_id for d in reap(db)[0]] == [job_id]


def test_census_counts_live_processes_by_state(db):
    assert census(db, "fairway", TIMEOUT_S).status == "degraded"
    worker(db, "h:1", "warming")
    assert census(db, "fairway", TIMEOUT_S).status == "warming up"
    worker(db, "h:2", "busy", "j")
    worker(db, "h:3", "idle")
    worker(db, "h:4", "idle")
    age_worker(db, "h:4", beat_at=TIMEOUT_S + 1)
    c = census(db, "fairway", TIMEOUT_S)
    assert (c.warming, c.busy, c.idle, c.alive, c.status) == (1, 1, 1, 3, "ok")
    assert census(db, "other-queue", TIMEOUT_S).alive == 0
    rows = liveness.processes(db, TIMEOUT_S)
    assert [r["name"] for r in rows if not r["alive"]] == ["h:4"]
    # a clean exit deletes the row; rows dead for a day are forgotten by the reaper
    liveness.WorkerBeat(db, "h:3", "fairway", 1.0).stop()
    age_worker(db, "h:4", beat_at=liveness.FORGET_DEAD_AFTER_S + 1)
    assert liveness.forget_dead(db) == 1
    assert sorted(r["name"] for r in liveness.processes(db, TIMEOUT_S)) == ["h:1", "h:2"]


def test_worker_beat_keeps_its_start_and_stops_with_its_parent(db, monkeypatch):
    import time

    beat = liveness.WorkerBeat(db, "h:7", "fairway", 0.05, state="warming").start()
    try:
        first = liveness.processes(db, TIMEOUT_S)[0]
        time.sleep(0.3)
        beat.set("idle")
        again = liveness.processes(db, TIMEOUT_S)[0]
        assert again["started_at"] == first["started_at"] and again["beat_at"] > first["beat_at"]
        assert again["state"] == "idle" and again["state_since"] > first["state_since"]
        monkeypatch.setattr(liveness.os, "getppid", lambda: -1)  # the worker's main process died
        time.sleep(0.3)
        assert not beat._thread.is_alive()
    finally:
        beat.stop()


def test_task_job_id_names_the_job_of_each_fairway_task():
    from workers.celery_app import task_job_id

    assert task_job_id("fairway.run_squat_study", ["j1"]) == "j1"
    assert task_job_id("fairway.aggregate_campaign", [["stored"], "j2", 1, "w", 1]) == "j2"
    assert task_job_id("celery.chord_unlock", ["x"]) is None


def test_the_workers_own_row_stays_until_a_pool_process_row_takes_over(db):
    """``fairway worker``'s ``warming`` row is dropped at Celery's worker_ready only once a pool
    process of the same host has beaten: it was dropped at once, and the spawned pool processes'
    rows came seconds later (``fairway status``: 0 alive in between)."""
    import time

    main = liveness.WorkerBeat(db, "h:10", "fairway", 0.05, state="warming").start()
    stale = liveness.WorkerBeat(db, "h:9", "fairway", 0.05)  # a row older than the worker: no hand-over
    stale._write(state_changed=True)
    db_rows = lambda: sorted(r["name"] for r in liveness.processes(db, TIMEOUT_S))  # noqa: E731
    with db.engine.begin() as conn:
        conn.execute(update(WorkerProcess).where(WorkerProcess.name == "h:9")
                     .values(started_at=utcnow() - timedelta(seconds=60)))
    handover = main.stop_when_replaced(timeout_s=30)
    time.sleep(0.5)
    assert "h:10" in db_rows()  # no pool process of this worker yet: still there
    pool = liveness.WorkerBeat(db, "h:11", "fairway", 0.05).start()
    try:
        handover.join(5)
        assert not handover.is_alive() and db_rows() == ["h:11", "h:9"]
    finally:
        pool.stop()
