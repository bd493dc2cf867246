"""Reference particle set of the ball: positions, volumes, masses and bond lists (built once).

Two point generators (``lattice.points``):

``"shells"`` (default): the ball is a centre particle inside a sphere of volume h^3 plus m concentric
shells of thickness t = (R - r_0)/m ~ h. Shell k carries n_k = round(V_k / h^3) points spread
evenly on the sphere of radius r_k (a Fibonacci spiral, turned by a random rotation of its own drawn
from ``lattice.seed``), and each of them the volume V_k / n_k, so volumes sum exactly to the
sphere's. The outer shell lies on r = R - t/2: the surface is a sphere by construction, with no
lattice plane or row that the floor could meet all at once, and the contact patch grows by
single particles rather than by terraces. Bonds join every pair closer than ``horizon * h``.

``"cubic"``: particles sit on a simple cubic lattice of spacing h = R / resolution, centred on the ball's
centre (a particle at the centre), keeping the nodes with |x| < R. Each particle's volume is the
sphere's exact volume divided by the particle count, so volumes and masses sum to the exact
(4 pi/3) R^3 and M. Bonds join every pair closer than ``horizon * h`` (scipy cKDTree, once).
Particles are numbered along a Morton (Z-order) curve of their (lattice or binned) indices so that
a particle's neighbours are close in memory.

Surface particles (those missing one of their six face neighbours) are moved radially onto the
sphere of radius R - h/2 (``project_surface``, on by default): with a contact radius h/2 the ball
then touches the ground on the exact sphere, and the touch-down heights of the surface particles
vary continuously instead of arriving a whole lattice layer at a time (the staircase of a raw
cubic lattice makes F(t) jump each time a layer lands). Interior particles stay on the lattice.
"""
from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import lsqr
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation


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
        lattice_index: (N, 3) int32, integer lattice coordinates (cubic) or the cell of side h
            that holds the particle (shells).
        surface: (N,) bool, particles on the surface (on the sphere r = R - h/2 for cubic, the
            outer shell for shells).
        points: the generator, "cubic" or "shells".
        seed: the seed of the shells' random rotations (0 for cubic).
        bond_weights: (nnz,) float64 [1] symmetric bond weights w_ij of the correspondence sums
            (``patch_weights``; None = 1, the cubic lattice).
        patch_residual: (before, after) max interior patch-test residual of ``patch_weights`` [m^-2].
    """
    positions: np.ndarray
    volumes: np.ndarray
    spacing: float
    horizon: float
    offsets: np.ndarray
    neighbors: np.ndarray
    lattice_index: np.ndarray
    surface: np.ndarray
    points: str = "cubic"
    seed: int = 0
    bond_weights: np.ndarray | None = None
    patch_residual: tuple[float, float] | None = None

    def weights(self) -> np.ndarray:
        """(nnz,) float64 [1] the weight w_ij of each CSR entry (symmetric; 1 on the cubic lattice)."""
        return np.ones(len(self.neighbors)) if self.bond_weights is None else self.bond_weights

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

    def interior_index(self) -> int:
        """A particle with a full neighbourhood (the first with the most neighbours): the one the
        calibrations and stable-step estimates read."""
        return int(np.argmax(self.neighbor_counts()))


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


POINT_GENERATORS = ("shells", "cubic")

_GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


def fibonacci_sphere(n: int) -> np.ndarray:
    """(n, 3) unit vectors spread evenly over the sphere: the Fibonacci spiral z_i = 1 - (2i+1)/n,
    phi_i = i x golden angle (equal area per point, no two on one meridian)."""
    i = np.arange(n, dtype=np.float64)
    z = 1.0 - (2.0 * i + 1.0) / n
    rho = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = _GOLDEN_ANGLE * i
    return np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)


def shell_points(radius: float, resolution: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre particle plus concentric Fibonacci shells (see the module docstring).

    Returns positions (N, 3) [m], volumes (N,) [m^3] summing exactly to (4 pi/3) R^3, and the
    surface mask (N,) (the outer shell)."""
    h = radius / resolution
    r0 = (3.0 / (4.0 * math.pi)) ** (1.0 / 3.0) * h          # the centre cell holds h^3
    m = max(1, int(round((radius - r0) / h)))
    b = r0 + (radius - r0) * np.arange(m + 1) / m             # shell boundaries, b_m = R
    rng = np.random.default_rng(seed)
    pts, vols = [np.zeros((1, 3))], [np.array([4.0 / 3.0 * math.pi * r0**3])]
    for k in range(m):
        vk = 4.0 / 3.0 * math.pi * (b[k + 1] ** 3 - b[k] ** 3)
        nk = max(4, int(round(vk / h**3)))
        rk = 0.5 * (b[k] + b[k + 1])
        turn = Rotation.random(random_state=rng).as_matrix()
        pts.append(rk * fibonacci_sphere(nk) @ turn.T)
        vols.append(np.full(nk, vk / nk))
    x = np.concatenate(pts)
    v = np.concatenate(vols)
    surface = np.zeros(len(x), dtype=bool)
    surface[-len(pts[-1]):] = True
    return x, v, surface


def _csr(pairs: np.ndarray, n: int, values: np.ndarray | None = None):
    """CSR neighbour lists (offsets (n+1,), neighbours (2 P,)) of P unordered pairs; with per-pair
    ``values`` (P,) also the value of each CSR entry (2 P,)."""
    both = np.concatenate([pairs, pairs[:, ::-1]])
    order = np.lexsort((both[:, 1], both[:, 0]))
    both = both[order]
    counts = np.bincount(both[:, 0], minlength=n)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
    if values is None:
        return offsets, both[:, 1].astype(np.int32)
    return offsets, both[:, 1].astype(np.int32), np.concatenate([values, values])[order]


def pair_shape_tensors(X: np.ndarray, V: np.ndarray, pairs: np.ndarray, w: np.ndarray) -> np.ndarray:
    """K_i = sum_j w_ij V_j xi_ij (x) xi_ij [m^5], (N, 3, 3), from unordered pairs (P, 2) with
    weights w (P,) (the same tensor as model.shape_tensors, before the CSR lists exist)."""
    xi = X[pairs[:, 1]] - X[pairs[:, 0]]
    outer = xi[:, :, None] * xi[:, None, :]
    K = np.zeros((len(X), 3, 3))
    np.add.at(K, pairs[:, 0], (w * V[pairs[:, 1]])[:, None, None] * outer)
    np.add.at(K, pairs[:, 1], (w * V[pairs[:, 0]])[:, None, None] * outer)
    return K


def _patch_residual(X, V, pairs, w):
    """r_i = sum_j w_ij V_j (K_i^-1 + K_j^-1) xi_ij (N, 3) and its derivatives by w_b at fixed K:
    ci (P, 3) for the first end of each pair, cj (P, 3) for the second. A uniform first
    Piola-Kirchhoff stress P gives the correspondence force f_i = V_i P r_i."""
    n = len(X)
    xi = X[pairs[:, 1]] - X[pairs[:, 0]]
    Kinv = np.linalg.inv(pair_shape_tensors(X, V, pairs, w))
    Axi = np.einsum("bij,bj->bi", Kinv[pairs[:, 0]] + Kinv[pairs[:, 1]], xi)
    ci = V[pairs[:, 1]][:, None] * Axi
    cj = -V[pairs[:, 0]][:, None] * Axi
    r = np.zeros((n, 3))
    np.add.at(r, pairs[:, 0], w[:, None] * ci)
    np.add.at(r, pairs[:, 1], w[:, None] * cj)
    return r, ci, cj


def patch_weights(X: np.ndarray, V: np.ndarray, pairs: np.ndarray, interior: np.ndarray,
                  iterations: int = 8) -> tuple[np.ndarray, float, float]:
    """Symmetric bond weights w_ij (P,) that make the correspondence model pass the patch test on
    irregular points: a uniform stress then exerts no force on an interior particle,
        r_i = sum_j w_ij V_j (K_i^-1 + K_j^-1) xi_ij = 0   for every interior i
    (K_i = sum_j w_ij V_j xi (x) xi). On a cubic lattice r_i = 0 by symmetry with w = 1; on shells
    the unweighted residual drives spurious non-affine motion wherever the gel is under pressure.
    Each iteration takes the least-norm change of w that zeroes the residual linearised at fixed K
    (scipy's LSQR on the sparse constraint matrix); returns (w, residual before, residual after) as
    max |r_i| over interior particles [m^-2]. Symmetric weights keep the model variational."""
    w = np.ones(len(pairs))
    if not interior.any():          # a ball too small for an interior: nothing to correct
        return w, 0.0, 0.0
    idx = -np.ones(len(X), dtype=np.int64)
    idx[interior] = np.arange(int(interior.sum()))
    r0 = None
    for _ in range(iterations):
        r, ci, cj = _patch_residual(X, V, pairs, w)
        if r0 is None:
            r0 = float(np.abs(r[interior]).max())
        rows, cols, vals = [], [], []
        for end, c in ((pairs[:, 0], ci), (pairs[:, 1], cj)):
            m = idx[end] >= 0
            for d in range(3):
                rows.append(3 * idx[end][m] + d)
                cols.append(np.nonzero(m)[0])
                vals.append(c[m, d])
        C = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(3 * int(interior.sum()), len(pairs)))
        w = w + lsqr(C, -r[interior].reshape(-1), atol=1e-8, btol=1e-8, iter_lim=1000)[0]
    r, _, _ = _patch_residual(X, V, pairs, w)
    return w, r0, float(np.abs(r[interior]).max())


#: Bumped whenever patch_weights changes what it returns (invalidates cached weights).
_WEIGHTS_VERSION = "patch-weights-1"


def weights_cache_dir():
    """Where patch-test weights are cached: $GELPARTICLES_CACHE, else ~/.cache/gelparticles
    (None if it cannot be created: the weights are then recomputed for every build)."""
    d = Path(os.environ.get("GELPARTICLES_CACHE") or Path.home() / ".cache" / "gelparticles")
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return d


def save_to_cache(path, write):
    """``write(tmp)`` to a temporary file beside ``path``, then moved onto it in one step (no reader
    sees a partial file); nothing where ``path`` is None or the folder refuses (the cache is then
    just not kept). ``tmp`` keeps ``path``'s suffix."""
    if path is None:
        return
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError:
        pass


def _cached_patch_weights(X, V, pairs, interior):
    """patch_weights, cached on disk under a hash of the exact inputs (points, volumes, pairs,
    interior mask and the algorithm's version): a sweep or a second run of one scene pays for the
    weights once (seconds at resolution 12, about a minute at 24)."""
    key = hashlib.sha256()
    for a in (X, V, pairs, interior):
        key.update(np.ascontiguousarray(a).tobytes())
    key.update(_WEIGHTS_VERSION.encode())
    d = weights_cache_dir()
    path = d / f"{key.hexdigest()[:32]}.npz" if d is not None else None
    if path is not None and path.exists():
        try:
            with np.load(path) as z:
                if len(z["w"]) == len(pairs):
                    return z["w"], float(z["r0"]), float(z["r1"])
        except (OSError, ValueError, KeyError):
            pass
    w, r0, r1 = patch_weights(X, V, pairs, interior)
    save_to_cache(path, lambda tmp: np.savez(tmp, w=w, r0=r0, r1=r1))
    return w, r0, r1


def _shell_point_set(radius: float, resolution: int, horizon: float, seed: int):
    """Shell points sorted along a Morton curve, their volumes, surface flags, lattice indices and
    bonds within the horizon: (x, vols, surface, ijk, pairs, h)."""
    h = radius / resolution
    x, vols, surface = shell_points(radius, resolution, seed)
    ijk = np.floor(x / h + 0.5).astype(np.int64)
    order = np.argsort(_morton_key(ijk), kind="stable")
    x, vols, surface, ijk = x[order], vols[order], surface[order], ijk[order]
    pairs = cKDTree(x).query_pairs(horizon * h * (1 + 1e-9), output_type="ndarray")
    return x, vols, surface, ijk, pairs, h


def bond_weight_range(radius: float, resolution: int, horizon: float, seed: int = 0) -> tuple[float, float]:
    """(smallest, largest) patch-test bond weight of the shell points (studies/weights_table.py)."""
    x, vols, _, _, pairs, h = _shell_point_set(radius, resolution, horizon, seed)
    interior = np.linalg.norm(x, axis=1) <= radius - horizon * h
    w, _, _ = _cached_patch_weights(x, vols, pairs, interior)
    return float(w.min()), float(w.max())


def build_lattice(radius: float, resolution: int, horizon: float, project_surface: bool = True,
                  points: str = "cubic", seed: int = 0) -> Lattice:
    """Sphere of radius ``radius`` [m] with ``resolution`` particles per radius (spacing
    h = R/resolution), bonds within ``horizon`` x h. ``points``: "shells" or "cubic" (module
    docstring); ``seed`` draws the shells' rotations. For cubic points the bonds are found on the
    lattice indices, before the surface projection."""
    if points == "shells":
        x, vols, surface, ijk, pairs, h = _shell_point_set(radius, resolution, horizon, seed)
        K = pair_shape_tensors(x, vols, pairs, np.ones(len(pairs)))
        # det K ~ (h^3 delta^2)^3: a relative threshold, the same at every size of ball (the
        # smallest det K / (delta^6 h^9) of non-degenerate shells is 2.3 at horizon 1.5)
        if np.any(np.linalg.det(K) <= 1e-9 * (horizon * h) ** 6 * h ** 9):
            raise ValueError(f"lattice.horizon = {horizon}: a particle has coplanar neighbours (degenerate shape "
                             f"tensor) at lattice.resolution = {resolution}; raise lattice.horizon")
        interior = np.linalg.norm(x, axis=1) <= radius - horizon * h
        w, r0, r1 = _cached_patch_weights(x, vols, pairs, interior)
        if w.min() <= 0:
            raise ValueError(f"lattice.points = 'shells': a bond weight {w.min():.3g} <= 0 at resolution "
                             f"{resolution}; raise lattice.horizon or change lattice.seed")
        offsets, nbrs, wcsr = _csr(pairs, len(x), w)
        return Lattice(positions=x, volumes=vols, spacing=h, horizon=horizon * h, offsets=offsets,
                       neighbors=nbrs, lattice_index=ijk.astype(np.int32), surface=surface,
                       points="shells", seed=int(seed), bond_weights=wcsr,
                       patch_residual=(r0, r1))
    if points != "cubic":
        raise ValueError(f"points = {points!r}: one of {', '.join(POINT_GENERATORS)}")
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
    offsets, nbrs = _csr(pairs, len(x))
    return Lattice(positions=x, volumes=vols, spacing=h, horizon=delta, offsets=offsets,
                   neighbors=nbrs, lattice_index=ijk.astype(np.int32), surface=surface)
