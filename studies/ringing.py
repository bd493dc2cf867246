"""Diagnose the ripple ("ringing") of the simulated F(t).

    python studies/ringing.py SCENE --velocity-ratio 0.8 --variant "lattice.resolution=8" \
        --variant "lattice.resolution=8;ground.stiffness=4" [--workers 2] [--json out.json]

For each variant (``;``-separated --set overrides) it runs the scene and reports, on the
nondimensional F/Fc(s) (s = t / tau_c, tau_c = R/Vc):
  ripple_rms_rel   rms of [F smoothed over --short (0.15) - F smoothed over --long (1.2) tau_c] over the
                   contact, relative to the peak of the latter (the slow, physical curve);
  period_tau_c     dominant period of that ripple (FFT), and period_h_over_Vc = it x resolution;
  peaks            number of peaks by the package rule at the scene's smoothing (0.33 tau_c);
  f_max_nd, contact_time_nd, steps, wall_s, energy_change, restitution;
  l2_to_reference  with --reference FILE.h5: relative L2 distance of the smoothed F(s) from it.
"""
from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def ripple(s, f, short=0.15, long=1.2):
    from gelparticles import analysis
    su, f1 = analysis.smooth(s, f, short)
    _, f2 = analysis.smooth(s, f, long)
    on = f2 > 0.05 * f2.max()
    r = (f1 - f2)[on]
    rms = float(np.sqrt(np.mean(r ** 2)) / f2.max())
    ds = su[1] - su[0]
    spec = np.abs(np.fft.rfft(r - r.mean(), n=8 * len(r)))
    freq = np.fft.rfftfreq(8 * len(r), d=ds)
    ok = freq > 1.0 / (su[on][-1] - su[on][0])
    period = float(1.0 / freq[ok][np.argmax(spec[ok])]) if ok.any() else float("nan")
    return rms, period


def l2_to(res, ref_path):
    """Relative L2 distance of the smoothed F/Fc(s) from that of a reference result file."""
    from gelparticles import analysis, load
    return analysis.relative_l2(*load(ref_path).smoothed_nd(), *res.smoothed_nd())


def one(args):
    scene_path, velocity, variant, short, long, reference = args
    from gelparticles import Scene, simulate
    sets = [s.strip() for s in variant.split(";") if s.strip()]
    scene = Scene.from_toml(scene_path, sets + [f"impact.velocity_ratio={velocity}"])
    res = simulate(scene)
    rms, period = ripple(res.s, res.force_nd, short, long)
    summ = res.summary()
    e = res.total_energy
    return {"variant": variant, "velocity_nd": velocity, "resolution": scene.lattice.resolution,
            "ripple_rms_rel": rms, "period_tau_c": period,
            "period_h_over_Vc": period * scene.lattice.resolution,
            "peaks": res.peaks_nd().count, "classification": res.classification(),
            "f_max_nd": summ.get("peak_force_nd"), "contact_time_nd": summ.get("contact_time_nd"),
            "steps": summ.get("steps"), "wall_s": res.wall_time_s, "status": res.status,
            "energy_change": float((e[-1] - e[0]) / e[0]), "restitution": summ.get("restitution"),
            "l2_to_reference": l2_to(res, reference) if reference else None,
            "ground_stiffness": scene.ground_stiffness, "contact": scene.ground.contact}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scene")
    p.add_argument("--velocity-ratio", dest="velocity", type=float, default=0.8)
    p.add_argument("--variant", action="append", default=[])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--short", type=float, default=0.15, help="short smoothing window [tau_c]")
    p.add_argument("--long", type=float, default=1.2, help="long smoothing window [tau_c]")
    p.add_argument("--reference", help="result file (.h5) to score the smoothed F(t) against")
    p.add_argument("--json")
    a = p.parse_args()
    jobs = [(a.scene, a.velocity, v, a.short, a.long, a.reference) for v in (a.variant or [""])]
    with ProcessPoolExecutor(a.workers) as ex:
        rows = []
        for row in ex.map(one, jobs):
            rows.append(row)
            print(json.dumps(row), flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
