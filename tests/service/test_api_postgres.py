"""The API behaviours that touch SQL dialect details (JSON filters, timestamps, keyset
comparisons, unique-constraint races) again on PostgreSQL.

Needs ``FAIRWAY_TEST_DATABASE_URL`` (skipped locally without it, required when CI=true).
Each test runs in its own schema, dropped afterwards."""
from __future__ import annotations

import pytest

from tests.service import test_api

pytestmark = pytest.mark.integration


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
