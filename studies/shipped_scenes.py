"""The shipped Fig. 2 scenes as shipped: what each gives at its defaults (the figures their
descriptions quote), and the Fig. 2(c) scene at resolutions 12, 14 and 16 (why it ships at 14).

    python studies/shipped_scenes.py --json docs/data/shipped_scenes.json
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

KEYS = ("velocity_nd", "status", "n_peaks", "peak_forces_nd", "classification", "late_hill_prominence",
        "reliability", "energy_error", "energy_dissipated_fraction", "steps", "wall_time_s", "resolution", "particles")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    from gelparticles.paper import FIG2_SCENES
    from gelparticles.runner import simulate
    from gelparticles.scene import Scene

    rows = []
    for name in FIG2_SCENES:
        s = simulate(Scene.from_toml(name)).summary()
        rows.append({"scene": name, **{k: s[k] for k in KEYS}})
        print(json.dumps(rows[-1]), flush=True)
    check = []
    for res in (12, 14, 16):
        s = simulate(Scene.from_toml("fig2c_A10B4_3.0ms", [f"lattice.resolution={res}"])).summary()
        check.append({"scene": "fig2c_A10B4_3.0ms", **{k: s[k] for k in KEYS}})
        print(json.dumps(check[-1]), flush=True)
    Path(a.json).write_text(json.dumps({"command": "python studies/shipped_scenes.py " + " ".join(argv or sys.argv[1:]),
                                        "rows": rows, "fig2c_by_resolution": check}, indent=1))


if __name__ == "__main__":
    main()
