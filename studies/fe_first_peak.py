"""The linear-triangle FE reference (studies/axisym_fe.py) at the first peak in the pancake: mesh,
step and penalty dependence of F_m, and when its mesh first inverts.

    python studies/fe_first_peak.py --velocity-ratio 1.0,1.5,2.56 --cells 16,24,32 --duration 1.2 \
        --json docs/data/fe_first_peak.json

nu = 0.499 explicitly, A10B4, frictionless, 0.33 tau_c window. For each V/Vc: one run per cell
count at the default step (safety 0.2) and penalty (50 E / h), and at the middle cell count one run
at half the step (safety 0.1) and one at twice the penalty (100). Each row: F_m (the first peak of
the smoothed F(t)) and its time, s_inverted (the first time a triangle's area or a node's volume
is no longer positive, sampled every 20 steps), whether the first peak's window ends before it,
energy error, steps, wall time. Runs in parallel over ``--workers`` processes; rows are written as
they finish, so an interrupted study keeps what it had.
"""
from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))


def one(job):
    v, cells, safety, penalty, duration = job
    import axisym_fe
    from scipy.ndimage import uniform_filter1d
    from scipy.signal import find_peaks

    out = axisym_fe.run(v, cells, nu=0.499, duration_nd=duration, penalty=penalty, safety=safety)
    s, f = out["s"], out["f"]
    su = np.linspace(s[0], s[-1], 20000)
    fu = np.interp(su, s, f)
    fs = uniform_filter1d(fu, size=int(round(0.33 / (su[1] - su[0]))) | 1, mode="constant", cval=0.0)
    pk, _ = find_peaks(fs, prominence=0.05 * fs.max())
    first = int(pk[0]) if len(pk) else int(np.argmax(fs))
    row = {k: out[k] for k in ("velocity_ratio", "cells", "safety", "penalty", "nu", "energy_error", "steps",
                                "wall_s", "min_J_node", "s_inverted", "nodes", "dt_nd")}
    row.update({"first_peak_force_nd": float(fs[first]), "first_peak_time_nd": float(su[first]),
                "max_force_nd": float(fs.max()), "duration_nd": duration,
                "first_peak_before_inversion": bool(row["s_inverted"] is None
                                                    or su[first] + 0.165 < row["s_inverted"])})
    return row


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", default="1.0,1.5,2.56")
    p.add_argument("--cells", default="16,24,32")
    p.add_argument("--duration", type=float, default=1.2, help="simulated time [tau_c]")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    vs = [float(x) for x in a.velocity_ratio.split(",")]
    cells = [int(x) for x in a.cells.split(",")]
    mid = cells[len(cells) // 2]
    jobs = [(v, c, 0.2, 50.0, a.duration) for v in vs for c in cells]
    jobs += [(v, mid, 0.1, 50.0, a.duration) for v in vs] + [(v, mid, 0.2, 100.0, a.duration) for v in vs]
    rows = []
    with ProcessPoolExecutor(a.workers) as ex:
        futs = [ex.submit(one, j) for j in jobs]
        for fut in as_completed(futs):
            rows.append(fut.result())
            r = rows[-1]
            print(f"V/Vc {r['velocity_ratio']} cells {r['cells']} safety {r['safety']} penalty {r['penalty']}: "
                  f"F_m {r['first_peak_force_nd']:.3f} at s {r['first_peak_time_nd']:.3f}, inverted at "
                  f"{r['s_inverted']}, energy error {r['energy_error']:.2e}, {r['wall_s']:.0f} s", flush=True)
            rows.sort(key=lambda r: (r["velocity_ratio"], r["cells"], r["safety"], r["penalty"]))
            Path(a.json).write_text(json.dumps({"command": "python studies/fe_first_peak.py " + " ".join(argv or sys.argv[1:]),
                                                "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
