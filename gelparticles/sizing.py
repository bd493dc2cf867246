"""How large a scene is, estimated before anything is built (no heavy imports: the command line
answers a scene that is too large at once)."""
from __future__ import annotations

import math

from .scene import Scene, SceneError

#: memory of a build and run (the bench's peak resident set, docs/data/bench.json): the process
#: with warp loaded, and the bytes per particle at horizon 2 (bonds, weights, state), scaling with
#: the bond count (horizon^3)
BASE_MEMORY_MB = 300.0
MEMORY_PER_PARTICLE_MB = 2.0e-3


def estimate_size(scene: Scene) -> dict:
    """Particles, unordered bonds and peak memory [MB] of ``scene``, estimated from the resolution
    and horizon before anything is built: N = 4/3 pi resolution^3 (the ball's volume over h^3; the
    shells give 7 237 at resolution 12 against 7 238), bonds = N 2/3 pi horizon^3 (each particle's
    neighbours within the horizon, halved), memory = BASE_MEMORY_MB + N MEMORY_PER_PARTICLE_MB
    (horizon / 2)^3."""
    res, hz = scene.lattice.resolution, scene.lattice.horizon
    n = 4.0 / 3.0 * math.pi * res ** 3
    return {"particles": int(round(n)), "bonds": int(round(n * 2.0 / 3.0 * math.pi * hz ** 3)),
            "memory_mb": float(BASE_MEMORY_MB + n * MEMORY_PER_PARTICLE_MB * (hz / 2.0) ** 3)}


def check_size(scene: Scene) -> dict:
    """``estimate_size``, or a SceneError naming run.max_particles when the estimate exceeds it."""
    est = estimate_size(scene)
    if est["particles"] > scene.run.max_particles:
        raise SceneError(f"lattice.resolution = {scene.lattice.resolution}: about {est['particles']:,} particles "
                         f"and {est['memory_mb'] / 1024:.3g} GB, above run.max_particles = "
                         f"{scene.run.max_particles:,}; raise run.max_particles to run it")
    return est
