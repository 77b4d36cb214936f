"""The polled read routes (``GET /v1/squat-studies/{id}`` and the job lists): one statement
for the key check and the job (with its offsets), statements on an autocommit connection,
and the key still checked on every request (a revocation refuses the next request at once).

The statement counts are what the latency work rests on (docs/reliability.md, Load): on
PostgreSQL each statement is a round trip to a server process that must be scheduled. The
PostgreSQL variants need ``FAIRWAY_TEST_DATABASE_URL`` (skipped locally without it)."""
from __future__ import annotations

import pytest
from sqlalchemy import event

from app.auth import revoke_key
from app.core.db import session_scope
from app.core.models import ApiKey, Job, SquatOffsetResult, utcnow
from tests.service._api_support import assert_problem, study


class Statements:
    """The SQL statements the app's engine sends, and whether each ran on an autocommit connection."""

    def __init__(self, engine):
        self.engine, self.seen = engine, []
        event.listen(engine, "before_cursor_execute", self._record)

    def _record(self, conn, cursor, statement, parameters, context, executemany):
        dbapi = cursor.connection
        autocommit = getattr(dbapi, "autocommit", None)
        if autocommit is None or not isinstance(autocommit, bool):  # sqlite3: isolation_level None
            autocommit = dbapi.isolation_level is None
        self.seen.append((statement.split(None, 1)[0].upper(), autocommit))

    def clear(self):
        self.seen.clear()

    def close(self):
        event.remove(self.engine, "before_cursor_execute", self._record)


def _succeeded_study(svc, org: str = "alpha", n_offsets: int = 3) -> str:
    """A succeeded squat study of ``org`` with ``n_offsets`` stored offset results (as a worker leaves it)."""
    with session_scope(svc.settings) as s:
        org_id = s.query(ApiKey).filter(ApiKey.prefix == svc.keys[org][:12]).one().org_id
        job = Job(org_id=org_id, kind="squat_study", status="succeeded", request={**study(), "vessel_ref": {"x": 1}},
                  progress_done=n_offsets, progress_total=n_offsets, attempts=1, time_limit_s=600,
                  created_at=utcnow(), started_at=utcnow(), finished_at=utcnow(), result={"n_panels": 608})
        s.add(job)
        s.flush()
        for i in reversed(range(n_offsets)):  # stored out of order: the answer must be in offset order
            s.add(SquatOffsetResult(job_id=job.id, offset_index=i, offset_m=75.0 * i,
                                    payload={"offset_m": 75.0 * i, "squat_m": [0.1 * i, 0.2 * i]}))
        return job.id


def _read_path(svc):
    c = svc.client
    engine = c.app.state.db.engine
    job_id = _succeeded_study(svc)
    queued = c.post("/v1/squat-studies", json=study(), headers=svc.h()).json()["id"]
    sql = Statements(engine)  # PostgreSQL's pre-ping of a checkout is no cursor statement: not counted
    try:
        r = c.get(f"/v1/squat-studies/{job_id}", headers=svc.h())
        assert r.status_code == 200, r.text
        body = r.json()
        assert body["status"] == "succeeded" and "vessel_ref" not in body["request"]
        assert body["result"]["n_panels"] == 608
        assert [o["offset_m"] for o in body["result"]["offsets"]] == [0.0, 75.0, 150.0]  # once each, in order
        assert body["result"]["offsets"][2]["squat_m"] == pytest.approx([0.2, 0.4])
        assert sql.seen == [("SELECT", True)], sql.seen  # key + job + offsets: one statement, autocommit
        sql.clear()
        r = c.get(f"/v1/squat-studies/{queued}", headers=svc.h())
        assert r.status_code == 200 and r.json()["result"] is None and r.json()["status"] == "queued"
        # key + job, then the workers' census for progress.stage (queued jobs only), on the same
        # autocommit connection
        assert sql.seen == [("SELECT", True), ("SELECT", True)], sql.seen
        sql.clear()
        page = c.get("/v1/squat-studies?page_size=1", headers=svc.h())
        assert page.status_code == 200, page.text
        assert [j["id"] for j in page.json()["items"]] == [queued] and page.json()["next_page_token"]
        assert sql.seen == [("SELECT", True)] * 3, sql.seen  # key, page, census (a queued job on it)
    finally:
        sql.close()


def _revocation_at_once(svc):
    c = svc.client
    job_id = _succeeded_study(svc)
    for path in (f"/v1/squat-studies/{job_id}", "/v1/squat-studies"):
        assert c.get(path, headers=svc.h()).status_code == 200
    with session_scope(svc.settings) as s:  # another session, as `fairway keys revoke` in another process
        revoke_key(s, svc.keys["alpha"][:12])
    for path in (f"/v1/squat-studies/{job_id}", "/v1/squat-studies", "/v1/squat-studies/nosuchjob"):
        body = assert_problem(c.get(path, headers=svc.h()), 401, "X-API-Key")
        assert svc.keys["alpha"] not in body["detail"] and job_id not in body["detail"]
    assert c.get("/v1/squat-studies", headers=svc.h("beta")).status_code == 200  # other organisation unaffected


def test_show_and_list_statements(service):
    _read_path(service)


def test_revocation_refuses_the_next_show_and_list(service):
    _revocation_at_once(service)


def test_key_checked_before_the_job_is_looked_at(service):
    c = service.client
    job_id = _succeeded_study(service)
    k = service.keys["alpha"]
    wrong = k[:-1] + ("A" if k[-1] != "A" else "B")  # right prefix, wrong hash
    for path in (f"/v1/squat-studies/{job_id}", "/v1/squat-studies/nosuchjob", "/v1/squat-studies"):
        assert_problem(c.get(path), 401, "X-API-Key")
        for bad in (wrong, "fw_unknownprefix000000000000", "short", "   "):
            body = assert_problem(c.get(path, headers={"X-API-Key": bad}), 401, "X-API-Key")
            assert job_id not in body["detail"]
    assert c.get(f"/v1/squat-studies/{job_id}", headers={"X-API-Key": f"  {k} "}).status_code == 200  # stripped
    assert_problem(c.get("/v1/squat-studies/nosuchjob", headers=service.h()), 404)
    assert_problem(c.get(f"/v1/squat-studies/{job_id}", headers=service.h("beta")), 404)  # another org's
    assert_problem(c.get(f"/v1/seakeeping-campaigns/{job_id}", headers=service.h()), 404)  # another kind
    assert c.get("/v1/squat-studies", headers=service.h("beta")).json()["items"] == []


def test_list_argument_problems_after_the_key(service):
    c = service.client
    naive = {"created_after": "2026-01-01T00:00:00"}
    assert_problem(c.get("/v1/squat-studies", params=naive, headers={"X-API-Key": "fw_unknownprefix000000000000"}),
                   401)
    assert_problem(c.get("/v1/squat-studies", params=naive, headers=service.h()), 422, "created_after")
    assert_problem(c.get("/v1/squat-studies", params={"page_token": "nope"}, headers=service.h()), 422, "page_token")
    assert_problem(c.get("/v1/squat-studies", params={"page_size": 11}, headers=service.h()), 422, "page_size")


def test_writes_still_transactional(service):
    """The autocommit sessions are the read routes' only: a submission runs in a transaction."""
    c = service.client
    sql = Statements(c.app.state.db.engine)
    try:
        r = c.post("/v1/squat-studies", json=study(), headers=service.h(**{"Idempotency-Key": "k1"}))
        assert r.status_code == 202
        assert ("INSERT", False) in sql.seen and all(not autocommit for _, autocommit in sql.seen), sql.seen
    finally:
        sql.close()
    again = c.post("/v1/squat-studies", json=study(), headers=service.h(**{"Idempotency-Key": "k1"}))
    assert again.status_code == 202 and again.json()["id"] == r.json()["id"]


@pytest.mark.integration
def test_show_and_list_statements_postgres(pg_service):
    _read_path(pg_service)


@pytest.mark.integration
def test_revocation_refuses_the_next_show_and_list_postgres(pg_service):
    _revocation_at_once(pg_service)
