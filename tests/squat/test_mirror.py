"""The symmetric/antisymmetric split of a mirror-symmetric own block equals
the dense solve (solvers/squat/mirror.py)."""
import numpy as np
import pytest

from solvers.squat.mirror import DenseOwnBlock, MirrorSymmetricOwnBlock


def _symmetric_system(n_pairs=6, n_self=3, seed=0):
    """Whole matrices with the mirror property M[m(i), j] = M[i, m(j)],
    built independently of the block (M = (A + P A P) / 2 + n I, P the
    mirror permutation), and their port and self-mirror rows."""
    rng = np.random.default_rng(seed)
    n = 2 * n_pairs + n_self
    perm = rng.permutation(n)  # panels in no particular order
    mirror = np.empty(n, dtype=int)
    port, star, selfm = perm[:n_pairs], perm[n_pairs:2 * n_pairs], perm[2 * n_pairs:]
    mirror[port], mirror[star], mirror[selfm] = star, port, selfm
    rows = np.sort(np.concatenate([port, selfm]))
    whole = []
    for _ in range(2):
        a = rng.standard_normal((n, n))
        whole.append(0.5 * (a + a[mirror][:, mirror]) + n * np.eye(n))  # well conditioned, like D_ii = -2 pi / 4 pi
    return rows, mirror, whole[0], whole[1]


@pytest.mark.parametrize("n_self", [0, 3])
def test_split_solve_equals_the_dense_solve(n_self):
    rows, mirror, S, D = _symmetric_system(n_self=n_self)
    assert np.array_equal(S[mirror], S[:, mirror]) and np.array_equal(D[mirror], D[:, mirror])
    block = MirrorSymmetricOwnBlock(rows, mirror, S[rows].copy(), D[rows].copy())
    # the whole matrices come back from the port rows alone
    S_full, D_full = block.full()
    assert np.array_equal(S_full, S) and np.array_equal(D_full, D)
    assert block.full()[0] is S_full  # built once
    rng = np.random.default_rng(1)
    v = rng.standard_normal(len(mirror))
    vv = rng.standard_normal((len(mirror), 3))
    assert np.allclose(block.solve(v), np.linalg.solve(D, v), rtol=1e-12, atol=1e-12)
    assert np.allclose(block.solve(vv), np.linalg.solve(D, vv), rtol=1e-12, atol=1e-12)
    assert np.allclose(block.rhs(v), S @ v, rtol=1e-13, atol=1e-12)
    assert np.allclose(block.rhs(vv), S @ vv, rtol=1e-13, atol=1e-12)
    dense = DenseOwnBlock(S, D)
    assert np.allclose(dense.solve(v), block.solve(v), rtol=1e-12, atol=1e-12)


def test_rows_with_both_panels_of_a_pair_are_refused():
    rows, mirror, _, _ = _symmetric_system()
    pair = rows[mirror[rows] != rows][0]
    bad = np.sort(np.concatenate([rows, [mirror[pair]]]))
    assert MirrorSymmetricOwnBlock.applies(rows, mirror)
    assert not MirrorSymmetricOwnBlock.applies(bad, mirror)
    with pytest.raises(ValueError):
        MirrorSymmetricOwnBlock(bad, mirror, np.zeros((len(bad), len(mirror))), np.zeros((len(bad), len(mirror))))
