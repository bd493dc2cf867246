"""Stability on stiff and extreme cases: a matrix of short runs at the coarsest resolution.

Each row either ran stably (``status`` = ``ok``: energy error, penetration of the nominal surface,
min J) or was stopped by a guard (``status`` = the guard's name: ``nonfinite``, ``penetration``,
``energy_growth``) with its message. Nothing may end in a silent NaN or with a ball through the floor.

Penetration: particles' centres sit at least h/2 above the ground when the ball rests on its nominal
surface; max_penetration_nd = max(0, h/2 - min z) / R.
"""
from __future__ import annotations

import itertools

from .parallel import map_jobs
from .runner import simulate
from .scene import Scene

BASE = {"nu": 0.499, "youngs_modulus": 1.0e4, "velocity_nd": 1.5, "resolution": 3, "safety": 0.7,
        "ground_stiffness": "auto", "adaptive": True, "step_bound": "global", "contact": "constraint"}


def matrix(full: bool = False, step_bound: str = "global", contact: str = "constraint") -> list[dict]:
    """One-factor-at-a-time around BASE, plus nu x V/Vc, plus time-step factors with and without
    adaptation (``full``: the whole nu x E x V/Vc product as well). Every case runs with
    run.step_bound = ``step_bound`` and ground.contact = ``contact``; the constraint ground has no
    stiffness, so its matrix leaves out the ground-stiffness rows."""
    rows = _cases(full)
    rows = [dict(r, step_bound=step_bound, contact=contact) for r in rows]
    if contact == "constraint":
        rows = [r for r in rows if r["ground_stiffness"] == "auto"]
    return rows


def _cases(full: bool) -> list[dict]:
    rows = []
    for nu, v in itertools.product((0.45, 0.49, 0.495, 0.499), (0.01, 0.3, 1.5, 5.0)):
        rows.append(dict(BASE, nu=nu, velocity_nd=v))
    for E in (1e3, 1e5, 1e7):
        rows.append(dict(BASE, youngs_modulus=E))
    for saf, ad in itertools.product((0.5, 0.9, 1.0, 1.1, 1.5, 3.0), (False, True)):
        rows.append(dict(BASE, safety=saf, adaptive=ad, velocity_nd=0.3))
    # the same with a soft ground (1 E), whose stiffness adds ~1 % to omega_max^2: the fixed-step
    # rows then test the power-iteration estimate of the elastic limit alone (the default ground
    # adds ~2x to omega^2 at the nominal height, so its fixed step has that margin on top)
    for saf in (0.9, 1.0, 1.1):
        rows.append(dict(BASE, safety=saf, adaptive=False, velocity_nd=0.3, ground_stiffness=1.0))
    for st in (1.0, 30.0, 1000.0):
        rows.append(dict(BASE, ground_stiffness=st))
        rows.append(dict(BASE, ground_stiffness=st, velocity_nd=5.0))
    if full:
        for nu, E, v in itertools.product((0.45, 0.49, 0.495, 0.499), (1e3, 1e5, 1e7), (0.01, 0.3, 1.5, 5.0)):
            rows.append(dict(BASE, nu=nu, youngs_modulus=E, velocity_nd=v))
    return rows


def run_case(case: dict) -> dict:
    st = case["ground_stiffness"]
    contact = case.get("contact", "barrier")
    ground = {"contact": contact} | ({"stiffness": st if st == "auto" else float(st)} if contact == "barrier" else {})
    run = {"safety": float(case["safety"]), "adaptive": bool(case["adaptive"])}
    if case["adaptive"]:      # the step bound bounds the adaptive step only
        run["step_bound"] = case.get("step_bound", "global")
    scene = Scene.from_dict({
        "name": "stability", "ball": {"radius": 0.025, "youngs_modulus": float(case["youngs_modulus"]),
                                      "density": 1000.0, "poissons_ratio": float(case["nu"])},
        "impact": {"velocity_ratio": float(case["velocity_nd"])},
        "lattice": {"resolution": int(case["resolution"])},
        "ground": ground,
        "run": run,
    })
    r = simulate(scene)
    s = r.summary()
    return dict(case, status="ok" if r.status == "completed" else (r.guard or r.status),
                message=r.status_message, energy_error=s["energy_error"],
                max_penetration_nd=s["max_penetration_nd"], min_J=s["min_J"], steps=s["steps"],
                dt_nd=s["dt"] / scene.scales.time, wall_time_s=s["wall_time_s"],
                velocity_over_wave_speed=s["velocity_over_wave_speed"])


def run_matrix(cases, workers=1, progress=None):
    return map_jobs(run_case, [(c,) for c in cases], workers, progress)
