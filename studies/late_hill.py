"""The late hill (the rebound peak of the paper's double-peaked F) of result files.

    python studies/late_hill.py out/critical_res12/*.h5 [--json out.json]

For each run: ``gelparticles.analysis.late_hill`` of the smoothed F/Fc(s) (also in every run's
summary as late_hill_prominence / late_hill_time_nd): the depth, as a fraction of max F, of the dip
that separates the deepest-separated maximum after s = 1.5 from the largest value before it. The
affine model's second peak at V*/Vc < V/Vc <= 3 lies at s = 1.6-2.1; the lattice ripple's maxima
give depths of a few %. A figure independent of the peak bar.
"""
import argparse
import json

from gelparticles import analysis, load


def row(path):
    r = load(path)
    t, d = analysis.late_hill(*r.smoothed_nd())
    return {"file": str(path), "velocity_nd": r.scene.velocity_nd, "resolution": r.scene.lattice.resolution,
            "damping": r.scene.ground.damping, "late_hill_time_nd": t, "late_hill_prominence": d}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("files", nargs="+")
    p.add_argument("--json")
    a = p.parse_args()
    rows = sorted((row(x) for x in a.files if x.endswith(".h5") and not x.endswith("summary.h5")),
                  key=lambda r: (r["resolution"], r["damping"], r["velocity_nd"]))
    for r in rows:
        print(f"res {r['resolution']:3d} zeta {r['damping']:.1f} V/Vc {r['velocity_nd']:.4f}: late hill "
              f"{r['late_hill_prominence']:.3f} at s = {r['late_hill_time_nd']:.3g}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1, default=lambda x: None)


if __name__ == "__main__":
    main()
