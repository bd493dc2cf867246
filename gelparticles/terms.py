"""Physical terms: one class per term, each with its kernel launches, its own buffers and its
declarations (the term protocol).

A term is a kernel file in ``kernels/``, one class here and one section (or key) of the scene
schema (gelparticles/scene.py); ``build_terms`` makes only the terms a scene enables. The stepper,
the observables, the guards and the result read what each term declares, never its name:

* ``apply(model, state, slot)`` adds the term's force [N] to ``state.f`` (``slot``: the step's index
  in the current chunk, for terms that record per step);
* ``energy_column`` / ``energy``: the name of the observable column that holds the term's energy and
  its per-particle energy (N,) [J], valid after ``apply`` or, for terms that compute it only when
  it is sampled, after ``update_energy(model, state)``; the energy guard and ``Result`` add every
  such column to the total energy (None: the term stores no energy, e.g. a dissipative one);
* ``columns()``: further observable columns (gelparticles.observables.Column);
* ``elastic``: part of the elastic operator whose largest eigenvalue sets the stable step; such a
  term may keep ``s_max`` (bands,) and ``bands``, the factor by which the largest frequency of each
  depth band (Model.band) grows with the deformation, which ``stiffening(model)`` re-measures
  (None: it does not stiffen);
* ``nominal_stiffness`` / ``working_stiffness`` [N/m]: a contact-like stiffness per particle added to
  omega^2 (as k/m) for the first step and as the floor of the adaptive step; a term that proposes a
  step writes it into ``control.dt_next`` (atomic min) during ``apply``;
* ``glassy_elastic``: an elastic term that stands for the elastic terms and this one together at
  frequencies above the term's relaxation (a viscoelastic gel's glassy modulus): the stable step is
  measured on it instead (None: the term adds no stiffness of its own);
* ``reaction``: the term carries the ground reaction: it sums its normal force of each step into
  ``ground_force`` (chunk,) [N] at ``slot``, which is F(t), and gives ``g_hat`` [m], the height
  of a particle centre where it starts to act (the ball starts 2 g_hat above it). Exactly one term
  of a scene does.

The recipe, worked for ground adhesion: docs/adding-a-term.md.
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np
import warp as wp
from scipy.optimize import brentq
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigsh

from . import kernels_loader
from .model import State
from .observables import Column
from .result import DISSIPATED_COLUMN
from .scene import SceneError


@dataclass
class StepControl:
    """Device scalars the stepper and the terms share (each (1,)): dt [s], the step in use;
    dt_next [s], the smallest step a term proposes during a step (reset by the stepper);
    w2_el [1/s^2], the elastic part of omega_max^2 (written by the stepper)."""

    dt: wp.array
    dt_next: wp.array
    w2_el: wp.array

    @classmethod
    def create(cls, scalar, device) -> "StepControl":
        return cls(wp.zeros(1, dtype=scalar, device=device), wp.array([1e30], dtype=scalar, device=device),
                   wp.zeros(1, dtype=scalar, device=device))


class Term:
    """Base of every term; the defaults declare nothing (see the module docstring)."""

    name = "term"
    energy_column: str | None = None
    energy = None
    elastic = False
    reaction = False
    nominal_stiffness = 0.0
    working_stiffness = 0.0
    g_hat = 0.0
    s_max = None
    glassy_elastic = None

    def apply(self, model, state, slot: int = 0):  # pragma: no cover - interface
        raise NotImplementedError

    def columns(self) -> list[Column]:
        return []

    def stiffening(self, model):
        """Re-measure ``s_max`` (elastic terms that stiffen)."""

    def update_energy(self, model, state):
        """Bring ``energy`` up to date (terms that compute it only when the observables are sampled)."""


def interior_moment(model) -> float:
    """m_omega = tr K of a full (interior) neighbourhood [m^5]."""
    return float(np.trace(model.K_host[model.lattice.interior_index()]))


class NeoHookeanTerm(Term):
    """Correspondence neo-Hookean solid with bond-level stabilisation (kernels/neohookean.py).

    Buffers: F (N,) mat33 [1]; B (N,) mat33 [Pa m^-5] = P K^-1 - c_s F/2; psi (N,) [Pa] strain-energy
    density; J (N,) [1]; energy (N,) [J] = V psi + E_s; s_max (bands,) the stiffening factor of
    each depth band of the stable-step bound (one band with run.step_bound = "global").
    Stabilisation constant c_s = G 6 mu / m_omega [Pa m^-5] (G = material.stabilization), so that
    E_s = G mu |grad u|^2 / 2 per volume for a non-affine displacement field of gradient ~ grad u.
    """

    name = "neo-hookean"
    energy_column = "elastic_energy"
    elastic = True

    def __init__(self, model, stabilization: float, bond_loop: str = "pairs", gent_limit: float | None = None,
                 moduli: tuple[float, float] | None = None, pool=None):
        """``moduli``: (lambda, mu) [Pa] in place of the model's (a viscoelastic gel's elastic term
        carries its relaxed moduli, PronyTerm). ``pool``: a gelparticles.threads.LaunchPool of more
        than one thread splits every launch over its threads (run.threads)."""
        self.k = kernels_loader.get(model.scalar)
        # Gent's limiting I1 - 3 (material.model = "gent"), as 1/J_m: 0 is the neo-Hookean solid
        self.inv_jm = 0.0 if gent_limit is None else 1.0 / float(gent_limit)
        if gent_limit is not None:
            self.name = "gent"
        self.bond_loop = bond_loop
        # one band of the stable-step bound: the global bound (a per-depth-band bound broke down
        # near V/Vc = 2.5 and was removed)
        self.band = wp.zeros(model.count, dtype=wp.int32, device=model.device)
        self.bands = 1
        n, d = model.count, model.device
        lam, mu = model.lame if moduli is None else moduli
        self.mu = mu
        self.lam_p = lam + mu
        self.a_rest = 1.0 + mu / self.lam_p
        self.c_s = stabilization * 6.0 * mu / interior_moment(model)
        self.F = wp.zeros(n, dtype=self.k.mat33, device=d)
        self.B = wp.zeros(n, dtype=self.k.mat33, device=d)
        self.psi = wp.zeros(n, dtype=model.scalar, device=d)
        self.J = wp.ones(n, dtype=model.scalar, device=d)
        self.energy = wp.zeros(n, dtype=model.scalar, device=d)
        self.s_max = wp.zeros(self.bands, dtype=model.scalar, device=d)
        self.S = wp.zeros(n, dtype=self.k.mat33, device=d) if bond_loop == "pairs" else None
        # the private shape sums nh_stress adds to S (none on one thread)
        self.S_none = wp.zeros((0, n), dtype=self.k.mat33, device=d)
        # a term whose stress joins this one's force pass (PronyTerm), called between the stress
        # and the force kernels
        self.overstress = None
        # the positions (state.x's pointer) at which the last force pass computed ``energy`` too
        self._energy_at = None
        # run.threads > 1: the particle ranges of each thread and, for the pair loop's scatter,
        # the private buffers (count - 1, N) of threads 1.. (gelparticles.threads)
        self.split = None
        if pool is not None and pool.count > 1:
            from .threads import Split
            offsets = (model.hoffsets if bond_loop == "pairs" else model.offsets).numpy()
            self.split = sp = Split(pool, offsets)
            if bond_loop == "pairs":
                self.S_parts = sp.parts(self.k.mat33, n, d)
                self.f_parts = sp.parts(self.k.vec3, n, d)
                self.e_parts = sp.parts(model.scalar, n, d)
            # one cache line a thread (16 floats): every particle of a range updates its thread's
            # maximum, and neighbouring rows in one line would be written from two cores at once
            self.s_parts = sp.parts(model.scalar, max(self.bands, 16), d, rows=sp.count)
            self._phases = {}        # the recorded launches of each phase, per state (_split_phases)

    def _stress_args(self, S):
        return [S(self.mu), S(self.lam_p), S(self.a_rest), S(self.c_s), S(self.inv_jm)]

    #: ``apply(..., energy=True)`` computes ``energy`` in the force pass (the pair loop)
    fuses_energy = True

    def apply(self, model, state, slot=0, energy=False):
        """Add the force to state.f. ``energy``: with the pair loop, also bring ``energy`` up to date
        in the same pass over the bonds (a sampled step), so that ``update_energy`` at these
        positions has nothing left to do."""
        fused = energy and self.bond_loop == "pairs"
        self._energy_at = state.x.ptr if fused else None
        if self.split is not None:
            return self._apply_split(model, state, fused)
        S, n, d = model.scalar, model.count, model.device
        if self.bond_loop == "pairs":
            self.S.zero_()
            wp.launch(self.k.nh_shape_pairs, n, device=d,
                      inputs=[0, state.x, model.X, model.hoffsets, model.hnbrs, model.hw, model.vol], outputs=[self.S])
            wp.launch(self.k.nh_stress, n, device=d, inputs=[0, self.S, self.S_none, model.Kinv, *self._stress_args(S)],
                      outputs=[self.F, self.B, self.psi, self.J])
            if self.overstress is not None:
                self.overstress.add_stress(model, self)
            pair = [0, state.x, model.X, model.hoffsets, model.hnbrs, model.hw, model.vol, self.B]
            if fused:
                self.energy.zero_()
                wp.launch(self.k.nh_force_energy_pairs, n, device=d, inputs=[*pair, self.F, self.psi, S(self.c_s)],
                          outputs=[state.f, self.energy])
            else:
                wp.launch(self.k.nh_force_pairs, n, device=d, inputs=[*pair, S(self.c_s)], outputs=[state.f])
        else:
            wp.launch(self.k.nh_deformation, n, device=d,
                      inputs=[0, state.x, model.X, model.offsets, model.nbrs, model.wvol, model.Kinv,
                              *self._stress_args(S)],
                      outputs=[self.F, self.B, self.psi, self.J])
            if self.overstress is not None:
                self.overstress.add_stress(model, self)
            wp.launch(self.k.nh_force, n, device=d,
                      inputs=[0, state.x, model.X, model.offsets, model.nbrs, model.wvol, model.vol, self.B,
                              S(self.c_s)], outputs=[state.f])

    def _record(self, kernel, size, first, inputs, outputs, device):
        """A launch recorded once (warp's Launch: replayed without packing its arguments again)."""
        return wp.launch(kernel, size, device=device, inputs=[first, *inputs], outputs=outputs, record_cmd=True).launch

    def _split_phases(self, model, state, what: str):
        """The recorded phases of ``what`` ("force", "force+energy" or "energy") for this state: a list of phases,
        each a list per thread of calls (gelparticles.threads: a phase starts once the one before it
        has finished on every thread). Kept per state (the run's and the step bound's scratch)."""
        key = (what, state.x.ptr, state.f.ptr)
        phases = self._phases.get(key)
        if phases is not None:
            return phases
        S, d, k, sp = model.scalar, model.device, self.k, self.split
        x, f = state.x, state.f
        rec = lambda kern, t, ins, outs: self._record(kern, sp.ranges[t][1] - sp.ranges[t][0],  # noqa: E731
                                                     sp.ranges[t][0], ins, outs, d)
        T = range(sp.count)
        # a cheap pass over every particle (the private sums) runs on the calling thread alone: a
        # phase's hand-over costs more than the pass
        whole = lambda kern, ins, outs: self._record(kern, model.count, 0, ins, outs, d)  # noqa: E731
        if what == "energy":
            if self.bond_loop == "pairs":
                args = [x, model.X, model.hoffsets, model.hnbrs, model.hw, model.vol, self.F, self.psi, S(self.c_s)]
                outs = [self.energy] + [self.e_parts[t] for t in range(sp.count - 1)]
                phases = [[[outs[t].zero_, rec(k.nh_energy_pairs, t, args, [outs[t]])] for t in T],
                      whole(k.add_parts, [self.e_parts], [self.energy])]
            else:
                args = [x, model.X, model.offsets, model.nbrs, model.wvol, model.vol, self.F, self.psi, S(self.c_s)]
                phases = [[[rec(k.nh_energy, t, args, [self.energy])] for t in T]]
        elif self.bond_loop == "pairs":
            pair = [x, model.X, model.hoffsets, model.hnbrs, model.hw, model.vol]
            S_out = [self.S] + [self.S_parts[t] for t in range(sp.count - 1)]
            f_out = [f] + [self.f_parts[t] for t in range(sp.count - 1)]
            e_out = [self.energy] + [self.e_parts[t] for t in range(sp.count - 1)]
            if what == "force+energy":     # a sampled step: the energy in the force pass
                force = [[f_out[t].zero_] * (t > 0) + [e_out[t].zero_,
                          rec(k.nh_force_energy_pairs, t, [*pair, self.B, self.F, self.psi, S(self.c_s)],
                              [f_out[t], e_out[t]])] for t in T]
                sums = [whole(k.add_parts, [self.f_parts], [f]), whole(k.add_parts, [self.e_parts], [self.energy])]
            else:
                force = [[f_out[t].zero_] * (t > 0) + [rec(k.nh_force_pairs, t, [*pair, self.B, S(self.c_s)], [f_out[t]])]
                         for t in T]
                sums = [whole(k.add_parts, [self.f_parts], [f])]
            phases = [
                [[S_out[t].zero_, rec(k.nh_shape_pairs, t, pair, [S_out[t]])] for t in T],
                [[rec(k.nh_stress, t, [self.S, self.S_parts, model.Kinv, *self._stress_args(S)],
                      [self.F, self.B, self.psi, self.J])] for t in T],
                "overstress", force, *sums]
        else:
            phases = [
                [[rec(k.nh_deformation, t, [x, model.X, model.offsets, model.nbrs, model.wvol, model.Kinv,
                                            *self._stress_args(S)], [self.F, self.B, self.psi, self.J])] for t in T],
                "overstress",
                [[rec(k.nh_force, t, [x, model.X, model.offsets, model.nbrs, model.wvol, model.vol, self.B,
                                      S(self.c_s)], [f])] for t in T]]
        self._phases[key] = phases
        return phases

    def _run_split(self, model, phases):
        """Each phase on the pool's threads in turn (a single call: on this thread alone)."""
        for phase in phases:
            if phase == "overstress":
                if self.overstress is not None:
                    self.overstress.add_stress(model, self)
            elif callable(phase):
                phase()
            else:
                self.split.pool.run(lambda t, calls=phase: [c() for c in calls[t]])

    def _apply_split(self, model, state, energy=False):
        """``apply`` with every launch split over the pool's threads (the phases of
        gelparticles.threads: a kernel that reads another range's output starts in the next one)."""
        self._run_split(model, self._split_phases(model, state, "force+energy" if energy else "force"))

    def update_energy(self, model, state):
        """energy = V psi + E_s per particle [J] at the current F (the observables call this);
        nothing to do where the last force pass computed it at these positions."""
        if self._energy_at == state.x.ptr:
            return
        if self.split is not None:
            self._run_split(model, self._split_phases(model, state, "energy"))
            return
        S, d, k = model.scalar, model.device, self.k
        if self.bond_loop == "pairs":
            self.energy.zero_()
            wp.launch(k.nh_energy_pairs, model.count, device=d,
                      inputs=[0, state.x, model.X, model.hoffsets, model.hnbrs, model.hw, model.vol, self.F, self.psi,
                              S(self.c_s)], outputs=[self.energy])
            return
        wp.launch(k.nh_energy, model.count, device=d,
                  inputs=[0, state.x, model.X, model.offsets, model.nbrs, model.wvol, model.vol, self.F, self.psi,
                          S(self.c_s)], outputs=[self.energy])

    def columns(self):
        return [Column("min_J", self.J, "min", "1")]

    def stiffening(self, model):
        """Launch the stiffening reduction (max sigma_1 sigma_2 of F per depth band) into ``s_max``."""
        self.s_max.zero_()
        S, d, k, sp = model.scalar, model.device, self.k, self.split
        args = [self.F, self.band, S(self.mu), S(self.lam_p), S(self.inv_jm)]
        if sp is None:
            wp.launch(k.stiffening, model.count, device=d, inputs=[0, *args], outputs=[self.s_max])
            return self.s_max

        def stiffening(t, first, size):
            self.s_parts[t].zero_()
            wp.launch(k.stiffening, size, device=d, inputs=[first, *args], outputs=[self.s_parts[t]])
        sp.run(stiffening)
        wp.launch(k.max_parts, self.bands, device=d, inputs=[self.s_parts], outputs=[self.s_max])
        return self.s_max


class SpringTerm(Term):
    """Bond-based springs, c = 2 mu / sum_j V_j |xi| xhat_x^2 xhat_y^2 (interior particle), so the
    lattice's shear modulus C_1212 equals mu = E/2.5 (nu = 1/4). energy (N,) [J]: half the pair
    energies of each particle; J (N,) stays 1 (central springs carry no deformation gradient)."""

    name = "spring"
    energy_column = "elastic_energy"
    elastic = True

    def __init__(self, model):
        self.k = kernels_loader.get(model.scalar)
        lat = model.lattice
        i = lat.interior_index()
        nb = lat.neighbors[lat.offsets[i]:lat.offsets[i + 1]]
        xi = lat.positions[nb] - lat.positions[i]
        L = np.linalg.norm(xi, axis=1)
        hat = xi / L[:, None]
        mu = model.youngs_modulus / 2.5
        self.c = 2.0 * mu / float(np.sum(lat.volumes[nb] * L * hat[:, 0] ** 2 * hat[:, 1] ** 2))
        n, d = model.count, model.device
        self.J = wp.ones(n, dtype=model.scalar, device=d)
        self.energy = wp.zeros(n, dtype=model.scalar, device=d)

    def apply(self, model, state, slot=0):
        wp.launch(self.k.spring_force, model.count, device=model.device,
                  inputs=[state.x, model.X, model.offsets, model.nbrs, model.vol, model.scalar(self.c)],
                  outputs=[state.f, self.energy])


class ViscosityTerm(Term):
    """Kelvin-Voigt viscosity eta_v [Pa s] (kernels/damping.py); needs the F of the neo-Hookean term.
    Buffer Bv (N,) mat33 [Pa s m^-5] = P_v K^-1. Dissipative: no energy column."""

    name = "viscosity"

    def __init__(self, model, eta_v: float, elastic: NeoHookeanTerm):
        self.k = kernels_loader.get(model.scalar)
        self.eta = eta_v
        self.elastic_term = elastic
        self.Bv = wp.zeros(model.count, dtype=self.k.mat33, device=model.device)

    def apply(self, model, state, slot=0):
        wp.launch(self.k.visc_stress, model.count, device=model.device,
                  inputs=[state.v, model.X, model.offsets, model.nbrs, model.wvol, model.Kinv,
                          self.elastic_term.F, model.scalar(self.eta)], outputs=[self.Bv])
        wp.launch(self.k.visc_force, model.count, device=model.device,
                  inputs=[model.X, model.offsets, model.nbrs, model.wvol, model.vol, self.Bv], outputs=[state.f])


class PronyTerm(Term):
    """Shear viscoelasticity with a loss tangent flat over a band (kernels/viscoelastic.py; only
    built when material.loss_tangent > 0): the Prony series of gelparticles.prony on the deviatoric
    strain, moduli mu_k = g_k mu [Pa] and relaxation times tau_k [s] (K,), beside the elastic term,
    which then carries the relaxed moduli (mu_inf = g_inf mu; lambda raised by 2 (mu - mu_inf)/3 so
    the bulk modulus stays), so that the shear storage modulus at material.loss_reference is the
    scene's mu. Its stress joins the elastic term's force pass (F S K^-1 added to that term's B
    between its stress and force kernels: one neighbour loop for both), so ``apply`` adds nothing
    itself. Buffers: Q (N, K) mat33 [Pa] the branch stresses; C_prev (N,) mat33 [1] C at the
    last step; S (N,) mat33 [Pa] their sum; energy (N,) [J] the
    work the branches have taken (stored and dissipated), column ``viscoelastic_work``, so the total
    energy stays conserved and energy_error measures the integration. glassy_elastic: the elastic
    term at the glassy moduli (mu_inf + sum mu_k), on which the stable step is measured."""

    name = "prony"
    energy_column = "viscoelastic_work"

    def __init__(self, model, series, elastic: NeoHookeanTerm, control: StepControl, glassy: NeoHookeanTerm):
        self.k = kernels_loader.get(model.scalar)
        self.series = series
        self.elastic_term = elastic
        self.control = control
        self.glassy_elastic = glassy
        mu = model.lame[1]
        n, d = model.count, model.device
        self.branches = len(series.g)
        self.mu_k = wp.array(np.asarray(series.g) * mu, dtype=model.scalar, device=d)
        self.tau_k = wp.array(np.asarray(series.tau), dtype=model.scalar, device=d)
        # (K,) this step's decay [1] and gain [Pa] of each branch (kernels/viscoelastic.py)
        self.a_k = wp.zeros(self.branches, dtype=model.scalar, device=d)
        self.g_k = wp.zeros(self.branches, dtype=model.scalar, device=d)
        self.Q = wp.zeros((n, self.branches), dtype=self.k.mat33, device=d)
        self.C_prev = wp.array(np.tile(np.eye(3), (n, 1, 1)), dtype=self.k.mat33, device=d)
        self.S = wp.zeros(n, dtype=self.k.mat33, device=d)
        self.energy = wp.zeros(n, dtype=model.scalar, device=d)
        elastic.overstress = self

    @staticmethod
    def moduli(model, series) -> tuple[tuple[float, float], tuple[float, float]]:
        """((lambda, mu) relaxed, (lambda, mu) glassy) [Pa] of ``series`` on the model's moduli,
        the bulk modulus lambda + 2 mu / 3 kept."""
        lam, mu = model.lame
        bulk = lam + 2.0 * mu / 3.0
        mu_r, mu_g = series.g_inf * mu, series.glassy * mu
        return (bulk - 2.0 * mu_r / 3.0, mu_r), (bulk - 2.0 * mu_g / 3.0, mu_g)

    def add_stress(self, model, elastic: NeoHookeanTerm):
        """Advance the branches to the elastic term's new F and add their stress to its B."""
        wp.launch(self.k.prony_coefficients, self.branches, device=model.device,
                  inputs=[self.mu_k, self.tau_k, self.control.dt], outputs=[self.a_k, self.g_k])
        wp.launch(self.k.prony_stress, model.count, device=model.device,
                  inputs=[elastic.F, model.Kinv, model.vol, self.a_k, self.g_k, int(self.branches)],
                  outputs=[self.Q, self.C_prev, self.S, elastic.B, self.energy])

    def apply(self, model, state, slot=0):
        """Nothing: the force is the elastic term's (``add_stress``)."""


#: kappa = ground.stiffness x E h / BARRIER_HOLD: with g_hat = h/2 a contact pressure
#: ground.stiffness x E on a particle's h^2 holds its centre at 0.47 h (phi(0.94) = 1 / 1.19 in
#: GroundContactTerm.working_stiffness's notation), i.e. the ball's surface on the ground.
BARRIER_HOLD = 1.19


class GroundContactTerm(Term):
    """Barrier ground at z = 0 (kernels/contact.py); carries the ground reaction.

    kappa = ground.stiffness x E h / BARRIER_HOLD [N/m]; activation distance g_hat = ground.ramp x h
    [m] (h/2 by default: the ball's nominal surface, h/2 beyond the outer particle centres).
    Buffers: fn (N,) [N] normal force per particle, energy (N,) [J] barrier energy; ground_force (C,)
    [N] the summed reaction per step of the current chunk. Proposes a step into control.dt_next.
    """

    name = "ground"
    energy_column = "contact_energy"
    reaction = True

    def __init__(self, model, control: StepControl, stiffness_factor: float, ramp_factor: float, chunk: int,
                 damping: float = 0.0, safety: float = 0.7):
        self.k = kernels_loader.get(model.scalar)
        self.control = control
        self.damping = damping
        self.safety = safety
        h = model.spacing
        self.kappa = stiffness_factor * model.youngs_modulus * h / BARRIER_HOLD
        self.youngs_modulus = model.youngs_modulus
        self.spacing = h
        self.g_hat = ramp_factor * h
        self.contact_radius = 0.5 * h
        n, d = model.count, model.device
        self.fn = wp.zeros(n, dtype=model.scalar, device=d)
        self.energy = wp.zeros(n, dtype=model.scalar, device=d)
        self.ground_force = wp.zeros(chunk, dtype=model.scalar, device=d)

    def stiffness_at(self, x: float) -> float:
        """df_n/d(-g) = kappa b''(x g_hat) [N/m] at relative height x = g / g_hat."""
        return self.kappa * (-2.0 * math.log(x) + 4.0 * (1 - x) / x + (1 - x) ** 2 / x**2)

    @property
    def nominal_stiffness(self) -> float:
        """Barrier stiffness at x = 1/2 [N/m] (the initial step estimate adds it to the elastic omega^2)."""
        return self.stiffness_at(0.5)

    @property
    def working_stiffness(self) -> float:
        """Barrier stiffness at the height where it carries a contact pressure E on a particle's
        h^2 [N/m]: the adaptive step's floor. (For the stiff default, 167 E, that height is
        0.93-0.95 g_hat, where the barrier is ~20x softer than at g_hat/2: a floor there would cut
        every step for a stiffness no particle feels. Particles pressed deeper propose their own,
        smaller step.)"""
        h = self.spacing
        target = self.youngs_modulus * h * h / (self.kappa * self.g_hat)   # phi(x) = pressure E

        def phi(x):
            return (1 - x) ** 2 / x - 2 * (1 - x) * math.log(x) - target
        x = brentq(phi, 1e-9, 1 - 1e-12, xtol=1e-14)   # phi decreases from +inf to -target on (0, 1)
        return self.stiffness_at(x)

    def apply(self, model, state, slot=0):
        S = model.scalar
        c = self.control
        wp.launch(self.k.ground_contact, model.count, device=model.device,
                  inputs=[state.x, state.v, model.inv_mass, c.w2_el, S(self.kappa), S(self.g_hat),
                          S(self.safety), S(self.damping), int(slot)],
                  outputs=[state.f, self.fn, self.energy, self.ground_force, c.dt_next])


class GroundConstraintTerm(GroundContactTerm):
    """Rigid ground as a unilateral constraint on the particle centres, z_i >= h/2 (the nominal
    surface of the ball is h/2 beyond its outer particle centres) (kernels/contact.py,
    ``ground_constraint``): the force is the least one that keeps each particle from passing the
    plane at the next step, so a particle that lands is stopped within one step (no contact spring,
    no stiffness of its own, no time-step limit; the kinetic energy of the landing particle's
    normal approach is lost, which vanishes as the surface meets the ground tangentially).
    Same buffers as GroundContactTerm; its energy column, ``ground_dissipated_energy`` [J], is the
    energy the constraint has taken out so far (per particle, accumulated over the half kicks that
    have applied its force, each with the step it took; v_kick (N,) [m/s] holds the velocity from
    which the next half kick's part is counted), so the total
    energy sampled at full steps stays conserved and ``energy_error`` measures the integration
    alone."""

    name = "ground"
    energy_column = DISSIPATED_COLUMN
    nominal_stiffness = 0.0
    working_stiffness = 0.0

    def __init__(self, model, control: StepControl, chunk: int):
        super().__init__(model, control, 0.0, 0.5, chunk, 0.0)
        self.z0 = 0.5 * model.spacing
        self._cmds = {}      # the recorded launch of each state (apply)
        # (N,) [m/s]: the normal velocity after this step's closing half kick, from which the next
        # step's opening half kick's work is accounted (with the step it takes)
        self.v_kick = wp.zeros(model.count, dtype=model.scalar, device=model.device)

    def apply(self, model, state, slot=0):
        # recorded once a state and replayed with this step's slot (no argument packing a step)
        cmd = self._cmds.get(state.x.ptr)
        if cmd is None:
            cmd = self._cmds[state.x.ptr] = wp.launch(
                self.k.ground_constraint, model.count, device=model.device,
                inputs=[state.x, state.v, model.mass, model.scalar(self.z0), self.control.dt, int(slot)],
                outputs=[state.f, self.fn, self.energy, self.v_kick, self.ground_force], record_cmd=True)
        cmd.set_param_at_index(5, int(slot))
        cmd.launch()


class FrictionTerm(Term):
    """Coulomb friction coefficient mu_f on the ground (only built when ground.friction > 0);
    reads the normal forces of the ground term. Dissipative: no energy column."""

    name = "friction"

    def __init__(self, model, mu_f: float, ground: GroundContactTerm, control: StepControl):
        self.k = kernels_loader.get(model.scalar)
        self.mu_f = mu_f
        self.ground = ground
        self.control = control

    def apply(self, model, state, slot=0):
        wp.launch(self.k.ground_friction, model.count, device=model.device,
                  inputs=[state.v, self.ground.fn, model.mass, model.scalar(self.mu_f), self.control.dt],
                  outputs=[state.f])


class AdhesionTerm(Term):
    """Ground adhesion (kernels/adhesion.py; only built when ground.adhesion > 0): a work of adhesion
    gamma = ground.adhesion [J/m^2] per area h^2, full strength at the ground term's g_hat and gone
    at g_hat + d, d = ground.adhesion_range x h [m]. Its pull is added to the ground reaction.
    energy (N,) [J]: -gamma h^2 phi(z) per particle; its stiffness, at most 6 gamma h^2 / d^2 [N/m],
    joins the step estimate."""

    name = "adhesion"
    energy_column = "adhesion_energy"

    def __init__(self, model, gamma: float, range_factor: float, ground: GroundContactTerm):
        self.k = kernels_loader.get(model.scalar)
        h = model.spacing
        self.gamma_area = gamma * h * h
        self.d = range_factor * h
        self.ground = ground
        self.energy = wp.zeros(model.count, dtype=model.scalar, device=model.device)

    @property
    def nominal_stiffness(self) -> float:
        return 6.0 * self.gamma_area / self.d**2

    @property
    def working_stiffness(self) -> float:
        return self.nominal_stiffness

    def apply(self, model, state, slot=0):
        S = model.scalar
        wp.launch(self.k.ground_adhesion, model.count, device=model.device,
                  inputs=[state.x, S(self.gamma_area), S(self.ground.g_hat), S(self.d), int(slot)],
                  outputs=[state.f, self.energy, self.ground.ground_force])


class GravityTerm(Term):
    """Weight m g pointing down (kernels/gravity.py; only built when gravity > 0).
    energy (N,) [J]: m g z per particle."""

    name = "gravity"
    energy_column = "gravity_energy"

    def __init__(self, model, g: float):
        self.k = kernels_loader.get(model.scalar)
        self.g = g
        self.energy = wp.zeros(model.count, dtype=model.scalar, device=model.device)

    def apply(self, model, state, slot=0):
        wp.launch(self.k.gravity, model.count, device=model.device,
                  inputs=[state.x, model.mass, model.scalar(self.g)], outputs=[state.f, self.energy])


#: Bumped whenever stable_frequency_sq changes what it returns (invalidates cached values).
_SPECTRUM_VERSION = "spectrum-1"


def _spectrum_key(model, elastic_terms, iterations, seed, free) -> str:
    """A hash of everything the rest spectrum depends on: the reference lattice (positions, volumes,
    bonds, weights), density, precision, each term's kind and constants, the thread count of its
    launches (their float rounding), the held particles and the iteration's settings."""
    key = hashlib.sha256()
    lat = model.lattice
    for a in (lat.positions, lat.volumes, lat.offsets, lat.neighbors, lat.weights()):
        key.update(np.ascontiguousarray(a).tobytes())
    if free is not None:
        key.update(np.ascontiguousarray(np.asarray(free, bool)).tobytes())
    parts = [_SPECTRUM_VERSION, model.density, str(model.scalar), model.device, iterations, seed]
    for t in elastic_terms:
        split = getattr(t, "split", None)
        parts += [type(t).__name__, getattr(t, "bond_loop", ""), split.count if split is not None else 1]
        parts += [repr(float(getattr(t, k))) for k in ("mu", "lam_p", "c_s", "inv_jm", "c") if hasattr(t, k)]
    key.update(repr(parts).encode())
    return key.hexdigest()[:32]


def stable_frequency_sq(model, elastic_terms, iterations: int = 60, seed: int = 0, free=None,
                        positions=None) -> float:
    """``_stable_frequency_sq``; at the reference state (``positions`` None) the value is cached on
    disk beside the patch weights (gelparticles.lattice.weights_cache_dir), under a hash of all it
    depends on (``_spectrum_key``): the same value, bit for bit, without the Lanczos solve."""
    from .lattice import save_to_cache, weights_cache_dir
    d = weights_cache_dir() if positions is None else None
    path = d / f"spectrum-{_spectrum_key(model, elastic_terms, iterations, seed, free)}.json" if d else None
    if path is not None and path.exists():
        try:
            return float(json.loads(path.read_text())["lam"])
        except (OSError, ValueError, KeyError, TypeError):
            pass
    lam = _stable_frequency_sq(model, elastic_terms, iterations, seed, free, positions)
    save_to_cache(path, lambda tmp: tmp.write_text(json.dumps({"lam": lam})))
    return lam


def _stable_frequency_sq(model, elastic_terms, iterations: int = 60, seed: int = 0, free=None,
                         positions=None) -> float:
    """Largest eigenvalue of M^{-1} K [1/s^2] of the elastic operator at the reference state, or at
    ``positions`` (N, 3) [m] (a deformed state: what the measured step bound estimates).

    K is applied matrix-free by finite differences of the force, K u ~ -(f(X + s u) - f(X)) / s
    (s scaled so that the largest displacement is 1e-3 h), and the largest eigenvalue of the
    symmetric M^{-1/2} K M^{-1/2} is found by ARPACK's Lanczos iteration (scipy ``eigsh``), which
    converges in a few dozen force evaluations where power iteration can stall on the irregular
    spectrum of an irregular point set (a stiff mode localised on a few particles). If ARPACK does
    not converge, the best of its estimate and ``iterations`` power iterations is returned (a lower
    bound, which run.safety < 1 covers). ``free`` (N,) bool: only these particles move (the others
    are held at rest), which gives the largest frequency of a region (the depth bands of the step).
    """
    lat = model.lattice
    x0 = lat.positions if positions is None else np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    eps = 1e-3 * model.spacing
    st = State.at_rest(model)
    vec3 = wp.types.vector(3, model.scalar)

    def force(xpos):
        st.x.assign(wp.array(xpos, dtype=vec3, device=model.device))
        st.f.zero_()
        for t in elastic_terms:
            t.apply(model, st)
        return st.f.numpy().astype(np.float64)

    f0 = force(x0)
    m = model.density * lat.volumes[:, None]
    dofs = np.repeat(np.ones(model.count, bool) if free is None else np.asarray(free, bool), 3)
    msq = np.sqrt(np.repeat(m[:, 0], 3))[dofs]

    def K(u):
        scale = eps / max(np.abs(u).max(), 1e-300)
        return -(force(x0 + scale * u) - f0) / scale

    def matvec(v):
        u = np.zeros(3 * model.count)
        u[dofs] = np.asarray(v).reshape(-1) / msq
        return K(u.reshape(-1, 3)).reshape(-1)[dofs] / msq

    n = int(dofs.sum())
    rng = np.random.default_rng(seed)
    start = rng.choice([-1.0, 1.0], size=n)
    lam = 0.0
    # the iteration runs on the operator in units of (c_d / h)^2, so that ARPACK's tolerances see
    # the same numbers at every size of ball (its absolute thresholds fail at ~1e-12 1/s^2)
    lam_, mu_ = model.lame
    unit = (lam_ + 2.0 * mu_) / (model.density * model.spacing ** 2)
    dimensional = matvec

    def matvec(v):  # noqa: F811
        return dimensional(v) / unit
    try:
        op = LinearOperator((n, n), matvec=matvec, dtype=np.float64)
        lam = float(eigsh(op, k=1, which="LA", v0=start, tol=1e-4, ncv=min(n - 1, 32),
                          maxiter=20 * n, return_eigenvectors=False)[0])
    except ArpackNoConvergence as err:
        lam = float(err.eigenvalues[0]) if len(err.eigenvalues) else 0.0
        v = start
        for _ in range(iterations):
            v = v / np.sqrt((v * v).sum())
            Kv = matvec(v)
            lam = max(lam, float((v * Kv).sum()))
            v = Kv
    return lam * unit


def build_terms(scene, model, chunk: int, control: StepControl, pool=None) -> list[Term]:
    """The terms a scene enables, in application order: elastic, viscoelastic branches, viscosity,
    gravity, ground, adhesion, friction. ``pool``: the run's gelparticles.threads.LaunchPool, whose
    threads the elastic term's launches are split over."""
    terms: list[Term] = []
    gent = scene.material.gent_limit if scene.material.model == "gent" else None
    prony = None
    if scene.loss_tangent > 0:
        from .prony import fit
        m = scene.material
        series = fit(scene.loss_tangent, tuple(m.loss_band), m.loss_reference)
        relaxed, glassy = PronyTerm.moduli(model, series)
        elastic = NeoHookeanTerm(model, scene.stabilization, scene.bond_loop, gent, moduli=relaxed, pool=pool)
        prony = PronyTerm(model, series, elastic, control,
                          NeoHookeanTerm(model, scene.stabilization, scene.bond_loop, gent, moduli=glassy, pool=pool))
    elif scene.material.model in ("neo-hookean", "gent"):
        elastic = NeoHookeanTerm(model, scene.stabilization, scene.bond_loop, gent, pool=pool)
    else:
        elastic = SpringTerm(model)
    terms.append(elastic)
    if prony is not None:
        terms.append(prony)
    if scene.material.viscosity > 0:
        if not isinstance(elastic, NeoHookeanTerm):
            raise SceneError("material.viscosity > 0 needs material.model = 'neo-hookean' (it uses the deformation gradient)")
        terms.append(ViscosityTerm(model, scene.material.viscosity, elastic))
    if scene.gravity > 0:
        # before the ground: the constraint balances every other normal force
        terms.append(GravityTerm(model, scene.gravity))
    if scene.ground.contact == "constraint":
        ground = GroundConstraintTerm(model, control, chunk)
    else:
        ground = GroundContactTerm(model, control, scene.ground_stiffness, scene.ground.ramp, chunk,
                                   scene.ground.damping, scene.run.safety)
    terms.append(ground)
    if scene.ground.adhesion > 0:
        terms.append(AdhesionTerm(model, scene.ground.adhesion, scene.ground.adhesion_range, ground))
    if scene.ground.friction > 0:
        terms.append(FrictionTerm(model, scene.ground.friction, ground, control))
    return terms
