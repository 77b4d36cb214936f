"""``fairway submit`` with transit plans: a file of transit definitions (bare or as batch items, mixed
with squat studies) posted in batches, polled (a fake worker finishes the jobs) and summarised with
each plan's departures that go, windows and maximum draught; a bad plan refuses its batch naming it."""
from __future__ import annotations

import io
import json

import pytest
from sqlalchemy import select

from app.cli import CLIError
from app.cli.submit import ProgressBar, key_results, read_requests, run
from app.core.db import session_scope
from app.core.models import Job, utcnow
from tests.service._api_support import study
from tests.service.test_transit_api import plan

WINDOWS = [{"open_utc": "2027-03-01T00:40:00Z", "close_utc": "2027-03-01T06:40:00Z"}]


def fake_worker(settings):
    """Each call moves queued jobs to running, running ones to succeeded with a plan's result."""

    def step(_seconds):
        with session_scope(settings) as s:
            for job in s.scalars(select(Job)).all():
                if job.status == "queued":
                    job.status, job.started_at, job.progress_done = "running", utcnow(), 0
                elif job.status == "running":
                    job.status, job.progress_done, job.finished_at = "succeeded", job.progress_total, utcnow()
                    if job.kind == "transit_plan":
                        job.result = {"n_departures": 37, "n_go": 30, "windows": WINDOWS, "legs": [{"name": "a"}],
                                      "max_draught": None if job.request["name"] != "md" else {
                                          "departure_utc": "2027-03-01T02:00:00Z", "max_draught_fore_m": 17.4,
                                          "max_draught_aft_m": 17.4, "p_touch": 0.0, "settled": True}}
                    else:
                        job.result = {}

    return step


def test_read_requests_knows_a_transit_definition(tmp_path):
    p = tmp_path / "plans.json"
    p.write_text(json.dumps([plan(), study(), {"kind": "transit_plan", "request": plan(name="x")}]))
    assert [i["kind"] for i in read_requests(p)] == ["transit_plan", "squat_study", "transit_plan"]


def test_submit_plans_in_batches_and_summarise(svc, tmp_path):
    path = tmp_path / "plans.json"
    md = plan(name="md", max_draught={"departure_utc": "2027-03-01T02:00:00Z"})
    path.write_text(json.dumps([plan(), md, study(offsets_m=[0.0])]))
    client = svc.client
    client.headers["X-API-Key"] = svc.keys["alpha"]
    stream = io.StringIO()
    rc = run(client, path, tmp_path / "out", batch_size=2, poll_s=0.01, bar=ProgressBar(stream),
             sleep=fake_worker(svc.settings))
    assert rc == 0
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert [r["kind"] for r in summary] == ["transit_plan", "transit_plan", "squat_study"]
    assert len({r["batch_id"] for r in summary}) == 2  # 2 + 1
    assert summary[0]["results"] == {"n_departures": 37, "n_go": 30, "windows": WINDOWS, "max_draught": None}
    assert summary[1]["results"]["max_draught"] == {"departure_utc": "2027-03-01T02:00:00Z",
                                                    "max_draught_fore_m": 17.4, "max_draught_aft_m": 17.4,
                                                    "settled": True}
    # each plan's final state as GET /v1/transit-plans/{id} shows it
    first = json.loads(next((tmp_path / "out").glob("0000-*.json")).read_text())
    assert first["kind"] == "transit_plan" and first["result"]["legs"] == [{"name": "a"}]
    # two legs a plan, one offset a study: counted as units of work in a mixed file
    assert "3/3 jobs finished, 5/5 units" in stream.getvalue().splitlines()[-1]
    with session_scope(svc.settings) as s:
        assert sorted(j.kind for j in s.scalars(select(Job)).all()) == ["squat_study", "transit_plan",
                                                                        "transit_plan"]


def test_a_bad_plan_refuses_its_batch_naming_the_field(svc, tmp_path):
    bad = plan(departures={"start_utc": "2027-03-01T00:00:00Z", "end_utc": "2027-03-01T06:00:00Z", "step_s": 0})
    path = tmp_path / "plans.json"
    path.write_text(json.dumps([plan(), bad]))
    svc.client.headers["X-API-Key"] = svc.keys["alpha"]
    with pytest.raises(CLIError, match=r"requests\.1\.request\.departures\.step_s"):
        run(svc.client, path, tmp_path / "o", bar=ProgressBar(io.StringIO()))
    with session_scope(svc.settings) as s:
        assert s.scalars(select(Job)).all() == []


def test_key_results_of_an_unfinished_plan_are_none():
    assert key_results({"kind": "transit_plan", "status": "failed", "result": None}) is None
