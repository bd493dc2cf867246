"""Speed benchmarks: particle-steps and bond-visits per second of the force evaluation and of a
whole step, with peak memory. Each case runs in a fresh process (peak RSS is per process).

Definitions: a *force evaluation* is the elastic term (neo-Hookean deformation + force kernels);
the balls are cubic-lattice balls unless ``points = "shells"`` (``--points``); ``--vs-lammps`` runs
LAMMPS on the same points (and, with ``--impact``, on each impact's shell points);
a *step* is one velocity-Verlet step with every term of the scene and the observables at the
scene's rate. bond visits = 2 x bonds per force evaluation (ordered bond visits, whatever the bond loop).
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import warp as wp

from . import sweep
from .build import CHUNK, build
from .runner import simulate
from .scene import Scene
from .stepper import ADAPT_EVERY, Stepper
from .threads import available_cores


def resolution_for(particles: int) -> int:
    """Lattice resolution whose ball holds about ``particles`` particles: N ~ (4 pi/3) res^3."""
    return max(2, int(round((particles / (4.0 / 3.0 * math.pi)) ** (1.0 / 3.0))))


def run_case(resolution: int, repeats: int = 5, steps: int = 50, precision: str = "float32",
             device: str = "cpu", bond_loop: str = "auto", points: str = "cubic", threads: int = 1) -> dict:
    # the cubic lattice: the one LAMMPS runs in the comparison (same particles, bonds and horizon)
    scene = Scene.from_dict({"name": "bench", "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 1.0},
                             "lattice": {"resolution": resolution, "points": points},
                             "run": {"precision": precision, "device": device, "bond_loop": bond_loop,
                                     "threads": threads}})
    sim = build(scene)
    pin = sim.pool.pinned() if sim.pool is not None else contextlib.nullcontext()
    pin.__enter__()
    m, st = sim.model, sim.state
    d = m.device

    def sync():
        wp.synchronize_device(d)

    # force evaluation
    for _ in range(3):
        sim.elastic.apply(m, st)
    sync()
    f_times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.elastic.apply(m, st)
        sync()
        f_times.append((time.perf_counter() - t0) / steps)
    # whole step: the same Stepper as run_loop (without the host-side chunk bookkeeping)
    stepper = Stepper(sim)

    def step(i):
        stepper.step(i % CHUNK, i)

    for i in range(3):
        step(i)
    sync()
    s_times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for i in range(steps):
            step(i)
        sync()
        s_times.append((time.perf_counter() - t0) / steps)
    pin.__exit__(None, None, None)
    sim.close()
    n, b = m.count, m.lattice.bond_count
    f_med = sorted(f_times)[len(f_times) // 2]
    s_med = sorted(s_times)[len(s_times) // 2]
    return {"resolution": resolution, "particles": n, "bonds": b, "precision": precision, "device": d,
            "bond_loop": scene.bond_loop, "points": points, "seed": int(scene.lattice.seed),
            "horizon": float(scene.lattice.horizon), "threads": scene.threads,
            "force_time_min_s": min(f_times), "force_time_median_s": f_med,
            "step_time_min_s": min(s_times), "step_time_median_s": s_med,
            "force_particle_steps_per_s": n / min(f_times), "force_bond_visits_per_s": 2 * b / min(f_times),
            "step_particle_steps_per_s": n / min(s_times), "step_bond_visits_per_s": 2 * b / min(s_times),
            "peak_memory_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "repeats": repeats, "steps_per_repeat": steps}


def run_isolated(resolution: int, **kw) -> dict:
    """run_case in a fresh interpreter (clean peak memory)."""
    code = ("import json,sys; from gelparticles.bench import run_case; "
            f"print('BENCH'+json.dumps(run_case({resolution}, **{kw!r})))")
    p = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True)
    for line in p.stdout.splitlines():
        if line.startswith("BENCH"):
            return json.loads(line[5:])
    raise RuntimeError(f"bench case failed: {p.stderr.strip().splitlines()[-1] if p.stderr.strip() else p.returncode}")


def profile_case(resolution: int, repeats: int = 5, calls: int = 20, bond_loop: str = "auto",
                 points: str = "cubic", threads: int = 1) -> dict:
    """Wall time of each piece of a step (min of ``repeats`` x ``calls`` calls), weighted by how
    often a step runs it, against the measured step with observation and step adaptation at the
    scene's rates. Pieces: each term's ``apply``; the elastic energy and the other observable
    reductions (every run.observe_every steps); the stiffening measure (every ADAPT_EVERY steps);
    the Verlet kernels; the force reset. ``outside_share``: the part of the step no piece accounts
    for (launch overhead and Python)."""
    scene = Scene.from_dict({"name": "bench", "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 1.0},
                             "lattice": {"resolution": resolution, "points": points},
                             "run": {"bond_loop": bond_loop, "threads": threads}})
    sim = build(scene)
    if sim.pool is not None:
        sim.pool.pinned().__enter__()      # this thread on the pool's first core (the process ends after)
    m, st, k, c = sim.model, sim.state, sim.kernels, sim.control
    stepper = Stepper(sim)
    for i in range(8):
        stepper.step(i, i)
    every = scene.run.observe_every

    def timed(fn) -> float:
        fn()
        wp.synchronize_device(m.device)
        best = float("inf")
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(calls):
                fn()
            wp.synchronize_device(m.device)
            best = min(best, (time.perf_counter() - t0) / calls)
        return best

    rows = []

    def piece(name, fn, per_step):
        t = timed(fn)
        rows.append({"piece": name, "ms_per_call": 1e3 * t, "calls_per_step": per_step, "ms_per_step": 1e3 * t * per_step})
        return t

    for t in sim.terms:
        piece(f"term {t.name}: apply", lambda t=t: t.apply(m, st, 0), 1.0)
    e_terms = [t for t in sim.terms if t.energy_column]
    t_energy = sum(piece(f"term {t.name}: update_energy", lambda t=t: t.update_energy(m, st), 1.0 / every)
                   for t in e_terms)
    t_obs = timed(lambda: sim.observables.record(st, 0))
    # the reductions alone: the sampled record less the energies timed above (never below 0: on a
    # loaded machine the two timings' noise can exceed their difference)
    t_red = max(0.0, t_obs - t_energy)
    rows.append({"piece": "observable reductions", "ms_per_call": 1e3 * t_red,
                 "calls_per_step": 1.0 / every, "ms_per_step": 1e3 * t_red / every})
    for t in sim.terms:
        if t.elastic and t.s_max is not None:
            piece(f"term {t.name}: stiffening", lambda t=t: t.stiffening(m), 1.0 / ADAPT_EVERY)
    piece("kick_drift", lambda: wp.launch(k.kick_drift, m.count, device=m.device, inputs=[st.f, m.inv_mass, c.dt],
                                          outputs=[st.v, st.x]), 1.0)
    piece("kick", lambda: wp.launch(k.kick, m.count, device=m.device, inputs=[st.f, m.inv_mass, c.dt],
                                    outputs=[st.v]), 1.0)
    piece("force reset", lambda: st.f.zero_(), 1.0)
    piece("clock + adapt_dt", lambda: (
        wp.launch(k.clock, 1, device=m.device, inputs=[c.dt, 0], outputs=[sim.t_device, sim.t_buf, sim.dt_buf]),
        wp.launch(k.adapt_dt, 1, device=m.device, inputs=stepper.adapt_args, outputs=stepper.adapt_out)), 1.0)
    n = CHUNK

    def chunk():
        for i in range(n):
            stepper.step(i, i)
            if (i + 1) % every == 0:
                sim.observables.record(st, 0)
    best = float("inf")
    chunk()
    for _ in range(max(1, repeats // 2)):
        t0 = time.perf_counter()
        chunk()
        wp.synchronize_device(m.device)
        best = min(best, (time.perf_counter() - t0) / n)
    step_s = best
    parts = sum(r["ms_per_step"] for r in rows) / 1e3
    for r in rows:
        r["share"] = r["ms_per_step"] / (1e3 * step_s)
    return {"resolution": resolution, "particles": m.count, "bonds": m.lattice.bond_count, "threads": scene.threads,
            "bond_loop": scene.bond_loop, "points": points, "step_ms": 1e3 * step_s, "pieces": rows,
            "outside_share": max(0.0, 1.0 - parts / step_s)}


#: the scene of ``impact_case``: what users run (the shipped Fig. 2(c) gel at V/Vc = 1.0, nu = 0.499)
IMPACT_SETS = ["impact.velocity_ratio=1.0", "ball.poissons_ratio=0.499", "analysis.smoothing=0.33"]


def impact_case(resolution: int, threads: int = 1, repeats: int = 2) -> dict:
    """A whole default impact (shells, the constraint ground, observables, guards, the adaptive
    step) of the Fig. 2(c) scene at ``resolution`` on ``threads`` threads: particle-steps per second
    of the stepping (from the first step to the end, the build left out; min of ``repeats``), the
    build's and the whole run's wall time."""
    import warnings
    from .runner import ResolutionWarning
    scene = Scene.from_toml("fig2c", IMPACT_SETS + [f"lattice.resolution={resolution}", f"run.threads={threads}"])
    best = None
    for _ in range(repeats):
        started = {}
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ResolutionWarning)
            r = simulate(scene, on_start=lambda sim: started.setdefault("t", time.perf_counter()))
        wall = time.perf_counter() - t0
        stepping = time.perf_counter() - started["t"]
        row = {"resolution": resolution, "threads": scene.threads, "points": scene.lattice.points,
               "seed": int(scene.lattice.seed), "horizon": float(scene.lattice.horizon),
               "particles": int(r.params["particles"]),
               "bonds": int(r.params["bonds"]), "steps": len(r.t), "status": r.status,
               "wall_s": wall, "build_s": started["t"] - t0, "stepping_s": stepping,
               "particle_steps_per_s": r.params["particles"] * len(r.t) / stepping,
               "peak_force_nd": r.summary()["peak_force_nd"]}
        if best is None or row["stepping_s"] < best["stepping_s"]:
            best = row
    best["repeats"] = repeats
    return best


def time_to_answer(workers: int | None = None, error_bar: bool = True, ladder: str | None = None,
                   rule: str = "late-hill", until: str = "rebound") -> dict:
    """What a physicist waits for, with ``workers`` processes (default: every core), each answer
    with its error bar, every run made afresh (a temporary folder, no reuse):
    (a) ``run --error-bar`` at V/Vc = 1.5 (A10B4, defaults, the default ladder): wall time and the
        F_m bar (its half-width, absolute and as a fraction of F_m);
    (b) ``sweep --find-critical --error-bar --rule RULE`` (A10B4, defaults, the default ladder, from
        V/Vc = 0.5, 0.8, 1.1, 1.5, brackets <= 0.04 wide): wall time and V* +- u; by default the
        late-hill rule, the one the resolutions agree on (docs/reproducing.md).
    ``error_bar=False`` skips (a); ``until`` = "first-peak" stops (a)'s runs at their first peak and
    gives its bar on ``first_peak_force_nd`` ((b) needs the rebound). Each run's threads: run.threads
    'auto' on the cores its job was given (gelparticles.parallel)."""
    from .errorbar import CRITICAL_GRID_ND, DEFAULT_LADDER
    workers = int(workers or os.cpu_count() or 1)
    rungs = [int(r) for r in (ladder or DEFAULT_LADDER).split(",")]
    text = 'name = "tta"\n[ball]\ngel = "A10B4"\n[impact]\nvelocity_ratio = 1.5\n'
    out = {"workers": workers, "ladder": rungs, "error_bar_wall_s": None, "until": until,
           "cores": len(available_cores())}
    with tempfile.TemporaryDirectory() as d:
        if error_bar:
            scene = Scene.from_toml_text(text)
            t0 = time.perf_counter()
            lad = sweep.run_ladder(text, scene, rungs, Path(d) / "ladder", workers=workers, until=until)
            out["error_bar_wall_s"] = time.perf_counter() - t0
            fm = lad["error_bar"]["first_peak_force_nd" if until == "first-peak" else "peak_force_nd"]
            out.update({"error_bar_velocity_nd": 1.5, "peak_force_nd": fm.get("value"),
                        "error_bar_quantity": "first_peak_force_nd" if until == "first-peak" else "peak_force_nd",
                        "peak_force_uncertainty_nd": fm.get("uncertainty"),
                        "peak_force_uncertainty_fraction": (fm["uncertainty"] / abs(fm["value"])
                                                            if fm.get("uncertainty") is not None else None),
                        "peak_force_trend": fm.get("trend"), "error_bar_reliability": lad["reliability"],
                        "n_peaks_by_resolution": lad["n_peaks_by_resolution"]})
        t0 = time.perf_counter()
        c = sweep.critical_ladder(text, list(CRITICAL_GRID_ND), Path(d) / "critical", "tta", rungs,
                                  Scene.from_toml_text(text).ball.radius, workers=workers, width=0.04, rule=rule)
        out["critical_velocity_wall_s"] = time.perf_counter() - t0
    out.update({"critical_velocity_rule": c["rule"], "critical_velocity_nd": c["critical_velocity_nd"],
                "critical_velocity_uncertainty_nd": c["critical_velocity_uncertainty_nd"],
                "critical_velocity_extrapolated_nd": c["extrapolated_nd"],
                # each rung's value as the fit read it: the late hill's crossing, else the bracket's centre
                "critical_velocity_by_resolution": (dict(zip(c["resolutions"], c["crossing_nd"]))
                                                    if c.get("rung_value") == "crossing" else
                                                    {r: b["critical_velocity_nd"] for r, b in c["by_resolution"].items()}),
                "critical_velocity_rung_value": c.get("rung_value"),
                "critical_velocity_open_at": c["open_at"], "critical_velocity_runs": len(c["runs"]),
                "critical_velocity_monotone_in_velocity": c["monotone_in_velocity"]})
    return out
