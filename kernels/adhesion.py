"""Ground adhesion: a short-range attraction of the ball's surface to the floor z = 0.

Each particle within the well feels the potential
    U_i = -gamma h^2 phi(g),   phi = 1 for g <= g_hat,  phi = 1 - (3 s^2 - 2 s^3) for
    s = (g - g_hat) / d in (0, 1),  phi = 0 beyond g_hat + d,
on the height g = z_i of its centre: full strength where the contact barrier starts (g_hat, the
ball's nominal surface on the floor), fading smoothly (C1) over the range d. gamma [J/m^2] is the
work of adhesion per area and h^2 the area a surface particle represents. The force
f_z = -dU/dg = gamma h^2 phi'(g) <= 0 pulls the particle down; it is added to the ground reaction
of the step (the floor feels the pull), so F(t) is the net normal force on the floor.
"""
import warp as wp


def make(scalar, vec3, mat33):
    zero = scalar(0.0)
    one = scalar(1.0)
    two = scalar(2.0)
    three = scalar(3.0)
    six = scalar(6.0)

    @wp.kernel(module="unique")
    def ground_adhesion(x: wp.array(dtype=vec3), gamma_area: scalar, g_hat: scalar, d: scalar, slot: int,
                        f: wp.array(dtype=vec3), energy: wp.array(dtype=scalar),
                        ground_force: wp.array(dtype=scalar)):
        """Add the adhesive force [N] to f; write U [J] per particle; add the normal force (negative:
        a pull) into ground_force[slot]. gamma_area = gamma h^2 [J]; g_hat, d [m]."""
        i = wp.tid()
        g = x[i][2]
        u = zero
        fz = zero
        if g <= g_hat:
            u = -gamma_area
        elif g < g_hat + d:
            s = (g - g_hat) / d
            u = -gamma_area * (one - (three * s * s - two * s * s * s))
            fz = -gamma_area * six * s * (one - s) / d
        energy[i] = u
        if fz != zero:
            f[i] = f[i] + vec3(zero, zero, fz)
            wp.atomic_add(ground_force, slot, fz)

    return {"ground_adhesion": ground_adhesion}
