"""Figure and download routes of a squat study (TestClient, no worker): content types, tenancy,
409 before success, 409/422 for figures the result cannot give, CSV/JSON content, OpenAPI."""
from __future__ import annotations

import csv
import io
import json

import pytest
from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import Job, SquatOffsetResult, utcnow
from tests.plots._study import study as synthetic_study
from tests.service._api_support import assert_problem, study

OFFSETS = [150.0, 0.0, 75.0]


def succeeded_study(service, required_ukc_m: float | None = 1.0) -> tuple[str, dict]:
    """Submit through the API, then store a result as the worker would."""
    over = {"offsets_m": OFFSETS}
    if required_ukc_m is None:
        over["required_ukc_m"] = None
    r = service.client.post("/v1/squat-studies", json=study(**over), headers=service.h())
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    result, _ = synthetic_study(OFFSETS, required_ukc_m)
    with session_scope(service.settings) as s:
        for i, row in enumerate(result.pop("offsets")):
            s.add(SquatOffsetResult(job_id=job_id, offset_index=i, offset_m=row["offset_m"], payload=row))
        s.execute(update(Job).where(Job.id == job_id).values(
            status="succeeded", progress_done=len(OFFSETS), started_at=utcnow(), finished_at=utcnow(), result=result))
    return job_id, result


@pytest.mark.parametrize("name", ["allowable-speed", "sinkage-speed", "sinkage-offset", "side-force"])
def test_every_figure_as_svg(service, name):
    job_id, _ = succeeded_study(service)
    r = service.client.get(f"/v1/squat-studies/{job_id}/plots/{name}.svg", headers=service.h())
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == "image/svg+xml"
    assert b"<svg" in r.content[:500] and r.content.rstrip().endswith(b"</svg>")


def test_png_and_query_parameters(service):
    job_id, _ = succeeded_study(service)
    base = f"/v1/squat-studies/{job_id}/plots"
    r = service.client.get(f"{base}/side-force.png?speed_m_s=4.5", headers=service.h())
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == "image/png" and r.content[:4] == b"\x89PNG"
    r = service.client.get(f"{base}/sinkage-speed.png?quantity=deepest", headers=service.h())
    assert r.status_code == 200 and r.content[:4] == b"\x89PNG"
    assert_problem(service.client.get(f"{base}/sinkage-speed.png?quantity=bow", headers=service.h()), 422, "quantity")
    # at or above the model's F_nh = 0.7 (9.72 m/s in 19.65 m): the solver's rule, on the query field
    assert_problem(service.client.get(f"{base}/sinkage-offset.svg?speed_m_s=12", headers=service.h()), 422, "speed_m_s")
    assert_problem(service.client.get(f"{base}/sinkage-offset.svg?speed_m_s=0", headers=service.h()), 422, "speed_m_s")
    assert_problem(service.client.get(f"{base}/side-force.gif", headers=service.h()), 404)


def test_tenancy_auth_and_not_ready(service):
    job_id, _ = succeeded_study(service)
    for path in ("plots/allowable-speed.svg", "plots/side-force.png", "result.csv", "result.json"):
        url = f"/v1/squat-studies/{job_id}/{path}"
        assert_problem(service.client.get(url, headers=service.h("beta")), 404)
        assert_problem(service.client.get(url), 401)
    assert_problem(service.client.get("/v1/squat-studies/nope/result.csv", headers=service.h()), 404)
    queued = service.client.post("/v1/squat-studies", json=study(), headers=service.h()).json()["id"]
    for path in ("plots/allowable-speed.svg", "result.csv", "result.json"):
        body = assert_problem(service.client.get(f"/v1/squat-studies/{queued}/{path}", headers=service.h()), 409)
        assert body["type"] == "/problems/study-not-succeeded" and "queued" in body["detail"]


def test_allowable_speed_needs_the_keel_clearance_but_other_figures_do_not(service):
    job_id, _ = succeeded_study(service, required_ukc_m=None)
    base = f"/v1/squat-studies/{job_id}/plots"
    body = assert_problem(service.client.get(f"{base}/allowable-speed.svg", headers=service.h()), 409)
    assert body["type"] == "/problems/plot-unavailable"
    assert service.client.get(f"{base}/sinkage-offset.svg", headers=service.h()).status_code == 200


def test_result_csv_is_one_row_per_offset_with_every_field(service):
    job_id, result = succeeded_study(service)
    r = service.client.get(f"/v1/squat-studies/{job_id}/result.csv", headers=service.h())
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/csv")
    assert f'filename="squat-study-{job_id}.csv"' in r.headers["content-disposition"]
    rows = list(csv.DictReader(io.StringIO(r.text)))
    stored, _ = synthetic_study(OFFSETS, 1.0)
    assert [float(x["offset_m"]) for x in rows] == OFFSETS  # submitted order
    assert list(rows[0])[0] == "offset_m"
    for got, want in zip(rows, stored["offsets"], strict=True):
        assert set(got) == set(want)
        for k, v in want.items():
            if v is None:  # null (e.g. no critical speed in deep water): an empty cell
                assert got[k] == "", k
            else:
                assert (float(got[k]) == v) if isinstance(v, float) else (got[k] == str(v)), k


def test_result_json_is_the_study(service):
    job_id, _ = succeeded_study(service)
    r = service.client.get(f"/v1/squat-studies/{job_id}/result.json", headers=service.h())
    assert r.status_code == 200 and r.headers["content-type"] == "application/json"
    assert "attachment" in r.headers["content-disposition"]
    shown = service.client.get(f"/v1/squat-studies/{job_id}", headers=service.h()).json()
    assert json.loads(r.content) == shown


def test_openapi_lists_the_figures_and_downloads(service):
    spec = service.client.get("/openapi.json").json()
    paths = spec["paths"]
    for name in ("allowable-speed", "sinkage-speed", "sinkage-offset", "side-force"):
        for fmt, media in (("svg", "image/svg+xml"), ("png", "image/png")):
            op = paths[f"/v1/squat-studies/{{job_id}}/plots/{name}.{fmt}"]["get"]
            assert media in op["responses"]["200"]["content"]
            assert "application/problem+json" in op["responses"]["409"]["content"]
    side_force = paths["/v1/squat-studies/{job_id}/plots/side-force.svg"]["get"]
    assert "speed_m_s" in [p["name"] for p in side_force["parameters"]]
    assert "text/csv" in paths["/v1/squat-studies/{job_id}/result.csv"]["get"]["responses"]["200"]["content"]
    assert "/v1/squat-studies/{job_id}/result.json" in paths
    assert "/" not in paths  # the dashboard is not part of the API


def test_dashboard_is_served_without_a_key(service):
    r = service.client.get("/")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert 'src="/dashboard/app.js"' in r.text
    csp = r.headers["content-security-policy"]
    assert "default-src 'self'" in csp and "img-src 'self' blob:" in csp  # nothing from elsewhere
    assert "http" not in r.text.replace('href="/docs"', "")  # no CDN
    for asset, media in (("app.js", "javascript"), ("style.css", "text/css")):
        a = service.client.get(f"/dashboard/{asset}")
        assert a.status_code == 200 and media in a.headers["content-type"]
    assert_problem(service.client.get("/dashboard/missing.js"), 404)
