"""The paper's Table 1 (Jankowski & Laskowski, STAB 2006) and Fairway's beside it.

Shared by ``docs/validation/seakeeping.py`` and ``docs/validation/campaign.py``
(no engine imports: it reads the campaign's saved JSON).

* :data:`PAPER_TABLE1_MD` - the paper's three tables as markdown. The North
  Sea and Baltic KG 2.24 m tables are ``shared/docs/physics.md`` part A's
  decoding, verbatim (``tests/validation`` checks them against physics.md
  when it is present). physics.md does not decode the Baltic KG 3.04 m
  table; it is read here from the OCR text of the paper
  (``shared/seeds/capsize-water-on-deck.txt``), rows in order, numbers left
  to right. Cells the OCR prints no numbers for are ``cap?``: the paper's
  shaded (capsized) cells carry no numbers in the other two tables, so these
  are probably capsizes (physics.md: "several (4,6) cells capsize"), but the
  reading is an inference.
* :func:`parse_table1` - markdown -> :class:`PaperTable` list.
* :func:`side_by_side_markdown` - one markdown table per Table-1 matrix,
  paper and Fairway cells next to each other.
* :func:`side_by_side_vessels_markdown` - the same with several runs (vessels)
  beside the paper's cell.
* :func:`pattern_checks` - the paper's qualitative findings evaluated on a set
  of matrices (the paper's or Fairway's), so both can be shown side by side;
  :func:`findings_markdown` sets the paper's and several runs' in one table.
* :func:`capsize_counts` / :func:`capsize_count_markdown` - capsized cells of a
  run in three readings beside the paper's, cell by cell agreement.

Units: Z_re m, phi_e deg, V_m m^3 (the paper prints V_m without unit; its
magnitudes, up to 93 for a 24 m vessel, read as m^3). Headings deg: 0
following, 90 beam, 180 head seas.
"""
from __future__ import annotations

import math
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

PAPER_TABLE1_MD = """\
North Sea, KG 2.24, (Hs,Tz) = (5,7) | (6,8) | (7,9)

| beta | (5,7) | (6,8) | (7,9) |
|---|---|---|---|
| 0 | 0.97 / 4.2 / 7 | 0.84 / 4.4 / 3.5 | 0.99 / 4.5 / 5.3 |
| 30 | 0.39 / 17.5 / 4.6 | 0.5 / 19.2 / 9 | 0.5 / 18.6 / 5.3 |
| 60 | 1.06 / 62.5 / 25 | 1.14 / 59.4 / 10.2 | 0.98 / 56.4 / 11 |
| 90 | cap | cap | cap |
| 120 | cap | cap | cap |
| 150 | 2.31 / 49.6 / 92.6 | 2.12 / 45.5 / 33.6 | cap |
| 180 | 1.72 / 20.4 / 46.1 | 1.75 / 21.1 / 46.4 | 1.61 / 16.8 / 44.4 |

Baltic, KG 2.24, (Hs,Tz) = (2,6) | (3,6) | (4,6)

| beta | (2,6) | (3,6) | (4,6) |
|---|---|---|---|
| 0 | 0.03 / 2.2 / 0.3 | 0.57 / 2.8 / 3.5 | 0.92 / 3.6 / 5.9 |
| 30 | 0.10 / 8 / 0 | 0.18 / 13.1 / 1.5 | 0.51 / 17.8 / 4.5 |
| 60 | 0.14 / 32 / 0.5 | 0.54 / 48 / 3.5 | cap |
| 90 | 1.3 / 48.5 / 4.7 | 2.25 / 68.4 / 10.8 | cap |
| 120 | 0.99 / 35.6 / 5.1 | 2.04 / 57.5 / 11.9 | cap |
| 150 | 0.52 / 21.7 / 4.7 | 1.28 / 33.8 / 13.4 | 2.2 / 45.3 / 39.6 |
| 180 | 0.23 / 8.4 / 5.4 | 0.86 / 11.8 / 20 | 1.6 / 18.5 / 36.8 |

Baltic, KG 3.04, (Hs,Tz) = (2,6) | (3,6) | (4,6)

| beta | (2,6) | (3,6) | (4,6) |
|---|---|---|---|
| 0 | 0.03 / 3.6 / 0 | 0.6 / 5.7 / 3 | 1.14 / 10.6 / 9.6 |
| 30 | 0.13 / 17.5 / 0.2 | 0.23 / 25.6 / 9.6 | 0.69 / 33.3 / 9.5 |
| 60 | 0.2 / 21.1 / 4.7 | 0.71 / 30.9 / 7.8 | cap? |
| 90 | 0.42 / 18.7 / 2.8 | 1.21 / 26.8 / 11 | 2.24 / 41.7 / 22.4 |
| 120 | 0.46 / 14 / 5.1 | 1.37 / 26.2 / 11.2 | cap? |
| 150 | 0.4 / 10.4 / 6.4 | cap? | cap? |
| 180 | 0.27 / 5.2 / 3.8 | 1.03 / 16.7 / 15.4 | cap? |
"""

_TITLE = re.compile(r"^(North Sea|Baltic), KG ([0-9.]+), \(Hs,Tz\) = (.*)$")
_PAIR = re.compile(r"\(\s*([0-9.]+)\s*,\s*([0-9.]+)\s*\)")
BEAM_QUARTERING_DEG = (60.0, 90.0, 120.0, 150.0)


@dataclass(frozen=True)
class PaperCell:
    """One cell: numbers, or ``capsized`` (``inferred`` when only the absence of
    numbers in the OCR says so)."""

    zr_m: float | None = None
    roll_deg: float | None = None
    vm_m3: float | None = None
    capsized: bool = False
    inferred: bool = False

    @property
    def text(self) -> str:
        if self.capsized:
            return "cap?" if self.inferred else "cap"
        return f"{self.zr_m:g} / {self.roll_deg:g} / {self.vm_m3:g}"


@dataclass(frozen=True)
class PaperTable:
    """``sea`` ("North Sea" / "Baltic"), ``kg_m``, ``columns`` [(hs_m, tz_s)],
    ``rows`` {heading_deg: [PaperCell per column]}."""

    sea: str
    kg_m: float
    columns: tuple
    rows: dict

    @property
    def name(self) -> str:
        """The seed campaign's table name (campaigns/seed-table1.json)."""
        return f"{self.sea}, KG {self.kg_m:g} m"

    def cell(self, heading_deg: float, hs_m: float, tz_s: float) -> PaperCell:
        return self.rows[float(heading_deg)][self.columns.index((float(hs_m), float(tz_s)))]


def _cell(text: str, where: str) -> PaperCell:
    t = text.strip()
    if t == "cap":
        return PaperCell(capsized=True)
    if t == "cap?":
        return PaperCell(capsized=True, inferred=True)
    parts = [p.strip() for p in t.split("/")]
    if len(parts) != 3:
        raise ValueError(f"{where}: expected 'Z / phi / V', 'cap' or 'cap?', got {text!r}")
    z, r, v = (float(p) for p in parts)
    return PaperCell(z, r, v)


def parse_table1(markdown: str = PAPER_TABLE1_MD) -> list[PaperTable]:
    """Tables of the form of physics.md part A ("North Sea, KG 2.24, (Hs,Tz) =
    (5,7) | ..." then a markdown table with rows ``| beta | cell | ... |``)."""
    tables = []
    cur = None
    for n, line in enumerate(markdown.splitlines(), 1):
        s = line.strip()
        m = _TITLE.match(s)
        if m:
            cols = tuple((float(a), float(b)) for a, b in _PAIR.findall(m.group(3)))
            if not cols:
                raise ValueError(f"line {n}: no (Hs,Tz) columns in {s!r}")
            cur = PaperTable(m.group(1), float(m.group(2)), cols, {})
            tables.append(cur)
            continue
        if cur is None or not s.startswith("|"):
            if s and cur is not None and not s.startswith("|"):
                cur = None  # prose after a table ends it
            continue
        cells = [c.strip() for c in s.strip("|").split("|")]
        if cells[0] == "beta" or set(cells[0]) <= {"-"}:
            continue
        if len(cells) != len(cur.columns) + 1:
            raise ValueError(f"line {n}: {len(cells) - 1} cells for {len(cur.columns)} columns")
        cur.rows[float(cells[0])] = [_cell(c, f"line {n}") for c in cells[1:]]
    return tables


def physics_md_tables(text: str) -> list[PaperTable]:
    """The Table-1 tables found in the text of ``shared/docs/physics.md``."""
    start = text.find("Table 1 decoded")
    if start < 0:
        raise ValueError("physics.md: no 'Table 1 decoded' section")
    return parse_table1(text[start:])


# ------------------------------------------------------------------ Fairway side

def fairway_cell_text(cell: dict | None, record: dict | None = None, records: list | None = None) -> str:
    """A cell of the campaign's ``tables`` matrices as the paper prints it; a
    capsize with its time when the record is known; empty (not run) as 'not run'.
    ``records``: all the cell's realisation records (several: a capsize reads
    'cap k/n', a stability failure without capsize '(sf k/n)')."""
    if cell is None or cell.get("capsized") is None:
        return "not run"
    recs = records if records else ([record] if record else [])
    n = len(recs) if recs else (cell.get("n_realisations") or 1)
    if n > 1:
        k_cap = sum(bool(r.get("capsized")) for r in recs) if recs else cell.get("n_capsize")
        k_sf = sum(bool(r.get("stability_failure")) for r in recs)
        if cell["capsized"]:
            return f"**cap** {k_cap}/{n}"
        return cell["text"] + (f" (sf {k_sf}/{n})" if k_sf else "")
    if cell["capsized"]:
        t = (record or (recs[0] if recs else {})).get("capsize_time_s")
        return f"**cap** ({t:.0f} s)" if t is not None else "**cap**"
    text = cell["text"]
    if (record or (recs[0] if recs else {})).get("stability_failure"):
        text += " (sf)"
    return text


def _records_by_coords(records) -> dict:
    """{(kg, hs, tz, heading): first realisation's record}."""
    return {k: v[0] for k, v in _all_records_by_coords(records).items()}


def _all_records_by_coords(records) -> dict:
    """{(kg, hs, tz, heading): the cell's records in realisation order}."""
    out = {}
    for r in sorted(records or [], key=lambda r: (r["cell_index"], r["realisation_index"])):
        out.setdefault((float(r["kg_m"]), float(r["hs_m"]), float(r["tz_s"]), float(r["heading_deg"])), []).append(r)
    return out


def side_by_side_markdown(paper: list[PaperTable], matrices: list[dict], records=None) -> list[str]:
    """Markdown lines: per paper table, headings as rows and for each sea
    state the paper's cell beside Fairway's (``matrices`` = the ``tables`` of
    ``fairway campaign run --json``; ``records`` optional realisation records
    for capsize times)."""
    recs = _all_records_by_coords(records)
    by_name = {(m["table"], float(m["kg_m"])): m for m in matrices}
    lines = []
    for p in paper:
        m = by_name.get((p.name, p.kg_m))
        lines.append(f"**{p.name}** - Z_re [m] / phi_e [deg] / V_m [m^3]")
        lines.append("")
        head = " | ".join(f"({hs:g}, {tz:g}) paper | ({hs:g}, {tz:g}) Fairway" for hs, tz in p.columns)
        lines.append(f"| beta [deg] | {head} |")
        lines.append("|---" * (1 + 2 * len(p.columns)) + "|")
        for h in sorted(p.rows):
            row = [f"{h:g}"]
            for j, (hs, tz) in enumerate(p.columns):
                pc = p.rows[h][j]
                row.append(f"**{pc.text}**" if pc.capsized else pc.text)
                fc = _matrix_cell(m, h, hs, tz) if m else None
                row.append(fairway_cell_text(fc, records=recs.get((p.kg_m, hs, tz, h))))
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    return lines


def side_by_side_vessels_markdown(paper: list[PaperTable], runs: list[tuple]) -> list[str]:
    """Markdown lines: per paper table, headings as rows and for each sea state the paper's cell beside
    each run's; ``runs`` = [(label, matrices, records or None)], e.g. two vessels' campaigns (matrices
    and records as for :func:`side_by_side_markdown`)."""
    lines = []
    for p in paper:
        per_run = []
        for label, matrices, records in runs:
            by_name = {(m["table"], float(m["kg_m"])): m for m in matrices}
            per_run.append((label, by_name.get((p.name, p.kg_m)), _all_records_by_coords(records)))
        lines.append(f"**{p.name}** - Z_re [m] / phi_e [deg] / V_m [m^3]")
        lines.append("")
        head = " | ".join(f"({hs:g}, {tz:g}) paper | " + " | ".join(f"({hs:g}, {tz:g}) {label}" for label, *_ in runs)
                          for hs, tz in p.columns)
        lines.append(f"| beta [deg] | {head} |")
        lines.append("|---" * (1 + (1 + len(runs)) * len(p.columns)) + "|")
        for h in sorted(p.rows):
            row = [f"{h:g}"]
            for j, (hs, tz) in enumerate(p.columns):
                pc = p.rows[h][j]
                row.append(f"**{pc.text}**" if pc.capsized else pc.text)
                for _, m, recs in per_run:
                    fc = _matrix_cell(m, h, hs, tz) if m else None
                    row.append(fairway_cell_text(fc, records=recs.get((p.kg_m, hs, tz, h))))
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    return lines


def capsize_counts(paper: list[PaperTable], matrices: list[dict], records=None) -> dict:
    """Capsized cells of a run over the paper's tables, in three readings, and their agreement with
    the paper's cells. ``any``: a cell with a capsize in any realisation (the service's table);
    ``majority``: in at least half; ``first``: in realisation 0 alone (one record, as the paper ran).
    ``paper``/``paper_inferred``: the paper's shaded cells and its OCR-blank (probable) ones;
    ``both``/``paper_only``/``run_only``: cells capsized in the paper (inferred included) and/or the run
    (``any``). Cells not run are counted in ``n_cells`` only if run."""
    recs = _all_records_by_coords(records)
    by_name = {(m["table"], float(m["kg_m"])): m for m in matrices}
    n = {"n_cells": 0, "any": 0, "majority": 0, "first": 0, "paper": 0, "paper_inferred": 0,
         "both": 0, "paper_only": 0, "run_only": 0}
    first_known = True
    for p in paper:
        m = by_name.get((p.name, p.kg_m))
        for h in sorted(p.rows):
            for j, (hs, tz) in enumerate(p.columns):
                pc = p.rows[h][j]
                n["paper"] += pc.capsized and not pc.inferred
                n["paper_inferred"] += pc.inferred
                fc = _matrix_cell(m, h, hs, tz) if m else None
                if fc is None or fc.get("capsized") is None:
                    continue
                n["n_cells"] += 1
                cell_recs = recs.get((p.kg_m, hs, tz, h)) or []
                k = sum(bool(r.get("capsized")) for r in cell_recs)
                if cell_recs:
                    n["majority"] += 2 * k >= len(cell_recs)
                    n["first"] += bool(cell_recs[0].get("realisation_index") == 0 and cell_recs[0].get("capsized"))
                else:
                    first_known = False
                cap = bool(fc["capsized"])
                n["any"] += cap
                n["both"] += cap and pc.capsized
                n["paper_only"] += pc.capsized and not cap
                n["run_only"] += cap and not pc.capsized
    if not first_known:
        n["majority"] = n["first"] = None
    return n


#: the statistics compared by :func:`ratio_summary`: (matrix key, the paper's attribute, label)
RATIO_KEYS = (("roll_extreme_deg", "roll_deg", "phi_e"), ("zr_extreme_m", "zr_m", "Z_re (relative motion)"),
              ("zr_apparent_extreme_m", "zr_m", "Z_re (apparent: water above the deck edge)"),
              ("vm_m3", "vm_m3", "V_m"))


def ratio_summary(paper: list[PaperTable], matrices: list[dict]) -> list[dict]:
    """Run / paper ratios over the cells where neither capsized and both have the statistic (a paper
    value of 0 is left out): rows {"label", "n", "median", "low", "high", "within_2x"} per
    :data:`RATIO_KEYS` entry (median etc. None when no cell qualifies)."""
    by_name = {(m["table"], float(m["kg_m"])): m for m in matrices}
    rows = []
    for key, attr, label in RATIO_KEYS:
        ratios = []
        for p in paper:
            m = by_name.get((p.name, p.kg_m))
            for h in sorted(p.rows):
                for j, (hs, tz) in enumerate(p.columns):
                    pc = p.rows[h][j]
                    fc = _matrix_cell(m, h, hs, tz) if m else None
                    if pc.capsized or fc is None or fc.get("capsized") is not False:
                        continue
                    a, b = fc.get(key), getattr(pc, attr)
                    if a is not None and b:
                        ratios.append(float(a) / float(b))
        ratios.sort()
        n = len(ratios)
        med = None if not n else (ratios[(n - 1) // 2] + ratios[n // 2]) / 2
        rows.append({"label": label, "n": n, "median": med, "low": ratios[0] if n else None,
                     "high": ratios[-1] if n else None, "within_2x": sum(0.5 <= r <= 2.0 for r in ratios)})
    return rows


def ratio_markdown(paper: list[PaperTable], runs: list[tuple]) -> list[str]:
    """:func:`ratio_summary` of each run (``runs`` = [(label, matrices)]) as markdown lines."""
    lines = ["| run | statistic | cells (neither capsized) | median run / paper | range | within 2x |",
             "|---|---|---|---|---|---|"]
    for label, matrices in runs:
        for r in ratio_summary(paper, matrices):
            if r["n"]:
                lines.append(f"| {label} | {r['label']} | {r['n']} | {r['median']:.2f} | {r['low']:.2f} - "
                             f"{r['high']:.2f} | {r['within_2x']} of {r['n']} |")
            else:
                lines.append(f"| {label} | {r['label']} | 0 | - | - | - |")
    return lines


def within_ratio(a: float, b: float, ratio: float) -> bool:
    """a and b within a factor ``ratio`` of each other (both positive; 0 and 0 agree)."""
    if a == 0 or b == 0:
        return a == b
    return max(a / b, b / a) <= ratio


def capsize_count_markdown(paper: list[PaperTable], runs: list[tuple], goal_ratio: float = 1.5) -> list[str]:
    """Markdown lines: the capsized-cell counts of :func:`capsize_counts` per run (``runs`` =
    [(label, matrices, records)]) beside the paper's (shaded + probable), with the goal "within
    ``goal_ratio`` times the paper's count" judged on each reading."""
    lines = ["| | cells run | capsized in any realisation (the table's **cap**) | in at least half of the "
             "realisations | in realisation 0 (one record, as the paper) | capsized in both the paper and the run "
             "| the paper only | the run only |", "|---|---|---|---|---|---|---|---|"]
    total = None
    for label, matrices, records in runs:
        n = capsize_counts(paper, matrices, records)
        total = n["paper"] + n["paper_inferred"]

        def judged(k, total=total):
            if k is None:
                return "-"
            ok = within_ratio(k, total, goal_ratio)
            return f"{k} ({k / total:.2f}x, goal {'met' if ok else '**not met**'})"

        lines.append(f"| {label} | {n['n_cells']} | {judged(n['any'])} | {judged(n['majority'])} | "
                     f"{judged(n['first'])} | {n['both']} | {n['paper_only']} | {n['run_only']} |")
    if total is not None:
        p = capsize_counts(paper, [], None)
        lines.append(f"| paper | {sum(len(t.rows) * len(t.columns) for t in paper)} | {total} ({p['paper']} shaded "
                     f"+ {p['paper_inferred']} probable) | - | - | - | - | - |")
    return lines


def findings_rows(matrices: list[dict], kg_m: float = 2.24) -> list[dict]:
    """:func:`pattern_checks` of ``matrices`` and, after them, check 4 ("every capsize at 60-150 deg")
    on the tables at ``kg_m`` alone (the issue's target names KG 2.24 m; the paper's one exception,
    an inferred capsize in head seas, is at KG 3.04 m)."""
    rows = pattern_checks(matrices)
    at = [m for m in matrices if abs(float(m["kg_m"]) - kg_m) < 1e-9]
    r4 = next(r for r in pattern_checks(at) if r["check"] == "every capsize at 60-150 deg")
    return rows + [dict(r4, check=f"every capsize at 60-150 deg, KG {kg_m:g} m tables")]


def findings_markdown(paper_rows: list[dict], runs: list[tuple]) -> list[str]:
    """:func:`pattern_checks` of the paper and of each run (``runs`` = [(label, rows)]) as one markdown table."""
    def mark(r):
        return ("-" if r["passed"] is None else ("yes" if r["passed"] else "**no**")) + f" ({r['detail']})"

    lines = ["| finding | paper | " + " | ".join(label for label, _ in runs) + " |",
             "|---" * (2 + len(runs)) + "|"]
    for i, a in enumerate(paper_rows):
        lines.append(f"| {a['check']} | {mark(a)} | " + " | ".join(mark(rows[i]) for _, rows in runs) + " |")
    return lines


def _matrix_cell(m: dict, heading_deg: float, hs_m: float, tz_s: float) -> dict | None:
    try:
        i = [float(x) for x in m["rows_heading_deg"]].index(float(heading_deg))
        j = [(float(c["hs_m"]), float(c["tz_s"])) for c in m["columns"]].index((float(hs_m), float(tz_s)))
    except ValueError:
        return None
    return m["cells"][i][j]


# ------------------------------------------------------------------ pattern checks

def paper_as_matrices(paper: list[PaperTable]) -> list[dict]:
    """The paper's tables in the layout of the campaign's matrices (for :func:`pattern_checks`)."""
    out = []
    for p in paper:
        hs = sorted(p.rows)
        cells = [[{"zr_extreme_m": c.zr_m, "roll_extreme_deg": c.roll_deg, "vm_m3": c.vm_m3,
                   "capsized": c.capsized, "inferred": c.inferred, "text": c.text} for c in p.rows[h]] for h in hs]
        out.append({"table": p.name, "kg_m": p.kg_m, "rows_heading_deg": hs,
                    "columns": [{"hs_m": a, "tz_s": b} for a, b in p.columns], "cells": cells})
    return out


def _value(cell, key):
    """A cell's statistic for ordering: a capsize is worse than any number (inf);
    a cell not run or without the statistic is None."""
    if cell is None or cell.get("capsized") is None:
        return None
    if cell["capsized"]:
        return math.inf
    v = cell.get(key)
    return None if v is None else float(v)


def pattern_checks(matrices: list[dict]) -> list[dict]:
    """The paper's qualitative findings, evaluated on ``matrices``.

    Returns rows ``{"check", "passed", "detail"}`` (passed None when the cells
    needed are missing). Checks, per sea-state column:

    1. following seas small: roll phi_e at 0 deg is the smallest of the column;
    2. following below head seas: Z_re and V_m at 0 deg below 180 deg;
    3. beam/quartering dangerous: the column's largest phi_e (capsize = infinite)
       lies at 60-150 deg (capsizes tie: one of them at 60-150 deg suffices);
    4. every capsize lies at 60-150 deg (over all tables);
    5. KG 3.04 softer in beam seas: phi_e(KG 3.04, 90) < phi_e(KG 2.24, 90) in
       the same Baltic sea state;
    6. KG 3.04 worse elsewhere: phi_e at 0 and 30 deg larger at KG 3.04.

    A pair of capsizes (checks 5 and 6) decides nothing and is left out.
    """
    rows = []

    def col_cells(m, j):
        return {float(h): m["cells"][i][j] for i, h in enumerate(m["rows_heading_deg"])}

    def col_name(m, j):
        c = m["columns"][j]
        return f"{m['table']} ({c['hs_m']:g}, {c['tz_s']:g})"

    c1, c2, c3 = [], [], []
    for m in matrices:
        for j in range(len(m["columns"])):
            cc = col_cells(m, j)
            name = col_name(m, j)
            roll = {h: _value(c, "roll_extreme_deg") for h, c in cc.items()}
            if all(v is not None for v in roll.values()) and 0.0 in roll:
                c1.append((name, roll[0.0] <= min(roll.values()), f"{roll[0.0]:.1f} vs min {min(roll.values()):.1f}"))
                top = max(roll.values())
                worst = [h for h in sorted(roll) if roll[h] == top]  # several when capsizes tie
                c3.append((name, any(h in BEAM_QUARTERING_DEG for h in worst),
                           "largest at " + ", ".join(f"{h:g}" for h in worst) + " deg"))
            for key, lab in (("zr_extreme_m", "Z_re"), ("vm_m3", "V_m")):
                a, b = _value(cc.get(0.0), key), _value(cc.get(180.0), key)
                if a is not None and b is not None:
                    c2.append((f"{name} {lab}", a < b, f"{lab} {a:.2f} vs {b:.2f}"))

    def summarise(label, items):
        if not items:
            rows.append({"check": label, "passed": None, "detail": "cells missing"})
            return
        ok = sum(1 for _, p, _ in items if p)
        fails = [f"{n}: {d}" for n, p, d in items if not p]
        rows.append({"check": label, "passed": ok == len(items),
                     "detail": f"{ok}/{len(items)}" + (" (not: " + "; ".join(fails) + ")" if fails else "")})

    summarise("following seas: phi_e at 0 deg the smallest of its column", c1)
    summarise("following below head seas: Z_re and V_m at 0 deg < at 180 deg", c2)
    summarise("beam/quartering dangerous: largest phi_e (or a capsize) at 60-150 deg", c3)

    caps = [(m["table"], m["columns"][j], float(h), m["cells"][i][j].get("inferred"))
            for m in matrices for i, h in enumerate(m["rows_heading_deg"])
            for j in range(len(m["columns"])) if m["cells"][i][j].get("capsized")]
    outside = [f"{t} ({c['hs_m']:g}, {c['tz_s']:g}) {h:g} deg" + (" (inferred)" if inf else "")
               for t, c, h, inf in caps if h not in BEAM_QUARTERING_DEG]
    rows.append({"check": "every capsize at 60-150 deg", "passed": not outside if caps else None,
                 "detail": f"{len(caps)} capsized cells" + (", outside: " + "; ".join(outside) if outside else "")})

    lo = {(float(c["hs_m"]), float(c["tz_s"])): (m, j) for m in matrices if m["table"].startswith("Baltic")
          and abs(float(m["kg_m"]) - 2.24) < 1e-9 for j, c in enumerate(m["columns"])}
    hi = {(float(c["hs_m"]), float(c["tz_s"])): (m, j) for m in matrices if m["table"].startswith("Baltic")
          and abs(float(m["kg_m"]) - 3.04) < 1e-9 for j, c in enumerate(m["columns"])}
    c5, c6 = [], []
    for key in sorted(set(lo) & set(hi)):
        a, b = col_cells(*lo[key]), col_cells(*hi[key])
        name = f"({key[0]:g}, {key[1]:g})"
        r_lo, r_hi = _value(a.get(90.0), "roll_extreme_deg"), _value(b.get(90.0), "roll_extreme_deg")
        if r_lo is not None and r_hi is not None and not (math.isinf(r_lo) and math.isinf(r_hi)):
            c5.append((name, r_hi < r_lo, f"{r_hi:.1f} vs {r_lo:.1f}"))
        for h in (0.0, 30.0):
            r_lo, r_hi = _value(a.get(h), "roll_extreme_deg"), _value(b.get(h), "roll_extreme_deg")
            if r_lo is not None and r_hi is not None and not (math.isinf(r_lo) and math.isinf(r_hi)):
                c6.append((f"{name} {h:g} deg", r_hi > r_lo, f"{r_hi:.1f} vs {r_lo:.1f}"))
    summarise("KG 3.04 softer in beam seas: phi_e(90 deg) below KG 2.24's", c5)
    summarise("KG 3.04 worse elsewhere: phi_e at 0 and 30 deg above KG 2.24's", c6)
    return rows


def pattern_markdown(paper_rows: list[dict], fairway_rows: list[dict]) -> list[str]:
    """The two lists of :func:`pattern_checks` as one markdown table."""
    def mark(p):
        return "-" if p is None else ("yes" if p else "**no**")

    lines = ["| finding | paper | Fairway |", "|---|---|---|"]
    for a, b in zip(paper_rows, fairway_rows, strict=False):
        lines.append(f"| {a['check']} | {mark(a['passed'])} ({a['detail']}) | {mark(b['passed'])} ({b['detail']}) |")
    return lines


# ------------------------------------------------------------------ report helpers

class Report:
    """Markdown lines of a report, echoed to stdout as they are written."""

    def __init__(self):
        self.lines: list[str] = []

    def __call__(self, line: str = "") -> None:
        self.lines.append(line)
        print(line, flush=True)


def engine_commit(root: Path) -> str:
    """Last commit touching the engine (solvers/waves, seakeeping, stats, hull): "hash (date) subject"."""
    try:
        return subprocess.run(["git", "log", "-1", "--format=%h (%ad) %s", "--date=format:%Y-%m-%d %H:%M", "--",
                               "solvers/waves", "solvers/seakeeping", "solvers/stats", "solvers/hull"],
                              cwd=root, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def heading_summary_markdown(paper: list[PaperTable], matrices: list[dict], records=None) -> list[str]:
    """Per heading, over all tables: capsized cells of the paper (inferred ones counted apart) and of
    Fairway, Fairway's stability failures without capsize, and the median phi_e of the non-capsized
    cells of both (a capsize is not a number), as markdown lines."""
    recs = _records_by_coords(records)
    by_name = {(m["table"], float(m["kg_m"])): m for m in matrices}
    heads = sorted({h for p in paper for h in p.rows})
    lines = ["| beta [deg] | paper: capsized (of cells) | Fairway: cells with a capsize (of cells run) | "
             "Fairway: stability failure (realisation 0), no capsize | median phi_e, paper [deg] | "
             "median phi_e, Fairway [deg] |",
             "|---|---|---|---|---|---|"]

    def median(xs):
        xs = sorted(xs)
        return "-" if not xs else f"{(xs[(len(xs) - 1) // 2] + xs[len(xs) // 2]) / 2:.1f}"

    for h in heads:
        pc = [c for p in paper for c in p.rows[h]]
        p_cap = sum(c.capsized and not c.inferred for c in pc)
        p_inf = sum(c.inferred for c in pc)
        f_cells, f_cap, f_sf, f_roll = 0, 0, 0, []
        for p in paper:
            m = by_name.get((p.name, p.kg_m))
            for hs, tz in p.columns:
                fc = _matrix_cell(m, h, hs, tz) if m else None
                if fc is None or fc.get("capsized") is None:
                    continue
                f_cells += 1
                if fc["capsized"]:
                    f_cap += 1
                    continue
                if fc.get("roll_extreme_deg") is not None:
                    f_roll.append(fc["roll_extreme_deg"])
                if (recs.get((p.kg_m, hs, tz, h)) or {}).get("stability_failure"):
                    f_sf += 1
        lines.append(f"| {h:g} | {p_cap}" + (f" (+{p_inf} inferred)" if p_inf else "") + f" of {len(pc)} | "
                     f"{f_cap} of {f_cells} | {f_sf} | {median([c.roll_deg for c in pc if not c.capsized])} | "
                     f"{median(f_roll)} |")
    return lines


def pattern_summary(fairway_rows: list[dict]) -> str:
    """One sentence: which of the checks Fairway's table meets, fails, or cannot decide."""
    groups = {True: [], False: [], None: []}
    for r in fairway_rows:
        groups[r["passed"]].append(r["check"].split(":")[0])
    parts = []
    for key, label in ((True, "Reproduced"), (False, "Not reproduced"), (None, "Not decided (cells missing)")):
        if groups[key]:
            parts.append(f"{label}: " + "; ".join(groups[key]) + ".")
    return "The paper's findings on Fairway's table. " + " ".join(parts)
