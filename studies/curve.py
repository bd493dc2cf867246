"""Run one scene with overrides and store its F(t) for cross-run comparisons.

    python studies/curve.py SCENE OUT.npz [--set key=value ...]

OUT.npz holds s_raw, f_raw (raw F/Fc against s = t/tau_c), s, f (smoothed by the scene's window)
the run summary as JSON text, and s_obs, energy (the total energy over its initial value at the
observation times). The time origin is the instant the undeformed sphere of radius R
would touch the floor, from the initial centre height and V (s = 0 there), so that runs whose
particles touch at slightly different heights are compared on one clock.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("scene")
    p.add_argument("out")
    p.add_argument("--set", action="append", default=[])
    a = p.parse_args(argv)
    from gelparticles.runner import simulate
    from gelparticles.scene import Scene

    scene = Scene.from_toml(a.scene, a.set)
    r = simulate(scene)
    s0 = r.touch_time_nd
    s_sm, f_sm = r.smoothed_nd()
    summ = r.summary()
    e = r.total_energy
    np.savez(a.out, s_raw=r.s - s0, f_raw=r.force_nd, s=s_sm - s0, f=f_sm, summary=json.dumps(summ),
             s_obs=r.t_obs / scene.scales.time - s0, energy=e / e[0] if len(e) else e)
    print(json.dumps({k: summ[k] for k in ("n_peaks", "peak_times_nd", "peak_forces_nd", "classification",
                                           "particles", "steps", "wall_time_s", "energy_error")}))


if __name__ == "__main__":
    sys.exit(main())
