"""Parametric fishing-vessel hull, its freeing ports and the fishing-24 entry.

Coefficients are measured on the mesh (exact polyhedral hydrostatics) and
compared with the requested ones; the stability checks run the hull core's
GZ curve and the IS Code 2008 criteria on the catalogue entry.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.errors import InputError
from solvers.hull.checks import check_mesh
from solvers.hull.hydrostatics import hydrostatics
from solvers.hull.parametric import build_parametric
from solvers.hull.parametric.fishing import (
    FishingForm,
    build,
    required_freeing_port_area_m2,
    standard_sheer_m,
    validate,
)
from solvers.hull.stability import gz_curve
from solvers.hull.stability_criteria import is_code_2008_fishing
from solvers.hull.vessel import load_vessel

D = math.pi / 180
BASE = dict(lpp_m=24.6, beam_m=6.57, draft_m=2.64, depth_m=3.5, block_coefficient=0.55, lcb_m=-0.5)


@pytest.fixture(scope="module")
def fishing24():
    # the hull with its own bulwark and ports (fishing-24 gives them per well)
    return load_vessel("fishing-24-open-well")


def _cb(mesh, L, B, T):
    return hydrostatics(mesh, T).displacement_m3 / (L * B * T)


def test_catalogue_particulars_and_coefficients(fishing24):
    v = fishing24
    assert (v.lpp_m, v.beam_m, v.draft_m) == (24.6, 6.57, 2.64)  # the paper's
    h = hydrostatics(v.hull.mesh, v.draft_m)
    L, B, T = v.lpp_m, v.beam_m, v.draft_m
    hull = v.definition["hull"]
    assert h.displacement_m3 / (L * B * T) == pytest.approx(hull["block_coefficient"], rel=5e-3)
    assert h.waterplane_area_m2 / (L * B) == pytest.approx(hull["waterplane_coefficient"], rel=5e-3)
    assert h.lcb_m == pytest.approx(hull["lcb_m"], abs=0.01 * L)
    assert h.lwl_m == pytest.approx(L, rel=1e-6)
    assert h.bwl_m == pytest.approx(B, rel=1e-3)
    # the analytic form hits the block coefficient to solver precision
    assert v.hull.meta["form"]["block_coefficient"] == pytest.approx(hull["block_coefficient"], rel=1e-8)


def test_finer_mesh_converges_to_the_design_volume():
    coarse = _cb(build(BASE).mesh, 24.6, 6.57, 2.64)
    fine = _cb(build({**BASE, "mesh": {"n_stations": 96, "n_below": 24}}).mesh, 24.6, 6.57, 2.64)
    # inscribed polygons on convex sections: below the design, and closer when finer
    assert coarse < fine < 0.55
    assert abs(fine - 0.55) < 0.5 * abs(coarse - 0.55)
    assert fine == pytest.approx(0.55, rel=2e-3)


def test_mesh_is_closed_outward_and_in_the_ship_frame(fishing24):
    g = fishing24.hull
    m = g.mesh
    r = check_mesh(m)
    assert r.closed and r.consistent_orientation and r.n_nonmanifold_edges == 0
    assert m.volume > hydrostatics(m, g.design_draft_m).displacement_m3 > 0  # outward: positive volume
    v = m.vertices
    assert v[:, 2].min() == pytest.approx(0.0, abs=1e-9)  # keel on the baseline
    assert np.abs(v[:, 1]).max() == pytest.approx(0.5 * g.beam_m, rel=1e-9)
    assert v[:, 0].min() == pytest.approx(-0.5 * g.lpp_m)  # transom at the AP
    # top panels (deck) face up, bottom panels amidships face down
    assert m.areas.min() > 1e-6  # no degenerate panels left by the merging at stem and centreline
    top = (m.centers[:, 2] > g.depth_m + 0.05) & (np.abs(m.centers[:, 0]) < 0.3 * g.lpp_m)  # deck, mid body
    assert np.all(m.normals[top & (np.abs(m.centers[:, 1]) < 2.0), 2] > 0.9)
    transom = np.abs(m.centers[:, 0] + 0.5 * g.lpp_m) < 1e-9
    assert transom.any() and np.allclose(m.normals[transom], [-1.0, 0.0, 0.0])
    bottom = (m.centers[:, 2] < 0.05) & (np.abs(m.centers[:, 0]) < 3)
    assert bottom.any() and np.all(m.normals[bottom, 2] < -0.9)
    # port side panels amidships face to port
    side = (np.abs(m.centers[:, 0]) < 2) & (m.centers[:, 2] > 1.5) & (m.centers[:, 2] < g.depth_m - 0.05)
    assert np.all(np.sign(m.normals[side, 1]) == np.sign(m.centers[side, 1]))


def test_deck_sheer_camber_and_bulwark(fishing24):
    g = fishing24.hull
    hull = fishing24.definition["hull"]
    de = g.deck_edge_m
    assert np.all(np.diff(de[:, 0]) > 0) and np.all(de[:, 1] >= 0)
    i_mid = int(np.argmin(np.abs(de[:, 0])))
    assert de[i_mid, 2] == pytest.approx(g.depth_m, abs=1e-3)
    assert de[0, 2] == pytest.approx(g.depth_m + hull["sheer_aft_m"], abs=1e-9)
    assert de[-1, 2] == pytest.approx(g.depth_m + hull["sheer_fore_m"], abs=1e-9)
    assert de[-1, 1] == pytest.approx(0.0, abs=1e-12) and de[-1,
                                                             0] == pytest.approx(0.5 * g.lpp_m + hull["stem_rake_m"])
    # every deck-edge point is a mesh vertex
    d = np.linalg.norm(g.mesh.vertices[None, :, :] - de[:, None, :], axis=2).min(axis=1)
    assert d.max() < 1e-9
    # camber: highest deck point near midship is the centreline at D + camber
    near = np.abs(g.mesh.vertices[:, 0]) < 0.4
    assert g.mesh.vertices[near, 2].max() == pytest.approx(g.depth_m + hull["camber_m"], abs=5e-3)
    # deck panels: the whole top surface, facing up, bounded by the deck edges
    dp = g.meta["deck_panels"]
    m = g.mesh
    assert np.all(m.normals[dp, 2] > 0.5)
    plan_area = np.trapezoid(2 * de[:, 1], de[:, 0])
    assert m.area_vectors[dp, 2].sum() == pytest.approx(plan_area, rel=1e-9)
    others = np.setdiff1d(np.arange(m.n_panels), dp)
    assert not np.any((m.centers[others, 2] > g.depth_m + 0.01) & (m.normals[others, 2] > 0.5))
    b = g.bulwark
    # default extent: the whole deck edge, transom to stem, closed well
    assert (b.height_m, b.x_aft_m, b.x_fore_m) == (hull["bulwark_height_m"], hull["bulwark_x_aft_m"], de[-1, 0])
    assert g.meta["well"] == {"aft_end": "transom bulwark", "fore_end": "stem"}
    z_deck = np.interp(b.top_m[:, 0], de[:, 0], de[:, 2])
    assert np.allclose(b.top_m[:, 2] - z_deck, b.height_m)
    assert b.top_m[0, 0] == b.x_aft_m and b.top_m[-1, 0] == b.x_fore_m


@pytest.mark.parametrize("L, well_m, h, rule, expected", [
    (24.6, 10.0, 1.0, "fishing", 0.07 * 10.0),
    (24.6, 23.3, 1.0, "fishing", 0.07 * 0.7 * 24.6),       # the well length capped at 0.7 L
    (18.0, 10.0, 1.0, "fishing", 0.0525 * 10.0),          # K interpolated 12 m -> 24 m
    (10.0, 5.0, 1.0, "fishing", 0.035 * 5.0),
    (100.0, 15.0, 1.0, "load_line", 0.7 + 0.035 * 15.0),
    (100.0, 30.0, 1.0, "load_line", 0.07 * 30.0),
    (24.6, 10.0, 1.5, "fishing", 0.7 + 0.004 * 10.0 * 3),  # 0.3 m over 1.2 m
    (24.6, 10.0, 0.6, "fishing", 0.7 - 0.004 * 10.0 * 3),  # 0.3 m under 0.9 m
])
def test_freeing_port_area_rule(L, well_m, h, rule, expected):
    assert required_freeing_port_area_m2(well_m, L, h, rule) == pytest.approx(expected, rel=1e-12)


def test_catalogue_freeing_ports_meet_the_rule(fishing24):
    g = fishing24.hull
    b = g.bulwark
    req = required_freeing_port_area_m2(b.length_m, g.lpp_m, b.height_m, "fishing")
    assert g.meta["freeing_ports"]["required_area_per_side_m2"] == pytest.approx(req)
    for side in ("port", "starboard"):
        ports = [q for q in g.freeing_ports if q.side == side]
        assert sum(q.area_m2 for q in ports) >= req
        for q in ports:
            assert q.sill_m == 0.0 and q.height_m <= 0.3  # on the deck; <= 0.3 m deep needs no bars
            assert b.x_aft_m <= q.x_m - q.length_m / 2 and q.x_m + q.length_m / 2 <= b.x_fore_m
    port = sorted(q.x_m for q in g.freeing_ports if q.side == "port")
    stbd = sorted(q.x_m for q in g.freeing_ports if q.side == "starboard")
    assert port == stbd
    # two thirds of the area in the half of the well around the lowest deck point
    x_low = g.deck_edge_m[np.argmin(g.deck_edge_m[:, 2]), 0]
    central = [x for x in port if abs(x - x_low) <= 0.25 * b.length_m]
    assert len(central) >= math.ceil(2 * len(port) / 3)


def test_explicit_ports_and_their_checks():
    ports = [{"x_m": -2.0, "length_m": 1.0, "height_m": 0.25, "side": "port"},
             {"x_m": -2.0, "length_m": 1.0, "height_m": 0.25, "side": "starboard"}]
    g = build({**BASE, "freeing_ports": ports})
    assert len(g.freeing_ports) == 2
    fp = g.meta["freeing_ports"]
    assert fp["fitted_area_m2"] == {"port": 0.25, "starboard": 0.25} and fp["rule_met"] is False
    bad = [
        ({"freeing_ports": [{**ports[0], "x_m": 20.0}]}, "hull.freeing_ports[0].x_m"),
        ({"freeing_ports": [{**ports[0], "height_m": 1.2}]}, "hull.freeing_ports[0].height_m"),
        ({"freeing_ports": [{**ports[0], "side": "left"}]}, "hull.freeing_ports[0].side"),
        ({"freeing_ports": [ports[0], {**ports[0], "x_m": -1.5}]}, "hull.freeing_ports"),
        ({"freeing_ports": {"count_per_side": 40, "length_m": 1.0}}, "hull.freeing_ports"),
        ({"freeing_ports": {"width_m": 1.0}}, "hull.freeing_ports.width_m"),
    ]
    for extra, field in bad:
        with pytest.raises(InputError) as e:
            build({**BASE, **extra})
        assert e.value.field == field, extra


@pytest.mark.parametrize("extra, field", [
    ({"lpp_m": -1.0}, "hull.lpp_m"),
    ({"depth_m": 2.6}, "hull.depth_m"),
    ({"block_coefficient": 0.75}, "hull.block_coefficient"),  # above C_m C_wp
    ({"block_coefficient": 0.31}, "hull.block_coefficient"),  # finer than the form allows
    ({"lcb_m": -2.4}, "hull.lcb_m"),
    ({"bow_flare_m": 1.62}, "hull.bow_flare_m"),  # deck wider than B/2 at 0.375 L
    ({"transom_immersion_m": 0.0}, "hull.transom_immersion_m"),
    ({"sheer_fore_m": "high"}, "hull.sheer_fore_m"),
    ({"colour": "red"}, "hull.colour"),
    ({"freeing_port_rule": "solas"}, "hull.freeing_port_rule"),
    ({"mesh": {"n_stations": 2}}, "hull.mesh.n_stations"),
    ({"mesh": {"n_panels": 20}}, "hull.mesh.n_panels"),
])
def test_bad_parameters_name_the_field(extra, field):
    with pytest.raises(InputError) as e:
        build({**BASE, **extra})
    assert e.value.field == field


def test_panel_count_is_bounded_before_any_work():
    from solvers.errors import LimitError
    with pytest.raises(LimitError) as e:
        build({**BASE, "mesh": {"n_stations": 200, "n_below": 60, "n_above": 30, "n_deck": 40}})
    assert e.value.field == "hull.mesh"


def test_other_proportions_and_the_registry():
    p = dict(lpp_m=18.0, beam_m=5.6, draft_m=2.1, depth_m=2.9, block_coefficient=0.50)
    g = build_parametric("fishing", p)
    assert check_mesh(g.mesh).closed
    assert _cb(g.mesh, 18.0, 5.6, 2.1) == pytest.approx(0.50, rel=5e-3)
    # default sheer is the ICLL standard sheer, default camber B/50
    sf, sa = standard_sheer_m(18.0)
    assert (sf, sa) == pytest.approx((0.05 * 16.0, 0.025 * 16.0))
    assert g.deck_edge_m[-1, 2] == pytest.approx(2.9 + sf) and g.deck_edge_m[0, 2] == pytest.approx(2.9 + sa)
    assert g.meta["freeing_ports"]["rule_met"]


# --- stability of the catalogue entry (hull core's GZ + IS Code criteria) ---------
@pytest.fixture(scope="module")
def reports(fishing24):
    phi = np.arange(0.0, 90.0 + 1e-9, 5.0) * D
    out = {}
    for kg in (2.24, 2.64, 3.04):
        c = gz_curve(fishing24.hull.mesh, kg, phi, draft_m=fishing24.draft_m)
        out[kg] = (c, is_code_2008_fishing(c))
    return out


def test_just_meets_the_criteria_at_the_designers_maximum_kg(reports):
    curve, rep = reports[2.64]
    assert rep.passed
    gov = rep.governing
    assert 0.0 < gov.margin < 0.15, rep.markdown()
    assert gov.name == "gz_30"  # the governing criterion documented in docs/vessels/fishing-24.md
    # just meeting: 0.1 m higher KG fails (GZ drops by 0.1 sin(phi))
    higher = is_code_2008_fishing((curve.heel_rad, curve.gz_m - 0.1 * np.sin(curve.heel_rad)), gm_m=curve.gm_m - 0.1)
    assert not higher.passed


def test_comfortable_at_low_kg_and_failing_but_upright_at_high_kg(reports):
    assert reports[2.24][1].passed and reports[2.24][1].governing.margin > 0.3
    curve, rep = reports[3.04]
    assert not rep.passed
    assert curve.gm_m > 0.0  # the paper's KG 3.04 m case is still upright-stable
    assert curve.gz_m[1] > 0.0


def test_limiting_kg_is_just_above_the_designers_maximum(fishing24):
    from solvers.hull.stability_criteria import limiting_kg_m
    phi = np.arange(0.0, 60.0 + 1e-9, 5.0) * D
    # fixed trim for speed (free trim changes the GZ of this hull by about 1 mm up to 50 deg)
    kg, name = limiting_kg_m(fishing24.hull.mesh, fishing24.draft_m, 2.24, 3.04, heel_rad=phi, tol_m=0.002,
                             free_trim=False)
    assert 2.64 < kg < 2.64 * 1.05
    assert name == "gz_30"
    at = is_code_2008_fishing(gz_curve(fishing24.hull.mesh, kg, phi, draft_m=fishing24.draft_m, free_trim=False))
    assert at.passed and at.governing.margin < 0.01  # 2 mm of KG moves GZ(30 deg) by 1 mm, 0.5%
    with pytest.raises(InputError):
        limiting_kg_m(fishing24.hull.mesh, fishing24.draft_m, 2.24, 2.5, heel_rad=phi, free_trim=False)  # met at 2.5 m


@settings(max_examples=12, deadline=None, derandomize=True)
@given(L=st.floats(12.0, 45.0), lb=st.floats(3.0, 4.8), bt=st.floats(2.0, 2.9), dt=st.floats(1.15, 1.6),
       cb=st.floats(0.48, 0.58), cwp=st.floats(0.77, 0.86), cm=st.floats(0.82, 0.92))
def test_any_plausible_form_gives_a_closed_hull_or_names_the_field(L, lb, bt, dt, cb, cwp, cm):
    B = L / lb
    T = B / bt
    p = dict(lpp_m=L, beam_m=B, draft_m=T, depth_m=T * dt, block_coefficient=cb,
             waterplane_coefficient=cwp, midship_coefficient=cm)
    try:
        g = build(p)
    except InputError as e:
        assert e.field.startswith("hull.")
        return  # e.g. a C_b outside what this waterplane and midship section allow
    r = check_mesh(g.mesh)
    assert r.closed and r.consistent_orientation and r.n_nonmanifold_edges == 0
    assert _cb(g.mesh, L, B, T) == pytest.approx(cb, rel=6e-3)
    assert np.all(np.diff(g.deck_edge_m[:, 0]) > 0)
    assert g.meta["freeing_ports"]["rule_met"]


def test_forecastle_option_raises_the_deck_and_closes_the_well():
    fc = build({**BASE, "forecastle_length_m": 6.0})
    flush = build(BASE)
    m = fc.mesh
    r = check_mesh(m)
    assert r.closed and r.consistent_orientation and r.n_nonmanifold_edges == 0
    # same underwater body, more volume above it
    assert _cb(m, 24.6, 6.57, 2.64) == pytest.approx(_cb(flush.mesh, 24.6, 6.57, 2.64), rel=2e-3)
    assert m.volume > flush.mesh.volume + 0.5 * 6.0 * 4.0 * 1.8
    de = fc.deck_edge_m
    x_fc = 12.3 - 6.0
    aft_of = de[de[:, 0] < x_fc - 0.3]
    assert np.all(aft_of[:, 2] < 3.5 + 0.91)
    assert de[-1, 2] == pytest.approx(flush.deck_edge_m[-1, 2] + 1.80)  # ICLL standard height at the stem
    f_fc, f_flush = FishingForm(validate({**BASE, "forecastle_length_m": 6.0})), FishingForm(validate(BASE))
    x0 = np.linspace(x_fc + 0.15, 12.3, 20)
    assert np.allclose(f_fc.deck_at_side_m(x0) - f_flush.deck_at_side_m(x0), 1.80)
    x0 = np.linspace(-12.3, x_fc - 0.15, 20)
    assert np.allclose(f_fc.deck_at_side_m(x0), f_flush.deck_at_side_m(x0))
    # the well ends at the foot of the break; ports stay in the well
    b = fc.bulwark
    assert fc.meta["well"]["fore_end"] == "forecastle bulkhead"
    assert x_fc - 0.3 < b.x_fore_m < x_fc
    assert all(q.x_m + q.length_m / 2 <= b.x_fore_m for q in fc.freeing_ports)
    assert fc.meta["freeing_ports"]["rule_met"]
    # deck panels still tile the plan of the deck (main deck, break, forecastle deck)
    dp = fc.meta["deck_panels"]
    assert m.area_vectors[dp, 2].sum() == pytest.approx(np.trapezoid(2 * de[:, 1], de[:, 0]), rel=1e-9)
    with pytest.raises(InputError) as e:
        build({**BASE, "forecastle_length_m": 6.0, "forecastle_break_m": 6.5})
    assert e.value.field == "hull.forecastle_break_m"
