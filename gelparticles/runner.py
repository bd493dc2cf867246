"""Run a built scene: the chunked loop, its guards and stop rule, and ``simulate()``, the driver
that builds, runs and assembles the Result.

The loop runs in chunks of ``CHUNK`` steps. Inside a chunk there is no host<->device traffic: the
time step lives in a device scalar, F(t) is summed by the reaction term into a chunk buffer, and the
observables are reduced into preallocated rows. Between chunks the buffers are copied to the host
once, the guards are checked and the stop rule (the ball has left the ground) is evaluated.
"""
from __future__ import annotations

import contextlib
import os
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import warp as wp
from tqdm import tqdm

from . import signals
from .build import CHUNK, Simulation, build, expected_duration
from .observables import KINETIC_COLUMNS
from .provenance import provenance
from .result import RELIABLE_RESOLUTION, UNTIL, Result, first_peak_of_prefix
from .scene import Scene, SceneError
from .stepper import Stepper

#: stop rule: no ground force for this long [tau_c] while the mass centre rises ...
TAKEOFF_QUIET_ND = 0.05
#: ... and is back above this fraction of its height at first contact
TAKEOFF_HEIGHT = 0.8


@dataclass
class RawRecord:
    """Host-side records of a run (SI). Per step: t, dt, F. Per observation: t_obs, obs rows
    (n, ncol) with column names ``names`` and the energy columns ``energy_columns``."""

    names: list = field(default_factory=list)
    units: dict = field(default_factory=dict)
    energy_columns: list = field(default_factory=list)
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
    initial_energy: float = float("nan")   # kinetic + weight above the ground at the start [J]


def _guard(obs: np.ndarray, rec: RawRecord, e0: float, h: float, tol: float, t_now: float) -> str | None:
    """The first guard a chunk's observation rows trip (its message), or None; sets rec.guard."""
    col = rec.names.index
    if np.any(obs[:, col("nonfinite")] > 0) or not np.all(np.isfinite(obs)):
        rec.guard = "nonfinite"
        return f"non-finite positions or velocities at t = {t_now:.4g} s"
    zmin = obs[:, col("min_z")].min()
    # a particle centre half a spacing below the ground: the particle is through the floor
    if zmin < -0.5 * h:
        rec.guard = "penetration"
        return (f"particle passed through the ground (z = {zmin / h:.3g} h) at t = {t_now:.4g} s; "
                "lower run.safety or run.dt")
    etot = sum(obs[:, col(n)] for n in rec.energy_columns)
    if np.max(etot) > e0 * (1.0 + tol):
        rec.guard = "energy_growth"
        return (f"total energy grew by {np.max(etot) / e0 - 1:.3g} (> run.energy_tolerance = {tol}) at "
                f"t = {t_now:.4g} s: time step too large?")
    return None


def capture_chunks() -> bool:
    """Whether the runner replays a captured graph for each chunk: on unless GELPARTICLES_NO_GRAPH
    is set (warp captures CPU and CUDA launches alike)."""
    return not os.environ.get("GELPARTICLES_NO_GRAPH")


def run_loop(sim: Simulation, record: RawRecord, progress=None, until: str = "rebound") -> tuple[str, str]:
    """Step until the ball has left the ground (or the duration / the cap is reached).

    Left the ground: no ground force for TAKEOFF_QUIET_ND tau_c while the mass centre moves up and
    is back above TAKEOFF_HEIGHT of its height at first contact (a pancake lifting off mid-impact
    is not a take-off).

    ``until = "first-peak"``: stop at the first look (every chunk) at which the first peak is final
    (gelparticles.result.first_peak_of_prefix), status "completed" with the message saying so.

    Returns (status, message): "completed", "ended_in_contact" (the duration or the cap ran out while
    the ball was still on the ground) or "stopped_by_guard" (record.guard names the guard).
    KeyboardInterrupt propagates after the current chunk's data were appended to ``record``.
    """
    scene, run, k = sim.scene, sim.scene.run, sim.kernels
    m, st, ob = sim.model, sim.state, sim.observables
    record.names, record.units, record.energy_columns = list(ob.names), dict(ob.units), list(ob.energy_columns)
    col = ob.index
    tau = scene.scales.time
    t_cap = run.duration if run.duration else run.max_duration_nd * tau
    every = run.observe_every
    M = scene.scales.mass
    z0 = st.x.numpy()[:, 2]
    # the energy the ball starts with (kinetic + weight above the ground): the guard's reference
    e0 = 0.5 * M * scene.velocity**2 + float(np.sum(m.lattice.volumes * scene.density * scene.gravity * z0))
    record.initial_energy = e0
    z_cm0 = float(np.sum(m.lattice.volumes * scene.density * z0)) / M
    reaction = sim.reaction.ground_force
    step = 0
    last_contact_t = None
    stepper = Stepper(sim)
    # a chunk's launches are the same from the second chunk on wherever the observation and frame
    # intervals divide CHUNK: they are captured once as a graph and replayed (warp's CPU graphs),
    # which saves the Python and launch overhead of every step; F(t) is the same bit for bit
    # (one thread: the split launches of run.threads > 1 are made from several threads, which one
    # graph does not capture; a signal is then taken at the end of the chunk, once every thread is idle)
    replay = (capture_chunks() and sim.pool is None and CHUNK % every == 0
              and (sim.frames is None or CHUNK % run.save_every == 0))
    hold = signals.deferred if sim.pool is not None else contextlib.nullcontext
    graph = None

    def sample(s_i, row, frame):
        """The launches after step ``s_i``: its observation row ``row`` and its frame ``frame``
        where the intervals fall on it. Returns (observed, framed)."""
        observed = s_i % every == 0
        framed = sim.frames is not None and s_i % run.save_every == 0
        if observed:
            ob.record(st, row)
        if framed:
            fr = sim.frames
            wp.launch(k.save_frame, m.count, device=m.device, inputs=[st.x, st.v, sim.elastic.J, frame],
                      outputs=[fr["pos"], fr["vel"], fr["J"]])
        return observed, framed

    def chunk_launches(step0):
        """The launches of one chunk from step ``step0`` (what a captured graph replays)."""
        rows, nfr = 0, 0
        for slot in range(CHUNK):
            stepper.step(slot, step0 + slot)
            observed, framed = sample(step0 + slot + 1, rows, nfr)
            rows, nfr = rows + observed, nfr + framed

    while True:
        reaction.zero_()
        ob.reset()
        rows, obs_slots, frame_slots, done = 0, [], [], 0

        def book(slot, s_i, observed, framed):
            nonlocal rows
            if observed:
                record.step_obs.append(s_i)
                obs_slots.append(slot)
                rows += 1
            if framed:
                frame_slots.append((slot, s_i))
        try:
            if replay and step > 0 and graph is None:
                try:
                    with wp.ScopedCapture(device=m.device) as cap:
                        chunk_launches(step)
                    graph = cap.graph
                except Exception:       # a warp without graphs on this device: launch by launch
                    replay = False
            if replay and step > 0:
                # a signal during the replay is taken once the chunk's bookkeeping is done, so the
                # record matches the state the replay left
                with signals.deferred():
                    wp.capture_launch(graph)
                    for slot in range(CHUNK):
                        s_i = step + slot + 1
                        book(slot, s_i, s_i % every == 0, sim.frames is not None and s_i % run.save_every == 0)
                    step += CHUNK
                    done = CHUNK
            else:
                with hold():
                    for slot in range(CHUNK):
                        stepper.step(slot, step)
                        step += 1
                        done = slot + 1
                        book(slot, step, *sample(step, rows, len(frame_slots)))
        finally:
            n = done
            t_chunk = sim.t_buf.numpy()[:n].copy()
            record.t.append(t_chunk)
            record.dt.append(sim.dt_buf.numpy()[:n].astype(np.float64))
            record.force.append(reaction.numpy()[:n].astype(np.float64))
            record.steps.append(np.arange(step - n + 1, step + 1))
            obs = ob.obs.numpy()[:rows].copy()
            record.obs.append(obs)
            record.t_obs.append(t_chunk[obs_slots[:rows]])
            if sim.frames is not None and frame_slots:
                nfr = len(frame_slots)
                record.frame_steps.extend(s for _, s in frame_slots)
                record.frame_t.extend(float(t_chunk[sl]) for sl, _ in frame_slots)
                record.frame_pos.append(sim.frames["pos"].numpy()[:nfr].copy())
                record.frame_vel.append(sim.frames["vel"].numpy()[:nfr].copy())
                record.frame_J.append(sim.frames["J"].numpy()[:nfr].copy())
        t_now = float(t_chunk[-1])
        if progress is not None:
            progress(t_now, t_cap)
        if rows:
            msg = _guard(obs, record, e0, m.spacing, run.energy_tolerance, t_now)
            if msg:
                return "stopped_by_guard", msg
        if until == "first-peak":
            fp = first_peak_of_prefix(scene, np.concatenate(record.t), np.concatenate(record.force))
            if fp is not None:
                return "completed", (f"stopped at the first peak (until = first-peak): F/Fc = {fp[1]:.5g} at "
                                     f"s = {fp[0]:.4g}, the run's look at s = {(t_now - _first_contact(record)) / tau:.4g}")
        on = np.nonzero(record.force[-1] > 0)[0]
        if len(on):
            last_contact_t = float(t_chunk[on[-1]])
        in_contact = len(on) > 0 and on[-1] == len(record.force[-1]) - 1   # the chunk's last step
        if run.duration:
            if t_now >= run.duration:
                if in_contact:
                    return "ended_in_contact", (f"run.duration = {run.duration:.4g} s ended with the ball still on the "
                                                "ground: F(t) is cut off, and the summary is not a whole impact")
                break
        elif last_contact_t is not None and t_now - last_contact_t > TAKEOFF_QUIET_ND * tau and rows:
            if obs[-1, col("momentum_z")] > 0 and obs[-1, col("mass_moment_z")] / M > TAKEOFF_HEIGHT * z_cm0:
                break
        if t_now >= t_cap:
            if not run.duration:
                if in_contact:
                    return "ended_in_contact", (f"reached the cap run.max_duration_nd = {run.max_duration_nd} tau_c "
                                                "with the ball still on the ground")
                return "completed", f"reached the cap run.max_duration_nd = {run.max_duration_nd} tau_c"
            break
    return "completed", ""


def _first_contact(record: RawRecord) -> float:
    """The time [s] of the record's first step with a ground force."""
    for t, f in zip(record.t, record.force):
        on = np.nonzero(f > 0)[0]
        if len(on):
            return float(t[on[0]])
    return 0.0


def from_record(sim: Simulation, record: RawRecord, status: str, message: str, wall: float,
                until: str = "rebound") -> Result:
    """Assemble a Result from the host records of a run (time 0 at first contact)."""
    scene = sim.scene
    M = scene.scales.mass
    cat = lambda xs: np.concatenate(xs) if xs else np.zeros(0)  # noqa: E731
    t, force, dt = cat(record.t), cat(record.force), cat(record.dt)
    steps = cat(record.steps).astype(np.int64)
    names = record.names or list(sim.observables.names)
    obs = np.concatenate(record.obs) if record.obs else np.zeros((0, len(names)))
    col = lambda n: obs[:, names.index(n)]  # noqa: E731
    t_obs = cat(record.t_obs)
    on = np.nonzero(force > 0)[0]
    t_first = float(t[on[0]]) if len(on) else 0.0
    params = dict(scene.resolved())
    params.update({f"provenance_{k}": v for k, v in provenance(scene).items()})
    # the instant the undeformed sphere of radius R would touch the floor, on this result's clock
    params["touch_time"] = (sim.initial_height - scene.ball.radius) / scene.velocity - t_first
    g = sim.reaction
    params.update({"particles": sim.model.count, "bonds": sim.model.lattice.bond_count, "dt": sim.dt0,
                   "dt_critical": sim.dt_crit, "resolution": scene.lattice.resolution,
                   "horizon": scene.lattice.horizon, "material": scene.material.model,
                   "active_terms": ",".join(sim.active_terms), "precision": scene.run.precision,
                   "device": sim.model.device, "ground_kappa": g.kappa, "ground_activation_distance": g.g_hat,
                   "contact_radius": g.contact_radius, "initial_energy": record.initial_energy, "until": until,
                   "energy_columns": ",".join(n for n in record.energy_columns if n not in KINETIC_COLUMNS)})
    traj = None
    if record.frame_pos:
        traj = {"step": np.asarray(record.frame_steps, dtype=np.int64),
                "time": np.asarray(record.frame_t) - t_first,
                "position": np.concatenate(record.frame_pos).astype(np.float64),
                "velocity": np.concatenate(record.frame_vel).astype(np.float64),
                "J": np.concatenate(record.frame_J).astype(np.float64)}
    energies = {n: col(n) for n in params["energy_columns"].split(",") if n}
    return Result(
        scene=scene, params=params, t=t - t_first, force=force, dt=dt, steps=steps,
        t_obs=t_obs - t_first, step_obs=np.asarray(record.step_obs[:len(t_obs)], dtype=np.int64),
        k_vertical=col("kinetic_energy_vertical"), k_lateral=col("kinetic_energy_lateral"), energies=energies,
        z_cm=col("mass_moment_z") / M, vz_cm=col("momentum_z") / M,
        spreading_radius=col("radial_extent") + 0.5 * sim.model.spacing,
        min_J=col("min_J") if "min_J" in names else np.ones(len(t_obs)), min_z=col("min_z"),
        guard=record.guard, status=status, status_message=message, wall_time_s=wall, trajectory=traj,
    )


class ResolutionWarning(UserWarning):
    """A run below the resolution the studies validate (gelparticles.result.RELIABLE_RESOLUTION)."""


#: its message, as a pattern for the filters of the callers that report the reliability themselves
LOW_RESOLUTION_MESSAGE = r"lattice\.resolution = \d+ < \d+, the validated resolution"


def simulate(scene: Scene, progress: bool = False, out=None, on_start=None, until: str = "rebound") -> Result:
    """Build and run ``scene``; optionally write the H5MD result to ``out``. Ctrl-C or a guard ends
    the run early with everything computed so far (status ``interrupted`` / ``stopped_by_guard``).
    ``on_start(sim)`` is called once the scene is built, just before the first step. ``until``:
    ``"rebound"`` (the whole impact) or ``"first-peak"`` (stop once the first peak is final;
    gelparticles.result.UNTIL)."""
    if until not in UNTIL:
        raise ValueError(f"until = {until!r}: one of {', '.join(UNTIL)}")
    if scene.lattice.resolution < RELIABLE_RESOLUTION:
        # once a place in the caller's code (Python's warning filter); the command line reports
        # the reliability itself and does not show it
        warnings.warn(f"lattice.resolution = {scene.lattice.resolution} < {RELIABLE_RESOLUTION}, the validated "
                      "resolution: the result's reliability is unvalidated", ResolutionWarning, stacklevel=2)
    if until != "rebound" and scene.run.duration:
        raise SceneError(f"run.duration = {scene.run.duration}: a fixed duration and until = {until!r} both say "
                         "when to stop; give one")
    t0 = time.perf_counter()
    sim = build(scene)
    if on_start is not None:
        on_start(sim)
    record = RawRecord()
    bar = cb = None
    if progress:
        est = expected_duration(scene)
        bar = tqdm(total=100, unit="%", desc=scene.name, leave=False, mininterval=0.5)

        def cb(t_now, t_cap):
            bar.n = min(99, int(100 * t_now / est))
            bar.refresh()
    status, message = "completed", ""
    try:
        # run.threads > 1: this thread pinned to the first of the run's cores while it steps
        with sim.pool.pinned() if sim.pool is not None else contextlib.nullcontext():
            status, message = run_loop(sim, record, progress=cb, until=until)
    except KeyboardInterrupt as err:        # Ctrl-C, or SIGTERM (gelparticles.signals)
        status, message = "interrupted", signals.message(err)
    finally:
        sim.close()
        if bar is not None:
            bar.close()
    # a signal from here on is taken once the file is written (it then ends the caller's work)
    with signals.deferred():
        res = from_record(sim, record, status, message, time.perf_counter() - t0, until)
        if out is not None:
            try:
                res.saved_to = str(res.save(out))
            except OSError as err:
                # nothing computed is lost: the result goes to the current folder, and the caller is told
                rescue = Path.cwd() / f"gelparticles-unsaved-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}.h5"
                res.saved_to = str(res.save(rescue))
                res.save_error = f"could not write {out} ({err.strerror or err}); the result is in {res.saved_to}"
    return res
