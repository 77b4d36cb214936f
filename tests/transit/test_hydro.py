"""Keel-point wave response: RAO long-wave limits, Capytaine at a deep finite depth against its
deep-water answer, and the keel-point and spectral bookkeeping.

A box barge 100 x 20 m, draught 5 m (176 panels) keeps Capytaine to a few seconds. The
long-wave limits are checked in deep water: at finite depth Capytaine's Green function is
not available below k h ~ 0.25 (solvers/transit/plan.py, MIN_KH), where the waves are
still shorter than twice this barge (and than 1.5 x the seed ship at its depths)."""
import math

import numpy as np
import pytest

from solvers.hull.analytic import box_barge
from solvers.transit.hydro import (
    heading_weights,
    hydro_coefficients,
    keel_transfer,
    motion_rao,
    response_moments,
    rigid_body,
)
from solvers.waves import JonswapSpectrum, wavenumber_rad_m

pytestmark = pytest.mark.slow
HEADS = np.radians([0.0, 90.0, 180.0, 270.0])


@pytest.fixture(scope="module")
def barge():
    mesh = box_barge(100.0, 20.0, 10.0, 20, 4, 2, below_waterline=True, draft_m=5.0)
    body = rigid_body(mesh, 2.0, 1025.0, 100.0, 20.0)
    return mesh, body


def test_rigid_body_of_the_box(barge):
    _, body = barge
    assert body.displacement_m3 == pytest.approx(100 * 20 * 5, rel=1e-9)
    assert body.waterplane_area_m2 == pytest.approx(2000.0, rel=1e-9)
    # z_B + BM - GM, BM by the panels' centroid rule: strips at y = +-2.5, +-7.5 m of 500 m^2 each
    bm = 2 * 500.0 * (2.5**2 + 7.5**2) / 10000.0
    assert body.cog_m[2] == pytest.approx(-2.5 + bm - 2.0, rel=1e-9)
    assert body.stiffness[3, 3] == pytest.approx(1025 * 9.81 * 10000 * 2.0)


def test_long_wave_limits_in_deep_water(barge):
    mesh, body = barge
    omega = np.array([0.05, 0.1, 0.2, 0.5, 0.8, 1.2])
    c = hydro_coefficients(mesh, math.inf, omega, HEADS, body.cog_m, 1025.0)
    xi, _ = motion_rao(c, body, omega[:3], HEADS, 0.0, math.inf)
    k = wavenumber_rad_m(omega[:3])
    heave = np.abs(xi[:, 2, 2])  # head seas
    pitch = np.abs(xi[:, 2, 4]) / k  # per wave slope
    roll = np.abs(xi[:, 1, 3]) / k  # beam seas
    for r in (heave, pitch, roll):
        err = np.abs(r - 1.0)
        assert err[0] < 0.01 and err[0] < err[1] < err[2], r  # to 1 as the waves lengthen
    # the heave of a wave-following body is in phase with the crest at the centre
    assert abs(np.angle(xi[0, 2, 2])) < 0.05


def test_deep_finite_depth_matches_deep_water(barge):
    mesh, body = barge
    omega = np.array([0.5, 0.8, 1.2])  # k h >= 25 at 1000 m
    deep = hydro_coefficients(mesh, math.inf, omega, HEADS, body.cog_m, 1025.0)
    fin = hydro_coefficients(mesh, 1000.0, omega, HEADS, body.cog_m, 1025.0)
    for i, j in ((2, 2), (4, 4), (3, 3), (2, 4)):
        for key in ("added_mass", "damping"):
            a, b = deep[key][:, i, j], fin[key][:, i, j]
            assert np.allclose(b, a, rtol=0.01, atol=1e-3 * np.abs(a).max()), (key, i, j)
    for j in (2, 3, 4):
        a, b = np.abs(deep["excitation"][:, :, j]), np.abs(fin["excitation"][:, :, j])
        assert np.allclose(b, a, rtol=0.01, atol=1e-3 * a.max()), j


def test_keel_transfer_signs():
    xi = np.zeros((1, 1, 6), complex)
    cog = np.array([-5.0, 0.0, 1.0])
    pts = np.array([[50.0, 0.0], [-50.0, 0.0], [0.0, 10.0], [0.0, -10.0]])
    xi[..., 2] = 1.0
    assert np.allclose(keel_transfer(xi, pts, cog), 1.0)  # heave moves every point alike
    xi[..., 2] = 0.0
    xi[..., 4] = 0.01  # pitch + bow down
    h = keel_transfer(xi, pts, cog)[0, 0].real
    assert h[0] == pytest.approx(-0.55) and h[1] == pytest.approx(0.45)
    xi[..., 4] = 0.0
    xi[..., 3] = 0.01  # roll + to starboard: port up, starboard down
    h = keel_transfer(xi, pts, cog)[0, 0].real
    assert h[2] == pytest.approx(0.1) and h[3] == pytest.approx(-0.1)


def test_heading_weights_and_moments():
    heads = np.radians(np.arange(0.0, 360.0, 15.0))
    w = heading_weights(heads, math.radians(160.0), None)
    assert w.sum() == pytest.approx(1.0) and w[10] == pytest.approx(1 / 3) and w[11] == pytest.approx(2 / 3)
    w = heading_weights(heads, math.radians(180.0), 10.0)
    assert w.sum() == pytest.approx(1.0) and np.argmax(w) == 12 and w[11] == pytest.approx(w[13])
    # a unit transfer at zero speed: the moments of the wave spectrum itself
    spec = JonswapSpectrum(2.0, 10.0, 3.3)
    wf = np.linspace(0.05, 6.0, 4000)
    h = np.ones((len(wf), len(heads), 1))
    we = np.repeat(wf[:, None], len(heads), axis=1)
    m0, m2 = response_moments(h, we, wf, spec.density_m2_s(wf), w)
    assert m0[0] == pytest.approx(spec.moment(0, 0.05, 6.0), rel=1e-4)
    assert m2[0] == pytest.approx(spec.moment(2, 0.05, 6.0), rel=1e-4)
