"""Hydrostatics against closed forms: box barge (exact) and Wigley hull (converging)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.analytic import wigley
from solvers.hull.clip import clip_below
from solvers.hull.hydrostatics import draft_for_displacement, hydrostatics

from .conftest import make_box, triangulated

L, B, D = 10.0, 4.0, 3.0


@pytest.mark.parametrize("tri", [False, True])
def test_box_barge_upright_exact(tri):
    box = make_box(L, B, D)
    box = triangulated(box) if tri else box
    T, kg = 1.2, 1.5
    h = hydrostatics(box, T, kg_m=kg)
    assert h.displacement_m3 == pytest.approx(L * B * T)
    assert h.lcb_m == pytest.approx(0.0, abs=1e-12) and h.tcb_m == pytest.approx(0.0, abs=1e-12)
    assert h.vcb_m == pytest.approx(T / 2)
    assert h.waterplane_area_m2 == pytest.approx(L * B)
    assert h.lcf_m == pytest.approx(0.0, abs=1e-12) and h.sf_m3 == pytest.approx(0.0, abs=1e-9)
    assert h.if_m4 == pytest.approx(B * L**3 / 12)
    assert h.it_m4 == pytest.approx(L * B**3 / 12)
    assert h.bm_m == pytest.approx(B**2 / (12 * T))
    assert h.km_m == pytest.approx(T / 2 + B**2 / (12 * T))
    assert h.gm_m == pytest.approx(T / 2 + B**2 / (12 * T) - kg)
    assert h.wetted_area_m2 == pytest.approx(L * B + 2 * (L + B) * T)
    assert h.lwl_m == pytest.approx(L) and h.bwl_m == pytest.approx(B)


def test_box_off_centre_moments_about_midship():
    box = make_box(L, B, D, x0=2.0)  # x from 2 to 12
    h = hydrostatics(box, 1.0)
    assert h.lcf_m == pytest.approx(7.0) and h.lcb_m == pytest.approx(7.0)
    assert h.sf_m3 == pytest.approx(L * B * 7.0)
    assert h.if_m4 == pytest.approx(B * (12**3 - 2**3) / 3)
    assert h.il_m4 == pytest.approx(B * L**3 / 12)


def test_box_trimmed_by_the_head_and_heeled():
    box = make_box(L, B, D)
    T, t = 1.0, 0.05  # ends stay immersed and dry: 5 tan t < 1
    h = hydrostatics(box, T, trim_rad=t)
    assert h.displacement_m3 == pytest.approx(L * B * T)
    # trapezoid profile: centroid L^2 tan t / (12 T) forward of midship
    assert h.lcb_m == pytest.approx(L**2 * math.tan(t) / (12 * T), rel=1e-9)
    phi = 0.2  # wall-sided, no deck or bilge emergence: B moves to starboard
    h = hydrostatics(box, T, heel_rad=phi)
    assert h.displacement_m3 == pytest.approx(L * B * T)
    assert h.tcb_m == pytest.approx(-B**2 * math.tan(phi) / (12 * T), rel=1e-9)
    assert h.waterplane_area_m2 == pytest.approx(L * B / math.cos(phi))


def test_wigley_closed_form_converges():
    Lw, Bw, Tw = 100.0, 10.0, 6.25
    exact = {
        "displacement_m3": 4 / 9 * Lw * Bw * Tw,
        "waterplane_area_m2": 2 / 3 * Lw * Bw,
        "if_m4": Bw * Lw**3 / 30,
        "it_m4": 4 * Bw**3 * Lw / 105,
        "vcb_m": 5 / 8 * Tw,  # centroid of (1 - zeta^2) lies 3/8 T below the waterline
    }
    errs = []
    for n in (12, 24):
        h = hydrostatics(wigley(Lw, Bw, Tw, 1.5 * Tw, nx=2 * n, nz=n // 2), Tw)
        errs.append({k: abs(getattr(h, k) / v - 1) for k, v in exact.items()})
    for k in exact:
        assert errs[1][k] < 0.01, k
        assert errs[1][k] < 0.35 * errs[0][k] + 1e-12, k  # second order in the panel size


def test_draft_for_displacement_inverts_hydrostatics():
    box = make_box(L, B, D)
    assert draft_for_displacement(box, 50.0) == pytest.approx(50.0 / (L * B), rel=1e-9)
    assert draft_for_displacement(box, 50.0, heel_rad=0.1) == pytest.approx(50.0 / (L * B), rel=1e-7)
    with pytest.raises(InputError):
        draft_for_displacement(box, 1e6)


def test_bad_draft_refused():
    with pytest.raises(InputError) as e:
        hydrostatics(make_box(), -1.0)
    assert e.value.field == "draft_m"
    with pytest.raises(InputError):
        hydrostatics(make_box(), float("nan"))
    with pytest.raises(InputError, match="submerged"):
        hydrostatics(make_box(), 3.5)


def test_clip_returns_closed_cut_polygon():
    cut = clip_below(triangulated(make_box(L, B, D)), (0, 0, 1), 1.0)
    polys = cut.polygons()
    assert len(polys) == 1
    p = polys[0]
    assert np.allclose(p[:, 2], 1.0)
    # counter-clockwise seen from above (+z): positive shoelace area
    area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
    assert area == pytest.approx(L * B)
    # arbitrary plane: a diagonal cut of the box keeps half of it by symmetry
    n = np.array([1.0, 1.0, 1.0]) / math.sqrt(3)
    half = clip_below(make_box(L, B, D), n, float(n @ np.array([0, 0, D / 2])))
    vol = half.mesh.volume  # open mesh: add the lid by the divergence theorem (lid has n . x = offset)
    lid = 0.0
    for poly in half.polygons():
        cen = poly.mean(axis=0)
        for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
            lid += np.dot(np.cross(a - cen, b - cen) / 2, cen) / 3
    assert vol + lid == pytest.approx(L * B * D / 2, rel=1e-9)
