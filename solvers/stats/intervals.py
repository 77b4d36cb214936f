"""Confidence intervals: binomial probability, bootstrap, mean time to failure.

* :func:`clopper_pearson` - exact (conservative) interval of a binomial
  probability, e.g. capsize probability k/n over n runs: the bounds solve
  P(X >= k | p_lo) = alpha/2 and P(X <= k | p_hi) = alpha/2 (beta quantiles);
  p_lo = 0 when k = 0, p_hi = 1 when k = n. Coverage >= nominal for every p.
* :func:`bootstrap_interval` - nonparametric bootstrap over independent
  rows (realisations), ``method="percentile"`` (default: the alpha/2 and
  1 - alpha/2 quantiles of the resampled statistic) or ``"bca"``
  (bias-corrected and accelerated, Efron 1987: z0 from the share of
  resamples below the estimate, acceleration from the jackknife). For the
  pooled Ochi extreme both were measured (docs/validation/waves_stats.md):
  percentile 0.930 / 0.940 / 0.942 and BCa 0.918 / 0.938 / 0.947 coverage
  at R = 20 / 80 / 200 records, hence percentile as the default.
* :func:`ochi_extreme_interval` - bootstrap interval of the pooled Ochi
  extreme over realisations (records resampled whole, so the dependence
  within a record is kept). A resample whose records hold no cycle at all
  gets the value 0. At R records the interval under-covers by about
  P(|t_{R-1}| < 1.96 sqrt((R-1)/R)) vs 0.95 (0.944 at R = 80, 0.947 at 200;
  the plug-in standard error), so use tens of realisations at least.
* :func:`mttf_exponential` - mean time to failure (capsize) under a constant
  hazard (exponential times; stationary sea). Each run either fails at t_i
  or survives to its end (right-censored at its length). MLE
  MTTF = TTT / k with TTT the total time on test and k failures. The
  interval is the classical one for time-censored tests (Cox / Garwood
  Poisson bounds): [2 TTT / chi2_{1-a/2}(2k + 2), 2 TTT / chi2_{a/2}(2k)],
  upper = inf when k = 0; conservative (coverage >= nominal).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import stats

from solvers.errors import InputError, LimitError, require_finite

from .extremes import HOURS_3_S, check_risk

MAX_BOOTSTRAP_ELEMENTS = 50_000_000
"""Bound on n_resamples x rows of one bootstrap."""


@dataclass(frozen=True)
class Interval:
    """``estimate`` with two-sided ``confidence`` interval [``lower``, ``upper``]; ``method`` names it."""

    estimate: float
    lower: float
    upper: float
    confidence: float
    method: str

    def contains(self, value: float) -> bool:
        return self.lower <= value <= self.upper


def _confidence(confidence) -> float:
    c = require_finite("confidence", confidence)
    if not 0.0 < c < 1.0:
        raise InputError("confidence", "must lie in (0, 1)")
    return c


def _count(field: str, value) -> int:
    v = require_finite(field, value)
    if v != int(v) or v < 0:
        raise InputError(field, "must be a non-negative integer")
    if v > 2**53:  # beyond exact float integers (scipy's beta quantiles take floats)
        raise InputError(field, "must be at most 2**53")
    return int(v)


def clopper_pearson(k, n, confidence: float = 0.95) -> Interval:
    """Exact binomial interval for p from ``k`` successes in ``n`` trials."""
    kk, nn = _count("k", k), _count("n", n)
    if nn == 0:
        raise InputError("n", "must be >= 1")
    if kk > nn:
        raise InputError("k", "must be <= n")
    c = _confidence(confidence)
    a = 1.0 - c
    lo = 0.0 if kk == 0 else float(stats.beta.ppf(a / 2, kk, nn - kk + 1))
    hi = 1.0 if kk == nn else float(stats.beta.ppf(1 - a / 2, kk + 1, nn - kk))
    return Interval(kk / nn, lo, hi, c, "clopper-pearson")


def _rng(seed) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None or isinstance(seed, (bool, float)):
        raise InputError("seed", "must be an int, SeedSequence or numpy Generator")
    return np.random.default_rng(seed)


def _check_bootstrap_options(method, confidence, n_resamples, r):
    if method not in ("bca", "percentile"):
        raise InputError("method", "must be 'bca' or 'percentile'")
    c = _confidence(confidence)
    b = int(n_resamples)
    if b != n_resamples or b < 100:
        raise InputError("n_resamples", "must be an integer >= 100")
    if r < 2:
        raise InputError("data", "need at least 2 rows (realisations)")
    if b * r > MAX_BOOTSTRAP_ELEMENTS:
        raise LimitError("n_resamples", f"n_resamples x rows must be <= {MAX_BOOTSTRAP_ELEMENTS}")
    return c, b


def _jackknife_index(r: int) -> np.ndarray:
    """(r, r-1) indices: row i lists all rows but i."""
    j = np.arange(r - 1)[None, :]
    return j + (j >= np.arange(r)[:, None])


def _finish(est, boot, jack, c, method) -> Interval:
    a = 1.0 - c
    if method == "percentile":
        lo, hi = np.quantile(boot, [a / 2, 1 - a / 2])
        return Interval(est, float(lo), float(hi), c, "bootstrap-percentile")
    b = boot.size
    if np.ptp(boot) == 0:
        return Interval(est, est, est, c, "bootstrap-bca")
    share = (np.count_nonzero(boot < est) + 0.5 * np.count_nonzero(boot == est)) / b
    share = min(max(share, 0.5 / b), 1 - 0.5 / b)
    z0 = stats.norm.ppf(share)
    d = jack.mean() - jack
    den = 6.0 * float(np.sum(d ** 2)) ** 1.5
    acc = float(np.sum(d ** 3)) / den if den > 0 else 0.0
    z = stats.norm.ppf([a / 2, 1 - a / 2])
    adj = stats.norm.cdf(z0 + (z0 + z) / (1.0 - acc * (z0 + z)))
    lo, hi = np.quantile(boot, adj)
    return Interval(est, float(lo), float(hi), c, "bootstrap-bca")


def bootstrap_interval(data, statistic: Callable[[np.ndarray], np.ndarray], *, confidence: float = 0.95,
                       n_resamples: int = 2000, method: str = "percentile", seed=0) -> Interval:
    """Bootstrap interval of ``statistic`` over the rows of ``data`` (independent realisations).

    ``data`` (R, ...) with R >= 2. ``statistic`` reduces the row axis: it is
    called with the data (R, ...), a batch of resamples (B, R, ...) and the
    jackknife batch (R, R-1, ...), and must return (), (B,), (R,) arrays -
    e.g. ``lambda z: z.mean(axis=-1)`` for 1-D data. ``method``
    "percentile" (default) or "bca"; ``seed`` int / Generator (reproducible).
    """
    x = np.asarray(data, dtype=float)
    if x.ndim == 0:
        raise InputError("data", "need at least 2 rows (realisations)")
    if not np.all(np.isfinite(x)):
        raise InputError("data", "must be finite")
    r = x.shape[0]
    c, b = _check_bootstrap_options(method, confidence, n_resamples, r)
    rng = _rng(seed)
    est = float(statistic(x))
    boot = np.asarray(statistic(x[rng.integers(0, r, size=(b, r))]), dtype=float)
    jack = np.asarray(statistic(x[_jackknife_index(r)]), dtype=float) if method == "bca" else None
    return _finish(est, boot, jack, c, method)


def bootstrap_interval_weighted(n_rows: int, statistic_of_weights: Callable[[np.ndarray], np.ndarray], *,
                                confidence: float = 0.95, n_resamples: int = 2000, method: str = "percentile",
                                seed=0) -> Interval:
    """Same bootstrap for statistics written in row multiplicities (fast for sums and ratios).

    ``statistic_of_weights`` maps weights (..., R) - how often each row is in
    the resample: ones for the data, multinomial counts for a resample, 1 - I
    for the jackknife - to (...). Equal to :func:`bootstrap_interval` for the
    same seed when the statistic depends on the rows only through weighted sums.
    """
    r = int(n_rows)
    c, b = _check_bootstrap_options(method, confidence, n_resamples, r)
    rng = _rng(seed)
    est = float(statistic_of_weights(np.ones(r)))
    idx = rng.integers(0, r, size=(b, r))
    counts = np.bincount((idx + r * np.arange(b)[:, None]).ravel(), minlength=b * r).reshape(b, r)
    boot = np.asarray(statistic_of_weights(counts.astype(float)), dtype=float)
    jack = np.asarray(statistic_of_weights(1.0 - np.eye(r)), dtype=float) if method == "bca" else None
    return _finish(est, boot, jack, c, method)


def _pooled_ochi(sums: np.ndarray, exposure_s: float, risk: float) -> np.ndarray:
    """sums (..., 3) of (sum m0_i t_i, sum n_i, sum t_i) -> pooled Ochi extreme (...)."""
    m0 = sums[..., 0] / sums[..., 2]
    arg = exposure_s * sums[..., 1] / (risk * sums[..., 2])
    # resamples without a single cycle have no defined extreme: 0 (documented)
    return np.sqrt(2.0 * m0 * np.log(np.maximum(arg, 1.0)))


def _per_record(m0_per_record, n_per_record, record_s_per_record):
    m0 = np.asarray(m0_per_record, dtype=float).ravel()
    n = np.asarray(n_per_record, dtype=float).ravel()
    d = np.broadcast_to(np.asarray(record_s_per_record, dtype=float), m0.shape).ravel()
    if m0.size == 0:
        raise InputError("m0_per_record", "must not be empty")
    if n.shape != m0.shape:
        raise InputError("n_per_record", "must have one count per record")
    for name, arr in (("m0_per_record", m0), ("n_per_record", n), ("record_s_per_record", d)):
        if not np.all(np.isfinite(arr)):
            raise InputError(name, "must be finite")
    if np.any(m0 < 0):
        raise InputError("m0_per_record", "must be >= 0 (variances)")
    if np.any(n < 0) or np.any(n != np.round(n)):
        raise InputError("n_per_record", "must be non-negative integers")
    if np.any(d <= 0):
        raise InputError("record_s_per_record", "must be > 0")
    if n.sum() < 1:
        raise InputError("n_per_record", "no cycles in any record: the extreme is undefined")
    return np.stack([m0 * d, n, d], axis=1)


def pooled_ochi_extreme(m0_per_record, n_per_record, record_s_per_record, exposure_s: float = HOURS_3_S,
                        risk: float = 0.01) -> float:
    """Ochi's extreme from pooled realisations: m0 = sum m0_i t_i / sum t_i, n = sum n_i, t_s = sum t_i."""
    rows = _per_record(m0_per_record, n_per_record, record_s_per_record)
    eps = check_risk(risk)
    t = require_finite("exposure_s", exposure_s)
    if t <= 0:
        raise InputError("exposure_s", "must be > 0")
    if t * rows[:, 1].sum() / (eps * rows[:, 2].sum()) <= 1.0:
        raise InputError("risk", "exposure_s * n / (risk * t_s) must exceed 1")
    return float(_pooled_ochi(rows.sum(axis=0), t, eps))


def ochi_extreme_interval(m0_per_record, n_per_record, record_s_per_record, *, exposure_s: float = HOURS_3_S,
                          risk: float = 0.01, confidence: float = 0.95, n_resamples: int = 2000,
                          method: str = "percentile", seed=0) -> Interval:
    """Bootstrap interval of :func:`pooled_ochi_extreme` over realisations (>= 2 records).

    Units of the result: sqrt of the unit of ``m0_per_record``.
    """
    rows = _per_record(m0_per_record, n_per_record, record_s_per_record)
    pooled_ochi_extreme(m0_per_record, n_per_record, record_s_per_record, exposure_s, risk)  # validates
    eps = float(risk)
    t = float(exposure_s)
    return bootstrap_interval_weighted(rows.shape[0], lambda w: _pooled_ochi(w @ rows, t, eps),
                                       confidence=confidence, n_resamples=n_resamples, method=method, seed=seed)


def mttf_exponential(durations_s, failed, confidence: float = 0.95) -> Interval:
    """Mean time to failure [s] with the time-censored exponential interval (module docstring).

    ``durations_s`` per run: time to failure if ``failed[i]`` else the run's
    length (censored). ``estimate`` is inf when no run failed.
    """
    d = np.asarray(durations_s, dtype=float).ravel()
    f = np.asarray(failed).ravel()
    if d.size == 0:
        raise InputError("durations_s", "must not be empty")
    if f.shape != d.shape:
        raise InputError("failed", "must have one flag per run")
    if not np.all(np.isfinite(d)) or np.any(d < 0):
        raise InputError("durations_s", "must be finite and >= 0")
    if f.dtype != bool:
        if not np.all(np.isin(f, (0, 1))):
            raise InputError("failed", "must be booleans")
        f = f.astype(bool)
    ttt = float(d.sum())
    if ttt <= 0:
        raise InputError("durations_s", "total time on test must be > 0")
    c = _confidence(confidence)
    a = 1.0 - c
    k = int(np.count_nonzero(f))
    est = math.inf if k == 0 else ttt / k
    lower = 2.0 * ttt / float(stats.chi2.ppf(1 - a / 2, 2 * k + 2))
    upper = math.inf if k == 0 else 2.0 * ttt / float(stats.chi2.ppf(a / 2, 2 * k))
    return Interval(est, lower, upper, c, "exponential-time-censored")
