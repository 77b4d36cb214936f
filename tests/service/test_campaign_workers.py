"""A campaign's tasks on a migrated SQLite database, without broker or processes: the realisation
task's checks (cancelled, lease lost, stored already), idempotent rows and progress, failures naming
the cell, the aggregator's re-send of missing realisations and its give-up. The engine is replaced by
a recording fake here (the real one runs in test_campaign_e2e.py and test_campaign_faults.py)."""
from __future__ import annotations

import pytest
from sqlalchemy import select, update

from app.core.models import CampaignRealisation, Job, Organisation, utcnow
from solvers.errors import InputError
from solvers.seakeeping.version import engine_version
from tests.service.test_campaign_api import campaign
from workers import realisation, seakeeping
from workers.jobstate import claim

ENGINE = engine_version()


@pytest.fixture
def db(campaign_db):
    return campaign_db


@pytest.fixture
def runs(monkeypatch):
    """The engine replaced: records which realisations ran; a realisation's record is its coordinates."""
    import solvers.seakeeping.campaign as lib

    ran = []

    def fake(c, cell_index, realisation_index, *, cache_dir=None, on_result=None):
        ran.append((cell_index, realisation_index))
        return {"cell_index": cell_index, "realisation_index": realisation_index, "record_s": 26.0,
                "engine_version": ENGINE}

    monkeypatch.setattr(lib, "run_campaign_realisation", fake)
    return ran


def running_campaign(db, attempts: int = 0, worker: str = "w1") -> tuple[str, object]:
    """A campaign job after ``attempts`` lost attempts, claimed by coordinator ``worker``; (job id, lease)."""
    with db.sessionmaker() as s, s.begin():
        org = s.scalars(select(Organisation)).first()
        if org is None:
            org = Organisation(name="alpha")
            s.add(org)
            s.flush()
        request = {**campaign(), "vessel_ref": {"catalogue": "fishing-24"}}
        job = Job(org_id=org.id, kind="seakeeping_campaign", status="queued", created_at=utcnow(), request=request,
                  progress_total=4, max_attempts=3, attempts=attempts, time_limit_s=1000)
        s.add(job)
        s.flush()
        job_id = job.id
    return job_id, claim(db, job_id, worker, "t1", 10).lease


def rows(db, job_id):
    with db.engine.connect() as conn:
        return conn.execute(select(CampaignRealisation.cell_index, CampaignRealisation.realisation_index,
                                   CampaignRealisation.seed).where(CampaignRealisation.job_id == job_id)
                            .order_by(CampaignRealisation.cell_index, CampaignRealisation.realisation_index)).all()


def job(db, job_id) -> Job:
    with db.sessionmaker() as s:
        return s.get(Job, job_id)


def task(lease, c, r):
    return realisation.run(lease.job_id, lease.attempt, lease.worker, c, r, 212)


def test_realisation_rows_are_idempotent_and_count_the_progress(db, runs):
    job_id, lease = running_campaign(db)
    assert task(lease, 1, 0) == "stored"
    assert task(lease, 1, 0) == "stored already"  # a duplicate message runs nothing
    assert runs == [(1, 0)]
    from workers.config import load_worker_settings

    c = seakeeping.job_campaign(db, load_worker_settings(), job_id)
    assert [tuple(r) for r in rows(db, job_id)] == [(1, 0, c.seed_for(1, 0))]
    assert job(db, job_id).progress_done == 1
    # a re-run of the same realisation (another attempt) replaces the row
    seakeeping.save_realisation(lease, 1, 0, c.seed_for(1, 0), {"record_s": 26.0, "again": True,
                                                                 "engine_version": ENGINE})
    assert len(rows(db, job_id)) == 1 and job(db, job_id).progress_done == 1
    assert task(lease, 0, 1) == "stored" and job(db, job_id).progress_done == 2


def test_cancelled_or_taken_over_campaigns_run_nothing(db, runs):
    job_id, lease = running_campaign(db)
    assert task(lease, 0, 0) == "stored"
    with db.engine.begin() as conn:
        conn.execute(update(Job).where(Job.id == job_id).values(status="cancelled"))
    assert task(lease, 0, 1) == "cancelled"
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 1) == "lost"
    assert runs == [(0, 0)] and len(rows(db, job_id)) == 1  # the finished realisation is kept
    assert job(db, job_id).status == "cancelled"
    # an old attempt's leftover message after a reaper gave the job to attempt 2
    job2, lease2 = running_campaign(db, attempts=1, worker="w2")
    assert realisation.run(job2, lease2.attempt - 1, lease2.worker, 0, 0, 212) == "lost"


def test_a_failing_realisation_fails_the_campaign_naming_the_cell(db, monkeypatch):
    import solvers.seakeeping.campaign as lib

    def bad(c, cell_index, realisation_index, *, cache_dir=None, on_result=None):
        raise InputError("sea_states[0].hs_m", "too steep")

    monkeypatch.setattr(lib, "run_campaign_realisation", bad)
    job_id, lease = running_campaign(db)
    assert task(lease, 0, 1) == "failed"
    j = job(db, job_id)
    assert j.status == "failed"
    assert j.error == "input error: sea_states.0.hs_m: too steep (cell 0, realisation 1)"
    assert task(lease, 1, 1) == "lost"  # the rest skip


def _raise(raised: str):
    from celery.exceptions import SoftTimeLimitExceeded

    from workers.runner import JobFailure

    if raised == "input":
        raise InputError("sea_states[0].hs_m", "too steep")
    if raised == "stated":
        raise JobFailure("no finite roll")
    if raised == "time":
        raise SoftTimeLimitExceeded()
    raise ZeroDivisionError("solver internals")


@pytest.mark.parametrize("raised, reason", [
    ("input", "input error: sea_states.0.hs_m: too steep (cell 0, realisation 1)"),
    ("stated", "no finite roll (cell 0, realisation 1)"),
    ("time", "time limit of 212 s per realisation exceeded (cell 0, realisation 1)"),
    ("crash", "internal error (cell 0, realisation 1)"),
])
def test_each_failure_of_a_realisation_has_its_reason(db, monkeypatch, raised, reason):
    import solvers.seakeeping.campaign as lib

    monkeypatch.setattr(lib, "run_campaign_realisation", lambda *a, **k: _raise(raised))
    job_id, lease = running_campaign(db)
    assert task(lease, 0, 1) == "failed"
    j = job(db, job_id)
    assert j.status == "failed"
    assert j.error.startswith(reason) and (raised != "crash" or job_id in j.error) and "internals" not in j.error
    assert rows(db, job_id) == []


@pytest.mark.parametrize("raised, reason", [
    ("input", "input error: sea_states.0.hs_m: too steep"),  # the aggregation is not named here
    ("stated", "no finite roll (aggregation)"),
    ("time", "internal error (aggregation)"),  # the aggregation has no soft limit of its own
    ("crash", "internal error (aggregation)"),
])
def test_each_failure_of_the_aggregation_has_its_reason(db, runs, monkeypatch, raised, reason):
    job_id, lease = running_campaign(db)
    for c, r in ((0, 0), (0, 1), (1, 0), (1, 1)):
        assert task(lease, c, r) == "stored"
    monkeypatch.setattr(seakeeping, "summarise", lambda lease, c: _raise(raised))
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 1) == "failed"
    j = job(db, job_id)
    assert j.status == "failed" and j.result is None
    assert j.error == reason if raised in ("input", "stated") else j.error.startswith(reason) and job_id in j.error


def test_a_campaign_cancelled_during_its_aggregation_is_left_cancelled(db, runs, monkeypatch):
    job_id, lease = running_campaign(db)
    for c, r in ((0, 0), (0, 1), (1, 0), (1, 1)):
        assert task(lease, c, r) == "stored"

    def cancelled_meanwhile(lease, c):
        with db.engine.begin() as conn:
            conn.execute(update(Job).where(Job.id == job_id).values(status="cancelled"))
        return {"n_realisations": 4}

    monkeypatch.setattr(seakeeping, "summarise", cancelled_meanwhile)
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 1) == "lost"
    j = job(db, job_id)
    assert (j.status, j.error, j.result) == ("cancelled", None, None)


def test_aggregator_resends_missing_realisations_then_gives_up(db, runs, monkeypatch):
    job_id, lease = running_campaign(db)
    sent = []
    monkeypatch.setattr(seakeeping, "send_round", lambda lease, c, s, missing, round_: sent.append((missing, round_)))
    for c, r in ((0, 0), (0, 1), (1, 1)):
        task(lease, c, r)
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 1) == "resent"
    assert sent == [([(1, 0)], 2)]
    assert job(db, job_id).status == "running"
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, seakeeping.MAX_ROUNDS) == "failed"
    j = job(db, job_id)
    assert j.status == "failed" and j.error.startswith("1 realisation(s) not stored after 3 rounds")


def test_a_stopping_worker_gives_the_campaign_back(db, monkeypatch):
    """Cold shutdown (billiard raises SystemExit in the task): the job is queued again, the attempt not
    counted, the coordinator re-sent; stored realisations stay."""
    import solvers.seakeeping.campaign as lib
    from app.core import dispatch
    from workers.config import load_worker_settings

    def stopping(c, cell_index, realisation_index, *, cache_dir=None, on_result=None):
        raise SystemExit(1)

    sent = []
    monkeypatch.setattr(dispatch, "send", lambda job_id, kind, limit: sent.append((job_id, kind, limit)) or "t")
    job_id, lease = running_campaign(db)
    c = seakeeping.job_campaign(db, load_worker_settings(), job_id)
    seakeeping.save_realisation(lease, 0, 0, c.seed_for(0, 0), {"record_s": 26.0, "engine_version": ENGINE})
    monkeypatch.setattr(lib, "run_campaign_realisation", stopping)
    with pytest.raises(SystemExit):
        task(lease, 0, 1)
    j = job(db, job_id)
    assert (j.status, j.attempts, j.worker) == ("queued", 0, None)
    assert sent == [(job_id, "seakeeping_campaign", 1000)]
    assert len(rows(db, job_id)) == 1
    assert task(lease, 1, 0) == "lost"  # the old attempt's other messages skip


def test_a_campaign_between_its_tasks_is_waiting_not_held(db, runs, monkeypatch):
    """Each realisation task ends by marking the campaign waiting (no task holds it), the next one's
    first beat holds it again: a queue ahead of its realisations is then no fault (test_liveness.py)."""
    job_id, lease = running_campaign(db)
    assert job(db, job_id).waiting_since is None  # the coordinator holds it
    assert task(lease, 0, 0) == "stored" and job(db, job_id).waiting_since is not None
    lease.beat()  # the next realisation starts
    assert job(db, job_id).waiting_since is None
    assert task(lease, 0, 0) == "stored already" and job(db, job_id).waiting_since is not None
    monkeypatch.setattr(seakeeping, "send_round", lambda *a: None)
    lease.beat()
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 1) == "resent"
    assert job(db, job_id).waiting_since is not None


def test_records_of_another_engine_version_are_recomputed_never_aggregated(db, runs, monkeypatch):
    """A campaign resumed after an upgrade: rows the old engine stored count as missing, are run again
    and replace the old rows; the aggregate refuses rows of another version (never pools them)."""
    from workers.config import load_worker_settings

    job_id, lease = running_campaign(db)
    c = seakeeping.job_campaign(db, load_worker_settings(), job_id)
    for cell, r in ((0, 0), (0, 1), (1, 0)):
        seakeeping.save_realisation(lease, cell, r, c.seed_for(cell, r),
                                    {"cell_index": cell, "realisation_index": r, "record_s": 26.0,
                                     "engine_version": "0+old"})
    seakeeping.save_realisation(lease, 1, 1, c.seed_for(1, 1), {"cell_index": 1, "realisation_index": 1,
                                                                 "record_s": 26.0})  # written before versions
    assert seakeeping.stored_keys(db, job_id) == set()
    assert seakeeping.missing_realisations(db, job_id, c) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert job(db, job_id).progress_done == 0  # none of this engine's
    from workers.runner import JobFailure

    with pytest.raises(JobFailure, match="0\\+old"):
        seakeeping.summarise(lease, c)
    assert task(lease, 0, 1) == "stored" and runs == [(0, 1)]  # run again, not "stored already"
    assert len(rows(db, job_id)) == 4 and job(db, job_id).progress_done == 1
    sent = []
    monkeypatch.setattr(seakeeping, "send_round", lambda lease, c, s, missing, round_: sent.append(missing))
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 1) == "resent"
    assert sent == [[(0, 0), (1, 0), (1, 1)]]
    for cell, r in sent[0]:
        assert task(lease, cell, r) == "stored"
    assert seakeeping.aggregate(job_id, lease.attempt, lease.worker, 2) == "succeeded"
    result = job(db, job_id).result
    assert result["engine_version"] == ENGINE and result["n_realisations"] == 4
