"""Slender-body shallow-water squat (solvers/squat/slender_body.py): Tuck's
open-water closed form for parabolic sections, an independent Cauchy
principal-value quadrature, the canal against brute-force wall images, the
W -> inf and W << L limits, symmetry of the side force, sectional curves
of an analytic hull."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from solvers.errors import InputError
from solvers.hull.analytic import wigley
from solvers.squat.green import _ln_ratio, _ln_sinh2
from solvers.squat.slender_body import (
    SectionalCurves,
    _ln_sinh2_v,
    _ln_sinhc2_v,
    one_dimensional_canal_force_n,
    sectional_curves,
    slender_body_forces,
    slender_body_squat,
)

RHO, G = 1025.0, 9.81


def parabolic(L=100.0, B=10.0, T=5.0, cm=0.7, n=801, skew=0.0):
    """S = S0 (1 - u^2)(1 + skew u), B = B0 (1 - u^2), u = 2x/L."""
    x = np.linspace(-L / 2, L / 2, n)
    u = 2 * x / L
    return SectionalCurves(x, B * T * cm * (1 - u**2) * (1 + skew * u), B * (1 - u**2), L)


def test_vectorised_logs_are_green_py_functions():
    a = np.array([-30.0, -2.0, -1e-5, 0.0, 1e-5, 0.7, 25.0])
    for b in (0.3, -1.2, 2.9):
        assert np.allclose(_ln_sinh2_v(a, np.full_like(a, b)), [_ln_sinh2(v, b) for v in a], rtol=0, atol=1e-12)
    assert np.allclose(_ln_sinhc2_v(a), [_ln_ratio(v, 0.0) for v in a], rtol=0, atol=1e-12)


@pytest.mark.parametrize("speed", [1.0, 4.0])
def test_open_water_parabolic_closed_form(speed):
    # PV int_{-1}^{1} (-2 t)/(u - t) dt = 4 - 2u ln((1+u)/(1-u)); int (1-u^2)(...) du = 4
    # => F3 = -(rho U^2 / (2 pi h beta)) 4 B0 S0, s = (9/(2 pi)) V/L^2 F^2/beta
    h, B0, S0 = 10.0, 10.0, 10.0 * 5.0 * 0.7
    beta = math.sqrt(1 - speed**2 / (G * h))
    c = parabolic()
    r = slender_body_squat(c, h, speed_m_s=speed)
    assert r.forces.F3_N == pytest.approx(-RHO * speed**2 * 4 * B0 * S0 / (2 * math.pi * h * beta), rel=2e-5)
    assert r.sinkage_coefficient == pytest.approx(9 / (2 * math.pi), rel=2e-5)
    assert abs(r.forces.F5_Nm) < 1e-9 * abs(r.forces.F3_N) * c.lpp_m  # fore-aft symmetric: no trim moment
    assert abs(r.trim_rad) < 1e-12
    assert r.forces.F2_N == 0.0


def test_open_water_asymmetric_against_cauchy_quadrature():
    """F3 and F5 for an asymmetric hull against scipy's Cauchy-weight PV
    quadrature of Tuck's integral (an independent evaluation)."""
    L, h, U, skew = 100.0, 8.0, 2.0, 0.4
    B0, S0 = 10.0, 35.0
    c = parabolic(L=L, n=1201, skew=skew)
    f = slender_body_forces(c, h, speed_m_s=U)

    def dS(xi):
        u = 2 * xi / L
        return S0 * (2 / L) * (-2 * u * (1 + skew * u) + skew * (1 - u**2))

    def pv(x):  # PV int S'(xi)/(x - xi) dxi = -PV int S'(xi)/(xi - x)
        return -quad(dS, -L / 2, L / 2, weight="cauchy", wvar=x, limit=200)[0]

    def beam(x):
        return B0 * (1 - (2 * x / L) ** 2)
    k = -RHO * U**2 / (2 * math.pi * h * math.sqrt(1 - U**2 / (G * h)))
    f3 = k * quad(lambda x: beam(x) * pv(x), -L / 2, L / 2, limit=200)[0]
    f5 = k * quad(lambda x: x * beam(x) * pv(x), -L / 2, L / 2, limit=200)[0]
    assert f.F3_N == pytest.approx(f3, rel=1e-4)
    assert f.F5_Nm == pytest.approx(f5, rel=1e-3)
    assert f5 != 0.0


def _brute_force_walls(c, h, W, y0, U, n_images=300):
    """Walls' F3 and F2 from explicit image lines of Tuck's open-water
    source line (lateral distances d), summed to n_images wall periods each
    way plus the 1/d^2 tail (midpoint rule)."""
    beta = math.sqrt(1 - U**2 / (G * h))
    x, S, B = c.x_m, c.area_m2, c.beam_m
    slope = np.diff(S) / np.diff(x)
    ds = np.diff(np.concatenate([[0.0], slope, [0.0]]))
    g, w = np.polynomial.legendre.leggauss(6)
    xm, hw = 0.5 * (x[1:] + x[:-1]), 0.5 * np.diff(x)
    xg = (xm[:, None] + hw[:, None] * g).ravel()
    wg = (hw[:, None] * w).ravel()
    bg, sg = np.interp(xg, x, B), np.interp(xg, x, S)
    dX = (xg[:, None] - x[None, :]) / beta
    K = -RHO * U**2 / (2 * math.pi * h * beta)

    def line(d):  # (F3, F2) of one image line at signed lateral offset d (image minus ship)
        p = K * (0.5 * np.log(dX**2 + d**2) @ ds)
        dpdy = K * ((-d / (dX**2 + d**2)) @ ds)  # d/dy of ln|dX + i(y - y_img)| at the ship
        return np.sum(wg * bg * p), -np.sum(wg * sg * dpdy)

    yc = y0  # ship in canal coordinates
    f3 = f2 = 0.0
    for m in range(-n_images, n_images + 1):
        imgs = [2 * W * m + W - yc]  # mirrored family
        if m != 0:
            imgs.append(yc + 2 * W * m)  # direct family
        for yi in imgs:
            a, b = line(yi - yc)
            f3, f2 = f3 + a, f2 + b
    # F3 tail: lines beyond the last period contribute ~ C/d^2, four sequences
    # (both families, both sides); sum_{m>M} (M/m)^2 ~ M^2/(M + 1/2) (midpoint rule)
    M = n_images
    a, _ = line(2 * W * M)
    f3 += 4 * a * M**2 / (M + 0.5)
    return f3, f2


@pytest.mark.parametrize("y0", [0.0, 30.0])
def test_canal_closed_form_equals_brute_force_images(y0):
    c = parabolic(n=41)
    h, W, U = 10.0, 120.0, 2.0
    f = slender_body_forces(c, h, W, y0, U)
    f3w, f2 = _brute_force_walls(c, h, W, y0, U)
    assert f.F3_walls_N == pytest.approx(f3w, rel=1e-6)
    if y0 == 0.0:
        assert abs(f.F2_N) < 1e-10 * abs(f.F3_N)
    else:
        assert f.F2_N == pytest.approx(f2, rel=1e-6)
        assert f.F2_N > 0.0  # drawn to the nearer (port) wall


def test_wide_canal_tends_to_open_water():
    c = parabolic(n=201)
    h = 10.0
    open_f3 = slender_body_forces(c, h).F3_N
    walls = [abs(slender_body_forces(c, h, W).F3_N - open_f3) / abs(open_f3) for W in (200.0, 1e3, 1e4, 1e5)]
    assert walls[0] > 1e-2
    assert all(a > b for a, b in zip(walls, walls[1:], strict=False))
    assert walls[-1] < 1e-6


def test_narrow_canal_tends_to_one_dimensional_return_flow():
    c = parabolic(L=100.0, B=1.0, T=0.5, n=201)
    h = 1.0
    err = []
    for W in (8.0, 4.0, 2.0):
        f3 = slender_body_forces(c, h, W, speed_m_s=1.0).F3_N
        err.append(abs(f3 / one_dimensional_canal_force_n(c, h, W, 1.0) - 1.0))
    assert err[-1] < 1e-3
    assert err[0] > err[1] > err[2]


def test_symmetric_offsets_mirror_the_side_force():
    c = parabolic(skew=0.3, n=161)
    a = slender_body_forces(c, 10.0, 80.0, 15.0, 2.0)
    b = slender_body_forces(c, 10.0, 80.0, -15.0, 2.0)
    assert a.F2_N > 0 and b.F2_N == pytest.approx(-a.F2_N, rel=1e-12)
    assert b.F3_N == pytest.approx(a.F3_N, rel=1e-12) and b.F5_Nm == pytest.approx(a.F5_Nm, rel=1e-12)
    assert abs(slender_body_forces(c, 10.0, 80.0, 0.0, 2.0).F2_N) < 1e-9 * abs(a.F2_N)
    # nearer the wall: more suction and more side force
    n = slender_body_forces(c, 10.0, 80.0, 30.0, 2.0)
    assert n.F2_N > a.F2_N and n.F3_N < a.F3_N


def test_sectional_curves_of_the_wigley_hull():
    L, B, T = 100.0, 10.0, 6.25
    mesh = wigley(L, B, T, 10.0, 80, 16)
    c = sectional_curves(mesh, T, L, 201)
    u = 2 * c.x_m / L
    assert np.allclose(c.area_m2, (2 / 3) * B * T * (1 - u**2), rtol=0, atol=2e-3 * B * T)
    assert np.allclose(c.beam_m, B * (1 - u**2), rtol=0, atol=1e-3 * B)
    assert c.volume_m3 == pytest.approx(4 / 9 * L * B * T, rel=2e-3)
    assert c.if_m4 == pytest.approx(L**3 * B / 30, rel=2e-3)
    r = slender_body_squat(c, 8.0)
    assert r.sinkage_coefficient == pytest.approx(9 / (2 * math.pi), rel=5e-3)


def test_closed_transom_keeps_volume_and_adds_suction():
    x = np.linspace(-50, 50, 401)
    u = 2 * x / 100
    S = 35 * (1 - u**2)
    S = np.where(x < -40, S[np.searchsorted(x, -40)], S)  # a transom at the aft end
    Bm = np.where(x < -40, 10 * (1 - 0.8**2), 10 * (1 - u**2))
    c = SectionalCurves(x, S, Bm, 100.0)
    # the hull's own stations are kept; the closure only adds its wedge behind the transom
    closed = c.closed_transom(1.0)
    assert np.array_equal(closed.x_m[1:], c.x_m) and np.array_equal(closed.area_m2[1:], c.area_m2)
    assert closed.x_m[0] == -51.0 and closed.area_m2[0] == 0.0 and closed.beam_m[0] == 0.0
    assert closed.volume_m3 - c.volume_m3 == pytest.approx(0.5 * c.area_m2[0] * 1.0, rel=1e-12)
    o = slender_body_forces(c, 10.0)
    cl = slender_body_forces(c, 10.0, transom="closed", transom_closure_m=1.0)
    assert cl.F3_N < o.F3_N  # the closing sink's suction near the stern
    with pytest.raises(InputError, match="transom_closure_m"):
        slender_body_forces(c, 10.0, transom="closed")


@pytest.mark.parametrize("kw, field", [
    (dict(speed_m_s=7.0), "speed_m_s"),
    (dict(width_m=20.0, offset_m=6.0), "offset_m"),
    (dict(transom="wake"), "transom"),
    (dict(width_m=-1.0), "width_m"),
])
def test_bad_input_names_the_field(kw, field):
    with pytest.raises(InputError) as e:
        slender_body_forces(parabolic(), 10.0, **kw)
    assert e.value.field == field


def test_curves_validation():
    with pytest.raises(InputError, match="strictly increasing"):
        SectionalCurves(np.array([0.0, 2.0, 1.0]), np.ones(3), np.ones(3), 2.0)
