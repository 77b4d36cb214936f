"""GZ of a box barge: wall-sided formula (exact before deck-edge immersion)
and an independent 2-D section computation beyond it."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from solvers.errors import InputError
from solvers.hull.stability import gz_area_m_rad, gz_curve

from .conftest import make_box, triangulated

L, B, D, T, KG = 20.0, 6.0, 4.0, 2.0, 2.5
BM = B**2 / (12 * T)
GM = T / 2 + BM - KG


def wall_sided(phi):
    return np.sin(phi) * (GM + BM / 2 * np.tan(phi) ** 2)


def section_gz(phi):
    """GZ of the rectangular section by clipping the rotated rectangle
    (independent of the mesh code): area B*T, lever y_G - y_B."""
    rect = np.array([[-B / 2, 0.0], [B / 2, 0.0], [B / 2, D], [-B / 2, D]])
    c, s = math.cos(phi), math.sin(phi)
    rot = np.array([[c, -s], [s, c]])
    pts = (rect - [0.0, KG]) @ rot.T  # about G, G at the origin; heel to starboard (y<0 down)

    def below(h):
        poly = []
        for a, b in zip(pts, np.roll(pts, -1, axis=0), strict=True):
            ina, inb = a[1] < h, b[1] < h
            if ina:
                poly.append(a)
            if ina != inb:
                t = (h - a[1]) / (b[1] - a[1])
                poly.append(a + t * (b - a))
        return np.array(poly)

    def area_centroid(p):
        x, y = p[:, 0], p[:, 1]
        cr = x * np.roll(y, -1) - np.roll(x, -1) * y
        a = cr.sum() / 2
        if a <= 0:
            return 0.0, np.zeros(2)
        return a, np.array([((x + np.roll(x, -1)) * cr).sum(), ((y + np.roll(y, -1)) * cr).sum()]) / (6 * a)

    h = brentq(lambda h: area_centroid(below(h))[0] - B * T if len(below(h)) > 2 else -B * T,
               pts[:, 1].min() + 1e-9, pts[:, 1].max())
    return -area_centroid(below(h))[1][0]  # y_G (= 0) - y_B


@pytest.mark.parametrize("mesh", [make_box(L, B, D), triangulated(make_box(L, B, D))], ids=["quads", "tris"])
def test_box_gz_wall_sided_then_exact_section(mesh):
    phi_deck = math.atan((D - T) / (B / 2))
    heel = np.radians(np.arange(0.0, 181.0, 7.5))
    c = gz_curve(mesh, KG, heel, draft_m=T)
    assert c.gm_m == pytest.approx(GM)
    wall = heel < phi_deck
    assert np.allclose(c.gz_m[wall], wall_sided(heel[wall]), atol=1e-10)
    ref = np.array([section_gz(p) for p in heel])
    assert np.allclose(c.gz_m, ref, atol=1e-8)
    assert np.allclose(c.trim_rad, 0.0, atol=1e-9)  # fore-aft symmetric: no trim
    assert c.gz_m[heel == np.radians(90.0)] == pytest.approx(-(KG - D / 2))
    # the vanishing angle: where the independent section lever is zero
    v_ref = brentq(section_gz, math.radians(40), math.radians(89))
    assert c.vanishing_angle_rad == pytest.approx(v_ref, abs=1e-6)


def test_dynamic_stability_area_matches_closed_form():
    phi1 = math.radians(30.0)  # before deck immersion (33.7 deg)
    exact = GM * (1 - math.cos(phi1)) + BM / 2 * (1 / math.cos(phi1) + math.cos(phi1) - 2)
    box = make_box(L, B, D)
    assert gz_area_m_rad(box, KG, 0.0, phi1, draft_m=T) == pytest.approx(exact, rel=1e-9)
    c = gz_curve(box, KG, np.radians(np.arange(0, 31, 2.5)), draft_m=T)
    assert c.area_m_rad(0.0, phi1) == pytest.approx(exact, rel=2e-3)


def test_free_trim_found_for_an_unsymmetric_hull():
    # a box with an LCG off the LCB: free trim must move B under G
    box = make_box(L, B, D)
    c = gz_curve(box, KG, [0.0, 0.3], draft_m=T, lcg_m=0.5)
    # box trimmed by the head at midship draught T: LCB = L^2 tan t / (12 T),
    # VCB = T/2 + L^2 tan^2 t / (24 T); B lies on the normal to the waterplane
    # through G: LCB - LCG = (KG - VCB) tan t
    def f(u):
        return L**2 * u / (12 * T) - 0.5 - (KG - T / 2 - L**2 * u**2 / (24 * T)) * u
    assert math.tan(c.trim_rad[0]) == pytest.approx(brentq(f, 0.0, 0.1), rel=1e-6)
    assert c.trim_rad[0] > 0  # G forward of the upright LCB: by the head
    fixed = gz_curve(box, KG, [0.0, 0.3], draft_m=T, lcg_m=0.5, free_trim=False)
    assert np.allclose(fixed.trim_rad, 0.0)


def test_inputs_checked():
    box = make_box(L, B, D)
    with pytest.raises(InputError):
        gz_curve(box, KG, [0.2, 0.1], draft_m=T)
    with pytest.raises(InputError):
        gz_curve(box, KG, [0.1], draft_m=T, displacement_m3=100.0)
    with pytest.raises(InputError):
        gz_curve(box, KG, [0.1])
