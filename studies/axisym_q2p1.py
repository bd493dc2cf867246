"""Continuum reference through the pancake: an axisymmetric Q2/P1 finite-element ball, implicit in time.

    python studies/axisym_q2p1.py --velocity-ratio 1.5 --cells 12 --out out/q2_v1.5_n12.npz

The same gel as the particle model (the neo-Hookean energy of kernels/neohookean.py, Smith et al.
2018: W = mu/2 (tr F^T F - 3) + lam'/2 (J - a)^2 - mu^2/(2 lam'), lam' = lambda + mu,
a = 1 + mu/lam') on the (r, z) half plane of the ball, sharing no code with the particle solver
nor with studies/axisym_fe.py (whose linear triangles tangle in the pancake):

* **Elements**: 9-node quadrilaterals (Q2) on an O-grid (a rectangular core and three blocks out to
  the sphere, the arc nodes on the sphere), 3 x 3 Gauss points, total Lagrangian, the hoop stretch
  r/R as F_33. The volumetric term acts on the dilatation projected, element by element, onto the
  discontinuous linear field span{1, R, Z} (the L2 projection weighted by the reference volume):
  this is the Q2/P1 mixed element (discontinuous linear pressure p = lam' (Pi J - a)) with the
  pressure condensed out, stable (inf-sup) and free of volumetric locking at nu -> 1/2.
* **Time**: generalized-alpha (Chung & Hulbert, J. Appl. Mech. 60 (1993) 371) with spectral radius
  ``--rho-inf`` at infinite frequency (0.8: the unresolved volumetric modes are damped, the resolved
  ones hardly), Newton on the exact tangent (tested against finite differences) with a sparse
  direct solve each iteration.
* **Floor**: z = 0, a C1 penalty on the surface, integrated at Gauss points of the boundary edges
  (not at nodes): pressure p(g) = k g^2 / (2 delta) for a penetration g < delta, k (g - delta/2)
  beyond, k = ``--penalty`` x E / h, delta = 0.05 h; conservative (its energy is accounted).
* **Mass**: lumped (HRZ: the consistent diagonal scaled to each element's mass), and by default
  the surface nodes' mass moved to the interior nodes of the same element (the modified-mass idea of
  Khenous, Laborde & Renard, Eur. J. Mech. A/Solids 27 (2008) 918): the floor then acts on massless
  nodes, which cannot chatter. Total mass and, by the mesh's symmetry, the centre of mass are kept.

F(t) is the floor's total force. Output: an .npz like studies/axisym_fe.py (s_raw, f_raw, s, f
smoothed over 0.33 tau_c, and a JSON summary), s = t / tau_c from the undeformed sphere's touch.
"""
from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

GP1 = np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
GW1 = np.array([5.0, 8.0, 5.0]) / 9.0


def lag(xi):
    """1D quadratic Lagrange shape functions at nodes -1, 0, 1 and their derivatives, (..., 3)."""
    xi = np.asarray(xi, dtype=float)[..., None]
    L = np.concatenate([0.5 * xi * (xi - 1), 1 - xi * xi, 0.5 * xi * (xi + 1)], axis=-1)
    dL = np.concatenate([xi - 0.5, -2 * xi, xi + 0.5], axis=-1)
    return L, dL


def q2_mesh(R: float, n: int, core: float = 0.5):
    """Nodes (N, 2) [(r, z)] and 9-node elements (E, 9) of the half disk r >= 0 of radius R.

    Core [0, a] x [-a, a] with n x 2n elements, three outer blocks of m radial elements blended
    linearly from the core edge to the arc. Local node k = 3 i + j, i along the element's first
    direction (xi), j along the second (eta); every element has a positive Jacobian."""
    a = core * R
    m = max(2, int(round(n * (1.0 - core) / core * 0.8)))
    pts, elems = [], []
    base = [0]

    def block(P):
        ni, nj = (P.shape[0] - 1) // 2, (P.shape[1] - 1) // 2
        idx = base[0] + np.arange(P.shape[0] * P.shape[1]).reshape(P.shape[:2])
        base[0] += P.shape[0] * P.shape[1]
        pts.append(P.reshape(-1, 2))
        for i in range(ni):
            for j in range(nj):
                elems.append(idx[2 * i:2 * i + 3, 2 * j:2 * j + 3].reshape(-1))

    s = np.linspace(0, 1, 2 * n + 1)
    s2 = np.linspace(0, 1, 4 * n + 1)
    t = np.linspace(0, 1, 2 * m + 1)
    rr, zz = np.meshgrid(a * s, -a + 2 * a * s2, indexing="ij")
    block(np.stack([rr, zz], axis=-1))
    for inner, th in ((np.stack([a * s, -a * np.ones_like(s)], -1), -math.pi / 2 + s * math.pi / 4),
                      (np.stack([a * np.ones_like(s2), -a + 2 * a * s2], -1), -math.pi / 4 + s2 * math.pi / 2),
                      (np.stack([a * s, a * np.ones_like(s)], -1), math.pi / 2 - s * math.pi / 4)):
        outer = R * np.stack([np.cos(th), np.sin(th)], axis=-1)
        P = inner[:, None, :] * (1 - t)[None, :, None] + outer[:, None, :] * t[None, :, None]
        block(P)
    X = np.concatenate(pts)
    El = np.array(elems)
    key = np.round(X / (R * 1e-9)).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    X = X[first]
    El = inv.reshape(-1)[El]
    # orient: reverse the first direction where the Jacobian at the centre is negative
    L, dL = lag(0.0)
    dN = np.stack([np.einsum("a,b->ab", dL, L).reshape(9), np.einsum("a,b->ab", L, dL).reshape(9)], -1)
    Jc = np.einsum("ekd,kj->edj", X[El], dN)
    neg = np.linalg.det(Jc) < 0
    flip = (3 * (2 - np.arange(9) // 3) + np.arange(9) % 3)
    El[neg] = El[neg][:, flip]
    X[np.abs(X[:, 0]) < 1e-12 * R, 0] = 0.0
    return X, El


class Ball:
    """The discretised ball: reference geometry, Gauss data, masses, surface quadrature."""

    def __init__(self, R, cells, E, nu, rho, penalty, redistribute=True, nodal_contact=False):
        self.R, self.E, self.rho = R, E, rho
        X, El = q2_mesh(R, cells)
        self.X, self.El = X, El
        self.nn, self.ne = len(X), len(El)
        mu = E / (2 * (1 + nu))
        lam = E * nu / ((1 + nu) * (1 - 2 * nu))
        self.mu, self.lam_p = mu, lam + mu
        self.a_rest = 1 + mu / self.lam_p
        # Gauss points (9) of the element: shape functions N (9gp, 9) and derivatives (9gp, 9, 2)
        xi, eta = np.meshgrid(GP1, GP1, indexing="ij")
        w = np.outer(GW1, GW1).reshape(9)
        Lx, dLx = lag(xi.reshape(9))
        Ly, dLy = lag(eta.reshape(9))
        N = np.einsum("ga,gb->gab", Lx, Ly).reshape(9, 9)
        dN = np.stack([np.einsum("ga,gb->gab", dLx, Ly).reshape(9, 9),
                       np.einsum("ga,gb->gab", Lx, dLy).reshape(9, 9)], axis=-1)
        Xe = X[El]                                                   # (E, 9, 2)
        Jac = np.einsum("ekd,gkj->egdj", Xe, dN)                     # dX_d / dxi_j
        detJ = np.linalg.det(Jac)
        if np.any(detJ <= 0):
            raise ValueError("inverted reference element")
        Jinv = np.linalg.inv(Jac)
        self.N = N
        self.G = np.einsum("gkj,egjd->egkd", dN, Jinv)               # dN_k/dX (E, 9gp, 9, 2)
        self.Rg = np.einsum("gk,ek->eg", N, Xe[..., 0])              # reference radius (E, 9gp)
        Zg = np.einsum("gk,ek->eg", N, Xe[..., 1])
        self.dV = 2 * math.pi * self.Rg * detJ * w                   # reference volume weights
        # P1 projection: theta = Pi J, Pi = Phi (Phi^T W Phi)^-1 Phi^T W; W Pi is symmetric
        h = R / (2 * cells)
        self.h = h
        Rc = (self.dV * self.Rg).sum(1, keepdims=True) / self.dV.sum(1, keepdims=True)
        Zc = (self.dV * Zg).sum(1, keepdims=True) / self.dV.sum(1, keepdims=True)
        Phi = np.stack([np.ones_like(self.Rg), (self.Rg - Rc) / h, (Zg - Zc) / h], axis=-1)
        Gm = np.einsum("egi,eg,egj->eij", Phi, self.dV, Phi)
        self.Pi = np.einsum("egi,eij,eqj,eq->egq", Phi, np.linalg.inv(Gm), Phi, self.dV)
        self.WPi = self.dV[:, :, None] * self.Pi
        # lumped masses
        # HRZ lumping (Hinton, Rock & Zienkiewicz 1976): the consistent mass's diagonal scaled to the
        # element's mass; every node, the axis nodes included, gets a positive mass (the row sums
        # give the axis corners none, and such massless nodes distort the near-axis elements)
        diag = np.einsum("gk,eg->ek", N * N, self.dV)
        me = rho * diag * (self.dV.sum(1) / diag.sum(1))[:, None]  # (E, 9)
        rb = np.linalg.norm(X, axis=1)
        self.surface = np.abs(rb - R) < 1e-9 * R
        if redistribute:
            on = self.surface[El]
            moved = (me * on).sum(1)
            keep = me * (~on)
            me = keep + keep / keep.sum(1, keepdims=True) * moved[:, None]
        m = np.zeros(self.nn)
        np.add.at(m, El, me)
        self.m = m
        self.mass_total = float(m.sum())
        # surface edges (3 nodes each) and their Gauss quadrature (5 points)
        sid = np.nonzero(self.surface)[0]
        order = sid[np.argsort(np.arctan2(X[sid, 1], X[sid, 0]))]
        edges = np.stack([order[0:-1:2], order[1::2], order[2::2]], axis=1)
        g5, w5 = np.polynomial.legendre.leggauss(5)
        Ls, dLs = lag(g5)
        Xs = X[edges]                                                # (S, 3, 2)
        dXs = np.einsum("ekd,gk->egd", Xs, dLs)
        rs = np.einsum("ek,gk->eg", Xs[..., 0], Ls)
        self.edges, self.Ls = edges, Ls
        self.dA = 2 * math.pi * rs * np.linalg.norm(dXs, axis=-1) * w5   # (S, 5) reference area
        self.nodal_contact = nodal_contact
        hrz = np.einsum("gk,eg->ek", Ls * Ls, self.dA)
        hrz *= (self.dA.sum(1) / hrz.sum(1))[:, None]
        sarea = np.zeros(self.nn)
        np.add.at(sarea, edges, hrz)
        self.snodes = sid
        self.sarea = sarea[sid]
        self.kpen = penalty * E / h
        self.delta = 0.05 * h
        # sparsity: element dofs (E, 18), dof = 2 node + component
        self.edof = (2 * El[:, :, None] + np.arange(2)[None, None, :]).reshape(self.ne, 18)
        self.rows = np.repeat(self.edof, 18, axis=1).reshape(-1)
        self.cols = np.tile(self.edof, (1, 18)).reshape(-1)
        self.sdof = 2 * edges + 1                                    # z dofs of the edge nodes (S, 3)
        self.srows = np.repeat(self.sdof, 3, axis=1).reshape(-1)
        self.scols = np.tile(self.sdof, (1, 3)).reshape(-1)
        axis = X[:, 0] == 0.0
        fixed = 2 * np.nonzero(axis)[0]
        self.free = np.setdiff1d(np.arange(2 * self.nn), fixed)

    # -- elastic part --------------------------------------------------------------------------------
    def kinematics(self, x):
        xe = x[self.El]                                              # (E, 9, 2)
        F = np.einsum("eki,egkj->egij", xe, self.G)                  # in-plane F (E, g, 2, 2)
        r = np.einsum("gk,ek->eg", self.N, xe[..., 0])
        F33 = r / self.Rg
        D = F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0]
        cof = np.stack([np.stack([F[..., 1, 1], -F[..., 1, 0]], -1),
                        np.stack([-F[..., 0, 1], F[..., 0, 0]], -1)], -2)
        J = F33 * D
        theta = np.einsum("egq,eq->eg", self.Pi, J)
        p = self.lam_p * (theta - self.a_rest)
        c = np.einsum("egim,egkm->egki", cof, self.G)                # dD/dx_ki (E, g, 9, 2)
        dJ = F33[..., None, None] * c
        dJ[..., 0] += (self.N[None] / self.Rg[..., None]) * D[..., None]
        return F, F33, D, J, theta, p, c, dJ

    def energy_grad(self, x, tangent=False):
        """Strain energy [J], its gradient (N, 2) [N], and optionally the element Hessians (E, 18, 18)."""
        F, F33, D, J, theta, p, c, dJ = self.kinematics(x)
        mu, dV = self.mu, self.dV
        U = np.sum(dV * (0.5 * mu * (np.sum(F * F, axis=(-1, -2)) + F33 ** 2 - 3.0)
                         + 0.5 * self.lam_p * (theta - self.a_rest) ** 2 - 0.5 * mu * mu / self.lam_p))
        ge = mu * np.einsum("eg,egij,egkj->eki", dV, F, self.G)
        ge[..., 0] += mu * np.einsum("eg,eg,gk->ek", dV, F33 / self.Rg, self.N)
        ge += np.einsum("eg,egki->eki", dV * p, dJ)
        g = np.zeros((self.nn, 2))
        np.add.at(g, self.El, ge)
        if not tangent:
            return U, g, None, J
        NR = self.N[None] / self.Rg[..., None]                       # N_k / R (E, g, 9)
        K = np.zeros((self.ne, 9, 2, 9, 2))
        GG = np.einsum("eg,egkd,egld->ekl", dV, self.G, self.G)
        K[:, :, 0, :, 0] += mu * GG
        K[:, :, 1, :, 1] += mu * GG
        K[:, :, 0, :, 0] += mu * np.einsum("eg,egk,egl->ekl", dV, NR, NR)
        # p d2J: delta_i0 (N_k/R) c_lj + delta_j0 (N_l/R) c_ki + F33 eps_ij (G_k0 G_l1 - G_k1 G_l0)
        pw = dV * p
        A = np.einsum("eg,egk,eglj->eklj", pw, NR, c)
        K[:, :, 0, :, :] += A
        K[:, :, :, :, 0] += np.transpose(A, (0, 2, 3, 1))
        cr = np.einsum("eg,egk,egl->ekl", pw * F33, self.G[..., 0], self.G[..., 1])
        cr = cr - np.transpose(cr, (0, 2, 1))
        K[:, :, 0, :, 1] += cr
        K[:, :, 1, :, 0] -= cr
        # projected volumetric coupling lam' dJ^T (W Pi) dJ
        K += self.lam_p * np.einsum("egki,egq,eqlj->ekilj", dJ, self.WPi, dJ)
        return U, g, K.reshape(self.ne, 18, 18), J

    # -- floor -------------------------------------------------------------------------------------------
    def penalty(self, gpen):
        """The C1 penalty at depths gpen [m]: pressure [Pa], its derivative [Pa/m] and energy per
        area [J/m^2]; quadratic below delta, linear beyond."""
        k, d = self.kpen, self.delta
        lo = gpen < d
        pres = np.where(lo, k * gpen * gpen / (2 * d), k * (gpen - 0.5 * d))
        stiff = np.where(lo, k * gpen / d, k)
        ener = np.where(lo, k * gpen ** 3 / (6 * d), k * (0.5 * gpen * gpen - 0.5 * d * gpen + d * d / 6))
        return pres, stiff, ener

    def floor(self, x, tangent=False):
        """Penalty energy [J], its gradient (N, 2) [N], total floor force [N], and edge Hessians (S, 3, 3)."""
        if self.nodal_contact:
            return self.floor_nodes(x, tangent)
        z = np.einsum("gk,ek->eg", self.Ls, x[self.edges, 1])        # (S, 5)
        pres, stiff, ener = self.penalty(np.maximum(-z, 0.0))
        U = float(np.sum(ener * self.dA))
        fz = np.einsum("eg,gk,eg->ek", pres, self.Ls, self.dA)       # upward force on the nodes
        g = np.zeros((self.nn, 2))
        np.add.at(g[:, 1], self.edges, -fz)
        Ftot = float(np.sum(pres * self.dA))
        H = np.einsum("eg,gk,gl,eg->ekl", stiff, self.Ls, self.Ls, self.dA) if tangent else None
        return U, g, Ftot, H

    def floor_nodes(self, x, tangent=False):
        """The same C1 penalty acting at the surface nodes, each with its lumped (HRZ) share of the
        surface area."""
        pres, stiff, ener = self.penalty(np.maximum(-x[self.snodes, 1], 0.0))
        U = float(np.sum(ener * self.sarea))
        g = np.zeros((self.nn, 2))
        g[self.snodes, 1] = -pres * self.sarea
        H = None
        if tangent:     # as edge blocks, so that stiffness() assembles both contacts alike
            H = np.zeros((len(self.edges), 3, 3))
            st = np.zeros(self.nn)
            st[self.snodes] = stiff * self.sarea
            cnt = np.zeros(self.nn)
            np.add.at(cnt, self.edges, 1.0)
            idx = np.arange(3)
            H[:, idx, idx] = st[self.edges] / cnt[self.edges]
        return U, g, float(np.sum(pres * self.sarea)), H

    def stiffness(self, Ke, Hs):
        n = 2 * self.nn
        data = np.concatenate([Ke.reshape(-1), Hs.reshape(-1)])
        rows = np.concatenate([self.rows, self.srows])
        cols = np.concatenate([self.cols, self.scols])
        return sp.csr_matrix((data, (rows, cols)), shape=(n, n))


def run(velocity_ratio, cells, nu=0.499, R=0.025, E=1.24e4, rho=1060.0, duration_nd=4.0, dt_nd=0.005,
        penalty=50.0, rho_inf=0.8, redistribute=True, tol=1e-9, max_newton=25, progress=False,
        nodal_contact=False):
    ball = Ball(R, cells, E, nu, rho, penalty, redistribute, nodal_contact)
    Vc = math.sqrt(E / rho)
    tau = R / Vc
    Fc = E * R * R
    V = velocity_ratio * Vc
    dt = dt_nd * tau
    am = (2 * rho_inf - 1) / (rho_inf + 1)
    af = rho_inf / (rho_inf + 1)
    gam = 0.5 - am + af
    beta = 0.25 * (1 - am + af) ** 2
    m2 = np.repeat(ball.m, 2)
    free = ball.free
    x = ball.X.copy()
    x[:, 1] += R
    v = np.zeros_like(x)
    v[:, 1] = -V
    a = np.zeros_like(x)
    U0 = ball.energy_grad(x)[0]
    E0 = 0.5 * float(np.sum(ball.m[:, None] * v * v)) + U0
    ts, Fs, Es, newton_its = [0.0], [0.0], [E0], []
    minJ = 1.0
    s_inverted = None           # first time a Gauss point's J <= 0 (a locally inverted element)
    status = "completed"
    nsteps = int(math.ceil(duration_nd / dt_nd))
    t0 = time.perf_counter()
    for k in range(nsteps):
        xn = x.copy()
        pred = x + dt * v + dt * dt * (0.5 - beta) * a
        def residual(xt):
            an = (xt - pred) / (beta * dt * dt)
            xa = (1 - af) * xt + af * xn
            aa = (1 - am) * an + am * a
            return xa, (m2 * aa.reshape(-1) + (ball.energy_grad(xa)[1] + ball.floor(xa)[1]).reshape(-1))[free]

        for it in range(max_newton):
            an = (x - pred) / (beta * dt * dt)
            xa = (1 - af) * x + af * xn
            aa = (1 - am) * an + am * a
            _, gel, Ke, J = ball.energy_grad(xa, tangent=True)
            _, gfl, _, Hs = ball.floor(xa, tangent=True)
            res = (m2 * aa.reshape(-1) + (gel + gfl).reshape(-1))[free]
            Kt = ball.stiffness(Ke, Hs)[free][:, free]
            A = sp.diags(m2[free] * (1 - am) / (beta * dt * dt)) + (1 - af) * Kt
            du = splu(A.tocsc()).solve(-res)
            step = np.zeros(2 * ball.nn)
            step[free] = du
            step = step.reshape(-1, 2)
            if np.max(np.abs(du)) < tol * R:
                x = x + step
                break
            # backtracking on the residual norm (Armijo on |R|^2): the penalty's kink and the nearly
            # incompressible gel can make the full Newton step overshoot
            r0 = float(res @ res)
            lam_ls = 1.0
            while True:
                xt = x + lam_ls * step
                xa_t, rt = residual(xt)
                ok = bool(np.all(np.isfinite(rt))) and float(rt @ rt) <= (1 - 1e-4 * lam_ls) * r0
                if ok or lam_ls < 1e-3:
                    break
                lam_ls *= 0.5
            x = xt
        else:
            status = "newton_failed"
        newton_its.append(it + 1)
        an = (x - pred) / (beta * dt * dt)
        v = v + dt * ((1 - gam) * a + gam * an)
        a = an
        Uel, _, _, J = ball.energy_grad(x)
        Ufl, _, Ftot, _ = ball.floor(x)
        minJ = min(minJ, float(J.min()))
        ts.append((k + 1) * dt_nd)
        Fs.append(Ftot / Fc)
        Es.append(0.5 * float(np.sum(ball.m[:, None] * v * v)) + Uel + Ufl)
        if progress and k % 50 == 0:
            print(f"step {k} s={ts[-1]:.3f} F={Fs[-1]:.3f} newton={it + 1} E/E0={Es[-1] / E0:.5f}", flush=True)
        if s_inverted is None and J.min() <= 0:
            s_inverted = ts[-1]
        if status != "completed" or not np.isfinite(Es[-1]):
            status = status if status != "completed" else "non_finite"
            break
        if k > 20 and Ftot == 0.0 and np.sum(ball.m * v[:, 1]) > 0 and x[:, 1].min() > 0.05 * R:
            break
    wall = time.perf_counter() - t0
    Es = np.asarray(Es)
    return {"s": np.asarray(ts), "f": np.asarray(Fs), "energy_history": Es / E0,
            "energy_loss": float(1 - Es[-1] / E0), "energy_error": float(np.max(np.abs(Es - E0)) / E0),
            "restitution": float(np.sum(ball.m * v[:, 1]) / (ball.mass_total * V)),
            "nodes": ball.nn, "elements": ball.ne, "dofs": int(len(free)), "dt_nd": dt_nd,
            "steps": len(ts) - 1, "newton_mean": float(np.mean(newton_its[1:] or [0])),
            "newton_max": int(np.max(newton_its[1:] or [0])), "wall_s": wall, "h_over_R": ball.h / R,
            "min_J_gauss": minJ, "s_inverted": s_inverted, "velocity_ratio": velocity_ratio, "nu": nu, "cells": cells,
            "penalty": penalty, "rho_inf": rho_inf, "redistribute": redistribute,
            "contact": "nodes" if nodal_contact else "gauss", "status": status}


def summarise(out, window=0.33):
    """The smoothed F(t) on a uniform grid and its figures: F_m, first peak, contact time."""
    from scipy.ndimage import uniform_filter1d
    from scipy.signal import find_peaks

    su = np.linspace(out["s"][0], out["s"][-1], 20000)
    fu = np.interp(su, out["s"], out["f"])
    size = int(round(window / (su[1] - su[0]))) | 1
    fs = uniform_filter1d(fu, size=size, mode="constant", cval=0.0)
    i = int(np.argmax(fs))
    pk, _ = find_peaks(fs, prominence=0.05 * fs.max())
    first = int(pk[0]) if len(pk) else i
    on = np.nonzero(np.asarray(out["f"]) > 0)[0]
    meta = {k: v for k, v in out.items() if k not in ("s", "f", "energy_history")}
    meta.update({"peak_force_nd": float(fs[i]), "peak_time_nd": float(su[i]),
                 "first_peak_force_nd": float(fs[first]), "first_peak_time_nd": float(su[first]),
                 "n_peaks": int(len(pk)), "peak_times_nd": su[pk].tolist(), "peak_forces_nd": fs[pk].tolist(),
                 "contact_time_nd": float(out["s"][on[-1]] - out["s"][on[0]]) if len(on) else 0.0})
    return su, fs, meta


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", type=float, required=True)
    p.add_argument("--cells", type=int, default=12, help="Q2 elements along the core's short edge (h = R / 2 cells)")
    p.add_argument("--nu", type=float, default=0.499)
    p.add_argument("--duration", type=float, default=4.0, help="simulated time [tau_c]")
    p.add_argument("--dt", type=float, default=0.005, help="step [tau_c]")
    p.add_argument("--penalty", type=float, default=50.0, help="floor penalty pressure per penetration [E / h]")
    p.add_argument("--rho-inf", type=float, default=0.8, help="generalized-alpha spectral radius at infinity")
    p.add_argument("--no-redistribute", action="store_true", help="keep the surface nodes' lumped mass")
    p.add_argument("--progress", action="store_true")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    out = run(a.velocity_ratio, a.cells, a.nu, duration_nd=a.duration, dt_nd=a.dt, penalty=a.penalty,
              rho_inf=a.rho_inf, redistribute=not a.no_redistribute, progress=a.progress)
    su, fs, meta = summarise(out)
    np.savez(a.out, s_raw=out["s"], f_raw=out["f"], s=su, f=fs, energy=out["energy_history"],
             summary=json.dumps(meta))
    print(json.dumps(meta))


if __name__ == "__main__":
    main()
