"""Job state machine of the workers, on a migrated SQLite database (no broker, no processes):
claims by compare-and-set, fenced leases, idempotent results, cancellation, the
reaper's re-queue / re-dispatch / give-up decisions, the runner's outcomes."""
from __future__ import annotations

from datetime import timedelta

import pytest
from sqlalchemy import func, select, update

from app.core.models import Job, Organisation, SquatOffsetResult, utcnow
from workers import jobstate
from workers.jobstate import JobCancelled, LeaseLost, claim


def new_job(db, **values) -> str:
    with db.sessionmaker() as s, s.begin():
        org = s.scalars(select(Organisation).where(Organisation.name == "alpha")).first()
        if org is None:
            org = Organisation(name="alpha")
            s.add(org)
            s.flush()
        job = Job(org_id=org.id, kind="squat_study", status="queued", created_at=utcnow(),
                  request={"offsets_m": [0.0, 1.0]}, progress_total=2, max_attempts=3, time_limit_s=100)
        for k, v in values.items():
            setattr(job, k, v)
        s.add(job)
        s.flush()
        return job.id


def row(db, job_id) -> Job:
    with db.sessionmaker() as s:
        return s.get(Job, job_id)


def age(db, job_id, **columns_s) -> None:
    """Move the job's timestamps ``columns_s`` seconds into the past."""
    now = utcnow()
    with db.engine.begin() as conn:
        conn.execute(update(Job).where(Job.id == job_id).values(
            {k: now - timedelta(seconds=v) for k, v in columns_s.items()}))


def test_claim_is_exclusive_and_counts_attempts(db):
    job_id = new_job(db)
    first = claim(db, job_id, "w1", "t1", 10)
    assert first.lease is not None and first.lease.attempt == 1
    second = claim(db, job_id, "w2", "t2", 10)  # a duplicate message
    assert second.lease is None and "running" in second.why
    r = row(db, job_id)
    assert (r.status, r.attempts, r.worker, r.celery_task_id) == ("running", 1, "w1", "t1")
    assert r.started_at is not None and r.heartbeat_at is not None


def test_claim_takes_over_an_abandoned_run_but_not_a_live_one(db):
    job_id = new_job(db)
    old = claim(db, job_id, "w1", None, 10).lease
    assert claim(db, job_id, "w2", None, 10).lease is None
    age(db, job_id, heartbeat_at=11)
    new = claim(db, job_id, "w2", None, 10).lease
    assert new is not None and new.attempt == 2
    with pytest.raises(LeaseLost):  # the old attempt is fenced off
        old.progress(1, 2)
    with pytest.raises(LeaseLost):
        old.save_offset_result(0, 0.0, {"x": 1})
    new.progress(1, 2)
    assert row(db, job_id).progress_done == 1


def test_terminal_jobs_are_not_claimed(db):
    for status in ("succeeded", "failed", "cancelled"):
        job_id = new_job(db, status=status)
        got = claim(db, job_id, "w", None, 10)
        assert got.lease is None and status in got.why
        assert row(db, job_id).status == status


def test_claim_fails_a_job_out_of_attempts(db):
    job_id = new_job(db, attempts=3)
    got = claim(db, job_id, "w", None, 10)
    assert got.lease is None and "attempts" in got.why
    r = row(db, job_id)
    assert r.status == "failed" and "3 attempts" in r.error


def test_results_are_upserted_once_per_offset(db):
    job_id = new_job(db)
    lease = claim(db, job_id, "w", None, 10).lease
    lease.save_offset_result(0, 0.0, {"sinkage_m": 0.1})
    lease.save_offset_result(0, 0.0, {"sinkage_m": 0.2, "bad": float("nan")})
    lease.save_offset_result(1, 1.0, {"sinkage_m": 0.3})
    with db.sessionmaker() as s:
        rows = s.scalars(select(SquatOffsetResult).where(SquatOffsetResult.job_id == job_id)
                         .order_by(SquatOffsetResult.offset_index)).all()
        assert [(r.offset_index, r.payload) for r in rows] == [
            (0, {"sinkage_m": 0.2, "bad": None}), (1, {"sinkage_m": 0.3})]
    lease.succeed()
    r = row(db, job_id)
    assert (r.status, r.progress_done, r.error) == ("succeeded", 2, None) and r.finished_at is not None


def test_cancel_stops_the_attempt_and_is_never_overwritten(db):
    job_id = new_job(db)
    lease = claim(db, job_id, "w", None, 10).lease
    with db.engine.begin() as conn:  # what the API does
        conn.execute(update(Job).where(Job.id == job_id).values(status="cancelled", finished_at=utcnow()))
    with pytest.raises(JobCancelled):
        lease.progress(1, 2)
    with pytest.raises(JobCancelled):
        lease.succeed()
    with pytest.raises(JobCancelled):
        lease.fail("boom")
    assert row(db, job_id).status == "cancelled"


def test_a_study_cancelled_while_running_solves_no_further_offset(db, settings, monkeypatch):
    import solvers.squat
    from workers import squat
    from workers.runner import run_job

    job_id = new_job(db)
    solved = []

    def solver(*, offsets_m, progress, **_kw):  # the solver calls progress after each offset
        for k, _ in enumerate(offsets_m):
            solved.append(k)
            if k == 0:
                with db.engine.begin() as conn:  # the API's cancel, while offset 0 is solved
                    conn.execute(update(Job).where(Job.id == job_id).values(status="cancelled"))
            progress(k + 1, len(offsets_m))
        return {"results": [{} for _ in offsets_m]}

    monkeypatch.setattr(squat, "solver_arguments", lambda ctx: {"offsets_m": [0.0, 1.0, 2.0]})
    monkeypatch.setattr(solvers.squat, "run_squat_study", solver)
    assert run_job(job_id, squat.run, settings=settings) == "cancelled"
    assert solved == [0] and row(db, job_id).status == "cancelled"


def test_requeue_stale_once_even_with_two_reapers(db):
    job_id = new_job(db)
    claim(db, job_id, "w1", None, 10)
    assert jobstate.requeue_stale(db, 10, 30) == ([], [])  # fresh heartbeat: left alone
    age(db, job_id, heartbeat_at=11)
    first = jobstate.requeue_stale(db, 10, 30)
    second = jobstate.requeue_stale(db, 10, 30)
    assert [r.job_id for r in first[0]] == [job_id] and second == ([], [])
    r = row(db, job_id)
    assert (r.status, r.attempts, r.worker) == ("queued", 1, None)


def test_requeue_stale_gives_up_with_reasons(db):
    out_of_attempts = new_job(db, max_attempts=1)
    claim(db, out_of_attempts, "w1", None, 10)
    overran = new_job(db)
    claim(db, overran, "w2", None, 10)
    age(db, out_of_attempts, heartbeat_at=11)
    age(db, overran, heartbeat_at=11, started_at=200)  # time_limit_s=100, + 30 s grace
    requeued, failed = jobstate.requeue_stale(db, 10, 30)
    assert requeued == [] and sorted(failed) == sorted([out_of_attempts, overran])
    assert "gave up after 1 attempts: worker w1 lost" in row(db, out_of_attempts).error
    assert "time limit of 100 s exceeded" in row(db, overran).error


def test_redispatch_of_queued_jobs_never_picked_up(db):
    job_id = new_job(db)
    assert jobstate.redispatch_due(db, 30) == []
    age(db, job_id, created_at=31)
    assert [r.job_id for r in jobstate.redispatch_due(db, 30)] == [job_id]
    assert jobstate.redispatch_due(db, 30) == []  # the dispatch time was claimed
    age(db, job_id, heartbeat_at=31)
    assert [r.job_id for r in jobstate.redispatch_due(db, 30)] == [job_id]


def test_reap_once_sends_what_it_claimed(db, settings, monkeypatch):
    from app.core import dispatch
    from workers import reaper

    sent = []
    monkeypatch.setattr(dispatch, "send", lambda job_id, kind, t: sent.append((job_id, kind, t)) or "tid")
    stale = new_job(db)
    claim(db, stale, "w1", None, 10)
    age(db, stale, heartbeat_at=11)
    lost = new_job(db)
    age(db, lost, created_at=31)
    report = reaper.reap_once(settings)
    assert report.requeued == [stale] and report.redispatched == [lost]
    assert sorted(sent) == sorted([(stale, "squat_study", 100), (lost, "squat_study", 100)])
    assert reaper.reap_once(settings).requeued == []


@pytest.mark.parametrize("raised, status, reason", [
    (None, "succeeded", None),
    ("input", "failed", "input error: canal.depth_m: must be greater than the draft"),
    ("crash", "failed", "internal"),  # workers.runner.internal_error: the exception's text stays in the log
    ("stated", "failed", "no finite sinkage at offset 1"),  # JobFailure: its message as is
    ("time", "failed", "time limit of 100 s exceeded"),  # the soft limit
    ("cancel", "cancelled", None),
])
def test_runner_records_each_outcome(db, settings, raised, status, reason):
    from solvers.errors import InputError
    from workers.runner import run_job

    job_id = new_job(db)

    def body(ctx):
        ctx.progress(1, 2)
        ctx.lease.save_offset_result(0, 0.0, {"ok": True})
        if raised == "input":
            raise InputError("canal.depth_m", "must be greater than the draft")
        if raised == "crash":
            return 1 / 0
        if raised == "stated":
            from workers.runner import JobFailure

            raise JobFailure("no finite sinkage at offset 1")
        if raised == "time":
            from celery.exceptions import SoftTimeLimitExceeded

            raise SoftTimeLimitExceeded()
        if raised == "cancel":
            with db.engine.begin() as conn:
                conn.execute(update(Job).where(Job.id == job_id).values(status="cancelled"))
            ctx.progress(2, 2)
        return {"mesh": "coarse"}

    assert run_job(job_id, body, task_id="t", settings=settings) == status
    r = row(db, job_id)
    if reason == "internal":
        from workers.runner import internal_error

        reason = internal_error(job_id)
    assert (r.status, r.error, r.attempts) == (status, reason, 1)
    # a duplicate message after the outcome does nothing
    assert run_job(job_id, body, settings=settings).startswith("skipped")
    with db.sessionmaker() as s:
        assert s.scalar(select(func.count()).select_from(SquatOffsetResult)) == 1


def test_dispatch_checks_kind_and_time_limit():
    from app.core.dispatch import enqueue_job, time_limits

    with pytest.raises(ValueError, match="kind"):
        enqueue_job("x", "bogus", 10)
    with pytest.raises(ValueError, match="time_limit_s"):
        time_limits(0)
    assert time_limits(100) == (100, 130)


def test_dispatch_imports_no_solver():
    import subprocess
    import sys

    code = ("import sys, app.core.dispatch; "
            "bad = [m for m in sys.modules if m.startswith(('solvers', 'celery', 'numpy'))]; "
            "print(bad); sys.exit(1 if bad else 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.fixture(params=["memory", pytest.param("redis", marks=pytest.mark.integration)])
def broadcasting_celery(request, monkeypatch):
    """The dispatcher's producer replaced by a Celery app on a broker that broadcasts (kombu's in-process
    transport; Redis from ``FAIRWAY_TEST_REDIS_URL``) with a stand-in squat task recording the jobs it ran."""
    import os
    import uuid

    from celery import Celery

    from app.core import dispatch
    from app.core.kinds import KINDS, JobKind
    from tests.conftest import require

    broker = "memory://"
    if request.param == "redis":
        broker = os.environ.get("FAIRWAY_TEST_REDIS_URL", "")
        require(broker.startswith("redis"), "FAIRWAY_TEST_REDIS_URL not set")
    queue = f"fairway-test-{uuid.uuid4().hex[:8]}"
    app = Celery("fairway-test", broker=broker, set_as_current=False)
    app.conf.update(task_default_queue=queue, task_ignore_result=True, worker_hijack_root_logger=False)
    app.ran = []

    @app.task(name=KINDS[JobKind.SQUAT_STUDY].task, shared=False)  # shared tasks join every later app
    def run_squat_study(job_id):
        app.ran.append(job_id)

    monkeypatch.setattr(dispatch, "_producer", app)  # sends to its task_default_queue
    return app


def test_a_revoked_job_is_discarded_by_a_live_worker(broadcasting_celery):
    import time
    import uuid

    from celery.contrib.testing.worker import start_worker
    from celery.worker import state

    from app.core import dispatch

    cancelled, live = uuid.uuid4().hex, uuid.uuid4().hex
    with start_worker(broadcasting_celery, perform_ping_check=False):
        assert dispatch.revoke_job(cancelled) is True
        deadline = time.monotonic() + 10
        while cancelled not in state.revoked and time.monotonic() < deadline:  # the broadcast reached it
            time.sleep(0.02)
        assert dispatch.send(cancelled, "squat_study", 100) == cancelled  # the task id is the job id
        dispatch.send(live, "squat_study", 100)
        while live not in broadcasting_celery.ran and time.monotonic() < deadline:
            time.sleep(0.02)
    assert broadcasting_celery.ran == [live]  # FIFO: the cancelled job's message came first and was dropped


def test_revoke_sends_nothing_on_the_embedded_broker(settings, monkeypatch):
    from celery import Celery

    from app.core import dispatch
    from app.core.broker import embedded_broker_url

    app = Celery("fairway-test", broker=embedded_broker_url(settings), set_as_current=False)
    monkeypatch.setattr(dispatch, "_producer", app)
    assert dispatch.revoke_job("abc") is False
    assert not (settings.home / "broker.db").exists()  # not even connected: no undeliverable broadcast stored


def test_revoke_with_the_broker_down_raises_quickly(monkeypatch):
    import time

    from celery import Celery
    from kombu.exceptions import OperationalError

    from app.core import dispatch

    monkeypatch.setattr(dispatch, "_producer",
                        Celery("fairway-test", broker="redis://127.0.0.1:1/0", set_as_current=False))
    began = time.monotonic()
    with pytest.raises(OperationalError):
        dispatch.revoke_job("abc")
    assert time.monotonic() - began < 2 * dispatch.BROKER_CHECK_TIMEOUT_S + 1


def test_heartbeat_beats_and_notices_cancellation(db):
    import time

    from workers.heartbeat import Heartbeat

    job_id = new_job(db)
    lease = claim(db, job_id, "w", None, 10).lease
    age(db, job_id, heartbeat_at=5)
    before = row(db, job_id).heartbeat_at
    with Heartbeat(lease, 0.05) as hb:
        time.sleep(0.3)
        assert row(db, job_id).heartbeat_at > before + timedelta(seconds=4)
        hb.check()
        with db.engine.begin() as conn:
            conn.execute(update(Job).where(Job.id == job_id).values(status="cancelled"))
        time.sleep(0.3)
        with pytest.raises(JobCancelled):
            hb.check()


def test_reaper_prunes_delivered_messages_of_the_embedded_broker(settings):
    from sqlalchemy import create_engine, text

    from app.core.broker import embedded_broker_url
    from workers.reaper import prune_embedded_broker

    assert prune_embedded_broker(settings) == 0  # no broker file yet
    from celery import Celery

    app = Celery("t", broker=embedded_broker_url(settings), set_as_current=False)
    with app.connection_for_write() as conn:
        q = conn.SimpleQueue("fairway-test")
        for i in range(3):
            q.put({"i": i})
        q.get(timeout=5).ack()
        q.close()
    assert prune_embedded_broker(settings) == 1
    engine = create_engine(embedded_broker_url(settings).removeprefix("sqla+"))
    with engine.connect() as c:
        assert c.execute(text("SELECT count(*) FROM kombu_message")).scalar() == 2
    engine.dispose()


def test_squat_job_that_the_solver_refuses_fails_naming_the_request_field(db, settings, hull_data_dir):
    from workers import squat
    from workers.runner import run_job

    request = {"vessel": "kcs-model", "vessel_ref": {"catalogue": "kcs-model"},
               "canal": {"width_m": 6.0, "depth_m": 0.6, "points_y_z_m": None},
               "offsets_m": [0.0, 50.0], "gm_m": None, "required_ukc_m": None, "mesh": "coarse"}
    job_id = new_job(db, request=request)
    assert run_job(job_id, squat.run, settings=settings) == "failed"
    r = row(db, job_id)
    assert r.status == "failed" and r.error.startswith("input error: offsets_m.1: "), r.error


def test_free_surface_job_the_solver_refuses_fails_naming_the_request_field(db, settings, hull_data_dir):
    """A refusal met in the worker (here a stored request that skipped the API's check) fails the job
    with the free-surface field and rule."""
    from workers import squat
    from workers.runner import run_job

    request = {"vessel": "fishing-24", "vessel_ref": {"catalogue": "fishing-24"},
               "canal": {"width_m": "inf", "depth_m": 3.5, "points_y_z_m": None}, "offsets_m": [0.0],
               "gm_m": None, "required_ukc_m": None, "mesh": "coarse", "method": "free_surface",
               "free_surface": {"cells_per_lpp": 40, "cells_per_beam": 6, "truncation_lpp": 2.0}}
    job_id = new_job(db, request=request, progress_total=1)
    assert run_job(job_id, squat.run, settings=settings) == "failed"
    r = row(db, job_id)
    assert r.error.startswith("input error: free_surface.truncation_lpp: "), r.error
    assert "ship lengths" in r.error


def test_squat_job_with_speeds_stores_each_offsets_speed_table(db, settings):
    from workers import squat
    from workers.runner import run_job

    request = {"vessel": "mega-jumbo", "vessel_ref": {"catalogue": "mega-jumbo"},
               "canal": {"width_m": 600.0, "depth_m": 19.65, "points_y_z_m": None},
               "offsets_m": [0.0, 150.0], "gm_m": 5.0, "mesh": "coarse", "speeds_m_s": [2.0, 5.0]}
    job_id = new_job(db, request=request)
    assert run_job(job_id, squat.run, settings=settings) == "succeeded", row(db, job_id).error
    with db.sessionmaker() as s:
        rows = list(s.scalars(select(SquatOffsetResult).where(SquatOffsetResult.job_id == job_id)
                              .order_by(SquatOffsetResult.offset_index)))
    assert row(db, job_id).result["speeds_m_s"] == [2.0, 5.0]
    for r in rows:
        p = r.payload
        assert [x["speed_m_s"] for x in p["at_speeds"]] == [2.0, 5.0]
        for x in p["at_speeds"]:  # the stored offset is at 1 m/s; each speed scales it by U^2
            assert x["sinkage_m"] == pytest.approx(x["speed_m_s"] ** 2 * p["sinkage_m"], rel=1e-12)
            assert x["keel_clearance_m"] == pytest.approx(19.65 - 17.0 - x["sinkage_max_m"], rel=1e-12)
