"""The Alembic migrations build exactly the schema the ORM models describe."""
from __future__ import annotations

import os

import pytest
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import inspect, text

from app.core.db import make_engine
from app.core.models import Base
from app.migrate import current_heads, upgrade
from tests.conftest import require


def _diff(url: str) -> list:
    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            ctx = MigrationContext.configure(conn, opts={"compare_type": True, "compare_server_default": True})
            return compare_metadata(ctx, Base.metadata)
    finally:
        engine.dispose()


def _tables(url: str) -> set[str]:
    engine = make_engine(url)
    try:
        return set(inspect(engine).get_table_names())
    finally:
        engine.dispose()


def test_sqlite_migrations_match_models(tmp_path):
    url = f"sqlite:///{tmp_path / 'm.db'}"
    upgrade(url)
    assert _diff(url) == []
    assert set(Base.metadata.tables) <= _tables(url)
    # a second upgrade is a no-op
    upgrade(url)
    assert _diff(url) == []


def test_diff_detects_a_missing_table(tmp_path):
    """The comparison itself can fail: drop a table and it must be reported."""
    url = f"sqlite:///{tmp_path / 'm.db'}"
    upgrade(url)
    engine = make_engine(url)
    with engine.begin() as conn:
        conn.execute(text("DROP TABLE squat_offset_results"))
    engine.dispose()
    diff = _diff(url)
    assert any(d[0] == "add_table" and d[1].name == "squat_offset_results" for d in diff)


def test_single_head():
    assert len(current_heads()) == 1


@pytest.fixture
def postgres_url():
    url = os.environ.get("FAIRWAY_TEST_DATABASE_URL", "")
    require(url.startswith("postgresql"), "FAIRWAY_TEST_DATABASE_URL (PostgreSQL) not set")
    return url


@pytest.mark.integration
def test_postgres_migrations_match_models(postgres_url):
    schema = "fw_mig_test"
    engine = make_engine(postgres_url)
    with engine.begin() as conn:
        conn.execute(text(f"DROP SCHEMA IF EXISTS {schema} CASCADE"))
        conn.execute(text(f"CREATE SCHEMA {schema}"))
    engine.dispose()
    sep = "&" if "?" in postgres_url else "?"
    url = f"{postgres_url}{sep}options=-csearch_path%3D{schema}"
    try:
        upgrade(url)
        assert _diff(url) == []
        assert set(Base.metadata.tables) <= _tables(url)
    finally:
        engine = make_engine(postgres_url)
        with engine.begin() as conn:
            conn.execute(text(f"DROP SCHEMA IF EXISTS {schema} CASCADE"))
        engine.dispose()
