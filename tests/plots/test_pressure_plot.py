"""The hull pressure figure of a squat study (Figs 6-9): data (views, values, colour range,
refusals) and its route. Panels are the MEGA JUMBO's coarse wetted mesh; Cp is a chosen field
(the figure only rearranges it), so every drawn value can be checked against it."""
from __future__ import annotations

import functools

import numpy as np
import pytest

from app.core.db import session_scope
from app.core.models import PlotDatum
from app.plots.figure import PlotUnavailable
from app.plots.squat import CP_PERCENTILES, FAIRWAY, pressure_data
from solvers.errors import InputError
from tests.plots._study import study as synthetic_study
from tests.plots.test_plot_endpoints import OFFSETS, succeeded_study
from tests.service._api_support import assert_problem


@functools.lru_cache(maxsize=1)
def _rows():
    from solvers.squat.study import _vessel
    from workers.plot_data import squat_panel_rows, wetted_panels

    wet = wetted_panels(_vessel("mega-jumbo"), "coarse")
    cps = [{"cp": (y / 1000.0 - wet.centers[:, 0] / 364.9).tolist()} for y in OFFSETS]
    return squat_panel_rows(wet, OFFSETS, cps), wet


@pytest.fixture
def rows(hull_data_dir):
    """({name: payload} as workers.squat stores them, the mesh), Cp_i = offset / 1000 - x_i / Lpp."""
    return _rows()


def cp_rows(rows):
    return {i: rows[f"squat-cp/{i}"] for i in range(len(OFFSETS))}


def test_every_panel_drawn_once_in_the_view_it_faces_with_its_own_cp(rows):
    stored, wet = rows
    result, request = synthetic_study(OFFSETS)
    data = pressure_data(result, request, stored["squat-panels"], cp_rows(stored), offset_m=75.0)
    assert len(data.panels) == 3 and "offset 75 m" in data.title
    want = np.round(75.0 / 1000.0 - wet.centers[:, 0] / 364.9, 4)
    n = wet.normals
    facing = [n[:, 1] >= np.maximum(-n[:, 1], -n[:, 2]), -n[:, 1] > np.maximum(n[:, 1], -n[:, 2]),
              -n[:, 2] > np.maximum(n[:, 1], -n[:, 1])]
    drawn = 0
    for panel, mask in zip(data.panels, facing, strict=True):
        p = panel.patches
        drawn += len(p.values)
        assert sorted(p.values) == pytest.approx(sorted(want[mask]))
        assert p.source == FAIRWAY and p.value_label.startswith("pressure coefficient Cp")
        assert panel.x_axis == "x (+ forward) [m]"
        assert p.vmin == pytest.approx(np.percentile(want, CP_PERCENTILES[0]))
        assert p.vmax == pytest.approx(np.percentile(want, CP_PERCENTILES[1]))
    assert drawn == wet.n_panels
    assert data.panels[2].y_axis == "y (+ port) [m]" and data.panels[0].y_axis == "z (water frame, + up) [m]"
    # a bottom panel's polygon is its corners' (x, y)
    bottom = data.panels[2].patches.polygons[0]
    assert all(len(c) == 2 for c in bottom) and len(bottom) == 4


def test_offset_choice_and_refusals(rows):
    stored, _ = rows
    result, request = synthetic_study(OFFSETS)
    first = pressure_data(result, request, stored["squat-panels"], cp_rows(stored))
    assert f"offset {OFFSETS[0]:g} m" in first.title  # default: the first submitted
    with pytest.raises(InputError) as e:
        pressure_data(result, request, stored["squat-panels"], cp_rows(stored), offset_m=10.0)
    assert e.value.field == "offset_m" and "150, 0, 75" in e.value.rule
    with pytest.raises(PlotUnavailable):
        pressure_data(result, request, None, {})
    short = {0: {"offset_m": 150.0, "cp": [0.1, 0.2]}}
    with pytest.raises(PlotUnavailable, match="2 stored Cp values"):
        pressure_data(result, request, stored["squat-panels"], short)


def test_pressure_route(service, rows):
    stored, _ = rows
    job_id, _ = succeeded_study(service)
    base = f"/v1/squat-studies/{job_id}/plots"
    body = assert_problem(service.client.get(f"{base}/pressure.svg", headers=service.h()), 409)
    assert body["type"] == "/problems/plot-unavailable"  # no panels stored (an older worker)
    with session_scope(service.settings) as s:
        for name, payload in stored.items():
            s.add(PlotDatum(job_id=job_id, name=name, payload=payload))
    r = service.client.get(f"{base}/pressure.svg", headers=service.h())
    assert r.status_code == 200 and r.headers["content-type"] == "image/svg+xml", r.text
    r = service.client.get(f"{base}/pressure.png?offset_m=75", headers=service.h())
    assert r.status_code == 200 and r.content[:4] == b"\x89PNG"
    assert_problem(service.client.get(f"{base}/pressure.png?offset_m=10", headers=service.h()), 422, "offset_m")
    assert_problem(service.client.get(f"{base}/pressure.png?offset_m=wide", headers=service.h()), 422, "offset_m")
    assert_problem(service.client.get(f"{base}/pressure.svg", headers=service.h("beta")), 404)
    assert_problem(service.client.get(f"{base}/pressure.svg"), 401)
    paths = service.client.get("/openapi.json").json()["paths"]
    for fmt, media in (("svg", "image/svg+xml"), ("png", "image/png")):
        op = paths[f"/v1/squat-studies/{{job_id}}/plots/pressure.{fmt}"]["get"]
        assert media in op["responses"]["200"]["content"] and "offset_m" in [p["name"] for p in op["parameters"]]
