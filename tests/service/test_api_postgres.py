"""The API behaviours that touch SQL dialect details (JSON filters, timestamps, keyset
comparisons, unique-constraint races) again on PostgreSQL.

Needs ``FAIRWAY_TEST_DATABASE_URL`` (skipped locally without it, required when CI=true).
Each test runs in its own schema, dropped afterwards."""
from __future__ import annotations

import os
import uuid

import pytest
from sqlalchemy import text

from app.core.db import make_engine
from app.migrate import upgrade
from tests.conftest import require
from tests.service import test_api
from tests.service._api_support import make_service

pytestmark = pytest.mark.integration


@pytest.fixture
def pg_service(tmp_path, monkeypatch):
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


@pytest.mark.parametrize(
    "case",
    [
        test_api.test_submit_answers_202_location_and_enqueues_after_commit,
        test_api.test_result_and_error_shown_by_status,
        test_api.test_idempotency_replays_first_answer,
        test_api.test_idempotency_key_with_other_body_is_422,
        test_api.test_idempotency_race_loser_replays_winner,
        test_api.test_keyset_pagination_and_filters,
        test_api.test_batch_creates_one_job_each_and_reports_them,
        test_api.test_cancel_queued_running_and_finished,
        test_api.test_healthz,
    ],
    ids=lambda f: f.__name__.removeprefix("test_"),
)
def test_on_postgres(pg_service, case):
    case(pg_service)
