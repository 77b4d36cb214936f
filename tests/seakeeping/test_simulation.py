"""Time-domain engine on a box barge: closed-form periods, capsize, water on deck, step study."""
import math

import numpy as np
import pytest

from solvers.hull.analytic import box_barge
from solvers.seakeeping.froude_krylov import FroudeKrylov
from solvers.seakeeping.rigid_body import MassProperties
from solvers.seakeeping.simulation import SeakeepingModel, simulate
from solvers.seakeeping.water_on_deck import DeckModel, Opening
from solvers.waves import ITTCSpectrum, realise

RHO, G = 1025.0, 9.81
L, B, D, T = 20.0, 6.0, 4.0, 2.0


def barge_model(kg, with_deck=False, **kw):
    mesh = box_barge(L, B, D, 20, 6, 8)
    top = mesh.normals[:, 2] > 0.9
    cog = (0.0, 0.0, kg)
    hull = FroudeKrylov.from_mesh(mesh.extract(~top) if with_deck else mesh, cog)
    mass = MassProperties(RHO * L * B * T, cog, 0.4 * B, 0.25 * L, 0.25 * L)
    gm = T / 2 + B**2 / (12 * T) - kg
    deck = kw.pop("deck", None)
    if with_deck and deck is None:
        deck = box_deck(mesh, cog)
    return SeakeepingModel(mass=mass, hull=hull, rest_position_m=np.array([0.0, 0.0, kg - T]), gm_m=gm, deck=deck,
                           deck_side_points_body_m=np.array([[0, B / 2, D - kg], [0, -B / 2, D - kg]]), **kw)


def box_deck(mesh, cog, bulwark_m=0.5, ports=()):
    top = mesh.normals[:, 2] > 0.9
    corners = mesh.vertices[mesh.faces[top]] - np.asarray(cog)
    tops = []
    xs = np.linspace(-L / 2, L / 2, 21)
    for side in (1, -1):
        for x0, x1 in zip(xs[:-1], xs[1:], strict=True):
            tops.append(Opening(np.array([(x0 + x1) / 2, side * B / 2, D + bulwark_m]) - cog, x1 - x0, math.inf, 0.6))
    return DeckModel(corners, mesh.is_triangle[top], tops, list(ports))


def crossing_period(t, x):
    s = np.sign(x - x.mean())
    idx = np.where((s[:-1] < 0) & (s[1:] >= 0))[0]
    tc = t[idx] - (x[idx] - x.mean()) * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    return np.mean(np.diff(tc))


def test_undamped_heave_period_is_the_hydrostatic_one():
    model = barge_model(2.0)
    res = simulate(model, duration_s=12.0, dt_s=0.02, initial_offset=[0, 0, 0.05, 0, 0, 0])
    period = crossing_period(res.t_s, res.motions[:, 2])
    assert period == pytest.approx(2 * math.pi * math.sqrt(T / G), rel=0.005)
    # no radiation or heave damping: the amplitude is kept
    assert np.max(res.motions[-150:, 2]) == pytest.approx(0.05, rel=0.02)


def test_roll_period_and_decay_with_the_default_viscous_damping():
    kg = 2.0
    model = barge_model(kg)
    gm = model.gm_m
    res = simulate(model, duration_s=30.0, dt_s=0.02, initial_offset=[0, 0, 0, math.radians(3), 0, 0])
    period = crossing_period(res.t_s, res.motions[:, 3])
    expected = 2 * math.pi * math.sqrt((0.4 * B) ** 2 / (G * gm)) / math.sqrt(1 - 0.05**2)
    assert period == pytest.approx(expected, rel=0.01)
    # 5 % of critical: amplitude ratio per cycle exp(-2 pi 0.05 / sqrt(1 - 0.05^2))
    peaks = [np.max(np.abs(res.motions[(res.t_s >= k * period) & (res.t_s < (k + 1) * period), 3])) for k in range(3)]
    assert peaks[2] / peaks[1] == pytest.approx(math.exp(-2 * math.pi * 0.05 / math.sqrt(1 - 0.0025)), rel=0.03)


def test_negative_gm_capsizes_and_fails_first():
    model = barge_model(3.6)  # GM = 2.5 - 3.6 < 0
    res = simulate(model, duration_s=60.0, dt_s=0.02, initial_offset=[0, 0, 0, math.radians(2), 0, 0])
    assert res.stability_failure_time_s is not None
    assert res.capsized and res.capsize_time_s > res.stability_failure_time_s
    assert abs(res.motions[-1, 3]) > math.pi / 2


def test_static_water_on_deck_weighs_its_volume():
    model = barge_model(2.0, with_deck=True)
    deck = model.deck
    vol = 10.0
    f, level, area = deck.loads(vol, 0.0, model.rest_position_m, np.eye(3), np.zeros(6), np.zeros(6))
    assert f[2] == pytest.approx(-RHO * G * vol, rel=1e-9)
    assert level == pytest.approx(D - model.mass.cog_m[2] + model.rest_position_m[2] + vol / (L * B))
    np.testing.assert_allclose(f[3:], 0.0, atol=1e-6 * abs(f[2]))


def test_water_is_kept_by_the_bulwark_and_drains_through_a_freeing_port():
    kg = 2.0
    mesh = box_barge(L, B, D, 20, 6, 8)
    cog = (0.0, 0.0, kg)
    kept = barge_model(kg, with_deck=True)
    res = simulate(kept, duration_s=5.0, dt_s=0.02, initial_offset=[0, 0, 0, 0, 0, 0])
    # start with water: emulate by running with an initial volume
    ports = [Opening(np.array([x, side * B / 2, D]) - cog, 1.0, 0.3, 0.6) for x in (-5.0, 5.0) for side in (1, -1)]
    drained = barge_model(kg, with_deck=True, deck=box_deck(mesh, cog, ports=ports))
    from solvers.seakeeping import simulation as sim

    def run(model):
        y_vol = []
        dyn = sim._Dynamics(model, sim.WaveField(), None, 0.0)
        y = np.zeros(13)
        y[:3] = model.rest_position_m
        y[-1] = 20.0  # 20 m^3, a level of 0.17 m: below the 0.5 m bulwark
        dt = 0.02
        for _ in range(500):
            k1, _ = dyn.derivative(0.0, y)
            k2, _ = dyn.derivative(0.0, y + dt / 2 * k1)
            k3, _ = dyn.derivative(0.0, y + dt / 2 * k2)
            k4, _ = dyn.derivative(0.0, y + dt * k3)
            y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            y[-1] = sim._spill(model.deck, y)
            y_vol.append(y[-1])
        return np.array(y_vol)

    v_kept = run(kept)
    v_drained = run(drained)
    assert v_kept[-1] == pytest.approx(20.0, rel=1e-9)
    assert np.all(np.diff(v_drained) <= 1e-12)
    # free outflow over four sills at deck level from a flat deck of area A:
    # dh/dt = -k h^1.5 / A, k = 4 C (2/3) sqrt(2 g) l  =>  h = (h0^-1/2 + k t / (2 A))^-2
    area = L * B
    k = 4 * 0.6 * (2 / 3) * math.sqrt(2 * G) * 1.0
    t = 0.02 * np.arange(1, 501)
    h = (math.sqrt(area / 20.0) + k * t / (2 * area)) ** -2
    np.testing.assert_allclose(v_drained, h * area, rtol=0.01)
    assert res.deck_water_m3.max() == 0.0  # nothing comes aboard in calm water


def test_step_size_convergence_in_irregular_waves():
    model = barge_model(2.0)
    sea = realise(ITTCSpectrum(hs_m=1.0, tz_s=6.0), heading_rad=math.radians(120), duration_s=40.0, seed=7)
    coarse = simulate(model, sea, duration_s=40.0, dt_s=0.08, output_every=1)
    fine = simulate(model, sea, duration_s=40.0, dt_s=0.04, output_every=2)
    n = min(len(coarse.t_s), len(fine.t_s))
    np.testing.assert_allclose(coarse.t_s[:n], fine.t_s[:n])
    for dof in (2, 3, 4):
        diff = np.sqrt(np.mean((coarse.motions[:n, dof] - fine.motions[:n, dof]) ** 2))
        rms = np.sqrt(np.mean(fine.motions[:n, dof] ** 2))
        assert diff < 0.01 * rms, dof
    # the relative deck motion is recorded and finite
    assert np.all(np.isfinite(fine.relative_deck_m))
