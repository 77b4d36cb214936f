"""The deck capacity and the flag V_m > capacity at the API edge: in the cell
listing, in ``cells.csv`` and declared (with units) in the OpenAPI cell schema.
Cells are the library's summaries of synthetic records, stored as the
aggregator stores them (no worker)."""
from __future__ import annotations

import csv
import io
from types import SimpleNamespace

from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import CampaignCell, Job
from solvers.stats.campaign import summarise_cell
from tests.service.test_campaign_api import PATH, campaign, post
from tests.stats.test_campaign import crit
from tests.stats.test_campaign_capacity import heavy_records


def summaries() -> list[dict]:
    camp = SimpleNamespace(criteria=crit(vm_limit_m3=20.0), seed=3)
    out = []
    for i, cap in enumerate((20.0, 1e6)):
        cell = SimpleNamespace(index=i, kg_m=2.24, hs_m=1.0 + i, tz_s=6.0, heading_deg=90.0, table="t")
        out.append(summarise_cell(camp, cell, [dict(r, cell_index=i) for r in heavy_records(cap)]))
    return out


def test_cells_and_csv_carry_the_capacity_and_the_flag(svc):
    job_id = post(svc, campaign()).json()["id"]
    cells = summaries()
    with session_scope(svc.settings) as s:
        for c in cells:
            s.add(CampaignCell(job_id=job_id, cell_index=c["cell_index"], kg_m=c["kg_m"], hs_m=c["hs_m"],
                               tz_s=c["tz_s"], heading_deg=c["heading_deg"], summary=c))
        s.execute(update(Job).where(Job.id == job_id).values(status="succeeded", result={"n_cells": 2}))

    items = svc.client.get(f"{PATH}/{job_id}/cells", headers=svc.h()).json()["items"]
    assert [(c["deck_capacity_m3"], c["vm_exceeds_deck_capacity"]) for c in items] == [(20.0, True), (1e6, False)]
    assert items[0]["vm_m3"] == cells[0]["vm_m3"] == 20.0 < items[0]["vm_fitted_m3"]  # capacity-bound
    assert "deck's capacity 20 m^3" in items[0]["criteria"]["vm"]["reason"]

    r = svc.client.get(f"{PATH}/{job_id}/cells.csv", headers=svc.h())
    assert r.status_code == 200, r.text
    rows = list(csv.DictReader(io.StringIO(r.text)))
    assert [(float(x["deck_capacity_m3"]), x["vm_exceeds_deck_capacity"]) for x in rows] == [(20.0, "true"),
                                                                                              (1e6, "false")]


def test_openapi_declares_the_fields_with_units(svc):
    schemas = svc.client.get("/openapi.json").json()["components"]["schemas"]
    props = schemas["CampaignCellOut"]["properties"]
    assert "m^3" in props["deck_capacity_m3"]["description"] and "bulwark" in props["deck_capacity_m3"]["description"]
    assert "deck_capacity_m3" in props["vm_exceeds_deck_capacity"]["description"]
    assert "capacity-bound" in props["vm_m3"]["description"] and "vm_fitted_m3" in props
    assert "apparent" in props["zr_apparent_extreme_m"]["description"]
