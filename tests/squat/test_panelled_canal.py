"""Panelled canal (bed, banks and end caps as Morino panels) against the
image Green function: convergence with graded canal panelling in a
confined and an open rectangular canal, truncation, the panel bound, and
polyline sections."""
import numpy as np
import pytest

from solvers.errors import InputError, LimitError
from solvers.hull.analytic import spheroid, wigley
from solvers.hull.mesh import Mesh
from solvers.squat import DoubleBodySolver, RectangularCanal, SectionCanal, make_canal
from solvers.squat.panelled_canal import PanelledCanalSolver

HULL = spheroid(6.0, 2.0, 8, below_waterline=True)


def skewed(mesh: Mesh, lpp_m: float) -> Mesh:
    """Fore-aft asymmetric hull (beam growing forward): a non-zero yaw
    moment F6 off the centre line."""
    v = mesh.vertices.copy()
    v[:, 1] *= 1.0 + 0.5 * v[:, 0] / lpp_m
    return Mesh(v, mesh.faces, "skewed " + mesh.name)


# strongly confined: 12 m Wigley, draft 1 m, canal 6 m x 1.2 m (0.2 m
# under the keel, 1.2 m from the hull side to the near wall at 1 m offset)
CONFINED_HULL = skewed(wigley(12.0, 1.6, 1.0, 1.0, 16, 4, below_waterline=True), 12.0)
CONFINED = RectangularCanal(6.0, 1.2)
CONFINED_OFFSET_M = 1.0


def rel(f, ref):
    return np.abs(f - ref) / np.abs(ref)


@pytest.fixture(scope="module")
def confined():
    ref = DoubleBodySolver(CONFINED_HULL, CONFINED).solve(offset_m=CONFINED_OFFSET_M).forces(1000.0)
    out = {}
    for size, ratio in ((1.2, 2.0), (0.6, 1.0)):
        s = PanelledCanalSolver(CONFINED_HULL, CONFINED, panel_size_m=size, distance_ratio=ratio)
        out[size] = s.n_canal_panels, s.solve(offset_m=CONFINED_OFFSET_M).forces(1000.0)
    return ref, out


def test_confined_canal_converges_to_the_image_solver(confined):
    """Measured (docs/validation/panelled_canal.md): coarse 222 canal
    panels F2 +3.0 %, F3 +1.5 %, F6 +4.0 %; 751 panels +1.1 / +0.4 / +0.8 %."""
    ref, out = confined
    (n_c, coarse), (n_f, fine) = out[1.2], out[0.6]
    assert n_c < n_f <= 1000
    e_c, e_f = rel(coarse, ref), rel(fine, ref)
    assert e_f[2] < 0.01  # sinkage force
    assert e_f[1] < 0.02  # side force toward the near wall
    assert e_f[5] < 0.02  # yaw moment
    assert e_f[4] < 0.01  # trim moment
    for k in (1, 2, 4, 5):  # refining the canal reduces the difference
        assert e_f[k] < 0.6 * e_c[k]
    assert ref[1] > 0 and fine[1] > 0  # drawn to the near (port) wall


@pytest.fixture(scope="module")
def rect_results():
    canal = RectangularCanal(30.0, 12.0)
    img = DoubleBodySolver(HULL, canal)
    pan = PanelledCanalSolver(HULL, canal)
    return {y: (img.solve(offset_m=y).forces(1000.0), pan.solve(offset_m=y).forces(1000.0)) for y in (0.0, 8.0)}


def test_open_canal_agrees_with_the_image_solver(rect_results):
    for _y, (fi, fp) in rect_results.items():
        assert fp[2] == pytest.approx(fi[2], rel=2e-3)  # sinkage force
    fi, fp = rect_results[8.0]
    assert fp[1] == pytest.approx(fi[1], rel=0.015)  # bank suction (default panelling: -0.6 %)
    assert fi[1] > 0 and fp[1] > 0


def test_truncation_converges():
    canal = RectangularCanal(30.0, 12.0)
    f = [PanelledCanalSolver(HULL, canal, truncation_lpp=t).solve(offset_m=8.0).forces(1000.0) for t in (None, 4.5)]
    assert f[1][2] == pytest.approx(f[0][2], rel=1e-3)
    assert f[1][1] == pytest.approx(f[0][1], rel=5e-3)


def test_canal_panel_bound():
    # explicit panelling beyond the bound: refused, naming the canal
    with pytest.raises(LimitError) as e:
        PanelledCanalSolver(CONFINED_HULL, CONFINED, panel_size_m=0.6, distance_ratio=1.0, max_canal_panels=500)
    assert e.value.field == "canal" and isinstance(e.value, InputError)
    # automatic: the grading is coarsened until it fits
    s = PanelledCanalSolver(CONFINED_HULL, CONFINED, panel_size_m=0.6, max_canal_panels=600)
    assert s.n_canal_panels <= 600 and s.distance_ratio_used > 1.0
    # a bound below the coarsest admissible panelling
    with pytest.raises(LimitError):
        PanelledCanalSolver(CONFINED_HULL, CONFINED, max_canal_panels=60)
    # refused before anything is allocated (1e11 base panels)
    with pytest.raises(LimitError):
        PanelledCanalSolver(HULL, RectangularCanal(30.0, 12.0), panel_size_m=1e-4)
    for kw, field in ((dict(truncation_lpp=0.4), "truncation_lpp"), (dict(max_canal_panels=0), "max_canal_panels"),
                      (dict(distance_ratio=-1.0), "distance_ratio")):
        with pytest.raises(InputError) as e:
            PanelledCanalSolver(HULL, RectangularCanal(30.0, 12.0), **kw)
        assert e.value.field == field


def test_sections_symmetric_and_asymmetric():
    trap = SectionCanal([[-25.0, 0.0], [-10.0, -12.0], [10.0, -12.0], [25.0, 0.0]])
    s = PanelledCanalSolver(HULL, trap, panel_size_m=1.5, truncation_lpp=1.5)
    f0 = s.solve(offset_m=0.0).forces(1000.0)
    assert abs(f0[1]) < 1e-6 * abs(f0[2])  # symmetric section, centre track
    asym = SectionCanal([[-25.0, 0.0], [-25.0, -12.0], [10.0, -12.0], [25.0, 0.0]])  # sloped port bank
    f1 = PanelledCanalSolver(HULL, asym, panel_size_m=1.5, truncation_lpp=1.5).solve(offset_m=0.0).forces(1000.0)
    assert f1[1] > 0  # drawn towards the closer (sloped, port) bank
    assert abs(f1[2]) > abs(f0[2]) * 0.9


def test_section_validation():
    for bad in ([[0, 0], [1, -1]], [[0, -1], [5, -2], [10, 0]], [[0, 0], [5, 1], [10, 0]], [[0, 0], [5, 0], [10, 0]]):
        with pytest.raises(InputError) as e:
            make_canal({"points_y_z_m": bad})
        assert e.value.field == "canal.points_y_z_m"
    c = make_canal({"points_y_z_m": [[-20, 0], [-10, -5], [10, -5], [20, 0]]})
    assert c.area_m2 == pytest.approx(150.0)
    assert c.depth_at(0.0) == pytest.approx(5.0) and c.depth_at(-15.0) == pytest.approx(2.5)


def test_image_solver_equals_image_sum():
    """The Green-function solver equals the solver with explicit mirror
    images summed over a disc of radius R (Richardson R -> 2R, the sum
    converging like 1/R)."""
    W, h, y0 = 30.0, 12.0, 8.0
    ref = DoubleBodySolver(HULL, RectangularCanal(W, h)).solve(offset_m=y0).forces(1000.0)
    s = DoubleBodySolver(HULL, None)
    n = s.mesh.normals
    sigma = n[:, 0]
    vals = []
    for R in (200.0, 400.0):
        maps = [[1.0, 0.0, 1.0, 0.0]]
        M, K = int(R // (2 * W)) + 1, int(R // (2 * h)) + 1
        for m in range(-M, M + 1):
            for fy in (0, 1):
                for k in range(-K, K + 1):
                    for fz in (0, 1):
                        sy, ty = (1.0, -2 * W * m) if fy == 0 else (-1.0, W - 2 * y0 + 2 * W * m)
                        sz, tz = (1.0, -2 * h * k) if fz == 0 else (-1.0, -2 * h * k)
                        if np.hypot(ty, tz) <= R and not (fy == 0 and m == 0 and fz == 0 and k == 0):
                            maps.append([sy, ty, sz, tz])
        S, D = s._assemble_part(np.array(maps), 0, 0.0, True)
        phi = np.linalg.solve(D, S @ sigma)
        from solvers.squat.double_body import FlowSolution
        vt = np.array([-1.0, 0, 0]) - (-n[:, 0])[:, None] * n
        vals.append(FlowSolution(s.mesh, 1.0, phi, vt + s.gradient().apply(phi), s._arrays[2]).forces(1000.0))
    rich = 2 * vals[1] - vals[0]
    assert rich[2] == pytest.approx(ref[2], rel=2e-3)
    assert rich[1] == pytest.approx(ref[1], rel=2e-3)
    assert abs(vals[0][2] - ref[2]) > 2 * abs(rich[2] - ref[2])
