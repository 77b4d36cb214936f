"""Closure of the wetted panellings (solvers/hull/panelling.py) and the guard
that refuses a wetted mesh that is not closed (wetted_closure, check_closed,
solvers/squat/double_body.py::check_wetted_mesh).

A wetted surface whose only opening is the waterplane z = 0 has the vector
area sum_j A_j n_j = (0, 0, -A_w): the x and y components vanish. The FHR
container model once broke this at its bulb-stem junction: there the
section touches the centreplane between the bulb's underside and the stem,
the two parts were joined by the z of their first points, the lower part
came after the waterline end and about 9 panels a side folded inwards
(|sum n_x A| / A = 1.3e-3..1.5e-3 at every density).
"""
from __future__ import annotations

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.analytic import wigley
from solvers.hull.clip import clip_below
from solvers.hull.hydrostatics import clip_at_waterline, hydrostatics
from solvers.hull.mesh import Mesh
from solvers.hull.panelling import (
    CLOSURE_TOL,
    MESH_DENSITIES,
    _follow_ends,
    _section_curve,
    check_closed,
    panel_wetted_hull,
    wetted_closure,
)
from solvers.hull.vessel import load_vessel
from solvers.squat.double_body import check_wetted_mesh

FHR = {"name": "fhr-container", "lpp_m": 4.10, "draft_m": 0.180,
       "hull": {"mesh": "fhr-container/hull.stl.gz", "x_origin": "aft_perpendicular", "z_origin": "keel"}}

#: ship-frame x (m, from midship) of a station through the FHR bulb-stem pinch
FHR_PINCH_X_M = 1.911569


@pytest.fixture
def fhr(hull_data_dir):
    return load_vessel(FHR, hull_data_dir=hull_data_dir)  # the mesh is read once (load_vessel's cache)


def _inward_port_panels(m: Mesh) -> int:
    """Port panels (centre y > 0) facing starboard: folded, on these hulls
    (every port panel of a ship's wetted hull faces outboard, or down or
    along x at the keel and the ends)."""
    port = m.centers[:, 1] > 1e-6
    return int(np.sum(port & (m.normals[:, 1] < -0.05)))


@pytest.mark.parametrize("density", ["coarse", "medium"])
def test_fhr_wetted_mesh_closes_without_folded_panels(fhr, density):
    wet = panel_wetted_hull(fhr.hull.mesh, fhr.draft_m, n_panels=MESH_DENSITIES[density])
    area = wet.areas.sum()
    va = wet.area_vectors.sum(axis=0)
    assert wetted_closure(wet) == pytest.approx(np.hypot(va[0], va[1]) / area, rel=1e-12)
    assert wetted_closure(wet) < 0.2 * CLOSURE_TOL  # was 1.5e-3 (coarse), 1.4e-3 (medium)
    assert _inward_port_panels(wet) == 0  # was 4 (coarse), 9 (medium)
    # the z component is the waterplane's (lid) area, A_w 1.7386 m^2 from the mesh
    a_w = hydrostatics(fhr.hull.mesh, fhr.draft_m).waterplane_area_m2
    assert -va[2] == pytest.approx(a_w, rel=2e-3)
    assert wet.meta["quality"]["closure"] == wetted_closure(wet) and wet.meta["warnings"] == []
    assert check_wetted_mesh(wet).n_panels == wet.n_panels


def test_fhr_pinched_section_runs_keel_to_waterline(fhr):
    """The section through the pinch is two chains meeting on the
    centreplane; joined end to start they run from the keel up to the
    waterline (before, the curve ended back at the keel, z = -0.176 m)."""
    half = clip_below(clip_at_waterline(fhr.hull.mesh, fhr.draft_m).mesh, (0.0, -1.0, 0.0), 0.0).mesh
    tol = 1e-9 * (1.0 + float(np.abs(half.vertices).max()))
    near = np.nonzero(np.abs(half.vertices[half.faces][:, :, 0] - FHR_PINCH_X_M).min(axis=1) < 0.02)[0]
    (yz, sl), lost = _section_curve(half.vertices, half.faces[near], half.vertices[:, 0], FHR_PINCH_X_M, tol)
    assert lost == 0.0
    assert yz[0, 0] == 0.0 and yz[0, 1] < -0.17  # on the centreplane at the keel
    assert yz[-1, 1] == pytest.approx(0.0, abs=1e-12) and yz[-1, 0] > 0.03  # at the waterline, off the centre
    # the keel end is the only visit to the keel: the curve never comes back below 5 cm above it
    assert np.all(yz[len(yz) // 2:, 1] > yz[0, 1] + 0.05)


def test_follow_ends_puts_a_chain_after_the_one_ending_at_its_start():
    """Chains A (first z -1.00) and B (first z -1.01, starting where A ends):
    by first z B would come first; B follows A."""
    pts = np.array([[0, 0.0, -1.00], [0, 0.1, -0.9], [0, 0.0, -1.01],      # A: out and back to the centreplane
                    [0, 0.0, -1.01], [0, 0.3, -0.5], [0, 0.2, 0.0],        # B: from there to the waterline
                    [0, 0.0, -3.0], [0, 0.0, -2.0]], float)                # C: unlinked, lowest
    kept = np.arange(8, dtype=np.int64)
    cstart = np.array([0, 3, 6, 8], np.int64)
    by_first_z = np.array([2, 1, 0], np.int64)  # C, B, A
    assert _follow_ends(pts, kept, cstart, by_first_z, 1e-12).tolist() == [2, 0, 1]
    # nothing linked: the order is kept
    pts2 = pts.copy()
    pts2[3, 2] = -1.02
    assert _follow_ends(pts2, kept, cstart, np.array([2, 1, 0], np.int64), 1e-12).tolist() == [2, 1, 0]


@pytest.mark.parametrize("name", ["mega-jumbo", "fishing-24", "dtc", "kcs-model"])
def test_catalogue_hulls_close_well_inside_the_rule(name, request):
    if name in ("dtc", "kcs-model"):
        request.getfixturevalue("hull_data_dir")
    v = load_vessel(name)
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES["coarse"])
    assert wetted_closure(wet) < 0.1 * CLOSURE_TOL  # measured 1e-16 .. 1.8e-5
    assert _inward_port_panels(wet) == 0


@pytest.fixture(scope="module")
def wigley_wet():
    return panel_wetted_hull(wigley(100.0, 10.0, 6.25, 9.0, nx=40, nz=10), 6.25, n_panels=600)


def _folded(m: Mesh, n: int) -> Mesh:
    """``m`` with the ``n`` panels of largest |n_x| A near the bow turned
    inside out (corner order reversed), as a fold leaves them."""
    score = np.where(m.centers[:, 0] > 0, np.abs(m.area_vectors[:, 0]), 0.0)
    pick = np.argsort(score)[-n:]
    f = m.faces.copy()
    quad = f[pick, 2] != f[pick, 3]
    f[pick[quad]] = f[pick[quad]][:, ::-1]
    f[pick[~quad]] = f[pick[~quad]][:, [2, 1, 0, 0]]
    return Mesh(m.vertices, f, m.name, dict(m.meta))


def test_guard_refuses_a_folded_wetted_mesh(wigley_wet):
    good = wigley_wet
    assert wetted_closure(good) < 1e-12
    assert check_wetted_mesh(good) is not None and check_closed(good) is good
    bad = _folded(good, 4)
    c = wetted_closure(bad)
    assert c > CLOSURE_TOL  # four folded panels of 600
    assert _inward_port_panels(bad) >= 1
    with pytest.raises(InputError) as e:
        check_wetted_mesh(bad)  # a panel_wetted_hull mesh (meta quality closure): checked by default
    assert e.value.field == "mesh" and "not closed" in str(e.value)
    with pytest.raises(InputError) as e:
        check_closed(bad, "wet.mesh")
    assert e.value.field == "wet.mesh"
    assert check_wetted_mesh(bad, closure_tol=float("inf")).n_panels == bad.n_panels  # off on request


def test_guard_applies_to_every_mesh():
    """Analytic and hand-made meshes are checked by the same rule (a hull
    opened by a missing panel is a net source whatever made it); off only on
    request."""
    w = wigley(100.0, 10.0, 6.25, 10.0, 16, 4, below_waterline=True)
    assert wetted_closure(w) < 1e-12
    assert check_wetted_mesh(w).n_panels == w.n_panels
    lop = w.extract(np.arange(w.n_panels) != int(np.argmax(w.centers[:, 1])))
    assert wetted_closure(lop) > CLOSURE_TOL
    with pytest.raises(InputError) as e:
        check_wetted_mesh(lop)
    assert e.value.field == "mesh"
    assert check_wetted_mesh(lop, closure_tol=float("inf")).n_panels == lop.n_panels


def test_half_mesh_closure_is_the_x_component(wigley_wet):
    half = panel_wetted_hull(wigley(100.0, 10.0, 6.25, 9.0, nx=40, nz=10), 6.25, n_panels=600, symmetric_half=True)
    va = half.area_vectors.sum(axis=0)
    assert abs(va[1]) > 0.1 * half.areas.sum()  # open on the centreplane by design
    assert wetted_closure(half) == pytest.approx(abs(va[0]) / half.areas.sum(), abs=1e-15)
    assert wetted_closure(half) < 1e-12


# Off the design condition. Before the stations were square to the keel and
# a station was put at each end of the waterline's centreline, these gave
# (600 panels): fishing-24 2.7e-3 (T, trim +0.01), 1.4e-3 (T, -0.01), 5.2e-3
# (1.1 T, +0.01); mega-jumbo 5.3e-4 (1.1 T, +0.01); dtc 1.2e-3 (T, +0.01); and
# before the side shell's chain was put last, the FHR model 2.2e-3 (1.1 T,
# +0.01), where a keel sliver started above the side's first point.
OFF_DESIGN = [(1.0, -0.01), (1.0, 0.01), (1.1, 0.01), (0.8, -0.01)]


@pytest.mark.parametrize("name", ["fishing-24", "mega-jumbo", "dtc", "fhr"])
@pytest.mark.parametrize("draft_factor, trim_rad", OFF_DESIGN)
def test_off_design_panellings_close(name, draft_factor, trim_rad, request):
    v = request.getfixturevalue("fhr") if name == "fhr" else None
    if name == "dtc":
        request.getfixturevalue("hull_data_dir")
    v = v or load_vessel(name)
    wet = panel_wetted_hull(v.hull.mesh, draft_factor * v.draft_m, n_panels=600, trim_rad=trim_rad)
    # measured at most 2.8e-5: a waterline-end gap under WATERLINE_GAP_TOL (a
    # tenth of the rule) is left as laid out, plus the panels' round-off
    assert wetted_closure(wet) < 0.2 * CLOSURE_TOL
    assert _inward_port_panels(wet) == 0
    assert wet.meta["warnings"] == []
    # the panels hold the hull's displacement at that position (V = int z n_z dS,
    # the lid z = 0 adds nothing) less what 600 panels' chords lose inside
    # convex sections: 0.7..2.6 % here, upright or trimmed (2.6 %: the FHR
    # model at 0.8 T trimmed by the stern, 4 girth panels instead of 5)
    vol = float(np.sum(wet.centers[:, 2] * wet.area_vectors[:, 2]))
    ref = hydrostatics(v.hull.mesh, draft_factor * v.draft_m, trim_rad=trim_rad).displacement_m3
    assert -0.03 < vol / ref - 1.0 < 0.0


def test_trimmed_transom_is_one_station_square_to_the_keel():
    """fishing-24 has a transom square to its keel: trimmed by the head its
    end face is flat in a plane of constant ship-frame x, and every corner of
    the aftmost station lies in it."""
    v = load_vessel("fishing-24")
    trim = 0.01
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=600, trim_rad=trim)
    axis = np.array([np.cos(trim), 0.0, -np.sin(trim)])  # the ship's x axis in the water frame
    along = wet.normals @ axis
    transom = along < -0.999
    assert transom.sum() >= 4
    x_ship = wet.vertices[np.unique(wet.faces[transom])] @ axis
    assert np.ptp(x_ship) < 1e-9 * v.lpp_m
    assert x_ship.min() == pytest.approx((wet.vertices @ axis).min(), abs=1e-9 * v.lpp_m)
    # its area is the immersed transom's, from the exact clip of the hull at that trim
    # (0.578 against 0.580 m^2; before, the sliver station lost the end face: 0)
    clip = clip_at_waterline(v.hull.mesh, v.draft_m, 0.0, trim).mesh
    exact = clip.areas[clip.normals @ axis < -0.999].sum()
    assert wet.areas[transom].sum() == pytest.approx(exact, rel=0.01)


def test_moving_a_station_onto_a_waterline_end():
    """Synthetic: the waterline's centreline ends at x = 9.3 (a stem, aft of a
    bulb reaching 10) and at x = 0 (the extremity: a transom, nothing to do).
    The station nearest 9.3 moves onto it; the end stations never move."""
    from solvers.hull.panelling import _move_station_to, _waterline_end_targets
    v = np.array([[9.3, 0.0, 0.0], [9.0, 0.2, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0],   # waterline
                  [10.0, 0.0, -2.0], [5.0, 0.0, -3.0]])                                  # bulb nose, keel
    eps = 1e-5
    assert _waterline_end_targets(v, v[:, 0], eps, 1e-12) == [9.3 - eps, 0.0 + eps]
    assert _waterline_end_targets(v[[1, 4, 5]], v[[1, 4, 5], 0], eps, 1e-12) == []  # never on the centreplane
    xs = np.linspace(0.0, 10.0, 11)
    out = xs.copy()
    assert _move_station_to(out, 9.3 - eps, eps) == 9
    assert out[9] == 9.3 - eps and np.array_equal(np.delete(out, 9), np.delete(xs, 9))
    out = xs.copy()  # within the last interval: the last interior station moves, not the end one
    assert _move_station_to(out, 9.8, eps) == 9 and out[9] == 9.8 and out[-1] == 10.0
    out = xs.copy()  # at an extremity: nothing moves
    assert _move_station_to(out, 0.0 + eps, eps) is None and np.array_equal(out, xs)


def test_a_station_moves_only_where_the_halves_would_not_meet(monkeypatch, hull_data_dir):
    """dtc at its draught trimmed 0.01 by the head: its stem and its stern
    counter meet the waterline between stations, and without a station
    there the halves leave triangles open (closure 1.3e-3, over the rule).
    mega-jumbo at its design condition leaves 7.8e-6 of the wetted area
    open, under a tenth of the rule: its mesh is the one laid out without
    moving any station."""
    import solvers.hull.panelling as panelling
    v = load_vessel("dtc")
    off = dict(hull_mesh=v.hull.mesh, draft_m=v.draft_m, n_panels=600, trim_rad=0.01)
    mj = load_vessel("mega-jumbo")
    moved = panel_wetted_hull(**off)
    design = panel_wetted_hull(mj.hull.mesh, mj.draft_m, n_panels=MESH_DENSITIES["medium"])
    monkeypatch.setattr(panelling, "WATERLINE_GAP_TOL", float("inf"))  # never move
    assert wetted_closure(panel_wetted_hull(**off)) > CLOSURE_TOL
    assert wetted_closure(moved) < 0.1 * CLOSURE_TOL
    plain = panel_wetted_hull(mj.hull.mesh, mj.draft_m, n_panels=MESH_DENSITIES["medium"])
    assert np.array_equal(plain.vertices, design.vertices) and np.array_equal(plain.faces, design.faces)


def test_deck_awash_is_warned_of(hull_data_dir):
    """kcs-model's mesh is cut at its waterline: trimmed by the head its
    foredeck goes under; upright at its draught it does not."""
    v = load_vessel("kcs-model")
    up = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=600)
    assert not any("awash" in w for w in up.meta["warnings"])
    trimmed = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=600, trim_rad=0.01)
    (w,) = [w for w in trimmed.meta["warnings"] if "awash" in w]
    assert "deck" in w and "x = " in w
    f24 = load_vessel("fishing-24")
    assert panel_wetted_hull(f24.hull.mesh, f24.draft_m, n_panels=600, trim_rad=0.01).meta["warnings"] == []
