"""fairway seakeeping run: the JSON statistics block and bad input."""
import json
import subprocess
import sys

import pytest

FAIRWAY = [sys.executable, "-m", "app.cli"]


def run(*args, env=None):
    return subprocess.run([*FAIRWAY, "seakeeping", *args], capture_output=True, text=True, timeout=600, env=env)


def test_run_prints_the_statistics_block(tmp_path):
    ts = tmp_path / "ts.csv"
    p = run("run", "--vessel", "fishing-24", "--kg-m", "2.24", "--speed-kn", "6", "--hs-m", "2", "--tz-s", "6",
            "--heading-deg", "90", "--duration-s", "90", "--seed", "1", "--no-hydrodynamics", "--hull-panels", "600",
            "--dt-s", "0.1", "--json", "--timeseries", str(ts))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    for key in ("zr_m0_m2", "roll_m0_rad2", "n_roll_periods", "n_deck_wetting", "n_water_events", "zr_extreme_m",
                "roll_extreme_deg", "weibull_eta_m3", "weibull_xi", "vm_m3", "capsized", "capsize_time_s",
                "stability_failure", "realtime_factor", "deck_capacity_m3", "vm_exceeds_deck_capacity"):
        assert key in out, key
    assert 50.0 < out["deck_capacity_m3"] < 200.0  # fishing-24's well at 600 panels, ~104 m^3
    assert out["vm_exceeds_deck_capacity"] is (None if out["vm_m3"] is None else out["vm_m3"] > out["deck_capacity_m3"])
    assert out["roll_m0_rad2"] > 0 and out["n_roll_periods"] >= 3
    assert out["capsized"] is False
    assert out["n_wave_components"] == 200  # the default of solvers.waves.realise
    lines = ts.read_text().splitlines()
    assert lines[0].startswith("t_s,wave_elevation_m,surge_m")
    assert len(lines) > 800


@pytest.mark.parametrize("args, field", [
    (["--hs-m", "9", "--tz-s", "5"], "hs_m"),
    (["--hs-m", "-1", "--tz-s", "6"], "hs_m"),
    (["--hs-m", "2", "--tz-s", "0"], "tz_s"),
])
def test_bad_sea_states_name_the_field(args, field):
    p = run("run", "--vessel", "fishing-24", "--kg-m", "2.24", *args, "--heading-deg", "90", "--seed", "1", "--json")
    assert p.returncode == 2
    assert field in p.stderr


def test_kg_with_no_positive_righting_lever_is_refused():
    p = run("run", "--vessel", "fishing-24", "--kg-m", "4.5", "--hs-m", "2", "--tz-s", "6", "--heading-deg", "90",
            "--seed", "1", "--no-hydrodynamics", "--json")
    assert p.returncode == 2
    assert "kg_m" in p.stderr


def test_too_few_wave_components_are_refused():
    p = run("run", "--vessel", "fishing-24", "--kg-m", "2.24", "--hs-m", "2", "--tz-s", "6", "--heading-deg", "90",
            "--seed", "1", "--no-hydrodynamics", "--hull-panels", "600", "--components", "8", "--json")
    assert p.returncode == 2
    assert "n_components" in p.stderr
