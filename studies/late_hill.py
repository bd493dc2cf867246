"""Prominence of the late hill (the rebound peak of the paper's double-peaked F) in result files.

    python studies/late_hill.py out/critical_res12/*.h5 [--json out.json]

For each run: the peaks of the smoothed F/Fc(s) at any prominence (scipy.signal.find_peaks), and
the largest prominence, relative to max F, of a peak after the largest one and later than s = 1.5
(tau_c) -- the late hill (0 where there is none).
The ripple's maxima sit near the first peak or on the plateau; the affine model's second peak at
V*/Vc < V < 3 lies at s = 1.6-2.1. A descriptive figure, not the classification rule.
"""
import argparse
import json

import numpy as np
from scipy.signal import find_peaks

from gelparticles import load


def late_hill(path, s_late=1.5):
    r = load(path)
    s, f = r.smoothed_nd()
    padded = np.concatenate([[0.0], f, [0.0]])
    idx, props = find_peaks(padded, prominence=0.0)
    idx = idx - 1
    prom = props["prominences"] / f.max()
    main = int(np.argmax(f[idx])) if len(idx) else -1
    late = (s[idx] > s_late) & (np.arange(len(idx)) > main)   # after the largest peak, not it
    best = int(np.argmax(np.where(late, prom, -1))) if late.any() else None
    return {"file": str(path), "velocity_nd": r.scene.velocity_nd, "resolution": r.scene.lattice.resolution,
            "damping": r.scene.ground.damping,
            "late_hill_time_nd": float(s[idx][best]) if best is not None else None,
            "late_hill_prominence": float(prom[best]) if best is not None else 0.0,
            "late_hill_force_nd": float(f[idx][best]) if best is not None else None}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("files", nargs="+")
    p.add_argument("--json")
    a = p.parse_args()
    rows = sorted((late_hill(x) for x in a.files if x.endswith(".h5") and not x.endswith("summary.h5")),
                  key=lambda r: (r["resolution"], r["damping"], r["velocity_nd"]))
    for r in rows:
        print(f"res {r['resolution']:3d} zeta {r['damping']:.1f} V/Vc {r['velocity_nd']:.4f}: late hill "
              f"prominence {r['late_hill_prominence']:.3f} at s = {r['late_hill_time_nd']}")
    if a.json:
        json.dump(rows, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
