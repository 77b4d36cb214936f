import math

import numpy as np
import pytest
from scipy import integrate

from solvers.constants import G_M_S2 as G
from solvers.constants import RHO_SEA_WATER_KG_M3 as RHO
from solvers.errors import InputError, LimitError
from solvers.stats.extremes import count_upcrossings
from solvers.waves import CosineSpreading, ITTCSpectrum, JonswapSpectrum, WaveRealisation, m0_estimate_std_m2, realise
from solvers.waves.realisation import DEFAULT_COMPONENTS, MAX_COMPONENTS, MIN_COMPONENTS, band_resolved_components

SEA = ITTCSpectrum(5.0, 7.0)


def _sea(seed=1, **kw):
    kw.setdefault("heading_rad", math.pi)
    kw.setdefault("duration_s", 1000.0)
    return realise(SEA, seed=seed, **kw)


# ---------------------------------------------------------------- reproducibility, exact m0

def test_same_seed_same_record_and_different_seed_differs():
    a, b, c = _sea(7), _sea(7), _sea(8)
    for name in ("amplitude_m", "omega_rad_s", "phase_rad", "direction_rad"):
        assert np.array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.phase_rad, c.phase_rad)
    g1 = realise(SEA, heading_rad=0.0, duration_s=500.0, seed=np.random.default_rng(3))
    g2 = realise(SEA, heading_rad=0.0, duration_s=500.0, seed=np.random.default_rng(3))
    assert np.array_equal(g1.omega_rad_s, g2.omega_rad_s)


@pytest.mark.parametrize("spec", [ITTCSpectrum(2.0, 6.0), JonswapSpectrum(5.0, 10.0, 3.3)])
def test_realisation_variance_is_m0_exactly(spec):
    r = realise(spec, heading_rad=1.0, duration_s=800.0, seed=2)
    assert r.variance_m2 == pytest.approx(spec.m0_m2, rel=1e-12)
    assert r.hs_m == pytest.approx(spec.hs_m, rel=1e-12)


def test_realised_tz_matches_the_truncated_spectrum():
    r = _sea(3)
    lo, hi = SEA.omega_at_fraction(1e-6), SEA.omega_at_fraction(1 - 3e-4)
    tz_cut = 2 * math.pi * math.sqrt(SEA.moment(0, lo, hi) / SEA.moment(2, lo, hi))
    # random frequencies in 760 bands of 0.0063 rad/s: discrete m2 within 0.1 %
    assert r.tz_s == pytest.approx(tz_cut, rel=1e-3)
    # documented bias of the 3e-4 high-frequency cut: about +1 % on Tz
    assert 1.0 < r.tz_s / SEA.tz_s < 1.015


# ---------------------------------------------------------------- non-repetition

def test_component_count_policy():
    """Random frequencies in the bands: N defaults to DEFAULT_COMPONENTS for any duration, any
    N >= MIN_COMPONENTS is accepted and the record never repeats; band-centred: N defaults to and
    must be at least the band-resolved count (2 pi / d omega >= duration)."""
    for dur in (200.0, 1000.0, 10800.0):
        r = realise(SEA, heading_rad=0.0, duration_s=dur, seed=1)
        assert r.n_components == DEFAULT_COMPONENTS == 200
        assert r.repetition_period_s == math.inf and r.frequency_sampling == "random_in_band"
        assert r.band_period_s == pytest.approx(2 * math.pi / r.band_width_rad_s)
        c = realise(SEA, heading_rad=0.0, duration_s=dur, seed=1, frequency_sampling="band_centre")
        assert c.n_components == band_resolved_components(SEA, heading_rad=0.0, duration_s=dur)
        assert c.repetition_period_s >= dur and c.repetition_period_s == c.band_period_s
    assert realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=1, n_components=MIN_COMPONENTS).n_components == 16
    assert realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=1, n_components=5000).n_components == 5000
    for bad in (MIN_COMPONENTS - 1, 0, -3, 2.5, True, "200"):
        with pytest.raises(InputError) as e:
            realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=1, n_components=bad)
        assert e.value.field == "n_components"
    with pytest.raises(LimitError):
        realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=1, n_components=MAX_COMPONENTS + 1)
    with pytest.raises(InputError) as e:  # a band-centred record of 200 components would repeat after 263 s
        realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=1, n_components=200, frequency_sampling="band_centre")
    assert e.value.field == "n_components"
    # components given by hand: sampling unknown, so taken as possibly repeating
    hand = WaveRealisation([1.0, 0.5], [0.5, 0.6], 0.0, [0.0, 0.0], band_width_rad_s=0.1)
    assert hand.repetition_period_s == pytest.approx(2 * math.pi / 0.1)


def test_moving_frame_repetition_period():
    u = 6 * 1852 / 3600
    kw = dict(frequency_sampling="band_centre")
    earth = realise(SEA, heading_rad=math.pi, duration_s=1000.0, seed=1, **kw)
    assert earth.repetition_period_in_frame_s(0.0) == pytest.approx(earth.repetition_period_s)
    assert earth.repetition_period_in_frame_s(u) < 1000.0  # head seas widen the encounter bands
    ship = realise(SEA, heading_rad=math.pi, duration_s=1000.0, seed=1, frame_speed_m_s=u, **kw)
    assert ship.repetition_period_in_frame_s(u) >= 1000.0
    k_max = float(ship.wavenumber_rad_m.max())
    assert ship.n_components / earth.n_components == pytest.approx(1 + 2 * u * math.sqrt(k_max / 9.81), rel=0.02)
    spread = realise(SEA, heading_rad=0.3, duration_s=500.0, seed=1, frame_speed_m_s=u,
                     spreading=CosineSpreading(2.0), **kw)
    assert spread.repetition_period_in_frame_s(u) >= 500.0
    # the random-in-band record of the ship frame: 200 components, no repetition, band period as computed
    rnd = realise(SEA, heading_rad=math.pi, duration_s=1000.0, seed=1, frame_speed_m_s=u)
    assert rnd.n_components == 200 and rnd.repetition_period_in_frame_s(u) == math.inf
    assert rnd.band_period_in_frame_s(u) == pytest.approx(ship.band_period_in_frame_s(u) * 200 / ship.n_components,
                                                           rel=0.02)


def test_record_does_not_repeat_but_band_centred_one_does():
    dur = 1000.0
    n_resolved = band_resolved_components(SEA, heading_rad=math.pi, duration_s=dur)  # 760
    rnd = _sea(5, duration_s=dur, n_components=n_resolved)  # many components: a sharp test of the envelope
    ctr = _sea(5, duration_s=dur, frequency_sampling="band_centre")
    period = ctr.repetition_period_s
    # band-centred: the complex autocorrelation (envelope) returns to m0 at 2 pi / d omega
    e_c = 0.5 * ctr.amplitude_m ** 2
    assert abs(np.sum(e_c * np.exp(1j * ctr.omega_rad_s * period))) / ctr.variance_m2 == pytest.approx(1, abs=1e-9)
    # and with omega_min a multiple of d omega the record itself repeats exactly
    dw = ctr.band_width_rad_s
    lo = 60 * dw
    grid = realise(SEA, heading_rad=0.0, duration_s=dur, seed=5, frequency_sampling="band_centre",
                   omega_min_rad_s=lo, omega_max_rad_s=lo + 740 * dw, n_components=740)
    t = np.arange(0.0, 200.0, 0.5)
    # frequencies (j + 1/2) d omega: after 2 x 2 pi / d omega every phase advances by a multiple of 2 pi
    np.testing.assert_allclose(grid.elevation_m(0.0, 0.0, t + 2 * grid.repetition_period_s),
                               grid.elevation_m(0.0, 0.0, t), atol=1e-8)
    # random-in-band: no lag from 20 Tz to 3 x duration has an envelope correlation above 5 sigma
    # of the residual of N random unit phasors, sigma = sqrt(sum E_i^2) / m0 (Rayleigh scale)
    e = 0.5 * rnd.amplitude_m ** 2
    sigma_r = math.sqrt(np.sum(e ** 2)) / rnd.variance_m2
    lags = np.arange(20 * SEA.tz_s, 3 * dur, 0.25)
    env = np.abs(np.exp(1j * np.outer(lags, rnd.omega_rad_s)) @ e) / rnd.variance_m2
    assert env.max() < 5 * sigma_r < 0.5
    assert rnd.repetition_period_s >= dur
    # the default 200 components: at multiples of the band period, where the band-centred record
    # of the same bands repeats exactly, the jittered one's envelope correlation is that of random
    # phasors (below 4 sigma), not 1
    few = _sea(5, duration_s=dur)
    few_c = _sea(5, duration_s=dur, frequency_sampling="band_centre", omega_min_rad_s=float(few.omega_rad_s.min()),
                 omega_max_rad_s=float(few.omega_rad_s.max()))
    e = 0.5 * few.amplitude_m ** 2
    sigma_r = math.sqrt(np.sum(e ** 2)) / few.variance_m2
    lags = few.band_period_s * np.arange(1, 11)
    env = np.abs(np.exp(1j * np.outer(lags, few.omega_rad_s)) @ e) / few.variance_m2
    assert env.max() < 4 * sigma_r < 0.8
    assert few.n_components == 200 and few_c.n_components > 200


# ---------------------------------------------------------------- record statistics vs spectrum

def _hs_scatter(k, dur, dt, **kw):
    hs_hat, var_pred = [], []
    for seed in range(k):
        r = realise(SEA, heading_rad=math.pi, duration_s=dur, seed=100 + seed, **kw)
        z = r.elevation_series_m(0.0, 0.0, 0.0, dt, int(dur / dt))
        hs_hat.append(4 * math.sqrt(np.mean(z ** 2)))
        if seed % 4 == 0:  # O(N^2) each; it varies by ~1 % between frequency sets
            var_pred.append(r.m0_estimate_std_m2(dur) ** 2)
    # std(Hs_hat) by the delta method from the phase-ensemble std of m0_hat, averaged over K/4 frequency sets
    sigma = SEA.hs_m * math.sqrt(np.mean(var_pred)) / (2 * SEA.m0_m2)
    return np.array(hs_hat), sigma


@pytest.mark.parametrize("kw", [dict(), dict(amplitudes="rayleigh", frequency_sampling="band_centre")],
                         ids=["deterministic", "rayleigh-centred"])
def test_hs_from_records_within_sampling_error(kw):
    """Hs_hat = 4 sqrt(mean zeta^2) over K records of T = 1000 s.

    Predicted std: WaveRealisation.m0_estimate_std_m2 (exact over phases) and
    the delta method. The mean of K records is tested at 3 sigma / sqrt(K) and
    the observed scatter against the prediction at 3 standard errors of a
    standard deviation, 1/sqrt(2(K-1)).
    """
    k, dur, dt = 40, 1000.0, 0.5
    hs_hat, sigma = _hs_scatter(k, dur, dt, **kw)
    bias = -SEA.hs_m * (sigma / SEA.hs_m) ** 2 / 2  # E[sqrt] second-order term
    assert abs(hs_hat.mean() - (SEA.hs_m + bias)) < 3 * sigma / math.sqrt(k)
    ratio = hs_hat.std(ddof=1) / sigma
    assert abs(ratio - 1) < 3 / math.sqrt(2 * (k - 1))


def _f_jitter(c):
    # E[sinc^2(pi delta / c)], delta triangular on (-1, 1)
    return integrate.quad(lambda d: 2 * (1 - d) * np.sinc(d / c) ** 2, 0.0, 1.0)[0]


def test_synthesis_scatter_against_gaussian_limit():
    """Phase-ensemble m0 variance of synthesised records vs the Gaussian (2 pi/T) int S^2.

    c = 2 pi / (d omega T) components per resolution band width: deterministic
    amplitudes give 1 - f(c)/c, Rayleigh amplitudes on band centres 1
    (see solvers.waves.sampling).
    """
    g = m0_estimate_std_m2(SEA, 1000.0) ** 2
    n1 = band_resolved_components(SEA, heading_rad=0.0, duration_s=1000.0)  # c ~ 1 (760 components)
    r1 = realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=4, n_components=n1)
    r5 = realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=4, n_components=5 * r1.n_components)
    rc = realise(SEA, heading_rad=0.0, duration_s=1000.0, seed=4, amplitudes="rayleigh",
                 frequency_sampling="band_centre")
    for r in (r1, r5):
        c = 2 * math.pi / (r.band_width_rad_s * 1000.0)
        assert r.m0_estimate_std_m2(1000.0) ** 2 / g == pytest.approx(1 - _f_jitter(c) / c, abs=0.02)
    assert rc.m0_estimate_std_m2(1000.0) ** 2 / g == pytest.approx(1.0, abs=0.01)


def test_tz_from_zero_upcrossings():
    """T / N_up averaged over K records equals each realisation's 2 pi sqrt(m0/m2) (Rice).

    Tolerance 3 standard errors from the scatter of the K records.
    """
    k, dur, dt = 30, 1000.0, 0.1
    err = []
    for seed in range(k):
        r = realise(SEA, heading_rad=math.pi, duration_s=dur, seed=300 + seed)
        z = r.elevation_series_m(0.0, 0.0, 0.0, dt, int(dur / dt))
        err.append(dur / count_upcrossings(z) - r.tz_s)
    err = np.array(err)
    assert abs(err.mean()) < 3 * err.std(ddof=1) / math.sqrt(k)
    assert err.std(ddof=1) < 0.05 * SEA.tz_s


# ---------------------------------------------------------------- frames, heading, encounter

def _one(omega=0.8, beta=math.pi, a=1.3, phi=0.4, depth=math.inf):
    return WaveRealisation([a], [omega], [beta], [phi], depth_m=depth)


def test_single_component_phase_and_encounter_frequency():
    u = 3.0
    for beta in (0.0, math.pi / 3, math.pi / 2, math.pi):
        w = _one(beta=beta)
        k = float(w.wavenumber_rad_m[0])
        t = np.linspace(0, 60, 301)
        x, y = 7.0, -2.0
        expect = 1.3 * np.cos(0.8 * t - k * (x * math.cos(beta) + y * math.sin(beta)) + 0.4)
        np.testing.assert_allclose(w.elevation_m(x, y, t), expect, atol=1e-12)
        we = 0.8 - k * u * math.cos(beta)
        assert float(w.encounter_frequency_rad_s(u)[0]) == pytest.approx(we)
        moving = w.elevation_m(x, y, t, frame_speed_m_s=u)
        np.testing.assert_allclose(moving, w.elevation_m(x + u * t, y, t), atol=1e-12)
        np.testing.assert_allclose(moving, 1.3 * np.cos(we * t - k * (x * math.cos(beta) + y * math.sin(beta)) + 0.4),
                                   atol=1e-11)


def test_heading_geometry():
    beam = _sea(4, heading_rad=math.pi / 2)
    t = np.linspace(0, 50, 11)
    # beam seas travel along +y: nothing changes along x
    np.testing.assert_allclose(beam.elevation_m(0.0, 0.0, t), beam.elevation_m(40.0, 0.0, t), atol=1e-12)
    head = _sea(4, heading_rad=math.pi)
    # head seas: the wave at +x (bow) arrives before the origin: zeta(x, t) = zeta(0, t + x/c) per component
    w = _one(beta=math.pi)
    c = 0.8 / float(w.wavenumber_rad_m[0])
    np.testing.assert_allclose(w.elevation_m(10.0, 0.0, t), w.elevation_m(0.0, 0.0, t + 10.0 / c), atol=1e-12)
    assert head.n_components == beam.n_components


def test_series_fast_path_equals_direct_evaluation():
    r = _sea(9, spreading=CosineSpreading(2.0))
    t = 13.0 + 0.3 * np.arange(1234)
    direct = r.elevation_m(4.0, -1.5, t, frame_speed_m_s=3.1)
    fast = r.elevation_series_m(4.0, -1.5, 13.0, 0.3, 1234, frame_speed_m_s=3.1)
    np.testing.assert_allclose(fast, direct, atol=1e-10)


def test_spread_sea_directions_and_variance():
    s = CosineSpreading(4.0)
    r = _sea(11, heading_rad=math.pi / 4, spreading=s)
    off = np.angle(np.exp(1j * (r.direction_rad - math.pi / 4)))
    assert abs(off.mean()) < 0.01 and off.std() > 0.3
    assert r.variance_m2 == pytest.approx(SEA.m0_m2, rel=1e-12)


# ---------------------------------------------------------------- kinematics

def test_single_component_kinematics_deep_and_finite():
    for depth in (math.inf, 15.0):
        w = _one(depth=depth)
        k = float(w.wavenumber_rad_m[0])
        th = 1.0 if math.isinf(depth) else math.tanh(k * depth)
        z = np.array([-12.0, -4.0, -0.5, 0.0])
        t = 2.5
        kin = w.kinematics(3.0, 1.0, z, t)
        theta = 0.8 * t - k * (3.0 * math.cos(math.pi)) + 0.4
        if math.isinf(depth):
            zc = zs = np.exp(k * z)
        else:
            zc = np.cosh(k * (z + depth)) / math.cosh(k * depth)
            zs = np.sinh(k * (z + depth)) / math.cosh(k * depth)
        np.testing.assert_allclose(kin.dynamic_pressure_pa, RHO * G * 1.3 * zc * math.cos(theta), rtol=1e-12)
        np.testing.assert_allclose(kin.pressure_pa, -RHO * G * z + RHO * G * 1.3 * zc * math.cos(theta), rtol=1e-12)
        amp = G * 1.3 * k / 0.8
        np.testing.assert_allclose(kin.velocity_m_s[:, 0], -amp * zc * math.cos(theta), rtol=1e-12)  # beta = pi
        np.testing.assert_allclose(kin.velocity_m_s[:, 2], -amp * zs * math.sin(theta), rtol=1e-12)
        # surface: w(z=0) = d zeta / dt
        assert kin.velocity_m_s[-1, 2] == pytest.approx(-1.3 * 0.8 * math.sin(theta), rel=1e-12)
        assert th > 0


@pytest.mark.parametrize("depth", [math.inf, 20.0])
def test_field_satisfies_continuity_euler_and_bed_condition(depth):
    r = realise(SEA, heading_rad=2.3, duration_s=300.0, seed=5, spreading=CosineSpreading(2.0), depth_m=depth)
    x0, y0, z0, t0, d = 1.0, 2.0, -3.0, 17.0, 1e-3
    pts = np.array([[0, 0, 0, 0], [d, 0, 0, 0], [-d, 0, 0, 0], [0, d, 0, 0], [0, -d, 0, 0],
                    [0, 0, d, 0], [0, 0, -d, 0], [0, 0, 0, d], [0, 0, 0, -d]], dtype=float)
    kin = r.kinematics(x0 + pts[:, 0], y0 + pts[:, 1], z0 + pts[:, 2], t0 + pts[:, 3])
    v, p = kin.velocity_m_s, kin.dynamic_pressure_pa
    div = (v[1, 0] - v[2, 0] + v[3, 1] - v[4, 1] + v[5, 2] - v[6, 2]) / (2 * d)
    scale = np.abs(v[0]).max() * float(r.wavenumber_rad_m.max())
    assert abs(div) < 1e-5 * scale
    # linearised Euler: du/dt = -(1/rho) grad p_dyn, and the acceleration is d/dt of the velocity
    grad_p = np.array([p[1] - p[2], p[3] - p[4], p[5] - p[6]]) / (2 * d)
    np.testing.assert_allclose(kin.acceleration_m_s2[0], -grad_p / RHO, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(kin.acceleration_m_s2[0], (v[7] - v[8]) / (2 * d), rtol=1e-5, atol=1e-6)
    if math.isfinite(depth):
        bed = r.kinematics(0.0, 0.0, -depth, 3.0)
        assert abs(bed.velocity_m_s[2]) < 1e-12


def test_surface_w_is_d_zeta_dt_and_finite_depth_tends_to_deep():
    deep = _sea(6, duration_s=300.0)
    t = np.array([10.0 - 1e-4, 10.0, 10.0 + 1e-4])
    z = deep.elevation_m(0.0, 0.0, t)
    w = deep.kinematics(0.0, 0.0, 0.0, 10.0).velocity_m_s[2]
    assert w == pytest.approx((z[2] - z[0]) / 2e-4, rel=1e-6)
    fin = WaveRealisation(deep.amplitude_m, deep.omega_rad_s, deep.direction_rad, deep.phase_rad, depth_m=2000.0)
    a, b = deep.kinematics(1.0, 0.0, -5.0, 4.0), fin.kinematics(1.0, 0.0, -5.0, 4.0)
    assert b.dynamic_pressure_pa == pytest.approx(a.dynamic_pressure_pa, rel=1e-9)


def test_stretching_options_above_the_mean_level():
    r = _sea(12, duration_s=300.0)
    # find a crest
    t = np.arange(0, 300, 0.25)
    tc = t[np.argmax(r.elevation_m(0.0, 0.0, t))]
    zeta = float(r.elevation_m(0.0, 0.0, tc))
    assert zeta > 1.0
    zs = np.array([-2.0, 0.0, 0.5 * zeta, zeta])
    res = {s: r.kinematics(0.0, 0.0, zs, tc, stretching=s) for s in ("linear", "vertical", "wheeler", "none")}
    for s in ("linear", "vertical", "none"):  # identical at and below the mean level
        np.testing.assert_allclose(res[s].pressure_pa[:2], res["linear"].pressure_pa[:2], rtol=1e-12)
    # vertical: hydrostatic from the crest, zero at the surface
    np.testing.assert_allclose(res["vertical"].pressure_pa[2:], RHO * G * (zeta - zs[2:]), rtol=1e-12, atol=1e-9)
    # Wheeler: p = 0 at the surface exactly
    assert abs(res["wheeler"].pressure_pa[3]) < 1e-9 * RHO * G * zeta
    # linear extrapolation: p_dyn(z) = p_dyn(0) + z dp_dyn/dz(0), dp/dz(0) = rho g sum a k cos
    k = r.wavenumber_rad_m
    theta = r.omega_rad_s * tc + r.phase_rad
    slope = RHO * G * np.sum(r.amplitude_m * k * np.cos(theta))
    p0 = res["linear"].dynamic_pressure_pa[1]
    assert res["linear"].dynamic_pressure_pa[3] == pytest.approx(p0 + zeta * slope, rel=1e-10)
    for s, kin in res.items():  # the pressure-only path gives the same numbers
        np.testing.assert_allclose(r.pressure_pa(0.0, 0.0, zs, tc, stretching=s), kin.pressure_pa,
                                   rtol=1e-12, atol=1e-9)
    # none: exponential growth, larger than linear extrapolation (e^x > 1 + x)
    assert res["none"].dynamic_pressure_pa[3] > res["linear"].dynamic_pressure_pa[3]


# ---------------------------------------------------------------- bad input

@pytest.mark.parametrize("kwargs, field", [
    (dict(duration_s=0.0), "duration_s"),
    (dict(duration_s=-5.0), "duration_s"),
    (dict(heading_rad=float("nan")), "heading_rad"),
    (dict(seed=None), "seed"),
    (dict(seed=1.5), "seed"),
    (dict(frequency_sampling="grid"), "frequency_sampling"),
    (dict(omega_min_rad_s=2.0, omega_max_rad_s=1.0), "omega_max_rad_s"),
    (dict(spreading="cos2"), "spreading"),
    (dict(depth_m=-3.0), "depth_m"),
])
def test_bad_realisation_input(kwargs, field):
    args = dict(heading_rad=0.0, duration_s=100.0, seed=1)
    args.update(kwargs)
    with pytest.raises(InputError) as e:
        realise(SEA, **args)
    assert e.value.field == field


def test_limits_and_bad_evaluation_input():
    with pytest.raises(LimitError):  # a band-centred record of 1e7 s needs 7.6e6 components
        realise(SEA, heading_rad=0.0, duration_s=1e7, seed=1, frequency_sampling="band_centre")
    assert realise(SEA, heading_rad=0.0, duration_s=1e7, seed=1).n_components == 200  # random in band: bounded
    r = _sea(1, duration_s=100.0, depth_m=10.0)
    with pytest.raises(InputError) as e:
        r.kinematics(0.0, 0.0, -11.0, 0.0)
    assert e.value.field == "z_m"
    with pytest.raises(InputError):
        r.kinematics(0.0, 0.0, 0.0, 0.0, stretching="delta")
    with pytest.raises(InputError):
        r.elevation_m(np.nan, 0.0, 0.0)
    with pytest.raises(InputError):
        r.elevation_series_m(0.0, 0.0, 0.0, 0.0, 10)
    with pytest.raises(InputError):
        realise("ITTC", heading_rad=0.0, duration_s=10.0, seed=1)


def test_record_maximum_matches_dense_sampling():
    from solvers.waves import record_maximum_m
    r = _sea(21, duration_s=300.0)
    t = np.arange(0.0, 300.0, 0.005)
    dense = float(r.elevation_series_m(0.0, 0.0, 0.0, 0.005, t.size).max())
    assert record_maximum_m(r, 300.0) == pytest.approx(dense, rel=1e-4)
    moving = record_maximum_m(r, 300.0, frame_speed_m_s=3.0)
    dense_m = float(r.elevation_series_m(0.0, 0.0, 0.0, 0.005, t.size, frame_speed_m_s=3.0).max())
    assert moving == pytest.approx(dense_m, rel=1e-4)


def test_realisation_pickles_for_workers():
    import pickle
    r = _sea(2, duration_s=200.0, depth_m=30.0)
    q = pickle.loads(pickle.dumps(r))
    t = np.linspace(0, 20, 5)
    np.testing.assert_array_equal(q.elevation_m(1.0, 2.0, t), r.elevation_m(1.0, 2.0, t))
    assert q.depth_m == 30.0 and q.repetition_period_s == r.repetition_period_s
