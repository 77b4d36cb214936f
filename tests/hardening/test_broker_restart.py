"""Redis (the broker) killed and restarted empty while a study runs, and while a
seakeeping campaign runs, on the production shape (PostgreSQL + Redis, ``fairway serve
--workers 0`` + ``fairway worker``): the API keeps answering (reads 200, a submission
202 stored and queued, ``/healthz`` a 503 problem, none of them hanging), and once
Redis is back every study succeeds with each offset's result exactly once, and the
campaign with every realisation exactly once (its own seed). A restart without
persistence loses every message: the reaper re-sends queued jobs not started within
``FAIRWAY_QUEUED_TIMEOUT_S`` and takes back a running job whose heartbeat stopped.

Private PostgreSQL and Redis servers (tests/hardening/_servers.py)."""
from __future__ import annotations

import contextlib
import time

import httpx
import pytest

from app.migrate import upgrade
from tests.service._service_procs import (
    TERMINAL,
    Api,
    Proc,
    create_key,
    free_port,
    leftover_processes,
    offset_rows,
    service_env,
)
from tests.service.test_campaign_api import campaign
from tests.service.test_campaign_e2e import expected_rows, realisation_rows
from tests.service.test_e2e import STUDY

pytestmark = [pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(300)]

ANSWER_BOUND_S = 10.0


def _timed(fn, *a, **kw):
    t0 = time.monotonic()
    r = fn(*a, **kw)
    return r, time.monotonic() - t0


@contextlib.contextmanager
def production_service(postgres, redis_server, tmp_path, hull_data_dir):
    """``fairway serve --workers 0`` + one ``fairway worker`` on the private servers; yields
    (env, api, (api process, worker)); afterwards both stopped and no process left behind."""
    upgrade(postgres.url)
    home = tmp_path / "home"
    env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir), FAIRWAY_DATABASE_URL=postgres.url,
                      FAIRWAY_BROKER_URL=redis_server.url, FAIRWAY_QUEUED_TIMEOUT_S="5")
    keys = {"alpha": create_key(env, "alpha")}
    port = free_port()
    api_proc = Proc.start("api", env, "serve", "--port", str(port), "--workers", "0", log_dir=tmp_path)
    worker = Proc.start("worker", env, "worker", "--concurrency", "1", log_dir=tmp_path)
    api = Api(f"http://127.0.0.1:{port}", keys)
    try:
        api.wait_healthy(api_proc)
        yield env, api, (api_proc, worker)
    finally:
        worker.stop()
        api_proc.stop()
    assert leftover_processes(home) == []


def test_redis_restart_mid_study_loses_nothing(postgres, redis_server, tmp_path, hull_data_dir):
    with production_service(postgres, redis_server, tmp_path, hull_data_dir) as (env, api, (api_proc, worker)):
        h = api.h("alpha")
        first = api.submit_squat("alpha", STUDY)
        at_kill = api.wait_job("alpha", first, lambda j: j["status"] != "queued", 120, (api_proc, worker))
        redis_server.kill()
        t_kill = time.monotonic()

        r, dt = _timed(httpx.get, f"{api.base_url}/v1/squat-studies/{first}", headers=h, timeout=30)
        assert r.status_code == 200 and dt < ANSWER_BOUND_S, (r.status_code, dt)
        r, dt = _timed(httpx.get, f"{api.base_url}/healthz", timeout=30)
        assert r.status_code == 503 and r.headers["content-type"].startswith("application/problem+json")
        assert dt < ANSWER_BOUND_S, dt
        r, dt = _timed(httpx.post, f"{api.base_url}/v1/squat-studies", json=STUDY, headers=h, timeout=60)
        assert r.status_code == 202, r.text  # stored; the message could not be sent: the reaper will
        assert dt < ANSWER_BOUND_S, dt
        second = r.json()["id"]

        time.sleep(2.0)
        redis_server.start()  # same port, empty
        jobs = [api.wait_job("alpha", j, lambda j: j["status"] in TERMINAL, 180, (api_proc, worker))
                for j in (first, second)]
        assert [j["status"] for j in jobs] == ["succeeded", "succeeded"], jobs
        print(f"\nfirst study {at_kill['status']} ({at_kill['progress']}) when Redis was killed; both succeeded "
              f"{time.monotonic() - t_kill:.1f} s after the kill; attempts {[j['attempts'] for j in jobs]}")
        for j in jobs:
            assert offset_rows(env, j["id"]) == list(enumerate(STUDY["offsets_m"]))  # each result once
        assert httpx.get(f"{api.base_url}/healthz", timeout=30).status_code == 200


def test_redis_restart_mid_campaign_every_realisation_once(postgres, redis_server, tmp_path, hull_data_dir):
    path = "/v1/seakeeping-campaigns"
    body = campaign()
    with production_service(postgres, redis_server, tmp_path, hull_data_dir) as (env, api, (api_proc, worker)):
        r = httpx.post(f"{api.base_url}{path}", json=body, headers=api.h("alpha"), timeout=60)
        assert r.status_code == 202, r.text
        job_id = r.json()["id"]
        at_kill = api.wait_job("alpha", job_id, lambda j: j["progress"]["done"] >= 1 or j["status"] in TERMINAL,
                               240, (api_proc, worker), path=path)
        assert at_kill["status"] == "running", ("campaign finished before the kill", at_kill)
        redis_server.kill()  # the realisation messages still queued are lost
        t_kill = time.monotonic()
        stored_at_kill = len(realisation_rows(env, job_id))

        r, dt = _timed(httpx.get, f"{api.base_url}{path}/{job_id}", headers=api.h("alpha"), timeout=30)
        assert r.status_code == 200 and dt < ANSWER_BOUND_S, (r.status_code, dt)
        r, dt = _timed(httpx.get, f"{api.base_url}/healthz", timeout=30)
        assert r.status_code == 503 and r.headers["content-type"].startswith("application/problem+json")
        assert dt < ANSWER_BOUND_S, dt

        time.sleep(2.0)
        redis_server.start()  # same port, empty
        job = api.wait_job("alpha", job_id, lambda j: j["status"] in TERMINAL, 240, (api_proc, worker), path=path)
        print(f"\ncampaign {at_kill['progress']} ({stored_at_kill} of 4 stored) when Redis was killed; "
              f"{job['status']} {time.monotonic() - t_kill:.1f} s after the kill, attempts {job['attempts']}")
        assert job["status"] == "succeeded", job
        assert job["progress"] == {"done": 4, "total": 4, "stage": None}
        assert realisation_rows(env, job_id) == expected_rows(body)  # each exactly once, its own seed
        cells = httpx.get(f"{api.base_url}{path}/{job_id}/cells", headers=api.h("alpha"), timeout=30).json()
        assert [c["index"] for c in cells["items"]] == [0, 1]
        assert httpx.get(f"{api.base_url}/healthz", timeout=30).status_code == 200
