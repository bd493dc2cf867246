#!/usr/bin/env bash
# The recorded studies of README.md and docs/, in two lanes (one core each; this machine has two).
#   bash studies/run_all.sh                 every study, two lanes
#   bash studies/run_all.sh NAME [NAME...]  only these (one after the other), e.g. continuum critical_res12
# Results: docs/data/*.json, docs/*.png, docs/figures; run files under out/ (not in git).
# Then: python studies/tables.py > out/tables.md && python studies/splice.py out/tables.md
#
# Studies of the default model (shell points, the constraint ground on the global step bound, nu
# and G 'auto') run as the scene says. The studies recorded on the barrier ground pin it with
# $BARRIER; those that characterise the cubic lattice (its ripple, orientation, ground stiffness
# and damping) pin it with $CUBIC: the cubic lattice as it was recorded (nu = 0.499, G = 0.1, the
# barrier active from h, the global step bound).
set -u
mkdir -p docs/data docs/figures out/logs
log() { echo "[$(date +%H:%M:%S)] $*" >> out/logs/run_all.log; }
S=scenes/fig2c_A10B4_3.0ms.toml
BARRIER=(--set ground.contact=barrier)
CUBIC=(--set lattice.points=cubic --set ground.contact=barrier --set ground.ramp=1.0 --set run.step_bound=global
       --set material.stabilization=0.1 --set ball.poissons_ratio=0.499)
ROT="lattice.rotation=[37.0, 23.0, 11.0]"
crit() {  # crit NAME RESOLUTION VELOCITIES [--set ...]
  local name=$1 res=$2 vel=$3; shift 3
  log "critical $name"
  gelparticles sweep $S --velocity-ratio $vel --set lattice.resolution=$res "$@" --find-critical --refine 4 \
      --workers 1 --out out/$name --json > docs/data/$name.json
}
# ---- the default model ----------------------------------------------------------------------
critical_res12() { crit critical_res12 12 0.5,0.8,1.1,1.5; }
critical_res16() { crit critical_res16 16 0.5,0.8,1.1,1.5; }
critical_ladder() { log "critical ladder"  # V* with its discretisation error, on 12/16/20
  gelparticles sweep $S --find-critical --error-bar --resolution 12,16,20 --workers 2 --out out/critical_ladder --json \
      > docs/data/critical_ladder.json; }
critical_ladder_late_hill_replicas() { log "critical ladder, late-hill rule, 2 seeds a rung"  # V* with the seeds' noise
  gelparticles sweep $S --find-critical --error-bar --resolution 12,16,20 --rule late-hill --replicas 2 --workers 2 \
      --out out/critical_ladder_lh_rep2 --json > docs/data/critical_ladder_late_hill_replicas2.json; }
critical_ladder_late_hill() { log "critical ladder, late-hill rule"  # the same, two peaks = a late hill >= 5 %
  gelparticles sweep $S --find-critical --error-bar --resolution 12,16,20 --rule late-hill --workers 1 \
      --out out/critical_ladder_lh --json > docs/data/critical_ladder_late_hill.json; }
critical_ladder_default() { log "critical ladder, 5 % rule, the default ladder, timed"
  python studies/timed_json.py --json docs/data/critical_ladder_l16-20-24.json -- gelparticles sweep $S \
      --find-critical --error-bar --workers 2 --out out/critical_ladder_l16-20-24 --json; }
critical_ladder_late_hill_replicas_default() { log "critical ladder, late-hill rule, 2 seeds a rung, the default ladder, timed"
  python studies/timed_json.py --json docs/data/critical_ladder_late_hill_replicas2_l16-20-24.json -- gelparticles sweep $S \
      --find-critical --error-bar --rule late-hill --replicas 2 --workers 2 --out out/critical_ladder_lh_rep2_l16-20-24 --json
  python studies/late_hill_stop.py out/critical_ladder_lh_rep2_l16-20-24/res16_seed0; }
critical_ladder_late_hill_fine_default() { log "critical ladder, late-hill rule, the default ladder, brackets <= 0.015, timed"
  python studies/timed_json.py --json docs/data/critical_ladder_late_hill_l16-20-24_b0.015.json -- gelparticles sweep $S \
      --find-critical --error-bar --rule late-hill --bracket 0.015 --workers 2 --out out/critical_ladder_lh_l16-20-24_b0.015 --json
  python studies/scaling_model.py; }
critical_ladder_late_hill_fine_rungs() { log "critical ladder, late-hill rule, rungs 20, 24, 27, timed"
  python studies/timed_json.py --json docs/data/critical_ladder_late_hill_l20-24-27.json -- gelparticles sweep $S \
      --find-critical --error-bar --rule late-hill --resolution 20,24,27 --workers 2 --out out/critical_ladder_lh_l20-24-27 --json; }
critical_ladder_late_hill_default() { log "critical ladder, late-hill rule, the default ladder, timed"
  python studies/timed_json.py --json docs/data/critical_ladder_late_hill_l16-20-24.json -- gelparticles sweep $S \
      --find-critical --error-bar --rule late-hill --workers 2 --out out/critical_ladder_lh_l16-20-24 --json; }
pancake_v3() { log "pancake v3"  # the pancake at V/Vc = 3, resolution 12
  gelparticles run $S --set impact.velocity_ratio=3.0 --set analysis.smoothing=0.33 --set lattice.resolution=12 \
      --out out/pancake_v3_res12.h5 --overwrite --json > docs/data/pancake_v3_res12.json; }
ladder() { log "ladder"  # does the ladder's F_m bar hold the continuum? both ladders, then the choice
  local L
  for L in 12,16,20 16,20,24; do
    python studies/ladder_study.py --velocity-ratio 0.26,0.8,1.0,1.5,2.56 --ladder $L --workers 2 \
        --json docs/data/ladder_study.json
  done
  python studies/refit_ladders.py
  python studies/ladder_choice.py --json docs/data/ladder_choice.json
  python studies/step_bound_ladder.py --velocity-ratio 0.26,0.8,1.0 --ladder 16,20,24 --resolution 16,20 \
      --json docs/data/step_bound_ladder.json
  python studies/step_bound_ladder.py --velocity-ratio 1.5,2.56 --ladder 16,20,24 --resolution 16 \
      --json docs/data/step_bound_ladder.json; }
peaks_res12() { log "peaks res12"; gelparticles sweep $S --velocity-ratio 0.2,0.4,0.6,0.8,1.0,1.2,1.4,1.6,1.8,2.0 \
      --set lattice.resolution=12 --workers 1 --out out/peaks_res12 --json > docs/data/peaks_res12_sweep.json; }
peaks_res24() { log "peaks res24"; gelparticles sweep $S --velocity-ratio 0.5,1.0,1.12,1.2 \
      --set lattice.resolution=24 --workers 1 --out out/peaks_res24 --json > docs/data/peaks_res24_sweep.json; }
figures() { log "figures"; gelparticles figures --resolution 12 --velocity-ratio 0.05:3.0:16 --out docs/figures --workers 1 \
      --set analysis.prominence=0.15 --json > docs/data/figures.json; }
asymmetry() { log "asymmetry"; python studies/asymmetry.py 12 docs/data/asymmetry_res12.json; }
stability() { log "stability"  # the default at resolution 3, and both grounds at 6 (docs/stability.md)
  gelparticles stability --workers 1 --json > docs/data/stability.json
  gelparticles stability --resolution 6 --workers 1 --json > docs/data/stability_res6.json
  gelparticles stability --resolution 6 --contact barrier --workers 1 --json > docs/data/stability_barrier_res6.json
  gelparticles stability --contact barrier --workers 1 --json > docs/data/stability_barrier.json
  gelparticles stability --step-bound measured --workers 1 --json > docs/data/stability_measured.json
  gelparticles stability --resolution 6 --step-bound measured --workers 1 --json > docs/data/stability_res6_measured.json; }
measured_bound() { log "measured bound"  # run.step_bound = measured against global, both grounds
  local M=studies/measured_bound.py
  python $M --resolution 16 --velocity-ratio 1.5 --contact constraint --json docs/data/measured_bound_c16_v1.5.json
  python $M --resolution 10 --velocity-ratio 2.56 --contact constraint --json docs/data/measured_bound_c10_v2.56.json
  python $M --resolution 12 --velocity-ratio 0.8 --contact constraint --json docs/data/measured_bound_c12_v0.8.json
  python $M --resolution 14 --velocity-ratio 0.8771929824561404 --contact constraint --trace --json docs/data/measured_bound_c14_v0.88.json
  python $M --resolution 14 --velocity-ratio 0.8771929824561404 --contact constraint --trace --mix 0 \
      --json docs/data/measured_bound_c14_v0.88_warm.json      # a pure warm start: the run that blew up
  python $M --resolution 16 --velocity-ratio 1.5 --contact barrier --json docs/data/measured_bound_b16_v1.5.json
  python $M --resolution 10 --velocity-ratio 2.56 --contact barrier --json docs/data/measured_bound_b10_v2.56.json
  gelparticles sweep $S --velocity-ratio 0.2,0.4,0.6,0.8,1.0,1.2,1.4,1.6,1.8,2.0 --set lattice.resolution=12 \
      --set run.step_bound=measured --workers 1 --out out/peaks_cm_res12 --json \
      > docs/data/peaks_constraint_measured_res12_sweep.json; }
nu() { log "nu"; python studies/nu_study.py 10 docs/data/nu_study_res10.json 0.45,0.49,0.495,0.499,0.4995,0.4999; }
conv() { log "conv 0.3"; gelparticles convergence $S --resolution 8,12,16,20 --set impact.velocity_ratio=0.3 --workers 1 \
      --json --plot docs/convergence_v0.3.png > docs/data/convergence_v0.3.json
  log "conv 1.5"; gelparticles convergence $S --resolution 8,12,16,20 --set impact.velocity_ratio=1.5 --workers 1 \
      --json --plot docs/convergence_v1.5.png > docs/data/convergence_v1.5.json; }
horizons() { log "horizons"; gelparticles convergence $S --resolution 8,10,12,16 --horizon 2.0,1.75 --material neo-hookean,spring \
      --set impact.velocity_ratio=0.3 --workers 1 --json --plot docs/convergence_horizon_material_v0.3.png \
      > docs/data/convergence_horizon_material_v0.3.json; }
late_hill() {
  log "late res16"; gelparticles sweep $S --velocity-ratio 0.9,1.0,1.2,1.3,1.4 --set lattice.resolution=16 --workers 1 \
      --out out/late_res16 --json > docs/data/late_hill_res16_sweep.json
  log "late mu0.5"; gelparticles sweep $S --velocity-ratio 1.1,1.3,1.5,1.7 --set lattice.resolution=12 --set ground.friction=0.5 \
      --workers 1 --out out/late_res12_mu05 --json > docs/data/late_hill_res12_mu05_sweep.json
  log "late hill";  python studies/late_hill.py docs/figures/runs/sweep/*.h5 out/critical_res16/*.h5 out/critical_res12/*.h5 \
      out/late_res16/*.h5 --json docs/data/late_hill.json; }
# ---- the barrier ground, as recorded --------------------------------------------------------
continuum() { log "continuum"; python studies/continuum_study.py --velocity-ratio 0.26,0.8,1.5 --resolution 8,12,16,24 \
      --fe-cells 16,24 --orientations 8 --seeds 4 --workers 2 "${BARRIER[@]}" --json docs/data/continuum_study.json; }
# ---- the cubic lattice, as recorded ---------------------------------------------------------
cubic_critical() {
  crit critical_res12_cubic 12 0.3,0.5,0.7,0.9,1.2,1.6 "${CUBIC[@]}"
  crit critical_res12_cubic_p15 12 0.3,0.5,0.7,0.9,1.2,1.6 "${CUBIC[@]}" --set analysis.prominence=0.15
  crit critical_res12_cubic_damped 12 0.3,0.5,0.7,0.9,1.2,1.6 "${CUBIC[@]}" --set ground.damping=0.3
  crit critical_res12_cubic_rot 12 0.3,0.5,0.7,0.9,1.2,1.6 "${CUBIC[@]}" --set "$ROT"
  crit critical_res16_cubic 16 0.5,0.8,1.1,1.5 "${CUBIC[@]}"
  crit critical_res16_cubic_damped 16 0.5,0.8,1.1,1.5 "${CUBIC[@]}" --set ground.damping=0.3
  crit critical_res16_cubic_rot 16 0.5,0.8,1.1,1.5 "${CUBIC[@]}" --set "$ROT"; }
cubic_orientation() { log "orientation"; studies/orientation_study.sh; }
cubic_contact() { log "contact"; studies/contact_study.sh
  local C="lattice.points='cubic';ground.contact='barrier';run.step_bound='global';ground.ramp=1.0;material.stabilization=0.1;ball.poissons_ratio=0.499"
  log "damping"; python studies/ringing.py $S --velocity-ratio 0.8 --workers 1 --reference out/contact/ref_res16.h5 \
      --variant "lattice.resolution=8;ground.damping=0.3;$C" --variant "lattice.resolution=12;ground.damping=0.3;$C" \
      --variant "lattice.resolution=16;ground.damping=0.3;$C" --variant "lattice.resolution=16;$C" \
      --json docs/data/damping_study.json; }
# ---- the transition maps (docs/physics.md): V* at resolution 12 across one factor each -------
tmap() {  # tmap NAME KEY=V1,V2,... [--set ...]
  local name=$1 factor=$2; shift 2
  log "map $name"
  python studies/transition_map.py $S --factor "$factor" "$@" --resolution 12 --bracket 0.04 --rule late-hill \
      --workers 2 --out out/map --json docs/data/map_$name.json --plot docs/figures/map_$name.png
}
map_friction() { tmap friction ground.friction=0,0.1,0.3,0.5,1.0,2.0; }
map_gent() { tmap gent material.gent_limit=1e6,100,30,10,5 --set material.model=gent --velocities 0.5,0.8,1.1,1.5,2.0,2.56; }
map_sensor() { tmap sensor analysis.sensor_frequency=0,3000,1500,800,400,200; }
map_loss() { tmap loss material.loss_tangent=0,0.01,0.03,0.07,0.1,0.2; }
map_bar() { tmap bar analysis.prominence=0.05,0.03,0.02,0.01,0.005; }   # the late hill's bar: peaks judged by eye
map_bar_noslip() { tmap bar_noslip analysis.prominence=0.05,0.03,0.02,0.01,0.005 --set ground.friction=2.0; }
map_bar_noslip_res16() { log "map bar noslip res16"
  python studies/transition_map.py $S --factor analysis.prominence=0.05,0.03,0.02 --set ground.friction=2.0 --resolution 16 \
      --bracket 0.04 --rule late-hill --workers 2 --out out/map16 --json docs/data/map_bar_noslip_res16.json; }
map_bar_noslip_loss() { tmap bar_noslip_loss analysis.prominence=0.05,0.03,0.02 --set ground.friction=2.0 --set material.loss_tangent=0.07; }
map_adhesion() { tmap adhesion ground.adhesion=0,0.01,0.1,1.0,10.0; }
map_sensor_damping() { tmap sensor_damping analysis.sensor_damping=0.1,0.02,0.05,0.3,0.7 --set analysis.sensor_frequency=400.0; }
map_combo() { tmap combo ground.friction=0,0.1,0.3,0.5,1.0 --set material.loss_tangent=0.07 --set analysis.sensor_frequency=800.0; }
map_friction_res16() { log "map friction res16"   # the friction shift at the next rung of the ladder
  python studies/transition_map.py $S --factor ground.friction=0,0.3 --resolution 16 --bracket 0.04 --rule late-hill \
      --workers 2 --out out/map16 --json docs/data/map_friction_res16.json; }
# where Table I's E sits on the flat-loss gel's rising E' (Kramers-Kronig: +11 % a decade at 0.07)
map_loss_reference() { tmap loss_reference material.loss_reference=50,1,10,200,1000 --set material.loss_tangent=0.07; }
physics_ranges() { log "physics ranges"; python studies/physics_ranges.py --json docs/data/physics_ranges.json > /dev/null; }
step_cost() { log "step cost"   # needs an idle machine
  python studies/step_cost.py $S --resolution 12 --variant "tan d 0.07:material.loss_tangent=0.07" \
      --variant "Gent J_m 30:material.model=gent;material.gent_limit=30.0" --variant "mu 0.5:ground.friction=0.5" \
      --repeats 15 --json docs/data/step_cost.json; }
facts() { log "facts"
  python studies/physics_facts.py $S --setting "frictionless:" --setting "mu 0.3:ground.friction=0.3" \
      --setting "no-slip (mu 2):ground.friction=2.0" --setting "Gent J_m 30:material.model=gent;material.gent_limit=30.0" \
      --setting "tan d 0.07:material.loss_tangent=0.07" --setting "sensor 800 Hz:analysis.sensor_frequency=800.0" \
      --setting "sensor 400 Hz:analysis.sensor_frequency=400.0" --setting "sensor 200 Hz:analysis.sensor_frequency=200.0" \
      --setting "mu 0.3 + tan d 0.07 + sensor 800 Hz:ground.friction=0.3;material.loss_tangent=0.07;analysis.sensor_frequency=800.0" \
      --velocities 0.26,0.5,0.8,1.5,2.56 --resolution 12 --workers 2 --out out/facts --json docs/data/physics_facts.json \
      --plot docs/figures/physics_facts.png; }
lane1() { critical_res12; critical_res16; critical_ladder; critical_ladder_late_hill; critical_ladder_default; critical_ladder_late_hill_default; critical_ladder_late_hill_replicas_default; critical_ladder_late_hill_fine_default; ladder; pancake_v3; asymmetry; nu; conv; cubic_critical; log "lane1 done"; }
lane2() { peaks_res12; figures; stability; measured_bound; horizons; late_hill; peaks_res24; continuum; cubic_orientation; cubic_contact; log "lane2 done"; }
if [ $# -gt 0 ]; then
  for name in "$@"; do "$name"; done
  exit 0
fi
lane1 2> out/logs/lane1.err &
lane2 2> out/logs/lane2.err &
wait
# speed needs an idle machine: run it alone afterwards
# gelparticles bench --vs-lammps --json > docs/data/bench.json
# python studies/repeat_json.py --times 3 --json docs/data/bench_shells.json -- gelparticles bench --points shells --particles 4000,30000 --repeats 10 --vs-lammps --json
# python studies/repeat_json.py --times 2 --json docs/data/bench_impact_lammps.json -- gelparticles bench --impact --resolution 8,12,16 --threads 1 --repeats 3 --vs-lammps --json
