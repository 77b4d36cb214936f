"""A read-only or full FAIRWAY_HOME on the embedded default: a clear error at start
(exit 2, one line, no traceback), and a disk that fills while the API runs gives 503
problem+json answers, loses nothing that was acknowledged and corrupts nothing.

Real read-only and full file systems are small tmpfs mounts; where mounting is not
permitted (an unprivileged CI container) those tests are skipped and the unit tests
of ``check_home`` below still run."""
from __future__ import annotations

import errno
import sqlite3
import subprocess
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from app.cli import CLIError
from app.cli.service import MIN_FREE_BYTES, check_home
from tests.service._api_support import _template_db, assert_problem, make_service, study
from tests.service._service_procs import FAIRWAY, free_port, service_env

pytestmark = pytest.mark.slow


def _can_mount(tmp_path: Path) -> bool:
    d = tmp_path / "probe-mount"
    d.mkdir()
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(d)],
                        capture_output=True).returncode == 0
    if ok:
        subprocess.run(["umount", str(d)], check=True)
    return ok


@contextmanager
def tmpfs(path: Path, size: str, *, read_only: bool = False):
    path.mkdir(parents=True, exist_ok=True)
    subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], check=True)
    try:
        if read_only:
            subprocess.run(["mount", "-o", "remount,ro", str(path)], check=True)
        yield path
    finally:
        subprocess.run(["umount", "-l", str(path)], check=False)


@pytest.fixture
def mountable(tmp_path):
    if not _can_mount(tmp_path):
        pytest.skip("mounting a tmpfs is not permitted here")


def _fill(folder: Path) -> Path:
    """Write a file until the file system is full; returns it."""
    filler = folder / "filler"
    with open(filler, "wb") as fh:
        try:
            while True:
                fh.write(b"\0" * 65536)
                fh.flush()
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    return filler


# --- unit: check_home -----------------------------------------------------------------

def test_check_home_accepts_a_writable_folder_and_leaves_nothing(tmp_path):
    check_home(tmp_path / "home")
    assert list((tmp_path / "home").iterdir()) == []


def test_check_home_refuses_an_unwritable_or_full_home(tmp_path, monkeypatch):
    with pytest.raises(CLIError, match="not writable"):
        check_home(Path("/proc/fairway-home"))  # a file system where no folder can be made
    import shutil

    monkeypatch.setattr(shutil, "disk_usage", lambda p: shutil._ntuple_diskusage(10**9, 10**9 - 1000, 1000))
    with pytest.raises(CLIError, match=f"need at least {MIN_FREE_BYTES // 2**20} MiB"):
        check_home(tmp_path / "home")


# --- real processes on read-only and full file systems -----------------------------------

def _serve(home: Path, tmp_path: Path) -> subprocess.CompletedProcess:
    env = service_env(home)
    t0 = time.monotonic()
    out = subprocess.run([*FAIRWAY, "serve", "--port", str(free_port()), "--workers", "0"], env=env,
                         capture_output=True, text=True, timeout=60)
    out.elapsed_s = time.monotonic() - t0
    return out


@pytest.mark.parametrize("case", ["read-only", "full", "nearly-full"])
def test_serve_refuses_to_start_on_a_read_only_or_full_home(mountable, tmp_path, case):
    size = "2m" if case == "nearly-full" else "8m"
    with tmpfs(tmp_path / "fs", size, read_only=(case == "read-only")) as fs:
        if case == "full":
            _fill(fs)
        out = _serve(fs / "home", tmp_path)
    assert out.returncode == 2, (out.returncode, out.stderr[-2000:])
    assert "Traceback" not in out.stderr, out.stderr[-2000:]
    assert "FAIRWAY_HOME" in out.stderr
    assert out.elapsed_s < 30


def test_read_only_home_with_an_existing_database_is_refused_and_kept(mountable, tmp_path):
    with tmpfs(tmp_path / "fs", "64m") as fs:
        home = fs / "home"
        env = service_env(home)
        subprocess.run([*FAIRWAY, "db", "upgrade"], env=env, check=True, capture_output=True, timeout=120)
        before = (home / "fairway.db").read_bytes()
        subprocess.run(["mount", "-o", "remount,ro", str(fs)], check=True)
        out = _serve(home, tmp_path)
        assert out.returncode == 2 and "not writable" in out.stderr, out.stderr[-2000:]
        assert (home / "fairway.db").read_bytes() == before


def test_disk_filling_while_serving_gives_503_and_loses_nothing(mountable, tmp_path, tmp_path_factory, monkeypatch):
    with tmpfs(tmp_path / "fs", "24m") as fs:
        with make_service(fs / "home", monkeypatch, template=_template_db(tmp_path_factory)) as svc:
            c, h = svc.client, svc.h()
            accepted = [c.post("/v1/squat-studies", json=study(), headers=h).json()["id"]]
            filler = _fill(fs)
            statuses = []
            for _ in range(60):
                t0 = time.monotonic()
                r = c.post("/v1/squat-studies", json=study(), headers=h)
                assert time.monotonic() - t0 < 10
                statuses.append(r.status_code)
                if r.status_code == 202:
                    accepted.append(r.json()["id"])
                else:
                    body = assert_problem(r, 503)
                    assert body["type"] == "/problems/database-unavailable"
                    assert r.headers.get("retry-after")
            assert set(statuses) <= {202, 503}, statuses
            assert 503 in statuses, "the disk was full but every write succeeded: test did not fill the disk"
            assert c.get("/v1/squat-studies", headers=h).status_code in (200, 503)
            filler.unlink()
            r = c.post("/v1/squat-studies", json=study(), headers=h)
            assert r.status_code == 202, r.text
            accepted.append(r.json()["id"])
            for job_id in accepted:  # everything acknowledged is there
                assert c.get(f"/v1/squat-studies/{job_id}", headers=h).json()["status"] == "queued"
        con = sqlite3.connect(fs / "home" / "fairway.db")
        try:
            assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
            n = con.execute("SELECT count(*) FROM jobs").fetchone()[0]
        finally:
            con.close()
        assert n == len(accepted)  # no half-written job either
