"""Fixtures of the hardening tests: the API on a temporary SQLite database with the
broker replaced (``tests.service._api_support.make_service``), shared by a module; private
PostgreSQL and Redis servers (``tests.hardening._servers``) started and stopped per test."""
from __future__ import annotations

import os
import shutil

import pytest

from tests.conftest import require
from tests.hardening._servers import PrivatePostgres, PrivateRedis
from tests.service._api_support import _template_db, make_service


@pytest.fixture(scope="module")
def module_service(tmp_path_factory):
    """One API (two organisations ``alpha`` and ``beta`` with keys, no worker) for a test module."""
    with pytest.MonkeyPatch.context() as mp:
        home = tmp_path_factory.mktemp("home")
        with make_service(home, mp, template=_template_db(tmp_path_factory)) as svc:
            yield svc


@pytest.fixture
def postgres():
    pg = PrivatePostgres()
    can = pg.bin is not None and os.geteuid() == 0 and shutil.which("su") is not None
    try:
        import pwd

        pwd.getpwnam("postgres")
    except (ImportError, KeyError):
        can = False
    require(can, "PostgreSQL binaries and a postgres user (run as root) for a private cluster")
    pg.init()
    pg.start()
    try:
        yield pg
    finally:
        pg.stop()


@pytest.fixture
def redis_server():
    require(shutil.which("redis-server") is not None, "redis-server for a private Redis")
    r = PrivateRedis()
    r.start()
    try:
        yield r
    finally:
        r.kill()
