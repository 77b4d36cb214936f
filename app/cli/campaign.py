"""``fairway campaign run|validate FILE.json``: a seakeeping campaign on this machine.

``run`` simulates every (cell, realisation) of the campaign (docs/campaigns.md)
with a pool of ``--workers`` processes (spawn context; each worker builds a
model once per loading and keeps it), draws a progress bar on stderr (cells
and realisations done, time left), pools each cell over its realisations and
prints the cells, the limits and the polar table of safe headings (one JSON
object with ``--json``). ``--out DIR`` also writes ``campaign.json`` (the
normalised definition), ``records.jsonl`` (one realisation per line),
``cells.json``/``cells.csv``, ``limits.json``/``limits.csv`` and
``tables.json`` (Table-1 matrices). ``--workers 1`` runs in this process.
``--resume`` (with ``--out``) keeps the realisations of an interrupted run
found in ``records.jsonl`` whose cell, index, seed and engine version match,
and runs the rest (a folder whose ``campaign.json`` is another campaign, say
the same cells and seed on another vessel, is refused): records of another engine version (or of none, written
before records carried it) are recomputed, never pooled, and stderr says how
many.
Ctrl-C (or a failing realisation) stops the workers at once.

``validate`` prints the normalised definition and the total simulated time.
"""
from __future__ import annotations

import contextlib
import json
import multiprocessing
import sys
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import TYPE_CHECKING

from app.cli import CLIError
from app.cli.progress import ProgressBar
from app.cli.seakeeping import _cache_dir

if TYPE_CHECKING:
    from solvers.seakeeping.campaign import Campaign

MAX_WORKERS = 64

# one pool process's campaign, set by _init_worker (the pool's initializer)
_WORKER_CAMPAIGN: Campaign | None = None
_WORKER_CACHE_DIR: str | None = None


def register(sub) -> None:
    p = sub.add_parser("campaign", help="seakeeping campaigns: Monte Carlo over loadings, sea states and headings")
    s = p.add_subparsers(dest="campaign_command", metavar="ACTION")
    r = s.add_parser("run", help="run a campaign locally and print cells and limits")
    r.add_argument("file", metavar="FILE.json", type=Path, help="campaign definition (docs/campaigns.md)")
    r.add_argument("--realisations", type=int, help="realisations per cell (overrides the file's)")
    r.add_argument("--workers", type=int, default=1, help="worker processes (default 1: in this process)")
    r.add_argument("--json", action="store_true", help="print one JSON object")
    r.add_argument("--out", type=Path, help="write records, cells, limits and tables (JSON, CSV) to this folder")
    r.add_argument("--resume", action="store_true",
                   help="keep the realisations in --out DIR/records.jsonl (same campaign and seeds); run the rest")
    r.set_defaults(func=_run)
    v = s.add_parser("validate", help="check a campaign file; print the normalised definition and its budget")
    v.add_argument("file", metavar="FILE.json", type=Path)
    v.set_defaults(func=_validate)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _load(path: Path, realisations: int | None = None):
    from solvers.seakeeping.campaign import load_campaign, read_definition  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    d = read_definition(path)
    if realisations is not None and isinstance(d, dict):
        d = dict(d, realisations_per_cell=realisations)
    return load_campaign(d)


def _budget(c) -> dict:
    from solvers.seakeeping.campaign import MAX_SIMULATED_S  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    return {"n_cells": len(c.cells), "realisations_per_cell": c.realisations_per_cell,
            "n_realisations": c.n_realisations, "total_simulated_s": c.total_simulated_s,
            "max_simulated_s": MAX_SIMULATED_S}


def _validate(args) -> int:
    c = _load(args.file)
    json.dump({"campaign": c.to_dict(), **_budget(c)}, sys.stdout, indent=2)
    print()
    return 0


def _init_worker(definition: dict, cache_dir: str) -> None:
    global _WORKER_CAMPAIGN, _WORKER_CACHE_DIR
    from solvers.seakeeping.campaign import load_campaign  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    _WORKER_CAMPAIGN = load_campaign(definition)
    _WORKER_CACHE_DIR = cache_dir


def _work(cell_index: int, realisation_index: int) -> dict:
    from solvers.seakeeping.campaign import run_campaign_realisation  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    assert _WORKER_CAMPAIGN is not None, "_init_worker runs first"
    return run_campaign_realisation(_WORKER_CAMPAIGN, cell_index, realisation_index, cache_dir=_WORKER_CACHE_DIR)


class _Progress:
    """Cells and realisations done, elapsed and time left, on one stderr line
    (:class:`app.cli.progress.ProgressBar`; off a terminal one line per realisation)."""

    def __init__(self, n_cells: int, per_cell: int, stream=None, width: int = 28):
        self.n_cells, self.per_cell = n_cells, per_cell
        self.total = n_cells * per_cell
        self.bar = ProgressBar(self.total, stream, width=width, min_interval_s=0.0, log_steps=self.total)

    @property
    def base(self) -> int:
        return int(self.bar.base)

    @base.setter
    def base(self, n: int) -> None:  # realisations done before this run (resumed): not in the rate
        self.bar.base = n

    def show(self, done: int, cells_done: int) -> None:
        self.bar.show(done, f"cells {cells_done}/{self.n_cells}, realisations {done}/{self.total}")


def _execute(c, tasks: list, workers: int, cache_dir: str, on_record) -> None:
    if not tasks:
        return
    if workers == 1:
        _init_worker(c.to_dict(), cache_dir)
        for t in tasks:
            on_record(_work(*t))
        return

    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_init_worker, initargs=(c.to_dict(), cache_dir))
    try:
        # in cell order, a bounded number in flight, so cells complete early and memory stays small
        pending: set[Future[dict]] = set()
        queue = list(reversed(tasks))
        while queue or pending:
            while queue and len(pending) < 2 * workers:
                pending.add(pool.submit(_work, *queue.pop()))
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in finished:
                on_record(f.result())
    except BaseException:  # Ctrl-C or a failed realisation: do not wait for the running ones
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _previous_records(c, path: Path, engine: str, stream=None) -> list[dict]:
    """Records of an earlier run of the same campaign in ``path`` (records.jsonl):
    those whose cell, realisation and seed match and that engine ``engine`` made;
    a torn last line is dropped; ``stream`` (default stderr) is told of records of
    other engines, which are left to be recomputed."""
    if not path.is_file():
        return []
    keep, seen = [], set()
    other: dict[str, int] = {}
    for line in path.read_text().splitlines():
        try:
            rec = json.loads(line)
            key = (int(rec["cell_index"]), int(rec["realisation_index"]))
        except (ValueError, KeyError, TypeError):
            continue
        if (key[0] < len(c.cells) and key[1] < c.realisations_per_cell and key not in seen
                and rec.get("seed") == c.seed_for(*key)):
            if rec.get("engine_version") != engine:
                v = str(rec.get("engine_version") or "none recorded")
                other[v] = other.get(v, 0) + 1
                continue
            seen.add(key)
            keep.append(rec)
    if other:
        print(f"fairway: --resume: {sum(other.values())} record(s) in {path} are from another engine version "
              f"({', '.join(f'{v}: {n}' for v, n in sorted(other.items()))}; this engine is {engine}): "
              "they are recomputed, not pooled", file=stream or sys.stderr)
    return keep


#: definition keys that do not change a record: a run of a campaign differing only in these may be resumed
_RESUME_FREE_KEYS = ("name", "description", "realisations_per_cell")


def _resume_mismatch(stored: dict, c) -> list[str]:
    """Keys of the normalised definition (``campaign.json`` of an earlier run, ``stored``) that differ
    from campaign ``c`` and change its records (vessel, cells, seed, options, ...): records are
    matched by cell, realisation, seed and engine alone, so two campaigns with the same seed and
    cells on two vessels would otherwise be pooled."""
    def strip(d):  # a table's name (the campaign's by default) labels the pooled tables, not the records
        d = {k: v for k, v in d.items() if k not in _RESUME_FREE_KEYS}
        if isinstance(d.get("tables"), list):
            d["tables"] = [{k: v for k, v in t.items() if k != "name"} if isinstance(t, dict) else t
                           for t in d["tables"]]
        return d

    a, b = strip(stored), strip(c.to_dict())
    return sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))


def _run(args) -> int:
    from solvers.seakeeping.version import engine_version  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module
    from solvers.stats.campaign import campaign_limits, summarise_cell, table1_matrices, to_csv  # noqa: PLC0415 heavy (numpy, scipy): kept out of `fairway --help`, which imports every command module

    if args.realisations is not None and args.realisations < 1:
        raise CLIError("--realisations must be >= 1")
    if not 1 <= args.workers <= MAX_WORKERS:
        raise CLIError(f"--workers must lie in 1..{MAX_WORKERS}")
    c = _load(args.file, args.realisations)
    if args.resume and not args.out:
        raise CLIError("--resume needs --out DIR (the folder of the earlier run)")
    previous = []
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        if args.resume:
            stored = args.out / "campaign.json"
            if stored.is_file():
                diff = _resume_mismatch(json.loads(stored.read_text()), c)
                if diff:
                    raise CLIError(f"--resume: {args.out} holds a run of another campaign ({', '.join(diff)} "
                                   "differ); give another --out")
            previous = _previous_records(c, args.out / "records.jsonl", engine_version())
        (args.out / "campaign.json").write_text(json.dumps(c.to_dict(), indent=2) + "\n")
        records_file = open(args.out / "records.jsonl", "w")
        for rec in previous:
            records_file.write(json.dumps(rec, allow_nan=False) + "\n")
    else:
        records_file = None
    by_cell: dict[int, list] = {}
    summaries: dict[int, dict] = {}
    progress = _Progress(len(c.cells), c.realisations_per_cell)
    state = {"done": 0}
    t0 = time.monotonic()

    def on_record(rec, write=True):
        by_cell.setdefault(rec["cell_index"], []).append(rec)
        state["done"] += 1
        if records_file and write:
            records_file.write(json.dumps(rec, allow_nan=False) + "\n")
            records_file.flush()
        if len(by_cell[rec["cell_index"]]) == c.realisations_per_cell:
            recs = sorted(by_cell[rec["cell_index"]], key=lambda r: r["realisation_index"])
            summaries[rec["cell_index"]] = summarise_cell(c, c.cells[rec["cell_index"]], recs)
        progress.show(state["done"], len(summaries))

    progress.show(0, 0)
    done = {(r["cell_index"], r["realisation_index"]) for r in previous}
    for rec in previous:
        on_record(rec, write=False)
    progress.base = len(previous)
    tasks = [(cell.index, r) for cell in c.cells for r in range(c.realisations_per_cell) if (cell.index, r) not in done]
    try:
        # with --json nothing but the JSON may reach stdout (the workers' libraries log to stderr)
        with contextlib.redirect_stdout(sys.stderr) if args.json else contextlib.nullcontext():
            _execute(c, tasks, args.workers, str(_cache_dir()), on_record)
    finally:
        if records_file:
            records_file.close()
    cells = [summaries[i] for i in sorted(summaries)]
    lim = campaign_limits(c, cells)
    tables = table1_matrices(c, cells)
    out = {"campaign": c.to_dict(), **_budget(c), "engine_version": engine_version(),
           "wall_s": time.monotonic() - t0, "workers": args.workers,
           "cells": cells, "limits": lim["limits"], "polar": lim["polar"], "tables": tables}
    if args.out:
        (args.out / "cells.json").write_text(json.dumps(cells, indent=2, allow_nan=False) + "\n")
        (args.out / "cells.csv").write_text(to_csv(cells))
        (args.out / "limits.json").write_text(json.dumps(lim, indent=2, allow_nan=False) + "\n")
        (args.out / "limits.csv").write_text(to_csv(lim["limits"]))
        (args.out / "tables.json").write_text(json.dumps(tables, indent=2, allow_nan=False) + "\n")
    if args.json:
        json.dump(out, sys.stdout, indent=2, allow_nan=False)
        print()
        return 0
    _print_text(out)
    return 0


def _print_text(out: dict) -> None:
    for m in out["tables"]:
        name = m["table"] if f"KG {m['kg_m']:g} m" in m["table"] else f"{m['table']} (KG {m['kg_m']:g} m)"
        print(f"{name}: Z_re [m] / phi_e [deg] / V_m [m^3]")
        cols = (f"({col['hs_m']:g}, {col['tz_s']:g})" for col in m["columns"])
        head = "".join(f"{c:>22s}" for c in cols)
        print(f"{'beta [deg]':>10s}{head}")
        for h, line in zip(m["rows_heading_deg"], m["cells"], strict=False):
            print(f"{h:>10g}" + "".join(f"{x['text']:>22s}" for x in line))
        caps = sorted({x["deck_capacity_m3"] for line in m["cells"] for x in line if x.get("vm_exceeds_deck_capacity")})
        if caps:
            print(f"* V_m capacity-bound: the Weibull fit puts it beyond the deck's capacity "
                  f"({' / '.join(f'{c:.1f}' for c in caps)} m^3 at rest to the lowest bulwark top), so the capacity "
                  "is shown and judged")
        print()
    print("Limits: largest Hs meeting every criterion")
    for r in out["limits"]:
        hs = "-" if r["hs_limit_m"] is None else f"{r['hs_limit_m']:.2f} m"
        print(f"  KG {r['kg_m']:g} m, Tz {r['tz_s']:g} s, heading {r['heading_deg']:g} deg: Hs {hs} "
              f"({r['status']}, {r['limiting_criterion'] or 'no criterion limiting'})")
    print(f"{out['n_realisations']} realisations, {out['total_simulated_s']:g} s simulated in {out['wall_s']:.0f} s")
