"""Parametric container hull (solvers/hull/parametric/container.py).

The MEGA JUMBO targets come from the catalogue file's ``published`` block
(the squat paper's Table 1), not from the generator; the mesh is measured
with the core hydrostatics (solvers/hull/hydrostatics.py), which knows
nothing of the design curves.
"""
from __future__ import annotations

import json
import time

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.checks import edge_stats
from solvers.hull.hydrostatics import hydrostatics
from solvers.hull.parametric import build_parametric
from solvers.hull.parametric.container import build, design
from solvers.hull.vessel import CATALOGUE_DIR, load_vessel

MEGA_FILE = CATALOGUE_DIR / "mega-jumbo.json"


def mega_definition() -> dict:
    return json.loads(MEGA_FILE.read_text())


def mega_params() -> dict:
    d = mega_definition()
    p = {k: v for k, v in d["hull"].items() if k != "parametric"}
    for k in ("lpp_m", "beam_m", "draft_m", "depth_m"):
        p[k] = d[k]
    return p


@pytest.fixture(scope="module")
def mega():
    return build(mega_params())


@pytest.fixture(scope="module")
def mega_hydro(mega):
    return hydrostatics(mega.mesh, mega.design_draft_m)


PUBLISHED = mega_definition()["published"]
LPP = PUBLISHED["lpp_m"]


def _published_checks(get):
    """(name, got, published, tolerance kind) for the Table 1 quantities."""
    return [
        ("displacement", get("volume"), PUBLISHED["displacement_m3"]),
        ("waterplane area", get("aw"), PUBLISHED["waterplane_area_m2"]),
        ("S_f", get("sf"), PUBLISHED["sf_m3"]),
        ("I_f", get("if"), PUBLISHED["if_m4"]),
    ]


def _assert_table1(volume, aw, sf, i_f, lcb, lcf):
    for name, got, ref in [("V", volume, PUBLISHED["displacement_m3"]),
                           ("A_w", aw, PUBLISHED["waterplane_area_m2"]),
                           ("S_f", sf, PUBLISHED["sf_m3"]),
                           ("I_f", i_f, PUBLISHED["if_m4"])]:
        assert abs(got / ref - 1) < 0.01, f"{name}: {got:.6g} vs published {ref:.6g}"
    assert abs(lcb - PUBLISHED["lcb_m"]) < 0.002 * LPP, f"LCB {lcb:.4f} vs {PUBLISHED['lcb_m']}"
    assert abs(lcf - PUBLISHED["lcf_m"]) < 0.002 * LPP, f"LCF {lcf:.4f} vs {PUBLISHED['lcf_m']}"


# ---------------------------------------------------------------- MEGA JUMBO
def test_design_curves_reproduce_table1(mega):
    c = mega.meta["coefficients"]["design"]
    _assert_table1(c["volume_m3"], c["waterplane_area_m2"], c["sf_m3"], c["if_m4"], c["lcb_m"], c["lcf_m"])
    # and the inputs themselves, tighter (0.5 %; LCB/LCF 0.2 % Lpp; I_f 1 %)
    t = mega.meta["coefficients"]["target"]
    for k in ("block_coefficient", "waterplane_coefficient", "midship_coefficient"):
        assert abs(c[k] / t[k] - 1) < 0.005, k
    assert abs(c["if_m4"] / t["if_m4"] - 1) < 0.01


def test_design_curves_integrate_to_their_coefficients(mega):
    """The analytic moments agree with a plain numerical quadrature of the curves."""
    d = mega.meta["design"]
    x = np.linspace(d.x_aft_m, d.x_fore_m, 200_001)
    a = d.sectional_area_m2(x)
    b = d.half_breadth_m(x)
    c = mega.meta["coefficients"]["design"]
    vol = np.trapezoid(a, x)
    aw = np.trapezoid(2 * b, x)
    assert vol == pytest.approx(c["volume_m3"], rel=1e-6)
    assert np.trapezoid(a * x, x) / vol == pytest.approx(c["lcb_m"], abs=1e-4)
    assert aw == pytest.approx(c["waterplane_area_m2"], rel=1e-6)
    assert np.trapezoid(2 * b * x, x) == pytest.approx(c["sf_m3"], rel=1e-5)
    assert np.trapezoid(2 * b * x * x, x) == pytest.approx(c["if_m4"], rel=1e-6)
    # midship section: full beam, design area, in the parallel middle body
    assert d.half_breadth_m(0.0) == pytest.approx(28.5)
    assert d.sectional_area_m2(0.0) == pytest.approx(0.984 * 57.0 * 17.0)


def test_mesh_hydrostatics_reproduce_table1(mega_hydro):
    h = mega_hydro
    _assert_table1(h.displacement_m3, h.waterplane_area_m2, h.sf_m3, h.if_m4, h.lcb_m, h.lcf_m)


def test_mesh_matches_design_curves(mega, mega_hydro):
    c = mega.meta["coefficients"]["design"]
    h = mega_hydro
    assert h.displacement_m3 == pytest.approx(c["volume_m3"], rel=2e-3)
    assert h.waterplane_area_m2 == pytest.approx(c["waterplane_area_m2"], rel=2e-3)
    assert h.if_m4 == pytest.approx(c["if_m4"], rel=2e-3)
    assert abs(h.lcb_m - c["lcb_m"]) < 1e-3 * LPP
    assert abs(h.lcf_m - c["lcf_m"]) < 1e-3 * LPP
    assert h.lwl_m == pytest.approx(LPP, rel=1e-9)
    assert h.bwl_m == pytest.approx(57.0, rel=1e-9)
    assert abs(h.tcb_m) < 1e-9 * 57.0  # mirrored triangulation: exactly symmetric


def test_every_station_realises_its_sectional_area(mega):
    d = mega.meta["design"]
    st = mega.meta["stations"]
    want = d.sectional_area_m2(st["x_m"])
    got = st["section_area_m2"]
    big = want > 0.02 * d.midship_area_m2
    rel = np.abs(got[big] / want[big] - 1)
    assert rel.max() < 0.003, f"worst station {st['x_m'][big][rel.argmax()]:.2f} m: {rel.max():.2e}"
    # the DWL of the mesh is the design waterline
    assert np.allclose(st["half_breadth_m"], d.half_breadth_m(st["x_m"]), rtol=0, atol=1e-9)


def test_mesh_closed_outward_ship_frame(mega):
    m = mega.mesh
    e = edge_stats(m)
    assert len(e["open_edges"]) == 0 and e["n_nonmanifold"] == 0 and e["consistent"]
    assert m.volume > 0
    assert np.all(m.areas > 0)
    v = m.vertices
    assert v[:, 0].min() == pytest.approx(-LPP / 2)
    assert v[:, 0].max() == pytest.approx(LPP / 2 + 9.1)  # bulb nose
    assert v[:, 2].min() == pytest.approx(0.0, abs=1e-9) and v[:, 2].max() == pytest.approx(30.0)
    assert np.abs(v[:, 1]).max() == pytest.approx(28.5)
    # mirror symmetric
    def key(a):
        return np.round(a, 6)[np.lexsort(np.round(a, 6).T)]
    assert np.array_equal(key(v), key(v * [1, -1, 1]))
    # outward: flat-bottom panels amidships point down, deck panels up, side panels outwards
    c, n = m.centers, m.normals
    bottom = (c[:, 2] < 0.01) & (np.abs(c[:, 0]) < 50) & (np.abs(c[:, 1]) < 20)
    assert bottom.sum() > 50 and np.all(n[bottom, 2] < -0.99)
    deck = c[:, 2] > 30 - 1e-9
    assert deck.sum() > 50 and np.all(n[deck, 2] > 0.99)
    side = (np.abs(c[:, 0]) < 20) & (c[:, 2] > 8) & (c[:, 2] < 29)  # parallel middle body
    assert np.all(n[side, 1] * np.sign(c[side, 1]) > 0.99)
    transom = np.abs(c[:, 0] + LPP / 2) < 1e-9
    assert transom.sum() > 20 and np.all(n[transom, 0] < -0.99)


def test_deck_edge_and_geometry_fields(mega):
    assert mega.lpp_m == LPP and mega.beam_m == 57.0 and mega.depth_m == 30.0 and mega.design_draft_m == 17.0
    de = mega.deck_edge_m
    assert de.shape[1] == 3 and np.all(np.diff(de[:, 0]) > 0)
    assert np.allclose(de[:, 2], 30.0) and de[:, 1].max() == pytest.approx(28.5)
    assert de[-1, 1] == 0.0  # vertical stem at the FP


def test_load_vessel_mega_jumbo():
    v = load_vessel("mega-jumbo")
    assert v.gm_m == pytest.approx(5.0)
    h = v.hydrostatics()
    _assert_table1(h.displacement_m3, h.waterplane_area_m2, h.sf_m3, h.if_m4, h.lcb_m, h.lcf_m)
    # a large container ship's KG at design draught is some 19-21 m (KM 25.4 here)
    assert 18.0 < v.kg_m < 22.0


def test_wetted_panels_of_the_core_panelling(mega):
    from solvers.hull.panelling import panel_wetted_hull
    w = panel_wetted_hull(mega.mesh, 17.0, n_panels=1500)
    vol = float(np.sum(w.centers[:, 2] * w.area_vectors[:, 2]))  # open at z = 0 (water frame)
    assert vol == pytest.approx(PUBLISHED["displacement_m3"], rel=0.01)


def test_build_is_cached_and_returns_independent_copies(mega):
    p = mega_params()
    h1 = build(p)
    assert h1.meta["design"] is mega.meta["design"]  # cached, not rebuilt
    assert h1.mesh.vertices is not mega.mesh.vertices
    h1.mesh.vertices[:] = 0.0
    h2 = build_parametric("container", p)
    assert h2.mesh.vertices[:, 0].max() > 100
    p2 = dict(p, n_stations=60)
    t = time.perf_counter()
    h3 = build(p2)
    assert time.perf_counter() - t < 5.0  # ~0.15 s on an idle core
    assert h3.mesh.n_panels < mega.mesh.n_panels


# ---------------------------------------------------------------- other hulls
def test_default_if_from_the_waterline_shape_and_no_bulb():
    p = mega_params()
    del p["if_m4"]
    p["bulb"] = False
    p.update(n_stations=60, n_girth=20)
    h = build(p)
    c = h.meta["coefficients"]["design"]
    assert c["block_coefficient"] == pytest.approx(0.687, rel=1e-4)
    assert c["waterplane_coefficient"] == pytest.approx(0.8126, rel=1e-4)
    assert abs(c["lcb_m"] + 5.65) < 1e-4 * LPP and abs(c["lcf_m"] + 16.44) < 1e-4 * LPP
    # a realistic I_f: between the Steiner bound A_w lcf^2 + a parabolic-end waterplane
    # and a rectangle's B L^3/12
    rect = 57.0 * LPP**3 / 12
    assert 0.5 * rect < c["if_m4"] < 0.75 * rect
    assert h.mesh.vertices[:, 0].max() == pytest.approx(LPP / 2)
    e = edge_stats(h.mesh)
    assert len(e["open_edges"]) == 0 and e["consistent"]
    hs = hydrostatics(h.mesh, 17.0)
    assert hs.displacement_m3 == pytest.approx(c["volume_m3"], rel=3e-3)
    assert hs.if_m4 == pytest.approx(c["if_m4"], rel=3e-3)


def test_a_smaller_container_ship():
    """KCS-like particulars (Lpp 230 m, C_b 0.651, C_m 0.985, LCB -1.48 % Lpp)."""
    p = {"lpp_m": 230.0, "beam_m": 32.2, "draft_m": 10.8, "depth_m": 19.0,
         "block_coefficient": 0.651, "waterplane_coefficient": 0.82, "midship_coefficient": 0.985,
         "lcb_m": -0.0148 * 230.0, "lcf_m": -0.035 * 230.0, "n_stations": 80, "n_girth": 24,
         "bulb": {"length_m": 5.0, "area_ratio": 0.1, "height_ratio": 0.6}}
    h = build(p)
    c = h.meta["coefficients"]["design"]
    hs = hydrostatics(h.mesh, 10.8)
    assert hs.displacement_m3 / (230 * 32.2 * 10.8) == pytest.approx(0.651, rel=3e-3)
    assert hs.waterplane_area_m2 / (230 * 32.2) == pytest.approx(0.82, rel=3e-3)
    assert abs(hs.lcb_m - c["lcb_m"]) < 2e-3 * 230 and abs(c["lcb_m"] + 3.404) < 1e-3
    e = edge_stats(h.mesh)
    assert len(e["open_edges"]) == 0 and e["consistent"] and e["n_nonmanifold"] == 0


def _realistic_params(rng) -> dict:
    """Random container-ship particulars in the usual relations (C_wp about
    (1 + 2 C_b)/3, LCF 1-4 % Lpp aft of LCB)."""
    lpp = rng.uniform(150, 400)
    beam = lpp / rng.uniform(5.8, 8.0)
    draft = beam / rng.uniform(2.3, 3.4)
    cb = rng.uniform(0.58, 0.72)
    lcb = rng.uniform(-0.025, 0.005)
    p = {"lpp_m": lpp, "beam_m": beam, "draft_m": draft, "depth_m": draft * rng.uniform(1.5, 1.9),
         "block_coefficient": cb, "waterplane_coefficient": (1 + 2 * cb) / 3 + rng.uniform(-0.01, 0.04),
         "midship_coefficient": rng.uniform(0.97, 0.99), "lcb_m": lcb * lpp,
         "lcf_m": (lcb - rng.uniform(0.01, 0.04)) * lpp, "n_stations": 60, "n_girth": 20,
         "bulb": bool(rng.random() < 0.7)}
    if rng.random() < 0.5:
        p["transom"] = {"immersion_ratio": rng.uniform(0.03, 0.2), "width_ratio": rng.uniform(0.25, 0.6)}
    return p


@pytest.mark.parametrize("seed", range(6))
def test_realistic_random_ships_give_closed_hulls_on_target(seed):
    p = _realistic_params(np.random.default_rng(seed))
    h = build(p)
    e = edge_stats(h.mesh)
    assert len(e["open_edges"]) == 0 and e["n_nonmanifold"] == 0 and e["consistent"]
    c = h.meta["coefficients"]["design"]
    L, B, T = p["lpp_m"], p["beam_m"], p["draft_m"]
    assert c["block_coefficient"] == pytest.approx(p["block_coefficient"], rel=1e-4)
    assert c["waterplane_coefficient"] == pytest.approx(p["waterplane_coefficient"], rel=1e-4)
    hs = hydrostatics(h.mesh, T)
    # coarse mesh (60 stations x 20 girth panels): a few 0.1 %
    assert hs.displacement_m3 / (L * B * T) == pytest.approx(p["block_coefficient"], rel=5e-3)
    assert hs.waterplane_area_m2 / (L * B) == pytest.approx(p["waterplane_coefficient"], rel=2e-3)
    assert abs(hs.lcb_m - p["lcb_m"]) < 1e-3 * L and abs(hs.lcf_m - p["lcf_m"]) < 1e-3 * L
    assert hs.if_m4 == pytest.approx(c["if_m4"], rel=3e-3)


def test_design_is_exposed_without_meshing():
    d = design(mega_params())
    x = np.array([-182.45, 0.0, 182.45])
    a = d.sectional_area_m2(x)
    assert a[1] == pytest.approx(d.midship_area_m2)
    assert a[2] == pytest.approx(0.08 * d.midship_area_m2)  # bulb area A_BT at the FP
    assert d.half_breadth_m(x)[2] == 0.0 and d.half_breadth_m(x)[0] == pytest.approx(0.4 * 28.5)
    assert d.keel_height_m(x)[0] == pytest.approx(17.0 * (1 - 0.08))


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("change, field, words", [
    ({"block_coefficient": 0.80}, "hull.block_coefficient", "waterplane_coefficient x midship"),
    ({"block_coefficient": 0.85, "midship_coefficient": 0.85}, "hull.block_coefficient", "less than"),
    ({"lcb_m": 40.0}, "hull.lcb_m", "10%"),
    ({"if_m4": 1.0e6}, "hull.if_m4", "between"),
    ({"if_m4": 1.10e8}, "hull.if_m4", "cannot be reached"),
    ({"lcf_m": 30.0}, "hull.lcf_m", "cannot be reached"),
    ({"lcb_m": 30.0}, "hull", "do not fit each other"),
    ({"depth_m": 16.0}, "hull.depth_m", "exceed"),
    ({"midship_coefficient": 1.2}, "hull.midship_coefficient", "must lie in"),
    ({"block_coefficient": True}, "hull.block_coefficient", "number"),
    ({"lpp_m": -1.0}, "hull.lpp_m", "greater than 0"),
    ({"lpp_m": float("nan")}, "hull.lpp_m", "NaN"),
    ({"cb": 0.7}, "hull.cb", "unknown key"),
    ({"bulb": {"length": 3.0}}, "hull.bulb.length", "unknown key"),
    ({"bulb": {"area_ratio": 0.5}}, "hull.bulb.area_ratio", "must lie in"),
    ({"bulb": {"length_m": 0.0}}, "hull.bulb.length_m", "must lie in (0"),
    ({"bulb": "yes"}, "hull.bulb", "must be true or an object"),
    ({"transom": False}, "hull.transom", "transom stern"),
    ({"transom": {"immersion_ratio": 0.0}}, "hull.transom.immersion_ratio", "must lie in"),
    ({"transom": {"keel_rise_ratio": 0.35}}, "hull.transom.keel_rise_ratio", "too full"),
    ({"n_stations": 10}, "hull.n_stations", "must lie in"),
    ({"n_girth": 12.5}, "hull.n_girth", "integer"),
    ({"n_deck": float("inf")}, "hull.n_deck", "integer"),
    ({"name": 3}, "hull.name", "string"),
    ({"n_stations": 1000, "n_girth": 200}, "hull.n_stations", "limit"),
])
def test_bad_input_names_field_and_rule(change, field, words):
    p = mega_params()
    p.update(change)
    with pytest.raises(InputError) as exc:
        build(p)
    assert exc.value.field == field
    assert words in exc.value.rule


def test_missing_required_key():
    p = mega_params()
    del p["lcf_m"]
    with pytest.raises(InputError) as exc:
        build(p)
    assert exc.value.field == "hull.lcf_m" and "required" in exc.value.rule


def test_bulb_fairs_into_the_stem_without_slivers(mega):
    """The bulb body's profile q(zeta) is C1 where the stem fillet leaves the
    ellipse, falls monotonically to 0 at the DWL (waterline untouched), and
    the squat panelling has no sliver panels where bulb and stem meet."""
    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull

    b = mega.meta["design"].bulb
    z1, e = b.zeta_fillet, 1e-6
    def q(z):
        return float(b.q(np.array([z]))[0])
    assert q(z1 + e) == pytest.approx(q(z1 - e), abs=1e-5)
    assert (q(z1 + 2 * e) - q(z1 + e)) / e == pytest.approx((q(z1 - e) - q(z1 - 2 * e)) / e, rel=1e-3)
    assert b.zc_m + b.rz_m * b.zeta_top == pytest.approx(17.0) and q(b.zeta_top - 1e-12) < 1e-9
    zz = np.linspace(0.0, b.zeta_top, 2001)
    assert np.all(np.diff(b.q(zz)) <= 0)
    # profile of the mesh: the foremost point at each height above the bulb centre
    # moves aft steadily up to the stem at the FP on the DWL (no notch)
    v = mega.mesh.vertices
    fwd = v[(v[:, 0] > 182.0) & (np.abs(v[:, 1]) < 1e-9) & (v[:, 2] > b.zc_m) & (v[:, 2] <= 17.0 + 1e-9)]
    order = np.argsort(fwd[:, 2])
    assert np.all(np.diff(fwd[order, 0]) <= 1e-9)
    w = panel_wetted_hull(mega.mesh, 17.0, n_panels=MESH_DENSITIES["medium"])
    c = w.vertices[w.faces]
    edge = np.linalg.norm(np.roll(c, -1, axis=1) - c, axis=2)
    aspect = edge.max(axis=1) ** 2 / w.areas
    junction = (np.abs(w.centers[:, 0] - 0.5 * LPP) < 10.0) & (w.centers[:, 2] > -8.0)
    assert junction.sum() > 20 and aspect[junction].max() < 4.0
