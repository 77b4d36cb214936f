"""A dead worker is noticed (issue 18 item 13): ``fairway serve``'s worker SIGKILLed is restarted, its
pool processes' heartbeat rows tell ``/healthz`` and ``fairway status`` which worker is alive, and with
the API alone (``--workers 0``) both say that no worker runs."""
from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import httpx
import pytest

from tests.service._service_procs import FAIRWAY, Proc, children, free_port, leftover_processes, service_env

pytestmark = [pytest.mark.slow, pytest.mark.timeout(240)]


def status(env) -> tuple[int, str]:
    out = subprocess.run(FAIRWAY + ["status"], env=env, capture_output=True, text=True, timeout=60)
    return out.returncode, out.stdout


def all_children(pid: int) -> list[int]:
    """Children of every thread of ``pid`` (the supervisor thread starts the restarted worker)."""
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            found += [int(x) for x in (task / "children").read_text().split()]
        except OSError:
            continue
    return found


def worker_main(serve_pid: int) -> int:
    """The ``fairway worker`` child of ``fairway serve``."""
    for pid in all_children(serve_pid):
        if b"worker" in Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0"):
            return pid
    raise AssertionError(f"no worker child of {serve_pid}: {all_children(serve_pid)}")


def wait_for(what, timeout_s: float, proc: Proc):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        got = what()
        if got:
            return got
        time.sleep(0.3)
    raise AssertionError(f"timed out after {timeout_s} s\n{proc.tail()}")


def healthz(base: str) -> dict:
    r = httpx.get(base + "/healthz", timeout=30)
    assert r.status_code == 200, r.text
    return r.json()


def alive_pool_pids(env) -> set[int]:
    rc, out = status(env)
    return {int(line.split()[1].rsplit(":", 1)[1]) for line in out.splitlines()
            if line.strip().startswith("alive")}


def test_serve_restarts_a_killed_worker_and_health_follows_the_heartbeats(tmp_path, hull_data_dir):
    home = tmp_path / "home"
    env = service_env(home, FAIRWAY_HULL_DATA=str(hull_data_dir))
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    serve = Proc.start("serve", env, "serve", "--port", str(port), "--workers", "1", log_dir=tmp_path)
    try:
        wait_for(lambda: _answers(base), 90, serve)
        h = wait_for(lambda: (h := healthz(base))["workers"]["alive"] >= 1 and h, 90, serve)
        assert h["status"] in ("ok", "warming up"), h
        rc, out = status(env)
        assert rc == 0 and "1 alive" in out, out
        first = worker_main(serve.popen.pid)
        # the worker's own row says warming until the kernels are ready; then its pool process beats
        old_pool = wait_for(lambda: alive_pool_pids(env) & set(children(first)), 120, serve)
        assert len(old_pool) == 1, old_pool
        os.kill(first, signal.SIGKILL)
        # a new worker (another process) starts, and its pool process beats; the old pool process,
        # orphaned, stops beating and is seen dead after the heartbeat timeout (6 s here)
        second = wait_for(lambda: (pid := _worker_or_none(serve.popen.pid)) not in (None, first) and pid, 30, serve)
        wait_for(lambda: alive_pool_pids(env) & set(children(second)), 120, serve)
        wait_for(lambda: not (alive_pool_pids(env) & old_pool), 30, serve)
        assert healthz(base)["workers"]["alive"] == 1
        assert "restarting it" in serve.tail(100_000)
    finally:
        serve.stop()
    assert leftover_processes(home) == []


def _answers(base: str) -> bool:
    try:
        return httpx.get(base + "/healthz", timeout=5).status_code == 200
    except httpx.HTTPError:
        return False


def _worker_or_none(serve_pid: int) -> int | None:
    try:
        return worker_main(serve_pid)
    except (AssertionError, OSError):
        return None


def test_no_worker_is_degraded_in_healthz_and_status(tmp_path):
    home = tmp_path / "home"
    env = service_env(home)
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    serve = Proc.start("serve", env, "serve", "--port", str(port), "--workers", "0", log_dir=tmp_path)
    try:
        wait_for(lambda: _answers(base), 90, serve)
        h = healthz(base)
        assert (h["status"], h["workers"]["alive"]) == ("degraded", 0), h
        rc, out = status(env)
        assert rc == 1 and "degraded: 0 alive" in out, out
    finally:
        serve.stop()
