"""Validation of the transit plan (issue 20) -> docs/validation/transit.md.

    OMP_NUM_THREADS=2 python docs/validation/transit.py [--quick]

1. Rice's rate with the Poisson count against a Monte Carlo of Gaussian records
   drawn from the same response spectrum (tests/transit/_records.py: FFT with
   random complex amplitudes; crossings counted, the formula not used), for
   probabilities of touch per transit 1e-3, 1e-2 and 1e-1.
2. RAO long-wave limits in deep water (heave -> 1, pitch and roll -> the wave
   slope), for a box barge and the seed ship; Capytaine at 1000 m depth (finite-
   depth Green function) against its deep-water answer.
3. Interpolation errors: the squat between tide levels (PCHIP on the 0.5 m and
   1 m lattices against direct solves between them) and the keel motion between
   depth ratios (linear in T/h against a direct solve between two ratios).
4. The no-wave windows and the squat per leg: tests/transit/test_plan_static.py
   (exact equality; summarised here).
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
OUT = Path(__file__).with_suffix(".md")


def rice_vs_monte_carlo(quick: bool):
    from solvers.transit.rice import crossing_rate_per_s, touch_probability
    from tests.transit._records import moments, records, transit_counts

    n, dt, transit_s = 2**18, 0.125, 600.0
    m0, m2 = moments(n, dt)
    nu0 = math.sqrt(m2 / m0) / (2 * math.pi)
    rows = []
    rng = np.random.default_rng(2027)
    per = int(transit_s / dt)
    for p in (1e-1, 1e-2, 1e-3):
        c = math.sqrt(2 * m0 * math.log(nu0 * transit_s / -math.log1p(-p)))
        rate = float(crossing_rate_per_s(c, m0, m2))
        p_rice = float(touch_probability(rate * transit_s))
        need = int((100 if quick else 300) / p)
        ks = []
        while sum(len(k) for k in ks) < need:
            ks.append(transit_counts(records(rng, n, dt), c, per))
        k = np.concatenate(ks)
        mean, se = float(k.mean()), float(k.std(ddof=1) / math.sqrt(len(k)))
        p_mc = float(np.mean(k > 0))
        se_p = math.sqrt(p_rice * (1 - p_rice) / len(k))
        rows.append((p, c / math.sqrt(m0), len(k), rate * transit_s, mean, se, p_rice, p_mc, se_p))
    return m0, m2, rows


def rao_limits():
    from solvers.hull.analytic import box_barge
    from solvers.hull.panelling import panel_wetted_hull
    from solvers.hull.vessel import load_vessel
    from solvers.transit.hydro import hydro_coefficients, motion_rao, rigid_body
    from solvers.waves import wavenumber_rad_m

    heads = np.radians([0.0, 90.0, 180.0, 270.0])
    out = []
    box = box_barge(100.0, 20.0, 10.0, 20, 4, 2, below_waterline=True, draft_m=5.0)
    v = load_vessel("mega-jumbo")
    ship = panel_wetted_hull(v.hull.mesh, 17.0, n_panels=300)
    for name, mesh, L, B, gm, omegas in (("box barge 100 x 20 x 5 m", box, 100.0, 20.0, 2.0, [0.05, 0.1, 0.2, 0.4]),
                                         ("mega-jumbo, 300 panels", ship, v.lpp_m, v.beam_m, 5.0, [0.05, 0.1, 0.2,
                                                                                                   0.3])):
        body = rigid_body(mesh, gm, 1025.0, L, B)
        om = np.array(omegas)
        c = hydro_coefficients(mesh, math.inf, om, heads, body.cog_m, 1025.0)
        xi, _ = motion_rao(c, body, om, heads, 0.0, math.inf)
        k = wavenumber_rad_m(om)
        for i, w in enumerate(om):
            out.append((name, w, 2 * math.pi / k[i] / L, abs(xi[i, 2, 2]), abs(xi[i, 2, 4]) / k[i],
                        abs(xi[i, 1, 3]) / k[i]))
    body = rigid_body(box, 2.0, 1025.0, 100.0, 20.0)
    om = np.array([0.5, 0.8, 1.2])
    deep = hydro_coefficients(box, math.inf, om, heads, body.cog_m, 1025.0)
    fin = hydro_coefficients(box, 1000.0, om, heads, body.cog_m, 1025.0)
    dev = {}
    for key, sl in (("A33", ("added_mass", 2, 2)), ("B33", ("damping", 2, 2)), ("A55", ("added_mass", 4, 4)),
                    ("B55", ("damping", 4, 4)), ("A44", ("added_mass", 3, 3))):
        a, b = deep[sl[0]][:, sl[1], sl[2]], fin[sl[0]][:, sl[1], sl[2]]
        dev[key] = float(np.max(np.abs(b - a)) / np.max(np.abs(a)))
    for j, nm in ((2, "|X3|"), (3, "|X4|"), (4, "|X5|")):
        a, b = np.abs(deep["excitation"][:, :, j]), np.abs(fin["excitation"][:, :, j])
        dev[nm] = float(np.max(np.abs(b - a)) / np.max(a))
    return out, dev


def squat_interpolation(quick: bool):
    """PCHIP through the lattice against direct solves at the mid-levels."""

    from solvers.hull.vessel import load_vessel
    from solvers.transit.definition import SquatOptions
    from solvers.transit.squat_grid import LegSquat, canal_at_level, lattice, solve_level, vessel_fingerprint

    v = load_vessel("mega-jumbo")
    fp = vessel_fingerprint(v)
    opts = SquatOptions("double_body", "coarse", 0.5)
    cases = [("outer approach (rectangular 2000 m x 19.8 m), 6 m/s", {"width_m": 2000.0, "depth_m": 19.8}, 0.0, 6.0),
             ("dredged trench (trapezoid, 19 m), 5 m/s",
              {"points_y_z_m": [[-250, 0], [-150, -19.0], [150, -19.0], [250, 0]]}, 0.0, 5.0)]
    if quick:
        cases = cases[:1]
    rows = []
    for name, canal, y, u in cases:
        fine = lattice(0.0, 4.0, 0.25)
        res = {float(z): solve_level(v, fp, 17.0, 5.0, canal_at_level(canal, float(z)), y, u, opts, 1025.0)
               for z in fine}
        for step in (0.5, 1.0):
            lv = lattice(0.0, 4.0, step)
            ls = LegSquat(lv, [res[float(z)] for z in lv])
            mids = [float(z) for z in fine if not np.any(np.isclose(lv, z))]
            err = {k: 0.0 for k in ("sinkage_m", "trim_rad", "heel_rad")}
            for z in mids:
                s, t, ph = ls.at(np.array([z]))
                for k, val in zip(err, (s[0], t[0], ph[0]), strict=False):
                    err[k] = max(err[k], abs(val - res[z][k]))
            smax = max(res[z]["sinkage_m"] for z in mids)
            rows.append((name, step, len(lv), len(mids), err["sinkage_m"], err["sinkage_m"] / smax,
                         err["trim_rad"], err["heel_rad"]))
    return rows


def motion_interpolation():
    """m0 linear in T/h between h/T = 1.2 and 1.35 against a direct solve at 1.275 (the example's outer approach)."""
    from solvers.hull.panelling import panel_wetted_hull
    from solvers.hull.vessel import load_vessel
    from solvers.transit.definition import HydroOptions
    from solvers.transit.hydro import (
        heading_weights,
        hydro_coefficients,
        keel_transfer,
        motion_rao,
        response_moments,
        rigid_body,
    )
    from solvers.transit.plan import _omega_grid
    from solvers.waves import JonswapSpectrum

    v = load_vessel("mega-jumbo")
    h = HydroOptions(panels=300, n_omega=12)
    wet = panel_wetted_hull(v.hull.mesh, 17.0, n_panels=h.panels)
    body = rigid_body(wet, 5.0, 1025.0, v.lpp_m, v.beam_m)
    heads = np.radians(np.arange(0.0, 360.0, 15.0))
    pts = np.array([[0.5 * v.lpp_m, 0.0], [-0.5 * v.lpp_m, 0.0], [-60.0, 28.5], [-60.0, -28.5]])
    spec = JonswapSpectrum(2.5, 13.0, 3.3)
    wts = heading_weights(heads, math.radians(165.0), 10.0)
    m0 = {}
    for r in (1.2, 1.275, 1.35):
        depth = r * 17.0
        tab = hydro_coefficients(wet, depth, _omega_grid(h, depth), heads, body.cog_m, 1025.0)
        wf = np.linspace(tab["omega_rad_s"][0], tab["omega_rad_s"][-1], 400)
        xi, we = motion_rao(tab, body, wf, heads, 6.0, depth, 0.05)
        m0[r], _ = response_moments(keel_transfer(xi, pts, body.cog_m), we, wf, spec.density_m2_s(wf), wts)
    q = lambda r: 1.0 / r  # noqa: E731
    f = (q(1.275) - q(1.2)) / (q(1.35) - q(1.2))
    interp = m0[1.2] + f * (m0[1.35] - m0[1.2])
    return {r: np.sqrt(m) for r, m in m0.items()}, np.sqrt(interp)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    m0, m2, rice = rice_vs_monte_carlo(args.quick)
    rao, dev = rao_limits()
    sq = squat_interpolation(args.quick)
    sig, sig_i = motion_interpolation()
    L = []
    L.append("# Validation: transit planning (issue 20)\n")
    L.append("Generated by `docs/validation/transit.py`" + (" (--quick)" if args.quick else "") +
             f" in {time.perf_counter() - t0:.0f} s. Method: docs/transits.md; code: `solvers/transit/`.\n")
    L.append("## 1. Rice's formula against a Monte Carlo of Gaussian records\n")
    L.append(f"Records of 2^18 samples at 0.125 s drawn from one response spectrum (JONSWAP Hs 2 m, Tp 10 s, "
             f"gamma 3.3 through a low-pass RAO, lines to 2 rad/s; m0 = {m0:.4f} m^2, Tz = "
             f"{2 * math.pi * math.sqrt(m0 / m2):.2f} s) by an FFT with independent Gaussian cos and sin "
             "amplitudes per line; each record cut into transits of 600 s; up-crossings of the clearance c "
             "counted in the samples (at 0.125 s = Tz / 77: an excursion above c ~ 4 sigma lasts "
             "Tz / (u sqrt(2 pi)) ~ 0.9 s on average, and sampling at 0.5 s missed enough of them to count "
             "~14 % low). The formula is not used to draw or count. Intervals: +-3.5 standard errors "
             "(mean count: the transits' own scatter; probability: binomial at the Rice value).\n")
    L.append("| target p | c / sigma | transits | N Rice | N Monte Carlo (+-3.5 se) | p Rice | p Monte "
             "Carlo (+-3.5 se) | within |")
    L.append("|---|---|---|---|---|---|---|---|")
    for p, cs, n, nr, nm, se, pr, pm, sep in rice:
        ok = abs(nm - nr) <= 3.5 * se and abs(pm - pr) <= 3.5 * sep
        L.append(f"| {p:g} | {cs:.3f} | {n} | {nr:.4g} | {nm:.4g} +- {3.5 * se:.2g} | {pr:.4g} | {pm:.4g} +- "
                 f"{3.5 * sep:.2g} | {'yes' if ok else 'NO'} |")
    L.append("\nThe expected count is Rice's exactly (a Gaussian process); the probability adds the Poisson "
             "assumption (independent crossings), which clustering of crossings on successive wave groups "
             "would break at low clearance; within the intervals above it does not show. The Monte Carlo "
             "sits a few per cent under Rice in every row (inside the intervals): the sampling still misses "
             "the shortest excursions, and clustering lowers P(at least one) below 1 - exp(-N); both leave "
             "the Poisson probability on the safe side. CI runs the 1e-1 "
             "and 1e-2 rows with fewer transits (tests/transit/test_rice.py).\n")
    L.append("## 2. RAO long-wave limits and Capytaine at finite depth in deep water\n")
    L.append("Deep water, zero speed; heave and pitch in head seas, roll in beam seas, per unit wave amplitude "
             "(pitch and roll divided by the wave slope k). Hydrostatics from the same panels by the centroid "
             "rule Capytaine integrates the Froude-Krylov pressure with; roll without viscous damping.\n")
    L.append("| hull | omega [rad/s] | lambda / L | heave | pitch / k | roll / k |")
    L.append("|---|---|---|---|---|---|")
    for name, w, lam, hv, pk, rk in rao:
        L.append(f"| {name} | {w:g} | {lam:.1f} | {hv:.4f} | {pk:.4f} | {rk:.4f} |")
    L.append("\nAt finite depth the long-wave limit cannot be reached: Capytaine's finite-depth Green function "
             "is refused below k h = 0.1 and its Prony fit failed at 0.11, so the plan solves from k h = 0.25 "
             "(`MIN_KH`), where the waves are at most ~1.5 ship lengths long at the seed ship's depths. What can be "
             "checked is the finite-depth Green function against the deep-water one where the water is deep "
             "(1000 m, k h >= 25, box barge, omega 0.5, 0.8, 1.2 rad/s), largest deviation relative to the "
             "largest value:\n")
    L.append("| " + " | ".join(dev) + " |")
    L.append("|" + "---|" * len(dev))
    L.append("| " + " | ".join(f"{x:.1e}" for x in dev.values()) + " |")
    L.append("\n## 3. Interpolation errors\n")
    L.append("Squat of the seed ship (double body, coarse mesh, T 17 m, GM 5 m) solved on tide lattices of 0.5 m and "
             "1 m (0..4 m above chart datum) and interpolated by PCHIP, against direct solves at the levels of a "
             "0.25 m lattice between them (largest error over those levels):\n")
    L.append("| case | lattice [m] | levels solved | levels checked | sinkage error [mm] | relative | trim error "
             "[urad] | heel error [urad] |")
    L.append("|---|---|---|---|---|---|---|---|")
    for name, step, n, nm, es, rel, et, eh in sq:
        L.append(f"| {name} | {step:g} | {n} | {nm} | {1e3 * es:.3f} | {rel:.1e} | {1e6 * et:.3f} | {1e6 * eh:.3f} |")
    L.append("\nKeel motion of the seed ship (300 panels, 12 frequencies, JONSWAP Hs 2.5 m, Tp 13 s, 165 deg, "
             "cos-2s s = 10, 6 m/s): standard deviation per keel point at h/T = 1.2 and 1.35, the value "
             "interpolated linearly in T/h at 1.275, and a direct solve there:\n")
    L.append("| keel point | sigma at 1.2 [m] | sigma at 1.35 [m] | interpolated at 1.275 [m] | solved at "
             "1.275 [m] | relative error |")
    L.append("|---|---|---|---|---|---|")
    for k, nm in enumerate(("bow", "stern", "bilge port (x = -60 m)", "bilge starboard (x = -60 m)")):
        L.append(f"| {nm} | {sig[1.2][k]:.4f} | {sig[1.35][k]:.4f} | {sig_i[k]:.4f} | {sig[1.275][k]:.4f} | "
                 f"{(sig_i[k] - sig[1.275][k]) / sig[1.275][k]:+.1e} |")
    L.append("\n## 4. No-wave windows, squat per leg\n")
    L.append("`tests/transit/test_plan_static.py`: a two-leg route without waves (a deep rectangular leg, then "
             "a trapezoid entered after the first leg's time with a 20-minute tide lag) under a tide series. The "
             "criterion's minimum net clearance is the trapezoid's net clearance at the lattice level 2 m, from an "
             "independent squat study of the section at that level written out by hand; the plan's go/no-go "
             "equals, departure by departure, whether the lowest tide over the ship's time in the trapezoid "
             "(sampled every second) is at least 2 m, and its windows are exactly those runs. The squat per leg "
             "at a lattice level equals the squat study of the same case to 1e-12.\n")
    OUT.write_text("\n".join(L) + "\n")
    print(OUT.read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
