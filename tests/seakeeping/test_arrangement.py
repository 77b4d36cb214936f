"""Deck arrangement (solvers.hull.arrangement): the rules, the wells, the forecastle, the GZ curve.

On the parametric fishing-24 hull of the open-well entry (fishing-24-open-well): its well
from the transom to the stem as a one-well arrangement must be the same engine model; a
forecastle keeps the fore deck out of every well; two wells keep their own volumes; a
weathertight deckhouse adds righting lever at large heel only.
"""
import copy
import json
import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.stability import gz_curve
from solvers.hull.vessel import CATALOGUE_DIR, load_vessel
from solvers.seakeeping import stepper
from solvers.seakeeping.froude_krylov import WaveField
from solvers.seakeeping.model import build_model
from solvers.seakeeping.simulation import _Dynamics, simulate
from solvers.waves import ITTCSpectrum, realise

OPEN = json.loads((CATALOGUE_DIR / "fishing-24-open-well.json").read_text())
HULL = {k: v for k, v in OPEN["hull"].items() if not (k.startswith("bulwark") or k.startswith("freeing"))}
X_AFT, X_STEM = -12.3, 13.5
PORTS = {"length_m": 0.8, "height_m": 0.3, "sill_m": 0.0}
PANELS = 600


def arranged(arrangement, **top):
    return {**OPEN, "name": "arranged", "hull": dict(HULL), "arrangement": arrangement, **top}


ONE_WELL = arranged({"wells": [{"x_aft_m": X_AFT, "x_fore_m": X_STEM, "bulwark_height_m": 1.0,
                                "freeing_ports": PORTS}]})
FORECASTLE = arranged({"forecastle": {"x_aft_m": 2.5, "height_m": 1.8},
                       "wells": [{"x_aft_m": X_AFT, "x_fore_m": 2.5, "bulwark_height_m": 1.0, "freeing_ports": PORTS}]})
TWO_WELLS = arranged({"forecastle": {"x_aft_m": 2.5, "height_m": 1.8},
                      "wells": [{"name": "aft", "x_aft_m": X_AFT, "x_fore_m": -4.0, "bulwark_height_m": 1.0},
                                {"name": "fore", "x_aft_m": -4.0, "x_fore_m": 2.5, "bulwark_height_m": 0.8}]})


@pytest.mark.parametrize("change, field", [
    (lambda a: a["deckhouses"].append({"x_aft_m": -2.0, "x_fore_m": 0.0, "breadth_m": 7.0, "height_m": 2.0}),
     "arrangement.deckhouses[0].breadth_m"),  # wider than the deck
    (lambda a: a["deckhouses"].append({"x_aft_m": -2.0, "x_fore_m": 0.0, "y_centre_m": 2.5, "breadth_m": 2.0,
                                       "height_m": 2.0}),
     "arrangement.deckhouses[0].breadth_m"),  # off centre, over the edge
    (lambda a: a["deckhouses"].append({"x_aft_m": 0.0, "x_fore_m": 4.0, "breadth_m": 2.0, "height_m": 2.0}),
     "arrangement.deckhouses[0].x_fore_m"),  # into the closed forecastle
    (lambda a: a["deckhouses"].append({"x_aft_m": 14.0, "x_fore_m": 15.0, "breadth_m": 1.0, "height_m": 2.0}),
     "arrangement.deckhouses[0].x_aft_m"),  # off the deck
    (lambda a: a["wells"].append({"x_aft_m": -6.0, "x_fore_m": 0.0}), "arrangement.wells[1].x_aft_m"),  # overlap
    (lambda a: a["wells"][0].update(x_fore_m=5.0), "arrangement.wells[0].x_fore_m"),  # under the closed forecastle
    (lambda a: a["wells"][0].update(freeing_ports=[{"x_m": 6.0, "length_m": 0.8, "height_m": 0.3, "side": "port"}]),
     "arrangement.wells[0].freeing_ports[0].x_m"),  # a port outside its well
    (lambda a: a["forecastle"].update(aft_end="half"), "arrangement.forecastle.aft_end"),
    (lambda a: a.update(poop={}), "arrangement.poop"),
])
def test_an_arrangement_that_does_not_fit_is_an_input_error_naming_the_field(change, field):
    d = copy.deepcopy(FORECASTLE)
    d["arrangement"].setdefault("deckhouses", [])
    change(d["arrangement"])
    with pytest.raises(InputError) as e:
        load_vessel(d)
    assert e.value.field == field


def test_bilge_keel_outside_the_hull_and_hull_bulwark_keys_are_refused():
    keel = {"method": "ikeda", "bilge_keels": {"length_m": 8.0, "breadth_m": 0.3, "x_centre_m": 9.0}}
    with pytest.raises(InputError) as e:
        load_vessel({**FORECASTLE, "roll_damping": keel})
    assert e.value.field == "roll_damping.bilge_keels.x_centre_m"
    keel["bilge_keels"]["x_centre_m"] = -2.0  # inside: loads
    load_vessel({**FORECASTLE, "roll_damping": keel})
    with pytest.raises(InputError) as e:
        load_vessel({**FORECASTLE, "hull": {**HULL, "bulwark_height_m": 1.0}})
    assert e.value.field == "hull.bulwark_height_m"


@pytest.fixture(scope="module")
def open_model():
    return build_model(OPEN, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")


@pytest.fixture(scope="module")
def sea():
    return realise(ITTCSpectrum(hs_m=5.0, tz_s=7.0), heading_rad=math.radians(180), duration_s=60.0, seed=11,
                   n_components=60)


def test_one_well_arrangement_is_the_open_well_model_bit_for_bit(open_model, sea):
    one = build_model(ONE_WELL, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")
    a, b = open_model.deck, one.deck
    for name in ("deck_corners_m", "_open_body", "_open_w", "_open_h", "_open_cd", "_open_nr"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(open_model.hull.corners_body, one.hull.corners_body)
    assert one.vanishing_stability_rad == open_model.vanishing_stability_rad
    r0 = simulate(open_model, sea, duration_s=40.0, dt_s=0.05).to_dict()
    r1 = simulate(one, sea, duration_s=40.0, dt_s=0.05).to_dict()
    assert max(r0["deck_water_m3"]) > 0.0  # the record has green water to compare
    assert r0 == r1  # the same floats, bit for bit


def test_a_forecastle_keeps_water_off_the_fore_deck(open_model):
    fc = build_model(FORECASTLE, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")
    cog = np.array(fc.mass.cog_m)
    (well,) = fc.wells
    # no deck panel of the well and no opening of it lies under the forecastle
    assert np.max(well.deck_corners_m[:, :, 0].mean(axis=1) + cog[0]) < 2.5 + 0.6
    assert np.max(well._open_body[:, 0] + cog[0]) < 2.5
    # a sheet of green water 1.5 m over the deck edge forward of x = 5 m, the rest of the sea low
    rest, rot = fc.rest_position_m, np.eye(3)

    def bow_sea(points, g=cog):
        x = points[:, 0] - rest[0] + g[0]
        return np.where(x > 5.0, points[:, 2] * 0 + 10.0, -10.0)

    q_open, _, _ = open_model.deck.rate_and_loads(0.0, open_model.rest_position_m, rot, np.zeros(6), bow_sea)
    q_fc, _, _ = well.rate_and_loads(0.0, rest, rot, np.zeros(6), bow_sea)
    assert q_open > 1.0  # the open well takes it in over the bow bulwark
    assert q_fc == 0.0  # the forecastle deflects it: nothing enters the well
    # and the forecastle adds its weathertight volume to the GZ curve
    assert fc.vanishing_stability_rad is None or fc.vanishing_stability_rad > open_model.vanishing_stability_rad


def test_two_wells_fill_and_drain_independently():
    m = build_model(TWO_WELLS, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")
    aft, fore = m.wells
    cog = np.array(m.mass.cog_m)
    rest, rot = m.rest_position_m, np.eye(3)

    def sea_over(x0, x1):
        def level(points):
            x = points[:, 0] - rest[0] + cog[0]
            return np.where((x > x0) & (x < x1), 10.0, -10.0)
        return level

    assert aft.rate_and_loads(0.0, rest, rot, np.zeros(6), sea_over(-12.0, -5.0))[0] > 0.0
    assert fore.rate_and_loads(0.0, rest, rot, np.zeros(6), sea_over(-12.0, -5.0))[0] == 0.0
    assert fore.rate_and_loads(0.0, rest, rot, np.zeros(6), sea_over(-3.0, 2.0))[0] > 0.0
    assert aft.rate_and_loads(0.0, rest, rot, np.zeros(6), sea_over(-3.0, 2.0))[0] == 0.0
    # calm water, 10 m^3 in the aft well: it drains through its own ports, the fore well stays dry
    r = simulate(m, None, duration_s=20.0, dt_s=0.05, initial_deck_water_m3=10.0)
    w = r.well_water_m3
    assert w.shape[1] == 2 and np.all(w[:, 1] == 0.0)
    assert w[0, 0] == 10.0 and 0.0 <= w[-1, 0] < 5.0
    np.testing.assert_array_equal(r.deck_water_m3, w.sum(axis=1))
    assert "well_water_m3" in r.to_dict()
    py = simulate(m, None, duration_s=20.0, dt_s=0.05, initial_deck_water_m3=10.0, compiled=False)
    np.testing.assert_allclose(py.well_water_m3, w, rtol=1e-9, atol=1e-9)


def test_compiled_multi_well_derivative_equals_the_python_one():
    m = build_model(TWO_WELLS, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")
    s = realise(ITTCSpectrum(hs_m=6.0, tz_s=7.0), heading_rad=math.radians(150), duration_s=100.0, seed=4,
                n_components=40)
    waves = WaveField(s, speed_m_s=0.0)
    dyn = _Dynamics(m, waves, None, 20.0)
    arrays = (stepper.sea_arrays(waves, None, 20.0), stepper.ship_arrays(m, dyn.mass_fixed, float(dyn.weight[2])),
              stepper.work_arrays(m, waves))
    rng = np.random.default_rng(2)
    n = 12 + dyn.n_rad + 2
    wet = 0
    for _ in range(30):
        y = np.zeros(n)
        y[:3] = m.rest_position_m + rng.normal(0, [1.0, 0.5, 0.6])
        y[3:6] = rng.normal(0, [0.4, 0.08, 0.2])
        y[6:12] = rng.normal(0, [0.5, 0.5, 0.8, 0.3, 0.1, 0.1])
        y[-2:] = rng.choice([0.0, 3.0, 20.0], size=2)
        t = float(rng.uniform(25, 90))
        ref, _ = dyn.derivative(t, y)
        out = np.empty(n)
        stepper.derivative(t, y, *arrays, out)
        wet += int(np.count_nonzero(ref[-2:]))
        np.testing.assert_allclose(out, ref, rtol=1e-11, atol=1e-12 * np.abs(ref).max())
    assert wet > 10  # the wells' rates were exercised


def test_a_weathertight_deckhouse_raises_gz_at_large_heel_only():
    house = {"x_aft_m": -4.0, "x_fore_m": 1.0, "breadth_m": 4.0, "height_m": 2.2}
    base = {"wells": [{"x_aft_m": X_AFT, "x_fore_m": X_STEM, "bulwark_height_m": 1.0}]}
    tight = load_vessel(arranged({**base, "deckhouses": [{**house, "weathertight": True}]}))
    leaky = load_vessel(arranged({**base, "deckhouses": [{**house, "weathertight": False}]}))
    assert leaky.stability_mesh is leaky.hull.mesh  # an open deckhouse counts for nothing
    phi = np.radians([10.0, 20.0, 50.0, 60.0, 70.0, 80.0])
    g_t = gz_curve(tight.stability_mesh, 2.24, phi, draft_m=tight.draft_m).gz_m
    g_l = gz_curve(leaky.stability_mesh, 2.24, phi, draft_m=leaky.draft_m).gz_m
    assert abs(g_t[0] - g_l[0]) < 1e-6  # the deck edge is dry at 10 deg: nothing changes
    assert np.all(g_t[2:] > g_l[2:] + 0.02)  # once the deckhouse immerses it adds righting lever
    # a weathertight deckhouse also keeps the well's water out: its deck is no part of the well
    mt = build_model(tight, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")
    ml = build_model(leaky, hull_panels=PANELS, hydrodynamics=False, roll_damping="critical_fraction")
    from solvers.seakeeping.run import model_deck_capacity_m3
    assert model_deck_capacity_m3(mt) < model_deck_capacity_m3(ml)


def test_the_engine_carries_the_forecastle_buoyancy_its_gz_curve_counts():
    """A heeling moment of GZ(40 deg) W from the GZ curve with the forecastle counted heels the
    engine's ship to 40 deg: the block's sides and top are in the engine's hull. (Without them the
    moment would exceed the hull's largest GZ and capsize it.) No well: the deck drains at once."""
    from solvers.constants import G_M_S2

    arr = load_vessel("fishing-24").definition["arrangement"]
    v = load_vessel(arranged({"forecastle": arr["forecastle"]}))
    kg = 2.24
    m = build_model(v, kg_m=kg, hydrodynamics=False, hull_panels=1200, roll_damping="critical_fraction")
    assert m.deck is None
    m.roll_damping_linear_n_m_s = 2.0 * math.sqrt(m.mass.inertia_kg_m2[0, 0] * m.mass.mass_kg * G_M_S2 * m.gm_m)
    phi = np.radians(np.arange(0, 61, 2.0))
    with_fc = gz_curve(v.stability_mesh, kg, phi, draft_m=v.draft_m, lcg_m=m.mass.cog_m[0])
    hull = gz_curve(v.hull.mesh, kg, phi, draft_m=v.draft_m, lcg_m=m.mass.cog_m[0])
    target = math.radians(40.0)
    gz = float(with_fc.gz_at(target))
    assert gz > 1.1 * float(hull.gz_m.max())
    moment = gz * m.mass.mass_kg * G_M_S2
    ramp, hold = 40.0, 25.0
    res = simulate(m, duration_s=ramp + hold, dt_s=0.05,
                   external_load=lambda t: np.array([0.0, 0.0, 0.0, moment * min(t / ramp, 1.0), 0.0, 0.0]))
    assert not res.capsized
    heel = float(np.mean(res.motions[res.t_s > ramp + hold - 5, 3]))
    # the engine's 1200 structured panels against the fine hull's GZ: 2 %, as test_model's 15-deg case
    assert heel == pytest.approx(target, rel=0.02)
    # the same moment on the hull alone (no arrangement, no bulwark: its deck in the shell) capsizes it
    bare = {k: val for k, val in OPEN.items() if k != "roll_damping"}
    bare = build_model({**bare, "name": "bare", "hull": {**HULL, "bulwark_height_m": 0.0}}, kg_m=kg,
                       hydrodynamics=False, hull_panels=1200, roll_damping="critical_fraction")
    bare.roll_damping_linear_n_m_s = m.roll_damping_linear_n_m_s
    r0 = simulate(bare, duration_s=ramp + hold, dt_s=0.05,
                  external_load=lambda t: np.array([0.0, 0.0, 0.0, moment * min(t / ramp, 1.0), 0.0, 0.0]))
    assert r0.stability_failure_time_s is not None and np.max(np.abs(r0.motions[:, 3])) > math.radians(60.0)
