"""A succeeded campaign's files: ``cells.csv``, ``limits.csv`` and ``result.json`` (all cells, every
page), 409 before it succeeds, 404 for another organisation, listed in the OpenAPI spec."""
from __future__ import annotations

import csv
import io
import json

from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import CampaignCell, Job
from tests.service._api_support import assert_problem
from tests.service.test_campaign_api import PATH, campaign, post

LIMITS = {
    "limits": [
        {"kg_m": 2.24, "tz_s": 6.0, "heading_deg": 90.0, "n_cells": 3, "hs_limit_m": 3.25,
         "status": "interpolated", "limiting_criterion": "roll"},
        {"kg_m": 2.24, "tz_s": 6.0, "heading_deg": 180.0, "n_cells": 3, "hs_limit_m": None,
         "status": "bounded_below", "limiting_criterion": None},
    ],
    "polar": [{"kg_m": 2.24, "hs_m": 2.0, "tz_s": 6.0, "safe_headings_deg": [90.0, 180.0], "unsafe_headings": []}],
    "missing_cells": [],
}


def summary(i: int) -> dict:
    s = {"n_realisations": 2, "zr_extreme_m": 0.1 * i + 1 / 3, "roll_extreme_deg": 10.0 + i,
         "capsized": i == 2, "passed": i != 2, "limiting_criterion": "capsize" if i == 2 else None,
         "notes": ["a", "b"] if i == 1 else [],
         "criteria": {"roll": {"value": 10.0 + i, "limit": 30.0, "ratio": (10.0 + i) / 30, "passed": True}}}
    if i == 3:
        s["vm_m3"] = 2.5  # a field only a later cell has still gets its column
    return s


def finish(svc, job_id: str, n: int) -> None:
    with session_scope(svc.settings) as s:
        for i in range(n):
            s.add(CampaignCell(job_id=job_id, cell_index=i, kg_m=2.24, hs_m=1.0 + i, tz_s=6.0,
                               heading_deg=90.0, summary=summary(i)))
        s.execute(update(Job).where(Job.id == job_id).values(
            status="succeeded", progress_done=4, result={"n_cells": n, "limits": LIMITS}))


def test_files_of_a_succeeded_campaign(svc):
    job_id = post(svc, campaign()).json()["id"]
    for name in ("cells.csv", "limits.csv", "result.json"):
        assert_problem(svc.client.get(f"{PATH}/{job_id}/{name}", headers=svc.h()), 409)
    n = 1005  # more than one page of the cells listing
    finish(svc, job_id, n)

    r = svc.client.get(f"{PATH}/{job_id}/cells.csv", headers=svc.h())
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/csv")
    assert r.headers["content-disposition"] == f'attachment; filename="seakeeping-campaign-{job_id}-cells.csv"'
    rows = list(csv.DictReader(io.StringIO(r.text)))
    assert len(rows) == n
    assert list(rows[0])[:5] == ["index", "kg_m", "hs_m", "tz_s", "heading_deg"]
    assert "criteria" not in rows[0] and "vm_m3" in rows[0]
    assert [int(x["index"]) for x in rows] == list(range(n))
    assert float(rows[4]["zr_extreme_m"]) == 0.1 * 4 + 1 / 3  # round-trip exact
    assert rows[1]["notes"] == "a;b" and rows[0]["notes"] == ""
    assert (rows[2]["capsized"], rows[2]["passed"], rows[2]["limiting_criterion"]) == ("true", "false", "capsize")
    assert rows[0]["limiting_criterion"] == "" and rows[0]["vm_m3"] == "" and rows[3]["vm_m3"] == "2.5"

    r = svc.client.get(f"{PATH}/{job_id}/limits.csv", headers=svc.h())
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    lim = list(csv.DictReader(io.StringIO(r.text)))
    assert [(x["heading_deg"], x["hs_limit_m"], x["status"], x["limiting_criterion"]) for x in lim] == [
        ("90.0", "3.25", "interpolated", "roll"), ("180.0", "", "bounded_below", "")]

    r = svc.client.get(f"{PATH}/{job_id}/result.json", headers=svc.h())
    assert r.status_code == 200 and r.headers["content-type"] == "application/json"
    assert r.headers["content-disposition"].endswith('-result.json"')
    body = json.loads(r.text)
    shown = svc.client.get(f"{PATH}/{job_id}", headers=svc.h()).json()
    assert {k: v for k, v in body.items() if k != "cells"} == shown
    assert len(body["cells"]) == n and body["cells"][2]["criteria"]["roll"]["limit"] == 30.0
    assert body["result"]["limits"] == LIMITS

    for name in ("cells.csv", "limits.csv", "result.json"):  # another organisation: as if it did not exist
        assert_problem(svc.client.get(f"{PATH}/{job_id}/{name}", headers=svc.h("beta")), 404)
        assert svc.client.get(f"{PATH}/{job_id}/{name}").status_code == 401


def test_openapi_lists_the_campaign_files(svc):
    paths = svc.client.get("/openapi.json").json()["paths"]
    for name, media in (("cells.csv", "text/csv"), ("limits.csv", "text/csv"), ("result.json", "application/json")):
        op = paths[f"{PATH}/{{job_id}}/{name}"]["get"]
        assert media in op["responses"]["200"]["content"]
        assert set(op["responses"]) >= {"200", "401", "404", "409"}
