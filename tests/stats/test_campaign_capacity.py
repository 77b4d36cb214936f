"""A cell's deck capacity and V_m beyond it: from the records, V_m
capacity-bound (the fit's value kept as vm_fitted_m3) and judged on the
capacity, the V_m criterion's reason, the "not run" cell and the CSV
(synthetic records, no simulation)."""
import csv
import io
import json
from types import SimpleNamespace

import numpy as np
import pytest

from solvers.stats import weibull_extreme
from solvers.stats.campaign import campaign_limits, summarise_cell, to_csv
from tests.stats.test_campaign import crit, fake_cell, record


def heavy_records(capacity_m3, n=1, seed=8):
    """Records of Weibull maxima with shape 0.6 (xi < 1: V_m far above the largest volume seen); one
    record by default (two or more bootstrap V_m, ~1 s a summary)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        r = record(maxima=list(2.0 * rng.weibull(0.6, 40)))
        r["deck_capacity_m3"] = capacity_m3
        out.append(r)
    return out


def pooled_vm(records):
    maxima = [m for r in records for m in r["water_maxima_m3"]]
    return weibull_extreme(maxima, sum(r["record_s"] for r in records), 10800.0).value


def test_vm_beyond_the_capacity_is_capacity_bound_and_judged_on_the_capacity():
    recs = heavy_records(capacity_m3=20.0)  # holds every maximum (the engine clips at it)
    vm = pooled_vm(recs)
    assert vm > 20.0 > max(r["water_max_m3"] for r in recs)
    # a limit between the capacity and the fitted V_m: the deck cannot hold more than 20 m^3, so it passes
    camp = SimpleNamespace(criteria=crit(vm_limit_m3=0.5 * (20.0 + vm)), seed=3)
    s = summarise_cell(camp, fake_cell(), recs)
    assert s["deck_capacity_m3"] == 20.0 and s["vm_exceeds_deck_capacity"] is True and s["vm_capacity_bound"] is True
    assert s["vm_m3"] == 20.0 and s["vm_fitted_m3"] == pytest.approx(vm, rel=1e-12)
    assert s["vm_upper_m3"] <= 20.0
    v = s["criteria"]["vm"]
    assert v["passed"] is True and v["value"] == 20.0
    assert "capacity-bound" in v["reason"] and "exceeds the deck's capacity 20 m^3" in v["reason"]
    assert any("capacity-bound" in n for n in s["notes"])
    # a limit below the capacity fails on the capacity
    s = summarise_cell(SimpleNamespace(criteria=crit(vm_limit_m3=10.0), seed=3), fake_cell(), recs)
    assert s["criteria"]["vm"]["passed"] is False and s["limiting_criterion"] == "vm"
    assert s["criteria"]["vm"]["ratio"] == pytest.approx(2.0)
    (line,) = campaign_limits(SimpleNamespace(cells=[fake_cell()]), [s])["limits"]  # the reason does not disturb
    assert line["limiting_criterion"] == "vm"
    # maximum likelihood: its own V_m, capacity-bound the same way, and each fit's goodness
    assert s["vm_ml_fitted_m3"] > 0 and s["vm_ml_m3"] == min(s["vm_ml_fitted_m3"], 20.0)
    for tag in ("ls", "ml"):
        assert 0 < s[f"weibull_{tag}_ks_distance"] < 1 and 0 <= s[f"weibull_{tag}_ks_p_value"] <= 1
        assert s[f"weibull_{tag}_r2"] <= 1
    json.dumps(s, allow_nan=False)


def test_vm_within_the_capacity_is_not_flagged():
    recs = heavy_records(capacity_m3=1e6)
    camp = SimpleNamespace(criteria=crit(vm_limit_m3=20.0), seed=3)
    s = summarise_cell(camp, fake_cell(), recs)
    assert s["vm_exceeds_deck_capacity"] is False and s["deck_capacity_m3"] == 1e6
    assert "capacity" not in s["criteria"]["vm"]["reason"]
    assert not any("capacity" in n for n in s["notes"])


def test_records_without_a_capacity_and_records_that_disagree():
    recs = heavy_records(capacity_m3=None)
    s = summarise_cell(SimpleNamespace(criteria=crit(vm_limit_m3=20.0), seed=3), fake_cell(), recs)
    assert s["deck_capacity_m3"] is None and s["vm_exceeds_deck_capacity"] is None and s["vm_m3"] is not None
    recs = heavy_records(capacity_m3=40.0, n=2)
    recs[1]["deck_capacity_m3"] = 30.0
    s = summarise_cell(SimpleNamespace(criteria=crit(vm_limit_m3=20.0), seed=3), fake_cell(), recs)
    assert s["deck_capacity_m3"] == 30.0 and any("the smallest is used" in n for n in s["notes"])
    # too few occurrences for a fit: no V_m, no flag; the criterion says it used the largest volume
    r = record(maxima=[0.5, 1.5])
    r["deck_capacity_m3"] = 1.0
    s = summarise_cell(SimpleNamespace(criteria=crit(vm_limit_m3=2.0), seed=1), fake_cell(), [r])
    assert s["vm_m3"] is None and s["vm_exceeds_deck_capacity"] is None and s["deck_capacity_m3"] == 1.0
    assert s["criteria"]["vm"]["reason"].startswith("largest volume seen")
    empty = summarise_cell(SimpleNamespace(criteria=crit(vm_limit_m3=2.0), seed=1), fake_cell(), [])
    assert empty["deck_capacity_m3"] is None and empty["vm_exceeds_deck_capacity"] is None


def test_capacity_and_flag_are_csv_columns():
    camp = SimpleNamespace(criteria=crit(vm_limit_m3=20.0), seed=3)
    cells = [summarise_cell(camp, fake_cell(index=i), [dict(r, cell_index=i) for r in heavy_records(cap)])
             for i, cap in enumerate((20.0, 1e6))]
    rows = list(csv.DictReader(io.StringIO(to_csv(cells))))
    assert [r["vm_exceeds_deck_capacity"] for r in rows] == ["true", "false"]
    assert [float(r["deck_capacity_m3"]) for r in rows] == [20.0, 1e6]
    assert float(rows[0]["vm_m3"]) == cells[0]["vm_m3"] == 20.0 < float(rows[0]["vm_fitted_m3"])
    assert [r["vm_capacity_bound"] for r in rows] == ["true", "false"]


def test_table1_text_marks_a_vm_beyond_the_capacity_and_the_cli_explains_it(capsys):
    from app.cli.campaign import _print_text
    from solvers.stats.campaign import VM_BEYOND_CAPACITY_MARK, table1_matrices

    cells = [fake_cell(index=i, hs_m=hs, heading_deg=90.0, table="Baltic") for i, hs in enumerate((2.0, 3.0))]
    camp = SimpleNamespace(criteria=crit(vm_limit_m3=20.0), seed=3, cells=cells, headings_deg=(90.0,),
                           tables=({"name": "Baltic", "loadings_kg_m": [2.24],
                                    "sea_states": [{"hs_m": 2.0, "tz_s": 6.0}, {"hs_m": 3.0, "tz_s": 6.0}]},))
    summ = [summarise_cell(camp, c, [dict(r, cell_index=c.index) for r in heavy_records(cap)])
            for c, cap in zip(cells, (20.0, 1e6), strict=True)]
    (m,) = table1_matrices(camp, summ)
    beyond, within = m["cells"][0]
    assert beyond["text"].endswith(f"20.0{VM_BEYOND_CAPACITY_MARK}") and beyond["vm_capacity_bound"] is True
    assert beyond["vm_exceeds_deck_capacity"] is True and beyond["deck_capacity_m3"] == 20.0
    assert within["text"].endswith(f"{summ[1]['vm_m3']:.1f}") and within["vm_exceeds_deck_capacity"] is False
    _print_text({"tables": [m], "limits": [], "polar": [], "n_realisations": 4, "total_simulated_s": 3920.0,
                 "wall_s": 1.0})
    out = capsys.readouterr().out
    assert "20.0*" in out
    assert "* V_m capacity-bound: the Weibull fit puts it beyond the deck's capacity (20.0 m^3" in out
