"""One velocity-Verlet step of a built Simulation, entirely on the device."""
from __future__ import annotations

import numpy as np
import warp as wp

from .build import Simulation
from .model import State

#: the adaptive step re-reads the elastic stiffening every ADAPT_EVERY steps
ADAPT_EVERY = 4
#: run.step_bound = "measured": MEASURE_ITERATIONS warm-started power iterations every MEASURE_EVERY
#: steps (a multiple of ADAPT_EVERY), and the margin the measured eigenvalue is multiplied by (the
#: Rayleigh quotient of a few iterations is a lower bound: 0.76-1.04 of ARPACK's value through the
#: pancake, docs/speed.md and tests/test_step_bound.py)
MEASURE_EVERY = 128
MEASURE_ITERATIONS = 6
MEASURE_MARGIN = 2.0
#: each measurement starts from (1 - MEASURE_MIX) x the last vector + MEASURE_MIX x a fixed random
#: +-1 vector: a purely warm start kept the mode that had been the stiffest and missed the one that
#: set the step after take-off (0.48 of ARPACK's value at resolution 14, V/Vc 0.88, where the run
#: then blew up; docs/speed.md, "The measured bound")
MEASURE_MIX = 0.5


class MeasuredBound:
    """The largest eigenvalue of M^-1 K of the elastic terms at the current positions, by
    warm-started power iteration on the device (kernels/spectrum.py), for the global step.

    Buffers (N,) vec3: u, the iteration vector (max-norm 1) [1]; r, the fixed random vector (+-1)
    each measurement mixes into u (MEASURE_MIX) [1]; w, M^-1 K u [1/s^2]; f0, the elastic
    force [N] at x; a scratch State whose x is the probe x + eps u [m] and f its elastic force [N].
    Device scalars:
    lam_meas (2,): max(margin x the last estimate, the value at rest) [1/s^2] and the stiffening
    max(1, s) when it was taken (the rest value and 1 until the first estimate); w2_step [1/s^2],
    what the global step reads (``rate``). Nothing goes to the host."""

    def __init__(self, sim: Simulation, s_max, margin: float | None = None, iterations: int | None = None):
        m = sim.model
        margin = MEASURE_MARGIN if margin is None else margin
        self.sim, self.iterations = sim, int(MEASURE_ITERATIONS if iterations is None else iterations)
        self.k = sim.kernels
        self.elastic = sim.spectrum_terms or [t for t in sim.terms if t.elastic]
        self.s_max = s_max        # (>= 1,) the global stiffening factor, 0 where nothing stiffens
        self.scratch = State.at_rest(m)
        n, d = m.count, m.device
        rng = np.random.default_rng(0)
        self.r = wp.array(rng.choice([-1.0, 1.0], size=(n, 3)), dtype=self.k.vec3, device=d)
        self.u = wp.clone(self.r)
        self.mix = m.scalar(MEASURE_MIX)
        self.w = wp.zeros(n, dtype=self.k.vec3, device=d)
        self.f0 = wp.zeros(n, dtype=self.k.vec3, device=d)
        self.sums = wp.zeros(2, dtype=wp.float64, device=d)
        self.w_max = wp.zeros(1, dtype=m.scalar, device=d)
        self.eps = m.scalar(1e-3 * m.spacing)
        self.margin = m.scalar(margin)
        self.lam_rest = m.scalar(sim.lam_bands[0])
        # until the first measurement: the stiffening bound (the rest value grown with the stiffening)
        self.lam_meas = wp.array([sim.lam_bands[0], 1.0], dtype=m.scalar, device=d)
        self.w2_step = wp.array([sim.lam_bands[0]], dtype=m.scalar, device=d)

    def _scratch_force(self):
        """The elastic force [N] at the scratch positions, into the scratch State's f."""
        st = self.scratch
        st.f.zero_()
        for t in self.elastic:
            t.apply(self.sim.model, st)

    def measure(self, x):
        """``iterations`` power iterations at positions x (N,) vec3 [m] -> lam_meas."""
        m, k, d, n = self.sim.model, self.k, self.sim.model.device, self.sim.model.count
        st = self.scratch
        wp.copy(st.x, x)
        self._scratch_force()
        wp.copy(self.f0, st.f)
        wp.launch(k.spectrum_mix, n, device=d, inputs=[self.u, self.r, self.mix], outputs=[self.u])
        for _ in range(self.iterations):
            self.sums.zero_()
            self.w_max.zero_()
            wp.launch(k.spectrum_probe, n, device=d, inputs=[x, self.u, self.eps], outputs=[st.x])
            self._scratch_force()
            wp.launch(k.spectrum_rayleigh, n, device=d, inputs=[self.f0, st.f, self.u, m.mass, self.eps],
                      outputs=[self.w, self.sums, self.w_max])
            wp.launch(k.spectrum_normalise, n, device=d, inputs=[self.w, self.w_max], outputs=[self.u])
        wp.launch(k.spectrum_estimate, 1, device=d, inputs=[self.sums, self.s_max, self.margin, self.lam_rest],
                  outputs=[self.lam_meas])

    def rate(self, w2_el):
        """w2_step from the last estimate, the current stiffening and the stiffening bound w2_el."""
        wp.launch(self.k.measured_rate, 1, device=self.sim.model.device,
                  inputs=[self.lam_meas, self.s_max, w2_el], outputs=[self.w2_step])


class Stepper:
    """Velocity Verlet with an adaptive step held in a device scalar:

        [every ADAPT_EVERY steps: stiffening of the elastic terms -> elastic part of omega^2]
        v += dt/2 f/m; x += dt v; f = sum of the terms; v += dt/2 f/m; t += dt;
        dt <- min(safety 2 / omega, the steps the terms proposed)

    With run.step_bound = "measured" the global step reads MeasuredBound's w2_step (re-measured
    every MEASURE_EVERY steps) instead of the stiffening bound w2_el; the terms' own step proposals
    (the barrier's) keep reading w2_el.

    Creating it sets the first step and computes the initial forces."""

    def __init__(self, sim: Simulation):
        self.sim = sim
        m, c, k = sim.model, sim.control, sim.kernels
        run = sim.scene.run
        dt_fixed = m.scalar(sim.fixed_dt if sim.fixed_dt > 0 else (0.0 if sim.adaptive else sim.dt0))
        # the floor of the adaptive step: contact-like terms at their working stiffness (a fixed
        # step keeps the nominal, stiffer one of dt_crit)
        if sim.adaptive:
            k_floor = sum(t.working_stiffness for t in sim.terms)
        else:
            k_floor = sum(t.nominal_stiffness for t in sim.terms)
        self.adapt_args = [c.w2_el, m.scalar(k_floor / m.particle_mass), m.scalar(run.safety), dt_fixed]
        self.adapt_out = [c.dt_next, c.dt]
        self.every = run.observe_every
        # the elastic terms' stiffening factor (a device scalar each term keeps; 0 until measured)
        self.stiffening = [t for t in sim.terms if t.elastic and t.s_max is not None]
        s_max = self.stiffening[0].s_max if self.stiffening else wp.zeros(1, dtype=m.scalar, device=m.device)
        bands = min(len(sim.lam_bands), s_max.shape[0])
        self.lam = wp.array(np.asarray(sim.lam_bands[:bands]), dtype=m.scalar, device=m.device)
        self.rate_args = [s_max, self.lam, int(bands)]
        self.measured = MeasuredBound(sim, s_max) if (sim.adaptive and run.step_bound == "measured") else None
        if self.measured:
            self.adapt_args[0] = self.measured.w2_step
        # the step's own launches, recorded once with their arguments and replayed (the arguments
        # are device arrays and constants; the clock's slot is set each step)
        st, d = sim.state, m.device
        rec = lambda kern, dim, ins, outs: wp.launch(kern, dim, device=d, inputs=ins, outputs=outs,  # noqa: E731
                                                     record_cmd=True)
        self._rate = rec(k.elastic_rate, 1, self.rate_args, [c.w2_el])
        self._adapt = rec(k.adapt_dt, 1, self.adapt_args, self.adapt_out)
        self._kick_drift = rec(k.kick_drift, m.count, [st.f, m.inv_mass, c.dt], [st.v, st.x])
        self._kick = rec(k.kick, m.count, [st.f, m.inv_mass, c.dt], [st.v])
        self._clock = rec(k.clock, 1, [c.dt, 0], [sim.t_device, sim.t_buf, sim.dt_buf])
        self._rate.launch()
        if self.measured:
            self.measured.rate(c.w2_el)
        self._adapt.launch()
        self.forces(0)

    def forces(self, slot: int, energy: bool = False):
        """f = the sum of every term's force (the reaction of this step goes to ``slot``);
        ``energy``: the step will be sampled, and a term that can (``fuses_energy``) computes its
        energy in the same pass."""
        sim = self.sim
        sim.state.f.zero_()
        for t in sim.terms:
            if energy and getattr(t, "fuses_energy", False):
                t.apply(sim.model, sim.state, slot, energy=True)
            else:
                t.apply(sim.model, sim.state, slot)

    def step(self, slot: int, step_index: int):
        """Advance one step; the ground force of this step goes to slot ``slot`` of the chunk buffer."""
        sim = self.sim
        m, st, c = sim.model, sim.state, sim.control
        if sim.adaptive and step_index % ADAPT_EVERY == 0 and self.stiffening:
            self.stiffening[0].stiffening(m)
            self._rate.launch()
        if self.measured and step_index % ADAPT_EVERY == 0:
            # after the stiffening has read the last step's F; the probes' forces are overwritten
            # by this step's own force evaluation below
            if step_index % MEASURE_EVERY == 0 and step_index > 0:
                self.measured.measure(st.x)
            self.measured.rate(c.w2_el)
        self._kick_drift.launch()
        # the runner samples the observables after the steps that reach a multiple of
        # run.observe_every: their energy comes with the force
        self.forces(slot, energy=(step_index + 1) % self.every == 0)
        self._kick.launch()
        self._clock.set_param_at_index(1, slot)
        self._clock.launch()
        self._adapt.launch()
