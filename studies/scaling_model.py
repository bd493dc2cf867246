"""How the wall time of a V* ladder would scale with the cores: the package's own bisection
(gelparticles.sweep.critical_ladder, unchanged) replayed on a recorded ladder, its runs answered by
an oracle instead of simulated. An estimate from measured run times, not a measurement.

    python studies/scaling_model.py [--ladder docs/data/critical_ladder_late_hill_l16-20-24.json]
        [--cores 2,4,8,16] [--json docs/data/scaling_model.json]

The oracle: a run at V/Vc counts as two-peaked where V/Vc >= the recorded rung's V* (the centre of
its final bracket, which every recorded verdict agrees with). Each call of the runner with n new
points (points already run at that rung and seed are reused, as the package reuses their files)
costs ceil(n / cores) x the rung's median recorded run time (one core a run, as the recorded
ladder ran them). Assumptions: runs on more cores do not slow each other (memory bandwidth,
shared caches), and a run keeps to one core. The replay at the recorded ladder's own cores is
checked against it: the same speeds, and the modelled against the recorded wall time.
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from pathlib import Path
from unittest import mock

ROOT = Path(__file__).resolve().parent.parent


def replay(ladder: dict, cores: int) -> dict:
    from gelparticles import sweep
    from gelparticles.errorbar import CRITICAL_GRID_ND
    runs = ladder["runs"]
    res = sorted({int(r["resolution"]) for r in runs})
    cost = {r: statistics.median(x["wall_time_s"] for x in runs if int(x["resolution"]) == r) for r in res}
    vstar = {int(k): v["critical_velocity_nd"] for k, v in ladder["by_resolution"].items()}
    bar = 0.05
    done: dict = {}
    log = {"wall_s": 0.0, "runs": 0, "waves": 0, "speeds": []}

    def oracle(scene_text, points, out_dir, scene_name, overrides=(), workers=None, scheduler=None,
               progress=False, on_row=None, until="rebound"):
        rows, new = [], 0
        for p in points:
            r, v = int(p["resolution"]), float(p["velocity_nd"])
            key = (r, p.get("seed"), round(v, 9))
            if key not in done:
                new += 1
                done[key] = True
                log["speeds"].append([r, v])
            rows.append({"velocity_nd": v, "status": "completed", "resolution": r, "classification": "single",
                         "late_hill_prominence": 1.0 if v >= vstar[r] else 0.0, "late_hill_bar": bar})
        if new:
            waves = math.ceil(new / cores)
            log["waves"] += waves
            log["runs"] += new
            log["wall_s"] += waves * cost[int(points[0]["resolution"])]
        return rows

    with mock.patch.object(sweep, "execute", oracle):
        out = sweep.critical_ladder("", list(CRITICAL_GRID_ND), Path("/nonexistent/scaling_model"), "m", res, 0.025,
                                    workers=cores, width=_width(ladder), rule="late-hill")
    return {"cores": cores, "runs": log["runs"], "waves": log["waves"], "modelled_wall_s": log["wall_s"],
            "by_resolution": {r: out["by_resolution"][r]["critical_velocity_uncertainty_nd"] for r in res},
            "speeds": log["speeds"]}


def _width(ladder: dict) -> float:
    cmd = ladder.get("command", "").split()
    return float(cmd[cmd.index("--bracket") + 1]) if "--bracket" in cmd else 0.04


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ladder", action="append")
    ap.add_argument("--cores", default="2,4,8,16")
    ap.add_argument("--json", default=str(ROOT / "docs" / "data" / "scaling_model.json"))
    a = ap.parse_args(argv)
    files = a.ladder or [str(ROOT / "docs" / "data" / "critical_ladder_late_hill_l16-20-24.json"),
                         str(ROOT / "docs" / "data" / "critical_ladder_late_hill_l16-20-24_b0.015.json")]
    rows = []
    for f in files:
        lad = json.loads(Path(f).read_text())
        recorded = sorted([int(x["resolution"]), round(float(x["velocity_nd"]), 6)] for x in lad["runs"])
        for n in (int(c) for c in a.cores.split(",")):
            m = replay(lad, n)
            row = {"ladder": Path(f).name, "bracket": _width(lad), "recorded_cores": lad.get("cores"),
                   "recorded_wall_s": lad.get("wall_s"), "recorded_runs": len(lad["runs"]),
                   **{k: v for k, v in m.items() if k != "speeds"}}
            if n == lad.get("cores"):
                row["same_speeds_as_recorded"] = sorted([r, round(v, 6)] for r, v in m["speeds"]) == recorded
            rows.append(row)
            print(json.dumps(row))
    out = {"command": "python studies/scaling_model.py", "rows": rows}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
