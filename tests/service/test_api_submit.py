"""``fairway submit`` against the API (TestClient transport; a fake worker advances jobs between polls)."""
from __future__ import annotations

import io
import json

import pytest
from sqlalchemy import select

from app.cli import CLIError
from app.cli.submit import ProgressBar, read_requests, run
from app.core.db import session_scope
from app.core.models import Job, SquatOffsetResult, utcnow
from tests.service._api_support import study


def fake_worker(settings, fail_offset: float):
    """Each call moves queued jobs to running, running ones to succeeded (or failed)."""

    def step(_seconds):
        with session_scope(settings) as s:
            for job in s.scalars(select(Job)).all():
                if job.status == "queued":
                    job.status, job.started_at, job.progress_done = "running", utcnow(), 0
                elif job.status == "running":
                    if job.request["offsets_m"][0] == fail_offset:
                        job.status, job.error = "failed", "solver refused the hull"
                    else:
                        for i, y in enumerate(job.request["offsets_m"]):
                            s.add(SquatOffsetResult(job_id=job.id, offset_index=i, offset_m=y,
                                                    payload={"offset_m": y, "allowable_speed_m_s": 4.0 - 0.1 * i,
                                                             "sinkage_max_m": 0.02, "F2_N": 1.0}))
                        job.status, job.progress_done = "succeeded", job.progress_total
                    job.finished_at = utcnow()

    return step


def test_submit_batches_polls_and_writes_results(service, tmp_path):
    requests = [study(offsets_m=[float(i), 10.0]) for i in range(7)]
    path = tmp_path / "studies.json"
    path.write_text(json.dumps(requests))
    out = tmp_path / "out"
    client = service.client
    client.headers["X-API-Key"] = service.keys["alpha"]
    stream = io.StringIO()
    rc = run(client, path, out, batch_size=3, poll_s=0.01, bar=ProgressBar(stream),
             sleep=fake_worker(service.settings, fail_offset=5.0))
    assert rc == 1  # one job failed
    summary = json.loads((out / "summary.json").read_text())
    assert [r["index"] for r in summary] == list(range(7))
    assert [r["status"] for r in summary] == ["succeeded"] * 5 + ["failed"] + ["succeeded"]
    assert summary[5]["error"] == "solver refused the hull"
    # each succeeded job's key results, without the rest of its result
    assert summary[0]["results"] == {
        "offsets": [{"offset_m": 0.0, "allowable_speed_m_s": 4.0, "sinkage_max_m": 0.02},
                    {"offset_m": 10.0, "allowable_speed_m_s": 3.9, "sinkage_max_m": 0.02}],
        "min_allowable_speed_m_s": 3.9}
    assert summary[5]["results"] is None
    assert len({r["batch_id"] for r in summary}) == 3  # 3 + 3 + 1
    files = sorted(p.name for p in out.glob("0*.json"))
    assert len(files) == 7 and files[0].startswith("0000-")
    first = json.loads((out / files[0]).read_text())
    assert first["result"]["offsets"][1] == {"offset_m": 10.0, "allowable_speed_m_s": 3.9, "sinkage_max_m": 0.02,
                                             "F2_N": 1.0}
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("[") and "0/7 jobs finished" in lines[0]
    assert "7/7 jobs finished, 12/14 offsets" in lines[-1]  # the failed job's 2 offsets never done

    # running it again submits nothing new (idempotency keys from the file content)
    rc = run(client, path, tmp_path / "again", batch_size=3, poll_s=0.01, bar=ProgressBar(io.StringIO()))
    assert rc == 1
    with session_scope(service.settings) as s:
        assert len(s.scalars(select(Job)).all()) == 7


def test_submit_reports_refused_batch(service, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"requests": [{"kind": "squat_study", "request": study(gm_m=-1)}]}))
    service.client.headers["X-API-Key"] = service.keys["alpha"]
    with pytest.raises(CLIError, match="gm_m"):
        run(service.client, path, tmp_path / "o", bar=ProgressBar(io.StringIO()))


def test_read_requests_forms(tmp_path):
    p = tmp_path / "one.json"
    p.write_text(json.dumps(study()))
    assert read_requests(p) == [{"kind": "squat_study", "request": study()}]
    p.write_text("[]")
    with pytest.raises(CLIError):
        read_requests(p)
    p.write_text("{nope")
    with pytest.raises(CLIError, match="not JSON"):
        read_requests(p)
    with pytest.raises(CLIError, match="no such file"):
        read_requests(tmp_path / "missing.json")


def test_submit_file_chooses_the_method_per_case(service, tmp_path):
    grid = {"cells_per_lpp": 40, "cells_per_beam": 6, "truncation_lpp": 3}
    requests = [study(offsets_m=[0.0]), study(offsets_m=[1.0], method="free_surface", free_surface=grid),
                study(offsets_m=[2.0], method="double_body")]
    path = tmp_path / "studies.json"
    path.write_text(json.dumps(requests))
    client = service.client
    client.headers["X-API-Key"] = service.keys["alpha"]
    rc = run(client, path, tmp_path / "out", batch_size=5, poll_s=0.01, bar=ProgressBar(io.StringIO()),
             sleep=fake_worker(service.settings, fail_offset=-1.0))
    assert rc == 0
    with session_scope(service.settings) as s:
        stored = {j.request["offsets_m"][0]: j.request for j in s.scalars(select(Job)).all()}
    assert [stored[y]["method"] for y in (0.0, 1.0, 2.0)] == ["double_body", "free_surface", "double_body"]
    assert stored[1.0]["free_surface"] == {**grid, "truncation_lpp": 3.0}
    # a bad method in one case refuses the batch, naming the case
    path.write_text(json.dumps([study(), study(method="dawson")]))
    with pytest.raises(CLIError, match=r"requests\.1\.request\.method"):
        run(client, path, tmp_path / "out2", batch_size=5, poll_s=0.01, bar=ProgressBar(io.StringIO()),
            sleep=fake_worker(service.settings, fail_offset=-1.0))


def test_summary_key_results_of_a_campaign():
    from app.cli.submit import key_results

    state = {"kind": "seakeeping_campaign", "status": "succeeded", "result": {
        "n_cells": 2, "n_realisations": 20, "matrices": {"big": [1, 2]},
        "limits": {"limits": [{"kg_m": 2.24, "tz_s": 6.0, "heading_deg": 90.0, "n_cells": 3, "hs_limit_m": 2.5,
                               "status": "interpolated", "limiting_criterion": "roll", "passed": [True, False]}],
                   "polar": []}}}
    assert key_results(state) == {"n_realisations": 20, "limits": [
        {"kg_m": 2.24, "tz_s": 6.0, "heading_deg": 90.0, "hs_limit_m": 2.5, "status": "interpolated",
         "limiting_criterion": "roll"}]}
    assert key_results({**state, "status": "failed"}) is None


def test_submit_file_takes_the_lifting_method_and_its_drift_per_case(service, tmp_path):
    requests = [study(offsets_m=[0.0], method="lifting", drift_deg=4.5), study(offsets_m=[1.0], method="lifting"),
                study(offsets_m=[2.0])]
    path = tmp_path / "studies.json"
    path.write_text(json.dumps(requests))
    client = service.client
    client.headers["X-API-Key"] = service.keys["alpha"]
    rc = run(client, path, tmp_path / "out", batch_size=5, poll_s=0.01, bar=ProgressBar(io.StringIO()),
             sleep=fake_worker(service.settings, fail_offset=-1.0))
    assert rc == 0
    with session_scope(service.settings) as s:
        stored = {j.request["offsets_m"][0]: j.request for j in s.scalars(select(Job)).all()}
    assert [(stored[y]["method"], stored[y]["drift_deg"]) for y in (0.0, 1.0, 2.0)] == [
        ("lifting", 4.5), ("lifting", 0.0), ("double_body", 0.0)]
    # a drift with the double body in one case refuses the batch, naming the case and the field
    path.write_text(json.dumps([study(), study(drift_deg=3.0)]))
    with pytest.raises(CLIError, match=r"requests\.1\.request\.drift_deg"):
        run(client, path, tmp_path / "out2", batch_size=5, poll_s=0.01, bar=ProgressBar(io.StringIO()),
            sleep=fake_worker(service.settings, fail_offset=-1.0))
