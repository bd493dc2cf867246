"""Bond-based springs (the cheap baseline): pair energy c/2 V_i V_j |xi| s^2, s = |eta|/|xi| - 1.

Force on i: f_i = V_i sum_j V_j c s eta/|eta|. On a lattice, central pair forces fix the Poisson
ratio at 1/4 (Cauchy relation); c is calibrated to the shear modulus mu = E/2.5.
"""
import warp as wp


def make(scalar, vec3, mat33):
    quarter = scalar(0.25)

    @wp.kernel(module="unique")
    def spring_force(x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
                     nbrs: wp.array(dtype=wp.int32), vol: wp.array(dtype=scalar), c: scalar,
                     f: wp.array(dtype=vec3), e_pair: wp.array(dtype=scalar)):
        """Add the spring force [N] to f; write half the pair energies of particle i [J]."""
        i = wp.tid()
        acc = vec3()
        e = scalar(0.0)
        for k in range(offsets[i], offsets[i + 1]):
            j = nbrs[k]
            L0 = wp.length(X[j] - X[i])
            eta = x[j] - x[i]
            L = wp.length(eta)
            s = L / L0 - scalar(1.0)
            acc += vol[j] * c * s * eta / L
            e += vol[j] * L0 * s * s
        f[i] = f[i] + vol[i] * acc
        e_pair[i] = quarter * c * vol[i] * e

    return {"spring_force": spring_force}
