"""Optional speed comparison with LAMMPS (PyPI ``lammps``, PERI package, ``pair_style peri/lps``) on
the same points, horizon and atom count as gelparticles' ball: the cubic lattice, or the shells'
points (``lattice.points = "shells"``, the default model), which LAMMPS reads with each point's own
volume (atom_style peri's per-atom vfrac). LAMMPS finds its bonds within the same horizon; its
influence function is its own (gelparticles' shells weigh their bonds by the patch test).

The PyPI wheel needs ``libmpi.so.12`` (PyPI ``mpich`` puts it in the environment's lib/): it is
preloaded with ctypes. peri/lps fills its per-atom critical stretch s0 from uninitialised memory on
the first force call, so bonds could break at random: s0 is set to a large value after ``run 0``.
Timed: ``run N pre no post no`` (velocity Verlet + peri/lps forces), min over repeats.
"""
from __future__ import annotations

import ctypes
import glob
import json
import os
import subprocess
import sys
import time

import numpy as np

from .lattice import build_lattice
from .materials import GELS, lame_parameters


def _load_lammps():
    for lib in glob.glob(os.path.join(sys.prefix, "lib", "libmpi.so.12*")):
        try:
            ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
            break
        except OSError:
            pass
    from lammps import lammps  # noqa: F401

    return lammps


def lammps_available() -> str | None:
    """None if LAMMPS with PERI can be loaded, else the reason."""
    try:
        lammps = _load_lammps()
        lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        ok = "PERI" in lmp.installed_packages
        lmp.close()
        return None if ok else "LAMMPS has no PERI package"
    except Exception as err:  # ImportError, OSError from the shared libraries
        return f"LAMMPS not available ({type(err).__name__}: {err})"


def run_lammps_case(resolution: int, horizon: float = 2.0, steps: int = 20, repeats: int = 3,
                    points: str = "cubic", seed: int = 0) -> dict:
    """LAMMPS peri/lps's step time on gelparticles' points at ``resolution`` (``points`` "cubic" or
    "shells", ``seed`` the shells' rotations): min over ``repeats`` of ``steps`` steps."""
    lammps = _load_lammps()
    gel = GELS["A10B4"]
    R = 0.025
    if points == "shells":
        lat = build_lattice(R, resolution, horizon, points="shells", seed=seed)
    else:
        lat = build_lattice(R, resolution, horizon, project_surface=False)
    E, rho, nu = gel.youngs_modulus, gel.density, 0.499
    lam, mu = lame_parameters(E, nu)
    K = lam + 2 * mu / 3
    h = lat.spacing
    delta = horizon * h * (1 + 1e-6)
    x = lat.positions + np.array([0, 0, 2 * R])
    lo, hi = -2 * R, 4 * R
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_string(f"""
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
region box block {lo} {hi} {lo} {hi} {lo} {hi} units box
create_box 1 box
pair_style peri/lps
pair_coeff * * {K} {mu} {delta} 1.0e3 0.0
""")
    n = lat.count
    lmp.create_atoms(n, list(range(1, n + 1)), [1] * n, x.reshape(-1).tolist())
    lmp.commands_string(f"""
set group all volume {lat.volumes[0]}
set group all density {rho}
velocity all set 0.0 0.0 -1.0 units box
neighbor {0.1 * h} bin
neigh_modify every 1000 delay 1000 check no
comm_modify cutoff {3 * delta}
timestep {1e-6}
fix 1 all nve
run 0
""")
    s0 = lmp.extract_atom("s0")
    nlocal = lmp.extract_global("nlocal")
    for i in range(nlocal):
        s0[i] = 1.0e3
    if points == "shells":
        # each point's own volume (the set command above gave them all the first one's); LAMMPS
        # reads it at setup, so the neighbour list and the bond family are built again
        vfrac, tag = lmp.extract_atom("vfrac"), lmp.extract_atom("id")
        for i in range(nlocal):
            vfrac[i] = float(lat.volumes[tag[i] - 1])
        lmp.command("run 0")
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        lmp.command(f"run {steps} pre no post no")
        times.append((time.perf_counter() - t0) / steps)
    natoms = lmp.get_natoms()
    lmp.close()
    return {"resolution": resolution, "points": points, "particles": int(natoms), "horizon": horizon,
            "step_time_min_s": min(times), "step_particle_steps_per_s": natoms / min(times), "bonds": lat.bond_count}


def compare(cases: list[dict], quiet: bool = False, repeats: int = 3) -> dict:
    """For each gelparticles bench case, the LAMMPS peri/lps step on the same points (fresh process),
    the min of ``repeats`` repeats of 20 steps."""
    why = lammps_available()
    if why:
        if not quiet:
            print(f"bench --vs-lammps: skipped: {why}", file=sys.stderr)
        return {"skipped": why}
    rows = []
    for c in cases:
        kw = {"points": c.get("points", "cubic"), "seed": int(c.get("seed", 0)), "horizon": float(c.get("horizon", 2.0)),
              "repeats": max(1, int(repeats))}
        code = ("import json; from gelparticles.lammps_bench import run_lammps_case; "
                f"print('LMP'+json.dumps(run_lammps_case({c['resolution']}, **{kw!r})))")
        p = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True)
        line = [ln for ln in p.stdout.splitlines() if ln.startswith("LMP")]
        if not line:
            rows.append({"resolution": c["resolution"], "error": (p.stderr.strip().splitlines() or ["?"])[-1]})
            continue
        lm = json.loads(line[0][3:])
        mine = c.get("step_particle_steps_per_s", c.get("particle_steps_per_s"))
        lm["gelparticles_step_particle_steps_per_s"] = mine
        if "force_particle_steps_per_s" in c:
            lm["gelparticles_force_particle_steps_per_s"] = c["force_particle_steps_per_s"]
        if "threads" in c:
            lm["gelparticles_threads"] = c["threads"]
        # what gelparticles' figure times: a bare step (bench), or a whole impact (bench --impact:
        # contact, observables, guards, the adaptive step) against LAMMPS's bare peri/lps step
        lm["gelparticles_timed"] = "impact" if "particle_steps_per_s" in c else "step"
        lm["speed_ratio_gelparticles_over_lammps"] = mine / lm["step_particle_steps_per_s"]
        rows.append(lm)
        if not quiet:
            print(f"  LAMMPS peri/lps {lm['particles']:>8} atoms ({lm['points']}): "
                  f"{lm['step_particle_steps_per_s']:.3g} particle-steps/s; "
                  f"gelparticles/LAMMPS = {lm['speed_ratio_gelparticles_over_lammps']:.3g}", flush=True)
    return {"cases": rows}
