"""``fairway serve --api-processes N``: N API processes on one port (uvicorn's supervisor).

They all answer (a study posted through one is read through the others: one database), a
killed API process is replaced while the others keep answering, SIGTERM stops every one of
them and the worker, and a bad count or a port in use is refused at start (exit 2). The job worker ``serve``
starts runs niced (``SERVE_WORKER_NICE``), the API processes not. Embedded default."""
from __future__ import annotations

import os
import signal
import subprocess
import time

import httpx
import pytest

from app.cli.service import SERVE_WORKER_NICE
from tests.service._service_procs import (
    FAIRWAY,
    Api,
    Proc,
    children,
    create_key,
    free_port,
    leftover_processes,
    service_env,
)

pytestmark = [pytest.mark.slow, pytest.mark.timeout(180)]


def api_children(pid: int) -> list[int]:
    """The supervisor's spawned API processes (not multiprocessing's resource tracker)."""
    out = []
    for c in children(pid):
        try:
            cmd = open(f"/proc/{c}/cmdline", "rb").read()
        except OSError:
            continue
        if b"spawn_main" in cmd:
            out.append(c)
    return out


def nice(pid: int) -> int:
    return int(open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[16])


def test_two_api_processes_share_the_port_and_survive_a_killed_one(tmp_path):
    home = tmp_path / "home"
    env = service_env(home)
    api = Api(f"http://127.0.0.1:{free_port()}", {"alpha": create_key(env, "alpha")})
    serve = Proc.start("serve", env, "serve", "--port", api.base_url.rsplit(":", 1)[1], "--workers", "1",
                       "--api-processes", "2", log_dir=tmp_path)
    try:
        api.wait_healthy(serve)
        deadline = time.monotonic() + 30
        while len(procs := api_children(serve.popen.pid)) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        assert len(procs) == 2, (procs, serve.tail())
        # the job worker runs at a lower CPU priority than the API (SERVE_WORKER_NICE)
        worker = [c for c in children(serve.popen.pid) if b" worker" in open(f"/proc/{c}/cmdline", "rb").read()
                  .replace(b"\0", b" ")]
        assert len(worker) == 1 and nice(worker[0]) == nice(procs[0]) + SERVE_WORKER_NICE, (worker, serve.tail())
        body = {"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65}, "offsets_m": [0.0],
                "gm_m": 5.0, "required_ukc_m": 1.0, "mesh": "coarse"}
        r = httpx.post(f"{api.base_url}/v1/squat-studies", json=body, headers=api.h("alpha"), timeout=30)
        assert r.status_code == 202, r.text
        job_id = r.json()["id"]
        with httpx.Client(base_url=api.base_url, headers=api.h("alpha"), timeout=30) as c:
            for _ in range(20):  # new connections: the kernel spreads them over both processes
                assert c.get(f"/v1/squat-studies/{job_id}", headers={"Connection": "close"}).status_code == 200

        os.kill(procs[0], signal.SIGKILL)
        t_kill = time.monotonic()
        answered = 0
        while time.monotonic() - t_kill < 8:
            r = httpx.get(f"{api.base_url}/v1/squat-studies/{job_id}", headers=api.h("alpha"), timeout=10)
            assert r.status_code == 200, r.text
            answered += 1
            if len(now := api_children(serve.popen.pid)) == 2 and procs[0] not in now:
                break
            time.sleep(0.1)
        now = api_children(serve.popen.pid)
        assert len(now) == 2 and procs[0] not in now, (procs, now, serve.tail())
        assert answered >= 1
        assert httpx.get(f"{api.base_url}/healthz", timeout=10).status_code == 200
    finally:
        took = serve.stop()
    assert serve.popen.returncode == 0, serve.tail()
    assert took < 20, took
    assert leftover_processes(home) == []


def test_a_bad_api_process_count_is_refused_at_start(tmp_path):
    env = service_env(tmp_path / "home")
    out = subprocess.run([*FAIRWAY, "serve", "--api-processes", "0"], env=env, capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 2 and "--api-processes" in out.stderr and "Traceback" not in out.stderr, out.stderr
    env["FAIRWAY_API_PROCESSES"] = "0"
    out = subprocess.run([*FAIRWAY, "serve", "--workers", "0"], env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "api_processes" in out.stderr and "Traceback" not in out.stderr, out.stderr


@pytest.mark.parametrize("n_api", ["1", "2"])
def test_a_port_in_use_is_one_line_at_start(tmp_path, n_api):
    import socket

    env = service_env(tmp_path / "home")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = str(taken.getsockname()[1])
        out = subprocess.run([*FAIRWAY, "serve", "--port", port, "--workers", "0", "--api-processes", n_api],
                             env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, (out.returncode, out.stderr[-2000:])
    assert f"the API could not start on 127.0.0.1:{port}" in out.stderr and "Traceback" not in out.stderr
