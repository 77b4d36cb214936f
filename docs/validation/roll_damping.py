"""Regenerate docs/validation/roll_damping.md: Ikeda's simplified roll damping
(solvers/seakeeping/roll_damping.py) against the authors' example, on
fishing-24, and (``--sensitivity``) its effect on a handful of Table-1 cells.

Run from the repository root:

    OMP_NUM_THREADS=1 /work/main/.venv/bin/python docs/validation/roll_damping.py [--sensitivity]
        [--cache-dir DIR] [--duration-s 400] [--realisations 2]

Part 1 takes seconds (the hull's panels and GZ curve); with ``--sensitivity``
the BEM database of fishing-24 is computed (or read from ``--cache-dir``) and
4 cells x 3 damping variants x the realisations are simulated (a few minutes
on one core at the default 400 s records).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from solvers.constants import G_M_S2  # noqa: E402
from solvers.hull.vessel import load_vessel  # noqa: E402
from solvers.seakeeping.model import build_model, ikeda_hull  # noqa: E402
from solvers.seakeeping.roll_damping import IkedaHull, ikeda_roll_damping, simplified_ikeda  # noqa: E402

KNOT_M_S = 1852.0 / 3600.0
# the authors' program for their example ship (tests/seakeeping/test_roll_damping.py)
EXAMPLE_B44_HAT = 0.010156148773301035
BILGE_KEELS = {"length_m": 8.0, "breadth_m": 0.30}  # an assumption for the sensitivity only: ~1/3 L, 0.3 m deep
OUT: list[str] = []


def say(line: str = "") -> None:
    OUT.append(line)
    print(line, flush=True)


def part_example() -> None:
    say("## 1. The authors' example ship")
    say()
    say("Kawahara, Maekawa & Ikeda (2009): L/B 6, B/d 4, C_b 0.65, C_m 0.98, bilge keels b_BK/B 0.025 and "
        "l_BK/L 0.2, roll amplitude 10 deg, L = 300 m, g = 9.81 m/s^2 (the authors' program). Reference: "
        f"B44_hat = {EXAMPLE_B44_HAT:.6f} at OG/d = -0.2, w_hat = 0.6, the authors' program (Roll_Damping.for, "
        "2009-07-08) as transcribed independently (rolldecay-estimators); the test asserts it within 10 % and, "
        "since it is the same formula, to 1e-6.")
    say()
    L, B = 300.0, 50.0
    d = B / 4
    say("| OG/d | w_hat | B_F_hat | B_W_hat | B_E_hat | B_BK_hat | B44_hat | reference | difference |")
    say("|---|---|---|---|---|---|---|---|---|")
    for ogd in (-0.2, 0.0, 0.2):
        for w_hat in (0.4, 0.6, 0.8):
            h = IkedaHull(L, B, d, 0.65, 0.98, ogd * d, 0.2 * L, 0.025 * B)
            c = simplified_ikeda(h, math.radians(10.0), w_hat / math.sqrt(B / 2 / 9.81), g_m_s2=9.81)
            ref = EXAMPLE_B44_HAT if (ogd, w_hat) == (-0.2, 0.6) else None
            diff = "" if ref is None else f"{100 * (c.total_hat / ref - 1):+.1e} %"
            say(f"| {ogd:+.1f} | {w_hat:.1f} | {c.friction_hat:.5f} | {c.wave_hat:.5f} | {c.eddy_hat:.5f} | "
                f"{c.bilge_keel_hat:.5f} | {c.total_hat:.5f} | {'' if ref is None else f'{ref:.5f}'} | {diff} |")
    say()


def part_fishing() -> None:
    say("## 2. fishing-24")
    say()
    v = load_vessel("fishing-24-open-well")  # the bare hull (fishing-24 itself now has bilge keels)
    say("From the hull: C_b from the displaced volume at T = 2.64 m, C_m from the midship section cut from the "
        "panels, OG = T - KG (positive downward). The natural roll frequency w_n = sqrt(C44 / (I44 + A44)) here "
        "without the BEM's added inertia (A44 = 0; with it w_n is a few per cent lower); B1 and B2 as the engine "
        "uses them (friction, eddy, lift, and here the formula's wave component, which the engine replaces by "
        "the BEM's own radiation damping when it has one), zeta_eq = B_eq / (2 sqrt(I C44)) at roll amplitude "
        "phi_a with B_eq = B1 + (8 / 3 pi) w_n phi_a B2. 'with bilge keels' adds an assumed pair of "
        f"{BILGE_KEELS['length_m']:g} m x {BILGE_KEELS['breadth_m']:g} m (the pair fishing-24 now carries, "
        "docs/vessels/fishing-24.md; the rows without are fishing-24-open-well, the same hull).")
    say()
    say("| KG [m] | speed [kn] | bilge keels | C_b | C_m | OG/d | w_n [rad/s] | w_hat | B1 [kN m s] | "
        "B2 [kN m s^2] | zeta_eq 5 deg | 10 deg | 20 deg | 5 % of critical, B1 [kN m s] |")
    say("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    warnings = set()
    for kg in (2.24, 2.64, 3.04):
        m = build_model(v, kg_m=kg, hydrodynamics=False)
        rd = m.roll_damping
        i_tot, c44 = rd.roll_inertia_kg_m2, rd.c44_n_m
        w_n = rd.natural_frequency_rad_s
        for speed_kn in (0.0, 6.0):
            for keels in (False, True):
                h = ikeda_hull(v, kg)
                if keels:
                    from dataclasses import replace
                    h = replace(h, bilge_keel_length_m=BILGE_KEELS["length_m"],
                                bilge_keel_breadth_m=BILGE_KEELS["breadth_m"])
                d = ikeda_roll_damping(h, w_n, speed_kn * KNOT_M_S, include_wave=True, roll_inertia_kg_m2=i_tot,
                                       c44_n_m=c44)
                warnings.update(d.warnings)
                crit = 2 * math.sqrt(i_tot * c44)
                z = [(d.linear_n_m_s + 8 / (3 * math.pi) * w_n * math.radians(a) * d.quadratic_n_m_s2) / crit
                     for a in (5, 10, 20)]
                say(f"| {kg:.2f} | {speed_kn:g} | {'yes' if keels else 'no'} | {h.block_coefficient:.3f} | "
                    f"{h.midship_coefficient:.3f} | {h.og_m / h.draft_m:+.3f} | {w_n:.3f} | "
                    f"{w_n * math.sqrt(h.beam_m / (2 * G_M_S2)):.3f} | {d.linear_n_m_s / 1e3:.1f} | "
                    f"{d.quadratic_n_m_s2 / 1e3:.1f} | {z[0]:.3f} | {z[1]:.3f} | {z[2]:.3f} | "
                    f"{0.05 * crit / 1e3:.1f} |")
    say()
    say("Warnings the method gives for fishing-24 (carried in every record's `roll_damping.warnings` and notes):")
    say()
    for w in sorted(warnings):
        say(f"- {w}")
    say()


def part_sensitivity(cache_dir: str, duration_s: float, realisations: int) -> None:
    from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation

    say("## 3. Effect on a handful of Table-1 cells")
    say()
    base = json.loads((ROOT / "campaigns" / "seed-table1.json").read_text())
    v = load_vessel("fishing-24-open-well")  # the bare hull (fishing-24 itself now has bilge keels)
    keeled = dict(v.definition, roll_damping={"method": "ikeda", "bilge_keels": BILGE_KEELS})
    variants = [("5 % of critical (former default)", "fishing-24-open-well", "critical_fraction"),
                ("Ikeda, no bilge keels", "fishing-24-open-well", "vessel"),
                (f"Ikeda, bilge keels {BILGE_KEELS['length_m']:g} x {BILGE_KEELS['breadth_m']:g} m", keeled, "vessel")]
    tables = [{"name": "North Sea, KG 2.24 m", "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 5, "tz_s": 7}]},
              {"name": "Baltic, KG 2.24 m", "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 3, "tz_s": 6}]}]
    say(f"fishing-24 at 6 kn, {realisations} realisation(s) of {duration_s:g} s per cell (not the campaign's 10 of "
        "1000 s: a sensitivity, not a Table-1 result), the same seeds for every variant; phi_max the largest roll "
        "over the records, phi_e Ochi's 3-h extreme of the first record, zeta_eq the equivalent viscous damping "
        "ratio at the records' roll-rate rms (mean), cap/sf the records that capsized / failed stability.")
    say()
    say("| cell | damping | zeta_eq | phi_max [deg] | phi_e [deg] | water max [m^3] | cap | sf |")
    say("|---|---|---|---|---|---|---|---|")
    rows = {}
    for label, vessel, option in variants:
        defn = dict(base, vessel=vessel, tables=tables, headings_deg=[90, 180], duration_s=duration_s,
                    realisations_per_cell=realisations, options=dict(base["options"], roll_damping=option))
        c = load_campaign(defn)
        for cell in c.cells:
            recs = [run_campaign_realisation(c, cell.index, r, cache_dir=cache_dir) for r in range(realisations)]
            rows.setdefault((cell.table, cell.heading_deg), []).append((label, recs))
    for (table, heading), entries in rows.items():
        for label, recs in entries:
            z = np.mean([r["roll_damping"]["equivalent_ratio"] for r in recs])
            phi_e = recs[0].get("roll_extreme_deg")
            say(f"| {table}, (Hs, Tz) {'(5, 7)' if 'North' in table else '(3, 6)'}, {heading:g} deg | {label} | "
                f"{z:.3f} | {max(r['roll_max_abs_deg'] for r in recs):.1f} | "
                f"{'-' if phi_e is None or recs[0]['capsized'] else f'{phi_e:.1f}'} | "
                f"{max(r['water_max_m3'] for r in recs):.1f} | {sum(r['capsized'] for r in recs)}/{len(recs)} | "
                f"{sum(r['stability_failure'] for r in recs)}/{len(recs)} |")
    say()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sensitivity", action="store_true")
    ap.add_argument("--cache-dir", default="/tmp/fairway-roll-damping-cache")
    ap.add_argument("--duration-s", type=float, default=400.0)
    ap.add_argument("--realisations", type=int, default=2)
    args = ap.parse_args()
    t0 = time.time()
    say("# Roll damping: Ikeda's simplified method")
    say()
    say("Generated by `docs/validation/roll_damping.py` (solvers/seakeeping/roll_damping.py; method and "
        "conventions in docs/seakeeping.md, 'Roll damping').")
    say()
    part_example()
    part_fishing()
    if args.sensitivity:
        part_sensitivity(args.cache_dir, args.duration_s, args.realisations)
    say(f"Run time {time.time() - t0:.0f} s.")
    (HERE / "roll_damping.md").write_text("\n".join(OUT) + "\n")


if __name__ == "__main__":
    main()
