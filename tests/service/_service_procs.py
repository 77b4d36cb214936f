"""Helpers for the end-to-end and fault tests: real ``fairway`` processes.

Every process is started in its own session (process group) with a private
``FAIRWAY_HOME``, so a test can SIGKILL a whole worker and can check that no
process of its service is left behind (by scanning ``/proc/*/environ`` for
its ``FAIRWAY_HOME``).
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import httpx

_BIN = Path(sys.executable).parent / "fairway"
FAIRWAY = [str(_BIN)] if _BIN.exists() else [
    sys.executable, "-c", "import sys; from app.cli import main; sys.exit(main(sys.argv[1:]))"]

TERMINAL = ("succeeded", "failed", "cancelled")

#: Rate limits far above what a test sends (the tests make many calls in a row from one address;
#: the limits themselves are tested in tests/hardening/test_rate_limits.py).
TEST_RATE_LIMITS = {"rate_limit_per_client": "100000/minute", "rate_limit_per_key": "100000/minute",
                    "rate_limit_auth_failures": "100000/minute"}

#: Fast clocks for the tests: a killed worker's job is taken back within ~8 s.
FAST_CLOCKS = {
    "FAIRWAY_HEARTBEAT_TIMEOUT_S": "6",
    "FAIRWAY_HEARTBEAT_INTERVAL_S": "1",
    "FAIRWAY_REAPER_INTERVAL_S": "1",
    "FAIRWAY_QUEUED_TIMEOUT_S": "60",
}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def service_env(home: Path, **extra: str) -> dict[str, str]:
    """The environment of a test service: private HOME, no inherited FAIRWAY_* service settings."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("FAIRWAY_") or k == "FAIRWAY_HULL_DATA"}
    root = str(Path(__file__).resolve().parents[2])
    env.update(FAST_CLOCKS)
    env.update({f"FAIRWAY_{k.upper()}": v for k, v in TEST_RATE_LIMITS.items()})
    env.update({
        "FAIRWAY_HOME": str(home),
        "OMP_NUM_THREADS": "1",
        "PYTHONPATH": root + os.pathsep + env.get("PYTHONPATH", ""),
        "PYTHONUNBUFFERED": "1",
    })
    env.update(extra)
    return env


def fairway(env: dict[str, str], *args: str, timeout_s: float = 120) -> str:
    """Run ``fairway ARGS`` to completion; return stdout (raises on a non-zero exit)."""
    out = subprocess.run(FAIRWAY + list(args), env=env, capture_output=True, text=True, timeout=timeout_s)
    assert out.returncode == 0, f"fairway {' '.join(args)} exited {out.returncode}:\n{out.stderr[-3000:]}"
    return out.stdout


def create_key(env: dict[str, str], org: str) -> str:
    return fairway(env, "keys", "create", "--org", org).strip().splitlines()[-1]


@dataclass
class Proc:
    """A ``fairway`` process in its own session, logging to a file."""

    name: str
    popen: subprocess.Popen
    log: Path

    @classmethod
    def start(cls, name: str, env: dict[str, str], *args: str, log_dir: Path) -> Proc:
        log = log_dir / f"{name}-{uuid.uuid4().hex[:6]}.log"
        f = open(log, "wb")
        p = subprocess.Popen(FAIRWAY + list(args), env=env, stdout=f, stderr=subprocess.STDOUT,
                             start_new_session=True)
        f.close()
        return cls(name, p, log)

    def tail(self, n: int = 4000) -> str:
        return self.log.read_text(errors="replace")[-n:]

    def kill_group(self, sig: int = signal.SIGKILL) -> None:
        try:
            os.killpg(self.popen.pid, sig)
        except ProcessLookupError:
            pass

    def stop(self, timeout_s: float = 20) -> float:
        """SIGTERM, wait; return the seconds it took (SIGKILL of the group after ``timeout_s``)."""
        t0 = time.monotonic()
        if self.popen.poll() is None:
            self.popen.send_signal(signal.SIGTERM)
            try:
                self.popen.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.kill_group()
                self.popen.wait(10)
        return time.monotonic() - t0


def children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(x) for x in text.split()]


def processes_with_home(home: Path) -> list[int]:
    """Pids of live processes whose environment has FAIRWAY_HOME=home."""
    needle = f"FAIRWAY_HOME={home}".encode()
    found = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            env = (d / "environ").read_bytes()
            state = (d / "stat").read_text().split(") ", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and needle in env.split(b"\0"):
            found.append(int(d.name))
    return found


def leftover_processes(home: Path, grace_s: float = 10.0) -> list[int]:
    """Processes of the service at ``home`` still alive ``grace_s`` after it was stopped
    (pool processes exit shortly after their worker)."""
    deadline = time.monotonic() + grace_s
    while (left := processes_with_home(home)) and time.monotonic() < deadline:
        time.sleep(0.2)
    return left


@dataclass
class Api:
    base_url: str
    keys: dict[str, str] = field(default_factory=dict)

    def h(self, org: str) -> dict[str, str]:
        return {"X-API-Key": self.keys[org]}

    def wait_healthy(self, proc: Proc, timeout_s: float = 90) -> None:
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout_s:
            assert proc.popen.poll() is None, f"{proc.name} exited:\n{proc.tail()}"
            try:
                if httpx.get(f"{self.base_url}/healthz", timeout=5).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.3)
        raise AssertionError(f"{proc.name} not healthy in {timeout_s} s:\n{proc.tail()}")

    def submit_squat(self, org: str, body: dict) -> str:
        r = httpx.post(f"{self.base_url}/v1/squat-studies", json=body, headers=self.h(org), timeout=30)
        assert r.status_code == 202, r.text
        assert r.headers["location"].endswith(r.json()["id"])
        return r.json()["id"]

    def job(self, org: str, job_id: str, path: str = "/v1/squat-studies") -> httpx.Response:
        return httpx.get(f"{self.base_url}{path}/{job_id}", headers=self.h(org), timeout=30)

    def wait_job(self, org: str, job_id: str, until, timeout_s: float, procs: tuple[Proc, ...] = (),
                 path: str = "/v1/squat-studies") -> dict:
        """Poll the job (of the kind at ``path``) until ``until(job_json)``; on time-out fail with the
        processes' logs."""
        t0 = time.monotonic()
        last = None
        while time.monotonic() - t0 < timeout_s:
            r = self.job(org, job_id, path)
            assert r.status_code == 200, r.text
            last = r.json()
            if until(last):
                return last
            time.sleep(0.25)
        logs = "\n".join(f"--- {p.name}\n{p.tail()}" for p in procs)
        raise AssertionError(f"job {job_id} still {last and last['status']} after {timeout_s} s: {last}\n{logs}")


def postgres_database(base_url: str):
    """Context manager: a fresh PostgreSQL database next to ``base_url``'s; yields its URL; dropped after."""
    import contextlib

    import psycopg
    from sqlalchemy.engine import make_url

    @contextlib.contextmanager
    def cm():
        url = make_url(base_url)
        name = f"fairway_e2e_{uuid.uuid4().hex[:10]}"
        libpq = url.set(drivername="postgresql").render_as_string(hide_password=False)
        with psycopg.connect(libpq, autocommit=True) as conn:
            conn.execute(f'CREATE DATABASE "{name}"')
        try:
            yield url.set(database=name).render_as_string(hide_password=False)
        finally:
            with psycopg.connect(libpq, autocommit=True) as conn:
                conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')

    return cm()


def integration_urls() -> tuple[str, str]:
    """(database URL, Redis URL) from FAIRWAY_TEST_*; skipped locally without them, failed in CI."""
    from tests.conftest import require

    db = os.environ.get("FAIRWAY_TEST_DATABASE_URL", "")
    redis = os.environ.get("FAIRWAY_TEST_REDIS_URL", "")
    require(db.startswith("postgresql"), "FAIRWAY_TEST_DATABASE_URL (PostgreSQL) not set")
    require(redis.startswith("redis"), "FAIRWAY_TEST_REDIS_URL not set")
    return db, redis


def backend_env(kind: str, stack):
    """Extra environment for a service on ``kind``: 'embedded' or 'postgres-redis' (fresh database,
    private queue). ``stack`` is a contextlib.ExitStack that owns the database's lifetime."""
    if kind == "embedded":
        return {}
    db, redis = integration_urls()
    url = stack.enter_context(postgres_database(db))
    return {"FAIRWAY_DATABASE_URL": url, "FAIRWAY_BROKER_URL": redis,
            "FAIRWAY_QUEUE": f"fairway-test-{uuid.uuid4().hex[:8]}"}


def offset_rows(env: dict[str, str], job_id: str) -> list[tuple[int, float]]:
    """(offset_index, offset_m) of the job's stored results, straight from the database."""
    from sqlalchemy import text

    from app.core.db import make_engine

    url = env.get("FAIRWAY_DATABASE_URL") or f"sqlite:///{env['FAIRWAY_HOME']}/fairway.db"
    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            rows = conn.execute(text(
                "SELECT offset_index, offset_m FROM squat_offset_results WHERE job_id = :j ORDER BY offset_index"
            ), {"j": job_id}).all()
    finally:
        engine.dispose()
    return [(int(i), float(y)) for i, y in rows]

