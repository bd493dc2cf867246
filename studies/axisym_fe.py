"""Independent continuum reference: an axisymmetric finite-element ball hitting a rigid floor.

    python studies/axisym_fe.py --velocity-ratio 0.8 --cells 24 --out out/fe_v0.8_n24.npz

The same gel as the particle model (the neo-Hookean energy of kernels/neohookean.py, Smith et al.
2018: W = mu/2 (tr F^T F - 3) + lam'/2 (J - a)^2 - mu^2/(2 lam'), lam' = lambda + mu,
a = 1 + mu/lam'), discretised in the (r, z) half plane of the ball: an O-grid (a rectangular core
and three blocks out to the sphere) of linear triangles, total Lagrangian, the hoop stretch r/R as
F_33; the first term on each triangle, the volumetric term on the nodes (averaged nodal pressure,
Bonet & Burton 1998: nodal J = current / reference nodal volume), so the nearly incompressible
gel does not lock. Lumped masses, velocity Verlet with a step from the largest eigenvalue of
M^-1 K (x 0.2: the volumetric stiffness grows under compression), a frictionless floor z = 0 as a
stiff conservative penalty on the surface nodes (pressure 50 E g / h, g the penetration); F(t) is
the sum of the penalty forces. It shares no code with the particle solver: it is the continuum
answer the particle F(t) should converge to (docs/convergence.md).

Output: an .npz with s_raw, f_raw (F / Fc against s = t / tau_c, s = 0 when the undeformed sphere
touches), s, f (smoothed over 0.33 tau_c) and a JSON summary (energy error, restitution, F_m).
"""
from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np



def ogrid(R: float, n: int, core: float = 0.5):
    """Nodes (N, 2) [(r, z)] and quads (E, 4) of the half disk r >= 0 of radius R.

    Core rectangle [0, a] x [-a, a] (n x 2n cells), three outer blocks (n cells along the core edge
    (2n for the right one) by m radial cells) blended linearly from the core edge to the arc."""
    a = core * R
    m = max(2, int(round(n * (1.0 - core) / core * 0.8)))
    pts, quads = [], []

    def block(P):   # P: (ni+1, nj+1, 2) grid -> nodes and quads (counterclockwise in (r, z))
        ni, nj = P.shape[0] - 1, P.shape[1] - 1
        base = sum(len(p) for p in pts)
        pts.append(P.reshape(-1, 2))
        idx = base + np.arange((ni + 1) * (nj + 1)).reshape(ni + 1, nj + 1)
        q = np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]], axis=-1).reshape(-1, 4)
        quads.append(q)

    s = np.linspace(0, 1, n + 1)
    s2 = np.linspace(0, 1, 2 * n + 1)
    t = np.linspace(0, 1, m + 1)
    # core: i along r, j along z
    rr, zz = np.meshgrid(a * s, -a + 2 * a * s2, indexing="ij")
    block(np.stack([rr, zz], axis=-1))
    # bottom block: i along the core's lower edge (r from 0 to a), j outwards
    inner = np.stack([a * s, -a * np.ones_like(s)], axis=-1)
    th = -math.pi / 2 + s * math.pi / 4
    outer = R * np.stack([np.cos(th), np.sin(th)], axis=-1)
    P = inner[:, None, :] * (1 - t)[None, :, None] + outer[:, None, :] * t[None, :, None]
    block(P[:, ::-1][:, ::-1])
    # right block: i outwards, j along the core's right edge (z from -a to a)
    inner = np.stack([a * np.ones_like(s2), -a + 2 * a * s2], axis=-1)
    th = -math.pi / 4 + s2 * math.pi / 2
    outer = R * np.stack([np.cos(th), np.sin(th)], axis=-1)
    P = inner[None, :, :] * (1 - t)[:, None, None] + outer[None, :, :] * t[:, None, None]
    block(P)
    # top block: i along the core's upper edge (r from 0 to a), j outwards
    inner = np.stack([a * s, a * np.ones_like(s)], axis=-1)
    th = math.pi / 2 - s * math.pi / 4
    outer = R * np.stack([np.cos(th), np.sin(th)], axis=-1)
    P = inner[:, None, :] * (1 - t)[None, :, None] + outer[:, None, :] * t[None, :, None]
    block(P)
    X = np.concatenate(pts)
    Q = np.concatenate(quads)
    # merge the nodes that the blocks share
    key = np.round(X / (R * 1e-9)).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    X = X[first]
    Q = inv.reshape(-1)[Q]
    # orient every quad counterclockwise in (r, z)
    d = X[Q]
    area2 = np.sum(d[:, :, 0] * np.roll(d[:, :, 1], -1, axis=1) - np.roll(d[:, :, 0], -1, axis=1) * d[:, :, 1], axis=1)
    Q[area2 < 0] = Q[area2 < 0][:, ::-1]
    return X, Q


def triangles(Q: np.ndarray) -> np.ndarray:
    """Split each quad into two triangles, alternating the diagonal (a union-jack-like pattern
    without a preferred direction)."""
    a, b, c, d = Q.T
    flip = (np.arange(len(Q)) % 2) == 1
    t1 = np.where(flip[:, None], np.stack([a, b, d], 1), np.stack([a, b, c], 1))
    t2 = np.where(flip[:, None], np.stack([b, c, d], 1), np.stack([a, c, d], 1))
    return np.concatenate([t1, t2])


def run(velocity_ratio: float, cells: int, nu: float = 0.499, R: float = 0.025, E: float = 1.24e4,
        rho: float = 1060.0, duration_nd: float = 4.0, penalty: float = 50.0, safety: float = 0.2,
        stop_at_tangle: bool = False):
    X, Q = ogrid(R, cells)
    T = triangles(Q)
    nn = len(X)
    mu = E / (2 * (1 + nu))
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    lam_p = lam + mu
    a_rest = 1 + mu / lam_p
    Xt = X[T]                                                        # (E, 3, 2)

    def geometry(P):
        """Area (E,), centroid radius (E,), dA/dx_a (E, 3, 2) of triangles with corners P (E, 3, 2)."""
        r, z = P[..., 0], P[..., 1]
        A = 0.5 * ((r[:, 1] - r[:, 0]) * (z[:, 2] - z[:, 0]) - (r[:, 2] - r[:, 0]) * (z[:, 1] - z[:, 0]))
        rb, zb = np.roll(r, -1, axis=1), np.roll(z, -1, axis=1)     # next corner b
        rc, zc = np.roll(r, -2, axis=1), np.roll(z, -2, axis=1)     # the one after, c
        dA = 0.5 * np.stack([zb - zc, rc - rb], axis=-1)
        return A, r.mean(axis=1), dA

    A0, Rc, dA0 = geometry(Xt)
    if np.any(A0 <= 0):
        raise ValueError("inverted reference triangle")
    V0 = 2 * math.pi * Rc * A0                                       # element volume
    V0n = np.zeros(nn)
    np.add.at(V0n, T, np.repeat(V0[:, None] / 3, 3, axis=1))        # nodal volumes
    m = rho * V0n
    # gradients of the linear shape functions in the reference plane: dN_a/dX = dA/dX_a / A (E, 3, 2)
    dN = dA0 / A0[:, None, None]
    axis = X[:, 0] < 1e-12 * R
    h = math.sqrt(2 * np.min(A0))
    rb = np.linalg.norm(X, axis=1)
    surf = np.abs(rb - R) < 1e-9 * R
    area = np.zeros(nn)
    sid = np.nonzero(surf)[0]
    order = sid[np.argsort(np.arctan2(X[sid, 1], X[sid, 0]))]
    seg = np.linalg.norm(np.diff(X[order], axis=0), axis=1)
    rmid = 0.5 * (X[order][1:, 0] + X[order][:-1, 0])
    segA = 2 * math.pi * rmid * seg
    np.add.at(area, order[1:], 0.5 * segA)
    np.add.at(area, order[:-1], 0.5 * segA)
    kpen = penalty * E * area / h
    Vc = math.sqrt(E / rho)
    tau = R / Vc
    Fc = E * R * R
    V = velocity_ratio * Vc
    om2 = np.max(kpen[surf] / m[surf])

    def forces(x):
        P = x[T]
        A, rc, dA = geometry(P)
        Fp = np.einsum("eak,eal->ekl", P, dN)                      # in-plane F (E, 2, 2)
        F33 = rc / Rc
        # deviatoric-free part mu/2 (tr F^T F - 3) on each element (constant strain)
        fe = -V0[:, None, None] * mu * np.einsum("ekl,eal->eak", Fp, dN)
        fe[:, :, 0] -= (V0 * mu * F33 / (3 * Rc))[:, None]
        # volumetric part on the nodes (averaged nodal pressure, Bonet & Burton 1998):
        # U = sum_a V0_a W(J_a), J_a = v_a / V0_a, v_a = sum_e v_e / 3, v_e = 2 pi r_c A
        ve = 2 * math.pi * rc * A
        vn = np.zeros(nn)
        np.add.at(vn, T, np.repeat(ve[:, None] / 3, 3, axis=1))
        Jn = vn / V0n
        pn = lam_p * (Jn - a_rest)
        pe = pn[T].mean(axis=1)
        dve = 2 * math.pi * (rc[:, None, None] * dA)
        dve[:, :, 0] += 2 * math.pi * A[:, None] / 3
        fe -= pe[:, None, None] * dve
        f = np.zeros_like(x)
        np.add.at(f, T, fe)
        U = np.sum(V0 * 0.5 * mu * (np.sum(Fp * Fp, axis=(1, 2)) + F33 ** 2 - 3.0))
        U += np.sum(V0n * (0.5 * lam_p * (Jn - a_rest) ** 2 - 0.5 * mu * mu / lam_p))
        g = np.minimum(x[:, 1], 0.0)
        fn = -kpen * g
        f[:, 1] += fn
        U += np.sum(0.5 * kpen * g * g)
        return f, fn.sum(), U, Jn

    # stable step: largest eigenvalue of M^-1 K at the reference state (power iteration on force
    # differences), then Verlet's 2 / omega with the penalty's own frequency added
    rng = np.random.default_rng(0)
    u = rng.standard_normal(X.shape)
    u[axis, 0] = 0.0
    xf = X.copy()
    xf[:, 1] += 2 * R
    f_ref = forces(xf)[0]
    eps = 1e-6 * R
    lam_max = 0.0
    for _ in range(100):
        u /= np.linalg.norm(u)
        Ku = -(forces(xf + eps * u)[0] - f_ref) / eps / m[:, None]
        Ku[axis, 0] = 0.0
        lam_max = float(np.sum(u * Ku))
        u = Ku
    dt = safety * 2.0 / math.sqrt(lam_max * 1.05 + om2)
    x = X.copy()
    x[:, 1] += R + 1e-6 * h       # lowest node just above the floor; s = 0 at touch
    v = np.zeros_like(X)
    v[:, 1] = -V
    f, _, U0, _ = forces(x)
    E0 = 0.5 * np.sum(m * (v * v).sum(1)) + U0
    nsteps = int(math.ceil(duration_nd * tau / dt))
    ts, Fs, Es, Jmin = [], [], [], 1.0
    s_tangle = None
    s_inverted = None
    t0 = time.perf_counter()
    for k in range(nsteps):
        v += 0.5 * dt * f / m[:, None]
        v[axis, 0] = 0.0
        x += dt * v
        x[axis, 0] = 0.0
        f, Fn, U, Jn = forces(x)
        v += 0.5 * dt * f / m[:, None]
        v[axis, 0] = 0.0
        ts.append((k + 1) * dt)
        Fs.append(Fn)
        if k % 20 == 0:
            Es.append(0.5 * np.sum(m * (v * v).sum(1)) + U)
            Jmin = min(Jmin, float(Jn.min()))
            if not np.isfinite(Es[-1]):
                s_tangle = (k + 1) * dt / tau
                break
            inverted = bool(Jn.min() <= 0.0 or np.any(geometry(x[T])[0] <= 0.0))
            if inverted and s_inverted is None:
                # the mesh has tangled: a node's volume or an element's area is no longer positive
                s_inverted = (k + 1) * dt / tau
            if inverted and stop_at_tangle:
                s_tangle = s_inverted
                break
        if k > 100 and Fn == 0.0 and np.sum(m * v[:, 1]) > 0 and x[:, 1].min() > 0.05 * R:
            break
    wall = time.perf_counter() - t0
    return {"s": np.asarray(ts) / tau, "f": np.asarray(Fs) / Fc,
            "energy_error": float(np.max(np.abs(np.asarray(Es) - E0)) / E0),
            "restitution": float(np.sum(m * v[:, 1]) / (m.sum() * V)), "nodes": nn, "elements": len(T),
            "dt_nd": dt / tau, "steps": len(ts), "wall_s": wall, "h_min_over_R": h / R, "min_J_node": Jmin,
            "velocity_ratio": velocity_ratio, "nu": nu, "cells": cells, "penalty": penalty, "safety": safety,
            "s_tangle": s_tangle, "s_inverted": s_inverted}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", type=float, required=True)
    p.add_argument("--cells", type=int, default=16, help="cells along the core's short edge")
    p.add_argument("--nu", type=float, default=0.499)
    p.add_argument("--duration", type=float, default=4.0, help="simulated time [tau_c]")
    p.add_argument("--penalty", type=float, default=50.0, help="floor penalty pressure per penetration [E / h]")
    p.add_argument("--safety", type=float, default=0.2, help="step as a fraction of Verlet's limit")
    p.add_argument("--stop-at-tangle", action="store_true",
                   help="end the run when a node's volume or an element's area turns non-positive (s_tangle)")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    out = run(a.velocity_ratio, a.cells, a.nu, duration_nd=a.duration, penalty=a.penalty, safety=a.safety,
              stop_at_tangle=a.stop_at_tangle)
    from scipy.ndimage import uniform_filter1d

    su = np.linspace(out["s"][0], out["s"][-1], 20000)
    fu = np.interp(su, out["s"], out["f"])
    size = int(round(0.33 / (su[1] - su[0]))) | 1
    fs = uniform_filter1d(fu, size=size, mode="constant", cval=0.0)
    i = int(np.argmax(fs))
    meta = {k: v for k, v in out.items() if k not in ("s", "f")}
    meta.update({"peak_force_nd": float(fs[i]), "peak_time_nd": float(su[i])})
    # the first peak of the smoothed F(t) (the first local maximum above half of the largest), and
    # whether its window lies wholly before the mesh tangled
    from scipy.signal import find_peaks
    pk, _ = find_peaks(fs, prominence=0.05 * fs.max())
    first = int(pk[0]) if len(pk) else i
    meta.update({"first_peak_force_nd": float(fs[first]), "first_peak_time_nd": float(su[first]),
                 "first_peak_valid": bool(out["s_inverted"] is None or su[first] + 0.165 < out["s_inverted"])})
    np.savez(a.out, s_raw=out["s"], f_raw=out["f"], s=su, f=fs, summary=json.dumps(meta))
    print(json.dumps(meta))


if __name__ == "__main__":
    main()
