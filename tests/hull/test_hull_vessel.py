"""Vessel definition files: strict validation, path resolution, catalogue, DTC numbers."""
from __future__ import annotations

import json

import pytest

from solvers.errors import InputError
from solvers.hull import parametric
from solvers.hull.formats.stl import write_stl
from solvers.hull.geometry import HullGeometry
from solvers.hull.vessel import MissingHullData, catalogue_names, load_vessel

from .conftest import make_box, triangulated


@pytest.fixture
def box_file(tmp_path):
    # a 10 x 4 x 3 m box with its aft end at x = 0 (x_origin aft_perpendicular)
    write_stl(triangulated(make_box(10.0, 4.0, 3.0, x0=0.0)), tmp_path / "box.stl")
    d = {"name": "box", "lpp_m": 10.0, "draft_m": 1.0, "kg_m": 1.5,
         "hull": {"mesh": "box.stl", "x_origin": "aft_perpendicular"}}
    p = tmp_path / "box.json"
    p.write_text(json.dumps(d))
    return p, d


def test_load_from_file_relative_mesh_and_derived_particulars(box_file):
    p, _ = box_file
    v = load_vessel(p)
    assert (v.lpp_m, v.beam_m, v.depth_m, v.draft_m) == (10.0, 4.0, 3.0, 1.0)
    h = v.hydrostatics()
    assert h.displacement_m3 == pytest.approx(40.0)
    assert h.lcb_m == pytest.approx(0.0, abs=1e-12)  # x shifted to midship
    assert v.gm_m == pytest.approx(0.5 + 16 / 12 - 1.5)
    assert v.mesh_report.closed and isinstance(v.hull, HullGeometry)


def test_gm_given_gives_kg(box_file, tmp_path):
    _, d = box_file
    d = dict(d, gm_m=0.2)
    del d["kg_m"]
    with pytest.raises(InputError) as e:
        load_vessel(dict(d, hull=dict(d["hull"], mesh=str(tmp_path / "box.stl")), kg_m=1.0))
    assert e.value.field == "gm_m"
    v = load_vessel(dict(d, hull=dict(d["hull"], mesh=str(tmp_path / "box.stl"))))
    assert v.kg_m == pytest.approx(0.5 + 16 / 12 - 0.2)
    with pytest.raises(InputError, match="below the keel"):
        load_vessel(dict(d, gm_m=5.0, hull=dict(d["hull"], mesh=str(tmp_path / "box.stl"))))


def test_mesh_resolved_against_hull_data_dir(box_file, tmp_path, monkeypatch):
    _, d = box_file
    other = tmp_path / "elsewhere"
    other.mkdir()
    monkeypatch.setenv("FAIRWAY_HULL_DATA", str(tmp_path))
    v = load_vessel(d)  # a dict has no folder of its own: FAIRWAY_HULL_DATA
    assert v.hull.mesh.volume == pytest.approx(120.0)
    monkeypatch.setenv("FAIRWAY_HULL_DATA", str(other))
    with pytest.raises(MissingHullData, match="FAIRWAY_HULL_DATA") as e:
        load_vessel(d)
    assert e.value.field == "hull.mesh" and "box.stl" in str(e.value)
    monkeypatch.delenv("FAIRWAY_HULL_DATA")
    with pytest.raises(MissingHullData, match="not set"):
        load_vessel(d)


@pytest.mark.parametrize("change, field", [
    ({"colour": "red"}, "colour"),
    ({"lpp_m": None}, "lpp_m"),
    ({"lpp_m": -3}, "lpp_m"),
    ({"draft_m": "deep"}, "draft_m"),
    ({"name": ""}, "name"),
    ({"draft_m": 5.0}, "draft_m"),
    ({"hull": {"mesh": "box.stl", "units": "furlong"}}, "hull.units"),
    ({"hull": {"mesh": "box.stl", "x_origin": "bow"}}, "hull.x_origin"),
    ({"hull": {"mesh": "box.stl", "scale": 0}}, "hull.scale"),
    ({"hull": {"mesh": "box.stl", "flip": True}}, "hull.flip"),
    ({"hull": {"mesh": "box.stl", "units": "mm"}}, "hull.mesh"),  # 10 mm long for a 10 m Lpp
    ({"hull": {}}, "hull"),
    ({"hull": {"mesh": "box.stl", "parametric": "container"}}, "hull"),
])
def test_strict_validation_names_the_field(box_file, change, field):
    p, d = box_file
    bad = dict(d)
    for k, v in change.items():
        if v is None:
            bad.pop(k)
        else:
            bad[k] = v
    p.write_text(json.dumps(bad))
    with pytest.raises(InputError) as e:
        load_vessel(p)
    assert e.value.field == field


def test_parametric_dispatch_fills_particulars(monkeypatch):
    seen = {}

    def fake(kind, params):
        seen.update(params, kind=kind)
        return HullGeometry(mesh=make_box(100.0, 20.0, 10.0), lpp_m=100.0, beam_m=20.0, depth_m=10.0,
                            design_draft_m=5.0)

    monkeypatch.setattr(parametric, "build_parametric", fake)
    v = load_vessel({"name": "p", "lpp_m": 100.0, "draft_m": 5.0, "beam_m": 20.0,
                     "hull": {"parametric": "container", "bulb": False}})
    assert seen == {"kind": "container", "bulb": False, "lpp_m": 100.0, "draft_m": 5.0, "beam_m": 20.0}
    assert v.depth_m == 10.0
    monkeypatch.undo()
    with pytest.raises(InputError) as e:
        load_vessel({"name": "p", "lpp_m": 100.0, "draft_m": 5.0, "hull": {"parametric": "submarine"}})
    assert e.value.field == "hull.parametric"


def test_catalogue_and_unknown_names():
    names = catalogue_names()
    assert {"dtc", "kcs-model"} <= set(names)
    with pytest.raises(InputError, match="unknown vessel"):
        load_vessel("no-such-ship")


def test_dtc_full_scale_numbers(hull_data_dir):
    v = load_vessel("dtc", hull_data_dir=hull_data_dir)
    r = v.mesh_report
    assert r.closed and r.n_facets == 116_062
    h = v.hydrostatics()
    # shared/hulls/README.md: V 173,326 m^3, S 22,039 m^2 at T = 14.5 m
    assert h.displacement_m3 == pytest.approx(173_326, rel=0.005)
    assert h.wetted_area_m2 == pytest.approx(22_039, rel=0.01)
    assert h.displacement_m3 / (355.0 * 51.0 * 14.5) == pytest.approx(0.661, abs=0.005)
    assert v.depth_m == pytest.approx(0.5723 * 59.407, rel=1e-3)


def test_kcs_model_numbers(hull_data_dir):
    v = load_vessel("kcs-model", hull_data_dir=hull_data_dir)
    h = v.hydrostatics()
    # README: V 0.3543 m^3 (published 0.3562), wetted 3.431 m^2, A_w 2.210 m^2
    assert h.displacement_m3 == pytest.approx(0.3543, rel=0.002)
    assert h.wetted_area_m2 == pytest.approx(3.431, rel=0.002)
    assert h.waterplane_area_m2 == pytest.approx(2.210, rel=0.002)


def test_cached_report_not_shared_between_loads(box_file, tmp_path):
    p, d = box_file
    write_stl(triangulated(make_box(10.0, 4.0, 3.0, x0=0.0).translated(dz=-0.2)), tmp_path / "low.stl")
    d = dict(d, hull=dict(d["hull"], mesh="low.stl"))  # keel at z = -0.2: a message is added
    p.write_text(json.dumps(d))
    a = load_vessel(p).mesh_report.messages
    b = load_vessel(p).mesh_report.messages
    assert a == b and len(a) == 1 and "lowest point" in a[0]


def test_built_hull_and_arrangement_are_kept_per_definition():
    """A parametric hull and its deck arrangement are built once per definition in a process (every
    campaign request and task loads its vessel again); another definition builds its own."""
    import copy

    from solvers.hull.vessel import CATALOGUE_DIR

    d = json.loads((CATALOGUE_DIR / "fishing-24.json").read_text())
    a, b = load_vessel(copy.deepcopy(d)), load_vessel(copy.deepcopy(d))
    assert a.arrangement is b.arrangement and a.hull.mesh is b.hull.mesh
    higher = copy.deepcopy(d)
    higher["arrangement"]["forecastle"]["height_m"] += 0.5
    c = load_vessel(higher)
    assert c.arrangement is not a.arrangement and c.hull.mesh is a.hull.mesh  # same hull, other arrangement
    assert c.arrangement.forecastle.height_m == pytest.approx(a.arrangement.forecastle.height_m + 0.5)
    cambered = copy.deepcopy(d)
    cambered["hull"]["camber_m"] += 0.05
    assert load_vessel(cambered).hull.mesh is not a.hull.mesh
