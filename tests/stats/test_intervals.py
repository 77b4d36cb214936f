import math

import numpy as np
import pytest
from scipy import stats

from solvers.errors import InputError
from solvers.stats.intervals import (
    bootstrap_interval,
    clopper_pearson,
    mttf_exponential,
    ochi_extreme_interval,
    pooled_ochi_extreme,
)

TRIALS = 2000
SIGMA_95 = math.sqrt(0.95 * 0.05 / TRIALS)  # binomial std of an estimated coverage of 0.95


def test_clopper_pearson_defining_equations():
    for k, n in ((0, 10), (3, 10), (10, 10), (17, 250)):
        iv = clopper_pearson(k, n, 0.9)
        if k > 0:
            assert stats.binom.sf(k - 1, n, iv.lower) == pytest.approx(0.05, rel=1e-9)
        else:
            assert iv.lower == 0.0
        if k < n:
            assert stats.binom.cdf(k, n, iv.upper) == pytest.approx(0.05, rel=1e-9)
        else:
            assert iv.upper == 1.0
        assert iv.estimate == k / n


@pytest.mark.parametrize("p", [0.05, 0.3])
def test_clopper_pearson_coverage(p):
    """Coverage over 2000 trials >= 0.95 - 3 binomial sigma (the interval is conservative)."""
    rng = np.random.default_rng(11)
    n = 40
    ks = rng.binomial(n, p, TRIALS)
    hit = np.mean([clopper_pearson(k, n).contains(p) for k in ks])
    assert hit > 0.95 - 3 * SIGMA_95


def _records(rng, r, m0=1.5625, tz=7.0, d=1000.0, nu=100):
    # per-record variance: scaled chi-square with nu dof; cycles: Poisson(d / Tz)
    return m0 * rng.gamma(nu / 2, 2 / nu, r), rng.poisson(d / tz, r)


@pytest.mark.parametrize("method", ["bca", "percentile"])
def test_ochi_bootstrap_coverage(method):
    """Bootstrap interval of the pooled Ochi extreme covers the true y_e.

    R = 200 records per trial, 1000 trials, 400 resamples each. Expected
    coverage: the bootstrap is asymptotically nominal, with the small-sample
    defect of a z-interval using the plug-in (divisor R) standard error,
    P(|t_{R-1}| < 1.96 sqrt((R-1)/R)) = 0.947 at R = 200 (0.944 at R = 80,
    where 6000-trial runs gave 0.938-0.944). Tolerance 3 binomial sigma.
    """
    trials, r = 1000, 200
    rng = np.random.default_rng(21)
    m0, tz, d = 1.5625, 7.0, 1000.0
    y_true = math.sqrt(2 * m0 * math.log(10800.0 / (tz * 0.01)))
    expected = 2 * stats.t.cdf(1.959964 * math.sqrt((r - 1) / r), r - 1) - 1
    sigma = math.sqrt(expected * (1 - expected) / trials)
    hit = 0
    for trial in range(trials):
        m0i, ni = _records(rng, r)
        hit += ochi_extreme_interval(m0i, ni, d, n_resamples=400, method=method, seed=trial).contains(y_true)
    assert abs(hit / trials - expected) < 3 * sigma


def test_pooled_ochi_and_bootstrap_basics():
    m0 = [1.0, 2.0, 3.0]
    n = [100, 120, 140]
    d = [1000.0, 1000.0, 2000.0]
    y = pooled_ochi_extreme(m0, n, d)
    assert y == pytest.approx(math.sqrt(2 * (9.0 / 4) * math.log(10800 * 360 / (0.01 * 4000))))
    iv = ochi_extreme_interval(m0, n, d, n_resamples=500)
    assert iv.lower <= y <= iv.upper
    # reproducible by seed
    assert ochi_extreme_interval(m0, n, d, seed=3) == ochi_extreme_interval(m0, n, d, seed=3)
    # generic bootstrap: mean of normal data, percentile ~ +-1.96 s/sqrt(n)
    x = np.random.default_rng(2).normal(size=400)
    b = bootstrap_interval(x, lambda z: z.mean(axis=-1), n_resamples=4000, method="percentile", seed=1)
    assert (b.upper - b.lower) / 2 == pytest.approx(1.96 * x.std() / 20, rel=0.1)


def test_mttf_interval_coverage_and_formula():
    """Exponential capsize times censored at the run length; coverage >= 0.95 - 3 sigma."""
    rng = np.random.default_rng(31)
    mttf, run, runs = 3000.0, 1000.0, 20
    hit = 0
    for _ in range(TRIALS):
        t = rng.exponential(mttf, runs)
        failed = t < run
        hit += mttf_exponential(np.minimum(t, run), failed).contains(mttf)
    assert hit / TRIALS > 0.95 - 3 * SIGMA_95
    iv = mttf_exponential([100.0, 1000.0, 1000.0, 400.0], [True, False, False, True], 0.9)
    assert iv.estimate == pytest.approx(2500.0 / 2)
    assert iv.lower == pytest.approx(5000.0 / stats.chi2.ppf(0.95, 6))
    assert iv.upper == pytest.approx(5000.0 / stats.chi2.ppf(0.05, 4))
    none = mttf_exponential([1000.0] * 5, [False] * 5)
    assert none.estimate == math.inf and none.upper == math.inf and none.lower > 0


def test_interval_bad_input():
    with pytest.raises(InputError):
        clopper_pearson(5, 3)
    with pytest.raises(InputError):
        clopper_pearson(1, 0)
    with pytest.raises(InputError):
        clopper_pearson(1.5, 3)
    with pytest.raises(InputError):
        clopper_pearson(1, 3, confidence=1.0)
    with pytest.raises(InputError):
        ochi_extreme_interval([1.0], [0], [1000.0])
    with pytest.raises(InputError):
        ochi_extreme_interval([], [], 1000.0)
    with pytest.raises(InputError):
        ochi_extreme_interval([1.0, -1.0], [3, 4], 1000.0)
    with pytest.raises(InputError):
        ochi_extreme_interval([1.0, 1.0], [3, 4], 1000.0, risk=2.0)
    with pytest.raises(InputError):
        bootstrap_interval([1.0], np.mean)
    with pytest.raises(InputError):
        bootstrap_interval([1.0, 2.0], np.mean, method="basic")
    with pytest.raises(InputError):
        mttf_exponential([], [])
    with pytest.raises(InputError):
        mttf_exponential([1.0, -2.0], [True, False])
    with pytest.raises(InputError):
        mttf_exponential([1.0, 2.0], [True])


def test_weighted_bootstrap_equals_row_bootstrap():
    rows = np.random.default_rng(4).gamma(3.0, 1.0, size=(25, 2))
    def ratio_rows(z):
        return z[..., 0].sum(-1) / z[..., 1].sum(-1)
    def ratio_w(w):
        return (w @ rows[:, 0]) / (w @ rows[:, 1])
    from solvers.stats.intervals import bootstrap_interval_weighted
    for method in ("bca", "percentile"):
        a = bootstrap_interval(rows, ratio_rows, n_resamples=700, method=method, seed=9)
        b = bootstrap_interval_weighted(25, ratio_w, n_resamples=700, method=method, seed=9)
        assert a.lower == pytest.approx(b.lower, rel=1e-12) and a.upper == pytest.approx(b.upper, rel=1e-12)
