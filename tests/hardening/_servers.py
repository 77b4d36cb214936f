"""Private PostgreSQL and Redis servers for the fault tests: own data folder, free
loopback port, started and stopped (or crashed) by the test, so shared CI servers are
never touched. PostgreSQL runs as the ``postgres`` user (it refuses root), as in .ci/run."""
from __future__ import annotations

import glob
import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

from tests.service._service_procs import free_port


class PrivatePostgres:
    def __init__(self):
        bins = sorted(glob.glob("/usr/lib/postgresql/*/bin"))
        self.bin = Path(bins[-1]) if bins else None
        self.data = Path(tempfile.mkdtemp(prefix="fairway-outage-pg-"))
        self.port = free_port()
        self.url = f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/postgres?connect_timeout=3"

    def _as_postgres(self, cmd: str) -> None:
        subprocess.run(["su", "postgres", "-c", cmd], check=True, capture_output=True, timeout=120)

    def init(self) -> None:
        shutil.chown(self.data, "postgres")
        self._as_postgres(f"{self.bin}/initdb -D {self.data} -A trust -U postgres")

    def start(self) -> None:
        self._as_postgres(f"{self.bin}/pg_ctl -D {self.data} -o '-p {self.port} -k {self.data} "
                          f"-c listen_addresses=127.0.0.1' -l {self.data}/server.log -w start")

    def crash(self) -> None:
        self._as_postgres(f"{self.bin}/pg_ctl -D {self.data} -m immediate stop")

    def stop(self) -> None:
        subprocess.run(["su", "postgres", "-c", f"{self.bin}/pg_ctl -D {self.data} -m fast stop"],
                       capture_output=True, timeout=60)
        shutil.rmtree(self.data, ignore_errors=True)


class PrivateRedis:
    """``redis-server`` without persistence: a restart loses every message, the worst case."""

    def __init__(self):
        self.port = free_port()
        self.url = f"redis://127.0.0.1:{self.port}/0"
        self.proc: subprocess.Popen | None = None

    def start(self) -> None:
        self.proc = subprocess.Popen(
            ["redis-server", "--bind", "127.0.0.1", "--port", str(self.port), "--save", "", "--appendonly", "no"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        import redis

        deadline = time.monotonic() + 20
        while True:
            try:
                if redis.Redis(port=self.port, socket_timeout=1).ping():
                    return
            except redis.RedisError:
                if time.monotonic() > deadline:
                    raise
            time.sleep(0.1)

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(10)
