"""The Q2/P1 implicit reference (studies/axisym_q2p1.py) on a few meshes and speeds: where it runs,
where its mesh first inverts, and its F_m against Hertz at low speed.

    python studies/q2p1_study.py --json docs/data/q2p1_study.json

Rows: V/Vc, cells, step, the floor (Gauss-point or nodal penalty), mass redistribution, status
(completed / newton_failed), s_inverted (the first time a Gauss point's J <= 0), F_m (first peak of
the 0.33 tau_c smoothed F), energy error, restitution, impulse against M (V_in + V_out), Newton
iterations, wall time. Written after every run. ``l2_modes``: the free ball's l = 2 frequency
omega R / c_s on 4 cells at nu = 0.25 and 0.499 (Lamb's sphere: 2.640 at nu = 1/4).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

CASES = [  # (V/Vc, cells, dt [tau_c], duration [tau_c], options)
    (0.05, 4, 0.02, 10.0, {}),
    (0.05, 6, 0.02, 10.0, {}),
    (0.26, 4, 0.01, 6.0, {}),
    (0.26, 8, 0.01, 6.0, {}),
    (0.8, 4, 0.01, 4.0, {}),
    (0.8, 8, 0.01, 4.0, {}),
    (0.8, 8, 0.005, 4.0, {"nodal_contact": True, "redistribute": False}),
    (0.8, 8, 0.005, 4.0, {"nu": 0.3}),
    (1.5, 8, 0.005, 3.0, {}),
]
#: the same V/Vc = 0.8 impact on 8 cells over the floor's penalty [E/h], the step [tau_c] and the
#: generalized-alpha spectral radius (to s = 2: the runs end where Newton fails)
SCAN = [(0.8, 8, dt, 2.0, {"penalty": pen, "rho_inf": ri}) for pen in (2.0, 10.0, 1000.0)
        for dt in (0.001, 0.01, 0.04) for ri in (0.0, 0.8)]


def l2_frequency(cells: int, nu: float) -> float:
    """The lowest non-rigid frequency omega R / c_s of the free ball (the l = 2 spheroidal mode),
    from the generalized eigenproblem K phi = omega^2 M phi at rest."""
    import axisym_q2p1 as Q
    import scipy.linalg as sl

    b = Q.Ball(0.025, cells, 1.24e4, nu, 1060.0, 50.0, redistribute=False)
    _, _, Ke, _ = b.energy_grad(b.X, tangent=True)
    Hs = np.zeros((len(b.edges), 3, 3))
    K = b.stiffness(Ke, Hs).toarray()[np.ix_(b.free, b.free)]
    m = np.repeat(b.m, 2)[b.free]
    w2 = sl.eigh(K, np.diag(m), eigvals_only=True, subset_by_index=[0, 3])
    return float(math.sqrt(sorted(w2)[1]) * b.R / math.sqrt(b.mu / b.rho))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--json", required=True)
    p.add_argument("--scan", action="store_true", help="run SCAN (penalty x step x rho_inf at V/Vc = 0.8) instead")
    a = p.parse_args(argv)
    import axisym_q2p1 as Q
    from gelparticles.reduced import hertz

    modes = [] if a.scan else [{"cells": 4, "nu": nu, "l2_frequency_nd": l2_frequency(4, nu)} for nu in (0.25, 0.499)]
    rows = []
    for v, cells, dt, dur, opt in (SCAN if a.scan else CASES):
        out = Q.run(v, cells, duration_nd=dur, dt_nd=dt, **opt)
        su, fs, meta = Q.summarise(out)
        s, f = out["s"], out["f"]
        impulse = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(s))) * 3 / (4 * math.pi) / v   # / (M V)
        row = {k: meta[k] for k in ("velocity_ratio", "cells", "dt_nd", "nu", "contact", "redistribute", "status",
                                    "penalty", "rho_inf",
                                    "s_inverted", "min_J_gauss", "first_peak_force_nd", "first_peak_time_nd",
                                    "peak_force_nd", "n_peaks", "contact_time_nd", "energy_error", "energy_loss",
                                    "restitution", "newton_mean", "newton_max", "steps", "wall_s", "nodes")}
        row["simulated_nd"] = float(s[-1])
        row["impulse_nd"] = impulse
        row["impulse_expected_nd"] = 1.0 + meta["restitution"]
        row["hertz_peak_force_nd"] = hertz.peak_force(v, meta["nu"])
        rows.append(row)
        print(json.dumps(row), flush=True)
        Path(a.json).write_text(json.dumps({"command": "python studies/q2p1_study.py " + " ".join(argv or sys.argv[1:]),
                                            "l2_modes": modes, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
