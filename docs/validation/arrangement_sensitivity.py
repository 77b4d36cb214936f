"""Deck-arrangement sensitivity on a handful of Table-1 cells: forecastle, wheelhouse, bilge keels, damping.

    /work/venv/bin/python docs/validation/arrangement_sensitivity.py [--duration-s 400] [--realisations 2]

Writes docs/validation/arrangement_sensitivity.md (and its records,
arrangement_sensitivity.jsonl); docs/validation/seakeeping.py sets its table
into docs/validation/seakeeping.md as section 5. The variants are steps from
the former one-well fishing-24 (fishing-24-open-well) to the present entry,
the same hull and the same seeds throughout; the campaign's records and
statistics (solvers.seakeeping.campaign.run_campaign_realisation), short
records: a sensitivity, not a Table-1 result.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT))

from solvers.hull.vessel import load_vessel  # noqa: E402

OUT: list[str] = []
CELLS = [{"name": "North Sea, KG 2.24 m", "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 5, "tz_s": 7}]},
         {"name": "Baltic, KG 2.24 m", "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 3, "tz_s": 6}]}]
HEADINGS_DEG = [90, 180]


def say(s: str = "") -> None:
    OUT.append(s)
    print(s, flush=True)


def variants():
    """(label, vessel definition or name, roll_damping option, same-model-as label or None)."""
    full = load_vessel("fishing-24").definition
    arr = full["arrangement"]
    no_keels = {k: v for k, v in full.items() if k != "roll_damping"}
    forecastle_only = dict(no_keels, arrangement={k: v for k, v in arr.items() if k != "deckhouses"})
    return [
        ("open well to the stem, no forecastle (fishing-24-open-well), Ikeda, no bilge keels", "fishing-24-open-well",
         "vessel", None),
        ("forecastle + aft well, Ikeda, no bilge keels", dict(forecastle_only, name="f24-forecastle"), "vessel", None),
        ("+ wheelhouse on the forecastle", dict(no_keels, name="f24-forecastle-wheelhouse"), "vessel",
         "forecastle + aft well, Ikeda, no bilge keels"),
        ("+ bilge keels 8 x 0.3 m = fishing-24, Ikeda", "fishing-24", "vessel", None),
        ("fishing-24, 5 % of critical (the former damping)", "fishing-24", "critical_fraction", None),
    ]


def same_engine_model(a, b, cache_dir) -> bool:
    """Whether two vessel definitions give the same engine model (deck, shell, mass, stability angle)."""
    from solvers.seakeeping.model import build_model

    ma, mb = (build_model(v, kg_m=2.24, hydrodynamics=False, hull_panels=600) for v in (a, b))
    eq = np.array_equal
    return (eq(ma.hull.corners_body, mb.hull.corners_body) and ma.vanishing_stability_rad == mb.vanishing_stability_rad
            and all(eq(x.deck_corners_m, y.deck_corners_m) and eq(x._open_body, y._open_body)
                    for x, y in zip(ma.wells, mb.wells, strict=False)) and len(ma.wells) == len(mb.wells)
            and ma.mass.mass_kg == mb.mass.mass_kg)


def _period_s(x, dt):
    x = x - x.mean()
    f = np.fft.rfftfreq(len(x), dt)
    p = np.abs(np.fft.rfft(x)) ** 2
    p[0] = 0.0
    return 1.0 / f[int(np.argmax(p))]


def head_sea_growth(base, cache_dir, duration_s) -> None:
    """How the roll of fishing-24 grows in a head sea: largest roll per 50-s window of one record,
    the dominant periods of roll, heave and pitch."""
    import math

    from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation

    defn = dict(base, tables=[CELLS[1]], headings_deg=[90, 180], duration_s=duration_s, realisations_per_cell=1)
    c = load_campaign(defn)
    cell = next(x for x in c.cells if x.heading_deg == 180)
    got = {}
    rec = run_campaign_realisation(c, cell.index, 0, cache_dir=cache_dir, on_result=lambda r: got.update(r=r))
    r = got["r"]
    t, m = r.t_s, r.motions
    dt = float(t[1] - t[0])
    fate = f"capsized at {rec['capsize_time_s']:.0f} s" if rec["capsized"] else "no capsize"
    say(f"Head-sea roll of `fishing-24` ({cell.table}, (Hs, Tz) (3, 6), 180 deg, realisation 0, "
        f"{fate}; a campaign of this "
        "one cell, so its seed is not one of the table's): a long-crested head sea on a symmetric hull has no "
        "roll excitation of its own; the roll can only grow from a small asymmetry of the computed loads, and "
        "it does, at the roll period, while the ship heaves and pitches:")
    say()
    say("| window [s] | largest roll [deg] | largest yaw [deg] | pitch rms [deg] |")
    say("|---|---|---|---|")
    for a in np.arange(0.0, float(t[-1]), 50.0):
        k = (t >= a) & (t < a + 50.0)
        say(f"| {a:.0f}-{a + 50:.0f} | {math.degrees(np.abs(m[k, 3]).max()):.2f} | "
            f"{math.degrees(np.abs(m[k, 5]).max()):.2f} | {math.degrees(m[k, 4].std()):.2f} |")
    k = t > 20.0
    say()
    say(f"Dominant periods after the ramp: roll {_period_s(m[k, 3], dt):.2f} s, heave {_period_s(m[k, 2], dt):.2f} s, "
        f"pitch {_period_s(m[k, 4], dt):.2f} s.")
    say()


def main() -> None:
    from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache-dir", default="/tmp/fairway-roll-damping-cache")
    ap.add_argument("--duration-s", type=float, default=400.0)
    ap.add_argument("--realisations", type=int, default=2)
    args = ap.parse_args()
    t0 = time.time()
    base = json.loads((ROOT / "campaigns" / "seed-table1.json").read_text())
    say("# Deck-arrangement sensitivity")
    say()
    say("Generated by `docs/validation/arrangement_sensitivity.py` (records in arrangement_sensitivity.jsonl). "
        f"fishing-24's hull at 6 kn, {args.realisations} realisation(s) of {args.duration_s:g} s per cell (not the "
        "campaign's 10 of 1000 s), the campaign's seeds, the same for every variant; each variant adds one thing to "
        "the one above. phi_max the largest roll over the records, zeta_eq the equivalent viscous roll damping "
        "ratio at the records' roll-rate rms (mean), water max the largest deck-water volume, capacity what the "
        "well(s) hold at rest, cap/sf the records that capsized (roll past 90 deg) / failed stability "
        "(roll past 40 deg or the "
        "vanishing angle of the vessel's GZ curve, whichever is smaller).")
    say()
    say("| cell | variant | capacity [m^3] | zeta_eq | phi_max [deg] | water max [m^3] | cap | sf |")
    say("|---|---|---|---|---|---|---|---|")
    rows: dict = {}
    records = []
    done: dict = {}
    for label, vessel, option, same_as in variants():
        if same_as is not None:
            ref = next(v for lab, v, *_ in variants() if lab == same_as)
            same = same_engine_model(vessel, ref, args.cache_dir)
            for key in rows:
                rows[key].append((label, None, same_as if same else "DIFFERENT: rerun needed"))
            continue
        defn = dict(base, vessel=vessel, tables=CELLS, headings_deg=HEADINGS_DEG, duration_s=args.duration_s,
                    realisations_per_cell=args.realisations, options=dict(base["options"], roll_damping=option))
        c = load_campaign(defn)
        for cell in c.cells:
            recs = [run_campaign_realisation(c, cell.index, r, cache_dir=args.cache_dir)
                    for r in range(args.realisations)]
            for r in recs:
                records.append({"variant": label, "table": cell.table, **r})
            rows.setdefault((cell.table, cell.heading_deg), []).append((label, recs, None))
            print(f"  {label} | {cell.table} {cell.heading_deg} deg: {time.time() - t0:.0f} s", flush=True)
        done[label] = True
    for (table, heading), entries in rows.items():
        sea = "(5, 7)" if "North" in table else "(3, 6)"
        for label, recs, same_as in entries:
            if recs is None:
                say(f"| {table}, (Hs, Tz) {sea}, {heading:g} deg | {label} | the same engine model as '{same_as}' "
                    "(deck, shell, mass and vanishing angle compared): not rerun | | | | | |")
                continue
            z = np.mean([r["roll_damping"]["equivalent_ratio"] for r in recs])
            cap = recs[0].get("deck_capacity_m3")
            say(f"| {table}, (Hs, Tz) {sea}, {heading:g} deg | {label} | {'-' if cap is None else f'{cap:.0f}'} | "
                f"{z:.3f} | {max(r['roll_max_abs_deg'] for r in recs):.1f} | "
                f"{max(r['water_max_m3'] for r in recs):.1f} | {sum(r['capsized'] for r in recs)}/{len(recs)} | "
                f"{sum(r['stability_failure'] for r in recs)}/{len(recs)} |")
    say()
    head_sea_growth(base, args.cache_dir, args.duration_s)
    say(f"Run time {time.time() - t0:.0f} s.")
    (HERE / "arrangement_sensitivity.md").write_text("\n".join(OUT) + "\n")
    with open(HERE / "arrangement_sensitivity.jsonl", "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")


if __name__ == "__main__":
    main()
