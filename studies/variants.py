"""Discretisation variants that were measured against the continuum and not adopted.

    python studies/variants.py thin-skin SCENE OUT.npz [--skin 0.5] [--set key=value ...]
    python studies/variants.py mass-shift SCENE OUT.npz [--mass-fraction 0.25] [--set key=value ...]
    python studies/variants.py spread-contact SCENE OUT.npz [--spread 1.2] [--set key=value ...]
    python studies/variants.py bulk-viscosity SCENE OUT.npz [--coefficient 0.3] [--compression-only] [--set ...]
    python studies/variants.py constraint-height SCENE OUT.npz [--height 0.3] [--set ...]
    python studies/variants.py hold-contact SCENE OUT.npz [--height 0.5] [--set ...]

Each runs one scene like studies/curve.py (same OUT.npz) with the package's point set or masses
replaced for this process only:

* ``thin-skin``: shells whose outer shell is ``--skin`` h thick (its points keep a lateral spacing
  of h, so they carry less volume) and ``ground.ramp = skin / 2``, so the lumped mass that meets the
  floor sits closer to the surface. Bond weights below 0.05 are raised to 0.05 (the patch-test
  weights go slightly negative on this point set; the count is printed).
* ``mass-shift``: the outer shell's mass x ``--mass-fraction``, the rest moved to the next shell
  (volumes, and so the elastic forces, unchanged; total mass and centre of mass kept; the moment of
  inertia falls by a few %), the mass-redistribution idea of Khenous, Laborde & Renard (2008) for
  contact chatter in elastodynamics. The stable-step estimate sees the new masses.
* ``spread-contact``: the ground barrier of each outer-shell particle acts on the weighted mean
  height of the outer-shell particles within ``--spread`` h of it (weights (1 - d^2/r^2)^2, summing
  to 1), and its force is shared among them with the same weights: the energy sum_p U(g_p) of the
  contact patches, so the force is its exact gradient and the run conserves energy. Interior
  particles keep their own barrier. (A float32 prototype with its own warp kernels, for this study
  only: the package's kernels live in kernels/.)
* ``bulk-viscosity``: the Kelvin-Voigt term replaced by a volumetric viscosity zeta = ``--coefficient``
  rho c_d h (Cauchy stress zeta tr(D) I: it damps only changes of volume, which the nearly
  incompressible gel hardly makes, and it vanishes with h like the artificial viscosity of shock
  codes). ``--also-bulk-viscosity C`` adds it to any other variant. Its step is not bounded for the
  viscosity: at V/Vc = 2.5 it runs into the energy guard.
* ``constraint-height``: ``ground.contact = constraint`` with the plane of the particle centres at
  ``--height`` h instead of h/2.
* ``hold-contact``: the constraint, but a particle that has landed is held on the plane (pulled back
  as well as pushed) while the ball's momentum points down; unilateral again once it points up.

docs/convergence.md ("The contact layer") records what they gave.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))


def thin_skin(skin: float):
    import gelparticles.lattice as L
    from scipy.spatial.transform import Rotation

    def shell_points(radius, resolution, seed=0):
        h = radius / resolution
        r0 = (3.0 / (4.0 * math.pi)) ** (1.0 / 3.0) * h
        r_in = radius - skin * h
        m = max(1, int(round((r_in - r0) / h)))
        b = list(r0 + (r_in - r0) * np.arange(m + 1) / m) + [radius]
        rng = np.random.default_rng(seed)
        pts, vols = [np.zeros((1, 3))], [np.array([4.0 / 3.0 * math.pi * r0**3])]
        for k in range(len(b) - 1):
            vk = 4.0 / 3.0 * math.pi * (b[k + 1] ** 3 - b[k] ** 3)
            rk = 0.5 * (b[k] + b[k + 1])
            nk = max(4, int(round((4 * math.pi * rk**2 / h**2) if k == m else vk / h**3)))
            turn = Rotation.random(random_state=rng).as_matrix()
            pts.append(rk * L.fibonacci_sphere(nk) @ turn.T)
            vols.append(np.full(nk, vk / nk))
        x = np.concatenate(pts)
        surface = np.zeros(len(x), dtype=bool)
        surface[-len(pts[-1]):] = True
        return x, np.concatenate(vols), surface

    weights = L._cached_patch_weights

    def clipped(*a, **k):
        w, r0, r1 = weights(*a, **k)
        print(f"thin-skin: {int((w < 0.05).sum())} of {len(w)} bond weights raised to 0.05 (min {w.min():.3g})",
              file=sys.stderr)
        return np.maximum(w, 0.05), r0, r1

    L.shell_points = shell_points
    L._cached_patch_weights = clipped
    return [f"ground.ramp={skin / 2}"]


def mass_shift(fraction: float):
    import warp as wp

    import gelparticles.build as B
    import gelparticles.model as M
    import gelparticles.terms as T
    build_model, sfs = M.build_model, T.stable_frequency_sq

    def shifted(lat, E, rho, nu, device="cpu", precision="float32"):
        vol = lat.volumes
        r = np.linalg.norm(lat.positions, axis=1)
        outer = lat.surface
        nxt = (~outer) & (r > r[~outer].max() - 0.25 * lat.spacing)
        mvol = vol.copy()
        mvol[outer] *= fraction
        mvol[nxt] += (1 - fraction) * vol[outer].sum() / nxt.sum()
        model = build_model(lat, E, rho, nu, device, precision)
        m = rho * mvol
        model.mass = wp.array(m, dtype=model.scalar, device=device)
        model.inv_mass = wp.array(1.0 / m, dtype=model.scalar, device=device)
        model._mass_volumes = mvol
        print(f"mass-shift: moment of inertia x {(m * r**2).sum() / (rho * vol * r**2).sum():.4f}", file=sys.stderr)
        return model

    def stable(model, *a, **k):
        lat, saved = model.lattice, model.lattice.volumes
        lat.volumes = model._mass_volumes          # the estimate takes density x volumes as the mass
        try:
            return sfs(model, *a, **k)
        finally:
            lat.volumes = saved

    M.build_model = B.build_model = shifted
    T.stable_frequency_sq = B.stable_frequency_sq = stable
    return []


def spread_contact(radius: float):
    import warp as wp
    from scipy.spatial import cKDTree

    import gelparticles.terms as T

    x_min = wp.constant(1e-3)

    @wp.func
    def barrier(g: float, g_hat: float, kappa: float):
        """(force, energy, stiffness) of the barrier of kernels/contact.py at height g (g < g_hat),
        with its linear continuation below x_min g_hat."""
        r = wp.max(g / g_hat, x_min)
        om = 1.0 - r
        lr = wp.log(r)
        fz = kappa * g_hat * (om * om / r - 2.0 * om * lr)
        u = -kappa * g_hat * g_hat * om * om * lr
        kk = kappa * (4.0 * om / r + om * om / (r * r) - 2.0 * lr)
        if g < x_min * g_hat:
            dg = x_min * g_hat - g
            u = u + fz * dg + 0.5 * kk * dg * dg
            fz = fz + kk * dg
        return wp.vec3(fz, u, kk)

    @wp.kernel
    def patch_force(x: wp.array(dtype=wp.vec3), sidx: wp.array(dtype=wp.int32), off: wp.array(dtype=wp.int32),
                    nbr: wp.array(dtype=wp.int32), w: wp.array(dtype=float), kappa: float, g_hat: float,
                    pf: wp.array(dtype=float), pk: wp.array(dtype=float), pg: wp.array(dtype=float), e_c: wp.array(dtype=float)):
        p = wp.tid()
        g = float(0.0)
        for k in range(off[p], off[p + 1]):
            g += w[k] * x[nbr[k]][2]
        pg[p] = g
        b = wp.vec3(0.0, 0.0, 0.0)
        if g < g_hat:
            b = barrier(g, g_hat, kappa)
        pf[p] = b[0]
        pk[p] = b[2]
        e_c[sidx[p]] = b[1]

    @wp.kernel
    def apply_ground(x: wp.array(dtype=wp.vec3), v: wp.array(dtype=wp.vec3), inv_mass: wp.array(dtype=float),
                     w2_el: wp.array(dtype=float), kappa: float, g_hat: float, safety: float,
                     is_surf: wp.array(dtype=wp.int32), toff: wp.array(dtype=wp.int32), tsrc: wp.array(dtype=wp.int32),
                     tw: wp.array(dtype=float), pf: wp.array(dtype=float), pk: wp.array(dtype=float), pg: wp.array(dtype=float),
                     slot: int, f: wp.array(dtype=wp.vec3), fn: wp.array(dtype=float), e_c: wp.array(dtype=float),
                     ground_force: wp.array(dtype=float), dt_next: wp.array(dtype=float)):
        i = wp.tid()
        vz = wp.min(v[i][2], 0.0)
        fz = float(0.0)
        if is_surf[i] == 1:
            kk = float(0.0)
            gmin = float(1e30)
            for k in range(toff[i], toff[i + 1]):
                p = tsrc[k]
                fz += tw[k] * pf[p]
                kk += tw[k] * tw[k] * pk[p]
                gmin = wp.min(gmin, pg[p])
            g = wp.min(x[i][2], gmin)
            if g < 2.0 * g_hat and vz < 0.0:
                wp.atomic_min(dt_next, 0, 0.5 * wp.max(g, x_min * g_hat) / (-vz))
            if kk > 0.0:
                wp.atomic_min(dt_next, 0, safety * 2.0 / wp.sqrt(w2_el[0] + 4.0 * kk * inv_mass[i]))
        else:
            g = x[i][2]
            if g < 2.0 * g_hat and vz < 0.0:
                wp.atomic_min(dt_next, 0, 0.5 * wp.max(g, x_min * g_hat) / (-vz))
            b = wp.vec3(0.0, 0.0, 0.0)
            if g < g_hat:
                b = barrier(g, g_hat, kappa)
                wp.atomic_min(dt_next, 0, safety * 2.0 / wp.sqrt(w2_el[0] + 4.0 * b[2] * inv_mass[i]))
            fz = b[0]
            e_c[i] = b[1]
        if fz != 0.0:
            f[i] = f[i] + wp.vec3(0.0, 0.0, fz)
            wp.atomic_add(ground_force, slot, fz)
        fn[i] = fz

    class SpreadGround(T.GroundContactTerm):
        def __init__(self, model, *a, **k):
            super().__init__(model, *a, **k)
            lat = model.lattice
            X = lat.positions
            s = np.nonzero(lat.surface)[0]
            h = model.spacing
            tree = cKDTree(X[s])
            lists = tree.query_ball_point(X[s], radius * h)
            off = [0]; nbr = []; ww = []
            for p, L in enumerate(lists):
                L = np.asarray(L)
                d2 = ((X[s[L]] - X[s[p]]) ** 2).sum(1) / (radius * h) ** 2
                w = (1 - d2) ** 2
                w /= w.sum()
                nbr += list(s[L]); ww += list(w); off.append(len(nbr))
            off = np.array(off, np.int32); nbr = np.array(nbr, np.int32); ww = np.array(ww, np.float32)
            src = np.repeat(np.arange(len(s), dtype=np.int32), np.diff(off))
            order = np.argsort(nbr, kind="stable")
            toff = np.zeros(model.count + 1, np.int32)
            np.cumsum(np.bincount(nbr, minlength=model.count), out=toff[1:])
            d = model.device
            A = lambda a, t: wp.array(a, dtype=t, device=d)
            self.sidx, self.off, self.nbr, self.w = A(s.astype(np.int32), wp.int32), A(off, wp.int32), A(nbr, wp.int32), A(ww, float)
            self.toff, self.tsrc, self.tw = A(toff, wp.int32), A(src[order], wp.int32), A(ww[order], float)
            surf = np.zeros(model.count, np.int32); surf[s] = 1
            self.is_surf = A(surf, wp.int32)
            self.pf = wp.zeros(len(s), dtype=float, device=d); self.pk = wp.zeros_like(self.pf); self.pg = wp.zeros_like(self.pf)
            print(f"spread: {len(s)} patches, {len(nbr)/len(s):.1f} particles a patch", file=sys.stderr)

        def apply(self, model, state, slot=0):
            c = self.control
            wp.launch(patch_force, len(self.pf), device=model.device,
                      inputs=[state.x, self.sidx, self.off, self.nbr, self.w, float(self.kappa), float(self.g_hat)],
                      outputs=[self.pf, self.pk, self.pg, self.energy])
            wp.launch(apply_ground, model.count, device=model.device,
                      inputs=[state.x, state.v, model.inv_mass, c.w2_el, float(self.kappa), float(self.g_hat), float(self.safety),
                              self.is_surf, self.toff, self.tsrc, self.tw, self.pf, self.pk, self.pg, int(slot)],
                      outputs=[state.f, self.fn, self.energy, self.ground_force, c.dt_next])

    T.GroundContactTerm = SpreadGround
    return []


def bulk_viscosity(coefficient: float, compression_only: bool = False):
    """Replace the Kelvin-Voigt term by a bulk (volumetric) viscosity zeta = coefficient rho c_d h:
    Cauchy stress zeta tr(D) I, tr(D) = tr(dF/dt F^-1), first Piola-Kirchhoff J zeta tr(D) F^-T.
    Needs material.viscosity > 0 in the scene (any value: it only switches the term on)."""
    import warp as wp

    import gelparticles.terms as T
    from gelparticles.materials import wave_speeds

    @wp.kernel
    def bulk_stress(v: wp.array(dtype=wp.vec3), X: wp.array(dtype=wp.vec3), offsets: wp.array(dtype=wp.int32),
                    nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=float), Kinv: wp.array(dtype=wp.mat33),
                    F: wp.array(dtype=wp.mat33), zeta: float, only_comp: int, Av: wp.array(dtype=wp.mat33)):
        i = wp.tid()
        S = wp.mat33()
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            S += wvol[k] * wp.outer(v[j] - v[i], X[j] - X[i])
        dF = S * Kinv[i]
        Fi = F[i]
        J = wp.determinant(Fi)
        Finv = wp.inverse(Fi)
        trD = wp.trace(dF * Finv)
        if only_comp == 1 and trD > 0.0:
            trD = 0.0
        Av[i] = (J * zeta * trD) * wp.transpose(Finv) * Kinv[i]

    class BulkViscosity(T.ViscosityTerm):
        def __init__(self, model, eta_v, elastic):
            super().__init__(model, eta_v, elastic)
            c_d = wave_speeds(model.youngs_modulus, model.density, model.poissons_ratio)[0]
            self.zeta = coefficient * model.density * c_d * model.spacing
            print(f"bulk-viscosity: zeta = {self.zeta:.4g} Pa s (c_d = {c_d:.4g} m/s)", file=sys.stderr)

        def apply(self, model, state, slot=0):
            wp.launch(bulk_stress, model.count, device=model.device,
                      inputs=[state.v, model.X, model.offsets, model.nbrs, model.wvol, model.Kinv,
                              self.elastic_term.F, float(self.zeta), int(compression_only)], outputs=[self.Bv])
            wp.launch(self.k.visc_force, model.count, device=model.device,
                      inputs=[model.X, model.offsets, model.nbrs, model.wvol, model.vol, self.Bv], outputs=[state.f])

    T.ViscosityTerm = BulkViscosity
    return ["material.viscosity=1e-9"]


def constraint_height(height: float):
    """ground.contact = constraint with the plane of the particle centres at ``height`` h (0.5 in
    the package)."""
    import gelparticles.terms as T
    init = T.GroundConstraintTerm.__init__

    def shifted(self, model, *a, **k):
        init(self, model, *a, **k)
        self.z0 = height * model.spacing

    T.GroundConstraintTerm.__init__ = shifted
    return ["ground.contact=constraint"]


def hold_contact(height: float = 0.5):
    """ground.contact = constraint, but a particle that has landed is held on the plane (pulled
    back as well as pushed) while the ball's momentum still points down; once it points up, the
    constraint is unilateral again. Its energy column accumulates minus the constraint's work, as
    the package's constraint does."""
    import warp as wp

    import gelparticles.terms as T

    @wp.kernel
    def momentum(v: wp.array(dtype=wp.vec3), mass: wp.array(dtype=float), pz: wp.array(dtype=float)):
        i = wp.tid()
        wp.atomic_add(pz, 0, mass[i] * v[i][2])

    @wp.kernel
    def hold(x: wp.array(dtype=wp.vec3), v: wp.array(dtype=wp.vec3), mass: wp.array(dtype=float), z0: float,
             dt: wp.array(dtype=float), slot: int, pz: wp.array(dtype=float), landed: wp.array(dtype=wp.int32),
             f: wp.array(dtype=wp.vec3), fn: wp.array(dtype=float), e_c: wp.array(dtype=float),
             ground_force: wp.array(dtype=float)):
        i = wp.tid()
        h = dt[0]
        lam = mass[i] * ((z0 - x[i][2]) / h - v[i][2]) / h - f[i][2]
        fz = float(0.0)
        if lam > 0.0:
            fz = lam
            landed[i] = 1
        elif landed[i] == 1 and pz[0] < 0.0:
            fz = lam
        if fz != 0.0:
            f[i] = f[i] + wp.vec3(0.0, 0.0, fz)
            wp.atomic_add(ground_force, slot, fz)
            e_c[i] = e_c[i] - fz * h * 0.5 * (v[i][2] + (z0 - x[i][2]) / h)   # as the package's constraint
        fn[i] = fz

    init = T.GroundConstraintTerm.__init__

    class Held(T.GroundConstraintTerm):
        def __init__(self, model, *a, **k):
            init(self, model, *a, **k)
            self.z0 = height * model.spacing
            self.pz = wp.zeros(1, dtype=float, device=model.device)
            self.landed = wp.zeros(model.count, dtype=wp.int32, device=model.device)

        def apply(self, model, state, slot=0):
            self.pz.zero_()
            wp.launch(momentum, model.count, device=model.device, inputs=[state.v, model.mass], outputs=[self.pz])
            wp.launch(hold, model.count, device=model.device,
                      inputs=[state.x, state.v, model.mass, float(self.z0), self.control.dt, int(slot), self.pz, self.landed],
                      outputs=[state.f, self.fn, self.energy, self.ground_force])

    T.GroundConstraintTerm = Held
    return ["ground.contact=constraint"]


def surface_patch(penalty: float = 50.0):
    """The ground acting on a reconstructed surface rather than on particle centres: each outer
    particle carries a disc of the ball's surface, area A = 4 pi R^2 / (outer particles), radius
    sqrt(A / pi), at h/2 beyond its centre along the current normal n = F^-T N / |F^-T N| (N the
    reference outward normal, F the particle's deformation gradient), so a tilted particle at the
    contact edge touches as soon as the lower rim of its patch does. The floor presses each
    patch point with p = K g (g its depth below z = 0, K = ``penalty`` E / h) integrated over the
    disc (3 radial x 8 angular points), the force acting on the particle's centre; interior
    particles meet the same pressure on an untilted disc. The step's floor is K A / m."""
    import warp as wp

    import gelparticles.terms as T

    shared = {}       # the elastic term, whose deformation gradients orient the patches
    neo_init = T.NeoHookeanTerm.__init__

    def neo(self, model, *a, **k):
        neo_init(self, model, *a, **k)
        shared["elastic"] = self

    @wp.kernel
    def patch_ground(x: wp.array(dtype=wp.vec3), X: wp.array(dtype=wp.vec3), F: wp.array(dtype=wp.mat33),
                     outer: wp.array(dtype=wp.int32), K: float, area: float, half_h: float, slot: int,
                     f: wp.array(dtype=wp.vec3), fn: wp.array(dtype=float), e_c: wp.array(dtype=float),
                     ground_force: wp.array(dtype=float)):
        i = wp.tid()
        n = wp.vec3(0.0, 0.0, -1.0)
        if outer[i] == 1:
            N = wp.normalize(X[i])
            n = wp.normalize(wp.transpose(wp.inverse(F[i])) * N)
        c = x[i] + half_h * n
        rho = wp.sqrt(area / 3.14159265)
        # the disc's steepest direction: t2 in the disc plane, t2_z = -sin(tilt) <= 0
        ez = wp.vec3(0.0, 0.0, 1.0)
        t2 = ez - wp.dot(ez, n) * n
        s = wp.length(t2)
        tz = float(0.0)
        if s > 1e-6:
            tz = -s                 # z of the unit vector down the slope of the disc
        fz = float(0.0)
        u = float(0.0)
        # 3-point Gauss-Legendre in r on [0, rho] (weight r dr), 8 points in angle
        for a in range(3):
            xa = float(0.0)
            wa = float(0.0)
            if a == 0:
                xa = -0.7745966692
                wa = 0.5555555556
            elif a == 1:
                xa = 0.0
                wa = 0.8888888889
            else:
                xa = 0.7745966692
                wa = 0.5555555556
            r = 0.5 * rho * (xa + 1.0)
            w_r = 0.5 * rho * wa * r
            for b in range(8):
                phi = 6.28318530718 * (float(b) + 0.5) / 8.0
                z = c[2] + r * wp.cos(phi) * tz
                if z < 0.0:
                    w = w_r * 6.28318530718 / 8.0 * (area / (3.14159265 * rho * rho))
                    fz = fz + w * K * (-z)
                    u = u + w * 0.5 * K * z * z
        if fz > 0.0:
            f[i] = f[i] + wp.vec3(0.0, 0.0, fz)
            wp.atomic_add(ground_force, slot, fz)
        fn[i] = fz
        e_c[i] = u

    class PatchGround(T.GroundContactTerm):
        def __init__(self, model, *a, **k):
            super().__init__(model, *a, **k)
            lat = model.lattice
            self.outer = wp.array(lat.surface.astype(np.int32), dtype=wp.int32, device=model.device)
            R = float(np.linalg.norm(lat.positions, axis=1).max()) + 0.5 * model.spacing
            self.area = 4 * math.pi * R * R / int(lat.surface.sum())
            self.K = penalty * model.youngs_modulus / model.spacing

        @property
        def nominal_stiffness(self):
            return self.K * self.area

        @property
        def working_stiffness(self):
            return self.K * self.area

        def apply(self, model, state, slot=0):
            el = shared["elastic"]
            wp.launch(patch_ground, model.count, device=model.device,
                      inputs=[state.x, model.X, el.F, self.outer, float(self.K), float(self.area),
                              float(0.5 * model.spacing), int(slot)],
                      outputs=[state.f, self.fn, self.energy, self.ground_force])

    T.NeoHookeanTerm.__init__ = neo
    T.GroundContactTerm = PatchGround
    return []


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("variant", choices=["thin-skin", "mass-shift", "spread-contact", "bulk-viscosity",
                                      "constraint-height", "hold-contact", "surface-patch"])
    p.add_argument("scene")
    p.add_argument("out")
    p.add_argument("--skin", type=float, default=0.5)
    p.add_argument("--mass-fraction", type=float, default=0.25)
    p.add_argument("--spread", type=float, default=1.2, help="patch radius of spread-contact, in h")
    p.add_argument("--coefficient", type=float, default=0.3, help="bulk-viscosity: zeta / (rho c_d h)")
    p.add_argument("--compression-only", action="store_true")
    p.add_argument("--height", type=float, default=0.5, help="constraint-height: plane of the centres, in h")
    p.add_argument("--also-bulk-viscosity", type=float, default=0.0,
                   help="add the bulk viscosity of bulk-viscosity with this coefficient to any variant")
    p.add_argument("--penalty", type=float, default=50.0, help="surface-patch: floor pressure per depth [E / h]")
    p.add_argument("--set", action="append", default=[])
    a = p.parse_args(argv)
    extra = {"thin-skin": lambda: thin_skin(a.skin), "mass-shift": lambda: mass_shift(a.mass_fraction),
             "spread-contact": lambda: spread_contact(a.spread),
             "bulk-viscosity": lambda: bulk_viscosity(a.coefficient, a.compression_only),
             "constraint-height": lambda: constraint_height(a.height),
             "hold-contact": lambda: hold_contact(a.height),
             "surface-patch": lambda: surface_patch(a.penalty)}[a.variant]()
    if a.also_bulk_viscosity > 0 and a.variant != "bulk-viscosity":
        extra += bulk_viscosity(a.also_bulk_viscosity, a.compression_only)
    if not any(x.startswith("ground.contact") for x in a.set + extra):
        extra = ["ground.contact=barrier"] + extra       # the variants of the barrier, as recorded
    import curve
    sets = [x for s in a.set + extra for x in ("--set", s)]
    return curve.main([a.scene, a.out] + sets)


if __name__ == "__main__":
    sys.exit(main())
