#!/usr/bin/env bash
# The recorded studies of README.md (two cores; run from the repository root). Results: docs/data, docs/figures.
set -u
mkdir -p docs/data docs/figures
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }
log "stability";   gelparticles stability --workers 2 --json > docs/data/stability.json
# nu study: run separately (python studies/nu_study.py 10 docs/data/nu_study_res10.json 0.45,0.49,0.495,0.499,0.4995,0.4999)
log "bench";       gelparticles bench --vs-lammps --json > docs/data/bench.json
log "figures";     gelparticles figures --resolution 12 --velocity 0.05:3.0:16 --out docs/figures --workers 2 --json > docs/data/figures.json
log "critical";    gelparticles sweep scenes/fig2c_A10B4_3.0ms.toml --velocity 0.3,0.5,0.7,0.9,1.2,1.6 --set lattice.resolution=12 \
                     --set analysis.smoothing=0.33 --find-critical --refine 3 --workers 2 --out out/critical_res12 --json > docs/data/critical_res12.json
log "asymmetry";   python studies/asymmetry.py 12 docs/data/asymmetry_res12.json
log "horizons";    gelparticles convergence scenes/fig2c_A10B4_3.0ms.toml --resolution 6,8,10,12,16 --horizon 2.0,1.5 \
                     --material neo-hookean,spring --set impact.velocity_ratio=0.3 --workers 2 --json \
                     --plot docs/convergence_horizon_material_v0.3.png > docs/data/convergence_horizon_material_v0.3.json
log "done"
