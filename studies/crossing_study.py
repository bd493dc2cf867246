"""Each rung's V* from the late hill's depth, not from its sign: the recorded late-hill V* ladders
read again (no run is made).

    python studies/crossing_study.py [--json docs/data/crossing_study.json]

For every rung (and seed) of docs/data/critical_ladder_late_hill*.json: the bisection's final bracket
and its centre, and the crossing (gelparticles.sweep.crossing_fit: a least-squares line through the
late-hill depths of the runs within the window of the bracket, and its root) at windows 0.03, 0.06
(the package's CROSSING_WINDOW) and 0.10 V/Vc, with the crossing's own standard deviation and the
one pooled over the ladder (gelparticles.sweep.crossing_sd). Then the rungs that were bisected twice
on the same lattice (brackets 0.04 and 0.015, seed 0): how far apart their bracket centres and their
crossings land, against the crossings' standard deviations; and every distinct bisection of the same
lattice (seed 0) at each resolution, from whatever starts its ladder gave it.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

D = Path(__file__).resolve().parent.parent / "docs" / "data"
FILES = ("critical_ladder_late_hill.json", "critical_ladder_late_hill_replicas2.json",
         "critical_ladder_late_hill_l16-20-24.json", "critical_ladder_late_hill_replicas2_l16-20-24.json",
         "critical_ladder_late_hill_l16-20-24_b0.015.json", "critical_ladder_late_hill_l20-24-27.json")
WINDOWS = (0.03, 0.06, 0.10)
#: the same lattice (seed 0) bisected to two bracket widths
TWICE = ("critical_ladder_late_hill_l16-20-24.json", "critical_ladder_late_hill_l16-20-24_b0.015.json")


def rungs(d: dict) -> list[dict]:
    from gelparticles.sweep import CROSSING_WINDOW, crossing_fit, crossing_sd, late_hill_bracket, late_hill_excesses
    groups = {}
    for x in d["runs"]:
        groups.setdefault((int(x["resolution"]), x.get("swept_seed")), []).append(x)
    rows = []
    for (r, sd), runs in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0)):
        b = d["by_resolution"][str(r)]
        lo, hi = late_hill_bracket(late_hill_excesses(runs))
        cs = {f"{w:g}": crossing_fit(runs, w) for w in WINDOWS}
        main = crossing_fit(runs, CROSSING_WINDOW)
        rows.append({"resolution": r, "seed": sd, "runs": len(runs),
                     "velocities_nd": sorted(round(float(x["velocity_nd"]), 6) for x in runs), "bracket_nd": [lo, hi],
                     "bracket_centre_nd": 0.5 * (lo + hi), "bracket_half_width_nd": 0.5 * (hi - lo),
                     "crossing_nd": {w: (c["velocity_nd"] if c else None) for w, c in cs.items()},
                     "crossing_runs": {w: (c["runs"] if c else None) for w, c in cs.items()},
                     "crossing_own_sd_nd": main["uncertainty_nd"] if main else None, "_fit": main})
    ssr = sum(x["_fit"]["ssr"] for x in rows if x["_fit"])
    dof = sum(x["_fit"]["dof"] for x in rows if x["_fit"])
    for x in rows:
        f = x.pop("_fit")
        x["crossing_pooled_sd_nd"] = crossing_sd(ssr, dof, f["leverage"]) if f else None
        x["slope_per_v"] = f["slope"] if f else None
        # the depth's roughness about its line (fractions of max F), where the line has a residual
        x["depth_residual_sd"] = (f["ssr"] / f["dof"]) ** 0.5 if f and f["dof"] > 0 else None
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", default=str(D / "crossing_study.json"))
    a = ap.parse_args(argv)
    from gelparticles.sweep import CROSSING_WINDOW
    out = {"command": "python studies/crossing_study.py", "window_nd": CROSSING_WINDOW, "windows_nd": list(WINDOWS),
           "ladders": [], "twice": []}
    by_file = {}
    for name in FILES:
        p = D / name
        if not p.exists():
            continue
        d = json.loads(p.read_text())
        rows = rungs(d)
        by_file[name] = rows
        out["ladders"].append({"file": name, "command": d.get("command"), "rungs": rows})
    if all(n in by_file for n in TWICE):
        a04, a015 = ({(x["resolution"], x["seed"]): x for x in by_file[n]} for n in TWICE)
        w = f"{CROSSING_WINDOW:g}"
        for k in sorted(set(a04) & set(a015), key=lambda k: k[0]):
            x, y = a04[k], a015[k]
            out["twice"].append({
                "resolution": k[0], "bracket_centres_nd": [x["bracket_centre_nd"], y["bracket_centre_nd"]],
                "bracket_centre_change_nd": y["bracket_centre_nd"] - x["bracket_centre_nd"],
                "crossings_nd": [x["crossing_nd"][w], y["crossing_nd"][w]],
                "crossing_change_nd": y["crossing_nd"][w] - x["crossing_nd"][w],
                "crossing_pooled_sd_nd": [x["crossing_pooled_sd_nd"], y["crossing_pooled_sd_nd"]]})
    # every distinct bisection of the default lattice (seed 0) at each resolution, whatever its starts
    # (a ladder that ran the same speeds on it made the same runs, and counts once)
    same, seen = {}, set()
    for name, rows in by_file.items():
        for x in rows:
            key = (x["resolution"], tuple(x["velocities_nd"]))
            if x["seed"] in (None, 0) and key not in seen:
                seen.add(key)
                same.setdefault(x["resolution"], []).append({
                    "file": name, "crossing_nd": x["crossing_nd"][f"{CROSSING_WINDOW:g}"],
                    "crossing_pooled_sd_nd": x["crossing_pooled_sd_nd"], "bracket_centre_nd": x["bracket_centre_nd"]})
    out["same_lattice"] = []
    for r in sorted(same):
        xs = [y for y in same[r] if y["crossing_nd"] is not None]
        if len(xs) < 2:
            continue
        cs = [y["crossing_nd"] for y in xs]
        bc = [y["bracket_centre_nd"] for y in xs]
        out["same_lattice"].append({"resolution": r, "bisections": xs, "crossing_range_nd": max(cs) - min(cs),
                                    "bracket_centre_range_nd": max(bc) - min(bc),
                                    "largest_sd_nd": max(y["crossing_pooled_sd_nd"] for y in xs)})
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    for t in out["twice"]:
        print(f"resolution {t['resolution']}: bracket centres {t['bracket_centres_nd'][0]:.4f} / "
              f"{t['bracket_centres_nd'][1]:.4f}, crossings {t['crossings_nd'][0]:.4f} / {t['crossings_nd'][1]:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
