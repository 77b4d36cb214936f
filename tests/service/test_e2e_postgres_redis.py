"""End to end in the production shape: PostgreSQL + Redis (``FAIRWAY_TEST_DATABASE_URL``,
``FAIRWAY_TEST_REDIS_URL``; skipped locally without them, required under CI=true),
``fairway db upgrade``, the API alone (``fairway serve --workers 0``) and a separate
``fairway worker`` process."""
from __future__ import annotations

import contextlib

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
    offset_rows,
    service_env,
)
from tests.service.test_e2e import STUDY, check_study

pytestmark = [pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(300)]


def test_postgres_redis_api_and_separate_worker(tmp_path, hull_data_dir):
    home = tmp_path / "home"
    with contextlib.ExitStack() as stack:
        env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir), **backend_env("postgres-redis", stack))
        assert "database at head" in fairway(env, "db", "upgrade")
        keys = {org: create_key(env, org) for org in ("alpha", "beta")}
        port = free_port()
        api_proc = Proc.start("api", env, "serve", "--port", str(port), "--workers", "0", log_dir=tmp_path)
        worker = Proc.start("worker", env, "worker", "--concurrency", "1", log_dir=tmp_path)
        api = Api(f"http://127.0.0.1:{port}", keys)
        try:
            api.wait_healthy(api_proc)
            job_id = api.submit_squat("alpha", STUDY)
            job = api.wait_job("alpha", job_id, lambda j: j["status"] in TERMINAL, 180, (api_proc, worker))
            check_study(job, STUDY)
            assert job["attempts"] == 1
            assert api.job("beta", job_id).status_code == 404
            assert offset_rows(env, job_id) == list(enumerate(STUDY["offsets_m"]))
            assert "fairway.run_squat_study" in worker.tail(100_000)  # the separate worker ran it
        finally:
            took = [worker.stop(), api_proc.stop()]
        assert max(took) < 15, (worker.tail(), api_proc.tail())
        assert leftover_processes(home) == []
