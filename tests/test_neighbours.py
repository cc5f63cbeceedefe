"""The cell-list neighbour search equals a brute-force search."""
import numpy as np
import pytest

from sphflume.engine.neighbours import REACH, CellList, Grid, brute_force_pairs, gather


def _cell_list_pairs(x, z, radius, grid):
    cl = CellList(grid, x.size)
    perm = cl.sort(x, z).copy()
    xs, zs = x[perm], z[perm]
    keys = np.empty_like(cl.keys)
    gather(cl.keys, perm, keys)
    assert (np.diff(keys.astype(np.int64)) >= 0).all()  # sorted by cell
    pairs = set()
    ncx = grid.ncx
    for i in range(x.size):
        cz, cx = divmod(int(keys[i]), ncx)
        for rz in range(-REACH, REACH + 1):
            row = (cz + rz) * ncx + cx
            for j in range(cl.cell_start[row - REACH], cl.cell_start[row + REACH + 1]):
                if j != i and (xs[i] - xs[j]) ** 2 + (zs[i] - zs[j]) ** 2 < radius ** 2:
                    pairs.add((int(perm[i]), int(perm[j])))
    return pairs


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_points_match_brute_force(seed):
    rng = np.random.default_rng(seed)
    n, radius = 1500, 0.05
    x = rng.uniform(0, 1.0, n)
    z = rng.uniform(0, 0.6, n)
    grid = Grid.covering(0, 1.0, 0, 0.6, radius)
    got = _cell_list_pairs(x, z, radius, grid)
    want = brute_force_pairs(x, z, radius)
    assert got == want and len(want) > 1000  # the set is not trivially empty


def test_points_on_cell_edges_and_at_exact_radius():
    # particles exactly on cell boundaries (multiples of the cell size) and pairs exactly one
    # support apart: the search must find the same pairs as brute force
    radius = 0.1
    grid = Grid.covering(0.0, 1.0, 0.0, 1.0, radius)
    g = np.arange(0, 21) * (radius / REACH)  # on every cell edge
    X, Z = np.meshgrid(g, g)
    x = np.concatenate([X.ravel(), X.ravel() + 0.5 * radius, X.ravel() + radius * (1 - 1e-12)])
    z = np.concatenate([Z.ravel(), Z.ravel() + 0.99 * radius, Z.ravel()])
    keep = (x <= 1.0) & (z <= 1.0)
    assert keep.sum() > 300
    x, z = x[keep], z[keep]
    pairs = brute_force_pairs(x, z, radius)
    assert _cell_list_pairs(x, z, radius, grid) == pairs and len(pairs) > 300


def test_sort_is_a_permutation():
    rng = np.random.default_rng(5)
    x, z = rng.uniform(0, 2, 10_000), rng.uniform(0, 1, 10_000)
    cl = CellList(Grid.covering(0, 2, 0, 1, 0.03), x.size)
    perm = cl.sort(x, z)
    assert np.array_equal(np.sort(perm), np.arange(x.size))
