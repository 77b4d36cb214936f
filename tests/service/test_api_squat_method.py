"""The squat method over the API: ``method`` (double_body | free_surface | lifting), the
``free_surface`` grid and ``drift_deg`` validated at the edge (schema bounds, then the solvers'
own cheap refusals as 422s naming the field), the job's time limit, and one small free-surface
and one small lifting study through the API and the worker body to the result."""
from __future__ import annotations

import pytest

from app.core import jobs, vessels
from app.core.settings import Settings
from app.schemas.squat import SquatStudyRequest
from tests.service import _api_support
from tests.service._api_support import assert_problem, study

#: the smallest grid the brief's tests use: seconds per offset on the coarse mesh
SMALL_GRID = {"cells_per_lpp": 40, "cells_per_beam": 6, "truncation_lpp": 3}
#: the 24.6 m fishing vessel in a 30 m x 3.5 m canal (h/T 1.3, blockage 0.15): F_nh 0.17 at the study's 1 m/s
#: (the catalogue's KCS model cannot be used: its mesh ends at the waterline, so it cannot sink)
CANAL_STUDY = {"vessel": "fishing-24", "canal": {"width_m": 30.0, "depth_m": 3.5}, "offsets_m": [0.0, 5.0],
               "mesh": "coarse", "method": "free_surface", "free_surface": SMALL_GRID}


@pytest.fixture
def real_solver(monkeypatch, hull_data_dir):
    """The real catalogue and the squat solver's input checks (the shared fixture turns them off)."""
    monkeypatch.setattr(vessels, "catalogue_names", _api_support.REAL_CATALOGUE_NAMES)
    monkeypatch.setattr(vessels, "squat_solver_checks", _api_support.REAL_SOLVER_CHECKS)


def post(service, body):
    return service.client.post("/v1/squat-studies", json=body, headers=service.h())


@pytest.mark.parametrize(
    "over, field",
    [
        ({"method": "dawson"}, "method"),
        ({"method": None}, "method"),
        ({"method": "free_surface", "free_surface": {"cells": 40}}, "free_surface.cells"),
        ({"method": "free_surface", "free_surface": {"cells_per_lpp": 10}}, "free_surface.cells_per_lpp"),
        ({"method": "free_surface", "free_surface": {"cells_per_lpp": 40.5}}, "free_surface.cells_per_lpp"),
        ({"method": "free_surface", "free_surface": {"cells_per_beam": 81}}, "free_surface.cells_per_beam"),
        ({"method": "free_surface", "free_surface": {"truncation_lpp": "3"}}, "free_surface.truncation_lpp"),
        ({"method": "free_surface", "free_surface": {"truncation_lpp": 0.5}}, "free_surface.truncation_lpp"),
        ({"method": "free_surface", "free_surface": [40, 6, 3]}, "free_surface"),
        ({"free_surface": SMALL_GRID}, "free_surface"),  # the grid of a double-body study
        ({"drift_deg": 5.0}, "drift_deg"),  # a drift angle with the double body
        ({"method": "free_surface", "drift_deg": -1}, "drift_deg"),
        ({"method": "lifting", "drift_deg": 12.5}, "drift_deg"),  # beyond the lifting model's range
        ({"method": "lifting", "drift_deg": -13}, "drift_deg"),
        ({"method": "lifting", "drift_deg": "5"}, "drift_deg"),
        ({"method": "lifting", "drift_deg": True}, "drift_deg"),
        ({"method": "lifting", "drift_deg": None}, "drift_deg"),
        ({"method": "lifting", "free_surface": SMALL_GRID}, "free_surface"),
    ],
)
def test_bad_method_or_grid_is_422_naming_the_field(service, over, field):
    body = assert_problem(post(service, study(**over)), 422, field)
    assert body["type"] == "/problems/validation-error"
    batch = {"requests": [{"kind": "squat_study", "request": study()},
                          {"kind": "squat_study", "request": study(**over)}]}
    assert_problem(service.client.post("/v1/batches", json=batch, headers=service.h()), 422,
                   f"requests.1.request.{field}")
    assert service.dispatch.enqueued == []


def test_method_is_stored_with_the_request_and_defaults_to_double_body(service):
    r = post(service, study())
    assert r.status_code == 202, r.text
    got = service.client.get(r.headers["location"], headers=service.h()).json()
    assert got["request"]["method"] == "double_body" and got["request"]["free_surface"] is None
    r = post(service, study(method="free_surface", free_surface={"cells_per_lpp": 60}))
    assert r.status_code == 202, r.text
    got = service.client.get(r.headers["location"], headers=service.h()).json()
    assert got["request"]["method"] == "free_surface"
    # the grid with the solver's defaults filled in: what the worker passes on
    assert got["request"]["free_surface"] == {"cells_per_lpp": 60, "cells_per_beam": 12, "truncation_lpp": 4.0}
    batch = {"requests": [{"kind": "squat_study", "request": study(method="free_surface")}]}
    r = service.client.post("/v1/batches", json=batch, headers=service.h())
    assert r.status_code == 202, r.text
    job = service.client.get(f"/v1/squat-studies/{r.json()['jobs'][0]['id']}", headers=service.h()).json()
    assert job["request"]["method"] == "free_surface"


def test_drift_is_stored_with_the_request(service):
    got = service.client.get(post(service, study()).headers["location"], headers=service.h()).json()
    assert got["request"]["drift_deg"] == 0.0
    for drift in (-12, 0, 7.5, 12.0):
        r = post(service, study(method="lifting", drift_deg=drift))
        assert r.status_code == 202, r.text
        got = service.client.get(r.headers["location"], headers=service.h()).json()
        assert got["request"]["method"] == "lifting" and got["request"]["drift_deg"] == drift
    # a zero drift is the default of every method, so stating it is accepted with the others
    assert post(service, study(method="double_body", drift_deg=0)).status_code == 202


def test_lifting_time_limit_counts_the_wake():
    s = Settings()
    for mesh in ("coarse", "medium"):
        db = SquatStudyRequest.model_validate(study(mesh=mesh))
        lift = SquatStudyRequest.model_validate(study(mesh=mesh, method="lifting", drift_deg=5))
        assert jobs.squat_offset_work(lift) == jobs.LIFTING_WORK * jobs.squat_offset_work(db)
        assert jobs.squat_time_limit_s(lift, s) > jobs.squat_time_limit_s(db, s)
    # the measured cost of a lifting study, 2.25-2.42 x the double body's (docs/performance.md), is covered
    assert jobs.LIFTING_WORK >= 2.42


def test_free_surface_time_limit_covers_the_feedback_and_the_speed_search():
    s = Settings()
    db = SquatStudyRequest.model_validate(study(offsets_m=[0.0, 50.0]))
    fs = SquatStudyRequest.model_validate(study(offsets_m=[0.0, 50.0], method="free_surface"))
    fine = SquatStudyRequest.model_validate(study(offsets_m=[0.0, 50.0], method="free_surface",
                                                  free_surface={"cells_per_lpp": 400, "cells_per_beam": 48}))
    no_ukc = SquatStudyRequest.model_validate(study(offsets_m=[0.0, 50.0], method="free_surface",
                                                    required_ukc_m=None))
    t_db, t_fs, t_fine, t_no_ukc = (jobs.squat_time_limit_s(b, s) for b in (db, fs, fine, no_ukc))
    assert t_fs > t_db and t_fine > t_fs and t_no_ukc < t_fs
    assert t_fine <= jobs.MAX_TIME_LIMIT_S


@pytest.mark.parametrize(
    "over, field, words",
    [
        # in open water the patch must reach 2 L / beta = 2.03 L at F_nh 0.17
        ({"canal": {"width_m": "inf", "depth_m": 3.5}, "free_surface": {**SMALL_GRID, "truncation_lpp": 2}},
         "free_surface.truncation_lpp", "ship lengths"),
        ({"canal": {"width_m": "inf", "depth_m": "inf"}}, "canal.depth_m", "finite depth"),
        # 1 m/s is above the limit in an 8 m x 2.8 m canal (blockage 0.74)
        ({"canal": {"width_m": 8.0, "depth_m": 2.8}, "offsets_m": [0.0]}, "speed_m_s", "limit"),
    ],
)
def test_free_surface_solver_refusals_are_422_before_queueing(service, real_solver, over, field, words):
    body = assert_problem(post(service, {**CANAL_STUDY, **over}), 422, field)
    assert words in " ".join(e["rule"] for e in body["errors"])
    assert service.dispatch.enqueued == []


@pytest.mark.parametrize(
    "over, field, words",
    [
        # fishing-24 in 30 m x 3.5 m: the free-surface limit is 2.921 m/s
        ({"speeds_m_s": [2.0, 3.0]}, "speeds_m_s.1", "2.921 m/s"),
        ({"speeds_m_s": [1.0] * 11}, "speeds_m_s", "at most 10 speeds with method free_surface"),
        # the double body: below F_nh 0.7 (4.10 m/s) but above the section's speed limit (2.921 m/s)
        ({"method": "double_body", "free_surface": None, "speeds_m_s": [1.0, 2.0, 3.5]}, "speeds_m_s.2",
         "speed limit (speed_limit_m_s) 2.921 m/s"),
    ],
)
def test_speeds_at_or_above_the_limit_or_too_many_are_422_before_queueing(service, real_solver, over, field,
                                                                          words):
    body = assert_problem(post(service, {**CANAL_STUDY, **over}), 422, field)
    assert words in " ".join(e["rule"] for e in body["errors"])
    assert service.dispatch.enqueued == []


def test_free_surface_time_limit_counts_each_speed():
    s = Settings()
    base = SquatStudyRequest.model_validate(CANAL_STUDY)
    more = SquatStudyRequest.model_validate({**CANAL_STUDY, "speeds_m_s": [1.5, 2.0, 2.5]})
    assert jobs.squat_offset_work(more) == pytest.approx(4 * jobs.squat_offset_work(base))
    assert jobs.squat_time_limit_s(more, s) > jobs.squat_time_limit_s(base, s)
    db = {**CANAL_STUDY, "method": "double_body", "free_surface": None}
    assert jobs.squat_offset_work(SquatStudyRequest.model_validate({**db, "speeds_m_s": [1.5, 2.0]})) == \
        jobs.squat_offset_work(SquatStudyRequest.model_validate(db))  # scaled, not solved


#: the DTC (a skeg and sternpost to shed the wake from) in the seed canal, 5 deg bow to port
LIFTING_STUDY = {"vessel": "dtc", "canal": {"width_m": 600.0, "depth_m": 19.65}, "offsets_m": [0.0, 150.0],
                 "gm_m": 5.0, "mesh": "coarse", "method": "lifting", "drift_deg": 5.0}
SECTION = {"points_y_z_m": [[-300, 0], [-250, -19.65], [250, -19.65], [300, 0]]}


@pytest.mark.parametrize(
    "over, field, words",
    [
        ({"canal": SECTION}, "canal", "rectangular"),
        # mega-jumbo's flat transom stern without skeg has no trailing edge
        ({"vessel": "mega-jumbo"}, "vessel", "trailing edge"),
        # at 12 deg the DTC's half-width is (355 sin 12 + 51 cos 12)/2 = 62 m: 250 m off the centre line it
        # reaches the wall at 300 m, which the upright hull (half-beam 25.5 m) does not
        ({"drift_deg": 12.0, "offsets_m": [0.0, 250.0]}, "offsets_m.1", "drift"),
    ],
)
def test_lifting_refusals_are_422_before_queueing(service, real_solver, over, field, words):
    body = assert_problem(post(service, {**LIFTING_STUDY, **over}), 422, field)
    assert words in " ".join(e["rule"] for e in body["errors"])
    assert service.dispatch.enqueued == []
    # the same request is the double body's to take (no drift, which only the lifting method has)
    assert post(service, {**LIFTING_STUDY, **over, "method": "double_body", "drift_deg": 0}).status_code == 202


@pytest.mark.timeout(600)
def test_lifting_study_through_the_api_and_the_worker(service, real_solver):
    """Submit over the API, run the stored job with the worker's body: the result is the solver's
    own lifting study at the requested drift, with the lifting keys beside the double body's."""
    from solvers.squat import run_squat_study
    from workers import squat
    from workers.config import WorkerSettings
    from workers.runner import run_job

    body = {**LIFTING_STUDY, "required_ukc_m": 1.0}
    r = post(service, body)
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    assert service.dispatch.enqueued[0][2] == jobs.squat_time_limit_s(SquatStudyRequest.model_validate(body),
                                                                      service.settings)
    assert run_job(job_id, squat.run, settings=WorkerSettings(home=service.settings.home)) == "succeeded"
    res = service.client.get(f"/v1/squat-studies/{job_id}", headers=service.h()).json()["result"]
    assert res["method"] == "lifting" and res["drift_deg"] == 5.0
    assert res["n_wake_panels"] > 0 and res["n_wake_strips"] > 0 and res["wake_length_m"] > 0
    direct = run_squat_study("dtc", LIFTING_STUDY["canal"], LIFTING_STUDY["offsets_m"], gm_m=5.0,
                             required_ukc_m=1.0, mesh="coarse", method="lifting", drift_deg=5.0)
    lifting_keys = ("drift_deg", "Y_prime", "N_prime", "wake_jump_max_m2_s", "F2_cross_flow_N", "F6_cross_flow_Nm",
                    "Y_prime_cross_flow", "N_prime_cross_flow", "F2_total_N", "F6_total_Nm", "Y_prime_total",
                    "N_prime_total")
    assert len(res["offsets"]) == 2
    for got, want in zip(res["offsets"], direct["results"], strict=True):
        assert got["method"] == "lifting" and got["drift_deg"] == 5.0
        assert set(want) <= set(got)
        for k in (*lifting_keys, "F2_N", "F6_Nm", "sinkage_m", "allowable_speed_m_s"):
            assert got[k] == pytest.approx(want[k], rel=1e-9, abs=1e-12), k
        # at 5 deg the cross flow is not zero (a lost drift would give a drift-free study)
        assert got["F2_cross_flow_N"] != 0 and got["wake_jump_max_m2_s"] > 0
        assert got["F2_total_N"] == pytest.approx(got["F2_N"] + got["F2_cross_flow_N"])
    # no panels are stored for a lifting study: no pressure figure
    fig = service.client.get(f"/v1/squat-studies/{job_id}/plots/pressure.svg", headers=service.h())
    assert fig.status_code == 409, fig.text


def test_same_canal_accepted_for_the_double_body(service, real_solver):
    """The open-water truncation refusal above is the free-surface method's: the double body takes it."""
    body = {**CANAL_STUDY, "canal": {"width_m": "inf", "depth_m": 3.5}, "method": "double_body"}
    del body["free_surface"]
    assert post(service, body).status_code == 202


@pytest.mark.timeout(600)
def test_free_surface_study_through_the_api_and_the_worker(service, real_solver):
    """Submit over the API, run the stored job with the worker's body, read the result and its
    elevation figure back over the API."""
    from workers import squat
    from workers.config import WorkerSettings
    from workers.runner import run_job

    r = post(service, {**CANAL_STUDY, "required_ukc_m": 0.5})
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    assert service.dispatch.enqueued[0][2] > jobs.squat_time_limit_s(
        SquatStudyRequest.model_validate({**CANAL_STUDY, "method": "double_body", "free_surface": None}),
        service.settings)
    assert run_job(job_id, squat.run, settings=WorkerSettings(home=service.settings.home)) == "succeeded"
    job = service.client.get(f"/v1/squat-studies/{job_id}", headers=service.h()).json()
    res = job["result"]
    assert res["method"] == "free_surface" and res["free_surface"] == SMALL_GRID
    assert 1.0 < res["speed_limit_m_s"] < res["critical_speed_m_s"]
    assert len(res["offsets"]) == 2
    for o in res["offsets"]:
        assert o["method"] == "free_surface" and o["shallow_water_factor"] == 1.0
        assert o["feedback_iterations"] >= 1 and o["sinkage_m"] > 0
        assert 0 < o["allowable_speed_m_s"] <= res["speed_limit_m_s"]
        assert o["allowable_speed_tolerance_m_s"] > 0
        e = o["free_surface_elevation"]
        assert len(e["x_m"]) == len(e["port_m"]) == len(e["starboard_m"]) > 10
        assert min(e["port_m"]) < 0  # the water level drops beside the hull
        assert any(z is None for z in e["midship_m"]) and len(e["midship_m"]) == len(e["midship_y_m"])
    # off the centre line (to port) the level drops more on the port side, towards the near wall
    near = res["offsets"][1]["free_surface_elevation"]
    assert min(near["port_m"]) < min(near["starboard_m"])
    for fmt, magic in (("svg", b"<svg"), ("png", b"\x89PNG")):
        fig = service.client.get(f"/v1/squat-studies/{job_id}/plots/free-surface.{fmt}?offset_m=5",
                                 headers=service.h())
        assert fig.status_code == 200, fig.text
        assert magic in fig.content[:500]


def test_the_edges_name_the_solvers_methods_and_grid():
    """The schema's and the CLI's copies (kept so that neither imports the numerics) match the solver."""
    from typing import get_args

    from app.cli.squat import METHODS as CLI_METHODS
    from app.schemas.squat import FreeSurfaceGrid, SquatMethod
    from solvers.squat.shallow_water import ShallowWaterGrid
    from solvers.squat.study import METHODS

    assert get_args(SquatMethod) == METHODS == CLI_METHODS
    assert FreeSurfaceGrid().model_dump() == ShallowWaterGrid().to_dict()
    from app.schemas.squat import MAX_DRIFT_DEG as SCHEMA_MAX_DRIFT_DEG
    from solvers.squat.lifting import MAX_DRIFT_DEG

    assert SCHEMA_MAX_DRIFT_DEG == MAX_DRIFT_DEG
    field = SquatStudyRequest.model_fields["drift_deg"]
    assert [m.ge for m in field.metadata if hasattr(m, "ge")] == [-MAX_DRIFT_DEG]
    assert [m.le for m in field.metadata if hasattr(m, "le")] == [MAX_DRIFT_DEG]


def test_the_free_surface_work_unit_is_the_default_grid():
    """``DEFAULT_GRID_CELLS`` (the core's unit of free-surface work) is the schema's default grid."""
    from app.core.jobs import DEFAULT_GRID_CELLS
    from app.schemas.squat import FreeSurfaceGrid

    grid = FreeSurfaceGrid()
    assert grid.cells_per_lpp * grid.cells_per_beam == DEFAULT_GRID_CELLS
