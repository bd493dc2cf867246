"""The recorded ladders re-fitted with the current estimator (gelparticles.errorbar.fit): no run
is repeated, only the bars are recomputed from each rung's recorded value.

    python studies/refit_ladders.py [--json docs/data/ladders_refit.json]

Inputs: docs/data/ladder_study.json (F_m of run --error-bar at V/Vc 0.26-2.56 on each recorded ladder,
with the continuum where it exists) and the recorded V* ladders, docs/data/critical_ladder*.json
(V* at each rung with its bisection bracket, refitted by the package's own gelparticles.sweep.critical_fit:
with the late-hill rule each rung's crossing, fitted to its recorded runs' late-hill depths
(gelparticles.sweep.crossing_fit); with the peaks rule each bracket's centre, its half width / sqrt(3)
as noise; with the seeds' spread where the rungs were replicated).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

D = Path(__file__).resolve().parent.parent / "docs" / "data"
RADIUS = 0.025


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", default=str(D / "ladders_refit.json"))
    a = ap.parse_args(argv)
    from gelparticles.errorbar import fit
    out = {"command": "python studies/refit_ladders.py", "peak_force": [], "critical_velocity": []}
    # the FE solutions at V/Vc = 0.8 and 1.0 inverted an element before their first peaks
    # (pancake_round.json first_peak_valid, fe_first_peak.json first_peak_before_inversion): the
    # comparison is made, with that caveat
    fe08 = json.loads((D / "pancake_round.json").read_text())["fe_reference_v0.8"]
    invalid = {} if fe08.get("first_peak_valid", True) else {
        0.8: f"the FE solution inverted an element at s = {fe08['s_inverted']:.3g}, before its first peak"}
    # the same test at V/Vc = 1.0: the finest FE run's first peak against its first inversion
    fp = json.loads((D / "fe_first_peak.json").read_text())["rows"]
    r10 = max((r for r in fp if r["velocity_ratio"] == 1.0), key=lambda r: r["cells"])
    if not r10.get("first_peak_before_inversion", True):
        invalid[1.0] = (f"the FE solution inverted an element at s = {r10['s_inverted']:.3g}, before its first peak "
                        f"at {r10['first_peak_time_nd']:.3g}")
    for r in json.loads((D / "ladder_study.json").read_text())["rows"]:
        if "values_by_resolution" not in r:
            continue
        res = sorted(int(k) for k in r["values_by_resolution"])
        vals = [r["values_by_resolution"][str(k)] for k in res]
        b = fit([RADIUS / k for k in res], vals, res)
        ref = r.get("reference_nd")
        why = invalid.get(r["velocity_nd"])
        out["peak_force"].append({
            "velocity_nd": r["velocity_nd"], "ladder": res, "values": vals, "value": b["value"],
            "uncertainty": b["uncertainty"], "uncertainty_fraction": b["uncertainty"] / abs(b["value"]),
            "fit": b["fit"], "trend": b["trend"], "observed_order": b["observed_order"],
            "safety_factor": b["safety_factor"], "extrapolated": b["extrapolated"],
            "old_uncertainty": r["uncertainty_nd"], "reference_nd": ref, "reference_caveat": why,
            "holds_reference": (abs(b["value"] - ref) <= b["uncertainty"]) if ref else None,
            "finest_error": (b["value"] - ref) / ref if ref else None})
    from gelparticles.sweep import critical_fit, crossing_fit
    for name in ("critical_ladder.json", "critical_ladder_late_hill.json", "critical_ladder_late_hill_replicas2.json",
                 "critical_ladder_l16-20-24.json", "critical_ladder_late_hill_l16-20-24.json",
                 "critical_ladder_late_hill_replicas2_l16-20-24.json", "critical_ladder_late_hill_l16-20-24_b0.015.json", "critical_ladder_late_hill_l20-24-27.json"):
        if not (D / name).exists():
            continue
        d = json.loads((D / name).read_text())
        by = {int(k): v for k, v in d["by_resolution"].items()}
        res = sorted(by)
        if "late hill" in (d.get("rule") or ""):       # each rung's (and seed's) crossing, from its runs
            for r in res:
                seeds = by[r].get("seeds") if "replica_values" in by[r] else [None]
                cs = [crossing_fit([x for x in d["runs"] if int(x["resolution"]) == r and x.get("swept_seed") == sd])
                      for sd in seeds]
                by[r] = dict(by[r], **({"crossing_by_seed": cs} if "replica_values" in by[r] else {"crossing": cs[0]}))
        row = {"file": name, "rule": d.get("rule"), "ladder": res,
               "values": [by[k]["critical_velocity_nd"] for k in res],
               "half_brackets": [by[k]["critical_velocity_uncertainty_nd"] for k in res],
               "replicas": int(d.get("replicas", 1)),
               "old_value": d.get("critical_velocity_nd"), "old_uncertainty": d.get("critical_velocity_uncertainty_nd")}
        if any(v is None for v in row["values"]):
            row["open_at"] = d.get("open_at")
        else:      # the package's own V* fit (gelparticles.sweep.critical_fit), on the recorded rungs
            b = critical_fit(by, res, RADIUS, row["replicas"])
            row.update({"value": b["critical_velocity_nd"], "uncertainty": b["critical_velocity_uncertainty_nd"],
                        "discretisation_uncertainty": b["discretisation_uncertainty_nd"],
                        "bracket_half_width": b["bracket_half_width_nd"], "fit": b["fit"], "trend": b["trend"],
                        "observed_order": b["observed_order"], "extrapolated": b["extrapolated_nd"],
                        "rung_value": b["rung_value"], "crossings": b.get("crossing_nd"),
                        "crossing_values": b.get("crossing_values_nd"), "crossing_sd": b.get("crossing_sd_nd"),
                        "noise": b["noise_nd"]})
        out["critical_velocity"].append(row)
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
