"""Campaign definitions: validation naming fields, cell order, seeds, budget,
and one tiny realisation run twice (bit-for-bit reproducible)."""
import copy
import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest

from solvers.errors import InputError, LimitError
from solvers.seakeeping.campaign import MAX_SIMULATED_S, load_campaign, run_campaign_realisation

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]

BASE = {
    "name": "test", "vessel": "fishing-24", "speed_kn": 6,
    "loadings_kg_m": [2.24, 3.04],
    "sea_states": [{"hs_m": 5, "tz_s": 7}, {"tz_s": 6, "hs_m_range": [2, 4, 1]}],
    "headings_deg": [0, 90, 180], "realisations_per_cell": 2, "duration_s": 1000, "seed": 11,
    "criteria": {"roll_limit_deg": 40, "vm_limit_m3": 20},
}


def defn(**changes):
    d = copy.deepcopy(BASE)
    for k, v in changes.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return d


def test_cells_in_the_documented_order_and_round_trip():
    c = load_campaign(defn())
    assert len(c.cells) == 2 * 4 * 3 and [x.index for x in c.cells] == list(range(24))
    coords = [(x.kg_m, x.hs_m, x.tz_s, x.heading_deg) for x in c.cells]
    assert coords[:4] == [(2.24, 5.0, 7.0, 0.0), (2.24, 5.0, 7.0, 90.0), (2.24, 5.0, 7.0, 180.0),
                          (2.24, 2.0, 6.0, 0.0)]
    assert coords[12] == (3.04, 5.0, 7.0, 0.0)
    assert c.total_simulated_s == 24 * 2 * 1000.0 and c.n_realisations == 48
    assert c.options == {"dt_s": 0.125, "hull_panels": 1200, "wetted_panels": 500, "hydrodynamics": True,
                         "n_wave_components": 200, "roll_damping": "vessel"}
    assert c.criteria["exposure_s"] == 10800.0 and c.criteria["risk"] == 0.01
    again = load_campaign(json.loads(json.dumps(c.to_dict())))
    assert again.cells == c.cells and again.to_dict() == c.to_dict()


def test_seeds_are_reproducible_distinct_and_from_the_seed_sequence():
    a, b = load_campaign(defn()), load_campaign(defn())
    seeds = {a.seed_for(i, r) for i in range(len(a.cells)) for r in range(2)}
    assert len(seeds) == 48 and all(0 <= s < 2 ** 63 for s in seeds)
    assert a.seed_for(5, 1) == b.seed_for(5, 1)
    ss = np.random.SeedSequence(entropy=11, spawn_key=(5, 1))
    assert a.seed_for(5, 1) == int(ss.generate_state(1, dtype=np.uint64)[0]) >> 1
    assert load_campaign(defn(seed=12)).seed_for(5, 1) != a.seed_for(5, 1)
    # more realisations per cell keep the seeds of the first ones
    assert load_campaign(defn(realisations_per_cell=5)).seed_for(5, 1) == a.seed_for(5, 1)
    with pytest.raises(InputError) as e:
        a.seed_for(24, 0)
    assert e.value.field == "cell_index"


def test_budget_is_refused_with_the_figure_and_the_limit():
    with pytest.raises(LimitError) as e:
        load_campaign(defn(realisations_per_cell=31))  # 24 x 31 x 1000 s = 744 000 s
    assert e.value.field == "realisations_per_cell"
    assert "744000" in e.value.rule and f"{MAX_SIMULATED_S:.0f}" in e.value.rule
    load_campaign(defn(realisations_per_cell=30))  # 720 000 s: at the budget


@pytest.mark.parametrize("change, field", [
    ({"speed_kn": -1}, "speed_kn"),
    ({"seed": 1.5}, "seed"),
    ({"seed": True}, "seed"),
    ({"colour": "red"}, "colour"),
    ({"vessel": "no-such-ship"}, "vessel"),
    ({"vessel": {"name": "x", "draft_m": 2}}, "vessel.lpp_m"),
    ({"headings_deg": [0, 0]}, "headings_deg"),
    ({"headings_deg": [0, 400]}, "headings_deg[1]"),
    ({"loadings_kg_m": [2.24, -1]}, "loadings_kg_m[1]"),
    ({"loadings_kg_m": [2.24, 3.17]}, "loadings_kg_m[1]"),  # KM of fishing-24 is 3.167 m: GM < 0
    ({"vessel": "mega-jumbo"}, "vessel"),  # Lpp 364.9 m: no small vessel
    ({"sea_states": [{"hs_m": 9, "tz_s": 5}]}, "sea_states[0].hs_m"),
    ({"sea_states": [{"hs_m": 2}]}, "sea_states[0].tz_s"),
    ({"sea_states": [{"tz_s": 6, "hs_m_range": [2, 4]}]}, "sea_states[0].hs_m_range"),
    ({"sea_states": [{"tz_s": 6, "hs_m_range": [2, 4, 0.7]}]}, "sea_states[0].hs_m_range"),
    ({"sea_states": [{"tz_s": 6, "hs_m": 2, "hs_m_range": [2, 4, 1]}]}, "sea_states[0].hs_m"),
    ({"sea_states": [{"hs_m": 2, "tz_s": 6}, {"tz_s": 6, "hs_m_range": [1, 3, 1]}]}, "sea_states"),
    ({"duration_s": 60}, "duration_s"),
    ({"realisations_per_cell": 0}, "realisations_per_cell"),
    ({"criteria": {}}, "criteria"),
    ({"criteria": {"roll_limit_deg": 40, "risk": 1.5}}, "criteria.risk"),
    ({"criteria": {"capsize_probability_limit": 1.0}}, "criteria.capsize_probability_limit"),
    ({"criteria": {"roll_limit_deg": 40, "exposure_h": 3}}, "criteria.exposure_h"),
    ({"criteria": {"roll_limit_deg": 40, "zr_reading": "paper"}}, "criteria.zr_reading"),
    ({"options": {"dt_s": 0}}, "options.dt_s"),
    ({"options": {"hull_panels": 1e6}}, "options.hull_panels"),
    ({"options": {"hydrodynamics": "no"}}, "options.hydrodynamics"),
    ({"options": {"n_wave_components": 15}}, "options.n_wave_components"),
    ({"options": {"roll_damping": "five-percent"}}, "options.roll_damping"),
    ({"options": {"n_wave_components": 10_001}}, "options.n_wave_components"),
    ({"options": {"n_wave_components": 200.5}}, "options.n_wave_components"),
    ({"tables": [{"name": "a", "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 2, "tz_s": 6}]}]}, "loadings_kg_m"),
])
def test_bad_definitions_name_the_field(change, field):
    with pytest.raises(InputError) as e:
        load_campaign(defn(**change))
    assert e.value.field == field, e.value


def test_missing_keys_are_named():
    for key in ("vessel", "seed", "criteria", "sea_states"):
        with pytest.raises(InputError) as e:
            load_campaign(defn(**{key: None}))
        assert e.value.field == key


def test_seed_table1_campaign_file():
    c = load_campaign(ROOT / "campaigns" / "seed-table1.json")
    assert len(c.cells) == 63 and c.realisations_per_cell == 1 and c.duration_s == 1000.0
    assert c.total_simulated_s == 63_000.0 and c.speed_kn == 6.0
    assert [(t["name"], t["loadings_kg_m"]) for t in c.tables] == [
        ("North Sea, KG 2.24 m", [2.24]), ("Baltic, KG 2.24 m", [2.24]), ("Baltic, KG 3.04 m", [3.04])]
    assert {(x.hs_m, x.tz_s) for x in c.cells} == {(5, 7), (6, 8), (7, 9), (2, 6), (3, 6), (4, 6)}
    assert c.headings_deg == (0, 30, 60, 90, 120, 150, 180)


TINY = {"vessel": "fishing-24", "speed_kn": 6, "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 1.0, "tz_s": 4.0}],
        "headings_deg": [90], "realisations_per_cell": 1, "duration_s": 61, "seed": 3,
        "options": {"hydrodynamics": False, "hull_panels": 600, "dt_s": 0.1}, "criteria": {"roll_limit_deg": 30}}


def test_a_realisation_is_reproducible_and_json():
    c = load_campaign(TINY)
    a = run_campaign_realisation(c, 0, 0)
    b = run_campaign_realisation(load_campaign(TINY), 0, 0)
    for key in ("zr_m0_m2", "n_deck_wetting", "roll_m0_rad2", "n_roll_periods", "record_s", "water_maxima_m3",
                "capsized", "capsize_time_s", "stability_failure", "stability_failure_time_s", "wall_s",
                "cell_index", "realisation_index", "seed", "roll_extreme_deg", "vm_m3", "deck_capacity_m3",
                "vm_exceeds_deck_capacity"):
        assert key in a, key
    assert 50.0 < a["deck_capacity_m3"] < 200.0  # fishing-24's well: ~104 m^3 at 600 panels
    assert a["vm_exceeds_deck_capacity"] is (None if a["vm_m3"] is None else a["vm_m3"] > a["deck_capacity_m3"])
    assert a["seed"] == c.seed_for(0, 0) and (a["cell_index"], a["realisation_index"]) == (0, 0)
    assert a["roll_m0_rad2"] > 0 and a["n_roll_periods"] >= 3 and a["record_s"] == pytest.approx(41.0, abs=0.2)
    assert a["exposure_s"] == 10800.0
    volatile = {"wall_s", "realtime_factor"}
    assert {k: v for k, v in a.items() if k not in volatile} == {k: v for k, v in b.items() if k not in volatile}
    json.dumps(a, allow_nan=False)


# ------------------------------------------------------------------ CLI

def test_cli_validate_prints_the_normalised_definition(tmp_path, capsys):
    from app.cli import main

    f = tmp_path / "c.json"
    f.write_text(json.dumps(defn()))
    assert main(["campaign", "validate", str(f)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n_cells"] == 24 and out["total_simulated_s"] == 48_000.0 and out["max_simulated_s"] == MAX_SIMULATED_S
    assert out["campaign"]["tables"][0]["sea_states"][1:] == [{"hs_m": h, "tz_s": 6.0} for h in (2.0, 3.0, 4.0)]
    f.write_text(json.dumps(defn(realisations_per_cell=100)))
    assert main(["campaign", "validate", str(f)]) == 2
    err = capsys.readouterr().err
    assert "realisations_per_cell" in err and "2400000" in err


def test_cli_run_on_two_workers(tmp_path):
    import subprocess
    import sys

    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(TINY))
    out_dir = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "app.cli", "campaign", "run", str(f), "--realisations", "2",
                        "--workers", "2", "--json", "--out", str(out_dir)],
                       capture_output=True, text=True, timeout=300, env={**__import__("os").environ,
                                                                          "OMP_NUM_THREADS": "1"})
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    (cell,) = out["cells"]
    for key in ("kg_m", "hs_m", "tz_s", "heading_deg", "zr_extreme_m", "roll_extreme_deg", "vm_m3",
                "capsized_fraction", "stability_failure_fraction", "roll_extreme_lower_deg", "roll_extreme_upper_deg",
                "capsized_fraction_upper", "deck_capacity_m3", "vm_exceeds_deck_capacity"):
        assert key in cell, key
    assert cell["deck_capacity_m3"] > 0.0
    assert cell["n_realisations"] == 2 and cell["roll_extreme_lower_deg"] <= cell["roll_extreme_upper_deg"]
    assert len(out["limits"]) == 1 and out["limits"][0]["status"] in ("bounded_above", "bounded_below", "extrapolated")
    assert "realisations 2/2" in p.stderr and "left" in p.stderr
    records = [json.loads(x) for x in (out_dir / "records.jsonl").read_text().splitlines()]
    assert sorted(r["realisation_index"] for r in records) == [0, 1]
    # the pooled cell is what the library gives from the same records: the pool changed nothing
    from solvers.stats.campaign import summarise_cell

    c = load_campaign(json.loads((out_dir / "campaign.json").read_text()))
    again = summarise_cell(c, c.cells[0], sorted(records, key=lambda r: r["realisation_index"]))
    assert again == cell
    assert (out_dir / "cells.csv").read_text().startswith("cell_index,")
    (row,) = list(csv.DictReader(io.StringIO((out_dir / "cells.csv").read_text())))
    assert float(row["deck_capacity_m3"]) == cell["deck_capacity_m3"]
    # a realisation run again alone, in this process, reproduces the worker's record bit for bit
    alone = run_campaign_realisation(c, 0, 1)
    rec1 = next(r for r in records if r["realisation_index"] == 1)
    volatile = {"wall_s", "realtime_factor"}
    assert {k: v for k, v in alone.items() if k not in volatile} == {k: v for k, v in rec1.items() if k not in volatile}

    # --resume keeps the records of the earlier run (same seeds) and runs nothing more
    p2 = subprocess.run([sys.executable, "-m", "app.cli", "campaign", "run", str(f), "--realisations", "2",
                         "--json", "--out", str(out_dir), "--resume"], capture_output=True, text=True, timeout=120)
    assert p2.returncode == 0, p2.stderr
    assert json.loads(p2.stdout)["cells"] == out["cells"]
    assert len((out_dir / "records.jsonl").read_text().splitlines()) == 2
    # an interrupted run: one record kept, a torn line dropped, the missing realisation run again identically
    lines = (out_dir / "records.jsonl").read_text().splitlines()
    (out_dir / "records.jsonl").write_text(lines[0] + "\n" + lines[1][:40] + "\n")
    p3 = subprocess.run([sys.executable, "-m", "app.cli", "campaign", "run", str(f), "--realisations", "2",
                         "--json", "--out", str(out_dir), "--resume"], capture_output=True, text=True, timeout=300)
    assert p3.returncode == 0, p3.stderr
    assert "realisations 2/2" in p3.stderr
    assert json.loads(p3.stdout)["cells"] == out["cells"]
