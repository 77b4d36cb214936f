import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.stats import (
    HOURS_3_S,
    count_exceedances,
    count_periods,
    count_upcrossings,
    event_maxima,
    ochi_extreme,
    rayleigh_max_exceedance,
    scaled_count,
)
from solvers.waves import ITTCSpectrum, realise, record_maximum_m
from solvers.waves.realisation import band_resolved_components


def test_ochi_formula_paper_form():
    # paper eq. 7 with t in hours: sqrt(2 m0 ln(3600 t n / (eps t_s)))
    m0, n, ts, t, eps = 0.04, 140, 1000.0, 3.0, 0.01
    expect = math.sqrt(2 * m0 * math.log(3600 * t * n / (eps * ts)))
    assert ochi_extreme(m0, n, ts, 3600 * t, eps) == pytest.approx(expect, rel=1e-15)
    assert ochi_extreme(m0, n, ts) == pytest.approx(expect, rel=1e-15)  # 3 h and 0.01 by default
    assert HOURS_3_S == 10800.0
    # monotone: longer exposure, smaller risk, more cycles -> larger extreme
    assert ochi_extreme(m0, n, ts, risk=0.001) > expect > ochi_extreme(m0, n, ts, exposure_s=3600.0)


def test_ochi_is_where_poisson_rayleigh_exceedance_is_one_minus_exp_minus_eps():
    m0, cycles = 2.0, 1500.0
    for eps in (0.001, 0.01, 0.1):
        y = ochi_extreme(m0, cycles, 1.0, 1.0, eps)
        p = float(rayleigh_max_exceedance(y, m0, cycles))
        # 1 - (1 - eps/N)^N -> 1 - exp(-eps) (difference O(eps^2 / N))
        assert p == pytest.approx(-math.expm1(-eps), rel=1e-3)
        assert p == pytest.approx(eps, rel=eps)


@pytest.mark.parametrize("kwargs, field", [
    (dict(m0=-1.0, n_cycles=10, record_s=100.0), "m0"),
    (dict(m0=float("nan"), n_cycles=10, record_s=100.0), "m0"),
    (dict(m0=1.0, n_cycles=0, record_s=100.0), "n_cycles"),
    (dict(m0=1.0, n_cycles=10, record_s=0.0), "record_s"),
    (dict(m0=1.0, n_cycles=10, record_s=100.0, risk=0.0), "risk"),
    (dict(m0=1.0, n_cycles=10, record_s=100.0, risk=1.0), "risk"),
    (dict(m0=1.0, n_cycles=10, record_s=100.0, risk=1.5), "risk"),
    (dict(m0=1.0, n_cycles=1, record_s=100.0, exposure_s=50.0, risk=0.9), "risk"),
    (dict(m0=1.0, n_cycles=10, record_s=100.0, exposure_s=-1.0), "exposure_s"),
])
def test_ochi_bad_input(kwargs, field):
    with pytest.raises(InputError) as e:
        ochi_extreme(**kwargs)
    assert e.value.field == field


def test_counting_rules():
    x = np.array([-1.0, 0.0, 1.0, 0.5, -0.5, 0.0, -0.2, 2.0, 3.0, -1.0])
    # up-crossings of 0: (0 -> 1) and (-0.2 -> 2); the touch at index 5 does not count
    assert count_upcrossings(x) == 2
    assert count_upcrossings(x, level=0.7) == 2
    assert count_exceedances(x, 0.7) == 2
    np.testing.assert_array_equal(event_maxima(x, 0.7), [1.0, 3.0])
    # a run open at the start and at the end counts
    y = np.array([2.0, 1.0, -1.0, 0.5, 4.0])
    assert count_exceedances(y, 0.0) == 2
    np.testing.assert_array_equal(event_maxima(y, 0.0), [2.0, 4.0])
    assert event_maxima(-np.ones(4), 0.0).size == 0
    # periods: up-crossings of the mean, so a steady list does not matter
    t = np.linspace(0, 96, 9601)
    roll = 0.2 + 0.1 * np.sin(2 * math.pi * t / 8.0 + 1.0)
    assert count_upcrossings(roll) == 0
    assert count_periods(roll) == 12  # 96 s / 8 s
    assert scaled_count(12, 100.0, 10800.0) == pytest.approx(1296.0)


def test_counting_bad_input():
    for bad in ([], [1.0], [[1.0, 2.0]], [1.0, np.nan, 2.0]):
        with pytest.raises(InputError):
            count_upcrossings(bad)
    with pytest.raises(InputError):
        count_exceedances([1.0, 2.0], np.inf)
    with pytest.raises(InputError):
        scaled_count(-1, 100.0)


def test_ochi_extreme_has_exceedance_eps_on_long_gaussian_records():
    """Empirical P(max over the exposure > y_e) from K independent realisations.

    Each record (ITTC Hs 5 m, Tz 7 s, non-repeating over its length) is as long
    as the exposure, T = 1 h (3 h runs are in docs/validation/waves_stats.py;
    the check depends only on T/Tz). y_e from eq. 7 with the realisation's m0
    and n = T/Tz. Rice/Poisson: P = 1 - exp(-eps) (~= eps for small eps).
    Tolerance: 3 binomial standard errors sqrt(P (1 - P) / K).
    """
    spec = ITTCSpectrum(5.0, 7.0)
    k, t = 80, 3600.0
    n = band_resolved_components(spec, heading_rad=0.0, duration_s=t)  # Gaussian: one component per 2 pi/T
    maxima, m0, tz = [], [], []
    for seed in range(k):
        r = realise(spec, heading_rad=0.0, duration_s=t, seed=10_000 + seed, n_components=n)
        maxima.append(record_maximum_m(r, t))
        m0.append(r.variance_m2)
        tz.append(r.tz_s)
    maxima = np.array(maxima)
    for eps in (0.1, 0.3, 0.6):
        ye = np.array([ochi_extreme(v, t / p, t, t, eps) for v, p in zip(m0, tz, strict=True)])
        p_hat = np.mean(maxima > ye)
        p = -math.expm1(-eps)
        assert abs(p_hat - p) < 3 * math.sqrt(p * (1 - p) / k), (eps, p_hat, p)
