"""One velocity-Verlet step of a built Simulation, entirely on the device."""
from __future__ import annotations

import numpy as np
import warp as wp

from .build import Simulation

#: the adaptive step re-reads the elastic stiffening every ADAPT_EVERY steps
ADAPT_EVERY = 4


class Stepper:
    """Velocity Verlet with an adaptive step held in a device scalar:

        [every ADAPT_EVERY steps: stiffening of the elastic terms -> elastic part of omega^2]
        v += dt/2 f/m; x += dt v; f = sum of the terms; v += dt/2 f/m; t += dt;
        dt <- min(safety 2 / omega, the steps the terms proposed)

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
        # the elastic terms' stiffening factor (a device scalar each term keeps; 0 until measured)
        self.stiffening = [t for t in sim.terms if t.elastic and t.s_max is not None]
        s_max = self.stiffening[0].s_max if self.stiffening else wp.zeros(1, dtype=m.scalar, device=m.device)
        bands = min(len(sim.lam_bands), s_max.shape[0])
        self.lam = wp.array(np.asarray(sim.lam_bands[:bands]), dtype=m.scalar, device=m.device)
        self.rate_args = [s_max, self.lam, int(bands)]
        wp.launch(k.elastic_rate, 1, device=m.device, inputs=self.rate_args, outputs=[c.w2_el])
        wp.launch(k.adapt_dt, 1, device=m.device, inputs=self.adapt_args, outputs=self.adapt_out)
        self.forces(0)

    def forces(self, slot: int):
        """f = the sum of every term's force (the reaction of this step goes to ``slot``)."""
        sim = self.sim
        sim.state.f.zero_()
        for t in sim.terms:
            t.apply(sim.model, sim.state, slot)

    def step(self, slot: int, step_index: int):
        """Advance one step; the ground force of this step goes to slot ``slot`` of the chunk buffer."""
        sim = self.sim
        m, st, k, c, d = sim.model, sim.state, sim.kernels, sim.control, sim.model.device
        if sim.adaptive and step_index % ADAPT_EVERY == 0 and self.stiffening:
            self.stiffening[0].stiffening(m)
            wp.launch(k.elastic_rate, 1, device=d, inputs=self.rate_args, outputs=[c.w2_el])
        wp.launch(k.kick_drift, m.count, device=d, inputs=[st.f, m.inv_mass, c.dt], outputs=[st.v, st.x])
        self.forces(slot)
        wp.launch(k.kick, m.count, device=d, inputs=[st.f, m.inv_mass, c.dt], outputs=[st.v])
        wp.launch(k.clock, 1, device=d, inputs=[c.dt, slot], outputs=[sim.t_device, sim.t_buf, sim.dt_buf])
        wp.launch(k.adapt_dt, 1, device=d, inputs=self.adapt_args, outputs=self.adapt_out)
