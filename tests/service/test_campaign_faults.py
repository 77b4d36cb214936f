"""A campaign's worker SIGKILLed mid-campaign (its whole process group): a new worker finishes it.

The reaper (heartbeat timeout 6 s in the tests) takes the stale job back; the next coordinator
attempt sends only the realisations not stored. Every realisation row exists exactly once with its
seed, and the cell summaries equal those of an undisturbed run with the same seeds (computed here,
in this process, with the library, while the service recovers). Embedded default and PostgreSQL +
Redis."""
from __future__ import annotations

import contextlib
import json
import re
import signal
import subprocess
import sys
import threading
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
    service_env,
)
from tests.service.test_campaign_api import campaign
from tests.service.test_campaign_e2e import expected_rows, get, realisation_rows, submit, wait

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


REFERENCE = """
import json, sys
from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation
from solvers.stats.campaign import summarise_cell

c = load_campaign(json.loads(sys.argv[1]))
out = [summarise_cell(c, cell, [run_campaign_realisation(c, cell.index, r) for r in range(c.realisations_per_cell)])
       for cell in c.cells]
print(json.dumps(out))
"""


def undisturbed_summaries(env: dict[str, str], body: dict) -> list[dict]:
    """Every realisation run in one fresh process with the workers' environment, then each cell
    summarised with the library: what an undisturbed run stores."""
    out = subprocess.run([sys.executable, "-c", REFERENCE, json.dumps(body)], env=env, capture_output=True,
                         text=True, timeout=240)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout)


def running_realisation(worker: Proc) -> bool:
    """True when the worker's log shows a realisation task received and not yet finished."""
    log = worker.tail(1_000_000)
    task = r"Task fairway\.run_campaign_realisation\[([0-9a-f-]+)\]"
    received = set(re.findall(task + " received", log))
    finished = set(re.findall(task + " succeeded", log))
    return bool(received - finished)


@pytest.mark.parametrize("backend", ["embedded", pytest.param("postgres-redis", marks=pytest.mark.integration)])
def test_sigkilled_campaign_worker_rows_once_and_summary_undisturbed(tmp_path, hull_data_dir, backend):
    home = tmp_path / "home"
    body = campaign()
    with contextlib.ExitStack() as stack:
        env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir), **backend_env(backend, stack))
        api = Api(f"http://127.0.0.1:{free_port()}", {"alpha": create_key(env, "alpha")})
        api_proc = Proc.start("api", env, "serve", "--port", api.base_url.rsplit(":", 1)[1], "--workers", "0",
                              log_dir=tmp_path)
        first = Proc.start("worker-1", env, "worker", "--concurrency", "1", log_dir=tmp_path)
        procs = [api_proc, first]
        try:
            api.wait_healthy(api_proc)
            job_id = submit(api, "alpha", body)
            mid = wait(api, "alpha", job_id, lambda j: j["progress"]["done"] >= 1 or j["status"] in TERMINAL,
                       240, tuple(procs))
            assert mid["status"] == "running", ("campaign finished before the kill", mid)
            # kill while a realisation runs (received and not finished), so that its task is lost
            deadline = time.monotonic() + 60
            while not running_realisation(first) and time.monotonic() < deadline:
                time.sleep(0.1)
            assert running_realisation(first), first.tail()
            first.kill_group(signal.SIGKILL)
            first.popen.wait(10)
            killed_at = time.monotonic()
            before = realisation_rows(env, job_id)
            assert 1 <= len(before) < 4, before
            second = Proc.start("worker-2", env, "worker", "--concurrency", "1", log_dir=tmp_path)
            procs.append(second)
            reference: list = []
            ref = threading.Thread(target=lambda: reference.extend(undisturbed_summaries(env, body)))
            ref.start()
            job = wait(api, "alpha", job_id, lambda j: j["status"] in TERMINAL, 240, tuple(procs))
            print(f"{backend}: {len(before)} of 4 stored at the kill; done {time.monotonic() - killed_at:.1f} s after")
            ref.join(240)
            assert job["status"] == "succeeded", job
            assert job["attempts"] == 2, job  # the reaper took the stale campaign back once
            assert job["progress"] == {"done": 4, "total": 4, "stage": None}
            assert realisation_rows(env, job_id) == expected_rows(body)  # each exactly once, its own seed
            cells = get(api, "alpha", f"{job_id}/cells").json()["items"]
            assert len(reference) == len(cells) == 2
            for got, want in zip(cells, reference, strict=True):
                assert {k: v for k, v in got.items() if k != "index"} == {
                    k: v for k, v in want.items() if k != "index"}
            # later reaper scans leave it alone
            time.sleep(3)
            again = get(api, "alpha", job_id).json()
            assert (again["status"], again["attempts"]) == ("succeeded", 2)
        finally:
            for p in procs:
                p.stop()
        assert leftover_processes(home) == []
