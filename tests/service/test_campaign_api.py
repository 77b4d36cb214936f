"""Seakeeping campaigns over the API without a worker: submission (validated by the library),
tenancy, batches, cancel, cells (filters, keyset pages) and limits."""
from __future__ import annotations

import pytest
from sqlalchemy import func, select, update

from app.core.db import session_scope
from app.core.models import CampaignCell, Job
from tests.service._api_support import assert_problem

PATH = "/v1/seakeeping-campaigns"


def campaign(**over) -> dict:
    """The tiny campaign of the service tests: 2 cells x 2 realisations, 46 s each."""
    body = {"name": "tiny", "vessel": "fishing-24", "speed_kn": 6, "loadings_kg_m": [2.24],
            "sea_states": [{"hs_m": 0.5, "tz_s": 2.5}, {"hs_m": 1.0, "tz_s": 2.5}], "headings_deg": [90],
            "realisations_per_cell": 2, "duration_s": 46, "seed": 7,
            "options": {"dt_s": 0.1, "hull_panels": 600, "hydrodynamics": False},
            "criteria": {"roll_limit_deg": 30, "capsize_probability_limit": 0.5}}
    body.update(over)
    return body


def post(svc, body, org="alpha", **headers):
    return svc.client.post(PATH, json=body, headers=svc.h(org, **headers))


def test_submit_answers_202_and_the_job_shows_the_normalised_campaign(svc):
    r = post(svc, campaign())
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    assert r.headers["location"] == f"{PATH}/{job_id}"
    [(sent, kind, limit)] = svc.dispatch.enqueued
    assert (sent, kind) == (job_id, "seakeeping_campaign")
    # base 120 + 4 realisations x (120 + 2 x 46 s), no hydrodynamic warm-up
    assert limit == 120 + 4 * (120 + 92)
    got = svc.client.get(r.headers["location"], headers=svc.h()).json()
    assert got["kind"] == "seakeeping_campaign" and got["status"] == "queued"
    assert got["progress"] == {"done": 0, "total": 4, "stage": "no worker running"}
    req = got["request"]
    assert req["vessel"] == "fishing-24" and "vessel_ref" not in req
    assert [s["hs_m"] for s in req["tables"][0]["sea_states"]] == [0.5, 1.0]
    assert req["options"]["wetted_panels"] == 500  # default filled in
    assert got["result"] is None
    listed = svc.client.get(PATH, headers=svc.h()).json()
    assert [j["id"] for j in listed["items"]] == [job_id]
    # not finished: no cells, no limits yet
    assert_problem(svc.client.get(f"{PATH}/{job_id}/cells", headers=svc.h()), 409)
    assert_problem(svc.client.get(f"{PATH}/{job_id}/limits", headers=svc.h()), 409)


def test_other_organisations_see_nothing(svc):
    job_id = post(svc, campaign()).json()["id"]
    for path in (f"{PATH}/{job_id}", f"{PATH}/{job_id}/cells", f"{PATH}/{job_id}/limits"):
        assert_problem(svc.client.get(path, headers=svc.h("beta")), 404)
    assert_problem(svc.client.post(f"/v1/jobs/{job_id}/cancel", headers=svc.h("beta")), 404)
    assert svc.client.get(PATH, headers=svc.h("beta")).json()["items"] == []
    assert_problem(svc.client.get(f"{PATH}/{'0' * 32}/cells", headers=svc.h()), 404)


@pytest.mark.parametrize("over, field", [
    ({"sea_states": [{"hs_m": -1, "tz_s": 2.5}]}, "sea_states.0.hs_m"),
    ({"sea_states": [{"hs_m": 0.5, "tz_s": 2.5}, {"hs_m": 5.0, "tz_s": 2.5}]}, "sea_states.1.hs_m"),  # breaking
    ({"headings_deg": [90, 400]}, "headings_deg.1"),
    ({"criteria": {"roll_limit_deg": 30, "risk": 2}}, "criteria.risk"),
    ({"options": {"hull_panels": 600, "colour": "red"}}, "options.colour"),
    ({"duration_s": 30}, "duration_s"),  # not ten periods past the ramp
    ({"realisations": 2}, "realisations"),  # unknown key
    ({"vessel": "no-such-ship"}, "vessel"),
    ({"vessel": "/etc/passwd"}, "vessel"),  # never a server path
    ({"vessel": {"hull": {"mesh": "/etc/passwd"}}}, "vessel"),  # nor an inline definition
    ({"seed": -1}, "seed"),
    ({"vessel": "mega-jumbo"}, "vessel"),  # the case (at KG 2.24 m): a 365 m ship is no small vessel
    ({"loadings_kg_m": [2.24, 3.5]}, "loadings_kg_m.1"),  # above fishing-24's KM of 3.167 m
    ({"tables": [{"name": "t", "loadings_kg_m": [3.2], "sea_states": [{"hs_m": 0.5, "tz_s": 2.5}]}],
      "loadings_kg_m": None, "sea_states": None}, "tables.0.loadings_kg_m.0"),
])
def test_bad_campaign_is_422_naming_the_field(svc, over, field):
    body = assert_problem(post(svc, {k: v for k, v in campaign(**over).items() if v is not None}), 422, field)
    assert body["type"] == "/problems/validation-error"
    assert svc.dispatch.enqueued == []


def test_missing_vessel_and_non_object_body(svc):
    body = campaign()
    del body["vessel"]
    assert_problem(post(svc, body), 422, "vessel")
    assert_problem(svc.client.post(PATH, json=[1, 2], headers=svc.h()), 422)


def test_budget_refusal_gives_the_figure_and_the_limit(svc):
    body = assert_problem(post(svc, campaign(realisations_per_cell=1000, duration_s=1000)), 422,
                          "realisations_per_cell")
    rule = body["errors"][0]["rule"]
    assert "2000000" in rule and "720000" in rule, rule  # 2 cells x 1000 x 1000 s vs the budget


def test_batch_with_campaigns_and_cancel(svc):
    from tests.service._api_support import study

    r = svc.client.post("/v1/batches", json={"requests": [
        {"kind": "seakeeping_campaign", "request": campaign()},
        {"kind": "squat_study", "request": study()}]}, headers=svc.h())
    assert r.status_code == 202, r.text
    kinds = [(j["index"], j["kind"]) for j in r.json()["jobs"]]
    assert kinds == [(0, "seakeeping_campaign"), (1, "squat_study")]
    camp_id = r.json()["jobs"][0]["id"]
    assert {k for _, k, _ in svc.dispatch.enqueued} == {"seakeeping_campaign", "squat_study"}
    batch = svc.client.get(r.headers["location"], headers=svc.h()).json()
    assert batch["counts"] == {"queued": 2}
    cancelled = svc.client.post(f"/v1/jobs/{camp_id}/cancel", headers=svc.h())
    assert cancelled.status_code == 200 and cancelled.json()["status"] == "cancelled"
    assert svc.client.get(f"{PATH}/{camp_id}", headers=svc.h()).json()["status"] == "cancelled"
    # a bad campaign in a batch: 422 with the item's field, nothing created
    with session_scope(svc.settings) as s:
        before = s.scalar(select(func.count()).select_from(Job))
    bad = svc.client.post("/v1/batches", json={"requests": [
        {"kind": "squat_study", "request": study()},
        {"kind": "seakeeping_campaign", "request": campaign(seed=-1)}]}, headers=svc.h())
    assert_problem(bad, 422, "requests.1.request.seed")
    with session_scope(svc.settings) as s:
        assert s.scalar(select(func.count()).select_from(Job)) == before


def _finish(svc, job_id: str, cells: list[tuple[float, float, float, float]]) -> None:
    """Mark the job succeeded with the given cells, as the aggregator would (no worker here)."""
    with session_scope(svc.settings) as s:
        for i, (kg, hs, tz, h) in enumerate(cells):
            s.add(CampaignCell(job_id=job_id, cell_index=i, kg_m=kg, hs_m=hs, tz_s=tz, heading_deg=h,
                               summary={"zr_extreme_m": 0.1 * i, "n_realisations": 2}))
        s.execute(update(Job).where(Job.id == job_id).values(
            status="succeeded", result={"n_cells": len(cells), "limits": {"lines": [{"hs_limit_m": 3.5}]}}))


def test_cells_filters_keyset_pages_and_limits(svc):
    job_id = post(svc, campaign()).json()["id"]
    grid = [(kg, hs, 6.0, h) for kg in (2.24, 3.04) for hs in (2.0, 3.0, 4.0) for h in (0.0, 90.0, 180.0)]
    _finish(svc, job_id, grid)
    url = f"{PATH}/{job_id}/cells"
    page = svc.client.get(url, params={"page_size": 4}, headers=svc.h()).json()
    seen = [c["index"] for c in page["items"]]
    while page["next_page_token"]:
        page = svc.client.get(url, params={"page_size": 4, "page_token": page["next_page_token"]},
                              headers=svc.h()).json()
        seen += [c["index"] for c in page["items"]]
    assert seen == list(range(len(grid)))
    first = svc.client.get(url, params={"page_size": 1}, headers=svc.h()).json()["items"][0]
    assert first == {"index": 0, "kg_m": 2.24, "hs_m": 2.0, "tz_s": 6.0, "heading_deg": 0.0,
                     "zr_extreme_m": 0.0, "n_realisations": 2,
                     # declared in the cell schema: null when the stored summary has none
                     "vm_m3": None, "deck_capacity_m3": None, "vm_exceeds_deck_capacity": None,
                     "vm_capacity_bound": None, "vm_fitted_m3": None, "vm_ml_m3": None, "zr_apparent_extreme_m": None}
    sel = svc.client.get(url, params={"kg_m": 3.04, "heading_deg": 90}, headers=svc.h()).json()
    assert [(c["kg_m"], c["hs_m"], c["heading_deg"]) for c in sel["items"]] == [(3.04, h, 90.0) for h in (2, 3, 4)]
    assert svc.client.get(url, params={"hs_m": 5}, headers=svc.h()).json()["items"] == []
    assert_problem(svc.client.get(url, params={"page_token": "garbage!"}, headers=svc.h()), 422, "page_token")
    assert_problem(svc.client.get(url, params={"page_size": 1000}, headers=svc.h()), 422, "page_size")
    assert_problem(svc.client.get(url, params={"kg_m": "heavy"}, headers=svc.h()), 422, "kg_m")
    assert svc.client.get(f"{PATH}/{job_id}/limits", headers=svc.h()).json() == {"lines": [{"hs_limit_m": 3.5}]}
    job = svc.client.get(f"{PATH}/{job_id}", headers=svc.h()).json()
    assert job["result"]["n_cells"] == len(grid)


def test_openapi_declares_the_campaign_routes(svc):
    spec = svc.client.get("/openapi.json").json()
    paths = spec["paths"]
    post_op = paths[PATH]["post"]
    assert "requestBody" in post_op and set(post_op["responses"]) >= {"202", "401", "422"}
    assert "501" not in post_op["responses"]
    for sub, codes in (("/{job_id}/cells", {"401", "404", "409", "422"}), ("/{job_id}/limits", {"401", "404", "409"})):
        op = paths[PATH + sub]["get"]
        assert set(op["responses"]) >= codes | {"200"}
        assert "application/problem+json" in op["responses"]["404"]["content"]


def test_a_squat_study_is_not_a_campaign(svc):
    from tests.service._api_support import study

    job_id = svc.client.post("/v1/squat-studies", json=study(), headers=svc.h()).json()["id"]
    assert_problem(svc.client.get(f"{PATH}/{job_id}", headers=svc.h()), 404)
    assert_problem(svc.client.get(f"{PATH}/{job_id}/cells", headers=svc.h()), 404)
    assert svc.client.get(PATH, headers=svc.h()).json() == {"items": [], "next_page_token": None}


def test_idempotency_key_replays_the_first_answer(svc):
    first = post(svc, campaign(), **{"Idempotency-Key": "camp-1"})
    again = post(svc, campaign(), **{"Idempotency-Key": "camp-1"})
    assert first.status_code == again.status_code == 202
    assert again.json() == first.json() and again.headers["location"] == first.headers["location"]
    assert again.headers.get("idempotent-replayed") == "true"
    assert len(svc.dispatch.enqueued) == 1
    assert_problem(post(svc, campaign(seed=9), **{"Idempotency-Key": "camp-1"}), 422, "Idempotency-Key")
