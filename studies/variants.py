"""Discretisation variants that were measured against the continuum and not adopted.

    python studies/variants.py thin-skin SCENE OUT.npz [--skin 0.5] [--set key=value ...]
    python studies/variants.py mass-shift SCENE OUT.npz [--mass-fraction 0.25] [--set key=value ...]
    python studies/variants.py spread-contact SCENE OUT.npz [--spread 1.2] [--set key=value ...]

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


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("variant", choices=["thin-skin", "mass-shift", "spread-contact"])
    p.add_argument("scene")
    p.add_argument("out")
    p.add_argument("--skin", type=float, default=0.5)
    p.add_argument("--mass-fraction", type=float, default=0.25)
    p.add_argument("--spread", type=float, default=1.2, help="patch radius of spread-contact, in h")
    p.add_argument("--set", action="append", default=[])
    a = p.parse_args(argv)
    extra = {"thin-skin": lambda: thin_skin(a.skin), "mass-shift": lambda: mass_shift(a.mass_fraction),
             "spread-contact": lambda: spread_contact(a.spread)}[a.variant]()
    import curve
    sets = [x for s in a.set + extra for x in ("--set", s)]
    return curve.main([a.scene, a.out] + sets)


if __name__ == "__main__":
    sys.exit(main())
