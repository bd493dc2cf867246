"""Prepared GPU check (run when a CUDA machine is lent): the same scene on cpu and cuda.

    python scripts/gpu_check.py [RESOLUTION]

Prints one JSON object: the largest difference of F(t)/Fc between the devices over the common
steps (float32: expected ~1e-4 relative, atomics sum in a different order), both wall times, the
same for the constraint ground on the measured step bound (``measured_*``: the power iteration's
reductions sum in another order, so the steps may differ by a few), and the bench figures of the
cuda device at about 30 000 and 250 000 particles.
"""
import json
import sys

import numpy as np
import warp as wp

from gelparticles.bench import run_case
from gelparticles.runner import simulate
from gelparticles.scene import Scene


def main():
    res = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    if not any(str(d).startswith("cuda") for d in wp.get_devices()):
        print(json.dumps({"skipped": "no CUDA device"}))
        return 0
    out = {}
    runs = {}
    for dev in ("cpu", "cuda"):
        s = Scene.from_toml("scenes/fig2c_A10B4_3.0ms.toml", [f"lattice.resolution={res}", f'run.device="{dev}"'])
        runs[dev] = simulate(s)
        out[f"{dev}_wall_time_s"] = runs[dev].wall_time_s
        out[f"{dev}_summary"] = {k: runs[dev].summary()[k] for k in ("peak_force_nd", "n_peaks", "contact_time_nd", "steps")}
    a, b = runs["cpu"], runs["cuda"]
    n = min(len(a.force), len(b.force))
    out["max_force_difference_rel"] = float(np.max(np.abs(a.force_nd[:n] - b.force_nd[:n])) / a.force_nd.max())
    for dev in ("cpu", "cuda"):
        s = Scene.from_toml("scenes/fig2c_A10B4_3.0ms.toml", [f"lattice.resolution={res}", f'run.device="{dev}"',
                                                               'ground.contact="constraint"', 'run.step_bound="measured"'])
        r = simulate(s)
        out[f"measured_{dev}"] = {k: r.summary()[k] for k in ("peak_force_nd", "n_peaks", "steps", "energy_error")}
        out[f"measured_{dev}"]["status"] = r.status
    out["cuda_bench"] = [run_case(r, repeats=3, steps=50, device="cuda") for r in (19, 39)]
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
