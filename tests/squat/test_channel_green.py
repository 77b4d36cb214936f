"""Rectangular-canal Green function: branch consistency, wall and bed
conditions, and the brute-force image sum (extrapolated) it must equal."""
import math

import numpy as np
import pytest

from solvers.squat.green import _p_images, _q_modal, regularisation_constant, total_green


@pytest.mark.parametrize("rho_over_h", [0.7, 1.0, 1.6, 3.0])
def test_images_with_tail_equal_modal_form(rho_over_h):
    h = 3.0
    c = regularisation_constant(h)
    for z, zp in [(-0.5, -2.0), (-2.9, -0.1), (-1.5, -1.5)]:
        rho = rho_over_h * h
        a = _p_images(rho, z, zp, h, 0) - c
        b = -2 / h * math.log(rho) + _q_modal(rho, z, zp, h)
        assert a == pytest.approx(b, abs=1e-7)


@pytest.mark.parametrize("depth, width", [(3.0, 10.0), (3.0, math.inf), (math.inf, 10.0)])
def test_neumann_on_bed_surface_and_walls(depth, width):
    y0 = 2.0
    c = np.array([0.3, 0.5, -1.0])

    def grad(x, axis, d=1e-5):
        e = np.zeros(3)
        e[axis] = d
        return (total_green(x + e, c, depth, width, y0) - total_green(x - e, c, depth, width, y0)) / (2 * d)

    pts_z = [np.array([1.0, 1.0, 0.0]), np.array([20.0, 1.0, 0.0])]
    if math.isfinite(depth):
        pts_z += [np.array([4.0, -2.0, -depth]), np.array([0.5, 0.3, -depth])]
    for x in pts_z:
        assert abs(grad(x, 2)) < 1e-7
    if math.isfinite(width):
        for x in [np.array([1.0, width / 2 - y0, -1.0]), np.array([0.2, -width / 2 - y0, -2.0])]:
            assert abs(grad(x, 1)) < 1e-7


def test_quadrupole_equals_extrapolated_image_sum():
    h, W, y0 = 3.0, 10.0, 2.0
    cs = [np.array([0.3, 0.5, -1.0]), np.array([0.8, 0.2, -1.5]), np.array([1.5, -0.5, -0.7])]
    w = [1, -2, 1]  # zero net source and dipole: the image sum converges (like 1/N)
    x = np.array([2.0, 1.2, -1.8])

    def brute(c, M, K):
        yc = c[1] + y0
        m = np.arange(-M, M + 1)
        k = np.arange(-K, K + 1)
        ys = np.concatenate([yc + 2 * W * m, W - yc + 2 * W * m]) - y0
        zs = np.concatenate([c[2] + 2 * h * k, -c[2] + 2 * h * k])
        Y, Z = np.meshgrid(ys, zs, indexing="ij")
        return np.sum(1 / np.sqrt((x[0] - c[0]) ** 2 + (x[1] - Y) ** 2 + (x[2] - Z) ** 2))

    ours = sum(wi * total_green(x, ci, h, W, y0) for wi, ci in zip(w, cs, strict=True))
    b1 = sum(wi * brute(ci, 30, 300) for wi, ci in zip(w, cs, strict=True))
    b2 = sum(wi * brute(ci, 60, 600) for wi, ci in zip(w, cs, strict=True))
    richardson = 2 * b2 - b1
    assert abs(b2 - ours) > 5 * abs(richardson - ours)  # the truncated sum is visibly worse
    assert ours == pytest.approx(richardson, abs=2e-5)


def test_closed_form_far_remainders_match_the_general_one():
    from solvers.squat.green import green_params, own_family_far, remainder_w, wall_family_far

    n = np.array([0.3, -0.5, 0.81])
    n /= np.linalg.norm(n)
    for depth, width in [(19.65, 600.0), (19.65, math.inf)]:
        kind, h, W, ch, cw = green_params(depth, width)
        for x, c in [(np.array([150.0, 20, -5]), np.array([-10.0, -3, -12])),
                     (np.array([-120.0, 5, -1]), np.array([10.0, -20, -16]))]:
            v, d, ok = own_family_far(x, c, n, kind, h, W)
            def r(cc, x=x, kind=kind, h=h, W=W, ch=ch, cw=cw):
                return remainder_w(x, cc, kind, h, W, 0.0, ch, cw, 1, True)
            assert ok and v == pytest.approx(r(c), abs=1e-12)
            assert d == pytest.approx((r(c + 1e-4 * n) - r(c - 1e-4 * n)) / 2e-4, rel=1e-6)
    kind, h, W, ch, cw = green_params(19.65, 600.0)
    x, c, y0 = np.array([40.0, 20, -5]), np.array([-10.0, -3, -12]), 150.0
    v, d, ok = wall_family_far(x, c, n, h, W, y0)
    def r(cc):
        return remainder_w(x, cc, kind, h, W, y0, ch, cw, 2, False)
    assert ok and v == pytest.approx(r(c), abs=1e-12)
    assert d == pytest.approx((r(c + 1e-4 * n) - r(c - 1e-4 * n)) / 2e-4, rel=1e-6)


@pytest.mark.parametrize("width", [60.0, math.inf])
def test_tabulated_column_equals_direct_evaluation(width):
    from solvers.hull.analytic import wigley
    from solvers.squat import DoubleBodySolver, RectangularCanal

    m = wigley(100.0, 10.0, 6.25, 10.0, 16, 4, below_waterline=True)
    canal = RectangularCanal(width, 8.0)
    direct = DoubleBodySolver(m, canal)
    direct.use_table = False
    tab = DoubleBodySolver(m, canal)
    (sa, da), (sb, db) = direct.own_matrices(), tab.own_matrices()
    assert np.abs(sa - sb).max() < 1e-4 * np.abs(sa).max()
    assert np.abs(da - db).max() < 1e-4 * np.abs(da).max()
    fa, fb = direct.solve(offset_m=5.0).forces(1000.0), tab.solve(offset_m=5.0).forces(1000.0)
    assert fb[2] == pytest.approx(fa[2], rel=1e-4)
