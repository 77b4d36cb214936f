"""Transit planning performance (issue 20 targets), ratios measured in the same run.

    OMP_NUM_THREADS=1 python benchmarks/transit.py [--cold] [--json]

1. Evaluation once the legs are solved: a 20-leg route (the example's four
   legs five times over, lags and lengths varied) and 288+1 departures (48 h
   in 10-minute steps). Target: within 10 s. Baseline in the same run: the
   same departures evaluated one by one (the plan's arithmetic without the
   vectorisation over departures); ratio = baseline / vectorised.
2. ``--cold``: the example route (transits/example-mega-jumbo.json) from an
   empty cache: squat per leg and tide level, Capytaine per depth ratio.
   Target: within 5 minutes on 2 cores. Then the same plan again from the
   cache (warm) and with another window and tide (no new solve): ratio
   cold / warm.

Threads: reported as threadpoolctl sees them (BLAS) and OMP_NUM_THREADS.
"""
from __future__ import annotations

import argparse
import copy
import json
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
EXAMPLE = ROOT / "transits" / "example-mega-jumbo.json"


def _threads() -> dict:
    from threadpoolctl import threadpool_info

    blas = [{"api": i.get("internal_api"), "threads": i.get("num_threads")} for i in threadpool_info()]
    return {"OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS"), "cpu_count": os.cpu_count(), "pools": blas}


def twenty_legs(d: dict) -> dict:
    d = copy.deepcopy(d)
    legs = []
    for k in range(5):
        for _j, leg in enumerate(d["route"]):
            leg = copy.deepcopy(leg)
            leg["name"] = f"{leg['name']} {k + 1}"
            leg["length_m"] = leg["length_m"] * (0.25 + 0.05 * k)
            leg["tide_lag_s"] = leg.get("tide_lag_s", 0.0) + 300.0 * k
            legs.append(leg)
    d["route"] = legs
    d["max_draught"] = None
    del d["max_draught"]
    return d


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cold", action="store_true", help="also time the example route's solves from an empty cache")
    ap.add_argument("--cache-dir", default=None, help="cache folder for part 1 (default: a temporary one)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from solvers.transit import TransitPlan, load_transit, plan_transit

    base = json.loads(EXAMPLE.read_text())
    out = {"threads": _threads()}
    with tempfile.TemporaryDirectory() as tmp:
        cache = Path(args.cache_dir or tmp)
        if args.cold:
            cold_dir = Path(tmp) / "cold"
            t = time.perf_counter()
            first = plan_transit(base, cache_dir=cold_dir)
            cold = time.perf_counter() - t
            t = time.perf_counter()
            plan_transit(base, cache_dir=cold_dir)
            warm = time.perf_counter() - t
            print(f"cold {cold:.1f} s ({first['timings_s']}), warm {warm:.2f} s", file=sys.stderr, flush=True)
            other = copy.deepcopy(base)
            other.pop("max_draught", None)
            other["departures"]["start_utc"] = "2027-03-01T12:00:00Z"
            other["departures"]["end_utc"] = "2027-03-02T12:00:00Z"
            other["tide"]["harmonic"]["constituents"][0]["phase_deg"] = 100.0
            other["tide"]["harmonic"]["constituents"][0]["amplitude_m"] = 1.5
            t = time.perf_counter()
            again = plan_transit(other, cache_dir=cold_dir)
            other_s = time.perf_counter() - t
            out["cold"] = {"cold_s": cold, "target_s": 300.0, "cold_over_target": cold / 300.0,
                           "timings_s": first["timings_s"], "solves": first["solves"],
                           "warm_s": warm, "cold_over_warm": cold / warm, "other_window_and_tide_s": other_s,
                           "windows": first["windows"], "max_draught": first["max_draught"],
                           "other_solves": again["solves"]}
            cache = cold_dir
        tr = load_transit(twenty_legs(base))
        t = time.perf_counter()
        plan = TransitPlan(tr, cache_dir=cache)
        solve_s = time.perf_counter() - t
        t = time.perf_counter()
        res = plan.result()
        eval_s = time.perf_counter() - t
        t = time.perf_counter()
        for d in tr.departures_s:
            plan.evaluate([d])
        one_by_one_s = time.perf_counter() - t
        out["evaluation"] = {"legs": len(tr.legs), "departures": len(tr.departures_s), "solve_or_read_s": solve_s,
                             "evaluate_s": eval_s, "target_s": 10.0, "evaluate_over_target": eval_s / 10.0,
                             "one_by_one_s": one_by_one_s, "one_by_one_over_vectorised": one_by_one_s / eval_s,
                             "go": sum(d["go"] for d in res["departures"]), "windows": len(res["windows"])}
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    print(f"threads: {out['threads']}")
    if "cold" in out:
        c = out["cold"]
        print(f"cold (example route, empty cache): {c['cold_s']:.1f} s = {c['cold_over_target']:.2f} x the 300 s "
              f"target (squat {c['timings_s']['squat']:.1f} s, hydrodynamics {c['timings_s']['hydrodynamics']:.1f} s; "
              f"{c['solves']})")
        print(f"warm (same plan from the cache): {c['warm_s']:.2f} s; cold / warm = {c['cold_over_warm']:.0f}; "
              f"another window and tide: {c['other_window_and_tide_s']:.2f} s")
    e = out["evaluation"]
    print(f"evaluation: {e['legs']} legs x {e['departures']} departures in {e['evaluate_s']:.3f} s = "
          f"{e['evaluate_over_target']:.3f} x the 10 s target; one by one {e['one_by_one_s']:.2f} s "
          f"({e['one_by_one_over_vectorised']:.1f} x); legs solved or read in {e['solve_or_read_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
