"""Real-time factor of the seakeeping engine, and where its time goes.

    python benchmarks/seakeeping.py [--duration-s 1000] [--components 200] [--campaign]
        [--roll-damping ikeda|critical_fraction]

Runs one realisation of fishing-24 (``--vessel``) at 6 kn, KG 2.24 m, North Sea (Hs 5 m,
Tz 7 s) in bow-quartering seas (150 deg: water on deck), with the full
non-linear Froude-Krylov integral and water on deck, at the default hull
mesh (the campaigns' ``hull_panels`` 1200, ``wetted_panels`` 500) and step
(RK4, 0.125 s: ``simulation.DEFAULT_DT_S``), the default 200 wave components (random frequencies in their
bands: the record does not repeat), seed 11, and prints:

* the real-time factor (simulated s per wall s, one core) on wall time and
  on the process's CPU time (less exposed to the other jobs on a shared
  machine) of the engine's default (compiled) loop;
* baselines measured in the same run: the Python reference loop
  (``simulate(compiled=False)``, the former engine) over the first 100 s,
  and one naive numpy evaluation of the incident-wave pressure (panels x
  components cos and exp), with the ratio of one engine force evaluation
  to it;
* the split of one derivative evaluation across the force terms, timed by
  compiled loops at 40 states of the run (the compiled run itself cannot
  time its parts; these loops do not reuse the Froude-Krylov row-0
  coefficients, which the run does for two of the four RK4 stages).

``--campaign`` also runs cell 5 of ``campaigns/seed-table1.json`` (North
Sea, KG 2.24 m, Hs 5 m, Tz 7 s, 150 deg; its model carries the campaign's
seven headings) through ``run_campaign_realisation`` and prints its
real-time factor.

The capytaine database is cached under FAIRWAY_HOME (first run solves it).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from solvers.seakeeping import build_model
from solvers.seakeeping.simulation import DEFAULT_DT_S, simulate
from solvers.waves import ITTCSpectrum, realise


def naive_pressure_eval(corners, sea, t):
    """Baseline: numpy incident-wave pressure at every panel centre (P x N)."""
    c = corners.mean(axis=1)
    k = sea.wavenumber_rad_m
    th = sea.omega_rad_s * t - np.outer(c[:, 0], k * np.cos(sea.direction_rad)) + sea.phase_rad
    return (np.exp(np.outer(np.minimum(c[:, 2], 0), k)) * np.cos(th)) @ sea.amplitude_m


def step_study(model, sea, duration_s, dt_s) -> int:
    """Roll and heave rms and extremes (after the 20 s ramp) at dt/2, dt and 2 dt, relative to dt/2."""
    out = {}
    for dt in (dt_s / 2, dt_s, 2 * dt_s):
        res = simulate(model, sea, duration_s=duration_s, dt_s=dt)
        keep = res.t_s >= 20.0
        h, r = res.motions[keep, 2], res.motions[keep, 3]
        out[dt] = np.array([h.std(), np.abs(h).max(), r.std(), np.abs(r).max(), res.deck_water_m3.max()])
        print(f"dt {dt:.4f} s: heave rms {out[dt][0]:.4f} m, max {out[dt][1]:.4f} m; roll rms "
              f"{math.degrees(out[dt][2]):.3f} deg, max {math.degrees(out[dt][3]):.3f} deg; "
              f"max water on deck {out[dt][4]:.3f} m3 ({'capsized' if res.capsized else 'no capsize'})")
    ref = out[dt_s / 2]
    for dt in (dt_s, 2 * dt_s):
        rel = 100 * (out[dt] - ref) / np.where(ref != 0, ref, 1.0)
        print(f"dt {dt:.4f} s vs {dt_s / 2:.4f} s: heave rms {rel[0]:+.2f} %, max {rel[1]:+.2f} %; roll rms "
              f"{rel[2]:+.2f} %, max {rel[3]:+.2f} %; water max {rel[4]:+.2f} %")
    return 0


def sample_states(model, sea, duration_s, dt_s, n_states=40):
    """States y of the compiled run at n_states instants (until a capsize), with the arrays
    of the compiled loop, for timing the terms."""
    from solvers.seakeeping import stepper
    from solvers.seakeeping.froude_krylov import WaveField
    from solvers.seakeeping.simulation import _Dynamics, diffraction_coefficients

    waves = WaveField(sea, speed_m_s=model.speed_m_s)
    dc = diffraction_coefficients(model.hydrodb, sea)
    dyn = _Dynamics(model, waves, dc, 20.0)
    arrays = (stepper.sea_arrays(waves, dc, 20.0), stepper.ship_arrays(model, dyn.mass_fixed, float(dyn.weight[2])),
              stepper.work_arrays(model, waves))
    y = np.zeros(12 + dyn.n_rad + model.n_volumes)
    y[:3] = model.rest_position_m
    n_steps = int(round(duration_s / dt_s))
    chunk = max(1, n_steps // n_states)
    out = (np.empty(n_steps + 1), np.empty((n_steps + 1, 6)), np.empty(n_steps + 1), np.empty(n_steps + 1),
           np.full((n_steps + 1, 2), np.nan), np.zeros((n_steps + 1, model.n_volumes)))
    states = []
    k_out, fail_t, cap_t = 1, math.nan, math.nan
    for first in range(1, n_steps + 1, chunk):
        status, step, k_out, fail_t, cap_t = stepper.run_steps(
            y, first, min(n_steps, first + chunk - 1), dt_s, 1, True, True, *arrays, k_out, fail_t, cap_t, *out)
        states.append((step * dt_s, y.copy()))
        if status != stepper.STATUS_RUNNING:
            break
    return arrays, states


def term_split(arrays, states, reps=20):
    """Mean cost (s) per derivative evaluation of each force term and of the whole derivative."""
    from numba import njit

    from solvers.seakeeping import stepper

    @njit
    def fk_loop(n, t, y, sea, ship, work):
        rot = stepper._rotation(y[3], y[4], y[5])
        pos = y[:3].copy()
        amp = sea.amp * stepper._ramp(t, sea.ramp_s)
        for _i in range(n):
            work.cache_key[0] = np.nan  # no reuse of the row-0 coefficients: the cost of a first stage
            m0, coef0 = stepper.froude_krylov(t, pos, rot, amp, sea, ship, work)
        return m0, coef0

    @njit
    def diffraction_loop(n, t, sea):
        f = np.zeros(6)
        for _i in range(n):
            stepper.diffraction(t, 1.0, sea, f)
        return f

    @njit
    def radiation_loop(n, y, ship):
        f = np.zeros(6)
        dz = np.zeros(ship.rad_a.shape[0])
        for _i in range(n):
            stepper.radiation(y, ship, f, dz)
        return f

    @njit
    def deck_loop(n, t, y, m0, coef0, sea, ship):
        rot = stepper._rotation(y[3], y[4], y[5])
        pos = y[:3].copy()
        amp = sea.amp * stepper._ramp(t, sea.ramp_s)
        f = np.zeros(6)
        m_deck = np.empty((6, 6))
        dvols = np.zeros(max(ship.n_wells, 1))
        v = 0.0
        for _i in range(n):
            v += stepper.water_on_deck(t, y, max(y[y.shape[0] - max(ship.n_wells, 1)], 0.0), pos, rot, amp, m0,
                                       coef0, sea, ship, f, m_deck, dvols)
        return v

    @njit
    def derivative_loop(n, t, y, sea, ship, work):
        out = np.empty(y.shape[0])
        for _i in range(n):
            work.cache_key[0] = np.nan
            stepper.derivative(t, y, sea, ship, work, out)
        return out

    sea, ship, work = arrays
    cost = {"froude_krylov": 0.0, "diffraction": 0.0, "radiation": 0.0, "water_on_deck": 0.0, "derivative": 0.0}

    def timed(fn, *a):
        fn(1, *a)
        t0 = time.process_time()
        r = fn(reps, *a)
        return (time.process_time() - t0) / reps, r

    for t, y in states:
        c, (m0, coef0) = timed(fk_loop, t, y, sea, ship, work)
        cost["froude_krylov"] += c
        cost["diffraction"] += timed(diffraction_loop, t, sea)[0]
        cost["radiation"] += timed(radiation_loop, y, ship)[0]
        if ship.has_deck:
            cost["water_on_deck"] += timed(deck_loop, t, y, m0, coef0, sea, ship)[0]
        cost["derivative"] += timed(derivative_loop, t, y, sea, ship, work)[0]
    return {k: v / len(states) for k, v in cost.items()}


def campaign_cell_rtf(home) -> None:
    from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation

    root = Path(__file__).resolve().parents[1]
    c = load_campaign(root / "campaigns" / "seed-table1.json")
    cell = c.cell(5)
    t0 = time.perf_counter()
    run_campaign_realisation(c, 5, 0, cache_dir=home / "cache" / "hydrodb")  # model build and compilation
    first = time.perf_counter() - t0
    c0 = time.process_time()
    rec = run_campaign_realisation(c, 5, 0, cache_dir=home / "cache" / "hydrodb")
    cpu = time.process_time() - c0
    print(f"campaign seed-table1 cell 5 ({cell.table}, Hs {cell.hs_m:g} m, Tz {cell.tz_s:g} s, "
          f"{cell.heading_deg:g} deg; options {c.options}): {rec['simulated_s']:.0f} s simulated "
          f"({'capsized' if rec['capsized'] else 'no capsize'}), real-time factor {rec['realtime_factor']:.1f}x wall, "
          f"{rec['simulated_s'] / cpu:.1f}x CPU (model build and first run {first:.0f} s)")


def main() -> int:
    from solvers.waves.realisation import DEFAULT_COMPONENTS

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration-s", type=float, default=1000.0)
    ap.add_argument("--components", type=int, default=DEFAULT_COMPONENTS,
                    help=f"wave components (default {DEFAULT_COMPONENTS}, the engine's default)")
    ap.add_argument("--dt-s", type=float, default=DEFAULT_DT_S, help=f"RK4 step (default {DEFAULT_DT_S:g} s)")
    ap.add_argument("--no-hydrodynamics", action="store_true")
    ap.add_argument("--step-study", action="store_true",
                    help="compare roll/heave rms and extremes at dt, dt/2 and 2 dt instead of timing")
    ap.add_argument("--campaign", action="store_true", help="also time one seed-campaign realisation")
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--heading-deg", type=float, default=150.0)
    ap.add_argument("--hs-m", type=float, default=5.0)
    ap.add_argument("--tz-s", type=float, default=7.0)
    ap.add_argument("--vessel", default="fishing-24",
                    help="catalogue vessel (fishing-24-open-well: the one-well deck of the runs before issue 17)")
    ap.add_argument("--roll-damping", choices=("ikeda", "critical_fraction"), default=None,
                    help="the model's roll damping (default the vessel's: Ikeda's method); critical_fraction = "
                         "5 %% of critical, the former default, for timings comparable with earlier runs")
    args = ap.parse_args()
    home = Path(os.environ.get("FAIRWAY_HOME", Path.home() / ".fairway"))
    t0 = time.perf_counter()
    model = build_model(args.vessel, kg_m=2.24, speed_m_s=6 * 1852 / 3600, hydrodynamics=not args.no_hydrodynamics,
                        headings_rad=[math.radians(args.heading_deg)], cache_dir=home / "cache" / "hydrodb",
                        roll_damping=args.roll_damping)
    build_s = time.perf_counter() - t0
    spec = ITTCSpectrum(hs_m=args.hs_m, tz_s=args.tz_s)
    sea = realise(spec, heading_rad=math.radians(args.heading_deg), duration_s=args.duration_s, seed=args.seed,
                  frame_speed_m_s=model.speed_m_s, n_components=args.components)
    if args.step_study:
        return step_study(model, sea, args.duration_s, args.dt_s)
    simulate(model, sea, duration_s=1.0, dt_s=args.dt_s)  # compile the kernels
    t0, c0 = time.perf_counter(), time.process_time()
    res = simulate(model, sea, duration_s=args.duration_s, dt_s=args.dt_s)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    n_eval = 4 * res.n_steps
    # baseline 1: the Python reference loop (the former engine) over the first 100 s
    ref_s = min(100.0, args.duration_s)
    simulate(model, sea, duration_s=1.0, dt_s=args.dt_s, compiled=False)
    t0, c0 = time.perf_counter(), time.process_time()
    ref = simulate(model, sea, duration_s=ref_s, dt_s=args.dt_s, compiled=False)
    ref_wall, ref_cpu = time.perf_counter() - t0, time.process_time() - c0
    # baseline 2: naive numpy incident pressure at the panel centres
    reps = 50
    t0 = time.perf_counter()
    for i in range(reps):
        naive_pressure_eval(model.hull.corners_body, sea, 0.1 * i)
    naive = (time.perf_counter() - t0) / reps
    per_eval = wall / n_eval
    arrays, states = sample_states(model, sea, float(res.t_s[-1]), args.dt_s)
    split = term_split(arrays, states)
    load = os.getloadavg()
    print(f"{args.vessel}, {model.hull.corners_body.shape[0]} hull panels, {len(model.wells)} well(s), "
          f"{sea.n_components} wave components "
          f"(random in band, no repetition), RK4 dt {args.dt_s} s, {res.t_s[-1]:.0f} s simulated "
          f"({'capsized' if res.capsized else 'no capsize'}); load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}")
    print(f"model build (incl. cached/solved Capytaine database): {build_s:.1f} s")
    print(f"compiled loop: wall {wall:.1f} s -> real-time factor {res.t_s[-1] / wall:.1f}x (target 200x); "
          f"CPU {cpu:.1f} s -> {res.t_s[-1] / cpu:.1f}x")
    print(f"baseline, same run: Python reference loop over {ref.t_s[-1]:.0f} s: {ref.t_s[-1] / ref_wall:.1f}x wall, "
          f"{ref.t_s[-1] / ref_cpu:.1f}x CPU; compiled / Python: {ref_cpu / ref.t_s[-1] / (cpu / res.t_s[-1]):.2f} "
          f"(CPU)")
    print(f"one force evaluation {per_eval * 1e6:.0f} us (wall); naive numpy pressure baseline {naive * 1e6:.0f} us; "
          f"ratio {per_eval / naive:.3f}")
    d = split["derivative"]
    print(f"split of one derivative evaluation ({d * 1e6:.0f} us CPU, mean of {len(states)} states of the run):")
    rest = d
    for k in ("froude_krylov", "diffraction", "radiation", "water_on_deck"):
        rest -= split[k]
        print(f"  {k:16s} {split[k] * 1e6:7.1f} us  {100 * split[k] / d:5.1f} %")
    print(f"  {'equations/other':16s} {rest * 1e6:7.1f} us  {100 * rest / d:5.1f} %")
    print(f"per evaluation in the run: {cpu / n_eval * 1e6:.0f} us CPU (derivative, RK4 combination, events, records; "
          "the split above is from separate timing loops, noisier on a loaded machine)")
    if args.campaign:
        campaign_cell_rtf(home)
    return 0


if __name__ == "__main__":
    sys.exit(main())
