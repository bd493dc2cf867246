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
    def clock(dt: wp.array(dtype=scalar), slot: int, t: wp.array(dtype=wp.float64),
              t_buf: wp.array(dtype=wp.float64), dt_buf: wp.array(dtype=scalar)):
        """t += dt (float64); record t and dt of this step."""
        t[0] = t[0] + wp.float64(dt[0])
        t_buf[slot] = t[0]
        dt_buf[slot] = dt[0]

    @wp.kernel(module="unique")
    def elastic_rate(s_max: wp.array(dtype=scalar), lam: wp.array(dtype=scalar), bands: int,
                     w2_el: wp.array(dtype=scalar)):
        """w2_el = max over depth bands b of lam[b] max(1, s_max[b])^2: the elastic part of
        omega_max^2 [1/s^2]. lam[b]: the largest eigenvalue at rest of the region at and below band
        b (band 0 = the whole ball); s_max[b]: the stiffening of band b's particles."""
        w = scalar(0.0)
        for b in range(bands):
            s = wp.max(scalar(1.0), s_max[b])
            w = wp.max(w, lam[b] * s * s)
        w2_el[0] = w

    @wp.kernel(module="unique")
    def adapt_dt(w2_el: wp.array(dtype=scalar), w2_floor: scalar, safety: scalar, dt_fixed: scalar,
                 dt_next: wp.array(dtype=scalar), dt: wp.array(dtype=scalar)):
        """dt = min(safety 2 / sqrt(w2_el + w2_floor), dt_next) (or dt_fixed > 0); resets dt_next.

        w2_floor: k/m of the ground barrier at its nominal height (so the step does not jump when
        the first particle touches) [1/s^2]; dt_next: the smallest step proposed by the contact."""
        if dt_fixed > scalar(0.0):
            dt[0] = dt_fixed
        else:
            dt[0] = wp.min(safety * scalar(2.0) / wp.sqrt(w2_el[0] + w2_floor), dt_next[0])
        dt_next[0] = scalar(1e30)

    return {"kick_drift": kick_drift, "kick": kick, "clock": clock, "adapt_dt": adapt_dt,
            "elastic_rate": elastic_rate}
