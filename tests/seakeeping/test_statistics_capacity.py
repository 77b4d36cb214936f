"""Deck capacity (the volume the deck well holds at rest up to the lowest
bulwark top) and the flag V_m > capacity of the per-realisation statistics.

Synthetic decks with analytic volumes, a synthetic record for the flag (no
simulation), and one short calm-water check that the capacity is the volume
the engine keeps on the fishing-24 deck."""
from __future__ import annotations

import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.seakeeping.simulation import SimulationResult
from solvers.seakeeping.statistics import record_statistics
from solvers.seakeeping.water_on_deck import DeckModel, Opening, deck_capacity_m3
from solvers.stats import weibull_extreme


def flat_deck(length_m, beam_m, nx, ny, z_of=lambda x, y: 0.0 * x):
    """Quad deck panels (normals up) on [-L/2, L/2] x [-B/2, B/2], corner heights z_of(x, y)."""
    xs = np.linspace(-length_m / 2, length_m / 2, nx + 1)
    ys = np.linspace(-beam_m / 2, beam_m / 2, ny + 1)
    quads = []
    for i in range(nx):
        for j in range(ny):
            pts = [(xs[i], ys[j]), (xs[i + 1], ys[j]), (xs[i + 1], ys[j + 1]), (xs[i], ys[j + 1])]
            quads.append([[x, y, float(z_of(x, y))] for x, y in pts])
    return np.array(quads), np.zeros(len(quads), bool)


def box_tops(length_m, beam_m, top_of, n=8):
    """Bulwark-top openings along both sides at heights top_of(x)."""
    xs = -length_m / 2 + (np.arange(n) + 0.5) * length_m / n
    return [Opening(np.array([x, s * beam_m / 2, float(top_of(x))]), length_m / n, math.inf, 0.6)
            for s in (1.0, -1.0) for x in xs]


def test_box_well_holds_its_analytic_volume():
    L, B, h = 12.0, 5.0, 0.9
    corners, tri = flat_deck(L, B, 6, 3, z_of=lambda x, y: 0.0 * x + 1.7)  # deck 1.7 m above G
    # bulwark tops 1.7 + 0.9 m, one segment 0.2 m higher: the lowest top decides
    deck = DeckModel(corners, tri, box_tops(L, B, lambda x: 1.7 + h + (0.2 if x > 5 else 0.0)))
    assert deck_capacity_m3(deck) == pytest.approx(L * B * h, rel=1e-12)
    # where G is does not matter, only the deck against its own bulwark top
    shift = np.array([3.0, -1.0, -2.0])
    tops = [Opening(o.point_m + shift, o.width_m, o.height_m, o.discharge_coefficient) for o in deck.bulwark_top]
    assert deck_capacity_m3(DeckModel(corners + shift, tri, tops)) == pytest.approx(L * B * h, rel=1e-12)


def test_heeled_box_well_gives_the_engines_vertical_column_volume():
    """Heel phi about x (every panel still wet): the engine's quadrature gives
    horizontal area L B cos(phi) times the spill level above the deck's mean
    height, the spill level being the low-side top, h cos(phi) - (B/2) sin(phi)."""
    L, B, h, phi = 10.0, 4.0, 1.0, math.radians(10.0)
    corners, tri = flat_deck(L, B, 4, 4)
    deck = DeckModel(corners, tri, box_tops(L, B, lambda x: h))
    c, s = math.cos(phi), math.sin(phi)
    rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    assert deck_capacity_m3(deck, rot) == pytest.approx(L * B * c * (h * c - B / 2 * s), rel=1e-12)
    assert deck_capacity_m3(deck, rot) < deck_capacity_m3(deck)
    with pytest.raises(InputError) as e:
        deck_capacity_m3(deck, np.eye(2))
    assert e.value.field == "rotation"


def test_sheered_deck_converges_to_the_analytic_wedge():
    """A deck rising aft to fore, z = s x, with a level bulwark top z_t inside
    the deck's height range: water only where the deck lies below z_t, a wedge
    of volume B (z_t - z_min)^2 / (2 s). Panels wholly below the level are
    exact (linear depth); the panel cut by the level counts all or nothing
    about its centre, an error of second order in the panel length."""
    L, B, slope = 20.0, 6.0, 0.05  # deck from -0.5 to +0.5 m
    zt = 0.2
    exact = B * (zt + slope * L / 2) ** 2 / (2 * slope)
    errors = []
    for nx in (6, 24, 96):
        corners, tri = flat_deck(L, B, nx, 2, z_of=lambda x, y: slope * x)
        deck = DeckModel(corners, tri, box_tops(L, B, lambda x: zt))
        errors.append(abs(deck_capacity_m3(deck) - exact) / exact)
    assert errors[-1] < 2e-5
    assert errors[0] > 8 * errors[1] > 64 * errors[2]  # 4x finer panels: 16x smaller error


# ------------------------------------------------------------------ the flag in record_statistics

def synthetic_record(xi=0.6, eta_m3=3.0, n_events=60, seed=11):
    """Water on deck as separate triangular pulses with Weibull(xi) peaks, 1000 s after a 20 s ramp."""
    rng = np.random.default_rng(seed)
    peaks = eta_m3 * rng.weibull(xi, n_events)
    dt = 0.1
    t = np.arange(0.0, 1020.0 + dt / 2, dt)
    vol = np.zeros_like(t)
    starts = np.linspace(30.0, 1000.0, n_events)
    for t0, p in zip(starts, peaks, strict=True):
        k = (t >= t0) & (t <= t0 + 4.0)
        vol[k] = p * (1.0 - np.abs(t[k] - t0 - 2.0) / 2.0)
    n = t.size
    motions = np.zeros((n, 6))
    motions[:, 3] = 0.1 * np.sin(2 * np.pi * t / 8.0)
    rel = np.column_stack([1.0 - 1.5 * np.sin(2 * np.pi * t / 7.0), 1.0 + 1.5 * np.sin(2 * np.pi * t / 7.0)])
    return SimulationResult(t_s=t, motions=motions, wave_elevation_m=np.zeros(n), deck_water_m3=vol,
                            relative_deck_m=rel, stability_failure_time_s=None, capsize_time_s=None, dt_s=dt,
                            n_steps=n - 1)


def test_vm_above_the_capacity_is_capacity_bound_with_the_fit_kept_beside_it():
    res = synthetic_record()
    free = record_statistics(res)
    vm = free["vm_fitted_m3"]
    assert free["weibull_xi"] < 1.0 and vm > res.deck_water_m3.max()  # the heavy tail extrapolates
    assert free["deck_capacity_m3"] is None and free["vm_exceeds_deck_capacity"] is None
    assert free["vm_m3"] == vm and free["vm_capacity_bound"] is None
    # the fits themselves, independently
    maxima = np.array(free["water_maxima_m3"])
    assert vm == pytest.approx(weibull_extreme(maxima, free["record_s"], free["exposure_s"]).value, rel=1e-12)
    ml = weibull_extreme(maxima, free["record_s"], free["exposure_s"], "maximum_likelihood")
    assert free["vm_ml_fitted_m3"] == pytest.approx(ml.value, rel=1e-12) and free["weibull_ml_xi"] == ml.fit.xi
    assert free["weibull_ls_r2"] > 0.5 and free["weibull_ml_ks_distance"] < free["weibull_ls_ks_distance"] + 0.1

    small = record_statistics(res, deck_capacity_m3=0.5 * vm)
    assert small["vm_exceeds_deck_capacity"] is True and small["vm_capacity_bound"] is True
    assert small["vm_m3"] == 0.5 * vm and small["vm_fitted_m3"] == vm and small["deck_capacity_m3"] == 0.5 * vm
    assert any("capacity-bound" in n for n in small["notes"])

    big = record_statistics(res, deck_capacity_m3=2.0 * vm)
    assert big["vm_exceeds_deck_capacity"] is False and big["vm_m3"] == vm and big["vm_capacity_bound"] is False
    assert not any("capacity" in n for n in big["notes"]) or big["vm_ml_capacity_bound"]


def test_both_readings_of_z_re():
    """Relative: the deck edge against the wave, m0 its variance. Apparent: the
    water above the deck edge, max(-Z_r, 0), m0 its variance; both with n =
    the deck wettings."""
    from solvers.stats import ochi_extreme

    res = synthetic_record()
    s = record_statistics(res)
    keep = res.t_s >= 20.0
    zr = res.relative_deck_m[keep, 0 if s["zr_side"] == "port" else 1]
    above = np.maximum(-zr, 0.0)
    assert s["zr_apparent_max_m"] == pytest.approx(0.5,
                                                   abs=5e-3) == float(above.max())  # 1 - 1.5 sin: 0.5 m at the crest
    assert s["zr_apparent_m0_m2"] == pytest.approx(float(np.var(above)), rel=1e-12)
    assert s["zr_apparent_m0_m2"] < 0.1 * s["zr_m0_m2"]
    assert s["zr_apparent_extreme_m"] == pytest.approx(
        ochi_extreme(float(np.var(above)), s["n_deck_wetting"], s["record_s"], s["exposure_s"], s["risk"]), rel=1e-12)
    assert s["zr_apparent_extreme_m"] < s["zr_extreme_m"]


def test_no_fit_no_flag_and_bad_capacity_is_refused():
    res = synthetic_record(n_events=2)
    s = record_statistics(res, deck_capacity_m3=1.0)
    assert s["vm_m3"] is None and s["deck_capacity_m3"] == 1.0 and s["vm_exceeds_deck_capacity"] is None
    for bad in (-1.0, math.nan, "lots"):
        with pytest.raises(InputError) as e:
            record_statistics(res, deck_capacity_m3=bad)
        assert e.value.field == "deck_capacity_m3"


# ------------------------------------------------------------------ the real deck

def test_fishing_24_capacity_is_what_the_engine_keeps_on_deck(hull_data_dir):
    """Start the fishing-24-open-well (the well to the stem) in calm water with
    twice its capacity on deck: the engine's spill clip keeps the capacity
    (less the few litres the freeing ports drain in the first steps). (A well
    closed at both ends, like fishing-24's aft well, can hold a few 1e-5 more
    once the water has trimmed the ship than upright at rest.)"""
    from solvers.seakeeping import build_model
    from solvers.seakeeping.run import model_deck_capacity_m3
    from solvers.seakeeping.simulation import simulate

    model = build_model("fishing-24-open-well", kg_m=2.24, hull_panels=600, hydrodynamics=False)
    cap = model_deck_capacity_m3(model)
    corners = model.deck.deck_corners_m
    area = float(np.abs(model.deck.deck_state(np.zeros(3), np.eye(3))[1][:, 2]).sum())
    spill = model.deck.spill_level(np.zeros(3), np.eye(3))
    z = corners[:, :, 2]
    assert area * (spill - z.max()) < cap < area * (spill - z.min())
    res = simulate(model, duration_s=0.05, dt_s=0.01, initial_deck_water_m3=2.0 * cap, compiled=False)
    assert res.deck_water_m3[1] == pytest.approx(cap, rel=5e-3)
    assert res.deck_water_m3[1:].max() <= cap * (1 + 1e-6)
