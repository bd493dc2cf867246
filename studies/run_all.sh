#!/usr/bin/env bash
# The recorded studies of README.md, in two lanes (one core each; this machine has two).
# Results: docs/data/*.json, docs/*.png, docs/figures; run files under out/ (not in git).
# Then: python studies/tables.py > out/tables.md && python studies/splice.py out/tables.md
set -u
mkdir -p docs/data docs/figures out/logs
log() { echo "[$(date +%H:%M:%S)] $*" >> out/logs/run_all.log; }
S=scenes/fig2c_A10B4_3.0ms.toml
crit() {  # crit NAME RESOLUTION VELOCITIES [--set ...]
  local name=$1 res=$2 vel=$3; shift 3
  log "critical $name"
  gelparticles sweep $S --velocity $vel --set lattice.resolution=$res "$@" --find-critical --refine 3 \
      --workers 1 --out out/$name --json > docs/data/$name.json
}
lane1() {
  crit critical_res12 12 0.3,0.5,0.7,0.9,1.2,1.6
  crit critical_res12_p15 12 0.3,0.5,0.7,0.9,1.2,1.6 --set analysis.prominence=0.15
  crit critical_res12_damped 12 0.3,0.5,0.7,0.9,1.2,1.6 --set ground.damping=0.3
  log "asymmetry";  python studies/asymmetry.py 12 docs/data/asymmetry_res12.json
  log "nu";         python studies/nu_study.py 10 docs/data/nu_study_res10.json 0.45,0.49,0.495,0.499,0.4995,0.4999
  log "conv 0.3";   gelparticles convergence $S --resolution 8,12,16,20 --set impact.velocity_ratio=0.3 --workers 1 \
      --json --plot docs/convergence_v0.3.png > docs/data/convergence_v0.3.json
  log "horizons";   gelparticles convergence $S --resolution 6,8,10,12,16 --horizon 2.0,1.5 --material neo-hookean,spring \
      --set impact.velocity_ratio=0.3 --workers 1 --json --plot docs/convergence_horizon_material_v0.3.png \
      > docs/data/convergence_horizon_material_v0.3.json
  log "orientation"; studies/orientation_study.sh
  R="lattice.rotation=[37.0, 23.0, 11.0]"
  crit critical_res12_rot 12 0.3,0.5,0.7,0.9,1.2,1.6 --set "$R"
  crit critical_res16_rot 16 0.5,0.8,1.1,1.5 --set "$R"
  log "orientation 2"; gelparticles sweep $S --velocity 0.6,0.8,1.0,1.05,1.15,1.3 --set lattice.resolution=16 \
      --set "lattice.rotation=[53.0, 17.0, 29.0]" --workers 1 --out out/rot2_res16 --json > docs/data/orientation2_res16_sweep.json
  log "orientation res20"; gelparticles sweep $S --velocity 1.05,1.15 --set lattice.resolution=20 --set "$R" \
      --workers 1 --out out/rot_res20 --json > docs/data/orientation_res20_sweep.json
  log "stability";  gelparticles stability --workers 1 --json > docs/data/stability.json
  log "lane1 done"
}
lane2() {
  log "figures";    gelparticles figures --resolution 12 --velocity 0.05:3.0:16 --out docs/figures --workers 1 \
      --set analysis.prominence=0.15 --json > docs/data/figures.json
  log "conv 1.5";   gelparticles convergence $S --resolution 8,12,16,20 --set impact.velocity_ratio=1.5 --workers 1 \
      --json --plot docs/convergence_v1.5.png > docs/data/convergence_v1.5.json
  crit critical_res16 16 0.5,0.8,1.1,1.5
  crit critical_res16_damped 16 0.5,0.8,1.1,1.5 --set ground.damping=0.3
  log "contact";    studies/contact_study.sh
  log "damping";    python studies/ringing.py $S --velocity 0.8 --workers 1 --reference out/contact/ref_res16.h5 \
      --variant "lattice.resolution=8;ground.damping=0.3" --variant "lattice.resolution=12;ground.damping=0.3" \
      --variant "lattice.resolution=16;ground.damping=0.3" --variant "lattice.resolution=16" --json docs/data/damping_study.json
  log "late res16"; gelparticles sweep $S --velocity 0.9,1.0,1.2,1.3,1.4 --set lattice.resolution=16 --workers 1 \
      --out out/late_res16 --json > docs/data/late_hill_res16_sweep.json
  log "late res20"; gelparticles sweep $S --velocity 1.1,1.3,1.5 --set lattice.resolution=20 --workers 1 \
      --out out/late_res20 --json > docs/data/late_hill_res20_sweep.json
  log "late mu0.5"; gelparticles sweep $S --velocity 1.1,1.3,1.5,1.7 --set lattice.resolution=12 --set ground.friction=0.5 \
      --workers 1 --out out/late_res12_mu05 --json > docs/data/late_hill_res12_mu05_sweep.json
  log "late hill";  python studies/late_hill.py docs/figures/runs/sweep/*.h5 out/critical_res16/*.h5 out/critical_res12/*.h5 \
      out/critical_res12_p15/*.h5 out/late_res16/*.h5 out/late_res20/*.h5 --json docs/data/late_hill.json
  log "lane2 done"
}
lane1 2> out/logs/lane1.err &
lane2 2> out/logs/lane2.err &
wait
# speed needs an idle machine: run it alone afterwards
# gelparticles bench --vs-lammps --json > docs/data/bench.json
