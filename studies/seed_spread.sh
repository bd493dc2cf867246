#!/usr/bin/env bash
# The lattice's seed-to-seed spread: F_m at resolutions 12-24 and V* at resolution 12, each at
# lattice seeds 0-3 (the shells' random rotations), on the Fig. 2(c) scene (A10B4, defaults).
#   bash studies/seed_spread.sh
# Results: docs/data/seed_spread_v1.0.json (run --error-bar --replicas 4 at V/Vc = 1.0: every
# replica's F_m in error_bar.peak_force_nd.replica_values, the bar with the measured noise) and
# docs/data/seed_spread_critical_res12.json (V* by the late-hill rule at each seed).
set -eu
S=scenes/fig2c_A10B4_3.0ms.toml
mkdir -p out docs/data
gelparticles run $S --set impact.velocity_ratio=1.0 --set analysis.smoothing=0.33 --error-bar \
    --resolution 12,16,20,24 --replicas 4 --workers 1 --out out/seed_spread_v1.0.h5 --json \
    > docs/data/seed_spread_v1.0.json
python - <<'PY'
import json, subprocess
rows = []
for seed in range(4):
    p = subprocess.run(["gelparticles", "sweep", "scenes/fig2c_A10B4_3.0ms.toml", "--find-critical", "--rule", "late-hill",
                        "--set", "lattice.resolution=12", "--set", f"lattice.seed={seed}", "--workers", "1",
                        "--out", f"out/seed_spread_critical_res12_seed{seed}", "--json"], capture_output=True, text=True, check=True)
    d = json.loads(p.stdout)
    rows.append({"seed": seed, "critical_velocity_nd": d["critical_velocity_nd"], "bracket_nd": d["bracket_nd"],
                 "runs": len(d["runs"])})
vs = [r["critical_velocity_nd"] for r in rows if r["critical_velocity_nd"] is not None]
import statistics
out = {"command": "bash studies/seed_spread.sh", "rule": "late-hill", "resolution": 12, "rows": rows,
       "mean": statistics.mean(vs), "stdev": statistics.stdev(vs) if len(vs) > 1 else None}
open("docs/data/seed_spread_critical_res12.json", "w").write(json.dumps(out, indent=1) + "\n")
PY
