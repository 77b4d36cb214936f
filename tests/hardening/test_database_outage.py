"""PostgreSQL stopped while the API runs: every answer meanwhile is a 503 problem+json
(``/problems/database-unavailable``), quickly (not a hang, not a 500); once it is back,
everything resumes and nothing acknowledged is lost.

A private PostgreSQL cluster (initdb, own port, owned by the ``postgres`` user as in
.ci/run) is started for the test and crashed with ``pg_ctl stop -m immediate``, so the
shared CI server is never touched. The outage lasts ``FAIRWAY_TEST_OUTAGE_S`` (5 s in
CI; issue 8's full run: 30)."""
from __future__ import annotations

import os
import time

import pytest

from app.migrate import upgrade
from tests.service._api_support import assert_problem, make_service, study

pytestmark = [pytest.mark.slow, pytest.mark.integration]

OUTAGE_S = float(os.environ.get("FAIRWAY_TEST_OUTAGE_S", "5"))
ANSWER_BOUND_S = 5.0


def test_postgres_outage_answers_503_then_resumes(postgres, tmp_path, monkeypatch):
    upgrade(postgres.url)
    with make_service(tmp_path / "home", monkeypatch, database_url=postgres.url) as svc:
        c, h = svc.client, svc.h()
        accepted = [c.post("/v1/squat-studies", json=study(), headers=h).json()["id"]]
        postgres.crash()
        calls = [("GET", f"/v1/squat-studies/{accepted[0]}", None), ("GET", "/v1/squat-studies", None),
                 ("POST", "/v1/squat-studies", study()), ("GET", "/v1/vessels", None)]
        n, slowest = 0, 0.0
        t_end = time.monotonic() + OUTAGE_S
        while time.monotonic() < t_end:
            for method, url, body in calls:
                t0 = time.monotonic()
                r = c.request(method, url, json=body, headers=h)
                slowest = max(slowest, time.monotonic() - t0)
                assert slowest < ANSWER_BOUND_S, (method, url)
                problem = assert_problem(r, 503)
                assert problem["type"] == "/problems/database-unavailable", problem
                assert "postgres@" not in r.text and str(postgres.port) not in r.text  # no URL leaks out
                n += 1
            assert_problem(c.get("/healthz"), 503)
            time.sleep(0.2)
        assert n >= 4
        postgres.start()
        t_back = time.monotonic()
        deadline = t_back + 15
        while True:  # pooled connections died with the server: the pool recovers within a few requests
            r = c.post("/v1/squat-studies", json=study(), headers=h)
            if r.status_code == 202 or time.monotonic() > deadline:
                break
            assert_problem(r, 503)
            time.sleep(0.3)
        assert r.status_code == 202, r.text
        print(f"\noutage {OUTAGE_S:g} s: {n} answers, all 503, slowest {1000 * slowest:.0f} ms; "
              f"first 202 {1000 * (time.monotonic() - t_back):.0f} ms after the server was back")
        accepted.append(r.json()["id"])
        for job_id in accepted:
            assert c.get(f"/v1/squat-studies/{job_id}", headers=h).json()["status"] == "queued"
        listed = {j["id"] for j in c.get("/v1/squat-studies", headers=h).json()["items"]}
        assert listed == set(accepted)  # the refused submissions left nothing behind
        assert c.get("/healthz").status_code == 200
