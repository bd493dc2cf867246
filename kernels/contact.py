"""Rigid ground z = 0: a smooth barrier normal force, and regularised Coulomb friction.

Normal force: the IPC-style log barrier (Li et al. 2020) on the height g = z_i of a particle
centre, active below the activation distance g_hat = ramp x h:
    b(g) = -(g - g_hat)^2 ln(g / g_hat),  U_i = kappa b(g),  x = g / g_hat,
    f_n = -kappa db/dg = kappa g_hat [ (1 - x)^2 / x - 2 (1 - x) ln x ]   for 0 < x < 1
It ramps in smoothly (C2 at g = g_hat) over the activation distance g_hat (ground.ramp x h, h/2 by
default: the ball's nominal surface, h/2 beyond the outer particle centres), so particles touching
down give a smooth summed F(t), and it grows without bound as g -> 0: no particle can pass through
the ground with a stable step. kappa = ground.stiffness x E h / 1.19 (the stiffness of the
gel's P-wave modulus by default): with g_hat = h/2 a contact pressure E holds a particle centre at
0.47 h, the ball's surface on the ground.
The barrier stiffness k = kappa b''(g) = kappa (-2 ln x + 4 (1-x)/x + (1-x)^2/x^2) grows without
bound too, so each touching particle proposes a stable step for the next step, ``dt_next``
(atomic min): dt_1 = safety 2 / sqrt(w_el^2 + k(g)/m) from its current height, then the same at the
height it reaches in 2 dt_1 at its current approach speed, or where the barrier balances the push
it feels (a step must not carry a particle into a stiffness it cannot resolve); and no step may
carry a particle approaching within 2 g_hat across more than half of its gap (as the conservative
step of IPC). Below x_min = 1e-3 the barrier continues linearly (only to keep the
arithmetic finite; the guard stops a run whose particles get there).
"""
import warp as wp


def make(scalar, vec3, mat33):
    half = scalar(0.5)
    zero = scalar(0.0)
    one = scalar(1.0)
    two = scalar(2.0)
    x_min = scalar(1e-3)

    @wp.func
    def barrier_stiffness(g: scalar, g_hat: scalar, kappa: scalar):
        r = wp.max(g / g_hat, x_min)
        om = one - r
        return kappa * (scalar(4.0) * om / r + om * om / (r * r) - two * wp.log(r))

    @wp.kernel(module="unique")
    def ground_contact(x: wp.array(dtype=vec3), v: wp.array(dtype=vec3), inv_mass: wp.array(dtype=scalar),
                       w2_el: wp.array(dtype=scalar), kappa: scalar, g_hat: scalar, safety: scalar, zeta: scalar,
                       slot: int,
                       f: wp.array(dtype=vec3), fn: wp.array(dtype=scalar), e_c: wp.array(dtype=scalar),
                       ground_force: wp.array(dtype=scalar), dt_next: wp.array(dtype=scalar)):
        """Add the normal ground force [N] to f; write f_n [N] and U [J] per particle; sum f_n into
        ground_force[slot] (the ground reaction of this step); propose dt_next (atomic min).
        w2_el[0]: the elastic part of omega_max^2 [1/s^2]."""
        i = wp.tid()
        g = x[i][2]
        vz = wp.min(v[i][2], zero)
        if g < two * g_hat and vz < zero:
            # no step may carry an approaching particle across more than half its gap
            wp.atomic_min(dt_next, 0, half * wp.max(g, x_min * g_hat) / (-vz))
        if g < g_hat:
            dt1 = safety * two / wp.sqrt(w2_el[0] + barrier_stiffness(g, g_hat, kappa) * inv_mass[i])
            g_a = wp.min(g, g + two * vz * dt1)
            # the height where the barrier would balance the push it feels now (the other forces
            # on the particle, f[i] before this term, plus stopping its approach over g):
            # f_n ~ kappa g_hat^2 / g for small g  ->  g* = kappa g_hat^2 / push
            push = wp.max(-f[i][2], zero) + vz * vz / (inv_mass[i] * g)
            if push > zero:
                g_a = wp.min(g_a, half * kappa * g_hat * g_hat / push)
            dt2 = safety * two / wp.sqrt(w2_el[0] + barrier_stiffness(g_a, g_hat, kappa) * inv_mass[i])
            wp.atomic_min(dt_next, 0, dt2)
        fz = zero
        u = zero
        if g < g_hat:
            r = wp.max(g / g_hat, x_min)
            om = one - r
            lr = wp.log(r)
            fz = kappa * g_hat * (om * om / r - two * om * lr)
            u = -kappa * g_hat * g_hat * om * om * lr
            if g < x_min * g_hat:
                # linear continuation with the stiffness at x_min: k = kappa b''
                k = kappa * (scalar(4.0) * om / r + om * om / (r * r) - two * lr)
                dg = x_min * g_hat - g
                u = u + fz * dg + half * k * dg * dg
                fz = fz + k * dg
            if zeta > zero:
                # optional normal contact damping (ground.damping = zeta): f = -2 zeta sqrt(k m) v_z
                kd = barrier_stiffness(g, g_hat, kappa)
                fz = wp.max(fz - two * zeta * wp.sqrt(kd / inv_mass[i]) * v[i][2], zero)
            f[i] = f[i] + vec3(zero, zero, fz)
            wp.atomic_add(ground_force, slot, fz)
        fn[i] = fz
        e_c[i] = u

    @wp.kernel(module="unique")
    def ground_friction(v: wp.array(dtype=vec3), fn: wp.array(dtype=scalar), mass: wp.array(dtype=scalar),
                        mu_f: scalar, dt: wp.array(dtype=scalar), f: wp.array(dtype=vec3)):
        """Coulomb friction |f_t| <= mu_f f_n opposing the sliding velocity; capped at the force
        that stops the particle's sliding within half a step (stick; keeps the explicit step stable).
        A huge mu_f is the no-slip limit."""
        i = wp.tid()
        if fn[i] > zero:
            vt = vec3(v[i][0], v[i][1], zero)
            s = wp.length(vt)
            if s > zero:
                cap = half * mass[i] * s / dt[0]
                ft = wp.min(mu_f * fn[i], cap)
                f[i] = f[i] - ft * vt / s

    @wp.kernel(module="unique")
    def ground_constraint(x: wp.array(dtype=vec3), v: wp.array(dtype=vec3), mass: wp.array(dtype=scalar),
                          z0: scalar, dt: wp.array(dtype=scalar), slot: int,
                          f: wp.array(dtype=vec3), fn: wp.array(dtype=scalar), e_c: wp.array(dtype=scalar),
                          v_kick: wp.array(dtype=scalar), ground_force: wp.array(dtype=scalar)):
        """Unilateral constraint z_i >= z0 [m] enforced one step ahead: the normal force [N]
        lambda_i = max(0, m [(z0 - z_i)/dt - v_z]/dt - f_z) is the least push that keeps the
        particle from going below z0 at the next drift (v holds the half-step velocity here and f the
        other forces). Added to f, written to fn, summed into ground_force[slot].

        e_c[i] accumulates the energy the constraint has taken from particle i [J], minus its work,
        in the two half kicks that apply lambda. Over the kick that ends this step (v_z from v_a,
        the half-step velocity now, to v_b = v_a + dt/2 (f_z + lambda)/m) it is
        -lambda dt/2 (v_a + v_b)/2, added now. Over the next step's opening half kick, whose step
        dt' the adaptive control may have changed, it is -lambda dt'/2 (v_b + v_z')/2 with v_z' the
        velocity that kick leaves: the next call adds it, from fn[i] (lambda, kept until then),
        v_kick[i] [m/s] (v_b) and the dt and v it finds. So at every full step, where the
        energies are sampled, e_c holds the work of the kicks applied so far, whatever the steps.
        With a constant step the two halves sum to -lambda dt (v_a + v_c)/2 with
        v_c = (z0 - z_i)/dt (>= 0: the particle is stopped on the plane or slowed towards it; a
        particle stopped from v_z in one step gives m v_z^2 / 2, its approach energy)."""
        i = wp.tid()
        h = dt[0]
        lam_prev = fn[i]
        if lam_prev > zero:
            e_c[i] = e_c[i] - lam_prev * h * half * half * (v_kick[i] + v[i][2])
        z = x[i][2]
        lam = mass[i] * ((z0 - z) / h - v[i][2]) / h - f[i][2]
        fz = zero
        if lam > zero:
            fz = lam
            v_a = v[i][2]
            v_c = (z0 - z) / h
            v_b = half * (v_a + v_c)
            f[i] = f[i] + vec3(zero, zero, fz)
            wp.atomic_add(ground_force, slot, fz)
            e_c[i] = e_c[i] - lam * h * half * half * (v_a + v_b)
            v_kick[i] = v_b
        fn[i] = fz

    return {"ground_contact": ground_contact, "ground_friction": ground_friction,
            "ground_constraint": ground_constraint}
