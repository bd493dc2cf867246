"""Reference lattice: exact volume and mass, symmetric bonds, surface on the sphere."""
import math

import numpy as np
import pytest

from gelparticles.lattice import build_lattice


@pytest.mark.parametrize("res,horizon", [(3, 2.0), (6, 1.5), (9, 2.0)])
def test_volumes_and_bonds(res, horizon):
    R = 0.025
    lat = build_lattice(R, res, horizon)
    # volumes sum to the exact sphere volume (4 pi/3) R^3
    assert lat.volumes.sum() == pytest.approx(4 / 3 * math.pi * R**3, rel=1e-12)
    # the particle count approaches (4 pi/3) res^3 (cubic lattice of spacing R/res)
    assert lat.count == pytest.approx(4 / 3 * math.pi * res**3, rel=0.35)
    rows = np.repeat(np.arange(lat.count), lat.neighbor_counts())
    pairs = set(zip(rows.tolist(), lat.neighbors.tolist()))
    assert all((j, i) in pairs for i, j in pairs)          # bonds are symmetric
    assert not any(i == j for i, j in pairs)
    d = np.linalg.norm(lat.lattice_index[rows] - lat.lattice_index[lat.neighbors], axis=1)
    assert d.max() <= horizon + 1e-9
    assert lat.bond_count == len(lat.bonds())


def test_surface_on_sphere_and_morton_locality():
    R, res = 0.02, 8
    lat = build_lattice(R, res, 2.0)
    r = np.linalg.norm(lat.positions, axis=1)
    np.testing.assert_allclose(r[lat.surface], R - 0.5 * R / res, rtol=1e-12)
    assert np.all(r[~lat.surface] < R - 0.5 * R / res)
    # Morton ordering keeps neighbours close in memory: median index distance << N
    rows = np.repeat(np.arange(lat.count), lat.neighbor_counts())
    assert np.median(np.abs(rows - lat.neighbors)) < 0.1 * lat.count
