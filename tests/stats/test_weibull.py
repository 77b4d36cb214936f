import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.stats.weibull import (
    WeibullFit,
    fisher_covariance,
    fit_weibull_least_squares,
    fit_weibull_ml,
    rice_bin_count,
    weibull_extreme,
)

ETA, XI = 5.0, 1.4


def _replicates(fit, k=200, n=400, seed=1):
    rng = np.random.default_rng(seed)
    z = []
    for _ in range(k):
        f = fit(ETA * rng.weibull(XI, n))
        z.append(((f.eta - ETA) / f.eta_std, (f.xi - XI) / f.xi_std))
    return np.array(z)


@pytest.mark.parametrize("fit", [fit_weibull_least_squares, fit_weibull_ml], ids=["ls", "ml"])
def test_fits_recover_parameters_within_their_derived_std(fit):
    """z = (estimate - true) / predicted std over K = 200 samples of n = 400.

    Predicted std: LS sandwich (multinomial histogram covariance), ML inverse
    Fisher. Mean of z within 3/sqrt(K), std of z within 3 standard errors of
    a std, 3/sqrt(2(K-1)).
    """
    z = _replicates(fit)
    k = z.shape[0]
    assert np.all(np.abs(z.mean(axis=0)) < 3 / math.sqrt(k))
    assert np.all(np.abs(z.std(axis=0, ddof=1) - 1) < 3 / math.sqrt(2 * (k - 1)))


def test_large_sample_fit_close_to_truth():
    x = ETA * np.random.default_rng(7).weibull(XI, 20_000)
    for f in (fit_weibull_least_squares(x), fit_weibull_ml(x)):
        assert abs(f.eta - ETA) < 3 * f.eta_std
        assert abs(f.xi - XI) < 3 * f.xi_std
        assert f.eta_std < 0.01 * ETA


def test_binning_rule_and_midpoint_option():
    assert rice_bin_count(30) == 7
    assert rice_bin_count(1000) == 20
    assert rice_bin_count(2) == 4
    x = ETA * np.random.default_rng(3).weibull(XI, 1000)
    f = fit_weibull_least_squares(x)
    assert f.bin_edges.size == 21 and f.bin_edges[0] == 0.0 and f.bin_edges[-1] == x.max()
    g = fit_weibull_least_squares(x, density_model="midpoint")
    assert g.method == "least_squares" and abs(g.eta - f.eta) < 0.2


def test_fisher_covariance_constants():
    c = fisher_covariance(2.0, 1.5, 100)
    assert c[0, 0] == pytest.approx(1.1087 * 4 / (1.5 ** 2 * 100), rel=1e-4)
    assert c[1, 1] == pytest.approx(0.6079 * 1.5 ** 2 / 100, rel=1e-4)
    assert c[0, 1] == pytest.approx(0.2570 * 2.0 / 100, rel=1e-3)


def test_design_value_vm():
    f = WeibullFit(3.0, 1.2, "maximum_likelihood", 10, np.eye(2))
    n_o = 500.0
    vm = f.value_for_occurrences(n_o)
    assert vm == pytest.approx(3.0 * math.log(n_o) ** (1 / 1.2))
    assert float(f.cdf(vm)) == pytest.approx(1 - 1 / n_o, rel=1e-12)
    assert f.value_at_exceedance(1 / n_o) == pytest.approx(vm, rel=1e-12)
    with pytest.raises(InputError):
        f.value_for_occurrences(1.0)
    # paper: n_o scaled from the record to 3 h
    x = ETA * np.random.default_rng(5).weibull(XI, 60)
    ex = weibull_extreme(x, record_s=1000.0)
    assert ex.n_occurrences == pytest.approx(60 * 10.8)
    assert ex.value == pytest.approx(ex.fit.eta * math.log(648.0) ** (1 / ex.fit.xi))


@pytest.mark.parametrize("bad", [[], [1.0, 2.0], [1.0, 2.0, 3.0, 4.0, -1.0], [1.0, 2.0, 3.0, 4.0, np.nan],
                                 [0.0, 1.0, 2.0, 3.0, 4.0], [2.0] * 6])
def test_bad_samples(bad):
    for fit in (fit_weibull_least_squares, fit_weibull_ml):
        with pytest.raises(InputError) as e:
            fit(bad)
        assert e.value.field == "maxima"


def test_bad_options():
    x = np.arange(1.0, 20.0)
    with pytest.raises(InputError):
        fit_weibull_least_squares(x, density_model="centre")
    with pytest.raises(InputError):
        fit_weibull_least_squares(x, n_bins=2)
    with pytest.raises(InputError):
        weibull_extreme(x, 1000.0, method="moments")
