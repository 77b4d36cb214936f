"""The free-surface elevation figure of a ``method: free_surface`` squat study (data apart from the
drawing, units, offset choice), the double body's figures refusing a free-surface result, and
the ``.../plots/free-surface.<svg|png>`` route."""
from __future__ import annotations

import pytest
from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import Job, SquatOffsetResult, utcnow
from app.plots import render
from app.plots.figure import PlotUnavailable
from app.plots.squat import (
    allowable_speed_data,
    free_surface_data,
    free_surface_figure,
    side_force_data,
    sinkage_offset_data,
    sinkage_speed_data,
)
from solvers.errors import InputError
from tests.plots._study import free_surface_study
from tests.plots._study import study as double_body_study
from tests.service._api_support import assert_problem, study

OFFSETS = [150.0, 0.0, 75.0]


def test_elevation_data_along_both_sides_and_across_midship():
    result, request = free_surface_study(OFFSETS)
    data = free_surface_data(result, request, offset_m=75.0)
    along, across = data.panels
    row = next(r for r in result["offsets"] if r["offset_m"] == 75.0)["free_surface_elevation"]
    port, stbd = along.series
    assert along.y_unit == "m" and port.x == tuple(row["x_m"])
    assert port.y == tuple(row["port_m"]) and stbd.y == tuple(row["starboard_m"])
    (section,) = across.series
    assert section.x == tuple(row["midship_y_m"]) and section.y == tuple(row["midship_m"])
    assert None in section.y  # the hull's gap stays a gap
    assert "75" in data.title and any("speed 1 m/s" in n for n in data.notes)
    # default: the first submitted offset; a model-scale drop in millimetres
    small, req = free_surface_study(OFFSETS, drop_m=0.004)
    data = free_surface_data(small, req)
    assert "150" in data.title and data.panels[0].y_unit == "mm"
    first = next(r for r in small["offsets"] if r["offset_m"] == 150.0)["free_surface_elevation"]
    assert data.panels[0].series[0].y == pytest.approx(tuple(1e3 * z for z in first["port_m"]))
    with pytest.raises(InputError) as exc:
        free_surface_data(result, request, offset_m=10.0)
    assert exc.value.field == "offset_m"
    assert b"<svg" in render(free_surface_figure(result, request), "svg")[:500]


def test_double_body_study_has_no_elevation_and_free_surface_no_linear_figures():
    with pytest.raises(PlotUnavailable, match="double_body"):
        free_surface_data(*double_body_study(OFFSETS))
    result, request = free_surface_study(OFFSETS)
    for make in (sinkage_speed_data, sinkage_offset_data, side_force_data):
        with pytest.raises(PlotUnavailable, match="own speed"):
            make(result, request)
    labels = [s.label for s in allowable_speed_data(result, request).series()]
    assert any("solved at each speed" in label for label in labels)
    assert any(label.startswith("speed limit (7.50 m/s") for label in labels)
    assert not any("F_nh = 0.7" in label for label in labels)


def stored_study(service, result: dict, request_over: dict) -> str:
    r = service.client.post("/v1/squat-studies", json=study(offsets_m=OFFSETS, **request_over), headers=service.h())
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    result = dict(result)
    with session_scope(service.settings) as s:
        for i, row in enumerate(result.pop("offsets")):
            s.add(SquatOffsetResult(job_id=job_id, offset_index=i, offset_m=row["offset_m"], payload=row))
        s.execute(update(Job).where(Job.id == job_id).values(
            status="succeeded", progress_done=len(OFFSETS), started_at=utcnow(), finished_at=utcnow(), result=result))
    return job_id


def test_free_surface_route(service):
    fs = stored_study(service, free_surface_study(OFFSETS)[0], {"method": "free_surface"})
    base = f"/v1/squat-studies/{fs}/plots/free-surface"
    r = service.client.get(f"{base}.svg?offset_m=0", headers=service.h())
    assert r.status_code == 200 and r.headers["content-type"] == "image/svg+xml"
    r = service.client.get(f"{base}.png", headers=service.h())
    assert r.status_code == 200 and r.content[:4] == b"\x89PNG"
    assert_problem(service.client.get(f"{base}.svg?offset_m=10", headers=service.h()), 422, "offset_m")
    assert_problem(service.client.get(f"{base}.svg", headers=service.h("beta")), 404)
    body = assert_problem(service.client.get(f"/v1/squat-studies/{fs}/plots/sinkage-speed.svg", headers=service.h()),
                          409)
    assert body["type"] == "/problems/plot-unavailable"
    db = stored_study(service, double_body_study(OFFSETS)[0], {})
    body = assert_problem(service.client.get(f"/v1/squat-studies/{db}/plots/free-surface.svg", headers=service.h()),
                          409)
    assert body["type"] == "/problems/plot-unavailable"
    paths = service.client.get("/openapi.json").json()["paths"]
    assert "/v1/squat-studies/{job_id}/plots/free-surface.svg" in paths
