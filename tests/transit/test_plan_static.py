"""A route without waves: the windows are exactly where the tide clears the static criterion;
the squat per leg is the squat study of the same case; a second plan with another tide and
window within the solved levels solves nothing.

Two legs: a deep rectangular one (never limiting) then a polyline trapezoid entered
after the first leg's time, with a tide lag. The criterion's minimum net clearance is set
to the net clearance at a lattice level z* = 2 m of the second leg, computed here from an
independent squat study of the section at that level (written out by hand), so that by
monotony (more tide, more clearance) a departure goes exactly when the lowest tide over
its time in the second leg is at least z*."""
import math

import numpy as np
import pytest

import solvers.transit.squat_grid as squat_grid
from solvers.squat import run_squat_study
from solvers.transit import TransitPlan, load_transit, parse_utc

from ._cases import base, hours, series_tide

DEPTH2 = 18.6
BANK = [[-320.0, 0.0], [-220.0, -DEPTH2], [220.0, -DEPTH2], [320.0, 0.0]]
LAG2 = 1200.0
Z_STAR = 2.0


def _section_at(level):
    """The trapezoid with the water ``level`` above chart datum, by hand: banks extended."""
    dy = 100.0 * level / DEPTH2
    d = DEPTH2 + level
    return {"points_y_z_m": [[-320.0 - dy, 0.0], [-220.0, -d], [220.0, -d], [320.0 + dy, 0.0]]}


def _definition(tide=None, start_h=1.0, end_h=7.0, min_net=0.3):
    d = base()
    d["route"] = [
        {"name": "deep", "length_m": 4000.0, "speed_m_s": 4.0, "allowance_m": 0.3,
         "canal": {"width_m": 800.0, "depth_m": 22.0}},
        {"name": "trench", "length_m": 6000.0, "speed_m_s": 3.0, "allowance_m": 0.4, "offset_m": 15.0,
         "tide_lag_s": LAG2, "canal": {"points_y_z_m": BANK}},
    ]
    if tide is not None:
        d["tide"] = tide
    d["departures"] = {"start_utc": hours(start_h), "end_utc": hours(end_h), "step_s": 600.0}
    d["criterion"] = {"max_p_touch": 1e-4, "min_net_ukc_m": min_net}
    return d


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    cache = tmp_path_factory.mktemp("transit-cache")
    import solvers.squat.panelled_canal as panelled_canal

    mp = pytest.MonkeyPatch()
    mp.setattr(panelled_canal, "MAX_CANAL_PANELS", 1000)  # as tests/squat/test_polyline_canal_study.py
    try:
        before = squat_grid.SOLVE_COUNT["squat"]
        plan = TransitPlan(_definition(), cache_dir=cache)
        n_first = squat_grid.SOLVE_COUNT["squat"] - before
        study = run_squat_study(plan.vessel, _section_at(Z_STAR), [15.0], speed_m_s=3.0, gm_m=5.0, mesh="coarse")
        deep = run_squat_study(plan.vessel, {"width_m": 800.0, "depth_m": 23.0}, [0.0], speed_m_s=4.0, gm_m=5.0,
                               mesh="coarse")
        yield plan, study["results"][0], deep["results"][0], cache, n_first, mp
    finally:
        mp.undo()


def test_squat_per_leg_is_the_squat_study(solved):
    plan, trench, deep, *_ = solved
    for lm, ref, level in ((plan.legs[1], trench, Z_STAR), (plan.legs[0], deep, 1.0)):
        i = int(np.flatnonzero(np.isclose(lm.squat.levels_m, level))[0])
        got = lm.squat.results[i]
        for k in ("sinkage_m", "trim_rad", "heel_rad", "sinkage_max_m"):
            assert got[k] == pytest.approx(ref[k], rel=1e-12, abs=1e-15), k
        s, t, phi = lm.squat.at(np.array([level]))
        assert (s[0], t[0], phi[0]) == pytest.approx((ref["sinkage_m"], ref["trim_rad"], ref["heel_rad"]), rel=1e-12)


def _net_at_z_star(plan, ref):
    """Net clearance of leg 2 at level z* from the study's squat at the reported keel points."""
    lm = plan.legs[1]
    worst = math.inf
    for p in plan.result()["legs"][1]["keel_points"]:
        sink = ref["sinkage_m"] + ref["trim_rad"] * p["x_m"] - ref["heel_rad"] * p["y_m"]
        worst = min(worst, DEPTH2 + Z_STAR - p["draught_m"] - lm.leg.allowance_m - sink)
    return worst


def test_windows_are_where_the_tide_clears_the_static_criterion(solved):
    plan, ref, *_ = solved
    net = _net_at_z_star(plan, ref)
    tr = load_transit(_definition(min_net=net))
    plan2 = TransitPlan(tr, cache_dir=solved[3])
    out = plan2.result()
    dep = tr.departures_s
    enter = dep + 4000.0 / 4.0 - LAG2
    leave = enter + 6000.0 / 3.0
    expected = []
    for a, b in zip(enter, leave, strict=True):
        ts = np.concatenate([np.arange(a, b, 1.0), [b]])
        expected.append(bool(tr.tide.level_m(ts).min() >= Z_STAR))
    got = [d["go"] for d in out["departures"]]
    assert got == expected
    assert 0 < sum(expected) < len(expected)  # the case has both
    assert all(d["p_touch"] == 0.0 for d in out["departures"])  # no waves, keel clear of the bed
    # windows: the runs of expected departures
    runs, k = [], 0
    while k < len(expected):
        if expected[k]:
            j = k
            while j + 1 < len(expected) and expected[j + 1]:
                j += 1
            runs.append((dep[k], dep[j]))
            k = j + 1
        else:
            k += 1
    assert [(parse_utc("o", w["open_utc"]), parse_utc("c", w["close_utc"])) for w in out["windows"]] == runs
    limiting = {d["limiting_leg"] for d in out["departures"]}
    assert limiting == {"trench"}


def test_second_plan_with_another_tide_and_window_solves_nothing(solved):
    plan, _, _, cache, n_first, _ = solved
    assert n_first == len(plan.legs[0].squat.levels_m) + len(plan.legs[1].squat.levels_m)
    before = squat_grid.SOLVE_COUNT["squat"]
    tide = series_tide([0.5, 1.2, 2.0, 2.7, 2.5, 1.9, 1.1, 0.6, 0.4, 0.9, 1.6, 2.3, 2.6])  # within 0..3 m
    other = TransitPlan(_definition(tide=tide, start_h=2.0, end_h=8.0), cache_dir=cache)
    other.result()
    assert squat_grid.SOLVE_COUNT["squat"] == before
    assert list(other.legs[1].squat.levels_m) == list(plan.legs[1].squat.levels_m)


def test_max_draught_predictor_is_where_the_criterion_binds(solved):
    """The bisection with the plan's squat held fixed (the re-solved answer is
    tests/transit/test_max_draught.py)."""
    plan, *_ = solved
    tr = plan.transit
    d0 = float(tr.departures_s[3])
    inc, r = plan._frozen_increase(d0)
    # without waves the binding rule is the net clearance: it lands on min_net_ukc_m
    assert float(r["min_net_ukc_m"][0]) == pytest.approx(tr.min_net_ukc_m, abs=2e-3)
    assert plan.evaluate([d0], inc)["go"][0]
    assert not plan.evaluate([d0], inc + 0.01)["go"][0]
