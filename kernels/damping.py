"""Kelvin-Voigt viscosity on the correspondence lattice: S_v = eta_v dC/dt (objective, no F^{-1}).

dF_i/dt = (sum_j wV_ij (v_j - v_i) (x) xi) K_i^{-1}  (wV_ij = w_ij V_j, see neohookean.py);  dC/dt = dF^T F + F^T dF;  P_v = F S_v.
Force: f_i = V_i sum_j wV_ij (P_v,i K_i^{-1} + P_v,j K_j^{-1}) xi_ij (same assembly as the elastic term).
Small-strain limit: sigma_v = 2 eta_v sym(grad v).
"""
import warp as wp


def make(scalar, vec3, mat33):
    @wp.kernel(module="unique")
    def visc_stress(v: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                    nbrs: wp.array(dtype=wp.int32), wvol: wp.array(dtype=scalar), Kinv: wp.array(dtype=mat33),
                    F: wp.array(dtype=mat33), eta_v: scalar, Av: wp.array(dtype=mat33)):
        """Av_i = P_v(F_i, dF_i/dt) K_i^{-1}."""
        i = wp.tid()
        S = mat33()
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            S += wvol[k] * wp.outer(v[j] - v[i], X[j] - X[i])
        dF = S * Kinv[i]
        Fi = F[i]
        dC = wp.transpose(dF) * Fi + wp.transpose(Fi) * dF
        Av[i] = (Fi * (eta_v * dC)) * Kinv[i]

    @wp.kernel(module="unique")
    def visc_force(X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32), nbrs: wp.array(dtype=wp.int32),
                   wvol: wp.array(dtype=scalar), vol: wp.array(dtype=scalar), Av: wp.array(dtype=mat33),
                   f: wp.array(dtype=vec3)):
        """Add the viscous force [N] to f."""
        i = wp.tid()
        acc = vec3()
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            acc += wvol[k] * ((Av[i] + Av[j]) * (X[j] - X[i]))
        f[i] = f[i] + vol[i] * acc

    return {"visc_stress": visc_stress, "visc_force": visc_force}
