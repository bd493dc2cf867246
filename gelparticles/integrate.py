"""Build a scene into Model + State + terms, and run the velocity-Verlet loop.

The loop runs in chunks of ``CHUNK`` steps. Inside a chunk there is no host<->device traffic: the
time step lives in a device array (re-estimated there every ``ADAPT_EVERY`` steps), F(t) is summed
by the contact kernel into a chunk buffer, and the observables are reduced into preallocated rows.
Between chunks the buffers are copied to the host once, the guards are checked and the stop
condition (ball has left the ground) is evaluated.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import warp as wp

from . import kernels_loader
from .lattice import build_lattice
from .model import Model, State, build_model
from .scene import Scene, SceneError
from .terms import build_terms, stable_frequency_sq

CHUNK = 256
ADAPT_EVERY = 4
#: V/c_d above which the run warns: the impact is then no longer "slow" compared with the
#: gel's dilatational waves (the gels of the paper have V/c_d < 0.1; see README).
WAVE_SPEED_WARN = 0.2
OBS_NAMES = ["kinetic_energy_vertical", "kinetic_energy_lateral", "elastic_energy", "contact_energy",
             "mass_moment_z", "momentum_z", "radial_extent", "min_J", "min_z", "nonfinite",
             "gravity_energy"]


class GuardStop(Exception):
    """Raised inside the loop when a guard stops the run; ``.guard`` names it."""

    def __init__(self, guard: str, message: str):
        super().__init__(message)
        self.guard = guard


@dataclass
class Simulation:
    """A built scene: everything needed to step it."""

    scene: Scene
    model: Model
    state: State
    terms: list
    elastic: object
    ground: object
    dt_array: wp.array
    dt0: float
    dt_crit: float
    fixed_dt: float
    lam_el: float
    t_device: wp.array
    t_buf: wp.array
    dt_buf: wp.array
    obs: wp.array
    obs_init: wp.array
    build_time_s: float
    initial_height: float = 0.0
    """z of the ball's centre at t = 0 [m]."""
    frames: dict | None = None
    kernels: object = field(repr=False, default=None)

    @property
    def active_terms(self) -> list[str]:
        return [t.name for t in self.terms]

    @property
    def adaptive(self) -> bool:
        return self.scene.run.adaptive and self.fixed_dt <= 0

    def describe(self) -> dict:
        s = self.scene
        r = s.resolved()
        tau = s.scales.time
        t_end = s.run.duration if s.run.duration else None
        est_steps = None
        if t_end:
            est_steps = int(math.ceil(t_end / self.dt0))
        else:
            from .reduced import affine_impact, hertz_impact

            v = s.velocity_nd
            tc = min(hertz_impact(v).contact_time_nd, affine_impact(v).contact_time_nd) if v < 5 else 2.5
            est_steps = int(math.ceil(1.3 * tc * tau / self.dt0))
        return {
            "scene": s.name, "resolved": r, "material": s.material.model,
            "dt_silling_askari": silling_askari_dt(self.model),
            "resolution": s.lattice.resolution, "horizon": s.lattice.horizon,
            "points": s.lattice.points, "seed": s.lattice.seed,
            "particles": self.model.count, "bonds": self.model.lattice.bond_count,
            "dt": self.dt0, "dt_critical": self.dt_crit, "dt_nd": self.dt0 / tau,
            "safety": s.run.safety, "adaptive": self.adaptive, "estimated_steps": est_steps,
            "active_terms": self.active_terms, "observables": OBS_NAMES_PUBLIC,
            "trajectory_buffer": self.frames is not None, "precision": s.run.precision,
            "device": self.model.device,
        }


OBS_NAMES_PUBLIC = ["ground_force", "time_step", "kinetic_energy_vertical", "kinetic_energy_lateral",
                    "elastic_energy", "contact_energy", "total_energy", "alpha", "spreading_radius", "min_J"]


def silling_askari_dt(model) -> float:
    """The usual peridynamic stable-step estimate (Silling & Askari 2005) for comparison [s]:
    dt = sqrt(2 rho / sum_j V_j c / |xi_j|), c = 18 K / (pi delta^4), over an interior particle."""
    lat = model.lattice
    lam, mu = model.lame
    K = lam + 2.0 * mu / 3.0
    i = int(np.argmax(lat.neighbor_counts()))
    nb = lat.neighbors[lat.offsets[i]:lat.offsets[i + 1]]
    L = np.linalg.norm(lat.positions[nb] - lat.positions[i], axis=1)
    c = 18.0 * K / (math.pi * lat.horizon**4)
    return float(math.sqrt(2.0 * model.density / np.sum(lat.volumes[nb] * c / L)))


def build(scene: Scene) -> Simulation:
    """Lattice, model, terms and the stable time step for ``scene`` (no stepping)."""
    t0 = time.perf_counter()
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
        from scipy.spatial.transform import Rotation

        rot = Rotation.from_euler("xyz", scene.lattice.rotation, degrees=True).as_matrix()
        lat.positions[:] = lat.positions @ rot.T
    try:
        model = build_model(lat, scene.youngs_modulus, scene.density, scene.poissons_ratio, device, run.precision)
    except ValueError as err:
        raise SceneError(f"lattice.horizon = {scene.lattice.horizon}: {err}") from None
    k = kernels_loader.get(model.scalar)
    dt_array = wp.zeros(1, dtype=model.scalar, device=device)
    elastic, ground, terms = build_terms(scene, model, CHUNK, dt_array)
    elastic_terms = [elastic]
    lam_max = stable_frequency_sq(model, elastic_terms)
    # contact adds at most k_c/m to the spectrum (Weyl); Verlet is stable for omega dt < 2
    omega2 = lam_max + ground.nominal_stiffness / model.particle_mass
    omega = math.sqrt(omega2)
    dt_crit = 2.0 / omega
    fixed = float(run.dt) if run.dt else 0.0
    dt0 = fixed if fixed > 0 else run.safety * dt_crit
    dt_array.assign(np.array([dt0]))
    # place the ball above the activation height: lowest particle at 2 g_hat + 1e-3 h, so that the
    # contact's step proposals (active within 2 g_hat) see every particle before it meets the barrier
    zmin = lat.positions[:, 2].min()
    z_c = 2.0 * ground.g_hat + 1e-3 * model.spacing - zmin
    state = State.at_rest(model, offset=(0.0, 0.0, z_c), velocity=(0.0, 0.0, -scene.velocity))
    n_rows = CHUNK // run.observe_every + 2
    init = np.zeros((n_rows, len(OBS_NAMES)))
    init[:, 7] = np.inf
    init[:, 8] = np.inf
    obs_init = wp.array(init, dtype=wp.float64, device=device)
    sim = Simulation(
        scene=scene, model=model, state=state, terms=terms, elastic=elastic, ground=ground,
        dt_array=dt_array, dt0=dt0, dt_crit=dt_crit, fixed_dt=fixed, lam_el=lam_max,
        t_device=wp.zeros(1, dtype=wp.float64, device=device),
        t_buf=wp.zeros(CHUNK, dtype=wp.float64, device=device),
        dt_buf=wp.zeros(CHUNK, dtype=model.scalar, device=device),
        obs=wp.zeros((n_rows, len(OBS_NAMES)), dtype=wp.float64, device=device), obs_init=obs_init,
        build_time_s=time.perf_counter() - t0, kernels=k, initial_height=float(z_c),
    )
    if run.save_every > 0:
        # trajectory buffers exist only when the scene asks for positions
        nf = CHUNK // run.save_every + 1
        sim.frames = {"pos": wp.zeros((nf, model.count), dtype=k.vec3, device=device),
                      "vel": wp.zeros((nf, model.count), dtype=k.vec3, device=device),
                      "J": wp.zeros((nf, model.count), dtype=model.scalar, device=device)}
    return sim


def _forces(sim: Simulation, slot: int):
    st, m = sim.state, sim.model
    st.f.zero_()
    for t in sim.terms:
        t.apply(m, st, slot)


def _observe(sim: Simulation, row: int):
    m, st, el, g = sim.model, sim.state, sim.elastic, sim.ground
    wp.launch(sim.kernels.observe, m.count, device=m.device,
              inputs=[st.x, st.v, m.mass, m.vol, el.psi, el.e_extra, g.e_c, el.J,
                      m.scalar(sim.scene.gravity), int(row)], outputs=[sim.obs])


class Stepper:
    """One velocity-Verlet step of a built Simulation, entirely on the device:

        [every ADAPT_EVERY steps: stiffening of F -> elastic part of omega^2]
        v += dt/2 f/m; x += dt v; f = sum of the terms; v += dt/2 f/m; t += dt; dt <- adapt

    Creating it sets the first step and computes the initial forces."""

    def __init__(self, sim: Simulation):
        self.sim = sim
        m, g, k = sim.model, sim.ground, sim.kernels
        run = sim.scene.run
        dt_fixed = m.scalar(sim.fixed_dt if sim.fixed_dt > 0 else (0.0 if sim.adaptive else sim.dt0))
        # the floor of the adaptive step: the barrier where it carries a pressure E (a fixed step
        # keeps the nominal, stiffer one of dt_crit)
        floor = g.working_stiffness if sim.adaptive and not sim.fixed_dt else g.nominal_stiffness
        self.adapt_args = [g.w2_el, m.scalar(floor / m.particle_mass), m.scalar(run.safety), dt_fixed]
        self.adapt_out = [g.dt_next, sim.dt_array]
        self.rate_args = [sim.elastic.s_max, m.scalar(sim.lam_el)]
        wp.launch(k.elastic_rate, 1, device=m.device, inputs=self.rate_args, outputs=[g.w2_el])
        wp.launch(k.adapt_dt, 1, device=m.device, inputs=self.adapt_args, outputs=self.adapt_out)
        _forces(sim, 0)

    def step(self, slot: int, step_index: int):
        """Advance one step; the ground force of this step goes to slot ``slot`` of the chunk buffer."""
        sim = self.sim
        m, st, k, g, d = sim.model, sim.state, sim.kernels, sim.ground, sim.model.device
        if sim.adaptive and step_index % ADAPT_EVERY == 0:
            sim.elastic.stiffening(m)
            wp.launch(k.elastic_rate, 1, device=d, inputs=self.rate_args, outputs=[g.w2_el])
        wp.launch(k.kick_drift, m.count, device=d, inputs=[st.f, m.inv_mass, sim.dt_array], outputs=[st.v, st.x])
        _forces(sim, slot)
        wp.launch(k.kick, m.count, device=d, inputs=[st.f, m.inv_mass, sim.dt_array], outputs=[st.v])
        wp.launch(k.clock, 1, device=d, inputs=[sim.dt_array, slot], outputs=[sim.t_device, sim.t_buf, sim.dt_buf])
        wp.launch(k.adapt_dt, 1, device=d, inputs=self.adapt_args, outputs=self.adapt_out)


@dataclass
class RawRecord:
    """Host-side records of a run (SI). Per step: t, dt, F. Per observation: t_obs, obs (n, 11)."""

    t: list = field(default_factory=list)
    dt: list = field(default_factory=list)
    force: list = field(default_factory=list)
    steps: list = field(default_factory=list)
    t_obs: list = field(default_factory=list)
    step_obs: list = field(default_factory=list)
    obs: list = field(default_factory=list)
    frame_steps: list = field(default_factory=list)
    frame_t: list = field(default_factory=list)
    frame_pos: list = field(default_factory=list)
    frame_vel: list = field(default_factory=list)
    frame_J: list = field(default_factory=list)
    guard: str = ""


def run_loop(sim: Simulation, record: RawRecord, progress=None, on_chunk=None) -> tuple[str, str]:
    """Step until the ball has left the ground (or the duration / the cap is reached).

    Left the ground: no ground force for 0.05 tau_c while the mass centre moves up and is back
    above 0.8 of its height at first contact.

    Returns (status, message). Raises nothing for guards (status ``stopped_by_guard``);
    KeyboardInterrupt propagates after the current chunk's data were appended to ``record``.
    """
    scene = sim.scene
    run = scene.run
    k = sim.kernels
    m, st = sim.model, sim.state
    tau = scene.scales.time
    t_cap = run.duration if run.duration else run.max_duration_nd * tau
    every = run.observe_every
    h = m.spacing
    # the energy the ball starts with (kinetic + weight above the ground): the guard's reference
    e0 = 0.5 * scene.scales.mass * scene.velocity**2 + float(
        np.sum(m.lattice.volumes * scene.density * scene.gravity * st.x.numpy()[:, 2]))
    M = scene.scales.mass
    z_cm0 = float(np.sum(m.lattice.volumes * scene.density * st.x.numpy()[:, 2])) / M
    step = 0
    contact_seen = False
    last_contact_t = None
    after_window = 0.05 * tau
    stepper = Stepper(sim)
    sim.ground.ground_force.zero_()
    status, message = "completed", ""
    while True:
        sim.ground.ground_force.zero_()
        wp.copy(sim.obs, sim.obs_init)
        rows = 0
        obs_slots = []
        frame_slots = []
        slot = -1
        done = 0
        try:
            for slot in range(CHUNK):
                stepper.step(slot, step)
                step += 1
                done = slot + 1
                if step % every == 0:
                    _observe(sim, rows)
                    record.step_obs.append(step)
                    obs_slots.append(slot)
                    rows += 1
                if sim.frames is not None and step % run.save_every == 0:
                    fr = sim.frames
                    wp.launch(k.save_frame, m.count, device=m.device,
                              inputs=[st.x, st.v, sim.elastic.J, len(frame_slots)],
                              outputs=[fr["pos"], fr["vel"], fr["J"]])
                    frame_slots.append((slot, step))
        finally:
            n = done
            t_chunk = sim.t_buf.numpy()[:n].copy()
            record.t.append(t_chunk)
            record.dt.append(sim.dt_buf.numpy()[:n].astype(np.float64))
            record.force.append(sim.ground.ground_force.numpy()[:n].astype(np.float64))
            record.steps.append(np.arange(step - n + 1, step + 1))
            obs = sim.obs.numpy()[:rows].copy()
            record.obs.append(obs)
            record.t_obs.append(t_chunk[obs_slots[:rows]])
            if sim.frames is not None and frame_slots:
                nfr = len(frame_slots)
                record.frame_steps.extend(s for _, s in frame_slots)
                record.frame_t.extend(float(t_chunk[sl]) for sl, _ in frame_slots)
                record.frame_pos.append(sim.frames["pos"].numpy()[:nfr].copy())
                record.frame_vel.append(sim.frames["vel"].numpy()[:nfr].copy())
                record.frame_J.append(sim.frames["J"].numpy()[:nfr].copy())
        if progress is not None:
            progress(float(t_chunk[-1]), t_cap)
        if on_chunk is not None:
            on_chunk(record)
        # ---- guards ----
        if rows:
            if np.any(obs[:, 9] > 0) or not np.all(np.isfinite(obs[:, :9])):
                record.guard = "nonfinite"
                return "stopped_by_guard", f"non-finite positions or velocities at t = {t_chunk[-1]:.4g} s"
            zmin = obs[:, 8].min()
            # a particle centre half a spacing below the ground: the particle is through the floor
            if zmin < -0.5 * h:
                record.guard = "penetration"
                return ("stopped_by_guard",
                        f"particle passed through the ground (z = {zmin / h:.3g} h) at t = {t_chunk[-1]:.4g} s; "
                        "lower run.safety or run.dt")
            etot = obs[:, 0] + obs[:, 1] + obs[:, 2] + obs[:, 3] + obs[:, 10]
            if np.max(etot) > e0 * (1.0 + run.energy_tolerance):
                record.guard = "energy_growth"
                return ("stopped_by_guard",
                        f"total energy grew by {np.max(etot) / e0 - 1:.3g} (> run.energy_tolerance = "
                        f"{run.energy_tolerance}) at t = {t_chunk[-1]:.4g} s: time step too large?")
        fz = record.force[-1]
        on = np.nonzero(fz > 0)[0]
        if len(on):
            contact_seen = True
            last_contact_t = float(t_chunk[on[-1]])
        t_now = float(t_chunk[-1])
        if run.duration:
            if t_now >= run.duration:
                break
        elif contact_seen and last_contact_t is not None and t_now - last_contact_t > after_window:
            # left the ground: no contact for 0.05 tau_c, the mass centre moving up and back above
            # 0.8 of its height at first contact (a pancake lifting off mid-impact is not a take-off)
            vz = obs[-1, 5] if rows else 0.0
            zc = obs[-1, 4] / M if rows else 0.0
            if vz > 0 and zc > 0.8 * z_cm0:
                break
        if t_now >= t_cap:
            if not run.duration:
                status, message = "completed", f"reached the cap run.max_duration_nd = {run.max_duration_nd} tau_c"
            break
    return status, message
