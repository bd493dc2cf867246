"""Reference lattice of the ball: particle positions, volumes, masses and bond lists (built once).

Particles sit on a simple cubic lattice of spacing h = R / resolution, centred on the ball's
centre (a particle at the centre), keeping the nodes with |x| < R. Each particle's volume is the
sphere's exact volume divided by the particle count, so volumes and masses sum to the exact
(4 pi/3) R^3 and M. Bonds join every pair closer than ``horizon * h`` (scipy cKDTree, once).
Particles are numbered along a Morton (Z-order) curve of their lattice indices so that a particle's
neighbours are close in memory.

Surface particles (those missing one of their six face neighbours) are moved radially onto the
sphere of radius R - h/2 (``project_surface``, on by default): with a contact radius h/2 the ball
then touches the ground on the exact sphere, and the touch-down heights of the surface particles
vary continuously instead of arriving a whole lattice layer at a time (the staircase of a raw
cubic lattice makes F(t) jump each time a layer lands). Interior particles stay on the lattice.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


@dataclass
class Lattice:
    """Reference configuration.

    Attributes:
        positions: (N, 3) float64 [m], reference positions X relative to the ball centre.
        volumes: (N,) float64 [m^3], particle volumes (sum = 4 pi R^3 / 3).
        spacing: h [m].
        horizon: delta [m] = horizon factor x h.
        offsets: (N+1,) int32, CSR row pointers of the neighbour lists.
        neighbors: (nnz,) int32, neighbour indices (each unordered bond appears twice).
        lattice_index: (N, 3) int32, integer lattice coordinates.
        surface: (N,) bool, particles on the surface (projected onto r = R - h/2).
    """

    positions: np.ndarray
    volumes: np.ndarray
    spacing: float
    horizon: float
    offsets: np.ndarray
    neighbors: np.ndarray
    lattice_index: np.ndarray
    surface: np.ndarray

    @property
    def count(self) -> int:
        return len(self.positions)

    @property
    def bond_count(self) -> int:
        """Unordered bonds (pairs)."""
        return len(self.neighbors) // 2

    def bonds(self) -> np.ndarray:
        """(n_bonds, 2) int array of unordered pairs i < j."""
        rows = np.repeat(np.arange(self.count), np.diff(self.offsets))
        m = rows < self.neighbors
        return np.stack([rows[m], self.neighbors[m]], axis=1)

    def neighbor_counts(self) -> np.ndarray:
        return np.diff(self.offsets)


def _morton_key(idx: np.ndarray) -> np.ndarray:
    """Interleave the bits of non-negative (N, 3) integer coordinates (up to 2^20 each)."""
    def spread(v):
        v = v.astype(np.uint64) & np.uint64(0x1FFFFF)
        v = (v | (v << np.uint64(32))) & np.uint64(0x1F00000000FFFF)
        v = (v | (v << np.uint64(16))) & np.uint64(0x1F0000FF0000FF)
        v = (v | (v << np.uint64(8))) & np.uint64(0x100F00F00F00F00F)
        v = (v | (v << np.uint64(4))) & np.uint64(0x10C30C30C30C30C3)
        v = (v | (v << np.uint64(2))) & np.uint64(0x1249249249249249)
        return v
    shifted = idx - idx.min(axis=0)
    return spread(shifted[:, 0]) | (spread(shifted[:, 1]) << np.uint64(1)) | (spread(shifted[:, 2]) << np.uint64(2))


def surface_mask(ijk: np.ndarray) -> np.ndarray:
    """True for lattice nodes that miss at least one of their 6 face neighbours."""
    keys = set(map(tuple, ijk.tolist()))
    out = np.zeros(len(ijk), dtype=bool)
    for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
        nb = ijk + np.asarray(d)
        out |= np.fromiter((tuple(r) not in keys for r in nb.tolist()), dtype=bool, count=len(ijk))
    return out


def build_lattice(radius: float, resolution: int, horizon: float, project_surface: bool = True) -> Lattice:
    """Sphere of radius ``radius`` [m] with ``resolution`` particles per radius, bonds within
    ``horizon`` lattice spacings (bonds are found on the lattice indices, before projection)."""
    h = radius / resolution
    n = int(resolution)
    r = np.arange(-n, n + 1)
    ijk = np.stack(np.meshgrid(r, r, r, indexing="ij"), axis=-1).reshape(-1, 3)
    inside = (ijk**2).sum(axis=1) < (n - 1e-9) ** 2
    ijk = ijk[inside]
    ijk = ijk[np.argsort(_morton_key(ijk), kind="stable")]
    x = ijk.astype(np.float64) * h
    surface = surface_mask(ijk)
    if project_surface:
        r = np.linalg.norm(x[surface], axis=1)
        x[surface] *= ((radius - 0.5 * h) / r)[:, None]
    volume = 4.0 / 3.0 * math.pi * radius**3
    vols = np.full(len(x), volume / len(x))
    delta = horizon * h
    tree = cKDTree(ijk.astype(np.float64))
    pairs = tree.query_pairs(horizon * (1 + 1e-9), output_type="ndarray")
    both = np.concatenate([pairs, pairs[:, ::-1]])
    order = np.lexsort((both[:, 1], both[:, 0]))
    both = both[order]
    counts = np.bincount(both[:, 0], minlength=len(x))
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
    return Lattice(positions=x, volumes=vols, spacing=h, horizon=delta, offsets=offsets,
                   neighbors=both[:, 1].astype(np.int32), lattice_index=ijk.astype(np.int32),
                   surface=surface)
