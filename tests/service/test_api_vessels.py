"""Vessels over the API: uploaded meshes (stored by hash, never by a client path),
hydrostatics in the answer, tenancy, the built-in catalogue."""
from __future__ import annotations

import hashlib
import json

import pytest

from app.core import vessels
from tests.service import _api_support
from tests.service._api_support import assert_problem, study

L, B, D, T = 100.0, 20.0, 10.0, 5.0
BARGE = {"name": "barge", "lpp_m": L, "beam_m": B, "draft_m": T, "depth_m": D,
         "hull": {"units": "m", "x_origin": "midship", "z_origin": "keel"}}


@pytest.fixture
def barge_stl(tmp_path) -> bytes:
    from solvers.hull.analytic import box_barge
    from solvers.hull.formats import write_mesh

    path = write_mesh(box_barge(L, B, D, 10, 4, 4), tmp_path / "barge.stl")
    return path.read_bytes()


@pytest.fixture
def real_solver(monkeypatch):
    """The real catalogue and the squat solver's input checks (the shared fixture turns them off)."""
    monkeypatch.setattr(vessels, "catalogue_names", _api_support.REAL_CATALOGUE_NAMES)
    monkeypatch.setattr(vessels, "squat_solver_checks", _api_support.REAL_SOLVER_CHECKS)


def upload(service, data: bytes, definition=BARGE, filename="barge.stl", org="alpha", headers=None):
    return service.client.post(
        "/v1/vessels",
        data={"definition": json.dumps(definition)},
        files={"mesh": (filename, data, "application/octet-stream")},
        headers={**service.h(org), **(headers or {})},
    )


def test_upload_mesh_answers_hydrostatics_and_stores_by_hash(service, barge_stl):
    r = upload(service, barge_stl)
    assert r.status_code == 201, r.text
    v = r.json()
    assert r.headers["location"] == f"/v1/vessels/{v['id']}"
    h = v["hydrostatics"]
    assert h["displacement_m3"] == pytest.approx(L * B * T, rel=1e-9)
    assert h["waterplane_area_m2"] == pytest.approx(L * B, rel=1e-9)
    assert h["vcb_m"] == pytest.approx(T / 2, rel=1e-9)
    assert h["bm_m"] == pytest.approx(B**2 / (12 * T), rel=1e-9)
    sha = hashlib.sha256(barge_stl).hexdigest()
    assert v["mesh_sha256"] == sha
    assert v["definition"]["hull"]["mesh"] == {"sha256": sha, "ext": ".stl"}
    assert (service.settings.meshes_dir / sha / "mesh.stl").read_bytes() == barge_stl
    assert str(service.settings.home) not in r.text  # no server path leaks out

    got = service.client.get(f"/v1/vessels/{v['id']}", headers=service.h())
    assert got.status_code == 200 and got.json()["hydrostatics"] == h
    assert [x["id"] for x in service.client.get("/v1/vessels?source=organisation",
                                                headers=service.h()).json()["items"]] == [v["id"]]
    # tenancy
    assert_problem(service.client.get(f"/v1/vessels/{v['id']}", headers=service.h("beta")), 404)
    assert service.client.get("/v1/vessels?source=organisation", headers=service.h("beta")).json()["items"] == []


def test_squat_study_on_own_vessel(service, barge_stl, real_solver):
    vid = upload(service, barge_stl).json()["id"]
    r = service.client.post("/v1/squat-studies", json=study(vessel=vid), headers=service.h())
    assert r.status_code == 202, r.text
    job = service.client.get(r.headers["location"], headers=service.h()).json()
    assert job["request"]["vessel"] == vid
    # another organisation may not use it
    assert_problem(service.client.post("/v1/squat-studies", json=study(vessel=vid), headers=service.h("beta")),
                   422, "vessel")


@pytest.mark.parametrize("mesh", ["/etc/passwd", "dtc/DTC-scaled.stl.gz", "../../fairway.db"])
def test_json_definition_may_not_name_a_server_file(service, mesh):
    d = {**BARGE, "hull": {**BARGE["hull"], "mesh": mesh}}
    body = assert_problem(service.client.post("/v1/vessels", json=d, headers=service.h()), 422, "hull.mesh")
    assert "may not name a file" in body["detail"]
    # nor inside the multipart definition
    assert_problem(upload(service, b"solid x\nendsolid x\n", definition=d), 422, "hull.mesh")


def test_bad_uploads(service, barge_stl):
    assert_problem(upload(service, barge_stl, filename="barge.exe"), 422, "mesh")
    assert_problem(upload(service, b"", filename="barge.stl"), 422, "mesh")
    assert_problem(upload(service, b"not an stl at all" * 10, filename="barge.stl"), 422)
    assert_problem(upload(service, barge_stl, definition={**BARGE, "draft_m": 12.0}), 422, "draft_m")
    assert_problem(upload(service, barge_stl, definition={**BARGE, "colour": "red"}), 422, "colour")
    keel = {"method": "ikeda", "bilge_keels": {"length_m": 2 * L, "breadth_m": 0.3}}  # longer than the hull
    assert_problem(upload(service, barge_stl, definition={**BARGE, "roll_damping": keel}), 422,
                   "roll_damping.bilge_keels.length_m")
    assert_problem(upload(service, barge_stl, definition={**BARGE, "roll_damping": {"method": "decay"}}), 422,
                   "roll_damping.alpha_1_per_s")
    keel = {"method": "ikeda", "bilge_keels": {"length_m": 20.0, "breadth_m": 0.3, "x_centre_m": 45.0}}
    assert_problem(upload(service, barge_stl, definition={**BARGE, "roll_damping": keel}), 422,
                   "roll_damping.bilge_keels.x_centre_m")  # runs past the fore perpendicular
    house = {"x_aft_m": -10.0, "x_fore_m": 0.0, "breadth_m": 1.2 * B, "height_m": 3.0}  # wider than the deck
    assert_problem(upload(service, barge_stl, definition={**BARGE, "arrangement": {"deckhouses": [house]}}), 422,
                   "arrangement.deckhouses[0].breadth_m")
    wells = [{"x_aft_m": -50.0, "x_fore_m": 0.0}, {"x_aft_m": -10.0, "x_fore_m": 30.0}]  # overlapping
    assert_problem(upload(service, barge_stl, definition={**BARGE, "arrangement": {"wells": wells}}), 422,
                   "arrangement.wells[1].x_aft_m")
    assert_problem(upload(service, b"x" * (300 * 1024)), 413)
    r = service.client.post("/v1/vessels", data={"definition": "{oops"}, files={"mesh": ("b.stl", barge_stl)},
                            headers=service.h())
    assert_problem(r, 422, "definition")
    r = service.client.post("/v1/vessels", content=b"name=x", headers={**service.h(), "Content-Type": "text/plain"})
    assert_problem(r, 415)
    assert service.client.get("/v1/vessels?source=organisation", headers=service.h()).json()["items"] == []


def test_vessel_upload_idempotent(service, barge_stl):
    h = {"Idempotency-Key": "v-1"}
    a, b = upload(service, barge_stl, headers=h), upload(service, barge_stl, headers=h)
    assert a.status_code == b.status_code == 201 and a.json() == b.json()
    assert len(service.client.get("/v1/vessels?source=organisation", headers=service.h()).json()["items"]) == 1
    assert_problem(upload(service, barge_stl, definition={**BARGE, "name": "other"}, headers=h), 422, "Idempotency-Key")


def test_catalogue_readable_by_every_organisation(service, real_solver, hull_data_dir):
    names = [e["name"] for e in service.client.get("/v1/catalogue/vessels", headers=service.h()).json()["items"]]
    assert "kcs-model" in names
    for org in ("alpha", "beta"):
        r = service.client.get("/v1/catalogue/vessels/kcs-model", headers=service.h(org))
        assert r.status_code == 200, r.text
        v = r.json()
        assert v["source"] == "catalogue" and v["definition"]["lpp_m"] == 4.367
        assert v["hydrostatics"]["draft_m"] == pytest.approx(0.205)
        assert v["hydrostatics"]["displacement_m3"] > 0.3
    assert service.client.get("/v1/vessels/kcs-model", headers=service.h("beta")).json()["name"] == "kcs-model"
    assert_problem(service.client.get("/v1/catalogue/vessels/no-such", headers=service.h()), 404)
    assert service.client.post("/v1/squat-studies", json=study(vessel="kcs-model"),
                               headers=service.h()).status_code == 202


@pytest.mark.parametrize(
    "over, field",
    [
        ({"canal": {"width_m": 600, "depth_m": 4.0}}, "canal.depth_m"),  # shallower than the draught 5 m
        ({"canal": {"width_m": 15, "depth_m": 20}}, "canal.width_m"),  # narrower than the beam 20 m
        ({"offsets_m": [0, 295]}, "offsets_m.1"),  # hull side (B/2 = 10 m) into the wall at 300 m
        ({"canal": {"points_y_z_m": [[-50, 0], [-40, -3], [40, -3], [50, 0]]}}, "offsets_m.0"),  # bed above keel
        ({"gm_m": None}, "gm_m"),  # the barge definition gives no GM or KG
    ],
)
def test_solver_input_checks_at_the_edge(service, barge_stl, real_solver, over, field):
    vid = upload(service, barge_stl).json()["id"]
    body = study(vessel=vid, **over)
    if body["gm_m"] is None:
        del body["gm_m"]
    assert_problem(service.client.post("/v1/squat-studies", json=body, headers=service.h()), 422, field)
    batch = {"requests": [{"kind": "squat_study", "request": study(vessel=vid)},
                          {"kind": "squat_study", "request": body}]}
    assert_problem(service.client.post("/v1/batches", json=batch, headers=service.h()), 422,
                   f"requests.1.request.{field}")
    assert service.dispatch.enqueued == []


def test_load_job_vessel_for_workers(service, barge_stl, real_solver):
    """What a worker hands the solver: the uploaded mesh, found by its hash."""
    from app.core.db import session_scope
    from app.core.models import Job

    vid = upload(service, barge_stl).json()["id"]
    job_id = service.client.post("/v1/squat-studies", json=study(vessel=vid), headers=service.h()).json()["id"]
    with session_scope(service.settings) as s:
        v = vessels.load_job_vessel(s, s.get(Job, job_id), service.settings)
    assert (v.lpp_m, v.beam_m, v.draft_m) == (L, B, T)
    assert v.hydrostatics().displacement_m3 == pytest.approx(L * B * T, rel=1e-9)


def test_parametric_vessel_as_json(service, real_solver):
    from solvers.hull.vessel import CATALOGUE_DIR

    d = json.loads((CATALOGUE_DIR / "fishing-24.json").read_text())
    d["name"] = "my trawler"
    r = service.client.post("/v1/vessels", json=d, headers=service.h())
    assert r.status_code == 201, r.text
    mine = r.json()
    assert mine["source"] == "organisation" and mine["mesh_sha256"] is None
    assert mine["definition"]["hull"]["parametric"] == "fishing"
    cat = service.client.get("/v1/catalogue/vessels/fishing-24", headers=service.h()).json()
    # the same hull definition answers the same hydrostatics
    assert mine["hydrostatics"]["displacement_m3"] == pytest.approx(cat["hydrostatics"]["displacement_m3"], rel=1e-12)
    assert mine["hydrostatics"]["draft_m"] == d["draft_m"]
    assert_problem(service.client.post("/v1/vessels", json={**d, "lpp_m": -3}, headers=service.h()), 422, "lpp_m")
    assert_problem(service.client.post("/v1/vessels", json=[d], headers=service.h()), 422, "body")


def test_paper_catalogue_vessel_checked_by_the_solver(service, real_solver):
    names = [e["name"] for e in service.client.get("/v1/catalogue/vessels", headers=service.h()).json()["items"]]
    assert {"mega-jumbo", "fishing-24", "dtc"} <= set(names)
    # the seed case (Lpp 364.9 m, B 57 m, T 17 m) in the 600 m x 19.65 m canal
    assert service.client.post("/v1/squat-studies", json=study(), headers=service.h()).status_code == 202
    # at 275 m the hull side (B/2 = 28.5 m) is in the wall at 300 m
    assert_problem(service.client.post("/v1/squat-studies", json=study(offsets_m=[0, 275]), headers=service.h()),
                   422, "offsets_m.1")
    # the catalogue definition gives GM 5 m: gm_m may be left out
    body = study()
    del body["gm_m"]
    assert service.client.post("/v1/squat-studies", json=body, headers=service.h()).status_code == 202
    # 9.8 m/s in 19.65 m is a depth Froude number of 0.706: refused at submission, naming the entry
    assert_problem(service.client.post("/v1/squat-studies", json=study(speeds_m_s=[4.0, 9.8]), headers=service.h()),
                   422, "speeds_m_s.1")


def _strings(value):
    if isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, list):
        for v in value:
            yield from _strings(v)
    elif isinstance(value, str):
        yield value


def test_a_new_organisation_lists_the_catalogue_then_its_own_vessels(service, barge_stl, real_solver):
    from app.core.vessels import catalogue_names

    names = catalogue_names()
    assert len(names) >= 3
    first = service.client.get("/v1/vessels", headers=service.h("beta")).json()  # beta has no vessels
    assert [v["name"] for v in first["items"]] == names and first["next_page_token"] is None
    assert all(v["source"] == "catalogue" and v["id"] == v["name"] for v in first["items"])
    for v in first["items"]:  # no server paths in what the catalogue says of itself
        assert not any("shared/" in s or s.startswith("/") for s in _strings(v)), v["name"]
        assert v["available"] is (v["hydrostatics"] is not None)
    mine = upload(service, barge_stl, org="beta").json()["id"]
    # pages of 2 run through the catalogue into the organisation's vessels without loss or repeat
    seen, token = [], None
    while True:
        url = "/v1/vessels?page_size=2" + (f"&page_token={token}" if token else "")
        page = service.client.get(url, headers=service.h("beta")).json()
        assert 1 <= len(page["items"]) <= 2
        seen += [(v["source"], v["id"]) for v in page["items"]]
        token = page["next_page_token"]
        if token is None:
            break
    assert seen == [("catalogue", n) for n in names] + [("organisation", mine)]
    only = service.client.get("/v1/vessels?source=catalogue", headers=service.h("beta")).json()["items"]
    assert [v["name"] for v in only] == names
    only = service.client.get("/v1/vessels?source=organisation", headers=service.h("beta")).json()["items"]
    assert [v["id"] for v in only] == [mine]
    assert_problem(service.client.get("/v1/vessels?page_token=bm90LWEtdG9rZW4", headers=service.h()), 422, "page_token")


def test_a_catalogue_vessel_without_its_hull_data_is_listed_unavailable(service, real_solver, monkeypatch):
    from app.core import vessels
    from app.core.errors import Unavailable

    def missing(name):
        raise Unavailable("not installed", code="hull-data-missing")

    monkeypatch.setattr(vessels, "catalogue_out", missing)
    items = service.client.get("/v1/vessels?source=catalogue", headers=service.h()).json()["items"]
    assert items and all(v["available"] is False and v["hydrostatics"] is None for v in items)
    assert all(v["definition"]["lpp_m"] > 0 for v in items)
