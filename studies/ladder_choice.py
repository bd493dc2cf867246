"""Which ladder should `run --error-bar` use by default? Every candidate ladder fitted on the
recorded rungs of the ladder study, with its bar's width, whether the bar holds the continuum, and
what its rungs cost.

    python studies/ladder_choice.py --json docs/data/ladder_choice.json

Input: docs/data/ladder_study.json, whose ladders (12/16/20 and 16/20/24) share their rungs at 16
and 20 bit for bit (one core a run, the same settings), so that each speed has F_m and a wall time
at 12, 16, 20 and 24. Each candidate is fitted with the package's estimator (gelparticles.errorbar.fit)
on those values; no run is repeated. Cost: the sum of the rungs' wall times (CPU seconds, one core
a run) and the wall time on two cores with the finest rung started first (the longer of the finest
rung and half the sum). The choice: among the candidates whose bar holds every continuum reference,
the one with the smallest median bar per speed; ties go to the cheaper.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

D = Path(__file__).resolve().parent.parent / "docs" / "data"
RADIUS = 0.025
CANDIDATES = [(12, 16, 20), (16, 20, 24), (12, 16, 20, 24), (20, 24), (16, 24)]


def rungs_by_speed(rows) -> dict:
    """{V/Vc: {"values": {res: F_m}, "walls": {res: s}, "reference": F_m or None}} from the study."""
    out: dict = {}
    for r in rows:
        if "values_by_resolution" not in r:
            continue
        d = out.setdefault(r["velocity_nd"], {"values": {}, "walls": {}, "reference": r.get("reference_nd")})
        for k, v in r["values_by_resolution"].items():
            d["values"][int(k)] = v
        for k, w in r["wall_by_resolution"].items():
            d["walls"].setdefault(int(k), w)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", default=str(D / "ladder_choice.json"))
    a = ap.parse_args(argv)
    from gelparticles.errorbar import fit
    speeds = rungs_by_speed(json.loads((D / "ladder_study.json").read_text())["rows"])
    cands = []
    for lad in CANDIDATES:
        rows = []
        for v, d in sorted(speeds.items()):
            if not all(k in d["values"] for k in lad):
                continue
            vals = [d["values"][k] for k in lad]
            b = fit([RADIUS / k for k in lad], vals, list(lad))
            ref = d["reference"]
            cpu = sum(d["walls"][k] for k in lad)
            rows.append({"velocity_nd": v, "values": vals, "value": b["value"], "uncertainty": b["uncertainty"],
                         "uncertainty_fraction": b["uncertainty"] / abs(b["value"]), "fit": b["fit"],
                         "trend": b["trend"], "reference_nd": ref,
                         "holds_reference": (abs(b["value"] - ref) <= b["uncertainty"]) if ref else None,
                         "cpu_s": cpu, "wall_two_cores_s": max(d["walls"][max(lad)], cpu / 2)})
        if len(rows) < len(speeds):
            continue
        cands.append({"ladder": list(lad), "rows": rows,
                      "median_uncertainty_fraction": statistics.median(r["uncertainty_fraction"] for r in rows),
                      "max_uncertainty_fraction": max(r["uncertainty_fraction"] for r in rows),
                      "holds_every_reference": all(r["holds_reference"] is not False for r in rows),
                      "cpu_s": sum(r["cpu_s"] for r in rows),
                      "wall_two_cores_s": sum(r["wall_two_cores_s"] for r in rows)})
    ok = [c for c in cands if c["holds_every_reference"]]
    best = min(ok, key=lambda c: (round(c["median_uncertainty_fraction"], 3), c["cpu_s"])) if ok else None
    out = {"command": "python studies/ladder_choice.py --json " + a.json, "candidates": cands,
           "choice": best["ladder"] if best else None,
           "rule": "the smallest median bar over the speeds among the ladders whose bars hold every continuum "
                   "reference; ties (to 0.1 %) to the cheaper"}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    for c in cands:
        print(c["ladder"], f"median U {100 * c['median_uncertainty_fraction']:.1f} %, max {100 * c['max_uncertainty_fraction']:.1f} %,"
              f" holds refs {c['holds_every_reference']}, cpu {c['cpu_s']:.0f} s, wall(2 cores) {c['wall_two_cores_s']:.0f} s")
    print("choice", out["choice"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
