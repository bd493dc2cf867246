"""The measured stable-step bound (run.step_bound = "measured") against the stiffening bound
('global'): steps, wall time, energy error, peaks and the distance between the two F(t).

    python studies/measured_bound.py --resolution 16 --velocity-ratio 1.5 --contact constraint [--json F]
    python studies/measured_bound.py ... --margin 1.5 --every 256 --iterations 4   (other settings)

Runs the A10B4 scene twice (both bounds, the same settings otherwise) and prints one row each,
plus the relative L2 distance of the smoothed F(t) of the 'measured' run from the 'global' one
(gelparticles.analysis.relative_l2; time discretisation only: both runs resolve the same model).
``--trace`` records, at each measurement of the measured run, the estimate it takes (margin x the
Rayleigh quotient), ARPACK's largest eigenvalue at the same positions
(gelparticles.terms.stable_frequency_sq: the reference the margin is meant to cover) and the
stiffening bound, under ``trace`` in the JSON. ``--margin``, ``--every``, ``--iterations`` and ``--mix`` replace gelparticles.stepper's MEASURE_MARGIN,
MEASURE_EVERY, MEASURE_ITERATIONS and MEASURE_MIX for the measured run. ``--barrier-on-measured`` lets the
barrier's step proposals read the measured bound too (the package keeps them on the global one).
"""
from __future__ import annotations

import argparse
import json
import sys
import types

import gelparticles.stepper as stepper
from gelparticles.analysis import relative_l2
from gelparticles.runner import simulate
from gelparticles.scene import Scene


def run(a, bound):
    sc = Scene.from_dict({"name": f"bound_{bound}", "ball": {"gel": "A10B4"},
                          "impact": {"velocity_ratio": a.velocity}, "lattice": {"resolution": a.resolution},
                          "ground": {"contact": a.contact}, "run": {"step_bound": bound}})
    r = simulate(sc)
    s = r.summary()
    t, f = r.smoothed_nd()
    return r, t, f, {"step_bound": bound, "steps": s["steps"], "wall_time_s": s["wall_time_s"],
                     "energy_error": s["energy_error"], "n_peaks": s["n_peaks"], "status": r.status,
                     "restitution": s.get("restitution")}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=16)
    p.add_argument("--velocity-ratio", dest="velocity", type=float, default=1.5)
    p.add_argument("--contact", choices=["barrier", "constraint"], default="constraint")
    p.add_argument("--margin", type=float, default=stepper.MEASURE_MARGIN)
    p.add_argument("--every", type=int, default=stepper.MEASURE_EVERY)
    p.add_argument("--iterations", type=int, default=stepper.MEASURE_ITERATIONS)
    p.add_argument("--mix", type=float, default=stepper.MEASURE_MIX,
                   help="the random vector's share of each measurement's start (0: a pure warm start)")
    p.add_argument("--barrier-on-measured", action="store_true",
                   help="the barrier's step proposals read the measured bound (a study variant)")
    p.add_argument("--trace", action="store_true",
                   help="at each measurement, the estimate against ARPACK's largest eigenvalue")
    p.add_argument("--json", default="")
    a = p.parse_args(argv)
    trace = []
    if a.trace:
        import numpy as np
        from gelparticles.terms import stable_frequency_sq
        measure = stepper.MeasuredBound.measure

        def traced(self, x):
            measure(self, x)
            sim = self.sim
            lam = self.lam_meas.numpy()
            ref = stable_frequency_sq(sim.model, self.elastic, positions=x.numpy().astype(np.float64))
            trace.append({"s": float(sim.t_device.numpy()[0] / sim.scene.scales.time),
                          "estimate_per_s2": float(lam[0]), "arpack_per_s2": float(ref),
                          "estimate_over_arpack": float(lam[0] / ref),
                          "stiffening_bound_per_s2": float(sim.control.w2_el.numpy()[0]),
                          "stiffening": float(lam[1])})
        stepper.MeasuredBound.measure = traced
    if a.every % stepper.ADAPT_EVERY:
        p.error(f"--every {a.every}: must be a multiple of {stepper.ADAPT_EVERY}")
    stepper.MEASURE_MARGIN, stepper.MEASURE_EVERY, stepper.MEASURE_ITERATIONS = a.margin, a.every, a.iterations
    stepper.MEASURE_MIX = a.mix
    if a.barrier_on_measured:
        init = stepper.Stepper.__init__

        def relaxed(self, sim):
            init(self, sim)
            if self.measured:       # the barrier reads control.w2_el: give it the measured w2_step
                c = sim.reaction.control
                sim.reaction.control = types.SimpleNamespace(w2_el=self.measured.w2_step, dt_next=c.dt_next, dt=c.dt)
        stepper.Stepper.__init__ = relaxed
    _, tg, fg, g = run(a, "global")
    _, tm, fm, m = run(a, "measured")
    m["l2_to_global"] = relative_l2(tg, fg, tm, fm) if m["status"] == "completed" else None
    rows = [g, m]
    for r in rows:
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in r.items()), flush=True)
    out = {"resolution": a.resolution, "velocity_ratio": a.velocity, "contact": a.contact, "margin": a.margin,
           "every": a.every, "iterations": a.iterations, "mix": a.mix, "barrier_on_measured": a.barrier_on_measured, "rows": rows,
           "step_reduction": 1.0 - m["steps"] / g["steps"],
           "command": "python studies/measured_bound.py " + " ".join(argv or sys.argv[1:])}
    if a.trace:
        out["trace"] = trace
    print(f"steps {g['steps']} -> {m['steps']} ({-100 * out['step_reduction']:+.1f} %)")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
