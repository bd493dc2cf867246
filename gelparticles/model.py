"""Model (fixed during a run) and State (time-varying) on a warp device.

``Model`` holds the reference lattice, bond lists and material constants as device arrays;
``State`` holds positions, velocities and forces. Terms and the integrator read both and never keep
host-side copies updated per step.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

from . import kernels_loader  # noqa: F401  (warp configuration)
from .lattice import Lattice
from .materials import lame_parameters

PRECISIONS = {"float32": wp.float32, "float64": wp.float64}
#: depths below the nominal surface [h] that separate the bands of the stable-step bound: the
#: stiffest mode at rest lives in the outer layer (about 1 h deep), and the region below 2 h has a
#: largest frequency^2 of about 0.39 of the whole ball's (docs/speed.md)
STEP_BANDS_H = (1.0, 2.0)


def shape_tensors(lat: Lattice, chunk: int = 1 << 19) -> np.ndarray:
    """K_i = sum_j w_ij V_j xi_ij (x) xi_ij [m^5], (N, 3, 3) float64 (w: the lattice's bond weights).
    Summed over ``chunk`` neighbour entries at a time (no (nnz, 3, 3) array is made)."""
    rows = np.repeat(np.arange(lat.count, dtype=np.int32), np.diff(lat.offsets))
    wv = lat.weights() * lat.volumes[lat.neighbors]
    K = np.zeros((lat.count, 3, 3))
    for a in range(0, len(rows), chunk):
        r, nb = rows[a:a + chunk], lat.neighbors[a:a + chunk]
        xi = lat.positions[nb] - lat.positions[r]
        wxi = wv[a:a + chunk, None] * xi
        for p in range(3):
            for q in range(3):
                K[:, p, q] += np.bincount(r, weights=wxi[:, p] * xi[:, q], minlength=lat.count)
    return K


@dataclass
class Model:
    """Reference configuration and constants (SI).

    Device arrays (N particles, nnz = 2 x bonds):
        X: (N,) vec3 [m] reference positions (ball centre at the origin);
        offsets: (N+1,) int32, nbrs: (nnz,) int32 CSR neighbour lists;
        vol: (N,) [m^3]; mass, inv_mass: (N,) [kg], [1/kg]; Kinv: (N,) mat33 [m^-5];
        wvol: (nnz,) [m^3] w_ij V_j of each neighbour entry (bond weight x neighbour volume);
        hoffsets: (N+1,) int32, hnbrs: (bonds,) int32, hw: (bonds,) [1]: the upper half of the CSR
        (each unordered bond once, j > i) with its weight w_ij, for the pair loops;
        band: (N,) int32 the depth band of each particle below the ball's nominal surface
        (STEP_BANDS_H: 0 above 1 h, 1 between 1 and 2 h, 2 deeper), for the stable-step bound;
        depth_host: (N,) [m] that depth.
    """

    lattice: Lattice
    device: str
    scalar: object
    youngs_modulus: float
    density: float
    poissons_ratio: float
    X: wp.array
    offsets: wp.array
    nbrs: wp.array
    vol: wp.array
    mass: wp.array
    inv_mass: wp.array
    Kinv: wp.array
    K_host: np.ndarray
    wvol: wp.array
    hoffsets: wp.array
    hnbrs: wp.array
    hw: wp.array
    band: wp.array
    depth_host: np.ndarray

    @property
    def count(self) -> int:
        return self.lattice.count

    @property
    def spacing(self) -> float:
        return self.lattice.spacing

    @property
    def lame(self) -> tuple[float, float]:
        return lame_parameters(self.youngs_modulus, self.poissons_ratio)

    @property
    def particle_mass(self) -> float:
        """The lightest particle's mass [kg] (the stable-step estimates use it)."""
        return float(self.density * self.lattice.volumes.min())


def build_model(lat: Lattice, youngs_modulus: float, density: float, poissons_ratio: float,
                device: str = "cpu", precision: str = "float32") -> Model:
    scalar = PRECISIONS[precision]
    vec3 = wp.types.vector(3, scalar)
    mat33 = wp.types.matrix((3, 3), scalar)
    K = shape_tensors(lat)
    det = np.linalg.det(K)
    if np.any(det <= 0):
        raise ValueError("degenerate shape tensor (a particle with coplanar neighbours): raise lattice.horizon")
    Kinv = np.linalg.inv(K)
    m = density * lat.volumes
    arr = lambda a, dt: wp.array(a, dtype=dt, device=device)  # noqa: E731
    rows = np.repeat(np.arange(lat.count, dtype=np.int32), np.diff(lat.offsets))
    upper = lat.neighbors > rows
    hoff = np.zeros(lat.count + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows[upper], minlength=lat.count), out=hoff[1:])
    r = np.linalg.norm(lat.positions, axis=1)
    depth = (r.max() + 0.5 * lat.spacing) - r
    band = np.searchsorted(np.asarray(STEP_BANDS_H) * lat.spacing, depth, side="right").astype(np.int32)
    return Model(
        lattice=lat, device=device, scalar=scalar, youngs_modulus=youngs_modulus, density=density,
        poissons_ratio=poissons_ratio, X=arr(lat.positions, vec3), offsets=arr(lat.offsets, wp.int32),
        nbrs=arr(lat.neighbors, wp.int32), vol=arr(lat.volumes, scalar), mass=arr(m, scalar),
        inv_mass=arr(1.0 / m, scalar), Kinv=arr(Kinv, mat33), K_host=K,
        wvol=arr(lat.weights() * lat.volumes[lat.neighbors], scalar),
        hoffsets=arr(hoff, wp.int32), hnbrs=arr(lat.neighbors[upper], wp.int32), hw=arr(lat.weights()[upper], scalar),
        band=arr(band, wp.int32), depth_host=depth,
    )


@dataclass
class State:
    """x: (N,) vec3 [m] positions; v: (N,) vec3 [m/s] velocities; f: (N,) vec3 [N] total forces."""

    x: wp.array
    v: wp.array
    f: wp.array

    @classmethod
    def at_rest(cls, model: Model, offset=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, 0.0)) -> "State":
        vec3 = wp.types.vector(3, model.scalar)
        x = model.lattice.positions + np.asarray(offset)[None, :]
        v = np.tile(np.asarray(velocity, dtype=float), (model.count, 1))
        d = model.device
        return cls(wp.array(x, dtype=vec3, device=d), wp.array(v, dtype=vec3, device=d),
                   wp.zeros(model.count, dtype=vec3, device=d))
