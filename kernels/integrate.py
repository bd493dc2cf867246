"""Velocity Verlet pieces (dt read from a device array so it can adapt without host copies)."""
import warp as wp


def make(scalar, vec3, mat33):
    half = scalar(0.5)

    @wp.kernel(module="unique")
    def kick_drift(f: wp.array(dtype=vec3), inv_mass: wp.array(dtype=scalar), dt: wp.array(dtype=scalar),
                   v: wp.array(dtype=vec3), x: wp.array(dtype=vec3)):
        """v += dt/2 f/m ; x += dt v."""
        i = wp.tid()
        h = dt[0]
        vi = v[i] + (half * h * inv_mass[i]) * f[i]
        v[i] = vi
        x[i] = x[i] + h * vi

    @wp.kernel(module="unique")
    def kick(f: wp.array(dtype=vec3), inv_mass: wp.array(dtype=scalar), dt: wp.array(dtype=scalar),
             v: wp.array(dtype=vec3)):
        """v += dt/2 f/m."""
        i = wp.tid()
        v[i] = v[i] + (half * dt[0] * inv_mass[i]) * f[i]

    @wp.kernel(module="unique")
    def zero_vec(f: wp.array(dtype=vec3)):
        i = wp.tid()
        f[i] = vec3()

    @wp.kernel(module="unique")
    def gravity(mass: wp.array(dtype=scalar), g: scalar, f: wp.array(dtype=vec3)):
        """Add the weight -m g e_z [N]."""
        i = wp.tid()
        f[i] = f[i] + vec3(scalar(0.0), scalar(0.0), -mass[i] * g)

    @wp.kernel(module="unique")
    def clock(dt: wp.array(dtype=scalar), slot: int, t: wp.array(dtype=wp.float64),
              t_buf: wp.array(dtype=wp.float64), dt_buf: wp.array(dtype=scalar)):
        """t += dt (float64); record t and dt of this step."""
        t[0] = t[0] + wp.float64(dt[0])
        t_buf[slot] = t[0]
        dt_buf[slot] = dt[0]

    @wp.kernel(module="unique")
    def adapt_dt(s_max: wp.array(dtype=scalar), lam0: scalar, inv_m: scalar, k_floor: scalar,
                 safety: scalar, dt_fixed: scalar, k_max: wp.array(dtype=scalar), dt: wp.array(dtype=scalar)):
        """dt = safety * 2 / omega, omega^2 = lam0 max(1, s_max)^2 + max(k_max, k_floor) / m
        (or dt_fixed > 0). Called every step; resets k_max.

        lam0: largest eigenvalue of M^-1 K of the elastic operator at rest [1/s^2];
        s_max: stiffening factor of the last ``stiffening`` reduction (1 = reference state);
        k_max: largest ground stiffness met ahead in this step [N/m]; k_floor: its value at the
        nominal contact height (used while nothing touches, so the step does not jump) [N/m]."""
        if dt_fixed > scalar(0.0):
            dt[0] = dt_fixed
        else:
            s = wp.max(scalar(1.0), s_max[0])
            dt[0] = safety * scalar(2.0) / wp.sqrt(lam0 * s * s + wp.max(k_max[0], k_floor) * inv_m)
        k_max[0] = scalar(0.0)

    return {"kick_drift": kick_drift, "kick": kick, "zero_vec": zero_vec, "gravity": gravity,
            "clock": clock, "adapt_dt": adapt_dt}
