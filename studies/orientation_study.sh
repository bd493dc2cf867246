#!/usr/bin/env bash
# Lattice orientation against the ground and the F(t) ripple (README "Ground contact"), on the cubic
# lattice as recorded (nu = 0.499, G = 0.1, barrier active from h).
set -eu
C="lattice.points='cubic';ground.contact='barrier';run.step_bound='global';ground.ramp=1.0;material.stabilization=0.1;ball.poissons_ratio=0.499"
S=scenes/fig2c_A10B4_3.0ms.toml
R="lattice.rotation=[37.0, 23.0, 11.0]"
python studies/ringing.py $S --velocity-ratio 0.15 --short 0.03 --long 0.8 --workers 2 \
  --variant "lattice.resolution=10;$C" --variant "lattice.resolution=10;$R;$C" \
  --variant "lattice.resolution=16;$C" --variant "lattice.resolution=16;$R;$C" --json docs/data/orientation_v0.15.json
python studies/ringing.py $S --velocity-ratio 0.8 --short 0.03 --long 0.8 --workers 2 \
  --variant "lattice.resolution=12;$C" --variant "lattice.resolution=12;$R;$C" \
  --variant "lattice.resolution=16;$C" --variant "lattice.resolution=16;$R;$C" --json docs/data/orientation_v0.8.json
