"""Can a run stop before its take-off once the late hill's verdict is known? Measured on the run
files of a late-hill V* search (no run is made).

    python studies/late_hill_stop.py FOLDER [--json docs/data/late_hill_stop.json]

The late-hill verdict (sweep --rule late-hill: the deepest late hill >= analysis.prominence of max F)
is read relative to the whole record's largest smoothed F, so it is final before take-off only where
the rest of the impact provably cannot raise that maximum or add a deeper hill. The one bound the
run has on the rest of its ground reaction is its impulse: F >= 0, and dP_z/dt = F - M g gives
int_t^end F dt <= P_max - P_z(t) + M g (t_cap - t), with P_max = sqrt(2 M E_0 (1 + run.energy_tolerance))
(the centre of mass's kinetic energy cannot exceed the energy the guard allows). Every smoothed value
not yet final is then at most B = (int_{s-w}^{s} f ds + that impulse) / w (w the smoothing window,
nondimensional, 2 % margin for the discrete average). "two" is final at a look (every 256 steps) where
the final part holds a late hill >= the bar and B <= its max F; "single" where B < bar x max F.

For each run: its steps, the step of its last ground contact, the look at which the bound would
have stopped it (or none), and the impulse the bound leaves at take-off, P_max - P_z(end), over M V:
the energy the ball keeps in its vibration is what keeps the bound loose.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

LOOK = 256
MARGIN = 1.02


def run_row(path: Path) -> dict:
    import gelparticles as gp
    from gelparticles import analysis
    r = gp.load(path)
    sc = r.scene.scales
    M, g, tau, fsc = sc.mass, r.scene.gravity, sc.time, sc.force
    e0 = float(r.params["initial_energy"])
    pmax = float(np.sqrt(2 * M * e0 * (1 + r.scene.run.energy_tolerance)))
    t_cap = r.scene.run.max_duration_nd * tau
    w, bar = r.scene.smoothing_nd, r.scene.analysis.prominence
    on = np.nonzero(r.force > 0)[0]
    t0 = r.t[on[0]]
    stop, verdict = None, None
    for n in range(LOOK, len(r.t), LOOK):
        t, f = r.t[:n], r.force[:n]
        if t[-1] <= t0:
            continue
        s, fnd = (t - t0) / tau, f / fsc
        su, fu = analysis.smooth(s, fnd, w)
        keep = su <= su[-1] - 0.5 * w
        if keep.sum() < 5:
            continue
        _, d = analysis.late_hill(su[keep], fu[keep])
        mx = float(fu[keep].max())
        k = int(np.searchsorted(r.t_obs, t[-1], side="right")) - 1
        rest = pmax - r.vz_cm[k] * M + M * g * (t_cap - r.t_obs[k])
        sel = s >= s[-1] - w
        B = MARGIN * (float(np.trapezoid(fnd[sel], s[sel])) + rest / (fsc * tau)) / w
        if d >= bar and B <= mx:
            stop, verdict = n, "two"
            break
        if B < bar * mx:
            stop, verdict = n, "single"
            break
    summ = r.summary()
    return {"file": path.name, "velocity_nd": float(r.scene.velocity_nd), "resolution": int(r.scene.lattice.resolution),
            "late_hill_prominence": summ["late_hill_prominence"], "late_hill_bar": summ["late_hill_bar"],
            "steps": int(len(r.t)), "last_contact_step": int(r.steps[on[-1]]),
            "steps_after_last_contact_fraction": float(1 - (on[-1] + 1) / len(r.t)),
            "bound_stop_step": stop, "bound_verdict": verdict,
            "impulse_left_at_takeoff_over_MV": float((pmax - r.vz_cm[-1] * M) / (M * r.scene.velocity)),
            "restitution": summ["restitution"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder")
    ap.add_argument("--json", default=str(Path(__file__).resolve().parent.parent / "docs" / "data" / "late_hill_stop.json"))
    a = ap.parse_args(argv)
    rows = [run_row(p) for p in sorted(Path(a.folder).glob("*.h5"))]
    rows.sort(key=lambda r: r["velocity_nd"])
    out = {"command": f"python studies/late_hill_stop.py {a.folder}", "look_steps": LOOK, "margin": MARGIN, "rows": rows}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    for r in rows:
        print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
