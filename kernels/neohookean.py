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
Force on i (variational, f = -dE/dx):
    f_i = V_i sum_j wV_ij [ (P_i K_i^{-1} + P_j K_j^{-1}) xi_ij + c_s (eta_ij - (F_i + F_j) xi_ij / 2) ]
        = V_i sum_j wV_ij [ (B_i + B_j) xi_ij + c_s eta_ij ],   B = P K^{-1} - c_s F / 2
(the deformation kernel stores B, so the force pass reads one 3x3 matrix per neighbour, not two).
The c_s term is the bond-level zero-energy-mode control of Silling (2017) written as the gradient of
    E_s = sum_i V_i c_s/4 sum_j wV_ij |eta_ij - F_i xi_ij|^2 ;
because sum_j wV_ij z_ij (x) xi_ij = 0 for z = eta - F xi, the F-dependence of E_s drops out of its
gradient, so the stabilised model conserves E = sum V W + E_s exactly in time-continuous dynamics.
"""
import warp as wp


def make(scalar, vec3, mat33):
    half = scalar(0.5)
    quarter = scalar(0.25)

    @wp.func
    def cofactor(F: mat33):
        r0 = vec3(F[0, 0], F[0, 1], F[0, 2])
        r1 = vec3(F[1, 0], F[1, 1], F[1, 2])
        r2 = vec3(F[2, 0], F[2, 1], F[2, 2])
        return wp.matrix_from_rows(wp.cross(r1, r2), wp.cross(r2, r0), wp.cross(r0, r1))

    @wp.kernel(module="unique")
    def nh_deformation(x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                       nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=scalar),
                       Kinv: wp.array(dtype=mat33), mu: scalar, lam_p: scalar, a_rest: scalar, c_s: scalar,
                       F_out: wp.array(dtype=mat33), B_out: wp.array(dtype=mat33),
                       psi_out: wp.array(dtype=scalar), J_out: wp.array(dtype=scalar)):
        """F_i, B_i = P(F_i) K_i^{-1} - c_s F_i / 2 [Pa m^-5], energy density psi_i [Pa] and J_i."""
        i = wp.tid()
        xi_ = x[i]
        Xi = X[i]
        S = mat33()
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            S += wvol[k] * wp.outer(x[j] - xi_, X[j] - Xi)
        F = S * Kinv[i]
        J = wp.determinant(F)
        C = cofactor(F)
        P = mu * F + lam_p * (J - a_rest) * C
        F_out[i] = F
        B_out[i] = P * Kinv[i] - (half * c_s) * F
        trC = wp.ddot(F, F)
        dJ = J - a_rest
        psi_out[i] = half * mu * (trC - scalar(3.0)) + half * lam_p * dJ * dJ - half * mu * mu / lam_p
        J_out[i] = J

    @wp.kernel(module="unique")
    def nh_force(x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                 nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=scalar), vol: wp.array(dtype=scalar),
                 F: wp.array(dtype=mat33), B: wp.array(dtype=mat33), psi: wp.array(dtype=scalar), c_s: scalar,
                 f: wp.array(dtype=vec3), energy: wp.array(dtype=scalar)):
        """Add the correspondence + stabilisation force [N] to f; write the particle's energy
        V_i psi_i + E_s,i [J]. B holds P K^{-1} - c_s F / 2 of every particle (from nh_deformation)."""
        i = wp.tid()
        xi_ = x[i]
        Xi = X[i]
        Bi = B[i]
        Fi = F[i]
        acc = vec3()
        es = scalar(0.0)
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            xi = X[j] - Xi
            eta = x[j] - xi_
            z = eta - Fi * xi
            acc += wvol[k] * ((Bi + B[j]) * xi + c_s * eta)
            es += wvol[k] * wp.dot(z, z)
        f[i] = f[i] + vol[i] * acc
        energy[i] = vol[i] * psi[i] + quarter * c_s * vol[i] * es

    @wp.kernel(module="unique")
    def stiffening(F: wp.array(dtype=mat33), s_max: wp.array(dtype=scalar)):
        """max over particles of sigma_1 sigma_2 (largest singular value of cof F), at least 1:
        the volumetric stiffness, hence the highest frequency, grows with it."""
        i = wp.tid()
        U = mat33()
        s = vec3()
        V = mat33()
        wp.svd3(F[i], U, s, V)
        a = wp.max(wp.max(s[0], s[1]), s[2])
        c = wp.min(wp.min(s[0], s[1]), s[2])
        b = s[0] + s[1] + s[2] - a - c
        wp.atomic_max(s_max, 0, wp.max(a * b, a))

    return {"nh_deformation": nh_deformation, "nh_force": nh_force, "stiffening": stiffening}
