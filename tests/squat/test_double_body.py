"""Double-body Morino solver against closed-form potential flows."""
import math

import numpy as np
import pytest

from solvers.hull.analytic import sphere, spheroid
from solvers.squat.double_body import DoubleBodySolver, added_mass


def _spheroid_k1(a, b):
    e = math.sqrt(1 - (b / a) ** 2)
    alpha0 = 2 * (1 - e * e) / e**3 * (0.5 * math.log((1 + e) / (1 - e)) - e)
    return alpha0 / (2 - alpha0)


def _surface_speed_error(mesh, k1, unbounded):
    sol = DoubleBodySolver(mesh, unbounded=unbounded).solve(speed_m_s=2.0)
    n = mesh.normals
    xt = np.array([1.0, 0, 0]) - n[:, [0]] * n  # tangential part of x-hat
    exact = 2.0 * (1 + k1) * np.linalg.norm(xt, axis=1)
    return np.abs(np.linalg.norm(sol.velocity_m_s, axis=1) - exact).max() / (2.0 * (1 + k1))


def test_sphere_double_body_velocity_and_added_mass():
    m = sphere(1.0, 16, below_waterline=True)
    assert _surface_speed_error(m, 0.5, unbounded=False) < 0.01
    ma = added_mass(m, rho_kg_m3=1000.0)
    exact = 0.5 * 2 / 3 * math.pi * 1000.0  # half of the sphere's added mass
    assert ma[0, 0] == pytest.approx(exact, rel=0.01)
    assert ma[1, 1] == pytest.approx(exact, rel=0.01)
    assert abs(ma[0, 1]) < 1e-3 * exact


def test_closed_sphere_unbounded_equals_double_body_half():
    full = added_mass(sphere(1.0, 12), rho_kg_m3=1.0, unbounded=True)[0, 0]
    half = added_mass(sphere(1.0, 12, below_waterline=True), rho_kg_m3=1.0)[0, 0]
    assert full == pytest.approx(2 * half, rel=1e-6)  # images reproduce the mirrored half exactly
    assert full == pytest.approx(2 / 3 * math.pi, rel=0.01)


def test_prolate_spheroid_velocity_and_surge_added_mass():
    a, b = 2.0, 1.0
    k1 = _spheroid_k1(a, b)
    m = spheroid(a, b, 16, below_waterline=True)
    assert _surface_speed_error(m, k1, unbounded=False) < 0.01
    ma = added_mass(m, rho_kg_m3=1.0)[0, 0]
    assert ma == pytest.approx(k1 * 0.5 * 4 / 3 * math.pi * a * b * b, rel=0.01)


def test_unbounded_sphere_has_no_net_force():
    sol = DoubleBodySolver(sphere(1.0, 12), unbounded=True).solve()
    f = sol.forces(1000.0)
    assert np.abs(f).max() < 1e-2 * 0.5 * 1000.0 * math.pi  # d'Alembert, relative to q A


@pytest.mark.parametrize("offset", [30.0, 80.0])
def test_far_wall_cross_approximation_matches_full_blocks(offset):
    """Far walls as log modes by cross approximation plus the evanescent
    modes of the near wall-image columns as a sparse part equal the full
    assembly; at 80 m the nearer wall's image columns come within 5 h of
    part of the hull (the sparse part is not empty), at 30 m they do not."""
    from solvers.hull.analytic import wigley
    from solvers.squat import RectangularCanal
    from solvers.squat.far_walls import LowRankPlusSparse

    m = wigley(100.0, 10.0, 6.25, 10.0, 40, 8, below_waterline=True)
    canal = RectangularCanal(200.0, 8.0)
    full = DoubleBodySolver(m, canal)
    full.use_low_rank = False
    aca = DoubleBodySolver(m, canal)
    assert not aca.walls_are_near(offset)
    sw, dw = aca.wall_matrices(offset)
    # ranks 16 (30 m) and 28-30 (80 m): a bound below the cross approximation's own cap
    # (n // LOW_RANK_FRACTION = 64, above which it gives up)
    assert isinstance(sw, LowRankPlusSparse) and sw.rank <= m.n_panels // 20
    assert (sw.sparse.nnz > 0) == (offset == 80.0)
    sf, df = full.wall_matrices(offset)
    assert np.linalg.norm(sf - sw.dense()) < 1e-7 * np.linalg.norm(sf)
    assert np.linalg.norm(df - dw.dense()) < 1e-7 * np.linalg.norm(df)
    fa, ff = aca.solve(offset_m=offset).forces(1000.0), full.solve(offset_m=offset).forces(1000.0)
    assert fa[1] == pytest.approx(ff[1], rel=1e-6) and fa[2] == pytest.approx(ff[2], rel=1e-8)


@pytest.mark.parametrize("width", [60.0, math.inf])
def test_mirror_rows_and_far_log_modes_equal_the_full_assembly(width):
    """The two assembly shortcuts (starboard rows copied from their port
    mirrors; own-block columns beyond 5 h as the log modes alone, without
    five point images added and subtracted) give the previous path's
    matrices and forces to round-off."""
    from solvers.hull.analytic import wigley
    from solvers.squat import RectangularCanal

    m = wigley(100.0, 10.0, 6.25, 10.0, 16, 4, below_waterline=True)
    canal = RectangularCanal(width, 8.0)  # 5 h = 40 m < Lpp: far columns exist
    full = DoubleBodySolver(m, canal)
    full.use_symmetry = full.use_far_log_modes = False
    fast = DoubleBodySolver(m, canal)
    assert fast.mirror_map is not None and not np.array_equal(fast.mirror_map, np.arange(m.n_panels))
    for a, b in zip(full.own_matrices(), fast.own_matrices(), strict=True):
        assert np.abs(a - b).max() < 1e-13 * np.abs(a).max()
    for y in ([0.0, 12.0] if math.isfinite(width) else [0.0]):
        fa, fb = full.solve(offset_m=y).forces(1000.0), fast.solve(offset_m=y).forces(1000.0)
        assert np.abs(fa - fb).max() < 1e-11 * np.abs(fa).max()
    # an asymmetric (still closed) mesh is detected and assembled in full:
    # one vertex off the centre plane moved aft
    from solvers.hull.mesh import Mesh

    v = m.vertices.copy()
    k = int(np.argmax(np.abs(v[:, 1]) * (v[:, 2] < -1.0)))
    v[k, 0] += 0.3
    lop = Mesh(v, m.faces)
    assert DoubleBodySolver(lop, canal).mirror_map is None


@pytest.mark.parametrize("width", [200.0, 40.0, 22.0])
def test_own_block_with_wall_periods_in_low_rank_equals_the_full_assembly(width):
    """The own block of a finite canal assembled as for an infinitely wide
    one plus the wall-period columns (m != 0) of the direct family by cross
    approximation equals the full assembly. At 22 m the period columns come
    within 5 h of the hull, where their evanescent modes make the part too
    rough for a low rank: the split is not tried and the own block is
    assembled in full."""
    from solvers.hull.analytic import wigley
    from solvers.squat import RectangularCanal
    from solvers.squat.far_walls import periodic_wall_low_rank

    m = wigley(100.0, 10.0, 6.25, 10.0, 40, 8, below_waterline=True)
    canal = RectangularCanal(width, 8.0)
    full = DoubleBodySolver(m, canal)
    full.use_low_rank = False
    split = DoubleBodySolver(m, canal)
    P, tri, C, N, A, SZ = split._arrays
    low = periodic_wall_low_rank(C, N, A, 8.0, width, 1e-9, m.n_panels // 10)
    assert (low is None) == (width == 22.0)
    for a, b in zip(full.own_matrices(), split.own_matrices(), strict=True):
        assert np.abs(a - b).max() < 1e-9 * np.abs(a).max()
    fa, fb = full.solve(offset_m=0.0).forces(1000.0), split.solve(offset_m=0.0).forces(1000.0)
    assert np.abs(fa - fb).max() < 1e-8 * np.abs(fa).max()


@pytest.mark.parametrize("width, depth, offset", [(200.0, 8.0, 80.0), (12.0, 30.0, 0.5), (30.0, 40.0, 3.0)])
def test_near_wall_pairs_equal_the_brute_force_pattern(width, depth, offset):
    """The sparse pattern of pairs with a wall-image column within 5 h, found
    from the panels sorted by y, equals the all-pairs check; the narrow deep
    canals put several wall periods inside the 5 h window (a panel then
    falls in more than one window)."""
    from solvers.hull.analytic import wigley
    from solvers.squat.far_walls import _near_pairs
    from solvers.squat.green import wall_column_near

    m = wigley(100.0, 10.0, 6.25, 10.0, 20, 6, below_waterline=True)
    C = np.ascontiguousarray(m.centers)
    indptr, cols = _near_pairs(C, depth, width, offset)
    for i in range(len(C)):
        brute = [j for j in range(len(C))
                 if wall_column_near(C[i, 0] - C[j, 0], C[i, 1] + C[j, 1] + 2.0 * offset - width, depth, width)]
        assert list(cols[indptr[i]:indptr[i + 1]]) == brute
