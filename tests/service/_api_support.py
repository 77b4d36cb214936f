"""Helpers for the API tests (the ``service`` fixture in tests/conftest.py is built on them): a
migrated temporary SQLite database, two organisations with keys, a TestClient, and a fake
``app.core.dispatch`` recording enqueued jobs (no broker, no worker)."""
from __future__ import annotations

import shutil
import sys
import types
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

_TEMPLATE: dict[str, Path] = {}


def _template_db(tmp_path_factory) -> Path:
    """Migrate once per session; each test copies the file."""
    if "db" not in _TEMPLATE:
        from app.migrate import upgrade

        path = tmp_path_factory.mktemp("template") / "fairway.db"
        upgrade(f"sqlite:///{path}")
        _TEMPLATE["db"] = path
    return _TEMPLATE["db"]


@dataclass
class FakeDispatch:
    enqueued: list[tuple[str, str, int]] = field(default_factory=list)
    cancelled: list[str] = field(default_factory=list)
    broker_up: bool = True
    fail_enqueue: bool = False

    def module(self) -> types.ModuleType:
        mod = types.ModuleType("app.core.dispatch")

        def enqueue_job(job_id: str, kind: str, time_limit_s: int) -> None:
            if self.fail_enqueue:
                raise RuntimeError("broker down")
            self.enqueued.append((job_id, kind, time_limit_s))

        mod.enqueue_job = enqueue_job
        mod.revoke_job = self.cancelled.append  # app.core.dispatch.revoke_job: revoke the Celery task
        mod.broker_ok = lambda: self.broker_up
        return mod


@dataclass
class Service:
    client: object
    settings: object
    dispatch: FakeDispatch
    keys: dict[str, str]  # org name -> key

    def h(self, org: str = "alpha", **extra) -> dict[str, str]:
        return {"X-API-Key": self.keys[org], **extra}


CATALOGUE = ["dtc", "fishing-24", "mega-jumbo"]
REAL_CATALOGUE_NAMES = None  # app.core.vessels.catalogue_names before the fixture replaces it
REAL_SOLVER_CHECKS = None  # app.core.vessels.squat_solver_checks, likewise


@contextmanager
def make_service(home: Path, monkeypatch, database_url: str | None = None, template: Path | None = None):
    """A Service on ``home``: SQLite copied from ``template`` or, with ``database_url``, that database
    (already migrated by the caller)."""
    from fastapi.testclient import TestClient

    from app.auth import create_key
    from app.core import vessels
    from app.core.db import dispose_all, session_scope
    from app.core.settings import Settings
    from app.main import create_app

    home.mkdir(parents=True, exist_ok=True)
    if database_url is None:
        shutil.copy(template, home / "fairway.db")
    from tests.service._service_procs import TEST_RATE_LIMITS

    settings = Settings(home=home, database_url=database_url, max_offsets=8, max_batch_size=5, max_page_size=10,
                        max_body_bytes=64 * 1024, max_upload_bytes=256 * 1024, **TEST_RATE_LIMITS)
    fake = FakeDispatch()
    monkeypatch.setitem(sys.modules, "app.core.dispatch", fake.module())
    # API semantics are tested against a fixed catalogue list; the real vessel
    # library is exercised in test_api_vessels.py.
    # The solver's input checks need real vessels: off here, on in test_api_vessels.py.
    global REAL_CATALOGUE_NAMES, REAL_SOLVER_CHECKS
    REAL_CATALOGUE_NAMES = REAL_CATALOGUE_NAMES or vessels.catalogue_names
    REAL_SOLVER_CHECKS = REAL_SOLVER_CHECKS or vessels.squat_solver_checks
    monkeypatch.setattr(vessels, "catalogue_names", lambda: list(CATALOGUE))
    monkeypatch.setattr(vessels, "squat_solver_checks", lambda *args: None)
    keys = {}
    with session_scope(settings) as s:
        for org in ("alpha", "beta"):
            keys[org] = create_key(s, org)[1]
    try:
        with TestClient(create_app(settings), raise_server_exceptions=False) as client:
            yield Service(client, settings, fake, keys)
    finally:
        dispose_all()


def study(**over) -> dict:
    body = {
        "vessel": "mega-jumbo",
        "canal": {"width_m": 600, "depth_m": 19.65},
        "offsets_m": [0, 75, 150, 225],
        "gm_m": 5.0,
        "required_ukc_m": 1.0,
        "mesh": "coarse",
    }
    body.update(over)
    return body


def assert_problem(resp, status: int, field: str | None = None) -> dict:
    assert resp.status_code == status, resp.text
    assert resp.headers["content-type"].startswith("application/problem+json"), resp.headers
    body = resp.json()
    for k in ("type", "title", "status", "detail", "instance"):
        assert k in body, body
    assert body["status"] == status
    if field is not None:
        fields = [e["field"] for e in body.get("errors") or []]
        assert field in fields, body
    return body
