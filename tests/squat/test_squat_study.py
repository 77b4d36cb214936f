"""Squat study: seed case (paper Table 2), symmetry, signs, allowable speed,
bad input, CLI. Coarse meshes to stay fast; the fine study is
benchmarks/squat.py and docs/validation/squat_convergence.py."""
import json
import math

import pytest

from solvers.errors import InputError, LimitError
from solvers.hull.analytic import sphere, wigley
from solvers.squat import (
    DoubleBodySolver,
    RectangularCanal,
    allowable_speed,
    run_squat_study,
    shallow_water_factor,
    sinkage_trim,
)

SEED_CANAL = {"width_m": 600.0, "depth_m": 19.65}
SEED_OFFSETS = [0.0, 75.0, 150.0, 225.0]
# Table 2 of the paper (physics.md part B), 1 m/s
T2_SINKAGE_M = [13.49e-3, 13.69e-3, 14.64e-3, 18.72e-3]
T2_F2_N = [0.0, 8.571e3, 30.82e3, 135.5e3]
T2_HEEL_RAD = [-0.02e-6, -9.793e-6, -34.77e-6, -152.6e-6]
T2_F3_N = [-2.246e6, -2.280e6, -2.438e6, -3.111e6]
T2_F5_NM = [21.06e6, 21.39e6, 22.67e6, 25.93e6]
T2_TRIM_RAD = [11.88e-6, 12.06e-6, 13.04e-6, 18.89e-6]


@pytest.fixture(scope="module")
def seed_study():
    return run_squat_study("mega-jumbo", SEED_CANAL, SEED_OFFSETS, gm_m=5.0, mesh="coarse")


def test_table2_signs_reproduce_the_papers_sinkage_and_trim():
    """Our sign conventions applied to the paper's own forces give its sinkage/trim."""
    for f3, f5, s_ref, t_ref in zip(T2_F3_N, T2_F5_NM, T2_SINKAGE_M, T2_TRIM_RAD, strict=True):
        s, t = sinkage_trim(f3, f5, 16902.0, -277919.0, 1.38e8)
        assert s == pytest.approx(s_ref, rel=0.015)
        assert t == pytest.approx(t_ref, rel=0.03)


def test_seed_case_against_table2(seed_study):
    """The issue's criteria that hold: growth of sinkage with offset within
    5 %, trim by the head, growth of side force and heel within 25 %. The
    absolute sinkage is the separate test below."""
    r = seed_study["results"]
    s = [x["sinkage_m"] for x in r]
    for k in range(4):
        assert s[k] / s[0] == pytest.approx(T2_SINKAGE_M[k] / T2_SINKAGE_M[0], rel=0.05)
        assert r[k]["trim_rad"] > 0  # by the head
        assert r[k]["sinkage_fore_m"] > r[k]["sinkage_aft_m"]
    f2 = [x["F2_N"] for x in r]
    phi = [x["heel_rad"] for x in r]
    assert f2[2] / f2[1] == pytest.approx(T2_F2_N[2] / T2_F2_N[1], rel=0.25)
    assert f2[3] / f2[2] == pytest.approx(T2_F2_N[3] / T2_F2_N[2], rel=0.25)
    assert phi[3] / phi[2] == pytest.approx(T2_HEEL_RAD[3] / T2_HEEL_RAD[2], rel=0.25)
    assert all(x > 0 for x in f2[1:]) and all(x < 0 for x in phi[1:])  # toward the near (port) wall
    for x in r:
        smax = x["sinkage_m"] + abs(x["trim_rad"]) * 364.9 / 2 + abs(x["heel_rad"]) * 57.0 / 2
        assert x["sinkage_max_m"] == pytest.approx(smax)
        assert x["keel_clearance_m"] == pytest.approx(19.65 - 17.0 - smax)


@pytest.mark.xfail(strict=True, reason=(
    "absolute sinkage is 20-23 % above Table 2 (coarse 16.22 mm, converged 16.64 mm vs 13.49 mm at the centre "
    "line; docs/validation/squat_convergence.md), beyond the issue's 20 %, since the bulb was faired into the stem "
    "(the old notched bow gave 15.98 mm by a sliver-panel artefact). Not tuned: Table 2's centre-line sinkage is below "
    "the open-water value (Tuck 13.8 mm, ours 13.94 mm) although a canal can only add sinkage; real container lines "
    "(DTC, KCS, FHR) stretched to the paper's ship give 1.18-1.24 x Table 2, and a plainly truncated image series "
    "reproduces Table 2 (docs/validation/squat.md, squat_table2_consistency.md, squat_slender_body.md). strict: this "
    "test fails the suite if the sinkage comes back within 20 %"))
def test_seed_case_absolute_sinkage_within_20_percent_of_table2(seed_study):
    for x, ref in zip(seed_study["results"], T2_SINKAGE_M, strict=True):
        assert x["sinkage_m"] == pytest.approx(ref, rel=0.20)


def test_centre_line_is_symmetric(seed_study):
    r0 = seed_study["results"][0]
    scale = abs(r0["F3_N"])
    assert abs(r0["F2_N"]) < 1e-8 * scale
    assert abs(r0["F4_Nm"]) < 1e-8 * scale * 57.0
    assert abs(r0["F6_Nm"]) < 1e-8 * scale * 364.9
    assert set(seed_study) >= {"n_panels", "n_unknowns", "timings_s", "results"}
    assert seed_study["timings_s"]["total"] > 0
    json.dumps(seed_study)


def test_speed_scaling_and_shallow_water_factor():
    a = run_squat_study("mega-jumbo", SEED_CANAL, [150.0], speed_m_s=1.0, gm_m=5.0, mesh="coarse")["results"][0]
    b = run_squat_study("mega-jumbo", SEED_CANAL, [150.0], speed_m_s=5.0, gm_m=5.0, mesh="coarse",
                        required_ukc_m=1.0)["results"][0]
    assert b["sinkage_m"] == pytest.approx(25 * a["sinkage_m"], rel=1e-9)
    assert b["F2_N"] == pytest.approx(25 * a["F2_N"], rel=1e-9)
    fnh = 5.0 / math.sqrt(9.81 * 19.65)
    assert b["shallow_water_factor"] == pytest.approx(1 / math.sqrt(1 - fnh**2))
    u = b["allowable_speed_m_s"]
    # at the allowable speed the corrected deepest-corner clearance is exactly 1 m
    fac = shallow_water_factor(u, 19.65)
    assert 19.65 - 17.0 - a["sinkage_max_m"] * u * u * fac == pytest.approx(1.0, abs=1e-9)
    assert b["side_force_at_allowable_N"] == pytest.approx(a["F2_N"] * u * u * fac)


def test_allowable_speed_limits():
    assert allowable_speed(0.02, 2.65, 3.0, 19.65) == (0.0, "static_clearance")
    u, why = allowable_speed(1e-6, 2.65, 0.1, 19.65)
    assert why == "depth_froude" and u == pytest.approx(0.7 * math.sqrt(9.81 * 19.65))
    u, why = allowable_speed(0.02, 2.65, 1.0, math.inf)
    assert why == "keel_clearance" and u == pytest.approx(math.sqrt(1.65 / 0.02))


@pytest.mark.parametrize("canal, offsets, kw, field", [
    ({"width_m": 50.0, "depth_m": 19.65}, [0.0], {}, "canal.width_m"),
    ({"width_m": 600.0, "depth_m": 17.0}, [0.0], {}, "canal.depth_m"),
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0, 280.0], {}, "offsets_m[1]"),
    ({"width_m": 600.0, "depth_m": 19.65}, [float("nan")], {}, "offsets_m[0]"),
    ({"width_m": -600.0, "depth_m": 19.65}, [0.0], {}, "canal.width_m"),
    ({"width_m": 600.0, "depth_m": "deep"}, [0.0], {}, "canal.depth_m"),
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0], {"speed_m_s": 0.0}, "speed_m_s"),
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0], {"speed_m_s": math.inf}, "speed_m_s"),
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0], {"speed_m_s": 9.8}, "speed_m_s"),  # F_nh 0.706
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0], {"gm_m": -1.0}, "gm_m"),
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0], {"mesh": "ultra"}, "mesh"),
    ({"width_m": 600.0, "depth_m": 19.65}, [0.0], {"required_ukc_m": -1.0}, "required_ukc_m"),
])
def test_bad_input_names_the_field(canal, offsets, kw, field):
    with pytest.raises(InputError) as e:
        run_squat_study("mega-jumbo", canal, offsets, **kw)
    assert e.value.field == field


def test_infinite_canal_accepted_and_panel_limit():
    out = run_squat_study("mega-jumbo", {"width_m": "inf", "depth_m": float("inf")}, [0.0, 100.0], gm_m=5.0,
                          mesh="coarse")
    r0, r1 = out["results"]
    assert r0["sinkage_m"] == pytest.approx(r1["sinkage_m"], rel=1e-12)  # no walls: offset is irrelevant
    assert r0["shallow_water_factor"] == 1.0
    assert r0["keel_clearance_m"] is None  # infinite, JSON null
    json.dumps(out, allow_nan=False)
    with pytest.raises(LimitError) as e:
        DoubleBodySolver(sphere(1.0, 40, below_waterline=False), unbounded=True)
    assert e.value.field == "mesh"


def test_mesh_convergence_richardson_on_wigley():
    """Sinkage force of a Wigley hull in a canal converges with the panel size;
    the Richardson estimate from three densities brackets the finest."""
    canal = RectangularCanal(60.0, 8.0)
    f3 = []
    for nx, nz in ((16, 4), (24, 6), (36, 9)):  # refinement ratio 1.5
        m = wigley(100.0, 10.0, 6.25, 10.0, nx, nz, below_waterline=True)
        f3.append(DoubleBodySolver(m, canal).solve(offset_m=10.0).forces(1000.0)[2])
    d1, d2 = f3[1] - f3[0], f3[2] - f3[1]
    assert abs(d2) < abs(d1)  # converging
    p = math.log(abs(d1 / d2)) / math.log(1.5)
    assert p > 0.8  # observed order (formally 2 for constant panels on smooth hulls, ~1 with the gradient)
    extrap = f3[2] + d2 / (1.5**p - 1)
    assert abs(extrap - f3[2]) < 0.02 * abs(f3[2])


def test_cli_json_and_errors(capsys):
    from app.cli import main

    rc = main(["squat", "--vessel", "mega-jumbo", "--canal-width-m", "600", "--depth-m", "19.65",
               "--offsets-m", "0,150", "--gm-m", "5", "--mesh", "coarse", "--required-ukc-m", "1", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["offset_m"] for r in out["results"]] == [0.0, 150.0]
    assert "allowable_speed_m_s" in out["results"][1]
    rc = main(["squat", "--vessel", "mega-jumbo", "--canal-width-m", "600", "--depth-m", "15",
               "--offsets-m", "0", "--mesh", "coarse"])
    assert rc == 2
    assert "canal.depth_m" in capsys.readouterr().err


def test_allowable_speed_curve_to_the_wall_margin():
    from solvers.squat import allowable_speed_curve

    out = allowable_speed_curve("mega-jumbo", SEED_CANAL, 1.0, n_offsets=3, gm_m=5.0, mesh="coarse")
    ys = [c["offset_m"] for c in out["curve"]]
    assert ys[0] == 0.0 and ys[-1] == pytest.approx(300.0 - 28.5 - 0.25 * 57.0)
    u = [c["allowable_speed_m_s"] for c in out["curve"]]
    limit = out["speed_limit_m_s"]  # 0.9 x Schijf's critical speed (9.16 m/s here)
    assert limit == pytest.approx(0.9 * out["critical_speed_m_s"])
    # closer to the wall, more squat, lower speed; towards the centre line the
    # clearance would allow more than the section's speed limit, which caps it
    assert limit >= u[0] >= u[1] > u[2] > 0
    why = [c["allowable_speed_limited_by"] for c in out["curve"]]
    assert why[2] == "keel_clearance" and all(w in ("keel_clearance", "speed_limit") for w in why)
    assert all((w == "speed_limit") == (x == limit) for w, x in zip(why, u, strict=True))
    assert out["curve"][2]["side_force_at_allowable_N"] > 0
