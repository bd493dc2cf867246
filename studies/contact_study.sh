#!/usr/bin/env bash
# The contact-stiffness diagnosis of README "Ground contact" (V/Vc = 0.8, A10B4 scene), on the cubic
# lattice as recorded ($C: nu = 0.499, G = 0.1, barrier active from h).
set -eu
C="lattice.points='cubic';ground.contact='barrier';run.step_bound='global';ground.ramp=1.0;material.stabilization=0.1;ball.poissons_ratio=0.499"
S=scenes/fig2c_A10B4_3.0ms.toml
mkdir -p out/contact docs/data
gelparticles run $S --set impact.velocity_ratio=0.8 --set lattice.resolution=16 --set lattice.points=cubic \
  --set ground.contact=barrier --set run.step_bound=global --set ground.ramp=1.0 --set material.stabilization=0.1 --set ball.poissons_ratio=0.499 --out out/contact/ref_res16.h5 --json > out/contact/ref_res16.json
V=()
for r in 8 12; do
  for k in 1 4 16 "'auto'" 668; do V+=(--variant "lattice.resolution=$r;ground.stiffness=$k;$C"); done
  V+=(--variant "lattice.resolution=$r;${C/ground.contact='barrier';ground.ramp=1.0;/ground.contact='constraint';}")
done
python studies/ringing.py $S --velocity-ratio 0.8 --workers 2 --reference out/contact/ref_res16.h5 "${V[@]}" --json docs/data/contact_study.json
