"""Reproduce the F(t) panel of the paper's Fig. 2(d) (A6B6 gel, 6.0 m/s) in a few lines."""
from gelparticles import Scene, simulate

scene = Scene.from_toml("scenes/fig2d_A6B6_6.0ms.toml", ["lattice.resolution=10"])
result = simulate(scene, progress=True)
print({k: result.summary()[k] for k in ("velocity_nd", "n_peaks", "peak_forces_nd", "peak_times_nd")})
result.save("fig2d.h5")          # H5MD file; Result.load("fig2d.h5") reads it back
result.plot("fig2d.png")         # raw and 2.4 ms-smoothed F(t) with the Hertz and affine curves
