"""Fixtures of the service tests beyond the suite-wide ones in tests/conftest.py."""
from __future__ import annotations

import os
import uuid

import pytest

from tests.conftest import require


@pytest.fixture
def pg_service(tmp_path, monkeypatch):
    """The API on PostgreSQL (``FAIRWAY_TEST_DATABASE_URL``), in a schema of its own dropped afterwards."""
    from sqlalchemy import text

    from app.core.db import make_engine
    from app.migrate import upgrade
    from tests.service._api_support import make_service

    url = os.environ.get("FAIRWAY_TEST_DATABASE_URL", "")
    require(url.startswith("postgresql"), "FAIRWAY_TEST_DATABASE_URL (PostgreSQL) not set")
    schema = f"fw_api_{uuid.uuid4().hex[:12]}"
    admin = make_engine(url)
    with admin.begin() as conn:
        conn.execute(text(f"CREATE SCHEMA {schema}"))
    sep = "&" if "?" in url else "?"
    schema_url = f"{url}{sep}options=-csearch_path%3D{schema}"
    try:
        upgrade(schema_url)
        with make_service(tmp_path / "home", monkeypatch, database_url=schema_url) as svc:
            yield svc
    finally:
        with admin.begin() as conn:
            conn.execute(text(f"DROP SCHEMA IF EXISTS {schema} CASCADE"))
        admin.dispose()
