#!/usr/bin/env bash
# Re-run of the recorded studies after the ground-stiffness change (two lanes, one core each).
set -u
mkdir -p docs/data docs/figures out/logs
log() { echo "[$(date +%H:%M:%S)] $*" >> out/logs/run_contact.log; }
S=scenes/fig2c_A10B4_3.0ms.toml
lane1() {
  log "critical res12 5%";  gelparticles sweep $S --velocity 0.3,0.5,0.7,0.9,1.2,1.6 --set lattice.resolution=12 \
      --find-critical --refine 3 --workers 1 --out out/critical_res12 --json > docs/data/critical_res12.json
  log "critical res12 15%"; gelparticles sweep $S --velocity 0.3,0.5,0.7,0.9,1.2,1.6 --set lattice.resolution=12 \
      --set analysis.prominence=0.15 --find-critical --refine 3 --workers 1 --out out/critical_res12_p15 --json > docs/data/critical_res12_p15.json
  log "asymmetry";  python studies/asymmetry.py 12 docs/data/asymmetry_res12.json
  log "nu";         python studies/nu_study.py 10 docs/data/nu_study_res10.json 0.45,0.49,0.495,0.499,0.4995,0.4999
  log "conv 0.3";   gelparticles convergence $S --resolution 8,12,16,20 --set impact.velocity_ratio=0.3 --workers 1 \
      --json --plot docs/convergence_v0.3.png > docs/data/convergence_v0.3.json
  log "stability";  gelparticles stability --workers 1 --json > docs/data/stability.json
  log "lane1 done"
}
lane2() {
  log "figures";    gelparticles figures --resolution 12 --velocity 0.05:3.0:16 --out docs/figures --workers 1 --json > docs/data/figures.json
  log "conv 1.5";   gelparticles convergence $S --resolution 8,12,16,20 --set impact.velocity_ratio=1.5 --workers 1 \
      --json --plot docs/convergence_v1.5.png > docs/data/convergence_v1.5.json
  log "critical res16 5%";  gelparticles sweep $S --velocity 0.5,0.8,1.1,1.5 --set lattice.resolution=16 \
      --find-critical --refine 3 --workers 1 --out out/critical_res16 --json > docs/data/critical_res16.json
  log "lane2 done"
}
lane1 2> out/logs/lane1.err &
lane2 2> out/logs/lane2.err &
wait
