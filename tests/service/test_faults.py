"""Fault behaviour: a worker's whole process group SIGKILLed while its job runs.

A new worker is started; the reaper (heartbeat timeout 6 s in these tests)
takes the job back and the new worker completes it: exactly one successful
run recorded (attempt 2), every offset's result row present once. On the
embedded default (SQLite broker: the killed worker's message is gone) and on
PostgreSQL + Redis (the message sits unacknowledged in Redis until its
visibility timeout; the reaper does not wait for it).
"""
from __future__ import annotations

import contextlib
import signal
import time

import pytest

from tests.service._service_procs import (
    TERMINAL,
    Api,
    Proc,
    backend_env,
    create_key,
    free_port,
    leftover_processes,
    offset_rows,
    service_env,
)

#: More offsets than the e2e study, so that the job is caught mid-run.
STUDY = {
    "vessel": "kcs-model",
    "canal": {"width_m": 6.0, "depth_m": 0.6},
    "offsets_m": [0.0, 0.5, 1.0, 1.5, 2.0],
    "mesh": "coarse",
}

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


@pytest.mark.parametrize("backend", ["embedded", pytest.param("postgres-redis", marks=pytest.mark.integration)])
def test_sigkilled_worker_job_completes_exactly_once(tmp_path, hull_data_dir, backend):
    home = tmp_path / "home"
    with contextlib.ExitStack() as stack:
        env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir), **backend_env(backend, stack))
        keys = {"alpha": create_key(env, "alpha")}
        port = free_port()
        api_proc = Proc.start("api", env, "serve", "--port", str(port), "--workers", "0", log_dir=tmp_path)
        first = Proc.start("worker-1", env, "worker", "--concurrency", "1", log_dir=tmp_path)
        api = Api(f"http://127.0.0.1:{port}", keys)
        procs = [api_proc, first]
        try:
            api.wait_healthy(api_proc)
            job_id = api.submit_squat("alpha", STUDY)
            running = api.wait_job(
                "alpha", job_id, lambda j: j["status"] in TERMINAL or (j["status"] == "running"), 180, tuple(procs))
            assert running["status"] == "running", ("job finished before the kill", running)
            first.kill_group(signal.SIGKILL)
            first.popen.wait(10)
            killed_at = time.monotonic()
            second = Proc.start("worker-2", env, "worker", "--concurrency", "1", log_dir=tmp_path)
            procs.append(second)
            job = api.wait_job("alpha", job_id, lambda j: j["status"] in TERMINAL, 180, tuple(procs))
            print(f"{backend}: done {time.monotonic() - killed_at:.1f} s after the kill")
            assert job["status"] == "succeeded", job
            assert job["attempts"] == 2, job  # one lost run, one complete run
            assert len(job["result"]["offsets"]) == len(STUDY["offsets_m"])
            assert offset_rows(env, job_id) == list(enumerate(STUDY["offsets_m"]))
            assert "succeeded" not in first.tail(100_000)  # the killed worker never finished it
            # later scans leave it alone: still one success, two attempts
            time.sleep(3)
            again = api.job("alpha", job_id).json()
            assert (again["status"], again["attempts"]) == ("succeeded", 2)
        finally:
            for p in procs:
                p.stop()
        assert leftover_processes(home) == []


def test_stopping_serve_mid_job_gives_the_job_back(tmp_path, hull_data_dir):
    """SIGTERM to ``fairway serve`` while a job runs: everything stops within seconds, the job is
    queued again with the interrupted attempt not counted, and the next ``serve`` completes it."""
    home = tmp_path / "home"
    # no grace: the running job is interrupted at once, however fast the solver is
    env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir), FAIRWAY_SHUTDOWN_GRACE_S="0")
    keys = {"alpha": create_key(env, "alpha")}
    port = free_port()
    serve = Proc.start("serve-1", env, "serve", "--port", str(port), "--workers", "1", log_dir=tmp_path)
    api = Api(f"http://127.0.0.1:{port}", keys)
    try:
        api.wait_healthy(serve)
        job_id = api.submit_squat("alpha", STUDY)
        running = api.wait_job("alpha", job_id, lambda j: j["status"] != "queued", 180, (serve,))
        assert running["status"] == "running", running
    finally:
        took = serve.stop()
    assert took < 15 and serve.popen.returncode == 0, serve.tail()
    assert leftover_processes(home) == []
    assert "given back on shutdown" in serve.tail(100_000)
    again = Proc.start("serve-2", env, "serve", "--port", str(port), "--workers", "1", log_dir=tmp_path)
    try:
        api.wait_healthy(again)
        job = api.wait_job("alpha", job_id, lambda j: j["status"] in TERMINAL, 180, (again,))
    finally:
        again.stop()
    assert job["status"] == "succeeded" and job["attempts"] == 1, job
    assert offset_rows(env, job_id) == list(enumerate(STUDY["offsets_m"]))
