"""Constant-strength flat source and doublet panels: influence kernels.

For a flat panel P with unit normal n (into the fluid) and a field point x:

* source integral   ``S(x) = int_P 1/|x - y| dS_y``
* doublet integral  ``D(x) = int_P d/dn_y (1/|x - y|) dS_y
  = int_P (x - y).n / |x - y|^3 dS_y`` (the solid angle subtended by P,
  positive on the side n points to).

Both without the 1/(4 pi): the assembly divides once. Near a panel (within
``far_ratio`` panel sizes) the integrals are exact for the plane polygon:
the doublet is the Van Oosterom-Strackee solid angle of the panel's two
triangles, the source the edge-logarithm formula (Newman 1986)
``S = sum_e d_e ln((r_a + r_b + l_e)/(r_a + r_b - l_e)) - h Omega`` on the
panel projected to its mean plane. Farther away the point (monopole and
dipole) forms are used; their relative error is below (size/(2 r))^2 / 3.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

MID_RATIO = 2.0  # between MID_RATIO and far_ratio panel sizes: 2 x 2 Gauss points

_G0 = 0.5 - 0.5 / math.sqrt(3.0)
_G1 = 0.5 + 0.5 / math.sqrt(3.0)


@njit(cache=True, nogil=True, inline="always")
def bilinear_gauss_node(p, u, v):
    """Point (x, y, z) at (u, v) of the bilinear panel with corners p (4, 3)
    and its 2 x 2 Gauss weight 0.25 |dX/du x dX/dv|."""
    gx = (1 - u) * (1 - v) * p[0, 0] + u * (1 - v) * p[1, 0] + u * v * p[2, 0] + (1 - u) * v * p[3, 0]
    gy = (1 - u) * (1 - v) * p[0, 1] + u * (1 - v) * p[1, 1] + u * v * p[2, 1] + (1 - u) * v * p[3, 1]
    gz = (1 - u) * (1 - v) * p[0, 2] + u * (1 - v) * p[1, 2] + u * v * p[2, 2] + (1 - u) * v * p[3, 2]
    pux = (1 - v) * (p[1, 0] - p[0, 0]) + v * (p[2, 0] - p[3, 0])
    puy = (1 - v) * (p[1, 1] - p[0, 1]) + v * (p[2, 1] - p[3, 1])
    puz = (1 - v) * (p[1, 2] - p[0, 2]) + v * (p[2, 2] - p[3, 2])
    pvx = (1 - u) * (p[3, 0] - p[0, 0]) + u * (p[2, 0] - p[1, 0])
    pvy = (1 - u) * (p[3, 1] - p[0, 1]) + u * (p[2, 1] - p[1, 1])
    pvz = (1 - u) * (p[3, 2] - p[0, 2]) + u * (p[2, 2] - p[1, 2])
    jx = puy * pvz - puz * pvy
    jy = puz * pvx - pux * pvz
    jz = pux * pvy - puy * pvx
    return gx, gy, gz, 0.25 * math.sqrt(jx * jx + jy * jy + jz * jz)


@njit(cache=True)
def _gauss_sd(x, p, n, area):
    """(S, D) by 2 x 2 Gauss points on the bilinear panel (weights scaled to
    the plane area); relative error ~ (size / r)^4 / 100 at r > 2 sizes."""
    s = 0.0
    d = 0.0
    wsum = 0.0
    for iu in range(2):
        u = _G0 if iu == 0 else _G1
        for iv in range(2):
            v = _G0 if iv == 0 else _G1
            gx, gy, gz, w = bilinear_gauss_node(p, u, v)
            ex = x[0] - gx
            ey = x[1] - gy
            ez = x[2] - gz
            r2 = ex * ex + ey * ey + ez * ez
            r = math.sqrt(r2)
            s += w / r
            d += w * (ex * n[0] + ey * n[1] + ez * n[2]) / (r2 * r)
            wsum += w
    f = area / wsum if wsum > 0 else 0.0
    return s * f, d * f


@njit(cache=True, nogil=True)
def gauss_nodes(P, N, A):
    """(n, 4, 4): the 2 x 2 Gauss points of each bilinear panel (x, y, z)
    and their weights scaled so that they sum to the plane area, in the
    order of :func:`_gauss_sd`, for assembly loops (:func:`gauss_sd_nodes`)."""
    n = P.shape[0]
    out = np.empty((n, 4, 4))
    for j in range(n):
        p = P[j]
        wsum = 0.0
        for q in range(4):  # (u, v) in the order of _gauss_sd: (G0, G0), (G0, G1), (G1, G0), (G1, G1)
            out[j, q, 0], out[j, q, 1], out[j, q, 2], out[j, q, 3] = bilinear_gauss_node(
                p, _G0 if q < 2 else _G1, _G0 if q % 2 == 0 else _G1)
            wsum += out[j, q, 3]
        f = A[j] / wsum if wsum > 0 else 0.0
        for q in range(4):
            out[j, q, 3] *= f
    return out


@njit(cache=True, nogil=True, inline="always")
def gauss_sd_nodes(x0, x1, x2, GQ, j, n0, n1, n2):
    """(S, D) of panel j (unit normal n) at field point x from its
    precomputed Gauss nodes ``GQ`` (:func:`gauss_nodes`): :func:`_gauss_sd`
    with the area scaling folded into the weights (same to round-off)."""
    s = 0.0
    d = 0.0
    for q in range(4):
        ex = x0 - GQ[j, q, 0]
        ey = x1 - GQ[j, q, 1]
        ez = x2 - GQ[j, q, 2]
        r2 = ex * ex + ey * ey + ez * ez
        r = math.sqrt(r2)
        s += GQ[j, q, 3] / r
        d += GQ[j, q, 3] * (ex * n0 + ey * n1 + ez * n2) / (r2 * r)
    return s, d


@njit(cache=True)
def _tri_solid_angle(x, a, b, c):
    """Van Oosterom-Strackee signed solid angle of triangle (a, b, c) seen
    from x; negative when x is on the side of (b - a) x (c - a)."""
    r1x, r1y, r1z = a[0] - x[0], a[1] - x[1], a[2] - x[2]
    r2x, r2y, r2z = b[0] - x[0], b[1] - x[1], b[2] - x[2]
    r3x, r3y, r3z = c[0] - x[0], c[1] - x[1], c[2] - x[2]
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    n3 = math.sqrt(r3x * r3x + r3y * r3y + r3z * r3z)
    cx = r2y * r3z - r2z * r3y
    cy = r2z * r3x - r2x * r3z
    cz = r2x * r3y - r2y * r3x
    num = r1x * cx + r1y * cy + r1z * cz
    den = (
        n1 * n2 * n3
        + (r1x * r2x + r1y * r2y + r1z * r2z) * n3
        + (r1x * r3x + r1y * r3y + r1z * r3z) * n2
        + (r2x * r3x + r2y * r3y + r2z * r3z) * n1
    )
    if num == 0.0 and den <= 0.0:
        return 0.0
    return 2.0 * math.atan2(num, den)


@njit(cache=True)
def panel_sd(x, p, is_tri, c, n, area, size, far_ratio):
    """(S, D) of one panel at field point x (see module docstring).

    p: (4, 3) corners counter-clockwise seen from the fluid; c centroid,
    n unit normal, area m^2, size m."""
    return panel_sd_q(x, p, is_tri, c, n, area, size, far_ratio, np.empty((4, 3)))


@njit(cache=True)
def panel_sd_q(x, p, is_tri, c, n, area, size, far_ratio, q):
    """:func:`panel_sd` with caller-provided (4, 3) scratch ``q`` (no
    allocation in assembly loops)."""
    dx = x[0] - c[0]
    dy = x[1] - c[1]
    dz = x[2] - c[2]
    r2 = dx * dx + dy * dy + dz * dz
    if r2 > (far_ratio * size) ** 2:
        r = math.sqrt(r2)
        return area / r, area * (dx * n[0] + dy * n[1] + dz * n[2]) / (r2 * r)
    if r2 > (MID_RATIO * size) ** 2:
        return _gauss_sd(x, p, n, area)
    # the panel projected on its mean plane (through c, normal n): the
    # integrals then do not depend on which diagonal splits a warped quad
    h = dx * n[0] + dy * n[1] + dz * n[2]
    for k in range(4):
        t = (p[k, 0] - c[0]) * n[0] + (p[k, 1] - c[1]) * n[1] + (p[k, 2] - c[2]) * n[2]
        for m in range(3):
            q[k, m] = p[k, m] - t * n[m]
    # doublet: solid angle (minus sign: see _tri_solid_angle)
    om = _tri_solid_angle(x, q[0], q[1], q[2])
    if not is_tri:
        om += _tri_solid_angle(x, q[0], q[2], q[3])
    d = -om
    nv = 3 if is_tri else 4
    s = 0.0
    for k in range(nv):
        k1 = (k + 1) % nv
        ex = q[k1, 0] - q[k, 0]
        ey = q[k1, 1] - q[k, 1]
        ez = q[k1, 2] - q[k, 2]
        edge_len = math.sqrt(ex * ex + ey * ey + ez * ez)
        if edge_len <= 0.0:
            continue
        # outward in-plane edge normal m = t x n
        mx = (ey * n[2] - ez * n[1]) / edge_len
        my = (ez * n[0] - ex * n[2]) / edge_len
        mz = (ex * n[1] - ey * n[0]) / edge_len
        dd = mx * (q[k, 0] - x[0]) + my * (q[k, 1] - x[1]) + mz * (q[k, 2] - x[2])
        ra = math.sqrt((x[0] - q[k, 0]) ** 2 + (x[1] - q[k, 1]) ** 2 + (x[2] - q[k, 2]) ** 2)
        rb = math.sqrt((x[0] - q[k1, 0]) ** 2 + (x[1] - q[k1, 1]) ** 2 + (x[2] - q[k1, 2]) ** 2)
        den = ra + rb - edge_len
        if den > 1e-13 * edge_len:
            s += dd * math.log((ra + rb + edge_len) / den)
    s -= h * d
    return s, d


def panel_centers(mesh) -> np.ndarray:
    """Panel centroids that do not depend on the vertex order: the mean of
    the area centroids of the two diagonal splits of each quad (a warped
    quad's split changes with orientation, and mirrored meshes reverse it)."""
    c = mesh.vertices[mesh.faces]

    def split(a, b, cc, d):
        t1 = 0.5 * np.linalg.norm(np.cross(b - a, cc - a), axis=1)
        t2 = 0.5 * np.linalg.norm(np.cross(cc - a, d - a), axis=1)
        g = ((a + b + cc) * t1[:, None] + (a + cc + d) * t2[:, None]) / 3.0
        tot = t1 + t2
        return np.where((tot > 0)[:, None], g / np.where(tot > 0, tot, 1.0)[:, None], c.mean(axis=1))

    g1 = split(c[:, 0], c[:, 1], c[:, 2], c[:, 3])
    g2 = split(c[:, 1], c[:, 2], c[:, 3], c[:, 0])
    return np.where(mesh.is_triangle[:, None], g1, 0.5 * (g1 + g2))


def panel_arrays(mesh):
    """Contiguous arrays the kernels take: corners (n,4,3), triangle flags,
    centroids (order-independent), normals, areas, sizes."""
    ctr = panel_centers(mesh)
    size = 2.0 * np.linalg.norm(mesh.vertices[mesh.faces] - ctr[:, None, :], axis=2).max(axis=1)
    return (
        np.ascontiguousarray(mesh.vertices[mesh.faces]),
        np.ascontiguousarray(mesh.is_triangle),
        np.ascontiguousarray(ctr),
        np.ascontiguousarray(mesh.normals),
        np.ascontiguousarray(mesh.areas),
        np.ascontiguousarray(size),
    )
