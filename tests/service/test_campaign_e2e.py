"""Seakeeping campaigns end to end: ``fairway serve`` on the embedded default (and the production
shape, PostgreSQL + Redis with a separate ``fairway worker``), a tiny campaign posted over HTTP (2 cells
x 2 realisations of 46 s: 600 panels, no hydrodynamics, dt 0.1 s), polled to success through its
chord; cells and limits read back; every realisation row stored exactly once with its seed; the other
organisation sees nothing; a campaign cancelled mid-run keeps the realisations it finished and runs
no more."""
from __future__ import annotations

import contextlib
import time

import httpx
import pytest

from tests.service._service_procs import (
    TERMINAL,
    Api,
    Proc,
    backend_env,
    create_key,
    fairway,
    free_port,
    leftover_processes,
    service_env,
)
from tests.service.test_campaign_api import campaign

PATH = "/v1/seakeeping-campaigns"

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


def submit(api: Api, org: str, body: dict) -> str:
    r = httpx.post(f"{api.base_url}{PATH}", json=body, headers=api.h(org), timeout=60)
    assert r.status_code == 202, r.text
    assert r.headers["location"] == f"{PATH}/{r.json()['id']}"
    return r.json()["id"]


def get(api: Api, org: str, path: str, **params) -> httpx.Response:
    return httpx.get(f"{api.base_url}{PATH}/{path}", params=params, headers=api.h(org), timeout=30)


def wait(api: Api, org: str, job_id: str, until, timeout_s: float, procs=()) -> dict:
    return api.wait_job(org, job_id, until, timeout_s, tuple(procs), path=PATH)


def realisation_rows(env: dict[str, str], job_id: str) -> list[tuple[int, int, int]]:
    """(cell_index, realisation_index, seed) of the campaign's stored realisations, from the database."""
    from sqlalchemy import text

    from app.core.db import make_engine

    url = env.get("FAIRWAY_DATABASE_URL") or f"sqlite:///{env['FAIRWAY_HOME']}/fairway.db"
    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            rows = conn.execute(text("SELECT cell_index, realisation_index, seed FROM campaign_realisations "
                                     "WHERE job_id = :j ORDER BY cell_index, realisation_index"), {"j": job_id}).all()
    finally:
        engine.dispose()
    return [(int(c), int(r), int(s)) for c, r, s in rows]


def expected_rows(body: dict) -> list[tuple[int, int, int]]:
    from solvers.seakeeping.campaign import load_campaign

    c = load_campaign(body)
    return [(cell.index, r, c.seed_for(cell.index, r)) for cell in c.cells for r in range(c.realisations_per_cell)]


def check_campaign(api: Api, env, job: dict, body: dict) -> list[dict]:
    """A succeeded tiny campaign: progress, result, cells, limits, rows; returns the cells."""
    assert job["status"] == "succeeded", job
    assert job["progress"] == {"done": 4, "total": 4, "stage": None}
    assert job["result"]["n_cells"] == 2 and job["result"]["n_realisations"] == 4
    cells = get(api, "alpha", f"{job['id']}/cells").json()
    assert cells["next_page_token"] is None
    assert [(c["index"], c["hs_m"], c["tz_s"], c["heading_deg"], c["kg_m"]) for c in cells["items"]] == [
        (0, 0.5, 2.5, 90.0, 2.24), (1, 1.0, 2.5, 90.0, 2.24)]
    for c in cells["items"]:
        assert c["n_realisations"] == 2 and c["roll_extreme_deg"] > 0 and isinstance(c["passed"], bool)
    one = get(api, "alpha", f"{job['id']}/cells", hs_m=1.0).json()["items"]
    assert [c["index"] for c in one] == [1]
    limits = get(api, "alpha", f"{job['id']}/limits").json()
    assert limits["missing_cells"] == [] and len(limits["limits"]) == 1  # one line: KG 2.24, Tz 2.5, 90 deg
    assert limits["limits"][0]["n_cells"] == 2
    assert realisation_rows(env, job["id"]) == expected_rows(body)
    return cells["items"]


def test_embedded_campaign_runs_and_cancel_keeps_finished_realisations(tmp_path, hull_data_dir):
    home = tmp_path / "home"
    env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir))
    keys = {org: create_key(env, org) for org in ("alpha", "beta")}
    port = free_port()
    serve = Proc.start("serve", env, "serve", "--port", str(port), "--workers", "2", log_dir=tmp_path)
    api = Api(f"http://127.0.0.1:{port}", keys)
    try:
        api.wait_healthy(serve)
        body = campaign()
        t0 = time.monotonic()
        job_id = submit(api, "alpha", body)
        job = wait(api, "alpha", job_id, lambda j: j["status"] in TERMINAL, 240, (serve,))
        print(f"embedded: tiny campaign done in {time.monotonic() - t0:.1f} s")
        check_campaign(api, env, job, body)
        assert job["attempts"] == 1
        for path in (job_id, f"{job_id}/cells", f"{job_id}/limits"):
            assert get(api, "beta", path).status_code == 404
        # cancel mid-run: finished realisations stay, no more run
        long_body = campaign(realisations_per_cell=6, seed=8)
        long_id = submit(api, "alpha", long_body)
        wait(api, "alpha", long_id, lambda j: j["progress"]["done"] >= 1 or j["status"] in TERMINAL, 240, (serve,))
        r = httpx.post(f"{api.base_url}/v1/jobs/{long_id}/cancel", headers=api.h("alpha"), timeout=30)
        assert r.status_code == 200 and r.json()["status"] == "cancelled", r.text
        kept = realisation_rows(env, long_id)
        assert 1 <= len(kept) < 12
        time.sleep(8)  # the realisations queued at the cancel are taken and skipped
        again = get(api, "alpha", long_id).json()
        assert again["status"] == "cancelled"
        assert realisation_rows(env, long_id) == kept  # a running one could not store its record
        assert set(kept) <= set(expected_rows(long_body))
        assert get(api, "alpha", f"{long_id}/cells").status_code == 409
    finally:
        took = serve.stop()
    assert took < 20, serve.tail()
    assert leftover_processes(home) == []


@pytest.mark.integration
def test_postgres_redis_campaign_on_a_separate_worker(tmp_path, hull_data_dir):
    home = tmp_path / "home"
    with contextlib.ExitStack() as stack:
        env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir), **backend_env("postgres-redis", stack))
        assert "database at head" in fairway(env, "db", "upgrade")
        keys = {"alpha": create_key(env, "alpha")}
        port = free_port()
        api_proc = Proc.start("api", env, "serve", "--port", str(port), "--workers", "0", log_dir=tmp_path)
        worker = Proc.start("worker", env, "worker", "--concurrency", "2", log_dir=tmp_path)
        api = Api(f"http://127.0.0.1:{port}", keys)
        try:
            api.wait_healthy(api_proc)
            # with linear hydrodynamics (a coarse 60-panel wetted hull: about 3 s of Capytaine), computed
            # once by the coordinator into FAIRWAY_HOME/cache/hydrodb and read there by the realisations
            body = campaign(options={"dt_s": 0.1, "hull_panels": 600, "wetted_panels": 60, "hydrodynamics": True})
            t0 = time.monotonic()
            job_id = submit(api, "alpha", body)
            job = wait(api, "alpha", job_id, lambda j: j["status"] in TERMINAL, 240, (api_proc, worker))
            print(f"postgres+redis: tiny campaign done in {time.monotonic() - t0:.1f} s")
            check_campaign(api, env, job, body)
            assert any((home / "cache" / "hydrodb").iterdir())
        finally:
            took = [worker.stop(), api_proc.stop()]
        assert max(took) < 20, (worker.tail(), api_proc.tail())
        log = worker.tail(500_000)  # the separate worker ran the chord
        assert "fairway.run_campaign_realisation" in log and "fairway.aggregate_campaign" in log
        assert leftover_processes(home) == []
