"""The compiled time loop (solvers.seakeeping.stepper) equals the Python one (simulation._Dynamics).

fishing-24-open-well (its well to the stem ships water in this sea) with water on deck, a synthetic
radiation state space and synthetic diffraction transfer functions (no
Capytaine solve here), in a steep long-crested sea: the compiled derivative
on random states against the Python derivative, then whole runs.
"""
import math
from dataclasses import replace

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.seakeeping import stepper
from solvers.seakeeping.froude_krylov import WaveField
from solvers.seakeeping.model import build_model
from solvers.seakeeping.radiation import PairFit, RadiationModel, StateSpaceKernel
from solvers.seakeeping.simulation import _Dynamics, diffraction_coefficients, simulate
from solvers.waves import CosineSpreading, ITTCSpectrum, realise

U = 6 * 1852 / 3600


class _FakeDiffraction:
    """hydrodb stand-in: smooth complex transfer functions (N m per m of wave amplitude)."""

    def diffraction_at(self, omega_rad_s, heading_rad):
        w = np.asarray(omega_rad_s, float)[:, None]
        scale = np.array([2e4, 3e4, 8e4, 5e4, 4e5, 1e5])
        return scale * np.exp(-((w - 1.0) ** 2)) * np.exp(1j * (0.7 * w + np.arange(6)))


def _radiation(rng):
    pairs = []
    for i, j in ((0, 0), (2, 2), (2, 4), (3, 3), (4, 2), (4, 4), (5, 3)):
        o = int(rng.integers(2, 6))
        a = -np.diag(rng.uniform(0.5, 3.0, o)) + 0.3 * rng.normal(size=(o, o))
        pairs.append(PairFit(i, j, StateSpaceKernel(a, rng.normal(size=o), 1e4 * rng.normal(size=o), o), 0.0, 0.0))
    a_inf = np.diag([2e3, 3e4, 8e4, 1e4, 3e6, 2e6])
    return a_inf, RadiationModel(a_inf, pairs)


@pytest.fixture(scope="module")
def model():
    m = build_model("fishing-24-open-well", kg_m=2.24, speed_m_s=U, hull_panels=600, hydrodynamics=False)
    a_inf, rad = _radiation(np.random.default_rng(5))
    return replace(m, added_mass_inf=a_inf, radiation=rad, hydrodb=_FakeDiffraction(),
                   roll_damping_quadratic_n_m_s2=2e5)


@pytest.fixture(scope="module")
def sea():
    return realise(ITTCSpectrum(hs_m=5.0, tz_s=7.0), heading_rad=math.radians(150), duration_s=200.0, seed=3,
                   frame_speed_m_s=U)


def test_compiled_derivative_equals_the_python_one_on_random_states(model, sea):
    rng = np.random.default_rng(1)
    waves = WaveField(sea, speed_m_s=U)
    dc = diffraction_coefficients(model.hydrodb, sea)
    dyn = _Dynamics(model, waves, dc, 20.0)
    arrays = (stepper.sea_arrays(waves, dc, 20.0), stepper.ship_arrays(model, dyn.mass_fixed, float(dyn.weight[2])),
              stepper.work_arrays(model, waves))
    n = 12 + dyn.n_rad + 1
    wet_deck = 0
    for _trial in range(40):
        y = np.zeros(n)
        y[:3] = model.rest_position_m + rng.normal(0, [1.0, 0.5, 0.5])
        y[3:6] = rng.normal(0, [0.4, 0.08, 0.2])
        y[6:12] = rng.normal(0, [0.5, 0.5, 0.8, 0.3, 0.1, 0.1])
        y[12:-1] = rng.normal(0, 0.3, n - 13)
        y[-1] = rng.choice([0.0, rng.uniform(0, 5), rng.uniform(5, 30)])
        t = float(rng.choice([rng.uniform(0, 20), rng.uniform(20, 200)]))  # in and after the ramp
        ref, acc_ref = dyn.derivative(t, y)
        out = np.empty(n)
        acc = stepper.derivative(t, y, *arrays, out)
        wet_deck += y[-1] > 0 and ref[-1] != 0
        scale = np.abs(ref).max()
        np.testing.assert_allclose(out, ref, rtol=1e-11, atol=1e-12 * scale)
        np.testing.assert_allclose(acc, acc_ref, rtol=1e-11, atol=1e-12 * np.abs(acc_ref).max())
    assert wet_deck > 5  # the deck flows were exercised


def test_compiled_run_equals_the_python_run(model, sea):
    kw = dict(duration_s=30.0, dt_s=0.05, ramp_s=5.0, output_every=3, initial_deck_water_m3=4.0)
    py = simulate(model, sea, compiled=False, **kw)
    seen = []
    nb = simulate(model, sea, progress=lambda t, d: seen.append(t), **kw)
    assert set(nb.timings_s) == {"compiled"} and "froude_krylov" in py.timings_s
    assert nb.n_steps == py.n_steps and np.array_equal(nb.t_s, py.t_s)
    assert len(seen) == 100 and seen[-1] == pytest.approx(30.0)
    assert nb.stability_failure_time_s == py.stability_failure_time_s
    assert nb.capsize_time_s == py.capsize_time_s
    np.testing.assert_allclose(nb.motions, py.motions, rtol=0, atol=1e-9)
    np.testing.assert_allclose(nb.wave_elevation_m, py.wave_elevation_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(nb.deck_water_m3, py.deck_water_m3, rtol=0, atol=1e-9)
    np.testing.assert_allclose(nb.relative_deck_m, py.relative_deck_m, rtol=0, atol=1e-9)
    assert py.deck_water_m3.max() > 0 and np.ptp(py.motions[:, 3]) > 0.05
    # the same run again: bit for bit
    again = simulate(model, sea, **kw)
    assert np.array_equal(again.motions, nb.motions) and np.array_equal(again.deck_water_m3, nb.deck_water_m3)


def test_compiled_capsize_and_calm_water_like_python(model):
    steep = realise(ITTCSpectrum(hs_m=7.0, tz_s=6.0), heading_rad=math.radians(90), duration_s=200.0, seed=1,
                    frame_speed_m_s=U)
    kw = dict(duration_s=60.0, dt_s=0.05, ramp_s=5.0, output_every=4)
    py = simulate(model, steep, compiled=False, **kw)
    nb = simulate(model, steep, **kw)
    assert py.capsized and nb.capsize_time_s == py.capsize_time_s and nb.n_steps == py.n_steps
    assert np.array_equal(nb.t_s, py.t_s)  # the extra record at the capsize step is there too
    calm = dict(duration_s=5.0, dt_s=0.05, initial_offset=[0, 0, 0.05, 0.1, 0, 0])
    np.testing.assert_allclose(simulate(model, **calm).motions, simulate(model, compiled=False, **calm).motions,
                               rtol=0, atol=1e-10)


def test_spread_seas_and_external_loads_stay_in_python(model):
    spread = realise(ITTCSpectrum(hs_m=2.0, tz_s=6.0), heading_rad=1.0, duration_s=100.0, seed=2,
                     spreading=CosineSpreading(2.0), n_components=32)
    res = simulate(model, spread, duration_s=1.0, dt_s=0.1)
    assert "froude_krylov" in res.timings_s
    with pytest.raises(InputError) as e:
        simulate(model, spread, duration_s=1.0, dt_s=0.1, compiled=True)
    assert e.value.field == "compiled"
    res = simulate(model, duration_s=1.0, dt_s=0.1, external_load=lambda t: np.zeros(6))
    assert "froude_krylov" in res.timings_s


def test_row0_cache_reuse_gives_the_same_numbers(model, sea):
    # a second evaluation at the same instant (another state, same columns) reuses the cached
    # row-0 coefficients: bit for bit what it computes afresh
    waves = WaveField(sea, speed_m_s=U)
    dc = diffraction_coefficients(model.hydrodb, sea)
    dyn = _Dynamics(model, waves, dc, 20.0)
    sea_a, ship_a = stepper.sea_arrays(waves, dc, 20.0), stepper.ship_arrays(model, dyn.mass_fixed,
                                                                             float(dyn.weight[2]))
    work = stepper.work_arrays(model, waves)
    n = 12 + dyn.n_rad + 1
    y = np.zeros(n)
    y[:3] = model.rest_position_m
    y2 = y.copy()
    y2[2] += 0.05
    # heave only: the panel centres keep their abscissae along the waves, so their columns (a cache hit)
    first, again, fresh = np.empty(n), np.empty(n), np.empty(n)
    stepper.derivative(57.3, y, sea_a, ship_a, work, first)
    assert work.cache_key[0] == 57.3
    stepper.derivative(57.3, y2, sea_a, ship_a, work, again)
    work.cache_key[0] = np.nan
    stepper.derivative(57.3, y2, sea_a, ship_a, work, fresh)
    assert np.array_equal(again, fresh) and not np.array_equal(again, first)
