"""End to end on the embedded default: ``fairway serve`` (API + a real Celery
worker, SQLite database and SQLite broker under a temporary FAIRWAY_HOME), two
organisations, a squat study submitted over HTTP with the real solver, polled
to success and read back; the other organisation cannot see it; a running
study cancelled over HTTP stops in its worker and stays cancelled; SIGTERM and
Ctrl-C (SIGINT to the process group) stop everything within seconds."""
from __future__ import annotations

import os
import signal
import time

import httpx
import pytest

from tests.service._service_procs import (
    TERMINAL,
    Api,
    Proc,
    create_key,
    free_port,
    leftover_processes,
    processes_with_home,
    service_env,
)

#: Coarse mesh, two offsets: a few seconds of solving.
STUDY = {
    "vessel": "kcs-model",
    "canal": {"width_m": 6.0, "depth_m": 0.6},
    "offsets_m": [0.0, 1.0],
    "mesh": "coarse",
    "required_ukc_m": 0.05,
}

#: Long enough (medium mesh, 6 offsets) to be cancelled while it runs.
LONG_STUDY = {**STUDY, "offsets_m": [0.0, 0.4, 0.8, 1.2, 1.6, 2.0], "mesh": "medium"}

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


def check_study(job: dict, study: dict) -> None:
    assert job["status"] == "succeeded", job
    assert job["error"] is None
    assert job["progress"] == {"done": len(study["offsets_m"]), "total": len(study["offsets_m"]), "stage": None}
    offsets = job["result"]["offsets"]
    assert len(offsets) == len(study["offsets_m"])
    assert all(isinstance(o, dict) and o for o in offsets)


def start_serve(tmp_path, env, *extra: str) -> tuple[Proc, Api]:
    port = free_port()
    serve = Proc.start("serve", env, "serve", "--port", str(port), *extra, log_dir=tmp_path)
    api = Api(f"http://127.0.0.1:{port}")
    api.wait_healthy(serve)
    return serve, api


def test_embedded_serve_runs_a_study_for_its_organisation_only(tmp_path, hull_data_dir):
    home = tmp_path / "home"
    env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir))
    keys = {org: create_key(env, org) for org in ("alpha", "beta")}
    serve, api = start_serve(tmp_path, env, "--workers", "1")
    api.keys.update(keys)
    try:
        t0 = time.monotonic()
        job_id = api.submit_squat("alpha", STUDY)
        job = api.wait_job("alpha", job_id, lambda j: j["status"] in TERMINAL, 180, (serve,))
        solve_s = time.monotonic() - t0
        check_study(job, STUDY)
        assert job["attempts"] == 1
        assert api.job("beta", job_id).status_code == 404
        listed = httpx.get(f"{api.base_url}/v1/squat-studies", headers=api.h("beta"), timeout=30).json()
        assert job_id not in [j["id"] for j in listed["items"]]
        listed = httpx.get(f"{api.base_url}/v1/squat-studies", headers=api.h("alpha"), timeout=30).json()
        assert job_id in [j["id"] for j in listed["items"]]
        # cancel a running study: the worker stops at its next offset, the job stays cancelled
        long_id = api.submit_squat("alpha", LONG_STUDY)
        running = api.wait_job("alpha", long_id, lambda j: j["status"] != "queued", 120, (serve,))
        assert running["status"] == "running", running
        assert httpx.post(f"{api.base_url}/v1/jobs/{long_id}/cancel", headers=api.h("beta"),
                          timeout=30).status_code == 404
        r = httpx.post(f"{api.base_url}/v1/jobs/{long_id}/cancel", headers=api.h("alpha"), timeout=30)
        assert r.status_code == 200 and r.json()["status"] == "cancelled", r.text
        deadline = time.monotonic() + 60
        while f"job {long_id} cancelled" not in serve.tail(200_000) and time.monotonic() < deadline:
            time.sleep(0.3)
        assert f"job {long_id} cancelled: attempt 1 stopped" in serve.tail(200_000)
        after = api.job("alpha", long_id).json()
        assert after["status"] == "cancelled" and after["result"] is None, after
    finally:
        took = serve.stop()
    print(f"study done in {solve_s:.1f} s; serve stopped in {took:.1f} s")
    assert serve.popen.returncode == 0, serve.tail()
    assert took < 15, serve.tail()
    assert leftover_processes(home) == []
    # the embedded default keeps everything in HOME
    assert (home / "fairway.db").is_file() and (home / "broker.db").is_file()


def test_ctrl_c_stops_api_and_worker(tmp_path):
    home = tmp_path / "home"
    serve, api = start_serve(tmp_path, service_env(home), "--workers", "1")
    try:
        # the worker (and its pool) is running before we stop
        deadline = time.monotonic() + 30
        while len(processes_with_home(home)) < 3 and time.monotonic() < deadline:
            time.sleep(0.2)
        assert len(processes_with_home(home)) >= 3, serve.tail()  # serve, worker, pool process
        t0 = time.monotonic()
        serve.kill_group(signal.SIGINT)  # what a terminal's Ctrl-C does
        serve.popen.wait(20)
        took = time.monotonic() - t0
    finally:
        serve.stop()
        for pid in processes_with_home(home):  # never leave a worker behind, even on failure
            os.kill(pid, signal.SIGKILL)
    assert leftover_processes(home) == [], serve.tail()
    assert took < 15
    assert "worker stopped" in serve.tail()
