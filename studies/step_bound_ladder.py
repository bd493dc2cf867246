"""The measured step bound on the ladder study's runs: each run of `studies/ladder_study.py` (the
global bound, the default) run again with run.step_bound = "measured", everything else the same.

    python studies/ladder_study.py --velocity-ratio 0.26,0.8,1.0,1.5,2.56 --ladder 16,20,24 ...
    python studies/step_bound_ladder.py --velocity-ratio 0.26,0.8,1.0,1.5,2.56 --ladder 16,20,24 \
        --resolution 16,20 --json docs/data/step_bound_ladder.json

For each speed and resolution: the ladder study's run file (out/ladder_study/, the global bound)
is loaded, its scene run with run.step_bound = "measured", and the row records both runs' steps,
wall time, energy error, peak count and F_m, the relative L2 distance of the smoothed F(t)
(gelparticles.analysis.relative_l2, the measured run against the global one) and the F_m change.
The global run's wall time is the ladder study's (other rungs ran beside it there); the measured
run ran with the other core idle or running a sibling of this study. Rows are written as they
finish.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from gelparticles.analysis import relative_l2
from gelparticles.result import Result
from gelparticles.runner import simulate

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "out" / "ladder_study"


def row_of(res: Result) -> dict:
    s = res.summary()
    return {"status": res.status, "steps": s["steps"], "wall_time_s": s["wall_time_s"],
            "energy_error": s["energy_error"], "n_peaks": s["n_peaks"], "peak_force_nd": s["peak_force_nd"]}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", default="0.26,0.8,1.0,1.5,2.56")
    p.add_argument("--ladder", default="16,20,24", help="the ladder study's ladder (its folder)")
    p.add_argument("--resolution", default="16,20", help="the rungs to run again")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    path = Path(a.json)
    rows = json.loads(path.read_text())["rows"] if path.exists() else []
    for v in [float(x) for x in a.velocity_ratio.split(",")]:
        folder = OUT / f"v{v:g}_l{a.ladder.replace(',', '-')}_ladder"
        for r in [int(x) for x in a.resolution.split(",")]:
            files = sorted(folder.glob(f"*_resolution{r}.h5"))
            if not files:
                print(f"V/Vc {v:g}, resolution {r}: no ladder-study file in {folder}", file=sys.stderr)
                continue
            g = Result.load(files[0])
            m = simulate(g.scene.with_overrides(["run.step_bound=measured"]))
            gr, mr = row_of(g), row_of(m)
            row = {"velocity_nd": v, "resolution": r, "global": gr, "measured": mr,
                   "step_ratio": mr["steps"] / gr["steps"],
                   "l2_to_global": (relative_l2(*g.smoothed_nd(), *m.smoothed_nd())
                                    if m.status == g.status == "completed" else None),
                   "peak_force_change": (mr["peak_force_nd"] / gr["peak_force_nd"] - 1.0
                                         if mr["peak_force_nd"] and gr["peak_force_nd"] else None)}
            rows = [x for x in rows if (x["velocity_nd"], x["resolution"]) != (v, r)] + [row]
            rows.sort(key=lambda x: (x["velocity_nd"], x["resolution"]))
            print(json.dumps(row), flush=True)
            path.write_text(json.dumps({"command": "bash studies/run_all.sh ladder (its step_bound_ladder.py lines)",
                                        "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
