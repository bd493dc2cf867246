"""How far the adaptive step's elastic bound is from the ball's largest frequency, and what a step
from the measured frequency gives.

    python studies/tracked_step.py ratios --resolution 10 --velocity-ratio 1.5 --at 0.5,1.0,1.6,2.2,3.0
    python studies/tracked_step.py run --resolution 16 --velocity-ratio 1.5 --estimate lanczos --margin 2
    python studies/tracked_step.py run ... --estimate power --iterations 6 --every 128 [--contact-on-bound]

``ratios`` steps a default A10B4 scene with the package's bound and, at the times ``--at`` (tau_c),
prints the elastic part of the bound, w2_el = omega_0^2 max(1, sigma_1 sigma_2)^2, against the
largest eigenvalue of M^-1 K of the elastic terms at the current state (K by finite differences of
the force, ARPACK's Lanczos, as at build time), and the last estimate of ``--iterations`` power
iterations run every ``--every`` steps (warm-started) against it.

``run`` replaces the elastic part of the bound, every ``--every`` steps, by ``--margin`` x the
measured largest eigenvalue (never below the value at rest) and lets it grow with max(1, sigma_1
sigma_2)^2 in between, as the package's bound does. ``--estimate lanczos`` measures it with ARPACK
(a fixed start vector, so runs repeat), ``--estimate power`` with ``--iterations`` power iterations
warm-started from the last estimate's vector (what a device kernel would do cheaply). The contact's
step proposals read the same w2_el, so they relax with it; ``--contact-on-bound`` keeps them on the
package's bound and applies the measured one to the global step only; ``--contact-safety`` sets the
safety factor of the barrier's proposals (0.7 in the package). It prints steps, energy error
and status; ``--out`` stores the energy and the step against time (.npz).

A study prototype: the estimate runs on the host, between steps.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np
import warp as wp

from gelparticles.build import build
from gelparticles.model import State
from gelparticles.scene import Scene
from gelparticles.stepper import ADAPT_EVERY, Stepper
from gelparticles.terms import stable_frequency_sq


class Estimator:
    """The largest eigenvalue of M^-1 K_el [1/s^2] at a given configuration of a built simulation."""

    def __init__(self, sim, method: str, iterations: int):
        self.sim, self.method, self.iterations = sim, method, iterations
        m = sim.model
        self.elastic = [t for t in sim.terms if t.elastic]
        self.scratch = State.at_rest(m)
        self.vec3 = wp.types.vector(3, m.scalar)
        self.mass = np.repeat(m.mass.numpy().astype(float), 3)
        self.eps = 1e-3 * m.spacing
        self.u = np.random.default_rng(0).choice([-1.0, 1.0], size=3 * m.count)

    def _force(self, x):
        m, st = self.sim.model, self.scratch
        st.x.assign(wp.array(x.reshape(-1, 3), dtype=self.vec3, device=m.device))
        st.f.zero_()
        for t in self.elastic:
            t.apply(m, st)
        return st.f.numpy().astype(np.float64).reshape(-1)

    def __call__(self, x0: np.ndarray) -> float:
        if self.method == "lanczos":      # ARPACK at these positions, as at build time
            return stable_frequency_sq(self.sim.model, self.elastic, positions=x0)
        x0 = x0.reshape(-1)
        f0 = self._force(x0)

        def minv_k(u):
            s = self.eps / max(np.abs(u).max(), 1e-300)
            return -(self._force(x0 + s * u) - f0) / s / self.mass

        lam = 0.0
        for _ in range(self.iterations):
            w = minv_k(self.u)
            lam = float((self.u * self.mass * w).sum() / (self.u * self.mass * self.u).sum())
            self.u = w / np.abs(w).max()
        return lam


def scene_for(a) -> Scene:
    return Scene.from_dict({"name": "tracked", "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": a.velocity},
                            "lattice": {"resolution": a.resolution}, "ground": {"contact": a.contact}})


def ratios(a):
    sc = scene_for(a)
    sim = build(sc)
    st = Stepper(sim)
    est = Estimator(sim, "lanczos", 0)
    power = Estimator(sim, "power", a.iterations)
    tau, t, k, lam_p = sc.scales.time, 0.0, 0, float("nan")
    at = [float(x) for x in a.at.split(",")]
    print(f"omega_0^2 at rest {sim.lam_bands[0]:.4g} 1/s^2; power estimate: {a.iterations} iterations every {a.every} steps")
    print("| s | w2_el (bound) [1/s^2] | largest eigenvalue now [1/s^2] | bound / largest | power estimate / largest | "
          "max sigma_1 sigma_2 |")
    print("|---|---|---|---|---|---|")
    for i in range(10**7):
        if i % a.every == 0 and i > 0:
            lam_p = power(sim.state.x.numpy().astype(float))
        st.step(i % 256, i)
        t += float(sim.control.dt.numpy()[0])
        if t / tau >= at[k]:
            w2 = float(sim.control.w2_el.numpy()[0])
            lam = est(sim.state.x.numpy().astype(float))
            print(f"| {t / tau:.2f} | {w2:.3g} | {lam:.3g} | {w2 / lam:.2f} | {lam_p / lam:.2f} | "
                  f"{float(sim.elastic.s_max.numpy()[0]):.2f} |", flush=True)
            k += 1
            if k == len(at):
                return 0


def run(a):
    from gelparticles.runner import simulate
    plain = Stepper.step

    def step(self, slot, i):
        sim = self.sim
        if not hasattr(self, "_est"):
            self._est = Estimator(sim, a.estimate, a.iterations)
            self._lam = sim.lam_bands[0]                 # measured / max(1, s)^2, as the stepper's lam
            if a.contact_on_bound:                       # the global step reads its own w2
                self._w2 = wp.zeros(1, dtype=sim.model.scalar, device=sim.model.device)
                self.adapt_args = [self._w2] + self.adapt_args[1:]
        if i % a.every == 0 and i > 0:
            s = max(1.0, float(sim.elastic.s_max.numpy()[0]))
            lam = max(a.margin * self._est(sim.state.x.numpy().astype(float)), sim.lam_bands[0]) / s**2
            if a.contact_on_bound:
                self._lam = lam
            else:
                self.lam.assign(np.array([lam]))
        if a.contact_on_bound and i % ADAPT_EVERY == 0:
            s = max(1.0, float(sim.elastic.s_max.numpy()[0]))
            self._w2.assign(np.array([self._lam * s**2]))
        return plain(self, slot, i)

    if a.estimate != "none":
        Stepper.step = step
    if a.contact_safety > 0:
        import gelparticles.terms as T
        init = T.GroundContactTerm.__init__

        def stricter(self, *args, **kw):
            init(self, *args, **kw)
            self.safety = a.contact_safety
        T.GroundContactTerm.__init__ = stricter
    sc = scene_for(a)
    r = simulate(sc)
    summ = r.summary()
    print(f"steps {summ['steps']}  energy error {summ['energy_error']:.2e}  status {r.status}  {r.status_message}")
    if a.out:
        np.savez(a.out, s_obs=r.t_obs / sc.scales.time, energy=r.total_energy, s=r.t / sc.scales.time, dt=r.dt)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("mode", choices=["ratios", "run"])
    p.add_argument("--resolution", type=int, default=10)
    p.add_argument("--velocity-ratio", dest="velocity", type=float, default=1.5)
    p.add_argument("--at", default="0.5,1.0,1.6,2.2,3.0")
    p.add_argument("--estimate", choices=["none", "lanczos", "power"], default="lanczos")
    p.add_argument("--iterations", type=int, default=6)
    p.add_argument("--every", type=int, default=64)
    p.add_argument("--margin", type=float, default=2.0)
    p.add_argument("--contact", choices=["barrier", "constraint"], default="barrier",
                   help="ground.contact of the scene")
    p.add_argument("--contact-on-bound", action="store_true")
    p.add_argument("--contact-safety", type=float, default=0.0,
                   help="the barrier's own safety factor in its step proposals (0: the package's 0.7)")
    p.add_argument("--out", default="")
    a = p.parse_args(argv)
    return ratios(a) if a.mode == "ratios" else run(a)


if __name__ == "__main__":
    sys.exit(main())
