"""Surface gradients of panel values: the least-squares fit on a row of slivers, the edge gradient."""
import numpy as np

from solvers.hull.mesh import Mesh
from solvers.squat.double_body import EdgeGradient, SurfaceGradient


def plate(x_edges, y_edges, z=-1.0):
    """A flat grid of quads in the plane z (normals -z, counter-clockwise seen from below)."""
    X, Y = np.meshgrid(x_edges, y_edges, indexing="ij")
    V = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, z)])
    ny = len(y_edges)
    F = []
    for i in range(len(x_edges) - 1):
        for j in range(ny - 1):
            a, b = i * ny + j, (i + 1) * ny + j
            F.append([a, a + 1, b + 1, b])
    m = Mesh(V, np.array(F), "plate")
    assert np.allclose(m.normals, [0.0, 0.0, -1.0])
    return m


def test_least_squares_gradient_on_a_row_of_slivers_is_exact_for_a_linear_field():
    """A column of sliver panels (0.01 wide beside 3 m wide neighbours, 0.2 m
    tall): the ten nearest centroids of a sliver are its own column, on a
    line, so the x-derivative is not in them. The fit then takes every
    candidate in the normal cone (the neighbouring columns too)."""
    m = plate(np.array([0.0, 3.0, 6.0, 6.01, 9.0, 12.0]), np.linspace(0.0, 4.0, 21))
    a = np.array([0.3, -0.7, 0.0])
    g = SurfaceGradient(m, mirror_z=False).apply(m.centers @ a)
    sliver = np.abs(m.centers[:, 0] - 6.005) < 1e-9
    assert sliver.sum() == 20
    assert np.abs(g[sliver] - a).max() < 1e-8
    assert np.abs(g - a).max() < 1e-8


def test_edge_gradient_is_exact_for_a_linear_field_on_a_uniform_grid_inside():
    m = plate(np.linspace(0.0, 5.0, 11), np.linspace(0.0, 2.0, 5))
    a = np.array([0.3, -0.7, 0.0])
    g = EdgeGradient(m).apply(m.centers @ a)
    c = m.centers
    inner = (c[:, 0] > 0.5) & (c[:, 0] < 4.5) & (c[:, 1] > 0.5) & (c[:, 1] < 1.5)
    assert inner.sum() == 8 * 2
    assert np.abs(g[inner] - a).max() < 1e-12
    assert np.abs(g[:, 2]).max() < 1e-12  # tangential: no normal part
