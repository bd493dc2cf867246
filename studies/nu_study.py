"""Near-incompressibility study (issue 3): F_m and peak count at V/Vc = 1.5 and 2.56 for
nu = 0.45, 0.49, 0.495, 0.499. Usage: python studies/nu_study.py RESOLUTION OUT.json [NU,NU,...]"""
import json
import sys

from gelparticles.runner import simulate
from gelparticles.scene import Scene

res = int(sys.argv[1])
NUS = [float(x) for x in sys.argv[3].split(",")] if len(sys.argv) > 3 else [0.45, 0.49, 0.495, 0.499]
out = sys.argv[2]
rows = []
for v in (1.5, 2.56):
    for nu in NUS:
        s = Scene.from_toml("scenes/fig2d_A6B6_6.0ms.toml",
                            [f"impact.velocity_ratio={v}", f"ball.poissons_ratio={nu}", f"lattice.resolution={res}",
                             "analysis.smoothing=0.33"])
        r = simulate(s)
        d = r.summary()
        d.update({"nu": nu, "resolution": res})
        rows.append(d)
        print(json.dumps({k: d[k] for k in ("nu", "velocity_nd", "peak_force_nd", "n_peaks", "peak_forces_nd",
                                           "contact_time_nd", "min_J", "velocity_over_wave_speed", "steps",
                                           "wall_time_s", "status")}), flush=True)
        json.dump(rows, open(out, "w"), indent=1)
