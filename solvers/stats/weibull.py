"""Two-parameter Weibull fit of water-volume maxima (paper eq. 8) and V_m.

    F(V) = 1 - exp(-(V / eta)^xi),   V >= 0;  eta scale [unit of V], xi shape [-]

Least squares on grouped relative frequency densities (as the paper does):

* binning rule: k = ceil(2 n^(1/3)) equal-width bins (Rice's rule, at least
  4) on [0, max V]; the density of bin j is f_j = n_j / (n Delta);
* model density of a bin: the bin average (F(b_j+1) - F(b_j)) / Delta
  (``density_model="bin_average"``, default - unbiased for wide bins) or the
  pdf at the bin centre (``"midpoint"``, what a plot of pdf over a histogram
  suggests; biased by O(Delta^2 pdf'') for wide bins);
* minimise sum_j (f_j - model_j)^2 over (eta, xi) (scipy least_squares on
  log eta, log xi, started from the ML fit).

Covariance of the LS fit (conditional on the bin edges): linearising the
normal equations, Cov = (J^T J)^-1 J^T Sigma_f J (J^T J)^-1 with J the
Jacobian of the model densities and Sigma_f = (diag(pi) - pi pi^T) / (n
Delta^2) the multinomial covariance of the densities (pi the model bin
probabilities).

Both covariances are asymptotic: at n ~ 30 maxima (a 1000-s record with few
shipping events) the observed scatter of the LS eta exceeds the sandwich
value by tens of per cent (the bin edges move with the sample maximum); see
docs/validation/waves_stats.md for the measured ratios.

Maximum likelihood beside it: xi solves sum x^xi ln x / sum x^xi - 1/xi =
mean(ln x), eta = (mean x^xi)^(1/xi); asymptotic covariance from the Fisher
information: Var eta = 1.1087 eta^2 / (xi^2 n), Var xi = 0.6079 xi^2 / n,
Cov = 0.2570 eta / n.

Design value (paper): V_m = eta (ln n_o)^(1/xi), the value whose
exceedance probability is p = 1/n_o, n_o the number of water-on-deck
occurrences in the exposure (3 h) scaled from the record.

V_m is a quantile of the fitted distribution, not bounded by the deck: with
xi < 1 it can reach many times what the deck well holds before it spills.
:func:`vm_exceeds_capacity` compares it with a capacity (m^3),
:func:`capacity_bound` reports a V_m beyond the capacity as the capacity
(the fitted value kept beside it, named as a statistic of the fit) and
:func:`capacity_note` words the comparison.

Goodness of a fit (:func:`goodness_of_fit`, for either method): the
Kolmogorov-Smirnov distance of the fitted CDF to the sample with its
p-value (optimistic: the parameters come from the same sample), and R^2 of
the grouped relative frequency densities on the least-squares fit's bins.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

from solvers.errors import InputError, require_finite

from .extremes import HOURS_3_S, scaled_count

EULER_GAMMA = 0.5772156649015329
_PI2_6 = math.pi ** 2 / 6.0
MAX_SAMPLES = 10_000_000


@dataclass(frozen=True)
class WeibullFit:
    """Fitted F(V) = 1 - exp(-(V/eta)^xi).

    ``eta`` scale (unit of the data), ``xi`` shape, ``method``
    ("least_squares" or "maximum_likelihood"), ``n_samples``, ``covariance``
    2x2 asymptotic covariance of (eta, xi), ``bin_edges`` (LS only).
    """

    eta: float
    xi: float
    method: str
    n_samples: int
    covariance: np.ndarray
    bin_edges: np.ndarray | None = None

    @property
    def eta_std(self) -> float:
        return math.sqrt(self.covariance[0, 0])

    @property
    def xi_std(self) -> float:
        return math.sqrt(self.covariance[1, 1])

    def cdf(self, v) -> np.ndarray:
        x = np.maximum(np.asarray(v, dtype=float), 0.0)
        return -np.expm1(-((x / self.eta) ** self.xi))

    def pdf(self, v) -> np.ndarray:
        x = np.asarray(v, dtype=float)
        out = np.zeros_like(x)
        pos = x > 0
        u = x[pos] / self.eta
        out[pos] = self.xi / self.eta * u ** (self.xi - 1.0) * np.exp(-(u ** self.xi))
        return out

    def value_at_exceedance(self, probability) -> float:
        """V with P(V' > V) = ``probability`` in (0, 1): eta (-ln p)^(1/xi)."""
        p = require_finite("probability", probability)
        if not 0.0 < p < 1.0:
            raise InputError("probability", "must lie in (0, 1)")
        return self.eta * (-math.log(p)) ** (1.0 / self.xi)

    def value_for_occurrences(self, n_occurrences) -> float:
        """V_m = eta (ln n_o)^(1/xi): exceeded with probability 1/n_o (paper); n_o > 1."""
        n = require_finite("n_occurrences", n_occurrences)
        if n <= 1.0:
            raise InputError("n_occurrences", "must exceed 1 (ln n_o > 0)")
        return self.eta * math.log(n) ** (1.0 / self.xi)


def _samples(values) -> np.ndarray:
    x = np.asarray(values, dtype=float).ravel()
    if x.size == 0:
        raise InputError("maxima", "must not be empty")
    if x.size > MAX_SAMPLES:
        raise InputError("maxima", f"must hold at most {MAX_SAMPLES} values")
    if not np.all(np.isfinite(x)):
        raise InputError("maxima", "must be finite")
    if np.any(x <= 0):
        raise InputError("maxima", "must be > 0 (Weibull support; drop zero events)")
    if x.size < 5:
        raise InputError("maxima", "need at least 5 values to fit two parameters")
    if np.ptp(x) == 0:
        raise InputError("maxima", "all values are equal: no spread to fit a shape")
    return x


def fisher_covariance(eta: float, xi: float, n: int) -> np.ndarray:
    """Inverse Fisher information / n for (eta, xi) of a Weibull sample of size n."""
    a = (1.0 - EULER_GAMMA) ** 2 + _PI2_6  # 1 + Gamma''(2)
    var_eta = a / _PI2_6 * eta ** 2 / (xi ** 2 * n)
    var_xi = xi ** 2 / (_PI2_6 * n)
    cov = (1.0 - EULER_GAMMA) * eta / (_PI2_6 * n)
    return np.array([[var_eta, cov], [cov, var_xi]])


def fit_weibull_ml(maxima) -> WeibullFit:
    """Maximum-likelihood Weibull fit (location 0) of positive ``maxima``."""
    x = _samples(maxima)
    s = x / x.max()  # scale-free: avoids overflow of x^xi
    ln_s = np.log(s)
    mean_ln = ln_s.mean()

    def g(xi):
        w = s ** xi
        return float(np.sum(w * ln_s) / np.sum(w)) - 1.0 / xi - mean_ln

    lo, hi = 1e-3, 1.0
    while g(hi) < 0 and hi < 1e4:
        hi *= 2.0
    if g(hi) < 0 or g(lo) > 0:
        raise InputError("maxima", "no maximum-likelihood Weibull shape in [1e-3, 1e4]")
    xi = optimize.brentq(g, lo, hi, xtol=1e-14, rtol=1e-13)
    eta = x.max() * float(np.mean(s ** xi)) ** (1.0 / xi)
    return WeibullFit(eta, xi, "maximum_likelihood", int(x.size), fisher_covariance(eta, xi, x.size))


def rice_bin_count(n: int) -> int:
    """Number of bins k = max(4, ceil(2 n^(1/3)))."""
    return max(4, math.ceil(2.0 * n ** (1.0 / 3.0) - 1e-12))


def _model_density(edges, eta, xi, kind):
    if kind == "bin_average":
        c = -np.expm1(-((edges / eta) ** xi))
        return np.diff(c) / np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    u = mid / eta
    return xi / eta * u ** (xi - 1.0) * np.exp(-(u ** xi))


def fit_weibull_least_squares(maxima, n_bins: int | None = None, density_model: str = "bin_average") -> WeibullFit:
    """Least-squares Weibull fit to grouped relative frequency densities (see module docstring)."""
    x = _samples(maxima)
    if density_model not in ("bin_average", "midpoint"):
        raise InputError("density_model", "must be 'bin_average' or 'midpoint'")
    n = x.size
    k = rice_bin_count(n) if n_bins is None else int(n_bins)
    if n_bins is not None and (k != n_bins or k < 3 or k > n):
        raise InputError("n_bins", "must be an integer in [3, number of maxima]")
    edges = np.linspace(0.0, x.max(), k + 1)
    counts = np.histogram(x, bins=edges)[0]
    width = edges[1] - edges[0]
    f = counts / (n * width)
    start = fit_weibull_ml(x)

    def resid(p):
        return _model_density(edges, math.exp(p[0]), math.exp(p[1]), density_model) - f

    sol = optimize.least_squares(resid, [math.log(start.eta), math.log(start.xi)], method="lm",
                                 xtol=1e-14, ftol=1e-14, gtol=1e-14)
    eta, xi = math.exp(sol.x[0]), math.exp(sol.x[1])
    if not (math.isfinite(eta) and math.isfinite(xi)):  # pragma: no cover - defensive
        raise InputError("maxima", "least-squares Weibull fit did not converge")
    # sandwich covariance in (eta, xi), conditional on the bin edges
    h = 1e-6
    jac = np.empty((k, 2))
    for j, (de, dx) in enumerate(((eta * h, 0.0), (0.0, xi * h))):
        hi_ = _model_density(edges, eta + de, xi + dx, density_model)
        lo_ = _model_density(edges, eta - de, xi - dx, density_model)
        jac[:, j] = (hi_ - lo_) / (2.0 * (de + dx))
    pi = np.diff(-np.expm1(-((edges / eta) ** xi)))
    sigma_f = (np.diag(pi) - np.outer(pi, pi)) / (n * width ** 2)
    jtj_inv = np.linalg.pinv(jac.T @ jac)
    cov = jtj_inv @ jac.T @ sigma_f @ jac @ jtj_inv
    return WeibullFit(eta, xi, "least_squares", int(n), cov, edges)


@dataclass(frozen=True)
class WeibullExtreme:
    """V_m of the paper with the fit it came from: ``value`` [unit of V], ``n_occurrences`` n_o."""

    value: float
    n_occurrences: float
    fit: WeibullFit


def weibull_extreme(maxima, record_s: float, exposure_s: float = HOURS_3_S,
                    method: str = "least_squares") -> WeibullExtreme:
    """Paper's V_m: fit the maxima of one or pooled records of total length ``record_s`` [s].

    n_o = len(maxima) * exposure_s / record_s; V_m = eta (ln n_o)^(1/xi).
    ``method``: "least_squares" (paper) or "maximum_likelihood".
    """
    if method == "least_squares":
        fit = fit_weibull_least_squares(maxima)
    elif method == "maximum_likelihood":
        fit = fit_weibull_ml(maxima)
    else:
        raise InputError("method", "must be 'least_squares' or 'maximum_likelihood'")
    n_o = scaled_count(fit.n_samples, record_s, exposure_s)
    return WeibullExtreme(fit.value_for_occurrences(n_o), n_o, fit)


def vm_exceeds_capacity(vm_m3: float | None, deck_capacity_m3: float | None) -> bool | None:
    """True when the design volume ``vm_m3`` exceeds the deck's capacity
    ``deck_capacity_m3`` (both m^3), False when not, None when either is None."""
    if vm_m3 is None or deck_capacity_m3 is None:
        return None
    return bool(vm_m3 > deck_capacity_m3)


def capacity_note(vm_m3: float, deck_capacity_m3: float) -> str:
    """The sentence (for ``notes`` and criterion reasons) saying that V_m lies beyond what the deck can hold.

    A design value of the fitted distribution can exceed any physical bound
    (with xi < 1 the tail is heavier than exponential); it is reported as
    computed, and this says so, rather than clipped."""
    return (f"V_m {vm_m3:.4g} m^3 exceeds the deck's capacity {deck_capacity_m3:.4g} m^3 "
            "(at rest, up to the lowest bulwark top): an extrapolation of the Weibull fit, not a volume "
            "the deck can hold")


def capacity_bound(vm_m3: float | None, deck_capacity_m3: float | None) -> tuple[float | None, bool | None]:
    """(reported V_m, capacity-bound flag): V_m beyond the deck's capacity is
    reported as the capacity (flag True); else V_m as fitted (flag False, or
    None when either value is missing)."""
    beyond = vm_exceeds_capacity(vm_m3, deck_capacity_m3)
    return (deck_capacity_m3 if beyond else vm_m3), beyond


def goodness_of_fit(fit: WeibullFit, maxima) -> dict:
    """``ks_distance``, ``ks_p_value`` and ``r2_density`` of ``fit`` on ``maxima`` (module docstring)."""
    x = _samples(maxima)
    ks = stats.kstest(x, fit.cdf)
    edges = np.linspace(0.0, x.max(), rice_bin_count(x.size) + 1)
    f = np.histogram(x, bins=edges)[0] / (x.size * (edges[1] - edges[0]))
    model = _model_density(edges, fit.eta, fit.xi, "bin_average")
    ss_tot = float(np.sum((f - f.mean()) ** 2))
    r2 = 1.0 - float(np.sum((f - model) ** 2)) / ss_tot if ss_tot > 0 else None
    return {"ks_distance": float(ks.statistic), "ks_p_value": float(ks.pvalue), "r2_density": r2}


VM_KEYS = ("weibull_eta_m3", "weibull_xi", "vm_fitted_m3", "vm_m3", "vm_capacity_bound", "weibull_ls_ks_distance",
           "weibull_ls_ks_p_value", "weibull_ls_r2", "weibull_ml_eta_m3", "weibull_ml_xi", "vm_ml_fitted_m3",
           "vm_ml_m3", "vm_ml_capacity_bound", "weibull_ml_ks_distance", "weibull_ml_ks_p_value", "weibull_ml_r2",
           "vm_n_occurrences")


def vm_block(maxima, record_s: float, exposure_s: float, deck_capacity_m3: float | None) -> tuple[dict, list[str]]:
    """V_m by least squares (the paper's; ``weibull_*``, ``vm_*``) and by
    maximum likelihood (``weibull_ml_*``, ``vm_ml_*``) from water-volume
    ``maxima`` of records of total length ``record_s``, each with its
    goodness of fit; ``vm_fitted_m3`` the fit's quantile as computed,
    ``vm_m3`` the value reported (capacity-bound: :func:`capacity_bound`).
    Returns (the :data:`VM_KEYS` dict, notes); a fit that is not possible
    leaves its keys None with the reason in the notes."""
    out = dict.fromkeys(VM_KEYS)
    notes = []
    for tag, method in (("", "least_squares"), ("ml_", "maximum_likelihood")):
        try:
            ext = weibull_extreme(maxima, record_s, exposure_s, method)
        except InputError as exc:
            notes.append(f"water volume: {method.replace('_', ' ')} Weibull fit not possible ({exc.rule})")
            continue
        good = goodness_of_fit(ext.fit, maxima)
        vm, bound = capacity_bound(ext.value, deck_capacity_m3)
        gtag = tag or "ls_"
        out.update({f"weibull_{tag}eta_m3": ext.fit.eta, f"weibull_{tag}xi": ext.fit.xi,
                    f"vm_{tag}fitted_m3": ext.value, f"vm_{tag}m3": vm, f"vm_{tag}capacity_bound": bound,
                    f"weibull_{gtag}ks_distance": good["ks_distance"], f"weibull_{gtag}ks_p_value": good["ks_p_value"],
                    f"weibull_{gtag}r2": good["r2_density"], "vm_n_occurrences": ext.n_occurrences})
        if bound:
            notes.append(f"water volume ({method.replace('_', ' ')}): {capacity_note(ext.value, deck_capacity_m3)}; "
                         "V_m is reported as the capacity (capacity-bound)")
    return out, notes
