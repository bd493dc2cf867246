#!/usr/bin/env bash
# The contact-stiffness diagnosis of README "Ground contact" (V/Vc = 0.8, A10B4 scene).
set -eu
S=scenes/fig2c_A10B4_3.0ms.toml
mkdir -p out/contact docs/data
gelparticles run $S --set impact.velocity_ratio=0.8 --set lattice.resolution=16 --out out/contact/ref_res16.h5 --json > out/contact/ref_res16.json
V=()
for r in 8 12; do
  for k in 1 4 16 "'auto'" 668; do V+=(--variant "lattice.resolution=$r;ground.stiffness=$k"); done
  V+=(--variant "lattice.resolution=$r;ground.contact='constraint'")
done
python studies/ringing.py $S --velocity 0.8 --workers 2 --reference out/contact/ref_res16.h5 "${V[@]}" --json docs/data/contact_study.json
