"""How large a scene is, estimated before anything is built (no heavy imports: the command line
answers a scene that is too large at once)."""
from __future__ import annotations

import json
import math
from pathlib import Path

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


#: the stable step over h / c_d at rest (dt_critical of the build: 1.339 at resolution 6 and 1.328
#: at 12 on the fig2c scene, `gelparticles run fig2c --dry-run --build --json`)
DT_CRITICAL_OVER_H_CD = 1.33


def expected_duration(scene: Scene) -> float:
    """Expected simulated time of a run [s]: run.duration, or the shorter reduced-model contact
    time +30 % (for the step estimates and the progress bar only)."""
    from .reduced import affine_impact, hertz_impact

    if scene.run.duration:
        return float(scene.run.duration)
    v = scene.velocity_nd
    tc = min(hertz_impact(v).contact_time_nd, affine_impact(v).contact_time_nd) if v < 5 else 2.5
    return 1.3 * tc * scene.scales.time


def estimate_steps(scene: Scene) -> dict:
    """The first time step [s] (run.dt, or run.safety x DT_CRITICAL_OVER_H_CD h / c_d) and the step
    count over the expected duration [s], estimated before anything is built (the adaptive step
    only shortens later steps, so the count is a lower bound)."""
    from .materials import wave_speeds

    if scene.run.dt:
        dt = float(scene.run.dt)
    else:
        cd, _ = wave_speeds(scene.youngs_modulus, scene.density, scene.poissons_ratio)
        dt = scene.run.safety * DT_CRITICAL_OVER_H_CD * scene.lattice_spacing / cd
    duration = expected_duration(scene)
    return {"dt": dt, "duration": duration, "steps": int(math.ceil(duration / dt))}


#: the smallest patch-test bond weight of the shell points measured by (resolution, horizon, seed)
#: (studies/weights_table.py): a point set whose weights the build would refuse is refused before it
BOND_WEIGHTS_TABLE = Path(__file__).resolve().parent / "data" / "bond_weights.json"


def known_min_weight(scene: Scene) -> float | None:
    """The smallest bond weight of the scene's shell points where the table has measured it."""
    if scene.lattice.points != "shells":
        return None
    try:
        entries = json.loads(BOND_WEIGHTS_TABLE.read_text())["entries"]
    except (OSError, ValueError, KeyError):
        return None
    key = (scene.lattice.resolution, float(scene.lattice.horizon), scene.lattice.seed)
    for e in entries:
        if (e["resolution"], float(e["horizon"]), e["seed"]) == key:
            return float(e["min_weight"])
    return None


def check_size(scene: Scene) -> dict:
    """``estimate_size`` and ``estimate_steps``, or a SceneError naming run.max_particles or
    run.max_steps when an estimate exceeds it."""
    est = estimate_size(scene)
    st = estimate_steps(scene)
    est["steps"], est["dt"] = st["steps"], st["dt"]
    if st["steps"] > scene.run.max_steps:
        raise SceneError(f"about {st['steps']:.3g} steps of {st['dt']:.3g} s over the expected {st['duration']:.3g} s, "
                         f"above run.max_steps = {scene.run.max_steps:,}; raise run.max_steps to run it")
    w = known_min_weight(scene)
    if w is not None and w <= 0:
        raise SceneError(f"lattice.points = 'shells': a bond weight {w:.3g} <= 0 at resolution {scene.lattice.resolution} "
                         f"(lattice.horizon = {scene.lattice.horizon}, lattice.seed = {scene.lattice.seed}; measured "
                         "once, gelparticles/data/bond_weights.json); raise lattice.horizon or change lattice.seed")
    if est["particles"] > scene.run.max_particles:
        raise SceneError(f"lattice.resolution = {scene.lattice.resolution}: about {est['particles']:,} particles "
                         f"and {est['memory_mb'] / 1024:.3g} GB, above run.max_particles = "
                         f"{scene.run.max_particles:,}; raise run.max_particles to run it")
    return est
