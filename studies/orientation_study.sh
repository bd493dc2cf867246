#!/usr/bin/env bash
# Lattice orientation against the ground and the F(t) ripple (README "Ground contact").
set -eu
S=scenes/fig2c_A10B4_3.0ms.toml
R="lattice.rotation=[37.0, 23.0, 11.0]"
python studies/ringing.py $S --velocity 0.15 --short 0.03 --long 0.8 --workers 2 \
  --variant "lattice.resolution=10" --variant "lattice.resolution=10;$R" \
  --variant "lattice.resolution=16" --variant "lattice.resolution=16;$R" --json docs/data/orientation_v0.15.json
python studies/ringing.py $S --velocity 0.8 --short 0.03 --long 0.8 --workers 2 \
  --variant "lattice.resolution=12" --variant "lattice.resolution=12;$R" \
  --variant "lattice.resolution=16" --variant "lattice.resolution=16;$R" --json docs/data/orientation_v0.8.json
