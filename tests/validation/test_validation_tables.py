"""Logic of the validation scripts (docs/validation/seakeeping*.py, campaign.py):
the paper's Table 1 as parsed, the side-by-side renderer, the pattern checks
and the pooling of an unfinished campaign's records. No simulation: synthetic
records only (well under a second, plus one vessel load)."""
from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VALIDATION = ROOT / "docs" / "validation"
PHYSICS_MD = ROOT.parent / "shared" / "docs" / "physics.md"


def _module(name):
    spec = importlib.util.spec_from_file_location(f"_validation_{name}", VALIDATION / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[f"_validation_{name}"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


t1 = _module("seakeeping_table1")


def test_embedded_table1_matches_physics_md():
    if not PHYSICS_MD.is_file():
        pytest.skip("shared/docs/physics.md not available")
    ours = {p.name: p for p in t1.parse_table1()}
    theirs = t1.physics_md_tables(PHYSICS_MD.read_text())
    assert [p.name for p in theirs] == ["North Sea, KG 2.24 m", "Baltic, KG 2.24 m"]
    for p in theirs:
        assert ours[p.name] == p


def test_parse_table1_cells():
    tabs = {p.name: p for p in t1.parse_table1()}
    assert list(tabs) == ["North Sea, KG 2.24 m", "Baltic, KG 2.24 m", "Baltic, KG 3.04 m"]
    ns = tabs["North Sea, KG 2.24 m"]
    assert ns.columns == ((5.0, 7.0), (6.0, 8.0), (7.0, 9.0))
    assert sorted(ns.rows) == [0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0]
    c = ns.cell(180, 5, 7)
    assert (c.zr_m, c.roll_deg, c.vm_m3, c.capsized) == (1.72, 20.4, 46.1, False)
    assert ns.cell(90, 6, 8).capsized and not ns.cell(90, 6, 8).inferred
    kg3 = tabs["Baltic, KG 3.04 m"]
    assert kg3.cell(90, 4, 6).roll_deg == 41.7
    assert kg3.cell(150, 3, 6).capsized and kg3.cell(150, 3, 6).inferred
    assert kg3.cell(150, 3, 6).text == "cap?"


@pytest.mark.parametrize("bad", ["| 0 | 1 / 2 | 3 / 4 / 5 |", "| 0 | 1 / 2 / 3 |", "| 0 | x / 2 / 3 | cap |"])
def test_parse_table1_rejects_malformed_rows(bad):
    text = "Baltic, KG 2.24, (Hs,Tz) = (2,6) | (3,6)\n\n| beta | (2,6) | (3,6) |\n|---|---|---|\n" + bad + "\n"
    with pytest.raises(ValueError):
        t1.parse_table1(text)


def _matrix(table, kg, columns, rows):
    """rows {heading: [cell dict or None (not run)]} in the layout of table1_matrices."""
    cells = []
    for h in sorted(rows):
        line = []
        for c in rows[h]:
            if c is None:
                line.append({"text": "", "capsized": None, "zr_extreme_m": None, "roll_extreme_deg": None,
                             "vm_m3": None, "passed": None})
            elif c == "cap":
                line.append({"text": "cap", "capsized": True, "zr_extreme_m": 1.0, "roll_extreme_deg": 80.0,
                             "vm_m3": None, "passed": False})
            else:
                z, r, v = c
                line.append({"text": f"{z:.2f} / {r:.1f} / {v:.1f}", "capsized": False, "zr_extreme_m": z,
                             "roll_extreme_deg": r, "vm_m3": v, "passed": True})
        cells.append(line)
    return {"table": table, "kg_m": kg, "rows_heading_deg": sorted(rows),
            "columns": [{"hs_m": a, "tz_s": b} for a, b in columns], "cells": cells}


def test_side_by_side_marks_capsize_time_and_missing_cells():
    paper = [p for p in t1.parse_table1() if p.name == "North Sea, KG 2.24 m"]
    rows = {h: [(0.5, 5.0, 1.0), None, (0.7, 6.0, 2.0)] for h in (0, 30, 60, 120, 150, 180)}
    rows[90] = ["cap", (1.0, 30.0, 3.0), None]
    m = _matrix("North Sea, KG 2.24 m", 2.24, [(5, 7), (6, 8), (7, 9)], rows)
    recs = [{"cell_index": 3, "realisation_index": 0, "kg_m": 2.24, "hs_m": 5.0, "tz_s": 7.0, "heading_deg": 90.0,
             "capsize_time_s": 412.4, "stability_failure": True}]
    lines = t1.side_by_side_markdown(paper, [m], recs)
    row90 = next(x for x in lines if x.startswith("| 90 |"))
    assert row90.split(" | ")[1:4] == ["**cap**", "**cap** (412 s)", "**cap**"]
    assert "not run" in row90
    row180 = next(x for x in lines if x.startswith("| 180 |"))
    assert "1.72 / 20.4 / 46.1" in row180 and "0.50 / 5.0 / 1.0" in row180
    # every line of the table has 1 + 2 x 3 cells
    assert all(x.count("|") == 8 for x in lines if x.startswith("|"))


def test_pattern_checks_on_the_paper_and_on_a_counter_example():
    paper = {r["check"]: r for r in t1.pattern_checks(t1.paper_as_matrices(t1.parse_table1()))}
    assert all(r["passed"] for k, r in paper.items() if not k.startswith("every capsize"))
    # the paper's only capsize outside 60-150 deg is an inferred one (no numbers in the OCR)
    assert paper["every capsize at 60-150 deg"]["detail"].endswith("(4, 6) 180 deg (inferred)")
    # following seas rolling most, no capsize, KG 3.04 stiffer in beam seas: every check fails
    cols = [(2, 6)]
    lo = _matrix("Baltic, KG 2.24 m", 2.24, cols, {0: [(1.0, 30.0, 9.0)], 90: [(0.5, 10.0, 1.0)],
                                                   180: [(0.2, 5.0, 0.5)]})
    hi = _matrix("Baltic, KG 3.04 m", 3.04, cols, {0: [(1.0, 20.0, 9.0)], 90: [(0.5, 12.0, 1.0)],
                                                   180: [(0.2, 5.0, 0.5)]})
    got = {r["check"]: r["passed"] for r in t1.pattern_checks([lo, hi])}
    assert got["every capsize at 60-150 deg"] is None  # no capsize: not decided
    assert [v for k, v in got.items() if not k.startswith("every capsize")] == [False] * 5


def _record(campaign, cell, capsized=False):
    return {"cell_index": cell.index, "realisation_index": 0, "seed": campaign.seed_for(cell.index, 0),
            "kg_m": cell.kg_m, "hs_m": cell.hs_m, "tz_s": cell.tz_s, "heading_deg": cell.heading_deg,
            "record_s": 180.0, "simulated_s": 200.0, "zr_m0_m2": 0.5, "n_deck_wetting": 12,
            "roll_m0_rad2": math.radians(5.0) ** 2, "n_roll_periods": 30, "roll_max_abs_deg": 15.0,
            "water_maxima_m3": [0.5, 1.0, 1.5, 2.2, 3.1, 0.8, 1.2], "water_max_m3": 3.1, "capsized": capsized,
            "capsize_time_s": 150.0 if capsized else None, "stability_failure": capsized,
            "stability_failure_time_s": 140.0 if capsized else None, "wall_s": 1.0, "realtime_factor": 200.0}


def test_assemble_pools_finished_cells_and_marks_the_rest_missing():
    from solvers.seakeeping.campaign import load_campaign

    camp = _module("campaign")
    c = load_campaign({
        "name": "tiny", "vessel": "fishing-24", "speed_kn": 6,
        "tables": [{"name": "North Sea, KG 2.24 m", "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 5, "tz_s": 7}]}],
        "headings_deg": [0, 90, 180], "realisations_per_cell": 1, "duration_s": 200, "seed": 1,
        "criteria": {"roll_limit_deg": 40, "vm_limit_m3": 8}})
    recs = [_record(c, c.cells[0]), _record(c, c.cells[1], capsized=True)]
    run = camp.assemble(c, recs)
    assert [s["cell_index"] for s in run["cells"]] == [0, 1]
    assert run["n_cells"] == 3 and run["assembled_from_records"]
    texts = [line[0]["text"] for line in run["tables"][0]["cells"]]
    assert texts[1] == "cap" and texts[2] == "" and "/" in texts[0]
    lines = t1.side_by_side_markdown([p for p in t1.parse_table1() if p.name == "North Sea, KG 2.24 m"],
                                     run["tables"], recs)
    assert "**cap** (150 s)" in next(x for x in lines if x.startswith("| 90 |"))
    assert "not run" in next(x for x in lines if x.startswith("| 180 |"))
    assert "not run" in next(x for x in lines if x.startswith("| 30 |"))  # not in this campaign at all


def test_heading_summary_counts_capsizes_and_failures():
    paper = [p for p in t1.parse_table1() if p.name != "Baltic, KG 2.24 m"]
    rows = {h: [(0.5, 5.0, 1.0), None, (0.7, 6.0, 2.0)] for h in (0, 30, 60, 120, 150, 180)}
    rows[90] = ["cap", (1.0, 30.0, 3.0), None]
    m = _matrix("North Sea, KG 2.24 m", 2.24, [(5, 7), (6, 8), (7, 9)], rows)
    recs = [{"cell_index": 10, "realisation_index": 0, "kg_m": 2.24, "hs_m": 6.0, "tz_s": 8.0, "heading_deg": 90.0,
             "stability_failure": True}]
    lines = t1.heading_summary_markdown(paper, [m], recs)
    row90 = next(x for x in lines if x.startswith("| 90 |")).split(" | ")
    # paper: North Sea 3 capsized, KG 3.04 none at 90; Fairway: 1 capsized of 2 run, 1 failure without capsize
    assert row90[1:4] == ["3 of 6", "1 of 2", "1"]
    assert row90[5].rstrip(" |") == "30.0"
    row150 = next(x for x in lines if x.startswith("| 150 |")).split(" | ")
    assert row150[1] == "1 (+2 inferred) of 6"


def test_interleaved_order_takes_the_tables_in_turn():
    from solvers.seakeeping.campaign import load_campaign

    camp = _module("campaign")
    c = load_campaign(ROOT / "campaigns" / "seed-table1.json")
    order = camp.interleaved_order(c)
    assert sorted(order) == [(i, 0) for i in range(63)]
    assert order[:6] == [(0, 0), (21, 0), (42, 0), (1, 0), (22, 0), (43, 0)]
    # after 21 tasks each table has its first sea state complete (7 headings)
    first = {c.cells[i].table for i, _ in order[:21]}
    assert len(first) == 3 and all(sum(c.cells[i].table == t for i, _ in order[:21]) == 7 for t in first)


def test_pattern_summary_groups_the_checks():
    rows = [{"check": "a: x", "passed": True}, {"check": "b: y", "passed": False}, {"check": "c", "passed": None}]
    assert t1.pattern_summary(rows) == ("The paper's findings on Fairway's table. Reproduced: a. Not reproduced: b. "
                                        "Not decided (cells missing): c.")


def test_pattern_checks_ties_between_capsizes():
    cols = [(4, 6)]
    lo = _matrix("Baltic, KG 2.24 m", 2.24, cols, {0: [(1.0, 3.0, 1.0)], 30: ["cap"], 90: ["cap"], 180: [(1, 9, 1)]})
    hi = _matrix("Baltic, KG 3.04 m", 3.04, cols, {0: [(1.0, 5.0, 1.0)], 30: ["cap"], 90: [(1, 40, 1)], 180: [(1, 9,
                                                                                                               1)]})
    got = {r["check"].split(":")[0]: r for r in t1.pattern_checks([lo, hi])}
    # KG 2.24: capsizes at 30 and 90 tie, 90 is beam: passes; KG 3.04: 30 only: fails
    assert got["beam/quartering dangerous"]["detail"].startswith("1/2")
    # 30 deg capsizes at both KGs: left out; 0 deg: 5 > 3 counts
    assert got["KG 3.04 worse elsewhere"]["passed"] and got["KG 3.04 worse elsewhere"]["detail"] == "1/1"


def _north_sea_run(cap_90, cap_180):
    """A North Sea KG 2.24 matrix and its records: 90 deg capsized in every column when ``cap_90``,
    180 deg (5, 7) capsized in 1 of 2 realisations when ``cap_180``; the rest numbers."""
    cols = [(5, 7), (6, 8), (7, 9)]
    rows = {h: [(0.5, 5.0 + h / 10, 1.0)] * 3 for h in (0, 30, 60, 120, 150, 180)}
    rows[90] = ["cap"] * 3 if cap_90 else [(1.0, 30.0, 3.0)] * 3
    if cap_180:
        rows[180] = ["cap", (1.0, 20.0, 3.0), (1.0, 20.0, 3.0)]
    m = _matrix("North Sea, KG 2.24 m", 2.24, cols, rows)
    recs = []
    for i, h in enumerate(sorted(rows)):
        for j, (hs, tz) in enumerate(cols):
            for r in range(2):
                cap = rows[h][j] == "cap" and (h != 180 or r == 1)
                recs.append({"cell_index": 3 * i + j, "realisation_index": r, "kg_m": 2.24, "hs_m": float(hs),
                             "tz_s": float(tz), "heading_deg": float(h), "capsized": cap,
                             "capsize_time_s": 100.0 if cap else None})
    return m, recs


def test_side_by_side_vessels_sets_each_run_beside_the_paper():
    paper = [p for p in t1.parse_table1() if p.name == "North Sea, KG 2.24 m"]
    a, ra = _north_sea_run(True, True)
    b, rb = _north_sea_run(False, False)
    lines = t1.side_by_side_vessels_markdown(paper, [("A", [a], ra), ("B", [b], rb)])
    assert "| beta [deg] | (5, 7) paper | (5, 7) A | (5, 7) B | (6, 8) paper |" in lines[2]
    assert all(x.count("|") == 11 for x in lines if x.startswith("|"))  # 1 + 3 x (paper + 2 runs)
    row90 = next(x for x in lines if x.startswith("| 90 |")).split(" | ")
    assert row90[1:4] == ["**cap**", "**cap** 2/2", "1.00 / 30.0 / 3.0"]
    row180 = next(x for x in lines if x.startswith("| 180 |")).split(" | ")
    assert row180[1:4] == ["1.72 / 20.4 / 46.1", "**cap** 1/2", "0.50 / 23.0 / 1.0"]


def test_capsize_counts_readings_and_agreement_with_the_paper():
    paper = [p for p in t1.parse_table1() if p.name == "North Sea, KG 2.24 m"]
    a, ra = _north_sea_run(True, True)
    n = t1.capsize_counts(paper, [a], ra)
    # paper: 90 and 120 in 3 columns, 150 at (7, 9): 7; run: 90 x 3 and 180 (5, 7) in 1 of 2 realisations
    assert (n["paper"], n["paper_inferred"], n["n_cells"]) == (7, 0, 21)
    assert (n["any"], n["majority"], n["first"]) == (4, 4, 3)
    assert (n["both"], n["paper_only"], n["run_only"]) == (3, 4, 1)
    b, rb = _north_sea_run(False, False)
    assert t1.capsize_counts(paper, [b], rb)["any"] == 0
    lines = t1.capsize_count_markdown(paper, [("A", [a], ra)])
    assert lines[2].startswith("| A | 21 | 4 (0.57x, goal **not met**) | 4 (0.57x") and "| 3 (0.43x" in lines[2]
    assert lines[3].startswith("| paper | 21 | 7 (7 shaded + 0 probable)")
    assert t1.within_ratio(15, 22, 1.5) and not t1.within_ratio(15, 23, 1.5) and not t1.within_ratio(15, 9, 1.5)


def test_findings_rows_add_the_kg_224_capsize_check():
    rows = t1.findings_rows(t1.paper_as_matrices(t1.parse_table1()))
    assert len(rows) == 7
    # the paper's only capsize outside 60-150 deg is an inferred one at KG 3.04 m
    assert rows[3]["passed"] is False and rows[6]["passed"] is True
    assert rows[6]["check"] == "every capsize at 60-150 deg, KG 2.24 m tables"
    assert rows[6]["detail"] == "10 capsized cells"
    a, ra = _north_sea_run(True, True)
    mine = t1.findings_rows([a])
    assert mine[6]["passed"] is False and "(5, 7) 180 deg" in mine[6]["detail"]
    lines = t1.findings_markdown(rows, [("A", mine), ("B", t1.findings_rows([_north_sea_run(True, False)[0]]))])
    assert lines[0] == "| finding | paper | A | B |" and len(lines) == 9
    assert lines[-1].endswith("| **no** (4 capsized cells, outside: North Sea, KG 2.24 m (5, 7) 180 deg) | "
                              "yes (3 capsized cells) |")


def test_ratio_summary_over_cells_where_neither_capsized():
    paper = [p for p in t1.parse_table1() if p.name == "North Sea, KG 2.24 m"]
    a, _ = _north_sea_run(True, True)
    for row in a["cells"]:
        for c in row:
            if c["capsized"] is False:
                c["zr_apparent_extreme_m"] = 0.25
    rows = {r["label"]: r for r in t1.ratio_summary(paper, [a])}
    # the paper's numbered cells: 0, 30, 60 deg in 3 columns, 150 deg in 2, 180 deg in 3 = 14; the run
    # capsized at 180 deg (5, 7): 13 left
    phi = rows["phi_e"]
    assert phi["n"] == 13
    assert phi["low"] == pytest.approx(11.0 / 62.5) and phi["high"] == pytest.approx(5.0 / 4.2)
    assert rows["Z_re (apparent: water above the deck edge)"]["high"] == pytest.approx(0.25 / 0.39)
    # V_m 1.0 against the paper's 7, 3.5, 5.3 (0 deg), 4.6, 9, 5.3 (30), 25, 10.2, 11 (60), 92.6, 33.6 (150);
    # 3.0 against 46.4, 44.4 (180): 1 / 3.5 is the only ratio above 1 / 4, none within 2x
    assert rows["V_m"]["within_2x"] == 0 and rows["V_m"]["high"] == pytest.approx(1.0 / 3.5)
    lines = t1.ratio_markdown(paper, [("A", [a])])
    assert len(lines) == 2 + len(t1.RATIO_KEYS) and lines[2].startswith("| A | phi_e | 13 |")
