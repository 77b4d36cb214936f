"""Mesh import: every format, and every bad file refused or repaired with a report."""
from __future__ import annotations

import gzip
import struct

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.formats import _io, read_mesh, write_mesh
from solvers.hull.formats.stl import write_stl
from solvers.hull.mesh import Mesh

from .conftest import make_box, triangulated

V_BOX = 10.0 * 4.0 * 3.0


def test_ascii_binary_and_gz_stl_read_back(tmp_path):
    box = triangulated(make_box())
    a = write_stl(box, tmp_path / "a.stl", binary=False)
    b = write_stl(box, tmp_path / "b.stl", binary=True)
    gz = tmp_path / "c.stl.gz"
    gz.write_bytes(gzip.compress(a.read_bytes()))
    for p in (a, b, gz):
        m, r = read_mesh(p)
        assert m.volume == pytest.approx(V_BOX, rel=1e-6)
        assert r.closed and not r.normals_flipped
        assert r.n_facets_read == 12 and r.n_vertices == 8  # welded soup


def test_units_and_scale(tmp_path):
    p = write_stl(triangulated(make_box(100.0, 40.0, 30.0)), tmp_path / "mm.stl")
    m, r = read_mesh(p, units="mm", scale=10.0)
    assert m.volume == pytest.approx(V_BOX * 1e-3 * 1e-6 * 1e3 * 1e3, rel=1e-6)  # 0.12 m^3 x 1000
    with pytest.raises(InputError, match="unit"):
        read_mesh(p, units="furlong")


def test_mm_file_against_stated_lpp_is_refused(tmp_path):
    p = write_stl(triangulated(make_box(10000.0, 4000.0, 3000.0)), tmp_path / "ship_mm.stl")
    with pytest.raises(InputError, match="mm") as e:
        read_mesh(p, expected_length_m=10.0)
    assert e.value.field == "hull.mesh"
    m, _ = read_mesh(p, units="mm", expected_length_m=10.0)
    assert m.volume == pytest.approx(V_BOX, rel=1e-6)
    with pytest.raises(InputError, match="plausible"):
        read_mesh(p)  # 10 km long without a stated Lpp


def test_inward_normals_fixed_and_reported(tmp_path):
    p = write_stl(triangulated(make_box()).flipped(), tmp_path / "inward.stl")
    m, r = read_mesh(p)
    assert r.normals_flipped
    assert any("flipped" in s for s in r.messages)
    assert m.volume == pytest.approx(V_BOX)
    c = m.centers - np.array([0, 0, 1.5])
    assert np.all(np.sum(m.normals * c, axis=1) > 0)


def test_open_mesh_refused(tmp_path):
    box = triangulated(make_box())
    side = np.nonzero(box.centers[:, 1] > 1.9)[0][:1]  # one triangle off the port side: a hole
    keep = np.ones(box.n_panels, bool)
    keep[side] = False
    p = write_stl(box.extract(keep), tmp_path / "open.stl")
    with pytest.raises(InputError, match="open") as e:
        read_mesh(p)
    assert e.value.field == "hull.mesh"


def test_half_hull_open_at_centreplane_is_mirrored(tmp_path):
    # port half of the box: y from 0 to 2, no face on y = 0
    half = make_box(10.0, 4.0, 3.0)
    v = half.vertices.copy()
    v[:, 1] = np.where(v[:, 1] < 0, 0.0, v[:, 1])
    m = triangulated(Mesh(v, half.faces))
    keep = ~(np.abs(m.centers[:, 1]) < 1e-12)
    p = write_stl(m.extract(keep), tmp_path / "half.stl")
    full, r = read_mesh(p)
    assert r.half_mirrored and r.closed
    assert full.volume == pytest.approx(V_BOX)  # the half of a 4 m wide box, mirrored
    assert np.ptp(full.vertices[:, 1]) == pytest.approx(4.0)


def test_degenerate_and_duplicate_facets_removed_and_counted(tmp_path):
    box = triangulated(make_box())
    v = np.vstack([box.vertices, [[0.0, 0.0, 0.0]]])
    extra = np.array([[0, 1, 1], [0, 0, 8], box.faces[0, :3], box.faces[3, :3]])  # 2 degenerate, 2 duplicates
    m = Mesh(v, np.vstack([box.faces[:, :3], extra]))
    p = write_stl(m, tmp_path / "dirty.stl")
    clean, r = read_mesh(p)
    assert r.n_degenerate_removed == 2 and r.n_duplicate_removed == 2
    assert clean.n_panels == 12 and r.closed
    assert clean.volume == pytest.approx(V_BOX)


def test_truncated_and_hostile_binary_stl(tmp_path):
    box = triangulated(make_box())
    p = write_stl(box, tmp_path / "b.stl")
    data = p.read_bytes()
    t = tmp_path / "trunc.stl"
    t.write_bytes(data[:-30])
    with pytest.raises(InputError, match="truncated"):
        read_mesh(t)
    huge = tmp_path / "huge.stl"
    huge.write_bytes(b"\0" * 80 + struct.pack("<I", 4_000_000_000) + data[84:])
    with pytest.raises(InputError, match="limit"):
        read_mesh(huge)
    nan = bytearray(data)
    nan[84 + 12:84 + 16] = struct.pack("<f", float("nan"))
    n = tmp_path / "nan.stl"
    n.write_bytes(bytes(nan))
    with pytest.raises(InputError, match="NaN"):
        read_mesh(n)


def test_non_numeric_and_truncated_ascii(tmp_path):
    good = write_stl(triangulated(make_box()), tmp_path / "a.stl", binary=False).read_text()
    bad = tmp_path / "bad.stl"
    bad.write_text(good.replace("vertex 5", "vertex five", 1))
    with pytest.raises(InputError, match="non-numeric"):
        read_mesh(bad)
    cut = tmp_path / "cut.stl"
    cut.write_text(good[: len(good) // 2])
    with pytest.raises(InputError, match="truncated|vertices for"):
        read_mesh(cut)


def test_file_size_limit_checked_before_reading(tmp_path, monkeypatch):
    p = write_stl(triangulated(make_box()), tmp_path / "a.stl", binary=False)
    gz = tmp_path / "a.stl.gz"
    gz.write_bytes(gzip.compress(p.read_bytes()))
    monkeypatch.setattr(_io, "MAX_FILE_BYTES", 100)
    for f in (p, gz):
        with pytest.raises(InputError, match="limit"):
            read_mesh(f)


def test_unknown_extension_and_missing_file(tmp_path):
    (tmp_path / "x.obj").write_text("v 0 0 0")
    with pytest.raises(InputError, match="format"):
        read_mesh(tmp_path / "x.obj")
    with pytest.raises(InputError, match="not found"):
        read_mesh(tmp_path / "nope.stl")


def _gdf(path, quads, isx=0, isy=0):
    lines = ["test gdf", "1.0 9.81", f"{isx} {isy}", str(len(quads))]
    lines += [" ".join(f"{c:.9g}" for c in q.ravel()) for q in quads]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_gdf_whole_and_with_symmetry_flags(tmp_path):
    box = make_box()
    quads = box.vertices[box.faces]
    m, r = read_mesh(_gdf(tmp_path / "box.gdf", quads))
    assert m.volume == pytest.approx(V_BOX) and r.closed
    # port half (y >= 0) of the box, ISY = 1
    v = box.vertices.copy()
    v[:, 1] = np.maximum(v[:, 1], 0.0)
    half = Mesh(v, box.faces)
    keep = np.abs(half.centers[:, 1]) > 1e-12
    hq = half.vertices[half.faces][keep & (half.areas > 0)]
    m, r = read_mesh(_gdf(tmp_path / "half.gdf", hq, isy=1))
    assert m.volume == pytest.approx(V_BOX) and r.closed
    # quarter (x >= 0, y >= 0), ISX = ISY = 1
    v2 = v.copy()
    v2[:, 0] = np.maximum(v2[:, 0], 0.0)
    q = Mesh(v2, box.faces)
    keep = (np.abs(q.centers[:, 1]) > 1e-12) & (np.abs(q.centers[:, 0]) > 1e-12) & (q.areas > 0)
    m, r = read_mesh(_gdf(tmp_path / "quarter.gdf", q.vertices[q.faces][keep], isx=1, isy=1))
    assert m.volume == pytest.approx(V_BOX) and r.closed and r.n_facets == 4 * 4  # 4 quarter faces, mirrored twice


def test_gdf_bad_counts(tmp_path):
    box = make_box()
    p = _gdf(tmp_path / "b.gdf", box.vertices[box.faces])
    text = p.read_text().splitlines()
    text[3] = "60"
    p.write_text("\n".join(text))
    with pytest.raises(InputError, match="truncated"):
        read_mesh(p)
    text[3] = "x"
    p.write_text("\n".join(text))
    with pytest.raises(InputError, match="NPAN"):
        read_mesh(p)


def test_offsets_csv_box_and_wedge(tmp_path):
    rows = ["# x_m, y1_m, z1_m, y2_m, z2_m, ...", "x,y,z"]
    for x in (-5.0, 0.0, 5.0):
        rows.append(f"{x}, 0, 0, 2, 0, 2, 3, 0, 3")  # keel -> bilge -> deck edge -> deck centre
    p = tmp_path / "box.csv"
    p.write_text("\n".join(rows))
    m, r = read_mesh(p)
    assert r.closed and not r.normals_flipped
    assert m.volume == pytest.approx(V_BOX)
    # a triangular (V) section, pointed fore end
    rows = [f"{x}, 0, 0, {w}, 3" for x, w in ((-5, 2.0), (0, 2.0), (5, 0.0))]
    p.write_text("\n".join(rows))
    m, r = read_mesh(p)
    assert r.closed
    # prism 5 m of section area 2*3 (both sides) + pyramid-like wedge 5 m tapering linearly in width
    assert m.volume == pytest.approx(6.0 * 5 + 6.0 * 5 / 2, rel=1e-9)


def test_offsets_csv_errors(tmp_path):
    p = tmp_path / "o.csv"
    p.write_text("0, 0, 0, 1, 1\n-1, 0, 0, 1, 1\n")
    with pytest.raises(InputError, match="increase"):
        read_mesh(p)
    p.write_text("0, 0, 0, 1, 1\n1, 0, 0, 1\n")
    with pytest.raises(InputError, match="pairs"):
        read_mesh(p)
    p.write_text("0, 0, 0, 1, 1\n1, 0, 0, -1, 1\n")
    with pytest.raises(InputError, match="y must be"):
        read_mesh(p)


def test_writers_round_trip(tmp_path):
    box = make_box()
    for name in ("o.stl", "o.gdf"):
        m, _ = read_mesh(write_mesh(box, tmp_path / name))
        assert m.volume == pytest.approx(V_BOX)
    with pytest.raises(InputError):
        write_mesh(box, tmp_path / "o.obj")


def test_mixed_facet_orientation_made_consistent_and_reported(tmp_path):
    box = triangulated(make_box())
    f = box.faces.copy()
    f[[1, 4, 7]] = f[[1, 4, 7]][:, [0, 2, 1, 1]]  # three facets wound the wrong way
    p = write_stl(Mesh(box.vertices, f), tmp_path / "mixed.stl")
    m, r = read_mesh(p)
    assert r.consistent_orientation and r.closed
    assert any("3 facets" in s for s in r.messages)
    assert m.volume == pytest.approx(V_BOX)


def test_wetted_surface_open_at_the_top_is_closed_by_a_lid(tmp_path):
    # the box without its deck, e.g. a wetted-surface GDF ending at the waterline
    box = make_box()
    wet = box.extract(box.centers[:, 2] < 2.9)
    p = _gdf(tmp_path / "wet.gdf", wet.vertices[wet.faces])
    m, r = read_mesh(p)
    assert r.open_top and r.top_closed and r.closed
    assert any("lid" in s for s in r.messages)
    assert m.volume == pytest.approx(V_BOX)
    # a half of it (ISY = 1): open at y = 0 and at the top
    v = box.vertices.copy()
    v[:, 1] = np.maximum(v[:, 1], 0.0)
    half = Mesh(v, box.faces)
    keep = (np.abs(half.centers[:, 1]) > 1e-12) & (half.areas > 0) & (half.centers[:, 2] < 2.9)
    m, r = read_mesh(_gdf(tmp_path / "halfwet.gdf", half.vertices[half.faces][keep], isy=1))
    assert r.top_closed and r.closed  # mirrored by the GDF reader (ISY), closed here
    assert m.volume == pytest.approx(V_BOX)
    m, r = read_mesh(write_stl(triangulated(Mesh(half.vertices, half.faces[keep])), tmp_path / "halfwet.stl"))
    assert r.half_mirrored and r.top_closed and r.closed
    assert m.volume == pytest.approx(V_BOX)


def test_separate_bodies_oriented_each_by_its_own_volume(tmp_path):
    hull = triangulated(make_box())
    rudder = triangulated(make_box(1.0, 0.2, 1.0, x0=-7.0)).flipped()  # apart from the hull, inward
    p = write_stl(hull + rudder, tmp_path / "two.stl")
    m, r = read_mesh(p)
    assert r.normals_flipped and r.closed
    assert any("1 of 2 separate bodies" in s for s in r.messages)
    assert m.volume == pytest.approx(V_BOX + 0.2)
