"""Plane cuts: the section-only cut and the segment chaining against their
plain definitions (clip_below's own cut; chaining by a dictionary walk)."""
from __future__ import annotations

import numpy as np
import pytest

from solvers.hull.analytic import wigley
from solvers.hull.clip import chain_arrays, chain_ids, chain_segments, clip_below, plane_section, triangle_faces
from solvers.hull.mesh import Mesh

from .conftest import make_box, triangulated


def _chain_ids_by_dict(segments):
    """The chaining rule written out with a dictionary (open chains by
    increasing start id, then loops in order of appearance; the last of
    several segments leaving one id counts)."""
    nxt = {}
    for a, b in segments:
        nxt[int(a)] = int(b)
    chains, seen = [], set()
    for s in sorted(set(nxt) - set(nxt.values())) + list(nxt):
        if s in seen:
            continue
        chain, cur = [s], s
        seen.add(s)
        while cur in nxt and nxt[cur] not in seen:
            cur = nxt[cur]
            chain.append(cur)
            seen.add(cur)
        chains.append(chain)
    return chains


@pytest.mark.parametrize("seed", range(6))
def test_chain_ids_follow_the_dictionary_rule(seed):
    rng = np.random.default_rng(seed)
    # two loops, an open chain, shuffled, on scattered ids; plus (seed odd) a non-manifold id
    ids = rng.permutation(1000)[:40] * 7 + 3
    loop1, loop2, open_ = ids[:12], ids[12:20], ids[20:31]
    seg = np.vstack([np.column_stack([loop1, np.roll(loop1, -1)]), np.column_stack([loop2, np.roll(loop2, -1)]),
                     np.column_stack([open_[:-1], open_[1:]])])
    if seed % 2:
        seg = np.vstack([seg, [[loop1[3], ids[35]], [ids[35], ids[36]]]])
    seg = seg[rng.permutation(len(seg))]
    assert chain_ids(seg) == _chain_ids_by_dict(seg)
    flat, bounds = chain_arrays(seg)
    assert bounds[0] == 0 and bounds[-1] == len(flat) and np.all(np.diff(bounds) > 0)


def test_chain_ids_empty():
    assert chain_ids(np.zeros((0, 2), np.int64)) == []
    assert chain_ids(np.array([])) == []


def test_open_chain_comes_first_and_loop_is_not_repeated():
    seg = np.array([[5, 6], [6, 5], [1, 2], [2, 3]])
    assert chain_ids(seg) == [[1, 2, 3], [5, 6]]


@pytest.mark.parametrize("normal, offset", [((1.0, 0.0, 0.0), 0.3), ((0.0, 0.0, 1.0), 1.0), ((0.3, -0.2, 1.0), 0.9)])
@pytest.mark.parametrize("tri", [False, True])
def test_plane_section_is_the_cut_of_clip_below(normal, offset, tri):
    mesh = make_box(10.0, 4.0, 3.0)
    mesh = triangulated(mesh) if tri else mesh
    ref = clip_below(mesh, normal, offset)
    n = np.asarray(normal) / np.linalg.norm(normal)
    pts, seg = plane_section(mesh.vertices, mesh.faces, mesh.vertices @ n - offset)
    nv = len(mesh.vertices)
    assert len(seg) == len(ref.segments) > 0
    np.testing.assert_array_equal(seg + nv, ref.segments)
    np.testing.assert_array_equal(pts, ref.mesh.vertices[nv:])
    # and the polygons drawn from either agree
    for p, q in zip(chain_segments(seg, pts), ref.polygons(), strict=True):
        np.testing.assert_array_equal(p, q)


def test_plane_section_of_face_subset_equals_whole_mesh_cut():
    """Only the faces spanning the plane matter: cutting those alone gives
    the whole mesh's cut (what the panelling relies on per station)."""
    hull = wigley(10.0, 1.0, 0.6, 1.0, 24, 8)
    x0 = 1.37
    d = hull.vertices[:, 0] - x0
    fx = d[hull.faces]
    span = (fx.min(axis=1) <= 0) & (fx.max(axis=1) >= 0)
    assert 0 < span.sum() < hull.n_panels
    p_all, s_all = plane_section(hull.vertices, hull.faces, d)
    p_sub, s_sub = plane_section(hull.vertices, hull.faces[span], d)
    np.testing.assert_array_equal(p_all, p_sub)
    np.testing.assert_array_equal(s_all, s_sub)


def test_plane_section_misses():
    mesh = make_box()
    pts, seg = plane_section(mesh.vertices, mesh.faces, mesh.vertices[:, 2] + 10.0)
    assert pts.shape == (0, 3) and seg.shape == (0, 2)



def _clip_below_by_arrays(mesh: Mesh, normal, offset):
    """clip_below as numpy array code (the reference): (vertices, faces, segments)."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    v, f = mesh.vertices, mesh.faces
    d = v @ n - float(offset)
    above = d >= 0.0
    nb_panel = np.sum(~above[f], axis=1)
    whole = nb_panel == 4
    cross = ~whole & (nb_panel > 0)
    if not cross.any():
        return v, f[whole], np.zeros((0, 2), np.int64)
    tri = triangle_faces(Mesh(v, f[cross]))
    ab = above[tri]
    nb = 3 - ab.sum(axis=1)
    full, one, two = nb == 3, nb == 1, nb == 2

    def rotate(t, mask_first):
        k = np.argmax(mask_first, axis=1)
        return t[np.arange(len(t))[:, None], (np.arange(3)[None, :] + k[:, None]) % 3]

    t1 = rotate(tri[one], ~ab[one])
    t2 = rotate(tri[two], np.roll(ab[two], -2, axis=1))
    edges = np.sort(np.vstack([t1[:, [0, 1]], t1[:, [0, 2]], t2[:, [1, 2]], t2[:, [2, 0]]]), axis=1)
    nv = len(v)
    ukey, inv = np.unique(edges[:, 0] * nv + edges[:, 1], return_inverse=True)
    i0, i1 = ukey // nv, ukey % nv
    t = d[i0] / (d[i0] - d[i1])
    pts = v[i0] + t[:, None] * (v[i1] - v[i0])
    new_id = nv + inv.ravel()
    m1, m2 = len(t1), len(t2)
    p_ab, p_ac = new_id[:m1], new_id[m1:2 * m1]
    p_bc, p_ca = new_id[2 * m1:2 * m1 + m2], new_id[2 * m1 + m2:]
    faces = np.vstack([f[whole], np.column_stack([tri[full], tri[full][:, 2]]),
                       np.column_stack([t1[:, 0], p_ab, p_ac, p_ac]), np.column_stack([t2[:, 0], t2[:, 1], p_bc,
                                                                                       p_ca])])
    seg = np.vstack([np.column_stack([p_ac, p_ab]), np.column_stack([p_ca, p_bc])])
    return np.vstack([v, pts]), faces, seg[seg[:, 0] != seg[:, 1]]


@pytest.mark.parametrize("normal, offset", [((0.0, 0.0, 1.0), 0.55), ((0.0, 0.0, 1.0), -5.0), ((0.0, 0.0, 1.0), 5.0),
                                            ((0.0, -1.0, 0.0), 0.0), ((1.0, 0.0, 0.0), 1.3), ((0.1, -0.3, 1.0), 0.5)])
@pytest.mark.parametrize("tri", [False, True])
def test_clip_below_equals_the_array_code(normal, offset, tri):
    hull = wigley(10.0, 1.2, 0.6, 1.0, 24, 8)
    hull = triangulated(hull) if tri else hull
    rng = np.random.default_rng(4)
    hull = Mesh(hull.vertices + 1e-3 * rng.standard_normal(hull.vertices.shape), hull.faces)
    got = clip_below(hull, normal, offset)
    v, f, seg = _clip_below_by_arrays(hull, normal, offset)
    np.testing.assert_array_equal(got.mesh.vertices, v)
    np.testing.assert_array_equal(got.mesh.faces, f)
    np.testing.assert_array_equal(got.segments, seg)
