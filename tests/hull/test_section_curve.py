"""Station sections of the panelling (one numba pass) against the array
code they replace (kept here as the reference), to the last bit."""
from __future__ import annotations

import numpy as np
import pytest

from solvers.hull.analytic import wigley
from solvers.hull.clip import chain_segments, clip_below
from solvers.hull.mesh import Mesh
from solvers.hull.panelling import (
    CORNER_ANGLE_RAD,
    _faces_spanning,
    _interp1,
    _resample,
    _resample_arrays,
    _resample_nb,
    _section_curve,
)

from .conftest import make_box


def _section_curve_by_arrays(sub: Mesh, xi: float, tol: float):
    """The section as the panelling computes it, by array code (clip, chain,
    join by (reaches the waterline, first z)). The end-to-start linking of
    chains meeting on the centreplane (_follow_ends, tested on its own in
    test_wetted_closure.py) is not repeated here: no section of these hulls
    has such a pinch."""
    cut = clip_below(sub, (1.0, 0.0, 0.0), xi)
    if len(cut.segments) == 0:
        return None, 0.0
    opens, lost = [], 0.0
    for ch in chain_segments(cut.segments, cut.mesh.vertices):
        if len(ch) < 2:
            continue
        ends_off = not np.any((np.abs(ch[[0, -1], 1]) <= tol) | (np.abs(ch[[0, -1], 2]) <= tol))
        if len(ch) > 2 and ends_off:
            y, z = ch[:, 1], ch[:, 2]
            lost += 0.5 * abs(float(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z)))
            continue
        opens.append(ch[:, 1:])
    if not opens:
        return None, lost
    opens.sort(key=lambda c: (bool(abs(c[-1, 1]) <= tol), c[0, 1]))  # stable, as the numba insertion
    yz = np.vstack(opens)
    yz[np.abs(yz[:, 0]) < tol, 0] = 0.0
    keep = np.ones(len(yz), bool)
    keep[1:] = np.linalg.norm(np.diff(yz, axis=0), axis=1) > tol
    yz = yz[keep]
    if len(yz) < 2:
        return None, lost
    return (yz, np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(yz, axis=0), axis=1))])), lost


def _port_half_below(hull: Mesh, draft: float) -> Mesh:
    wet = clip_below(hull.translated(dz=-draft), (0.0, 0.0, 1.0), 0.0).mesh
    return clip_below(wet, (0.0, -1.0, 0.0), 0.0).mesh


def _hulls():
    box = make_box(20.0, 6.0, 4.0)
    fin = make_box(4.0, 0.4, 0.5, x0=-4.0)  # a separate body: loops in the sections through it
    fin = Mesh(fin.vertices + np.array([0.0, 2.0, -0.6]), fin.faces)
    return {"box+fin": (box + fin, 2.0), "wigley": (wigley(100.0, 10.0, 6.25, 9.0, nx=40, nz=12), 6.25)}


@pytest.mark.parametrize("name", ["box+fin", "wigley"])
def test_section_curves_equal_the_array_code(name):
    hull, draft = _hulls()[name]
    half = _port_half_below(hull, draft)
    tol = 1e-9 * (1.0 + float(np.abs(half.vertices).max()))
    x = half.vertices[:, 0]
    lost_total = 0.0
    for xi in np.linspace(x.min(), x.max(), 37)[1:-1] + 1e-3:
        fx = x[half.faces]
        sel = (fx.min(axis=1) <= xi) & (fx.max(axis=1) >= xi)
        got, lost = _section_curve(half.vertices, half.faces[sel], x, xi, tol)
        ref, lost_ref = _section_curve_by_arrays(half.extract(sel), xi, tol)
        assert lost == lost_ref
        lost_total += lost
        assert (got is None) == (ref is None)
        if got is not None:
            np.testing.assert_array_equal(got[0], ref[0])
            np.testing.assert_array_equal(got[1], ref[1])
    if name == "box+fin":
        assert lost_total > 0  # the loop branch was exercised


def test_resample_equals_the_array_code_with_corners():
    # a box bilge (a 90 degree corner), a chine of 40 degrees, a gentle bend of 30 degrees
    a40, a30 = np.radians(40.0), np.radians(30.0)
    p = [(0.0, -3.0), (2.0, -3.0), (3.0, -3.0), (3.0, -2.0), (3.0 + np.sin(a40) * 0.5, -2.0 + np.cos(a40) * 0.5)]
    p.append((p[-1][0] + np.sin(a40 - a30) * 0.7, p[-1][1] + np.cos(a40 - a30) * 0.7))
    yz = np.array(p)
    sl = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(yz, axis=0), axis=1))])
    for ns in (2, 3, 7, 12, 40):
        np.testing.assert_array_equal(_resample((yz, sl), ns, 1.5), _resample_arrays((yz, sl), ns, 1.5))
    # the corners are points of the resampled curve
    out = _resample((yz, sl), 12, 1.5)
    assert any(np.allclose(q[1:], (3.0, -3.0)) for q in out)
    assert any(np.allclose(q[1:], (3.0, -2.0)) for q in out)


def test_resample_flags_a_turn_at_the_corner_angle():
    a = CORNER_ANGLE_RAD
    yz = np.array([(0.0, 0.0), (1.0, 0.0), (1.0 + np.cos(a), np.sin(a))])
    sl = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(yz, axis=0), axis=1))])
    _, near = _resample_nb(yz, sl, 6, 0.0, a)
    assert near  # then _resample takes the array code
    np.testing.assert_array_equal(_resample((yz, sl), 6, 0.0), _resample_arrays((yz, sl), 6, 0.0))


def test_interp_is_numpy_interp():
    rng = np.random.default_rng(5)
    xp = np.cumsum(rng.uniform(0.01, 1.0, 30))
    fp = rng.standard_normal(30)
    x = np.concatenate([rng.uniform(xp[0] - 1, xp[-1] + 1, 200), xp, [xp[0], xp[-1], np.nan]])
    got = np.array([_interp1(v, xp, fp) for v in x])
    np.testing.assert_array_equal(got, np.interp(x, xp, fp))
    assert _interp1(0.3, xp[:1], fp[:1]) == np.interp(0.3, xp[:1], fp[:1])


@pytest.mark.parametrize("shuffle", [False, True])
def test_faces_spanning_each_station(shuffle):
    rng = np.random.default_rng(2)
    face_x = rng.uniform(0.0, 10.0, (400, 4))
    face_x[:20] = np.round(face_x[:20])  # corners exactly on stations
    xs = np.arange(11.0)
    if shuffle:
        xs = rng.permutation(xs)
    flat, bounds = _faces_spanning(face_x, xs)
    assert len(bounds) == len(xs) + 1 and bounds[-1] == len(flat)
    for k, xi in enumerate(xs):
        want = np.nonzero((face_x.min(axis=1) <= xi) & (face_x.max(axis=1) >= xi))[0]
        np.testing.assert_array_equal(flat[bounds[k]:bounds[k + 1]], want)
