"""State-based correspondence peridynamics with an inversion-safe neo-Hookean energy.

Per particle i (reference neighbours j, bond xi_ij = X_j - X_i, deformed eta_ij = x_j - x_i,
volumes V, symmetric bond weights w_ij (1 on the cubic lattice; the patch-test weights of
gelparticles.lattice on irregular points), wV_ij = w_ij V_j):
    K_i = sum_j wV_ij xi (x) xi                          (shape tensor, precomputed; Kinv given)
    F_i = (sum_j wV_ij eta (x) xi) K_i^{-1}              (deformation gradient)
    W(F) = mu/2 (tr F^T F - 3) + lam'/2 (J - a)^2 - mu^2/(2 lam'),   lam' = lambda + mu,
           a = 1 + mu/lam'   (Smith et al. 2018, "stable neo-Hookean" without the log term:
           defined for every J, so an inverted contact layer is pushed back instead of giving NaN;
           its small-strain limit is linear elasticity with Lame constants lambda, mu)
    P(F) = mu F + lam' (J - a) cof(F),     cof(F) = J F^{-T} computed without inverting F
Gent's strain-stiffening shear part (material.model = "gent", J_m = material.gent_limit, passed as
inv_jm = 1/J_m; inv_jm = 0 is the neo-Hookean solid above, to the bit) replaces mu/2 (I1 - 3), I1 =
tr F^T F, by
    -mu J_m/2 ln(1 - x),  x = (I1 - 3)/J_m,   so P_shear = mu g F, g = 1/(1 - x),
continued beyond x_c = GENT_CUTOFF by the quadratic that matches -ln(1 - x) to second order there
(g = 1/(1 - x_c) + (x - x_c)/(1 - x_c)^2): finite for every F, as the inversion-safe volumetric part.
Force on i (variational, f = -dE/dx):
    f_i = V_i sum_j wV_ij [ (P_i K_i^{-1} + P_j K_j^{-1}) xi_ij + c_s (eta_ij - (F_i + F_j) xi_ij / 2) ]
        = V_i sum_j wV_ij [ (B_i + B_j) xi_ij + c_s eta_ij ],   B = P K^{-1} - c_s F / 2
(the deformation kernel stores B, so the force pass reads one 3x3 matrix per neighbour, not two).
The c_s term is the bond-level zero-energy-mode control of Silling (2017) written as the gradient of
    E_s = sum_i V_i c_s/4 sum_j wV_ij |eta_ij - F_i xi_ij|^2 ;
because sum_j wV_ij z_ij (x) xi_ij = 0 for z = eta - F xi, the F-dependence of E_s drops out of its
gradient, so the stabilised model conserves E = sum V W + E_s exactly in time-continuous dynamics.

Two bond loops compute the same sums. *gather* (nh_deformation, nh_force): each particle sums over
all its neighbours, so every bond is visited from both ends, with no atomics. *pairs*
(nh_shape_pairs, nh_stress, nh_force_pairs): each unordered bond is visited once, from its lower
index, and its contribution is scattered to both ends with atomic adds, half the bond work. The
energy (nh_energy) is computed only when the observables are sampled; on a sampled step the pair
loop computes it in the force pass (nh_force_energy_pairs), the same sums in one pass over the bonds.
"""
import math

import warp as wp

#: x = (I1 - 3)/J_m beyond which Gent's -ln(1 - x) is continued by its second-order Taylor polynomial
GENT_CUTOFF = 0.9


def make(scalar, vec3, mat33):
    vec2 = wp.types.vector(2, scalar)
    half = scalar(0.5)
    quarter = scalar(0.25)

    @wp.func
    def cofactor(F: mat33):
        r0 = vec3(F[0, 0], F[0, 1], F[0, 2])
        r1 = vec3(F[1, 0], F[1, 1], F[1, 2])
        r2 = vec3(F[2, 0], F[2, 1], F[2, 2])
        return wp.matrix_from_rows(wp.cross(r1, r2), wp.cross(r2, r0), wp.cross(r0, r1))

    x_c = scalar(GENT_CUTOFF)
    d1 = scalar(1.0 / (1.0 - GENT_CUTOFF))
    f_c = scalar(-math.log(1.0 - GENT_CUTOFF))

    @wp.func
    def shear(trC: scalar, mu: scalar, inv_jm: scalar):
        """(g, psi_shear [Pa], dg/dx) of the shear part at I1 = trC: the neo-Hookean (1, mu/2 (I1 - 3), 0)
        for inv_jm = 0, Gent's otherwise (module docstring)."""
        g = scalar(1.0)
        psi = half * mu * (trC - scalar(3.0))
        dg = scalar(0.0)
        if inv_jm > scalar(0.0):
            xg = (trC - scalar(3.0)) * inv_jm
            if xg < x_c:
                g = scalar(1.0) / (scalar(1.0) - xg)
                psi = -half * mu / inv_jm * wp.log(scalar(1.0) - xg)
                dg = g * g
            else:
                e = xg - x_c
                g = d1 + d1 * d1 * e
                psi = half * mu / inv_jm * (f_c + d1 * e + half * d1 * d1 * e * e)
                dg = d1 * d1
        return vec3(g, psi, dg)

    @wp.kernel(module="unique")
    def nh_deformation(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                       nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=scalar),
                       Kinv: wp.array(dtype=mat33), mu: scalar, lam_p: scalar, a_rest: scalar, c_s: scalar,
                       inv_jm: scalar,
                       F_out: wp.array(dtype=mat33), B_out: wp.array(dtype=mat33),
                       psi_out: wp.array(dtype=scalar), J_out: wp.array(dtype=scalar)):
        """F_i, B_i = P(F_i) K_i^{-1} - c_s F_i / 2 [Pa m^-5], energy density psi_i [Pa] and J_i."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        S = mat33()
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            S += wvol[k] * wp.outer(x[j] - xi_, X[j] - Xi)
        F = S * Kinv[i]
        J = wp.determinant(F)
        C = cofactor(F)
        sh = shear(wp.ddot(F, F), mu, inv_jm)
        P = (mu * scalar(sh[0])) * F + lam_p * (J - a_rest) * C
        F_out[i] = F
        B_out[i] = P * Kinv[i] - (half * c_s) * F
        dJ = J - a_rest
        psi_out[i] = scalar(sh[1]) + half * lam_p * dJ * dJ - half * mu * mu / lam_p
        J_out[i] = J

    @wp.kernel(module="unique")
    def nh_force(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                 nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=scalar), vol: wp.array(dtype=scalar),
                 B: wp.array(dtype=mat33), c_s: scalar,
                 f: wp.array(dtype=vec3)):
        """Add the correspondence + stabilisation force [N] to f, gathered over every neighbour (each
        bond visited from both ends). B holds P K^{-1} - c_s F / 2 of every particle."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        Bi = B[i]
        acc = vec3()
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            acc += wvol[k] * ((Bi + B[j]) * (X[j] - Xi) + c_s * (x[j] - xi_))
        f[i] = f[i] + vol[i] * acc

    @wp.kernel(module="unique")
    def nh_shape_pairs(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), hoffsets: wp.array(dtype=wp.int32),
                       hnbrs: wp.array(dtype=wp.int32), hw: wp.array(dtype=scalar), vol: wp.array(dtype=scalar),
                       S: wp.array(dtype=mat33)):
        """S_i = sum_j w_ij V_j eta (x) xi [m^2] with each bond visited once: the pair (i, j > i) adds
        w V_j eta (x) xi to S_i and w V_i eta (x) xi to S_j (eta and xi both flip sign from j).
        S must be zero before the launch."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        vi = vol[i]
        acc = mat33()
        for k in range(hoffsets[i], hoffsets[i + 1]):
            j = hnbrs[k]
            a = hw[k] * (x[j] - xi_)
            xi = X[j] - Xi
            acc += wp.outer(vol[j] * a, xi)
            wp.atomic_add(S, j, wp.outer(vi * a, xi))
        wp.atomic_add(S, i, acc)

    @wp.kernel(module="unique")
    def nh_stress(first: wp.int32, S: wp.array(dtype=mat33), S_parts: wp.array2d(dtype=mat33),
                  Kinv: wp.array(dtype=mat33), mu: scalar, lam_p: scalar,
                  a_rest: scalar, c_s: scalar, inv_jm: scalar,
                  F_out: wp.array(dtype=mat33), B_out: wp.array(dtype=mat33),
                  psi_out: wp.array(dtype=scalar), J_out: wp.array(dtype=scalar)):
        """F_i = S_i K_i^{-1}; B_i, psi_i and J_i as in nh_deformation (pointwise). S_i is S[i] plus
        the private sums S_parts[t, i] of a split launch, added in the order t = 0, 1, ... (no rows:
        one thread)."""
        i = wp.tid() + first
        Si = S[i]
        for t in range(S_parts.shape[0]):
            Si = Si + S_parts[t, i]
        F = Si * Kinv[i]
        J = wp.determinant(F)
        sh = shear(wp.ddot(F, F), mu, inv_jm)
        P = (mu * scalar(sh[0])) * F + lam_p * (J - a_rest) * cofactor(F)
        F_out[i] = F
        B_out[i] = P * Kinv[i] - (half * c_s) * F
        dJ = J - a_rest
        psi_out[i] = scalar(sh[1]) + half * lam_p * dJ * dJ - half * mu * mu / lam_p
        J_out[i] = J

    @wp.kernel(module="unique")
    def nh_force_pairs(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), hoffsets: wp.array(dtype=wp.int32),
                       hnbrs: wp.array(dtype=wp.int32), hw: wp.array(dtype=scalar), vol: wp.array(dtype=scalar),
                       B: wp.array(dtype=mat33), c_s: scalar,
                       f: wp.array(dtype=vec3)):
        """The force of nh_force with each bond visited once: the pair (i, j > i) with
        g = (B_i + B_j) xi + c_s eta adds w V_i V_j g to f_i and subtracts it from f_j."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        Bi = B[i]
        vi = vol[i]
        acc = vec3()
        for k in range(hoffsets[i], hoffsets[i + 1]):
            j = hnbrs[k]
            g = (hw[k] * vol[j]) * ((Bi + B[j]) * (X[j] - Xi) + c_s * (x[j] - xi_))
            acc += g
            wp.atomic_sub(f, j, vi * g)
        wp.atomic_add(f, i, vi * acc)

    @wp.kernel(module="unique")
    def nh_force_energy_pairs(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3),
                              hoffsets: wp.array(dtype=wp.int32), hnbrs: wp.array(dtype=wp.int32),
                              hw: wp.array(dtype=scalar), vol: wp.array(dtype=scalar), B: wp.array(dtype=mat33),
                              F: wp.array(dtype=mat33), psi: wp.array(dtype=scalar), c_s: scalar,
                              f: wp.array(dtype=vec3), energy: wp.array(dtype=scalar)):
        """nh_force_pairs and nh_energy_pairs in one pass over the bonds (a sampled step: the
        energy is then read at the positions of the force): the same sums in the same order, so f
        and energy are theirs bit for bit. energy must be zero before the launch."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        Bi = B[i]
        Fi = F[i]
        vi = vol[i]
        acc = vec3()
        es = scalar(0.0)
        for k in range(hoffsets[i], hoffsets[i + 1]):
            j = hnbrs[k]
            xi = X[j] - Xi
            eta = x[j] - xi_
            g = (hw[k] * vol[j]) * ((Bi + B[j]) * xi + c_s * eta)
            acc += g
            wp.atomic_sub(f, j, vi * g)
            zi = eta - Fi * xi
            zj = eta - F[j] * xi
            w = hw[k]
            es += w * vol[j] * wp.dot(zi, zi)
            wp.atomic_add(energy, j, (quarter * c_s * vol[j]) * w * vi * wp.dot(zj, zj))
        wp.atomic_add(f, i, vi * acc)
        wp.atomic_add(energy, i, vi * psi[i] + quarter * c_s * vi * es)

    @wp.kernel(module="unique")
    def nh_energy(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                  nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=scalar), vol: wp.array(dtype=scalar),
                  F: wp.array(dtype=mat33), psi: wp.array(dtype=scalar), c_s: scalar,
                  energy: wp.array(dtype=scalar)):
        """The particle's energy V_i psi_i + E_s,i [J], E_s,i = c_s/4 V_i sum_j wV_ij |eta - F_i xi|^2
        (only when the observables are sampled)."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        Fi = F[i]
        es = scalar(0.0)
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            z = (x[j] - xi_) - Fi * (X[j] - Xi)
            es += wvol[k] * wp.dot(z, z)
        energy[i] = vol[i] * psi[i] + quarter * c_s * vol[i] * es

    @wp.kernel(module="unique")
    def nh_energy_pairs(first: wp.int32, x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), hoffsets: wp.array(dtype=wp.int32),
                        hnbrs: wp.array(dtype=wp.int32), hw: wp.array(dtype=scalar), vol: wp.array(dtype=scalar),
                        F: wp.array(dtype=mat33), psi: wp.array(dtype=scalar), c_s: scalar,
                        energy: wp.array(dtype=scalar)):
        """nh_energy with each bond visited once: the pair (i, j > i) adds w V_j |eta - F_i xi|^2 to
        i's sum and w V_i |eta - F_j xi|^2 to j's (z_ji = -(eta - F_j xi)). energy must be zero
        before the launch."""
        i = wp.tid() + first
        xi_ = x[i]
        Xi = X[i]
        Fi = F[i]
        vi = vol[i]
        es = scalar(0.0)
        for k in range(hoffsets[i], hoffsets[i + 1]):
            j = hnbrs[k]
            xi = X[j] - Xi
            eta = x[j] - xi_
            zi = eta - Fi * xi
            zj = eta - F[j] * xi
            w = hw[k]
            es += w * vol[j] * wp.dot(zi, zi)
            wp.atomic_add(energy, j, (quarter * c_s * vol[j]) * w * vi * wp.dot(zj, zj))
        wp.atomic_add(energy, i, vi * psi[i] + quarter * c_s * vi * es)

    @wp.func
    def top_two_eigenvalues(C: mat33):
        """The two largest eigenvalues of a symmetric 3x3 matrix, in closed form (Smith 1961)."""
        q = (C[0, 0] + C[1, 1] + C[2, 2]) / scalar(3.0)
        p1 = C[0, 1] * C[0, 1] + C[0, 2] * C[0, 2] + C[1, 2] * C[1, 2]
        d0 = C[0, 0] - q
        d1 = C[1, 1] - q
        d2 = C[2, 2] - q
        p = wp.sqrt((d0 * d0 + d1 * d1 + d2 * d2 + scalar(2.0) * p1) / scalar(6.0))
        l1 = q
        l2 = q
        if p > scalar(1e-30) * wp.max(wp.abs(q), scalar(1e-30)):
            Bm = (C - q * wp.identity(n=3, dtype=scalar)) / p
            r = wp.clamp(wp.determinant(Bm) / scalar(2.0), scalar(-1.0), scalar(1.0))
            phi = wp.acos(r) / scalar(3.0)
            l1 = q + scalar(2.0) * p * wp.cos(phi)
            l3 = q + scalar(2.0) * p * wp.cos(phi + scalar(2.0943951023931953))
            l2 = scalar(3.0) * q - l1 - l3
        return vec2(l1, l2)

    @wp.kernel(module="unique")
    def stiffening(first: wp.int32, F: wp.array(dtype=mat33), band: wp.array(dtype=wp.int32), mu: scalar, lam_p: scalar,
                   inv_jm: scalar, s_max: wp.array(dtype=scalar)):
        """Per depth band b (band[i] of particle i): max over its particles of sigma_1 sigma_2 (the
        largest singular value of cof F), at least sigma_1, into s_max[b]: the volumetric stiffness,
        hence the band's highest frequency, grows with it. The singular values come from the
        eigenvalues of C = F^T F in closed form (sigma_k^2 = lambda_k). With Gent's shear part
        (inv_jm > 0) the value is multiplied by sqrt(max(1, (lam' + mu h)/(lam' + mu))), h = g +
        2 inv_jm g' I1 the largest eigenvalue of its shear tangent over mu (g' = dg/dx), so that
        the bound grows with the shear stiffening too; inv_jm = 0 leaves it as it was."""
        i = wp.tid() + first
        Fi = F[i]
        C = wp.transpose(Fi) * Fi
        ev = top_two_eigenvalues(C)
        l1 = wp.max(ev[0], scalar(0.0))
        l2 = wp.max(ev[1], scalar(0.0))
        a = wp.sqrt(l1)
        s = wp.max(wp.sqrt(l1 * l2), a)
        if inv_jm > scalar(0.0):
            trC = C[0, 0] + C[1, 1] + C[2, 2]
            sh = shear(trC, mu, inv_jm)
            hh = scalar(sh[0]) + scalar(2.0) * inv_jm * scalar(sh[2]) * trC
            s = s * wp.sqrt(wp.max(scalar(1.0), (lam_p + mu * hh) / (lam_p + mu)))
        wp.atomic_max(s_max, band[i], s)

    return {"nh_deformation": nh_deformation, "nh_force": nh_force, "nh_shape_pairs": nh_shape_pairs,
            "nh_stress": nh_stress, "nh_force_pairs": nh_force_pairs, "nh_energy": nh_energy,
            "nh_energy_pairs": nh_energy_pairs, "nh_force_energy_pairs": nh_force_energy_pairs,
            "stiffening": stiffening}
