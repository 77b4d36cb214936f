"""Regenerate docs/validation/campaign.md: the seed campaign beside the paper's Table 1.

The paper's campaign (``campaigns/seed-table1.json``: fishing-24 at 6 kn, 63
cells, 1000 s each) run by ``fairway campaign run``, its Table-1 matrices
beside the paper's, every cell's intervals (bootstrap of the Ochi extremes,
Clopper-Pearson of the capsize and stability-failure fractions, the V_m
interval), the operational limits, how the campaign's wall time scales
with workers, and the service's own Table-1 heat maps and polar diagram of
the same result (``app.plots.seakeeping``, PNGs in ``campaign/``). Run from
the repository root:

    /work/venv/bin/python docs/validation/campaign.py --from-json     # default: from the saved run, seconds
    /work/venv/bin/python docs/validation/campaign.py --run           # the 63 cells again (--workers 2, resumable)
    /work/venv/bin/python docs/validation/campaign.py --scaling       # subset with 1 and 2 workers (minutes)
    /work/venv/bin/python docs/validation/campaign.py --from-records DIR/records.jsonl   # an unfinished run

Saved in ``docs/validation/campaign/``: ``seed-table1.json`` (the CLI's
``--json`` output, verbatim), ``seed-table1.records.jsonl`` (one realisation
a line, from ``--out``), ``scaling.json``. ``--run`` calls

    fairway campaign run campaigns/seed-table1.json --workers 2 --json --out DIR --resume

with ``DIR`` = ``--work-dir`` (default /tmp/fairway-CAMPAIGN-COMMIT, CAMPAIGN
the campaign file's stem and COMMIT the engine's: the CLI resumes records by
cell, realisation, seed and engine version, so a folder of another campaign
with the same seed would be pooled with this one's), so an
interrupted run continues where it stopped; ``--from-records`` pools an
unfinished run's records the way the CLI does and marks the missing cells.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
# FAIRWAY_ENGINE_ROOT: run the engine from a snapshot of a commit (git archive) while the working tree
# changes under other work; FAIRWAY_ENGINE_COMMIT names that commit in the report
ENGINE_ROOT = Path(os.environ.get("FAIRWAY_ENGINE_ROOT", ROOT))
sys.path.insert(0, str(ENGINE_ROOT))
sys.path.insert(0, str(HERE))

import seakeeping_table1 as t1  # noqa: E402

CAMPAIGN_FILE = ROOT / "campaigns" / "seed-table1.json"
DATA = HERE / "campaign"
RUN_JSON = DATA / "seed-table1.json"
RECORDS = DATA / "seed-table1.records.jsonl"
SCALING_JSON = DATA / "scaling.json"
#: the service's figures (PNGs) of the saved run, referenced from campaign.md
FIG_DIR = HERE / "campaign"
FAIRWAY = [sys.executable, "-m",
           "app.cli"] if not Path("/work/venv/bin/fairway").is_file() else ["/work/venv/bin/fairway"]

# the scaling subset: these cells of the seed campaign, four realisations each
SCALING_CELLS = (("Baltic, KG 2.24 m", 3.0, 6.0, 0.0), ("Baltic, KG 2.24 m", 3.0, 6.0, 90.0),
                 ("Baltic, KG 2.24 m", 3.0, 6.0, 180.0))
SCALING_DURATION_S = 1000.0  # long enough that the realisations, not process start, set the time
SCALING_REALISATIONS = 4

out = t1.Report()


def engine_commit() -> str:
    return os.environ.get("FAIRWAY_ENGINE_COMMIT") or t1.engine_commit(ROOT)


def env() -> dict:
    return {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ENGINE_ROOT)}


# ------------------------------------------------------------------ running

_WORKER = {}


def _init_worker(definition: dict, cache_dir: str) -> None:
    from solvers.seakeeping.campaign import load_campaign

    _WORKER["campaign"], _WORKER["cache_dir"] = load_campaign(definition), cache_dir


def _work(cell_index: int, realisation_index: int) -> dict:
    from solvers.seakeeping.campaign import run_campaign_realisation

    return run_campaign_realisation(_WORKER["campaign"], cell_index, realisation_index,
                                    cache_dir=_WORKER["cache_dir"])


def interleaved_order(campaign) -> list[tuple[int, int]]:
    """(cell, realisation) tasks taking the tables in turn (the first cell of each table, then the second,
    ...), so a run stopped early covers every table's first sea states rather than the first table only."""
    pos, seen = {}, {}
    for c in campaign.cells:
        pos[c.index] = seen.get(c.table, 0)
        seen[c.table] = pos[c.index] + 1
    tables = list(dict.fromkeys(c.table for c in campaign.cells))
    return sorted(((c.index, r) for c in campaign.cells for r in range(campaign.realisations_per_cell)),
                  key=lambda t: (t[1], pos[t[0]], tables.index(campaign.cells[t[0]].table)))


def run_interleaved(workers: int, work_dir: Path, campaign_file: Path = CAMPAIGN_FILE) -> None:
    """Run the campaign's realisations in :func:`interleaved_order` with a process pool, appending each
    record to ``work_dir/records.jsonl`` in the CLI's format (records already there with the right seed
    are kept, as the CLI's --resume does). A record is a function of (campaign, cell, index) alone, so
    ``fairway campaign run --out work_dir --resume`` afterwards only pools them (see run_campaign)."""
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    from app.cli.seakeeping import _cache_dir
    from solvers.seakeeping.campaign import load_campaign, read_definition

    c = load_campaign(campaign_file)
    work_dir.mkdir(parents=True, exist_ok=True)
    path = work_dir / "records.jsonl"
    done = set()
    if path.is_file():
        good = []
        for line in path.read_text().splitlines():
            try:
                r = json.loads(line)
                key = (int(r["cell_index"]), int(r["realisation_index"]))
            except (ValueError, KeyError, TypeError):
                continue
            if key not in done and r.get("seed") == c.seed_for(*key):
                done.add(key)
                good.append(line)
        path.write_text("".join(x + "\n" for x in good))  # drop a torn last line
    tasks = [t for t in interleaved_order(c) if t not in done]
    print(f"{len(done)} records kept, {len(tasks)} to run", flush=True)
    t0 = time.monotonic()
    meta = {"runner": "campaign.py --run --interleave (own pool), then the CLI pooling with --resume",
            "engine_commit": engine_commit(), "started_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
            "load_average_start": os.getloadavg(), "workers": workers, "records_kept": len(done)}
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_init_worker, initargs=(read_definition(campaign_file),
                                                                   str(_cache_dir())))
    with open(path, "a") as f:
        pending, queue = set(), list(reversed(tasks))
        while queue or pending:
            while queue and len(pending) < workers:
                pending.add(pool.submit(_work, *queue.pop()))
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in finished:
                rec = fut.result()
                f.write(json.dumps(rec, allow_nan=False) + "\n")
                f.flush()
                print(f"{time.strftime('%H:%M:%S')} cell {rec['cell_index']} done "
                      f"({rec['wall_s']:.0f} s, capsized {rec['capsized']})", flush=True)
    pool.shutdown()
    meta.update(finished_utc=time.strftime("%Y-%m-%d %H:%M", time.gmtime()), wall_s=time.monotonic() - t0,
                load_average_end=os.getloadavg())
    (work_dir / "interleaved.meta.json").write_text(json.dumps(meta, indent=1) + "\n")


def run_campaign(workers: int, work_dir: Path, campaign_file: Path = CAMPAIGN_FILE, realisations=None) -> dict:
    """``fairway campaign run`` with --json --out work_dir --resume; the output
    and the records are copied into DATA; meta (commit, times) beside them."""
    work_dir.mkdir(parents=True, exist_ok=True)
    cmd = [*FAIRWAY, "campaign", "run", str(campaign_file), "--workers", str(workers), "--json",
           "--out", str(work_dir), "--resume"]
    if realisations:
        cmd += ["--realisations", str(realisations)]
    meta = {"command": " ".join(["fairway", *cmd[len(FAIRWAY):]]), "engine_commit": engine_commit(),
            "started_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()), "load_average_start": os.getloadavg(),
            "workers": workers, "nice": os.nice(0)}
    DATA.mkdir(exist_ok=True)
    (DATA / "seed-table1.meta.json").write_text(json.dumps(meta, indent=1) + "\n")  # kept if interrupted
    t0 = time.monotonic()
    tmp = work_dir / "stdout.json"
    with open(tmp, "w") as f:
        subprocess.run(cmd, cwd=ROOT, env=env(), stdout=f, check=True)
    meta["process_wall_s"] = time.monotonic() - t0
    if (work_dir / "interleaved.meta.json").is_file():
        meta["interleaved"] = json.loads((work_dir / "interleaved.meta.json").read_text())
    meta["load_average_end"] = os.getloadavg()
    meta["finished_utc"] = time.strftime("%Y-%m-%d %H:%M", time.gmtime())
    DATA.mkdir(exist_ok=True)
    RUN_JSON.write_text(json.dumps(read_cli_json(tmp), indent=2, allow_nan=False) + "\n")
    shutil.copy(work_dir / "records.jsonl", RECORDS)
    (DATA / "seed-table1.meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    return meta


def read_cli_json(path: Path) -> dict:
    """The JSON object printed by ``fairway campaign run --json``. Capytaine's
    log (rich, on stdout) can precede it when a worker computes the
    hydrodynamic database: the object starts at the first line that is "{"."""
    text = path.read_text()
    start = 0 if text.startswith("{") else text.find("\n{\n") + 1
    if start == 0 and not text.startswith("{"):
        raise ValueError(f"{path}: no JSON object in the CLI output")
    return json.loads(text[start:])


def assemble(campaign, records: list[dict]) -> dict:
    """The CLI's --json structure from (possibly incomplete) records: cells
    with all their realisations are pooled, the others are missing."""
    from solvers.stats.campaign import campaign_limits, summarise_cell, table1_matrices

    by_cell: dict = {}
    for r in records:
        by_cell.setdefault(r["cell_index"], {})[r["realisation_index"]] = r
    cells = []
    for c in campaign.cells:
        recs = by_cell.get(c.index, {})
        if len(recs) == campaign.realisations_per_cell:
            cells.append(summarise_cell(campaign, c, [recs[k] for k in sorted(recs)]))
    lim = campaign_limits(campaign, cells)
    return {"campaign": campaign.to_dict(), "n_cells": len(campaign.cells),
            "n_realisations": campaign.n_realisations, "total_simulated_s": campaign.total_simulated_s,
            "wall_s": None, "workers": None, "cells": cells, "limits": lim["limits"], "polar": lim["polar"],
            "tables": table1_matrices(campaign, cells), "assembled_from_records": True}


def from_records(path: Path, campaign_file: Path = CAMPAIGN_FILE, realisations: int | None = None) -> None:
    from solvers.seakeeping.campaign import load_campaign

    d = json.loads(Path(campaign_file).read_text())
    if realisations:  # as `fairway campaign run --realisations N`
        d["realisations_per_cell"] = realisations
    c = load_campaign(d)
    recs = []
    for line in path.read_text().splitlines():
        try:
            r = json.loads(line)
        except ValueError:  # a torn last line
            continue
        if r.get("seed") == c.seed_for(r["cell_index"], r["realisation_index"]):
            recs.append(r)
    DATA.mkdir(exist_ok=True)
    RUN_JSON.write_text(json.dumps(assemble(c, recs), indent=2, allow_nan=False) + "\n")
    RECORDS.write_text("".join(json.dumps(r, allow_nan=False) + "\n" for r in recs))


def scaling(work_root: Path) -> None:
    """Time the subset (SCALING_CELLS x SCALING_REALISATIONS x SCALING_DURATION_S)
    with 1 and 2 workers through the CLI; save SCALING_JSON."""
    from solvers.seakeeping.campaign import load_campaign

    d = json.loads(CAMPAIGN_FILE.read_text())
    tables = []
    for name in dict.fromkeys(t for t, *_ in SCALING_CELLS):
        kg = next(t["loadings_kg_m"] for t in d["tables"] if t["name"] == name)
        seas = [{"hs_m": hs, "tz_s": tz} for t, hs, tz, _ in SCALING_CELLS if t == name]
        tables.append({"name": name, "loadings_kg_m": kg, "sea_states": [dict(s) for s in
                                                                         {json.dumps(x): x for x in seas}.values()]})
    sub = dict(d, name="seed-table1-scaling-subset", tables=tables,
               headings_deg=sorted({h for *_, h in SCALING_CELLS}), duration_s=SCALING_DURATION_S,
               realisations_per_cell=SCALING_REALISATIONS,
               description="subset of seed-table1 for timing the campaign against the worker count")
    c = load_campaign(sub)
    work_root.mkdir(parents=True, exist_ok=True)
    f = work_root / "scaling-campaign.json"
    f.write_text(json.dumps(sub, indent=1))
    runs = []
    for workers in (1, 2):
        wd = work_root / f"scaling-w{workers}"
        shutil.rmtree(wd, ignore_errors=True)
        wd.mkdir()
        load0 = os.getloadavg()
        t0 = time.monotonic()
        res = subprocess.run([*FAIRWAY, "campaign", "run", str(f), "--workers", str(workers), "--json",
                              "--out", str(wd)], cwd=ROOT, env=env(), capture_output=True, text=True, check=True)
        wall = time.monotonic() - t0
        (wd / "stdout.json").write_text(res.stdout)
        o = read_cli_json(wd / "stdout.json")
        recs = [json.loads(x) for x in (wd / "records.jsonl").read_text().splitlines()]
        runs.append({"workers": workers, "process_wall_s": wall, "campaign_wall_s": o["wall_s"],
                     "sum_realisation_wall_s": sum(r["wall_s"] for r in recs),
                     "load_average_before": load0, "load_average_after": os.getloadavg(), "cells": o["cells"]})
        print(f"workers {workers}: {wall:.0f} s", flush=True)
    DATA.mkdir(exist_ok=True)
    SCALING_JSON.write_text(json.dumps({
        "engine_commit": engine_commit(), "run_at_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
        "n_cells": len(c.cells), "realisations_per_cell": c.realisations_per_cell, "duration_s": c.duration_s,
        "n_realisations": c.n_realisations, "cpu_count": os.cpu_count(), "campaign": c.to_dict(), "runs": runs},
        indent=1, allow_nan=False) + "\n")


# ------------------------------------------------------------------ report

def fmt(x, d=2):
    return "-" if x is None else f"{x:.{d}f}"


def interval(s, est, lo, hi, d):
    if s.get(est) is None:
        return "-"
    if s.get(lo) is None or s.get(hi) is None:
        return fmt(s[est], d)
    return f"{fmt(s[est], d)} [{fmt(s[lo], d)}, {fmt(s[hi], d)}]"


def cell_intervals_section(run: dict) -> None:
    conf = run["campaign"]["criteria"]["confidence"]
    out(f"## 2. Cell statistics with {100 * conf:g} % intervals")
    out()
    out("What `fairway campaign run --json` gives per cell (docs/campaigns.md): Ochi extremes with a percentile "
        "bootstrap over realisations (none with one realisation: it needs two), V_m with its interval (delta "
        "method on the least-squares fit with one realisation, bootstrap with more), the ML V_m beside the LS "
        "one, capsizes k/n with the Clopper-Pearson interval of the fraction, and the probability of a capsize "
        "within 3 h from the exponential (constant-hazard) mean time to failure with its interval. The capsize "
        "column is the campaign's; these statistics of a capsized record (before the capsize) are shown for "
        "completeness, the matrices show `cap` instead.")
    out()
    for tname in dict.fromkeys(c["table"] for c in run["cells"]):
        out(f"**{tname}**")
        out()
        out("| (Hs, Tz) | beta [deg] | Z_re [m] | phi_e [deg] | V_m LS [m^3] | V_m ML [m^3] | water events | "
            "capsize k/n [CP] | P(capsize in 3 h) | stab. failure k/n [CP] | passed | limiting |")
        out("|---" * 12 + "|")
        for s in (c for c in run["cells"] if c["table"] == tname):
            n = s["n_realisations"]
            out(f"| ({s['hs_m']:g}, {s['tz_s']:g}) | {s['heading_deg']:g} | "
                f"{interval(s, 'zr_extreme_m', 'zr_extreme_lower_m', 'zr_extreme_upper_m', 2)} | "
                f"{interval(s, 'roll_extreme_deg', 'roll_extreme_lower_deg', 'roll_extreme_upper_deg', 1)} | "
                f"{interval(s, 'vm_m3', 'vm_lower_m3', 'vm_upper_m3', 1)} | {fmt(s.get('vm_ml_m3'), 1)} | "
                f"{s['n_water_events']} | {s['n_capsize']}/{n} [{fmt(s['capsize_fraction_lower'])}, "
                f"{fmt(s['capsize_fraction_upper'])}] | "
                f"{interval(s, 'capsize_probability', 'capsize_probability_lower', 'capsize_probability_upper', 2)} | "
                f"{s['n_stability_failure']}/{n} [{fmt(s['stability_failure_fraction_lower'])}, "
                f"{fmt(s['stability_failure_fraction_upper'])}] | {'yes' if s['passed'] else '**no**'} | "
                f"{s['limiting_criterion'] or '-'} |")
        out()


def limits_section(run: dict) -> None:
    crit = run["campaign"]["criteria"]
    out("## 3. Limits: the largest Hs meeting every criterion")
    out()
    out("Criteria (Fairway's documented choices, docs/campaigns.md; the paper gives none): "
        + ", ".join(f"{k} {v:g}" for k, v in crit.items() if v is not None and k.endswith(("_m", "_deg", "_m3",
                                                                                           "limit")))
        + f"; exposure {crit['exposure_s']:g} s, risk {crit['risk']:g}.")
    out("Status: `bounded_above` = every grid point passes (the limit is at least the top Hs), `bounded_below` = "
        "the lowest point fails (the limit is below the grid), `interpolated` between a passing and a failing "
        "point, `extrapolated` within one step beyond the grid. The North Sea lines are single points "
        "(one Hs per Tz), so never interpolated.")
    out()
    out("| KG [m] | Tz [s] | beta [deg] | Hs grid [m] | passed | Hs limit [m] | status | limiting criterion |")
    out("|---" * 8 + "|")
    for r in sorted(run["limits"], key=lambda r: (r["kg_m"], r["tz_s"], r["heading_deg"])):
        out(f"| {r['kg_m']:g} | {r['tz_s']:g} | {r['heading_deg']:g} | {', '.join(f'{h:g}' for h in r['hs_grid_m'])}"
            f" | {', '.join('y' if p else 'n' for p in r['passed'])} | {fmt(r['hs_limit_m'])} | {r['status']} | "
            f"{r['limiting_criterion'] or '-'} |")
    out()
    verdicts = {k: sum(1 for c in run["cells"] if (c["criteria"].get(k) or {}).get("passed") is False)
                for k in ("zr", "roll", "vm", "capsize", "stability_failure")}
    caps = [c["deck_capacity_m3"] for c in run["cells"] if c.get("deck_capacity_m3")]
    cap_m3 = max(caps) if caps else 104.0  # the open well's, for runs whose cells did not carry it
    big = sorted(round(c["vm_m3"]) for c in run["cells"] if c.get("vm_m3") and c["vm_m3"] > cap_m3)
    out(f"Cells failing each criterion (of {len(run['cells'])}): "
        + ", ".join(f"{k} {n}" for k, n in verdicts.items()) + ". "
        f"Where `vm` limits, read the V_m column of section 2: {len(big)} least-squares V_m exceed what the well "
        f"can hold (about {cap_m3:.0f} m^3 on even keel, the cells' `deck_capacity_m3`; here up "
        f"to {big[-1] if big else 0} "
        "m^3), the tail of a fit with shape xi < 1 to few maxima, not a volume the model carries; the ML V_m "
        "beside it is steadier. `zr` fails in most cells because our Z_re is not the paper's quantity (same "
        "section, item 3).")
    out()
    out("Safe headings per sea state (polar table):")
    out()
    out("| KG [m] | (Hs, Tz) | safe headings [deg] | unsafe (limiting criterion) |")
    out("|---|---|---|---|")
    for p in run["polar"]:
        unsafe = ", ".join(f"{u['heading_deg']:g} ({u['criterion']})" for u in p["unsafe_headings"])
        out(f"| {p['kg_m']:g} | ({p['hs_m']:g}, {p['tz_s']:g}) | "
            f"{', '.join(f'{h:g}' for h in p['safe_headings_deg']) or 'none'} | {unsafe or '-'} |")
    out()


def campaign_time_paragraph(records: list[dict]) -> None:
    """The seed campaign's own wall time against the issues' targets (meta of DATA)."""
    sim = sum(r["simulated_s"] for r in records)
    walls = sum(r["wall_s"] for r in records)
    meta_p = DATA / "seed-table1.meta.json"
    meta = json.loads(meta_p.read_text()) if meta_p.is_file() else {}
    total_min = meta.get("total_wall_min") or meta.get("process_wall_s", 0.0) / 60
    n_r = max(r["realisation_index"] for r in records) + 1
    if not total_min:
        out(f"The seed campaign itself: {sim:.0f} s simulated, {walls / 60:.1f} min of realisation walls; its wall "
            "time was not recorded (an unfinished run).")
    elif n_r == 1:
        out(f"The seed campaign itself: {sim:.0f} s simulated (records end at a capsize), {walls / 60:.1f} min "
            f"of realisation walls in {total_min:.1f} min on 2 workers (issue target for 1 realisation a cell: "
            f"10 min; " + ("met" if total_min <= 10 else "not met") + f"), {sim / walls:.1f}x real time per "
            f"record on average. Ten realisations a cell scale this to about {10 * total_min:.0f} min on the "
            f"same 2 workers (target 30 min: " + ("met" if 10 * total_min <= 30 else
                                                 f"not met, {10 * total_min / 30:.1f}x short") + ").")
    else:
        la = meta.get("load_average_start"), meta.get("load_average_end")
        out(f"The seed campaign itself, {n_r} realisations a cell: {sim:.0f} s simulated (records end at a "
            f"capsize), {walls / 60:.1f} min of realisation walls in **{total_min:.1f} min** on 2 workers "
            f"(issue 17's target for the {len(records)}-record campaign: 15 min; "
            + ("met" if total_min <= 15 else f"not met, {total_min / 15:.1f}x") + f"), {sim / walls:.1f}x real time "
            "per record on average (2 records at once on the 2 cores"
            + (f", load average {la[0][0]:.1f} at the start and {la[1][0]:.1f} at the end" if la[0] and la[1] else "")
            + (f", the run at nice {meta['nice']}" if meta.get("nice") else "") + "). "
            "A wall time on cores shared with other jobs is not the campaign's own: docs/performance.md has "
            "the reading.")
        one = meta.get("one_realisation")
        if one:
            out(f"With one realisation a cell (`{one['command']}`, {one['started_utc']} UTC, engine "
                f"{one['engine_commit']}, load average {one['load_average_start']:.1f} at the start): "
                f"**{one['wall_min']:.1f} min** on 2 workers (target 10 min: "
                + ("met" if one['wall_min'] <= 10 else "not met") + ").")


def scaling_section(records=None) -> None:
    out("## 4. Campaign time against workers")
    out()
    if not SCALING_JSON.is_file():
        out("The timing subset was not measured for this run (`docs/validation/campaign.py --scaling`; the "
            "arranged vessel's is in `docs/validation/campaign.md`, section 4).")
        out()
        if records:
            campaign_time_paragraph(records)
            out()
        return
    sc = json.loads(SCALING_JSON.read_text())
    out(f"Subset of the seed campaign: {sc['n_cells']} cells x {sc['realisations_per_cell']} realisations x "
        f"{sc['duration_s']:g} s = {sc['n_realisations']} realisations, through `fairway campaign run` (process "
        f"wall time, model build from the on-disk hydrodynamic cache and process start included), engine "
        f"{sc['engine_commit'].split(' ')[0]}, {sc['run_at_utc']} UTC, {sc['cpu_count']} cores shared with other "
        "jobs.")
    out()
    out("| workers | wall [s] | campaign wall (CLI) [s] | sum of realisation walls [s] | speed-up | efficiency | "
        "load average before / after |")
    out("|---|---|---|---|---|---|---|")
    base = sc["runs"][0]["process_wall_s"]
    for r in sc["runs"]:
        sp = base / r["process_wall_s"]
        out(f"| {r['workers']} | {r['process_wall_s']:.0f} | {r['campaign_wall_s']:.0f} | "
            f"{r['sum_realisation_wall_s']:.0f} | {sp:.2f} | {sp / r['workers']:.2f} | "
            + (f"{r['load_average_before'][0]:.1f} / {r['load_average_after'][0]:.1f} |"
               if r.get("load_average_before") else "not recorded |"))
    out()
    if sc.get("note"):
        out(f"Note: {sc['note']}.")
        out()
    r1, r2 = sc["runs"][0], sc["runs"][-1]
    ratio = r2["sum_realisation_wall_s"] / r1["sum_realisation_wall_s"]
    speedup = r1["process_wall_s"] / r2["process_wall_s"]
    out(f"Reading: {r2['workers']} workers ran the subset {speedup:.2f}x as fast as 1 (ideal {r2['workers']}x). "
        f"With two at once each realisation took {ratio:.1f}x as long as alone (summed walls "
        f"{r1['sum_realisation_wall_s']:.0f} -> {r2['sum_realisation_wall_s']:.0f} s), i.e. the second core was "
        "only partly free: other jobs shared the 2 cores (load averages above). The workers share nothing but "
        "the on-disk hydrodynamic cache and the realisations are independent, so on free cores the campaign "
        "time falls as 1/workers up to the process start and model build.")
    if records:
        out()
        campaign_time_paragraph(records)
    out()
    pairs = list(zip(*(strip_cells(r["cells"]) for r in sc["runs"]), strict=False))
    same = all(json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True) for a, b in pairs)
    rel = max((abs(a[k] - b[k]) / abs(a[k]) for a, b in pairs for k in ("zr_extreme_m", "roll_extreme_deg", "vm_m3")
               if isinstance(a.get(k), float) and isinstance(b.get(k), float) and a[k]), default=0.0)
    out("Cell summaries with 1 and 2 workers: " + ("identical (timing fields aside)." if same else
        f"**not bit-identical**: Z_re, phi_e, V_m agree to {rel:.0e} relative (the radiation fit's last bits "
        "differ between model builds, docs/validation/seakeeping.md section 1; reported)."))
    out()
    out(f"The subset's cells ({sc['realisations_per_cell']} realisations of {sc['duration_s']:g} s each, "
        "with the bootstrap intervals of the Ochi extremes over realisations; other seeds than the table's):")
    out()
    out("| cell | Z_re [m] | phi_e [deg] | V_m [m^3] (method) | capsize k/n [CP] |")
    out("|---|---|---|---|---|")
    for s in sc["runs"][-1]["cells"]:
        out(f"| {s['table']} ({s['hs_m']:g}, {s['tz_s']:g}) {s['heading_deg']:g} deg | "
            f"{interval(s, 'zr_extreme_m', 'zr_extreme_lower_m', 'zr_extreme_upper_m', 2)} | "
            f"{interval(s, 'roll_extreme_deg', 'roll_extreme_lower_deg', 'roll_extreme_upper_deg', 1)} | "
            f"{interval(s, 'vm_m3', 'vm_lower_m3', 'vm_upper_m3', 1)} ({s.get('vm_interval_method') or '-'}) | "
            f"{s['n_capsize']}/{s['n_realisations']} [{fmt(s['capsize_fraction_lower'])}, "
            f"{fmt(s['capsize_fraction_upper'])}] |")
    out()


SERVICE_FIGURES = (("table1", "roll_extreme_deg"), ("table1", "zr_extreme_m"), ("table1", "vm_m3"), ("polar", None))


def stored_result(run: dict) -> tuple[dict, dict]:
    """(``jobs.result``, ``jobs.request``) of a service campaign holding the CLI run ``run``: the
    worker's aggregation (``workers.seakeeping.summarise``) of the same cell summaries,
    ``campaign_limits`` and ``table1_matrices`` made JSON-able by ``workers.jobstate.jsonable``,
    under the keys the API reads (``matrices``, ``limits``; ``request.criteria``)."""
    from solvers.seakeeping.campaign import load_campaign
    from solvers.stats.campaign import campaign_limits, table1_matrices
    from workers.jobstate import jsonable

    campaign = load_campaign(run["campaign"])
    result = {"limits": jsonable(campaign_limits(campaign, run["cells"])),
              "matrices": jsonable(table1_matrices(campaign, run["cells"]))}
    return result, {"criteria": run["campaign"]["criteria"]}


def service_figures_section(run: dict) -> None:
    """The figures ``GET /v1/seakeeping-campaigns/{id}/plots/table1.png?quantity=...`` and
    ``.../plots/polar.png`` (and the dashboard) show for this result, drawn by ``app.plots.seakeeping``
    as ``app.api.campaign_plots`` calls it, saved in ``campaign/`` (``FIG_DIR``)."""
    from seakeeping import service_figure_markdown  # docs/validation/seakeeping.py

    from app.plots.seakeeping import polar_data, table1_data

    result, request = stored_result(run)
    out("## 5. The service's figures for this campaign")
    out()
    out("The same result as the service stores it (the worker's aggregation of these cell summaries: "
        "`campaign_limits`, `table1_matrices`) drawn by the service's own plotting code "
        "(`app.plots.seakeeping`, called as `app.api.campaign_plots` calls it): the PNGs that "
        "`GET /v1/seakeeping-campaigns/{id}/plots/table1.png?quantity=...` and `.../plots/polar.png` return "
        "and the dashboard shows. No paper values here (section \"Table 1: the paper beside Fairway\" has them).")
    out()
    FIG_DIR.mkdir(parents=True, exist_ok=True)
    for name, quantity in SERVICE_FIGURES:
        make = ((lambda q=quantity: table1_data(result["matrices"] or [], q)) if name == "table1" else
                (lambda: polar_data(result["limits"] or {}, request["criteria"])))
        png = FIG_DIR / f"service_{name}{'_' + quantity if quantity else ''}.png"
        for line in service_figure_markdown(make, png, f"`{name}?quantity={quantity}`" if quantity else f"`{name}`"):
            out(line)


def strip_cells(cells):
    return [{k: v for k, v in c.items() if "wall" not in k and "realtime" not in k} for c in cells]


def run_section(run: dict, records: list[dict], campaign_file: Path = CAMPAIGN_FILE) -> None:
    meta_p = DATA / "seed-table1.meta.json"
    meta = json.loads(meta_p.read_text()) if meta_p.is_file() else {}
    done = {c["cell_index"] for c in run["cells"] if c.get("n_realisations", 0) > 0}
    c = run["campaign"]
    out("## 1. The run")
    out()
    out(f"`{rel(campaign_file)}` (vessel `{c['vessel']}`): {run['n_cells']} cells x {c['realisations_per_cell']} "
        f"realisation{'s' if c['realisations_per_cell'] > 1 else ''} x "
        f"{c['duration_s']:g} s, seed {c['seed']}, options {json.dumps(c['options'])}.")
    if meta:
        out(f"Run {meta.get('started_utc')} - {meta.get('finished_utc')} UTC with `{meta.get('command')}`, "
            f"engine commit {meta.get('engine_commit')}; wall {meta.get('process_wall_s', 0) / 60:.1f} min "
            f"(load average {meta['load_average_start'][0]:.1f} at the start"
            + (f", {meta['load_average_end'][0]:.1f} at the end" if meta.get("load_average_end") else "")
            + (f"; the run at nice {meta['nice']}" if meta.get("nice") else "") + ", the machine's 2 cores shared).")
    il = meta.get("interleaved")
    if il:
        out(f"The realisations ran in `interleaved_order` (tables in turn) by {il['runner']}: "
            f"{il['started_utc']} - {il['finished_utc']} UTC, {il['wall_s'] / 60:.1f} min on {il['workers']} "
            f"workers ({il['records_kept']} records kept from an earlier run), load average "
            f"{il['load_average_start'][0]:.1f} at the start.")
    if meta.get("note"):
        out(meta["note"])
    if run.get("wall_s") and not meta.get("note"):
        out(f"CLI campaign wall time {run['wall_s'] / 60:.1f} min on {run.get('workers')} workers.")
    if run.get("assembled_from_records"):
        out("This output was pooled from the records of an unfinished run (`--from-records`), as the CLI pools "
            "them.")
    missing = [i for i in range(run["n_cells"]) if i not in done]
    out(f"Cells done: {len(done)} of {run['n_cells']}" + (
        f"; **missing** (not run: the run did not finish before the report was written): {missing}" if missing
        else "."))
    if records:
        rt = sorted(r["realtime_factor"] for r in records if r.get("realtime_factor"))
        wall = sum(r["wall_s"] for r in records)
        nc = sorted({r.get("n_wave_components") for r in records if r.get("n_wave_components")})
        out(f"Realisations: real-time factor per record (wall of the worker, 2 workers sharing the 2 cores) "
            f"min {rt[0]:.1f}, median {rt[len(rt) // 2]:.1f}, max {rt[-1]:.1f}; sum of realisation walls "
            f"{wall / 60:.1f} min" + (f"; wave components {nc}" if nc else "") + f"; "
            f"{sum(1 for r in records if r['capsized'])} capsized, "
            f"{sum(1 for r in records if r['stability_failure'])} with a stability failure.")
    out()


def set_data_dir(path: Path) -> None:
    """Read and write the saved runs (and the service's figures) in ``path`` instead of
    docs/validation/campaign: the open-well campaign, or development."""
    global DATA, RUN_JSON, RECORDS, SCALING_JSON, FIG_DIR
    DATA = FIG_DIR = Path(path).resolve()
    RUN_JSON, RECORDS, SCALING_JSON = (DATA / "seed-table1.json", DATA / "seed-table1.records.jsonl",
                                       DATA / "scaling.json")


OPEN_WELL_CAMPAIGN = ROOT / "campaigns" / "seed-table1-open-well.json"
ARRANGED_DATA = HERE / "campaign"
OPEN_WELL_DATA = HERE / "campaign-open-well"


def rel(path: Path) -> str:
    p = Path(path).resolve()
    return p.relative_to(ROOT).as_posix() if p.is_relative_to(ROOT) else str(path)


def load_saved(data: Path):
    """(run, records, meta) saved in ``data`` by ``--run``, or None when the run is not there."""
    run_p = data / "seed-table1.json"
    if not run_p.is_file():
        return None
    rec_p, meta_p = data / "seed-table1.records.jsonl", data / "seed-table1.meta.json"
    records = [json.loads(x) for x in rec_p.read_text().splitlines()] if rec_p.is_file() else []
    return json.loads(run_p.read_text()), records, (json.loads(meta_p.read_text()) if meta_p.is_file() else {})


def run_line(label: str, data: Path, saved) -> str:
    run, records, meta = saved
    n_cap = sum(1 for r in records if r["capsized"])
    sim = sum(r["simulated_s"] for r in records)
    rt = sorted(r["realtime_factor"] for r in records if r.get("realtime_factor"))
    wall = meta.get("process_wall_s")
    la = meta.get("load_average_start"), meta.get("load_average_end")
    return (f"| {label} | `{rel(data)}` | {str(meta.get('engine_commit', '?'))[:7]} | {meta.get('started_utc', '?')} - "
            f"{meta.get('finished_utc', '?')} | " + (f"{wall / 60:.1f}" if wall else "-")
            + f" | {meta.get('workers', '-')} | "
            + (f"{la[0][0]:.1f} / {la[1][0]:.1f}" if la[0] and la[1] else "-") + f" | {meta.get('nice', '-')} | "
            f"{len(records)} | {n_cap} | {sim / 3600:.1f} | " + (f"{rt[len(rt) // 2]:.0f}" if rt else "-") + " |")


def vessels_section() -> None:
    """Section 6: Table 1 on the arranged fishing-24 and on fishing-24-open-well beside the paper's, the
    capsized-cell counts against the paper's 15 and the paper's findings checked on each vessel."""
    out("## 6. Both vessels: the arranged `fishing-24` and `fishing-24-open-well` (issue 17 item 5)")
    out()
    arranged, open_well = load_saved(ARRANGED_DATA), load_saved(OPEN_WELL_DATA)
    out("`campaigns/seed-table1.json` names the arranged `fishing-24` (docs/vessels/fishing-24.md, 'Deck "
        "arrangement': closed forecastle with the wheelhouse on it, a 14.8 m aft working well, bilge keels); "
        "`campaigns/seed-table1-open-well.json` is the same campaign (same cells, seed, options, criteria) on "
        "`fishing-24-open-well`, the hull before its arrangement (one open well to the stem, no forecastle, no "
        "bilge keels). Both with Ikeda's roll damping (the engine's default), 10 realisations a cell. Regenerate "
        "from a snapshot of the engine commit (the working tree may change meanwhile):")
    out()
    out("    git archive COMMIT | tar -x -C /tmp/fw-COMMIT")
    out("    FAIRWAY_ENGINE_ROOT=/tmp/fw-COMMIT FAIRWAY_ENGINE_COMMIT=COMMIT \\")
    out("      /work/venv/bin/python docs/validation/campaign.py --run --realisations 10 --workers 2")
    out("    FAIRWAY_ENGINE_ROOT=/tmp/fw-COMMIT FAIRWAY_ENGINE_COMMIT=COMMIT \\")
    out("      /work/venv/bin/python docs/validation/campaign.py --run --realisations 10 --workers 2 \\")
    out("      --campaign campaigns/seed-table1-open-well.json --data-dir docs/validation/campaign-open-well \\")
    out("      --md docs/validation/campaign-open-well.md")
    out("    /work/venv/bin/python docs/validation/campaign.py --from-json   # this section, once both exist")
    out("    /work/venv/bin/python docs/validation/seakeeping.py --from-json")
    out()
    runs = [(lab, d, sv) for lab, d, sv in (("fishing-24", ARRANGED_DATA, arranged),
                                             ("fishing-24-open-well", OPEN_WELL_DATA, open_well)) if sv]
    missing = [lab for lab, sv in (("fishing-24", arranged), ("fishing-24-open-well", open_well)) if not sv]
    if missing:
        out("Not run yet: " + ", ".join(f"`{m}`" for m in missing) + " (the commands above).")
        out()
    if not runs:
        return
    out("| vessel | saved in | engine | UTC | wall [min] | workers | load average start / end | nice | records | "
        "capsized records | simulated [h] | median real-time factor per record |")
    out("|---" * 12 + "|")
    for lab, d, sv in runs:
        out(run_line(lab, d, sv))
    out()
    paper = t1.parse_table1()
    triples = [(lab, sv[0]["tables"], sv[1]) for lab, _, sv in runs]
    out("### Table 1 on both vessels beside the paper")
    out()
    out("Z_re [m] / phi_e [deg] / V_m [m^3]; **cap** k/n: k of the cell's n realisations capsized (the statistics of "
        "such a cell are not shown, as the paper shades its capsized cells); (sf k/n) stability failure without "
        "capsize in k of n; cap? no numbers in the paper's OCR (probably shaded); `-` statistic not defined.")
    out()
    for line in t1.side_by_side_vessels_markdown(paper, triples):
        out(line)
    out("### Capsized cells beside the paper's 15")
    out()
    out("The paper ran one record a cell; the service marks a cell **cap** when any of its realisations capsized. "
        "Three readings, each against the goal of issue 17 (within 1.5 times the paper's 15: 10 to 22 cells); the "
        "agreement columns compare cell by cell with the paper's shaded and probable cells (the service's reading).")
    out()
    for line in t1.capsize_count_markdown(paper, triples):
        out(line)
    out()
    out("### Where neither capsized: the run's statistics against the paper's")
    out()
    for line in t1.ratio_markdown(paper, [(lab, m) for lab, m, _ in triples]):
        out(line)
    out()
    out("### The paper's six findings on each vessel")
    out()
    out("Checks defined before the comparison (`seakeeping_table1.pattern_checks`, a capsize counts as an infinite "
        "roll), the last row the fourth on the KG 2.24 m tables alone (the issue's target).")
    out()
    rows = {lab: t1.findings_rows(m) for lab, m, _ in triples}
    for line in t1.findings_markdown(t1.findings_rows(t1.paper_as_matrices(paper)), list(rows.items())):
        out(line)
    out()
    for lab, r in rows.items():
        out(f"- `{lab}`: " + t1.pattern_summary(r).replace("The paper's findings on Fairway's table. ", ""))
    out()
    if arranged and open_well:
        reading(paper, arranged, open_well)


def _heading_caps(matrices, heading_deg):
    k = n = 0
    for m in matrices:
        i = [float(h) for h in m["rows_heading_deg"]].index(float(heading_deg))
        for c in m["cells"][i]:
            if c.get("capsized") is not None:
                n += 1
                k += bool(c["capsized"])
    return k, n


def reading(paper, arranged, open_well) -> None:
    """The reading of section 6: the numbers from the tables above, the reasons in prose (their
    discussion in docs/validation/seakeeping.md sections 3 and 5)."""
    a_m, o_m = arranged[0]["tables"], open_well[0]["tables"]
    na = t1.capsize_counts(paper, a_m, arranged[1])
    no = t1.capsize_counts(paper, o_m, open_well[1])
    total = na["paper"] + na["paper_inferred"]
    fa, fo = t1.findings_rows(a_m), t1.findings_rows(o_m)
    held = lambda rows: [r["check"].split(":")[0] for r in rows[:6] if r["passed"]]  # noqa: E731
    h = {lab: {b: _heading_caps(m, b) for b in (0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0)}
         for lab, m in (("a", a_m), ("o", o_m))}
    ra = {r["label"]: r for r in t1.ratio_summary(paper, a_m)}
    out("### Reading")
    out()
    out(f"**Capsized cells.** On the arranged `fishing-24` {na['any']} of {na['n_cells']} cells capsize in at "
        f"least one of the 10 realisations, {na['majority']} in at least half, {na['first']} in realisation 0 "
        f"alone, against the paper's {total}: the goal of issue 17 (within 1.5 times, 10 to 22 cells) is "
        + ("met" if t1.within_ratio(na["any"], total, 1.5) else "**not met**") + " in the service's reading"
        + (", met in the one-record reading" if t1.within_ratio(na["first"], total, 1.5) and
           not t1.within_ratio(na["any"], total, 1.5) else "") + ". "
        f"Every one of the paper's {na['both'] + na['paper_only']} capsized cells "
        + ("capsizes here too" if na["paper_only"] == 0 else f"but {na['paper_only']} capsizes here too")
        + f"; the excess is {na['run_only']} cells where the paper has numbers. On `fishing-24-open-well` "
        f"{no['any']} cells capsize ({no['first']} in realisation 0).")
    out()
    out(f"**The six findings.** {len(held(fa))} of six hold on `fishing-24` ({'; '.join(held(fa))}), "
        f"{len(held(fo))} on `fishing-24-open-well`. "
        + ("The fourth, every capsize at 60-150 deg, fails on both: " if not fa[3]["passed"] and not fo[3]["passed"]
           else "")
        + f"the arranged vessel capsizes at 30 deg in {h['a'][30.0][0]} of {h['a'][30.0][1]} cells and at "
        f"180 deg in {h['a'][180.0][0]} of {h['a'][180.0][1]} (the open well: {h['o'][30.0][0]} and "
        f"{h['o'][180.0][0]}); at 0 deg in {h['a'][0.0][0]}. Where neither capsized, the arranged vessel's "
        f"phi_e is {ra['phi_e']['median']:.2f} times the paper's (median of {ra['phi_e']['n']} cells, "
        f"{ra['phi_e']['within_2x']} within a factor 2).")
    out()
    out("Capsized records (of the realisations run) per heading, over the three tables:")
    out()
    out("| beta [deg] | fishing-24 | fishing-24-open-well |")
    out("|---|---|---|")
    by = {}
    for lab, recs in (("a", arranged[1]), ("o", open_well[1])):
        for r in recs:
            k, n = by.setdefault((lab, float(r["heading_deg"])), [0, 0])
            by[(lab, float(r["heading_deg"]))] = [k + bool(r["capsized"]), n + 1]
    for b in sorted({b for _, b in by}):
        out(f"| {b:g} | {'/'.join(map(str, by.get(('a', b), ['-', '-'])))} | "
            f"{'/'.join(map(str, by.get(('o', b), ['-', '-'])))} |")
    out()
    wa = max(c["water_max_m3"] for c in arranged[0]["cells"])
    wo = max(c["water_max_m3"] for c in open_well[0]["cells"])
    out(f"**Why it disagrees.** The arrangement holds less water (the largest volume on deck in any record "
        f"{wa:.0f} m^3 against the open well's {wo:.0f} m^3) and the bilge keels raise the roll damping; together "
        "they cut the capsizes at 30-150 deg (table above), but not in head seas, where they rise: the capsizes at "
        "180 deg are not made by green water over the bow into an open well, nor by too little damping. That "
        "the closed forecastle, part of the hull the sea pressure acts on, goes with more head-sea capsizes "
        "points at the restoring's variation as the bow immerses, i.e. at the parametric candidate below; it is "
        "not shown here. In head seas a long-crested sea "
        "does not excite roll on a symmetric hull, yet the roll grows from a fraction of a degree to a capsize "
        "within minutes, at about the natural roll period, while the ship heaves and pitches: an instability "
        "of the upright motion (parametric roll through the non-linear Froude-Krylov restoring is the "
        "candidate; a yaw-roll coupling through the autopilot's heading errors and the damping at large roll "
        "are the others), not a forced response. It is the open question of docs/validation/seakeeping.md "
        "sections 3 and 5 and it is not settled here; the paper's vessel rolls 17-21 deg in the same head "
        "seas, so its model has such roll too, bounded where ours is not, on a hull whose lines the paper "
        "does not give. The other differences (the hull's range of stability at KG 3.04 m, the Z_re "
        "reading, V_m bound by the deck, one record against ten) are in docs/validation/seakeeping.md "
        "section 3. Nothing was fitted to Table 1.")
    out()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--run", action="store_true", help="run the seed campaign (resumable), then write the report")
    g.add_argument("--from-json", action="store_true", help="write the report from the saved run (default)")
    g.add_argument("--from-records", type=Path, metavar="RECORDS.jsonl",
                   help="pool an unfinished run's records, save them as the run, write the report")
    ap.add_argument("--scaling", action="store_true", help="also time the subset with 1 and 2 workers")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--realisations", type=int, help="realisations per cell (overrides the campaign file's)")
    ap.add_argument("--interleave", action="store_true",
                    help="with --run: realisations in interleaved_order first (own pool), then the CLI pools them")
    ap.add_argument("--work-dir", type=Path, default=None,
                    help="run folder (default /tmp/fairway-CAMPAIGN-COMMIT: the campaign file's "
                         "stem, the engine's commit)")
    ap.add_argument("--campaign", type=Path, default=CAMPAIGN_FILE, help="campaign file (development: a subset)")
    ap.add_argument("--data-dir", type=Path, help=f"saved runs (default {DATA.relative_to(ROOT)})")
    ap.add_argument("--md", type=Path, default=HERE / "campaign.md", help="report to write")
    args = ap.parse_args(argv)
    if args.data_dir:
        set_data_dir(args.data_dir)
    if args.work_dir is None:
        # named by the campaign file too: the CLI resumes records by cell, realisation, seed and engine,
        # and the open-well campaign has the arranged one's seed and cells, so one folder would pool them
        args.work_dir = Path(f"/tmp/fairway-{args.campaign.stem}-{engine_commit().split(' ')[0]}")
    if args.scaling:
        scaling(args.work_dir.parent / (args.work_dir.name + "-scaling"))
    if args.run:
        if args.interleave:
            run_interleaved(args.workers, args.work_dir, args.campaign)
        run_campaign(args.workers, args.work_dir, args.campaign, args.realisations)
    elif args.from_records:
        from_records(args.from_records, args.campaign, args.realisations)
    out("# Seed campaign: Fairway's Table 1 with intervals, limits, timing")
    out()
    out("<!-- generated by docs/validation/campaign.py; edit the script, not this file -->")
    out()
    vessel = json.loads(args.campaign.read_text()).get("vessel", "fishing-24")
    out(f"The paper's campaign (Jankowski & Laskowski, STAB 2006, Table 1) as `{rel(args.campaign)}` "
        f"(docs/campaigns.md) on Fairway's `{vessel}` (docs/vessels/fishing-24.md). Regenerate: "
        f"`docs/validation/campaign.py --from-json` (from `{rel(DATA)}/`), `--run` (the 63 cells "
        "again, resumable), `--scaling` (the timing subset). The figures and the discussion of why cells "
        "differ from the paper's are in `docs/validation/seakeeping.md`"
        + ("." if DATA == ARRANGED_DATA.resolve() else "; both vessels side by side in `docs/validation/campaign.md`, "
           "section 6."))
    out()
    if not RUN_JSON.is_file():
        out("The seed campaign has not been run yet (`--run`).")
        out()
        scaling_section()
        args.md.write_text("\n".join(out.lines) + "\n")
        return
    run = json.loads(RUN_JSON.read_text())
    records = [json.loads(x) for x in RECORDS.read_text().splitlines()] if RECORDS.is_file() else []
    run_section(run, records, args.campaign)
    out("### Table 1: the paper beside Fairway")
    out()
    out("Z_re [m] / phi_e [deg] / V_m [m^3]; **cap** capsized (Fairway: capsize time), (sf) stability failure "
        "without capsize, cap? no numbers in the paper's OCR (probably shaded), `-` statistic not defined.")
    out()
    paper = t1.parse_table1()
    for line in t1.side_by_side_markdown(paper, run["tables"], records):
        out(line)
    for line in t1.pattern_markdown(t1.pattern_checks(t1.paper_as_matrices(paper)),
                                    t1.pattern_checks(run["tables"])):
        out(line)
    out()
    out(t1.pattern_summary(t1.pattern_checks(run["tables"])))
    out()
    out("Why cells differ from the paper's (hull, open well, the Z_r and V_m definitions, the realisations): "
        "`docs/validation/seakeeping.md`, section 3. Nothing is tuned to Table 1.")
    out()
    cell_intervals_section(run)
    limits_section(run)
    scaling_section(records)
    service_figures_section(run)
    if DATA == ARRANGED_DATA.resolve():
        vessels_section()
    args.md.write_text("\n".join(out.lines) + "\n")


if __name__ == "__main__":
    main()
