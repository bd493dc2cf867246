"""The largest frequency of the deformed ball, measured during the run (run.step_bound = "measured").

Warm-started power iteration on M^-1 K of the elastic terms at the current positions x, with K
applied matrix-free by a forward difference of the elastic force (as the build-time estimate,
gelparticles.terms.stable_frequency_sq, but on the device, between steps):

    u  <- (1 - a) u + a r      (at each measurement: the last vector mixed with a fixed random one)
    x_p = x + eps u            (u normalised to max |u_i| = 1, so no particle moves more than eps)
    w   = -(f(x_p) - f(x)) / (eps m)          ~ M^-1 K u
    lambda = (u . M w) / (u . M u)            (the Rayleigh quotient: a lower bound of lambda_max)
    u  <- w / max |w_i|

``measured_rate`` turns the estimate into the elastic part of omega^2 of the global step.
"""
import warp as wp


def make(scalar, vec3, mat33):
    zero = scalar(0.0)
    one = scalar(1.0)

    @wp.kernel(module="unique")
    def spectrum_probe(x: wp.array(dtype=vec3), u: wp.array(dtype=vec3), eps: scalar,
                       x_p: wp.array(dtype=vec3)):
        """x_p = x + eps u [m] (u (N,) vec3, max-norm 1; eps [m])."""
        i = wp.tid()
        x_p[i] = x[i] + eps * u[i]

    @wp.kernel(module="unique")
    def spectrum_mix(u: wp.array(dtype=vec3), r: wp.array(dtype=vec3), a: scalar, u_out: wp.array(dtype=vec3)):
        """u_out = (1 - a) u + a r: the warm-start vector u (max-norm 1) mixed with the fixed random
        vector r (components +-1), so that every measurement starts with a share of every mode,
        including a stiff mode that was not the dominant one at the last measurement."""
        i = wp.tid()
        u_out[i] = (one - a) * u[i] + a * r[i]

    @wp.kernel(module="unique")
    def spectrum_rayleigh(f0: wp.array(dtype=vec3), f_p: wp.array(dtype=vec3), u: wp.array(dtype=vec3),
                          mass: wp.array(dtype=scalar), eps: scalar,
                          w: wp.array(dtype=vec3), sums: wp.array(dtype=wp.float64),
                          w_max: wp.array(dtype=scalar)):
        """w = -(f_p - f0) / (eps m) [1/s^2] ~ M^-1 K u (f0, f_p [N]; mass [kg]); sums[0] += m u.w,
        sums[1] += m u.u [kg] (float64); w_max[0] = max |w_i| components (atomic max)."""
        i = wp.tid()
        wi = (f0[i] - f_p[i]) / (eps * mass[i])
        w[i] = wi
        wp.atomic_add(sums, 0, wp.float64(mass[i] * wp.dot(u[i], wi)))
        wp.atomic_add(sums, 1, wp.float64(mass[i] * wp.dot(u[i], u[i])))
        wp.atomic_max(w_max, 0, wp.max(wp.abs(wi[0]), wp.max(wp.abs(wi[1]), wp.abs(wi[2]))))

    @wp.kernel(module="unique")
    def spectrum_normalise(w: wp.array(dtype=vec3), w_max: wp.array(dtype=scalar), u: wp.array(dtype=vec3)):
        """u = w / max |w| (left as it is where w vanishes)."""
        i = wp.tid()
        if w_max[0] > zero:
            u[i] = w[i] / w_max[0]

    @wp.kernel(module="unique")
    def spectrum_estimate(sums: wp.array(dtype=wp.float64), s_max: wp.array(dtype=scalar), margin: scalar,
                          lam_rest: scalar, lam_meas: wp.array(dtype=scalar)):
        """lam_meas[0] = max(margin x the Rayleigh quotient sums[0] / sums[1], lam_rest) [1/s^2], the
        measured largest eigenvalue (never below the one at rest); lam_meas[1] = max(1, s_max), the
        stiffening when it was taken."""
        lam = zero
        if sums[1] > wp.float64(0.0):
            lam = scalar(sums[0] / sums[1])
        lam_meas[0] = wp.max(margin * lam, lam_rest)
        lam_meas[1] = wp.max(one, s_max[0])

    @wp.kernel(module="unique")
    def measured_rate(lam_meas: wp.array(dtype=scalar), s_max: wp.array(dtype=scalar), w2_el: wp.array(dtype=scalar),
                      w2_step: wp.array(dtype=scalar)):
        """w2_step = min(w2_el, lam_meas[0] max(1, s / lam_meas[1])^2) [1/s^2], s = max(1, s_max): the
        measured estimate, grown (never shrunk) by the stiffening since it was taken, and never
        above the stiffening bound w2_el."""
        g = wp.max(one, wp.max(one, s_max[0]) / lam_meas[1])
        w2_step[0] = wp.min(w2_el[0], lam_meas[0] * g * g)

    return {"spectrum_probe": spectrum_probe, "spectrum_mix": spectrum_mix, "spectrum_rayleigh": spectrum_rayleigh,
            "spectrum_normalise": spectrum_normalise, "spectrum_estimate": spectrum_estimate,
            "measured_rate": measured_rate}
