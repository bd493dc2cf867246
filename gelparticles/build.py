"""Build a scene into a Simulation: lattice, Model, State, the terms, the observables and the
first stable time step (no stepping; gelparticles.stepper steps it, gelparticles.runner runs it)."""
from __future__ import annotations

import math
import time
import weakref
from dataclasses import dataclass, field

import numpy as np
import warp as wp
from scipy.spatial.transform import Rotation

from . import kernels_loader
from .lattice import build_lattice
from .sizing import check_size, expected_duration
from .model import STEP_BANDS_H, Model, State, build_model
from .observables import Observables
from .scene import Scene, SceneError
from .terms import StepControl, Term, build_terms, stable_frequency_sq
from .threads import LaunchPool

#: steps per chunk: the loop copies its buffers to the host once per chunk
CHUNK = 256
#: V/c_d above which the run warns: the impact is then no longer "slow" compared with the
#: gel's dilatational waves (the gels of the paper have V/c_d < 0.1; docs/incompressibility.md).
WAVE_SPEED_WARN = 0.2


@dataclass
class Simulation:
    """A built scene: everything needed to step it.

    terms: the enabled terms in application order; elastic: the first elastic term (its J is the
    trajectory's J); reaction: the term that carries the ground reaction; control: the shared step
    scalars; observables: the observable rows; dt0 / dt_crit [s]: first and critical step;
    fixed_dt [s] (0: none); lam_bands [1/s^2]: the largest eigenvalue of M^-1 K at rest of the
    region of each depth band and below (lam_bands[0], ``lam_el``: the whole ball's); t_device (1,),
    t_buf (CHUNK,) float64 [s] and dt_buf (CHUNK,) [s]: the clock and its per-step record;
    initial_height [m]: z of the ball's centre at t = 0; frames: trajectory buffers (only when the
    scene saves positions); spectrum_terms: the elastic terms the stable step is measured on (a
    term's glassy_elastic where one declares it); pool: the gelparticles.threads.LaunchPool of
    run.threads > 1 (None on one thread)."""

    scene: Scene
    model: Model
    state: State
    terms: list[Term]
    elastic: Term
    reaction: Term
    control: StepControl
    observables: Observables
    dt0: float
    dt_crit: float
    fixed_dt: float
    lam_bands: list
    t_device: wp.array
    t_buf: wp.array
    dt_buf: wp.array
    build_time_s: float
    initial_height: float = 0.0
    frames: dict | None = None
    kernels: object = field(repr=False, default=None)
    spectrum_terms: list | None = None
    pool: object = field(repr=False, default=None)

    def close(self):
        """Stop the launch threads of run.threads > 1 (also done when the Simulation is collected)."""
        if self.pool is not None:
            self.pool.close()

    @property
    def lam_el(self) -> float:
        """The whole ball's largest eigenvalue of M^-1 K at rest [1/s^2]."""
        return self.lam_bands[0]

    @property
    def active_terms(self) -> list[str]:
        return [t.name for t in self.terms]

    @property
    def adaptive(self) -> bool:
        return self.scene.run.adaptive and self.fixed_dt <= 0

    def describe(self) -> dict:
        """The dry-run report of the built scene (SI; nondimensional keys end in _nd)."""
        s = self.scene
        tau = s.scales.time
        return {
            "scene": s.name, "resolved": s.resolved(), "material": s.material.model,
            "dt_silling_askari": silling_askari_dt(self.model),
            "resolution": s.lattice.resolution, "horizon": s.lattice.horizon,
            "points": s.lattice.points, "seed": s.lattice.seed,
            "particles": self.model.count, "bonds": self.model.lattice.bond_count,
            "dt": self.dt0, "dt_critical": self.dt_crit, "dt_nd": self.dt0 / tau,
            "safety": s.run.safety, "adaptive": self.adaptive,
            "estimated_steps": int(math.ceil(expected_duration(s) / self.dt0)),
            "active_terms": self.active_terms, "observables": self.observables.names,
            "trajectory_buffer": self.frames is not None, "precision": s.run.precision,
            "device": self.model.device,
        }


def silling_askari_dt(model) -> float:
    """The usual peridynamic stable-step estimate (Silling & Askari 2005) for comparison [s]:
    dt = sqrt(2 rho / sum_j V_j c / |xi_j|), c = 18 K / (pi delta^4), over an interior particle."""
    lat = model.lattice
    lam, mu = model.lame
    K = lam + 2.0 * mu / 3.0
    i = lat.interior_index()
    nb = lat.neighbors[lat.offsets[i]:lat.offsets[i + 1]]
    L = np.linalg.norm(lat.positions[nb] - lat.positions[i], axis=1)
    c = 18.0 * K / (math.pi * lat.horizon**4)
    return float(math.sqrt(2.0 * model.density / np.sum(lat.volumes[nb] * c / L)))


def build(scene: Scene) -> Simulation:
    """Lattice, model, terms, observables and the stable time step for ``scene`` (no stepping)."""
    t0 = time.perf_counter()
    check_size(scene)
    run = scene.run
    device = run.device
    if device != "cpu":
        if not any(str(d).startswith("cuda") for d in wp.get_devices()):
            raise SceneError(f"run.device = {device!r}: no CUDA device available (use \"cpu\")")
    try:
        lat = build_lattice(scene.ball.radius, scene.lattice.resolution, scene.lattice.horizon,
                            points=scene.lattice.points, seed=scene.lattice.seed)
    except ValueError as err:       # a point set the model cannot use: one line naming the key
        raise SceneError(str(err)) from None
    if any(scene.lattice.rotation):
        # a rigid rotation of the reference ball about its centre (bonds and volumes unchanged)
        rot = Rotation.from_euler("xyz", scene.lattice.rotation, degrees=True).as_matrix()
        lat.positions[:] = lat.positions @ rot.T
    try:
        model = build_model(lat, scene.youngs_modulus, scene.density, scene.poissons_ratio, device, run.precision)
    except ValueError as err:
        raise SceneError(f"lattice.horizon = {scene.lattice.horizon}: {err}") from None
    k = kernels_loader.get(model.scalar)
    control = StepControl.create(model.scalar, device)
    # run.threads > 1: the worker threads the elastic term's launches are split over
    pool = LaunchPool(scene.threads) if scene.threads > 1 else None
    terms = build_terms(scene, model, CHUNK, control, pool=pool)
    elastic_terms = [t for t in terms if t.elastic]
    reactions = [t for t in terms if t.reaction]
    if len(reactions) != 1:
        raise SceneError(f"a scene needs exactly one term that carries the ground reaction, got "
                         f"{[t.name for t in reactions]}")
    # a term with a glassy stiffness of its own (the viscoelastic branches) stands in for the
    # elastic terms in the spectrum: the step must resolve the gel's high-frequency modulus
    glassy = [t.glassy_elastic for t in terms if t.glassy_elastic is not None]
    spectrum_terms = glassy[:1] or elastic_terms
    lam_max = stable_frequency_sq(model, spectrum_terms)
    # the largest frequency^2 at rest of each depth band's region (the band and all deeper ones,
    # the shallower particles held): the banded stable-step bound scales each by its own stiffening
    lam_bands = [lam_max]
    nb = max((getattr(t, "bands", 1) for t in elastic_terms), default=1)
    for d in STEP_BANDS_H[:nb - 1]:
        free = model.depth_host >= d * model.spacing
        lam_k = stable_frequency_sq(model, spectrum_terms, free=free) if free.sum() > 1 else 0.0
        lam_bands.append(min(lam_k, lam_bands[-1]))
    # contact-like terms add at most k_c/m to the spectrum (Weyl); Verlet is stable for omega dt < 2
    omega2 = lam_max + sum(t.nominal_stiffness for t in terms) / model.particle_mass
    dt_crit = 2.0 / math.sqrt(omega2)
    fixed = float(run.dt) if run.dt else 0.0
    dt0 = fixed if fixed > 0 else run.safety * dt_crit
    control.dt.assign(np.array([dt0]))
    # place the ball above the activation height: lowest particle at 2 g_hat + 1e-3 h, so that the
    # contact's step proposals (active within 2 g_hat) see every particle before it meets the barrier
    zmin = lat.positions[:, 2].min()
    z_c = 2.0 * reactions[0].g_hat + 1e-3 * model.spacing - zmin
    state = State.at_rest(model, offset=(0.0, 0.0, z_c), velocity=(0.0, 0.0, -scene.velocity))
    observables = Observables(model, terms, CHUNK // run.observe_every + 2)
    elastic = elastic_terms[0]
    sim = Simulation(
        scene=scene, model=model, state=state, terms=terms, elastic=elastic, reaction=reactions[0],
        control=control, observables=observables, dt0=dt0, dt_crit=dt_crit, fixed_dt=fixed, lam_bands=lam_bands,
        t_device=wp.zeros(1, dtype=wp.float64, device=device),
        t_buf=wp.zeros(CHUNK, dtype=wp.float64, device=device),
        dt_buf=wp.zeros(CHUNK, dtype=model.scalar, device=device),
        build_time_s=time.perf_counter() - t0, kernels=k, initial_height=float(z_c),
        spectrum_terms=spectrum_terms, pool=pool,
    )
    if pool is not None:
        weakref.finalize(sim, pool.close)
    if run.save_every > 0:
        # trajectory buffers exist only when the scene asks for positions
        nf = CHUNK // run.save_every + 1
        sim.frames = {"pos": wp.zeros((nf, model.count), dtype=k.vec3, device=device),
                      "vel": wp.zeros((nf, model.count), dtype=k.vec3, device=device),
                      "J": wp.zeros((nf, model.count), dtype=model.scalar, device=device)}
    return sim
