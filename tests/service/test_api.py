"""API v1 behaviour without a worker: problem+json, validation, limits, idempotency,
keyset pages, batches, cancel, healthz, OpenAPI."""
from __future__ import annotations

import pytest
from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import Job, SquatOffsetResult, utcnow
from tests.service._api_support import assert_problem, study


def post_study(service, org="alpha", headers=None, **over):
    return service.client.post("/v1/squat-studies", json=study(**over), headers={**service.h(org), **(headers or {})})


# --- squat studies -------------------------------------------------------------

def test_submit_answers_202_location_and_enqueues_after_commit(service):
    r = post_study(service)
    assert r.status_code == 202, r.text
    body = r.json()
    assert body["status"] == "queued" and len(body["id"]) == 32
    assert r.headers["location"] == f"/v1/squat-studies/{body['id']}"
    [(job_id, kind, limit)] = service.dispatch.enqueued
    assert (job_id, kind) == (body["id"], "squat_study")
    assert limit == 120 + 60 * 1 * 4  # base + per-unit x coarse x 4 offsets
    got = service.client.get(r.headers["location"], headers=service.h()).json()
    assert got["status"] == "queued"
    assert got["progress"] == {"done": 0, "total": 4, "stage": "no worker running"}
    assert got["request"]["canal"] == {"width_m": 600.0, "depth_m": 19.65, "points_y_z_m": None}
    assert got["result"] is None and got["error"] is None


def test_enqueue_failure_leaves_job_queued_and_still_202(service):
    service.dispatch.fail_enqueue = True
    r = post_study(service)
    assert r.status_code == 202
    assert service.client.get(r.headers["location"], headers=service.h()).json()["status"] == "queued"


def test_inf_canal_and_section_canal_accepted(service):
    assert post_study(service, canal={"width_m": "inf", "depth_m": 20}).status_code == 202
    assert post_study(service, canal={"width_m": "inf", "depth_m": "inf"}).status_code == 202
    section = {"points_y_z_m": [[-300, 0], [-250, -19.65], [250, -19.65], [300, 0]]}
    r = post_study(service, canal=section)
    assert r.status_code == 202, r.text
    got = service.client.get(r.headers["location"], headers=service.h()).json()
    assert got["request"]["canal"]["points_y_z_m"][1] == [-250.0, -19.65]


@pytest.mark.parametrize(
    "over, field",
    [
        ({"canal": {"width_m": -1, "depth_m": 20}}, "canal.width_m"),
        ({"canal": {"width_m": 600, "depth_m": 0}}, "canal.depth_m"),
        ({"canal": {"width_m": 600, "depth_m": "deep"}}, "canal.depth_m"),
        ({"canal": {"width_m": 600}}, "canal"),
        ({"canal": {"width_m": 600, "depth_m": 20, "points_y_z_m": [[0, 0], [1, -1], [2, 0]]}}, "canal"),
        ({"offsets_m": []}, "offsets_m"),
        ({"offsets_m": [0, "x"]}, "offsets_m.1"),
        ({"offsets_m": list(range(9))}, "offsets_m"),  # settings allow 8
        ({"gm_m": 0}, "gm_m"),
        ({"gm_m": "5"}, "gm_m"),
        ({"required_ukc_m": -0.5}, "required_ukc_m"),
        ({"mesh": "ultra"}, "mesh"),
        ({"vessel": "no-such-ship"}, "vessel"),
        ({"speed_kn": 10}, "speed_kn"),
        ({"speeds_m_s": [2.0, 0.0]}, "speeds_m_s.1"),
        ({"speeds_m_s": [2.0, "4"]}, "speeds_m_s.1"),
        ({"speeds_m_s": [1.0] * 51}, "speeds_m_s"),
    ],
)
def test_validation_422_names_the_field(service, over, field):
    body = assert_problem(post_study(service, **over), 422, field)
    assert body["type"] == "/problems/validation-error"
    assert all(set(e) == {"field", "rule"} for e in body["errors"])
    assert service.dispatch.enqueued == []


def test_speeds_accepted_and_echoed(service):
    r = post_study(service, speeds_m_s=[2, 4.5, 6])
    assert r.status_code == 202, r.text
    got = service.client.get(r.headers["location"], headers=service.h()).json()
    assert got["request"]["speeds_m_s"] == [2.0, 4.5, 6.0]
    assert post_study(service, speed_m_s=4.0).status_code == 422  # the list is the one way to give speeds


def test_one_name_for_the_required_clearance_and_the_clis_mesh_default(service):
    body = study()
    del body["mesh"]
    r = service.client.post("/v1/squat-studies", json=body, headers=service.h())
    assert r.status_code == 202, r.text
    got = service.client.get(r.headers["location"], headers=service.h()).json()["request"]
    assert got["required_ukc_m"] == 1.0 and "required_keel_clearance_m" not in got
    assert got["mesh"] == "medium"  # as fairway squat --mesh (docs/validation/squat_convergence.md)
    assert service.dispatch.enqueued[-1][2] == 120 + 60 * 6 * 4  # the medium mesh's work
    import argparse

    from app.cli.squat import register  # the CLI's default is the same
    sub = argparse.ArgumentParser().add_subparsers()
    register(sub)
    assert sub.choices["squat"].get_default("mesh") == got["mesh"]
    # the old name still works (deprecated), stored under the new one; both at once is refused
    old = study(required_keel_clearance_m=2.0)
    del old["required_ukc_m"]
    r = service.client.post("/v1/squat-studies", json=old, headers=service.h())
    assert r.status_code == 202, r.text
    got = service.client.get(r.headers["location"], headers=service.h()).json()["request"]
    assert got["required_ukc_m"] == 2.0 and "required_keel_clearance_m" not in got
    old["required_keel_clearance_m"] = -0.5
    assert_problem(service.client.post("/v1/squat-studies", json=old, headers=service.h()), 422,
                   "required_keel_clearance_m")
    problem = assert_problem(post_study(service, required_keel_clearance_m=2.0), 422)
    assert "required_ukc_m only" in problem["detail"] + str(problem.get("errors"))
    props = service.client.get("/openapi.json").json()["components"]["schemas"]["SquatStudyRequest"]["properties"]
    assert "required_ukc_m" in props and "required_keel_clearance_m" not in props
    assert props["mesh"]["default"] == "medium"


def test_solver_input_error_maps_to_422(service, monkeypatch):
    from app.core import vessels
    from solvers.errors import InputError

    def check(*args):
        raise InputError("offsets_m.0", "track outside the canal")

    monkeypatch.setattr(vessels, "squat_solver_checks", check)
    body = assert_problem(post_study(service), 422, "offsets_m.0")
    assert "outside the canal" in body["errors"][0]["rule"]


def test_malformed_json_is_422_problem(service):
    r = service.client.post("/v1/squat-studies", content=b"{not json", headers={**service.h(),
                                                                                "Content-Type": "application/json"})
    assert_problem(r, 422)


def test_unknown_route_and_job_are_404_problems(service):
    assert_problem(service.client.get("/v1/nothing-here", headers=service.h()), 404)
    body = assert_problem(service.client.get("/v1/squat-studies/" + "0" * 32, headers=service.h()), 404)
    assert body["instance"] == "/v1/squat-studies/" + "0" * 32


def test_body_over_limit_is_413_problem(service):
    big = study(vessel="x" * (70 * 1024))
    r = service.client.post("/v1/squat-studies", json=big, headers=service.h())
    body = assert_problem(r, 413)
    assert str(64 * 1024) in body["detail"]

    def chunks():  # no Content-Length: counted while streaming
        for _ in range(70):
            yield b" " * 1024

    r = service.client.post("/v1/squat-studies", content=chunks(), headers={**service.h(),
                                                                            "Content-Type": "application/json"})
    assert_problem(r, 413)


def test_result_and_error_shown_by_status(service):
    job_id = post_study(service).json()["id"]
    with session_scope(service.settings) as s:
        for i, y in enumerate([0, 75, 150, 225]):
            s.add(SquatOffsetResult(job_id=job_id, offset_index=i, offset_m=y,
                                    payload={"offset_m": y, "allowable_speed_m_s": 5.0 - i}))
        s.execute(update(Job).where(Job.id == job_id).values(
            status="succeeded", progress_done=4, started_at=utcnow(), finished_at=utcnow(),
            result={"n_panels": 608, "method": "double-body"}))
    got = service.client.get(f"/v1/squat-studies/{job_id}", headers=service.h()).json()
    assert got["status"] == "succeeded"
    assert [o["offset_m"] for o in got["result"]["offsets"]] == [0, 75, 150, 225]
    assert got["result"]["offsets"][3]["allowable_speed_m_s"] == 2.0
    assert got["result"]["n_panels"] == 608
    assert got["finished_at"] is not None
    # lists carry no results
    listed = service.client.get("/v1/squat-studies", headers=service.h()).json()["items"]
    assert listed[0]["result"] is None

    failed = post_study(service).json()["id"]
    with session_scope(service.settings) as s:
        s.execute(update(Job).where(Job.id == failed).values(status="failed", error="mesh too coarse"))
    got = service.client.get(f"/v1/squat-studies/{failed}", headers=service.h()).json()
    assert (got["status"], got["error"], got["result"]) == ("failed", "mesh too coarse", None)


# --- idempotency -----------------------------------------------------------------

def test_idempotency_replays_first_answer(service):
    h = {"Idempotency-Key": "abc-1"}
    first = post_study(service, headers=h)
    second = post_study(service, headers=h)
    assert first.status_code == second.status_code == 202
    assert first.json() == second.json()
    assert first.headers["location"] == second.headers["location"]
    assert second.headers.get("idempotent-replayed") == "true"
    assert len(service.dispatch.enqueued) == 1
    assert len(service.client.get("/v1/squat-studies", headers=service.h()).json()["items"]) == 1
    # same key, another organisation: independent
    other = post_study(service, org="beta", headers=h)
    assert other.status_code == 202 and other.json()["id"] != first.json()["id"]


def test_idempotency_key_with_other_body_is_422(service):
    h = {"Idempotency-Key": "abc-2"}
    assert post_study(service, headers=h).status_code == 202
    body = assert_problem(post_study(service, headers=h, offsets_m=[0, 10]), 422, "Idempotency-Key")
    assert "different request" in body["detail"]
    # the same key on another route is another request too
    r = service.client.post("/v1/batches", json={"requests": [{"kind": "squat_study", "request": study()}]},
                            headers=service.h(**h))
    assert_problem(r, 422, "Idempotency-Key")


def test_failed_request_does_not_consume_key(service):
    h = {"Idempotency-Key": "abc-3"}
    assert_problem(post_study(service, headers=h, gm_m=-1), 422, "gm_m")
    assert post_study(service, headers=h).status_code == 202


# --- pagination and filters ---------------------------------------------------------

def test_keyset_pagination_and_filters(service):
    ids = [post_study(service, offsets_m=[float(i)]).json()["id"] for i in range(7)]
    other = post_study(service, vessel="dtc").json()["id"]
    seen, token, pages = [], None, 0
    while True:
        params = {"page_size": 3, "vessel": "mega-jumbo", **({"page_token": token} if token else {})}
        page = service.client.get("/v1/squat-studies", params=params, headers=service.h()).json()
        seen += [j["id"] for j in page["items"]]
        pages += 1
        token = page["next_page_token"]
        if token is None:
            break
        # a study created between pages must not shift the next page
        if pages == 1:
            post_study(service)
    assert pages == 3
    assert seen == ids[::-1]
    assert other not in seen
    # status filter
    service.client.post(f"/v1/jobs/{ids[0]}/cancel", headers=service.h())
    cancelled = service.client.get("/v1/squat-studies", params={"status": "cancelled"}, headers=service.h()).json()
    assert [j["id"] for j in cancelled["items"]] == [ids[0]]
    # time filters
    with session_scope(service.settings) as s:
        created = s.get(Job, ids[3]).created_at
    after = service.client.get("/v1/squat-studies", params={"created_after": created.isoformat(),
                                                            "vessel": "mega-jumbo",
                                                            "page_size": 10}, headers=service.h()).json()
    assert set(ids[4:]) <= {j["id"] for j in after["items"]} and ids[3] not in {j["id"] for j in after["items"]}
    before = service.client.get("/v1/squat-studies", params={"created_before": created.isoformat()},
                                headers=service.h()).json()
    assert [j["id"] for j in before["items"]] == ids[:3][::-1]


def test_pagination_bad_input(service):
    assert_problem(service.client.get("/v1/squat-studies", params={"page_token": "garbage!"}, headers=service.h()),
                   422, "page_token")
    assert_problem(service.client.get("/v1/squat-studies", params={"page_size": 11}, headers=service.h()), 422,
                   "page_size")
    assert_problem(service.client.get("/v1/squat-studies", params={"page_size": 0}, headers=service.h()), 422,
                   "page_size")
    assert_problem(service.client.get("/v1/squat-studies", params={"status": "done"}, headers=service.h()), 422,
                   "status")
    assert_problem(service.client.get("/v1/squat-studies", params={"created_after": "2026-01-01T00:00:00"},
                                      headers=service.h()), 422, "created_after")
    # an offset that moves the instant outside years 1..9999 in UTC (found by schemathesis: was a 500)
    for field, value in (("created_after", "0001-01-01T00:00:00+01:00"), ("created_before",
                                                                          "9999-12-31T23:59:59-01:00")):
        for path in ("/v1/squat-studies", "/v1/seakeeping-campaigns"):
            assert_problem(service.client.get(path, params={field: value}, headers=service.h()), 422, field)


# --- batches --------------------------------------------------------------------------

def test_batch_creates_one_job_each_and_reports_them(service):
    reqs = [{"kind": "squat_study", "request": study(offsets_m=[float(i)])} for i in range(3)]
    r = service.client.post("/v1/batches", json={"requests": reqs}, headers=service.h())
    assert r.status_code == 202, r.text
    created = r.json()
    assert [j["index"] for j in created["jobs"]] == [0, 1, 2]
    assert r.headers["location"] == f"/v1/batches/{created['id']}"
    assert {e[0] for e in service.dispatch.enqueued} == {j["id"] for j in created["jobs"]}
    got = service.client.get(r.headers["location"], headers=service.h()).json()
    assert got["size"] == 3 and got["counts"] == {"queued": 3}
    assert [j["id"] for j in got["jobs"]] == [j["id"] for j in created["jobs"]]
    one = service.client.get(f"/v1/squat-studies/{created['jobs'][1]['id']}", headers=service.h()).json()
    assert one["batch_id"] == created["id"] and one["request"]["offsets_m"] == [1.0]


def test_batch_limits_and_item_errors(service):
    item = {"kind": "squat_study", "request": study()}
    assert_problem(service.client.post("/v1/batches", json={"requests": [item] * 6}, headers=service.h()), 422,
                   "requests")
    assert_problem(service.client.post("/v1/batches", json={"requests": []}, headers=service.h()), 422, "requests")
    bad = [item, {"kind": "squat_study", "request": study(gm_m=-1)}, {"kind": "squat_study",
                                                                      "request": study(vessel="nope")}]
    body = assert_problem(service.client.post("/v1/batches", json={"requests": bad}, headers=service.h()), 422)
    fields = [e["field"] for e in body["errors"]]
    assert "requests.1.request.gm_m" in fields
    bad = [item, {"kind": "squat_study", "request": study(vessel="nope")}]
    assert_problem(service.client.post("/v1/batches", json={"requests": bad}, headers=service.h()), 422,
                   "requests.1.request.vessel")
    assert service.dispatch.enqueued == []
    assert service.client.get("/v1/squat-studies", headers=service.h()).json()["items"] == []


# --- cancel ------------------------------------------------------------------------------

def test_cancel_queued_running_and_finished(service):
    job_id = post_study(service).json()["id"]
    r = service.client.post(f"/v1/jobs/{job_id}/cancel", headers=service.h())
    assert r.status_code == 200 and r.json()["status"] == "cancelled" and r.json()["finished_at"]
    assert service.client.post(f"/v1/jobs/{job_id}/cancel", headers=service.h()).status_code == 200
    assert service.dispatch.cancelled == [job_id]  # the hook is told once, not on the no-op repeat

    running = post_study(service).json()["id"]
    with session_scope(service.settings) as s:
        s.execute(update(Job).where(Job.id == running).values(status="running", started_at=utcnow()))
    assert service.client.post(f"/v1/jobs/{running}/cancel", headers=service.h()).json()["status"] == "cancelled"

    done = post_study(service).json()["id"]
    with session_scope(service.settings) as s:
        s.execute(update(Job).where(Job.id == done).values(status="succeeded"))
    assert_problem(service.client.post(f"/v1/jobs/{done}/cancel", headers=service.h()), 409)
    assert_problem(service.client.post("/v1/jobs/" + "f" * 32 + "/cancel", headers=service.h()), 404)


def _real_dispatch(monkeypatch, broker_url: str):
    """The real ``app.core.dispatch`` in place of the fixture's fake, its producer on ``broker_url``."""
    import importlib
    import sys

    from celery import Celery

    import app.core

    monkeypatch.delitem(sys.modules, "app.core.dispatch")
    monkeypatch.setattr(app.core, "dispatch", None, raising=False)  # the import below rebinds it: undone after
    dispatch = importlib.import_module("app.core.dispatch")
    producer = Celery("fairway-test", broker=broker_url, set_as_current=False)
    monkeypatch.setattr(dispatch, "_producer", producer)
    return producer


def test_cancel_revokes_the_jobs_celery_task(service, monkeypatch):
    job_id = post_study(service).json()["id"]
    app = _real_dispatch(monkeypatch, "memory://")  # broadcasts, as Redis does
    revoked = []
    monkeypatch.setattr(app.control, "revoke", lambda task_id, **kw: revoked.append(task_id))
    assert service.client.post(f"/v1/jobs/{job_id}/cancel", headers=service.h()).json()["status"] == "cancelled"
    assert revoked == [job_id]  # the task id app.core.dispatch.send gives the job's messages


def test_cancel_stands_when_the_revoke_fails(service, monkeypatch, caplog):
    job_id = post_study(service).json()["id"]
    _real_dispatch(monkeypatch, "redis://127.0.0.1:1/0")  # nothing listens there
    r = service.client.post(f"/v1/jobs/{job_id}/cancel", headers=service.h())
    assert r.status_code == 200 and r.json()["status"] == "cancelled", r.text
    assert f"revoke of job {job_id} failed" in caplog.text


# seakeeping campaigns: tests/service/test_campaign_api.py


# --- health and spec -------------------------------------------------------------------------

def test_healthz(service):
    r = service.client.get("/healthz")
    assert r.status_code == 200 and r.json()["broker"] == "ok"
    # no worker process has a heartbeat row here: the API is up, jobs would wait
    assert r.json()["status"] == "degraded" and r.json()["workers"]["alive"] == 0
    from app.core.db import database
    from workers.liveness import WorkerBeat

    WorkerBeat(database(service.settings), "h:1", service.settings.queue, 1.0).set("warming")
    assert service.client.get("/healthz").json()["status"] == "warming up"
    service.dispatch.broker_up = False
    body = assert_problem(service.client.get("/healthz"), 503)
    assert "broker" in body["detail"]


def test_openapi_declares_problem_answers(service):
    spec = service.client.get("/openapi.json").json()
    assert "ProblemDetail" in spec["components"]["schemas"]
    for path, ops in spec["paths"].items():
        for method, op in ops.items():
            errors = {k: v for k, v in op["responses"].items() if k[0] in "45"}
            assert errors, (method, path)
            for code, resp in errors.items():
                assert list(resp["content"]) == ["application/problem+json"], (method, path, code)
            if path.startswith("/v1/"):
                assert "401" in errors, (method, path)
    assert service.client.get("/docs").status_code == 200


def test_unexpected_error_is_500_problem_without_internals(service, monkeypatch):
    from app.core import jobs

    def boom(*a, **k):
        raise RuntimeError("secret internal state")

    monkeypatch.setattr(jobs, "list_jobs", boom)
    body = assert_problem(service.client.get("/v1/squat-studies", headers=service.h()), 500)
    assert "secret" not in body["detail"]
    assert_problem(service.client.put("/v1/squat-studies", headers=service.h()), 405)


def test_cors_off_by_default_and_on_when_configured(service, tmp_path):
    from fastapi.testclient import TestClient

    from app.main import create_app

    pre = {"Origin": "https://port.example", "Access-Control-Request-Method": "POST"}
    r = service.client.options("/v1/squat-studies", headers=pre)
    assert "access-control-allow-origin" not in r.headers
    settings = service.settings.model_copy(update={"cors_origins": "https://port.example, https://b.example"})
    with TestClient(create_app(settings)) as c:
        r = c.options("/v1/squat-studies", headers=pre)
        assert r.headers["access-control-allow-origin"] == "https://port.example"
        r = c.options("/v1/squat-studies", headers={**pre, "Origin": "https://evil.example"})
        assert "access-control-allow-origin" not in r.headers


def test_idempotency_race_loser_replays_winner(service):
    """Two requests with one key racing: the second commit hits the unique (org, key) constraint,
    its work is rolled back and the winner's answer replayed."""
    from sqlalchemy import func, select

    from app import idempotency
    from app.core.db import database
    from app.core.models import Batch

    db = database(service.settings)
    org_id = _org_id(service)
    req_hash = idempotency.request_hash("POST", "/v1/batches", {"x": 1})
    loser = db.session()
    assert idempotency.lookup(loser, org_id, "race", req_hash) is None
    loser.add(Batch(org_id=org_id, size=0, created_at=utcnow()))
    # the winner commits first
    with session_scope(service.settings) as winner:
        winner.add(Batch(org_id=org_id, size=0, created_at=utcnow()))
        winner.flush()
        resp, fresh = idempotency.commit_answer(winner, org_id, "race", req_hash, 202, {"id": "winner"},
                                                {"Location": "/v1/batches/winner"})
        assert fresh
    resp, fresh = idempotency.commit_answer(loser, org_id, "race", req_hash, 202, {"id": "loser"},
                                            {"Location": "/v1/batches/loser"})
    loser.close()
    assert not fresh
    assert resp.status_code == 202 and resp.headers["location"] == "/v1/batches/winner"
    assert b'"winner"' in resp.body
    with session_scope(service.settings) as s:
        assert s.scalar(select(func.count()).select_from(Batch)) == 1  # the loser's batch rolled back


def _org_id(service) -> str:
    from sqlalchemy import select

    from app.core.models import Organisation

    with session_scope(service.settings) as s:
        return s.scalar(select(Organisation.id).where(Organisation.name == "alpha"))
