"""Regenerate docs/validation/waves_stats.md and its figures (waves_stats.*.png).

Synthetic checks of solvers.waves and solvers.stats with more samples than
the CI tests can afford. Run from the repository root:

    OMP_NUM_THREADS=1 /work/venv/bin/python docs/validation/waves_stats.py [--quick]

``--quick`` divides the sample counts by about 4 (for a smoke run). The full
run takes ~10 min on one core. All random numbers come from fixed seeds.
"""
from __future__ import annotations

import argparse
import math
import platform
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy import stats

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from solvers.constants import G_M_S2  # noqa: E402
from solvers.stats import (  # noqa: E402
    clopper_pearson,
    count_upcrossings,
    fit_weibull_least_squares,
    fit_weibull_ml,
    mttf_exponential,
    ochi_extreme,
    ochi_extreme_interval,
)
from solvers.waves import ITTCSpectrum, JonswapSpectrum, hs_estimate_std_m, realise, record_maximum_m, wavenumber_rad_m  # noqa: E402
from solvers.waves.realisation import DEFAULT_COMPONENTS, band_resolved_components  # noqa: E402

SEA = ITTCSpectrum(5.0, 7.0)
OUT = []


def out(line=""):
    OUT.append(line)
    print(line, flush=True)


def fig_path(name):
    return HERE / f"waves_stats.{name}.png"


def section_spectra():
    out("## 1. Spectra and dispersion")
    out()
    jon = JonswapSpectrum.from_tz(5.0, 7.0, 3.3)
    w = np.geomspace(1e-3, 400.0, 400_001)
    out("| spectrum | m0 closed/normalised [m^2] | m0 trapezoid, 4e5 log points | Tz [s] | Tp [s] | T1 [s] |")
    out("|---|---|---|---|---|---|")
    for name, s in (("ITTC Hs 5 Tz 7", SEA), ("JONSWAP Hs 5 Tz 7 gamma 3.3", jon)):
        trap = np.trapezoid(s.density_m2_s(w), w) if hasattr(np, "trapezoid") else np.trapz(s.density_m2_s(w), w)
        out(f"| {name} | {s.moment(0):.12f} | {trap:.12f} | {s.tz_s:.6f} | {s.tp_s:.4f} | {s.t1_s:.4f} |")
    out()
    out("Hs^2/16 = 1.5625 m^2. ITTC: Tp/Tz = (5 pi/4)^(1/4) = 1.4077, T1/Tz = 1.0864; "
        f"JONSWAP gamma 3.3: Tz/Tp = {jon.tz_s / jon.tp_s:.4f}.")
    out()
    x = np.logspace(-4, 2, 4001)
    worst = 0.0
    for h in (0.5, 5.0, 50.0, 500.0):
        om = x * math.sqrt(G_M_S2 / h)
        k = wavenumber_rad_m(om, h)
        worst = max(worst, float(np.max(np.abs(om ** 2 - G_M_S2 * k * np.tanh(k * h)) / om ** 2)))
    out(f"Dispersion: max |omega^2 - g k tanh kh| / omega^2 = {worst:.1e} over omega sqrt(h/g) in "
        "[1e-4, 1e2], h in {0.5, 5, 50, 500} m.")
    out()
    fig, ax = plt.subplots(figsize=(7, 4))
    om = np.linspace(0.05, 3.5, 800)
    ax.plot(om, SEA.density_m2_s(om), label="ITTC (Hs 5 m, Tz 7 s)")
    ax.plot(om, jon.density_m2_s(om), label="JONSWAP gamma 3.3, same Hs, Tz")
    for q, ls in ((1e-6, ":"), (1 - 3e-4, "--")):
        ax.axvline(SEA.omega_at_fraction(q), color="C0", ls=ls, lw=0.8)
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("S [m^2 s/rad]")
    ax.legend()
    ax.set_title("Spectra; dotted/dashed: default realisation band (ITTC)")
    fig.tight_layout()
    fig.savefig(fig_path("spectra"), dpi=110)
    plt.close(fig)
    out("![spectra](waves_stats.spectra.png)")
    out()


def section_records(k):
    out("## 2. Record statistics (1000-s records, default realisation)")
    out()
    dur, dt = 1000.0, 0.1
    hs, tz, tz_real, pred = [], [], [], []
    for seed in range(k):
        r = realise(SEA, heading_rad=math.pi, duration_s=dur, seed=50_000 + seed)
        z = r.elevation_series_m(0.0, 0.0, 0.0, dt, int(dur / dt))
        hs.append(4 * math.sqrt(np.mean(z ** 2)))
        tz.append(dur / count_upcrossings(z))
        tz_real.append(r.tz_s)
        if seed < 20:
            pred.append(r.m0_estimate_std_m2(dur) ** 2)
    hs, tz, tz_real = map(np.array, (hs, tz, tz_real))
    sig_das = SEA.hs_m * math.sqrt(np.mean(pred)) / (2 * SEA.m0_m2)
    sig_gauss = hs_estimate_std_m(SEA, dur)
    out(f"K = {k} records. Hs_hat mean {hs.mean():.4f} m (target 5), std {hs.std(ddof=1):.4f} m; predicted "
        f"std {sig_das:.4f} m for this synthesis (phase-ensemble formula) and {sig_gauss:.4f} m for a Gaussian "
        "sea ((2 pi/T) int S^2). Deterministic-amplitude records with one component per 2 pi/T are more "
        "regular than a Gaussian sea (see solvers/waves/sampling.py).")
    out()
    out(f"Tz from zero up-crossings: mean {tz.mean():.4f} s, std {tz.std(ddof=1):.4f} s; realised spectral "
        f"2 pi sqrt(m0/m2) {tz_real.mean():.4f} s (the 3e-4 high-frequency cut lengthens the nominal 7 s by "
        f"{100 * (tz_real.mean() / 7 - 1):.2f} %).")
    out()
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].hist(hs, bins=25, density=True, alpha=0.6, label="records")
    x = np.linspace(hs.min() - 0.2, hs.max() + 0.2, 300)
    ax[0].plot(x, stats.norm.pdf(x, 5.0, sig_das), label="predicted (this synthesis)")
    ax[0].plot(x, stats.norm.pdf(x, 5.0, sig_gauss), "--", label="Gaussian sea")
    ax[0].set_xlabel("Hs from 4 sqrt(m0_hat) [m]")
    ax[0].legend(fontsize=8)
    r = realise(SEA, heading_rad=0.0, duration_s=dur, seed=5)
    c = realise(SEA, heading_rad=0.0, duration_s=dur, seed=5, frequency_sampling="band_centre")
    lag = np.arange(0.0, 3 * dur, 0.5)
    for real, lab in ((c, "band centres"), (r, "random in band (default)")):
        e = 0.5 * real.amplitude_m ** 2
        env = np.abs(np.exp(1j * np.outer(lag, real.omega_rad_s)) @ e) / real.variance_m2
        ax[1].plot(lag, env, lw=0.7, label=lab)
    ax[1].axvline(dur, color="k", lw=0.8, ls=":")
    ax[1].set_xlabel("lag [s] (dotted: record length)")
    ax[1].set_ylabel("|complex autocorrelation| / m0")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(fig_path("records"), dpi=110)
    plt.close(fig)
    out("![records](waves_stats.records.png)")
    out()


def section_ochi(k):
    out("## 3. Ochi's extreme vs empirical 3-hour exceedance")
    out()
    t3 = 10800.0
    n3 = band_resolved_components(SEA, heading_rad=0.0, duration_s=t3)
    maxima, m0, tz, m0_paper, n_paper = [], [], [], [], []
    t0 = time.time()
    for seed in range(k):
        # a Gaussian record for Ochi's check: one component per 2 pi/T (the default 200 components with
        # fixed amplitudes have lighter tails than a Gaussian sea over 3 h; see solvers/waves/realisation.py)
        r = realise(SEA, heading_rad=0.0, duration_s=t3, seed=70_000 + seed, n_components=n3)
        maxima.append(record_maximum_m(r, t3))
        m0.append(r.variance_m2)
        tz.append(r.tz_s)
        # the paper's procedure: m0 and n from an independent 1000-s simulation
        s = realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=90_000 + seed)
        z = s.elevation_series_m(0.0, 0.0, 0.0, 0.1, 10_000)
        m0_paper.append(float(np.mean(z ** 2)))
        n_paper.append(count_upcrossings(z))
    maxima = np.array(maxima)
    out(f"K = {k} independent 3-h records (ITTC Hs 5 m, Tz 7 s, {r.n_components} components each, "
        f"non-repeating over 3 h), {time.time() - t0:.0f} s. Maximum by 8 samples per shortest period "
        "and refinement of the 5 highest.")
    out()
    out("| eps | Poisson/Rayleigh 1 - e^-eps | empirical, y_e from the realised m0, Tz | 95 % CP | "
        "empirical, y_e from a 1000-s record (paper) | 95 % CP |")
    out("|---|---|---|---|---|---|")
    eps_grid = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7])
    emp, emp_p, lo, hi = [], [], [], []
    for eps in eps_grid:
        ye = np.array([ochi_extreme(v, t3 / p, t3, t3, eps) for v, p in zip(m0, tz, strict=False)])
        yp = np.array([ochi_extreme(v, n, 1000.0, t3, eps) for v, n in zip(m0_paper, n_paper, strict=False)])
        a = int(np.sum(maxima > ye))
        b = int(np.sum(maxima > yp))
        ca, cb = clopper_pearson(a, k), clopper_pearson(b, k)
        emp.append(a / k)
        emp_p.append(b / k)
        lo.append(ca.lower)
        hi.append(ca.upper)
        out(f"| {eps:g} | {-math.expm1(-eps):.4f} | {a / k:.4f} | [{ca.lower:.3f}, {ca.upper:.3f}] | "
            f"{b / k:.4f} | [{cb.lower:.3f}, {cb.upper:.3f}] |")
    out()
    mid = (eps_grid >= 0.05) & (eps_grid <= 0.3)
    below = int(np.sum(np.array(emp)[mid] < -np.expm1(-eps_grid[mid])))
    inside = int(np.sum((-np.expm1(-eps_grid) >= np.array(lo)) & (-np.expm1(-eps_grid) <= np.array(hi))))
    out(f"1 - e^-eps lies inside the 95 % Clopper-Pearson interval of the empirical exceedance in {inside} of "
        f"{eps_grid.size} rows; for 0.05 <= eps <= 0.3 the empirical value is below it in {below} of "
        f"{int(mid.sum())} rows. A shortfall there is expected: eq. 7 counts up-crossings of y_e as a Poisson "
        "stream at Rice's rate, which overcounts crossings that come in groups, and crest maxima of a "
        "broad-band sea lie slightly below the Rayleigh law; eq. 7 then errs on the safe side.")
    out()
    small = eps_grid <= 0.05
    out(f"Pooled over eps <= 0.05: {np.sum(np.array(emp)[small]) * k:.0f} exceedances with the realised m0/Tz, "
        f"{np.sum(np.array(emp_p)[small]) * k:.0f} with the 1000-s estimates, expected "
        f"{np.sum(-np.expm1(-eps_grid[small])) * k:.1f}. The last column adds the scatter of the 1000-s "
        "estimates of m0 and n (Sec. 2) to that of the 3-h maxima; small eps needs far more records than "
        "this to resolve (binomial intervals above). Those 1000-s records are the engine's default "
        f"({DEFAULT_COMPONENTS} components at random frequencies in their bands, fixed amplitudes), i.e. the "
        "campaigns' procedure: their m0 and n, taken to 3 h by eq. 7, predict the exceedance of Gaussian "
        "3-h maxima as well as the realised m0 and Tz do. That the 200-component record itself has lighter "
        "tails over 3 h (why the 3-h records above are band-resolved) does not enter: eq. 7 uses only m0 and n "
        "of the short record, and both are unbiased.")
    out()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(eps_grid, -np.expm1(-eps_grid), "k-", label="1 - exp(-eps)")
    ax.loglog(eps_grid, eps_grid, "k:", label="eps")
    yerr = np.array([np.array(emp) - np.array(lo), np.array(hi) - np.array(emp)])
    ax.errorbar(eps_grid, np.maximum(emp, 1e-3), yerr=yerr, fmt="o", capsize=3, label="records, realised m0/Tz")
    ax.plot(eps_grid * 1.06, np.maximum(emp_p, 1e-3), "s", mfc="none", label="records, m0/n from 1000 s")
    ax.set_xlabel("risk eps in eq. 7")
    ax.set_ylabel("P(3-h maximum > y_e)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(fig_path("ochi"), dpi=110)
    plt.close(fig)
    out("![ochi](waves_stats.ochi.png)")
    out()


def section_weibull(k):
    out("## 4. Weibull fits of maxima")
    out()
    eta, xi = 5.0, 1.4
    rng = np.random.default_rng(123)
    out(f"True eta = {eta}, xi = {xi}; {k} replicate samples. z = (estimate - true) / predicted std "
        "(LS: sandwich, ML: Fisher).")
    out()
    out("| n | method | mean eta | mean xi | mean z_eta | std z_eta | mean z_xi | std z_xi |")
    out("|---|---|---|---|---|---|---|---|")
    for n in (30, 100, 400):
        for label, fit in (("LS bin-average", fit_weibull_least_squares),
                           ("LS midpoint", lambda x: fit_weibull_least_squares(x, density_model="midpoint")),
                           ("ML", fit_weibull_ml)):
            res = []
            for _ in range(k):
                f = fit(eta * rng.weibull(xi, n))
                res.append((f.eta, f.xi, (f.eta - eta) / f.eta_std, (f.xi - xi) / f.xi_std))
            res = np.array(res)
            m, s = res.mean(axis=0), res.std(axis=0, ddof=1)
            out(f"| {n} | {label} | {m[0]:.3f} | {m[1]:.3f} | {m[2]:+.3f} | {s[2]:.3f} | {m[3]:+.3f} | {s[3]:.3f} |")
    out()
    x = eta * np.random.default_rng(5).weibull(xi, 60)
    ls, ml = fit_weibull_least_squares(x), fit_weibull_ml(x)
    fig, ax = plt.subplots(figsize=(6, 4))
    e = ls.bin_edges
    ax.bar(0.5 * (e[1:] + e[:-1]), np.histogram(x, e)[0] / (x.size * np.diff(e)), width=np.diff(e),
           alpha=0.4, label="grouped relative frequency density")
    v = np.linspace(0, x.max() * 1.1, 300)
    ax.plot(v, ls.pdf(v), label=f"LS eta {ls.eta:.2f}, xi {ls.xi:.2f}")
    ax.plot(v, ml.pdf(v), "--", label=f"ML eta {ml.eta:.2f}, xi {ml.xi:.2f}")
    ax.plot(v, stats.weibull_min.pdf(v, xi, scale=eta), "k:", label="true")
    ax.set_xlabel("V [m^3]")
    ax.legend(fontsize=8)
    ax.set_title("60 maxima (cf. paper Fig. 5)")
    fig.tight_layout()
    fig.savefig(fig_path("weibull"), dpi=110)
    plt.close(fig)
    out("![weibull](waves_stats.weibull.png)")
    out()
    out("Reading the table: the LS sandwich and ML Fisher standard deviations are asymptotic; at n ~ 30 "
        "(a 1000-s record with few shipping events) the observed scatter of the LS eta can exceed the "
        "predicted one by tens of per cent (the bin edges move with the sample maximum, which the "
        "sandwich treats as fixed). The midpoint density model is biased by a growing number of standard "
        "deviations as n grows (pdf at the bin centre vs bin average); the default bin-average model is not.")
    out()


def section_intervals(trials):
    out("## 5. Interval coverage")
    out()
    se = math.sqrt(0.95 * 0.05 / trials)
    out(f"{trials} trials each, nominal 95 %, binomial std of a coverage estimate {se:.4f}.")
    out()
    out("| interval | setting | coverage | expected |")
    out("|---|---|---|---|")
    rng = np.random.default_rng(8)
    for p, n in ((0.02, 50), (0.05, 40), (0.3, 40)):
        ks = rng.binomial(n, p, trials)
        cov = np.mean([clopper_pearson(int(kk), n).contains(p) for kk in ks])
        out(f"| Clopper-Pearson | n {n}, p {p} | {cov:.4f} | >= 0.95 |")
    m0, tz, d = 1.5625, 7.0, 1000.0
    y_true = math.sqrt(2 * m0 * math.log(10800.0 / (tz * 0.01)))
    for r in (20, 80, 200):
        for method in ("bca", "percentile"):
            hit = 0
            for t in range(trials):
                m0i = m0 * rng.gamma(50, 1 / 50, r)
                ni = rng.poisson(d / tz, r)
                hit += ochi_extreme_interval(m0i, ni, d, n_resamples=400, method=method, seed=t).contains(y_true)
            expected = 2 * stats.t.cdf(1.959964 * math.sqrt((r - 1) / r), r - 1) - 1
            out(f"| bootstrap {method}, pooled Ochi | R {r} records | {hit / trials:.4f} | {expected:.4f} |")
    for runs, mttf in ((10, 3000.0), (20, 3000.0), (20, 500.0)):
        hit = 0
        for _ in range(trials):
            t = rng.exponential(mttf, runs)
            hit += mttf_exponential(np.minimum(t, 1000.0), t < 1000.0).contains(mttf)
        out(f"| MTTF, censored exponential | {runs} runs of 1000 s, MTTF {mttf:g} s | {hit / trials:.4f} | >= 0.95 |")
    out()
    out("Bootstrap 'expected' is P(|t_{R-1}| < 1.96 sqrt((R-1)/R)): the known small-sample defect of an "
        "interval built on the plug-in standard error. Clopper-Pearson and the censored-exponential interval "
        "are conservative by construction.")
    out()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    q = 4 if args.quick else 1
    t0 = time.time()
    out("# Validation: waves and statistics (synthetic checks)")
    out()
    out("Generated by `docs/validation/waves_stats.py` (fixed seeds; "
        f"{'quick' if args.quick else 'full'} run, Python {platform.python_version()}, numpy {np.__version__}). "
        "Do not edit by hand.")
    out()
    out("What is checked: spectra m0 = Hs^2/16 and period ratios; dispersion residual; Hs and Tz of "
        "synthesised records against their predicted sampling scatter; non-repetition; Ochi's eq. 7 against "
        "the empirical exceedance of 3-h maxima of non-repeating Gaussian records; Weibull LS/ML recovery "
        "and their predicted standard deviations; coverage of Clopper-Pearson, bootstrap (BCa, percentile) "
        "and censored-exponential MTTF intervals. The CI tests in tests/waves and tests/stats do the same "
        "with fewer samples.")
    out()
    section_spectra()
    section_records(200 // q)
    section_ochi(200 // q)
    section_weibull(400 // q)
    section_intervals(4000 // q)
    out(f"Total run time {time.time() - t0:.0f} s.")
    (HERE / "waves_stats.md").write_text("\n".join(OUT) + "\n")


if __name__ == "__main__":
    main()
