"""The compiled deck-water path (DeckModel.rate_and_loads) equals the method-by-method one."""
import math

import numpy as np
import pytest

from solvers.hull.analytic import box_barge
from solvers.seakeeping.rigid_body import rotation_matrix
from solvers.seakeeping.water_on_deck import DeckModel, Opening

L, B, D = 20.0, 6.0, 4.0
COG = np.array([0.0, 0.0, 2.5])


@pytest.fixture(scope="module")
def deck():
    mesh = box_barge(L, B, D, 20, 6, 8)
    top = mesh.normals[:, 2] > 0.9
    tops = []
    xs = np.linspace(-L / 2, L / 2, 11)
    for side in (1, -1):
        for x0, x1 in zip(xs[:-1], xs[1:], strict=True):
            tops.append(Opening(np.array([(x0 + x1) / 2, side * B / 2, D + 0.6]) - COG, x1 - x0, math.inf, 0.6))
    ports = [Opening(np.array([x, s * B / 2, D + 0.05]) - COG, 1.2, 0.3, 0.6, non_return=(x > 0))
             for x in (-5.0, 3.0) for s in (1, -1)]
    return DeckModel(mesh.vertices[mesh.faces[top]] - COG, mesh.is_triangle[top], tops, ports)


def reference(deck, vol, pos, rot, nu, acc, outside):
    """The engine's former sequence of DeckModel calls."""
    vol = max(vol, 0.0)
    centers, areas = deck.deck_state(pos, rot)
    level = min(deck.level_for_volume(centers[:, 2], np.abs(areas[:, 2]), vol), deck.spill_level(pos, rot))
    dvol = deck.inflow(level, vol, pos, rot, outside)
    if vol <= 0.0 and dvol < 0.0:
        dvol = 0.0
    f, _, _ = deck.loads(vol, dvol, pos, rot, nu, acc)
    return dvol, f


@pytest.mark.parametrize("seed", range(6))
def test_compiled_rate_and_loads_equal_the_methods(deck, seed):
    rng = np.random.default_rng(seed)
    for _ in range(5):
        pos = np.array([rng.normal(0, 1), rng.normal(0, 1), -0.5 + rng.normal(0, 0.3)])
        rot = rotation_matrix(rng.normal(0, 0.3), rng.normal(0, 0.05), rng.normal(0, 0.2))
        vol = float(rng.choice([0.0, rng.uniform(0, 40), rng.uniform(40, 120)]))
        nu, acc = rng.normal(0, 0.5, 6), rng.normal(0, 1.0, 6)
        amp, kx, ph = rng.uniform(0.5, 2.5), rng.uniform(0.1, 0.5), rng.uniform(0, 6)
        base = D - COG[2] + pos[2] + rng.normal(0, 0.8)

        def outside(pts, base=base, amp=amp, kx=kx, ph=ph):
            return base + amp * np.cos(kx * pts[:, 0] + 0.3 * pts[:, 1] + ph)

        dv_ref, f_ref = reference(deck, vol, pos, rot, nu, acc, outside)
        dv, f, m_deck = deck.rate_and_loads(vol, pos, rot, nu, outside)
        assert dv == pytest.approx(dv_ref, rel=1e-12, abs=1e-12)
        scale = 1025 * 9.81 * max(vol, 1.0)
        # the acceleration term, taken by the engine as an inertia, gives the method's load back
        np.testing.assert_allclose(f - m_deck @ acc, f_ref, rtol=0, atol=1e-10 * scale * L)
        np.testing.assert_array_equal(m_deck, m_deck.T)
        assert np.all(np.linalg.eigvalsh(m_deck) >= -1e-9 * max(np.abs(m_deck).max(), 1.0))
        if vol == 0.0:
            assert not m_deck.any()
