"""Non-linear Froude-Krylov and hydrostatic loads on a box barge: closed forms."""
import math

import numpy as np
import pytest

from solvers.hull.analytic import box_barge
from solvers.seakeeping.froude_krylov import FroudeKrylov, WaveField, expansion_terms
from solvers.seakeeping.rigid_body import rotation_matrix
from solvers.waves import WaveRealisation

RHO, G = 1025.0, 9.81
L, B, D, T, KG = 20.0, 6.0, 4.0, 2.0, 2.5


@pytest.fixture(scope="module")
def fk():
    mesh = box_barge(L, B, D, 40, 12, 8)
    return FroudeKrylov.from_mesh(mesh, (0.0, 0.0, KG))


def test_calm_water_buoyancy_and_equilibrium(fk):
    loads = fk.loads(np.array([0.0, 0.0, KG - T]), np.eye(3), 0.0, WaveField())
    assert loads[2] == pytest.approx(RHO * G * L * B * T, rel=1e-10)
    np.testing.assert_allclose(loads[[0, 1, 3, 4, 5]], 0.0, atol=1e-6 * loads[2])


@pytest.mark.parametrize("heel_deg", [5.0, 20.0])
def test_heeled_box_righting_moment_is_the_wall_sided_formula(fk, heel_deg):
    phi = math.radians(heel_deg)  # deck edge immerses at atan(2 (D - T) / B) = 33.7 deg
    # rotate about the waterline centre: a wall-sided box keeps its volume
    r = rotation_matrix(phi, 0.0, 0.0)
    g_pos = r @ np.array([0.0, 0.0, KG - T])
    loads = fk.loads(g_pos, r, 0.0, WaveField())
    bm = B**2 / (12 * T)
    gm = T / 2 + bm - KG
    gz = math.sin(phi) * (gm + 0.5 * bm * math.tan(phi) ** 2)
    disp = RHO * G * L * B * T
    assert loads[2] == pytest.approx(disp, rel=1e-9)
    # righting: heel to starboard (positive roll) is resisted by a negative x moment
    assert loads[3] == pytest.approx(-disp * gz, rel=1e-6)


def test_linear_heave_force_in_a_head_sea_wave(fk):
    # one small head-sea component (ka = 0.005): the non-linear integral tends to
    # the linear closed form F3 = rho g a e^{-kT} B (2/k) sin(k L / 2) cos(w t)
    lam = 40.0
    k = 2 * math.pi / lam
    w = math.sqrt(G * k)
    a = 0.005 / k
    sea = WaveRealisation([a], [w], [math.pi], [0.0])
    waves = WaveField(sea, speed_m_s=0.0)
    hydro = RHO * G * L * B * T
    amp = RHO * G * a * math.exp(-k * T) * B * 2 / k * math.sin(k * L / 2)
    for t in np.linspace(0, 2 * math.pi / w, 5):
        f3 = fk.loads(np.array([0.0, 0.0, KG - T]), np.eye(3), t, waves)[2] - hydro
        assert f3 == pytest.approx(amp * math.cos(w * t), abs=0.02 * amp)


def test_elevation_matches_the_wave_model():
    sea = WaveRealisation([0.5, 0.3], [0.8, 1.1], [0.3, 2.0], [0.1, 1.7])
    waves = WaveField(sea, speed_m_s=3.0)
    x = np.array([0.0, 5.0, -12.0])
    y = np.array([0.0, 1.0, 2.0])
    np.testing.assert_allclose(waves.elevation(x, y, 4.0), sea.elevation_m(x, y, 4.0, frame_speed_m_s=3.0), atol=1e-12)


def _random_sea(rng, n, heading):
    """Long-crested sea of n components, periods 2-20 s (k up to 1 rad/m), random phases."""
    w = rng.uniform(2 * math.pi / 20, 2 * math.pi / 2.0, n)
    a = rng.uniform(0.0, 0.4, n) / math.sqrt(n) * 3
    return WaveRealisation(a, w, np.full(n, heading), rng.uniform(0, 2 * math.pi, n))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_local_expansion_equals_the_direct_sums(fk, seed):
    # the expansion kernel (loads) against the reference kernel (loads_reference):
    # random long-crested seas, random poses with the hull partly wet, waves over the deck
    rng = np.random.default_rng(seed)
    scale_f = RHO * G * L * B * T
    n_skipped = n_above = n_sure = n_below = 0
    for _trial in range(4):
        sea = _random_sea(rng, int(rng.integers(20, 150)), rng.uniform(0, 2 * math.pi))
        waves = WaveField(sea, speed_m_s=rng.uniform(0, 4))
        assert waves.long_crested
        pos = np.array([rng.normal(0, 2), rng.normal(0, 1), KG - T + rng.normal(0, 0.6)])
        rot = rotation_matrix(rng.normal(0, 0.5), rng.normal(0, 0.15), rng.normal(0, 0.5))
        t = rng.uniform(0, 1000)
        new = fk.loads(pos, rot, t, waves)
        zeta_new, wet_new = fk.elevation_m.copy(), fk.wet_area_m2.copy()
        ref = fk.loads_reference(pos, rot, t, waves)
        assert 0.05 < np.mean(fk.wet_area_m2 > 0) < 0.95  # partly wet
        # panels the expansion kernel skipped as certainly dry (elevation NaN) are dry: every
        # corner above the reference elevation at the panel centre
        skipped = np.isnan(zeta_new)
        world = fk.corners_body @ rot.T + pos
        assert np.all(world[skipped, :, 2].min(axis=1) > fk.elevation_m[skipped])
        assert np.all(wet_new[skipped] == 0) and np.all(fk.wet_area_m2[skipped] == 0)
        # panels it took as certainly wholly wet (elevation +inf) are: every corner below it
        sure = np.isposinf(zeta_new)
        assert np.all(world[sure, :, 2].max(axis=1) < fk.elevation_m[sure])
        evaluated = ~skipped & ~sure
        np.testing.assert_allclose(zeta_new[evaluated], fk.elevation_m[evaluated], rtol=0, atol=1e-12)
        np.testing.assert_allclose(wet_new, fk.wet_area_m2, rtol=0, atol=1e-9)
        n_skipped += skipped.sum()
        n_above += (world[:, :, 2].min(axis=1) > fk.elevation_m).sum()
        n_sure += sure.sum()
        n_below += (world[:, :, 2].max(axis=1) < fk.elevation_m).sum()
        np.testing.assert_allclose(new[:3], ref[:3], rtol=0, atol=1e-10 * scale_f)
        np.testing.assert_allclose(new[3:], ref[3:], rtol=0, atol=1e-10 * scale_f * L)
        x, y = rng.uniform(-L, L, 30), rng.uniform(-B, B, 30)
        np.testing.assert_allclose(waves.elevation(x, y, t), waves.elevation_direct(x, y, t), rtol=0, atol=1e-12)
    assert n_skipped > 0.3 * n_above  # the dry test is not vacuous: it skips most of the dry panels
    assert n_sure > 0.3 * n_below  # nor the wet one


def test_local_expansion_with_short_waves_and_a_deep_hull():
    # k up to 4 rad/m (1.5 m waves) and a draught of 6 m: many rows of centres
    rng = np.random.default_rng(7)
    deep = FroudeKrylov.from_mesh(box_barge(L, B, 10.0, 30, 10, 16), (0.0, 0.0, 4.0))
    w = rng.uniform(0.3, 6.3, 80)
    sea = WaveRealisation(rng.uniform(0, 0.1, 80), w, np.full(80, 2.5), rng.uniform(0, 6.3, 80))
    waves = WaveField(sea, speed_m_s=3.0)
    assert 6.0 / waves.expansion_step_m > 3  # several rows of centres below the mean level
    pos = np.array([0.3, -0.2, 4.0 - 6.0])
    rot = rotation_matrix(0.3, 0.05, 0.2)
    new = deep.loads(pos, rot, 12.3, waves)
    ref = deep.loads_reference(pos, rot, 12.3, waves)
    scale_f = RHO * G * L * B * 6.0
    np.testing.assert_allclose(new[:3], ref[:3], rtol=0, atol=1e-10 * scale_f)
    np.testing.assert_allclose(new[3:], ref[3:], rtol=0, atol=1e-10 * scale_f * L)


def test_spread_sea_uses_the_direct_sums(fk):
    rng = np.random.default_rng(4)
    sea = WaveRealisation(rng.uniform(0, 0.2, 10), rng.uniform(0.5, 2, 10), rng.uniform(0, 1, 10), rng.uniform(0, 6,
                                                                                                               10))
    waves = WaveField(sea)
    assert not waves.long_crested
    pos, rot = np.array([0.0, 0.0, KG - T]), rotation_matrix(0.1, 0.0, 0.0)
    np.testing.assert_array_equal(fk.loads(pos, rot, 3.0, waves), fk.loads_reference(pos, rot, 3.0, waves))


def test_expansion_terms_bound_the_truncation():
    # kr^(L-1)/(L-1)! e^kr <= tol with L - 1 the first such order
    for kr in (0.1, 1.0, 1.77, 3.0):
        n = expansion_terms(kr, 1e-15)
        assert kr ** (n - 2) / math.factorial(n - 2) * math.exp(kr) <= 1e-15
        assert kr ** (n - 3) / math.factorial(n - 3) * math.exp(kr) > 1e-15


def test_elevation_reuses_the_last_evaluation_only_when_valid(fk):
    rng = np.random.default_rng(11)
    sea = _random_sea(rng, 60, 2.6)
    waves = WaveField(sea, speed_m_s=2.0)
    pos, rot = np.array([0.0, 0.0, KG - T]), rotation_matrix(0.2, 0.0, 0.1)
    fk.loads(pos, rot, 5.0, waves)
    x, y = rng.uniform(-L / 2, L / 2, 20), rng.uniform(-B / 2, B / 2, 20)
    far = np.array([3 * L]), np.array([0.0])  # outside the hull's columns: computed afresh
    for t in (5.0, 6.0):
        np.testing.assert_allclose(waves.elevation(x, y, t), waves.elevation_direct(x, y, t), rtol=0, atol=1e-12)
        np.testing.assert_allclose(waves.elevation(*far, t), waves.elevation_direct(*far, t), rtol=0, atol=1e-12)
    waves.amp = 0.5 * waves.amp  # a new amplitude array (the ramp): not the cached one
    np.testing.assert_allclose(waves.elevation(x, y, 5.0), waves.elevation_direct(x, y, 5.0), rtol=0, atol=1e-12)


@pytest.mark.parametrize("n_points", [1, 7, 600])
def test_grouped_series_is_the_point_by_point_series_bit_for_bit(n_points):
    # the vectorised Horner loop (points grouped by centre) does the same operations per point
    from solvers.seakeeping.froude_krylov import _series, _series_grouped

    rng = np.random.default_rng(n_points)
    coef = rng.normal(size=(2 * 14, 33))
    centre = rng.integers(0, 14, n_points)
    dz, ds = rng.uniform(-0.9, 0.9, n_points), rng.uniform(-0.9, 0.9, n_points)
    for with_derivative in (False, True):
        f_ref, df_ref = np.empty(n_points), np.empty(n_points)
        f, df = np.empty(n_points), np.empty(n_points)
        _series(coef, centre, dz, ds, with_derivative, f_ref, df_ref)
        _series_grouped(coef, centre, dz, ds, with_derivative, f, df)
        assert np.array_equal(f, f_ref)
        if with_derivative:
            assert np.array_equal(df, df_ref)
