"""Figure routes of a seakeeping campaign (TestClient, no worker; the rows a worker and the
aggregator would store, from a tiny real campaign): content types, tenancy, 404/409/422, OpenAPI."""
from __future__ import annotations

import pytest
from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import CampaignCell, CampaignRealisation, Job, PlotDatum, utcnow
from tests.plots._campaign import BODY, WET_CELL, tiny_campaign
from tests.service._api_support import assert_problem

pytestmark = pytest.mark.slow

PATH = "/v1/seakeeping-campaigns"
FIGURES = ("cells/{cell}/plots/time-history", "cells/{cell}/plots/weibull", "plots/table1", "plots/polar")


def submit(svc) -> str:
    r = svc.client.post(PATH, json=BODY, headers=svc.h())
    assert r.status_code == 202, r.text
    return r.json()["id"]


def succeed(svc, job_id: str, *, histories: bool = True) -> dict:
    """Store the tiny campaign's rows as the workers would and mark the job succeeded."""
    tc = tiny_campaign()
    with session_scope(svc.settings) as s:
        for cell, summary in zip(tc["campaign"].cells, tc["summaries"], strict=False):
            s.add(CampaignCell(job_id=job_id, cell_index=cell.index, kg_m=cell.kg_m, hs_m=cell.hs_m, tz_s=cell.tz_s,
                               heading_deg=cell.heading_deg, summary=summary))
            for r, rec in enumerate(tc["records"][cell.index]):
                s.add(CampaignRealisation(job_id=job_id, cell_index=cell.index, realisation_index=r, seed=rec["seed"],
                                          record=rec))
            if histories:
                s.add(PlotDatum(job_id=job_id, name=f"time-history/{cell.index}", payload=tc["histories"][cell.index]))
        s.execute(update(Job).where(Job.id == job_id).values(
            status="succeeded", started_at=utcnow(), finished_at=utcnow(),
            result={"n_cells": len(tc["summaries"]), "limits": tc["limits"], "matrices": tc["matrices"]}))
    return tc


def test_every_campaign_figure_as_svg_and_png(svc):
    job_id = submit(svc)
    tc = succeed(svc, job_id)
    assert tc["summaries"][WET_CELL]["weibull_eta_m3"] is not None  # the fixture ships water enough for a fit
    # every figure as SVG, one as PNG (each render costs ~0.5 s; the PNG path is shared by all routes)
    for fig, fmt, media, magic in [(f, "svg", "image/svg+xml", b"<?xml") for f in FIGURES] + [
            ("plots/polar", "png", "image/png", b"\x89PNG")]:
        url = f"{PATH}/{job_id}/{fig.format(cell=WET_CELL)}.{fmt}"
        r = svc.client.get(url, headers=svc.h())
        assert r.status_code == 200, (url, r.text)
        assert r.headers["content-type"] == media and r.content.startswith(magic)
    r = svc.client.get(f"{PATH}/{job_id}/plots/table1.svg", params={"quantity": "vm_m3"}, headers=svc.h())
    assert r.status_code == 200 and b"V_m" in r.content, r.text


def test_bad_parameters_cells_and_missing_data(svc):
    job_id = submit(svc)
    tc = succeed(svc, job_id, histories=False)
    base = f"{PATH}/{job_id}"
    assert_problem(svc.client.get(f"{base}/plots/table1.svg?quantity=heave", headers=svc.h()), 422, "quantity")
    assert_problem(svc.client.get(f"{base}/cells/99/plots/weibull.svg", headers=svc.h()), 404)
    assert_problem(svc.client.get(f"{base}/cells/-1/plots/weibull.svg", headers=svc.h()), 422, "cell_index")
    assert_problem(svc.client.get(f"{base}/plots/polar.gif", headers=svc.h()), 404)
    body = assert_problem(svc.client.get(f"{base}/cells/0/plots/time-history.svg", headers=svc.h()), 409)
    assert body["type"] == "/problems/plot-unavailable"  # stored by a worker without plot data
    dry = next(i for i, s in enumerate(tc["summaries"]) if s["weibull_eta_m3"] is None)
    body = assert_problem(svc.client.get(f"{base}/cells/{dry}/plots/weibull.png", headers=svc.h()), 409)
    assert body["type"] == "/problems/plot-unavailable" and "occurrence" in body["detail"]


def test_tenancy_auth_and_not_finished(svc):
    job_id = submit(svc)
    queued = submit(svc)
    succeed(svc, job_id)
    for fig in FIGURES:
        url = f"{PATH}/{job_id}/{fig.format(cell=0)}.svg"
        assert_problem(svc.client.get(url, headers=svc.h("beta")), 404)
        assert_problem(svc.client.get(url), 401)
        body = assert_problem(svc.client.get(f"{PATH}/{queued}/{fig.format(cell=0)}.svg", headers=svc.h()), 409)
        assert body["type"] == "/problems/campaign-not-finished"
    # a squat study's id is no campaign
    assert_problem(svc.client.get(f"{PATH}/nope/plots/polar.svg", headers=svc.h()), 404)


def test_openapi_lists_the_campaign_figures(svc):
    paths = svc.client.get("/openapi.json").json()["paths"]
    for fig in FIGURES:
        for fmt, media in (("svg", "image/svg+xml"), ("png", "image/png")):
            op = paths[f"{PATH}/{{job_id}}/{fig.format(cell='{cell_index}')}.{fmt}"]["get"]
            assert media in op["responses"]["200"]["content"]
            assert "application/problem+json" in op["responses"]["409"]["content"]
    params = paths[f"{PATH}/{{job_id}}/plots/table1.svg"]["get"]["parameters"]
    assert "quantity" in [p["name"] for p in params]
