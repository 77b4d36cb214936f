"""Suite-wide fixtures and environment.

Benchmark hulls live outside the project (../shared/hulls); tests that need
them are skipped locally when absent and fail under CI=true.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_SHARED_HULLS = ROOT.parent / "shared" / "hulls"
if "FAIRWAY_HULL_DATA" not in os.environ and _SHARED_HULLS.is_dir():
    os.environ["FAIRWAY_HULL_DATA"] = str(_SHARED_HULLS)

IN_CI = os.environ.get("CI", "").lower() == "true"


def require(condition: bool, why: str) -> None:
    """Skip a test locally when a resource is missing; fail it in CI."""
    if condition:
        return
    if IN_CI:
        pytest.fail(f"required in CI: {why}")
    pytest.skip(why)


@pytest.fixture
def hull_data_dir() -> Path:
    d = os.environ.get("FAIRWAY_HULL_DATA")
    require(bool(d) and Path(d).is_dir(), "FAIRWAY_HULL_DATA (benchmark hulls) not available")
    return Path(d)


# Fixtures shared by the service, plots, hardening and browser tests. The helpers they call
# stay in their modules (tests.service._api_support, tests.service.test_workers); the imports
# are inside so that collecting the library's tests does not load the service.

@pytest.fixture
def service(tmp_path, tmp_path_factory, monkeypatch):
    """The API on a migrated temporary SQLite database, broker replaced (``_api_support.make_service``)."""
    from tests.service._api_support import _template_db, make_service

    with make_service(tmp_path / "home", monkeypatch, template=_template_db(tmp_path_factory)) as svc:
        yield svc


@pytest.fixture
def svc(service, hull_data_dir):  # load_campaign and load_transit load the real vessel
    return service


@pytest.fixture
def settings(tmp_path):
    """Worker settings on a migrated SQLite database in ``tmp_path``."""
    from app.core.db import dispose_all
    from app.migrate import upgrade
    from workers.config import WorkerSettings

    s = WorkerSettings(home=tmp_path, heartbeat_timeout_s=10, heartbeat_interval_s=1,
                       reaper_interval_s=1, queued_timeout_s=30)
    upgrade(s.database_url_resolved)
    yield s
    dispose_all()


@pytest.fixture
def db(settings):
    """The workers' database handle on ``settings``."""
    from app.core.db import database

    return database(settings)


@pytest.fixture
def campaign_db(tmp_path, monkeypatch, hull_data_dir):
    """A migrated SQLite database under FAIRWAY_HOME=tmp_path (no broker), as the campaign tasks load
    their settings from the environment; the campaign cache of ``workers.seakeeping`` emptied."""
    from app.core.db import database, dispose_all
    from app.migrate import upgrade
    from workers import seakeeping
    from workers.config import load_worker_settings

    for k in ("FAIRWAY_DATABASE_URL", "FAIRWAY_BROKER_URL"):
        monkeypatch.delenv(k, raising=False)
    monkeypatch.setenv("FAIRWAY_HOME", str(tmp_path))
    settings = load_worker_settings()
    upgrade(settings.database_url_resolved)
    seakeeping._CAMPAIGNS.clear()
    yield database(settings)
    dispose_all()
