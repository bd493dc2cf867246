"""Observables reduced on the device into a preallocated row of ``obs`` (one row per sample).

Columns (SI): 0 K_z = sum m v_z^2/2 [J], 1 K_xy = sum m (v_x^2+v_y^2)/2 [J], 2 elastic energy [J],
3 contact energy [J], 4 sum m z [kg m], 5 sum m v_z [kg m/s], 6 max radial distance from the axis
[m], 7 min J, 8 min z [m], 9 count of non-finite positions/velocities, 10 potential m g z [J].
"""
import warp as wp

NCOL = 11


def make(scalar, vec3, mat33):
    half = scalar(0.5)

    @wp.kernel(module="unique")
    def observe(x: wp.array(dtype=vec3), v: wp.array(dtype=vec3), mass: wp.array(dtype=scalar),
                vol: wp.array(dtype=scalar), psi: wp.array(dtype=scalar), e_extra: wp.array(dtype=scalar),
                e_c: wp.array(dtype=scalar), J: wp.array(dtype=scalar), g: scalar, row: int,
                obs: wp.array2d(dtype=wp.float64)):
        i = wp.tid()
        xi = x[i]
        vi = v[i]
        m = mass[i]
        bad = int(0)
        if not (wp.isfinite(xi) and wp.isfinite(vi)):
            bad = 1
        wp.atomic_add(obs, row, 0, wp.float64(half * m * vi[2] * vi[2]))
        wp.atomic_add(obs, row, 1, wp.float64(half * m * (vi[0] * vi[0] + vi[1] * vi[1])))
        wp.atomic_add(obs, row, 2, wp.float64(vol[i] * psi[i] + e_extra[i]))
        wp.atomic_add(obs, row, 3, wp.float64(e_c[i]))
        wp.atomic_add(obs, row, 4, wp.float64(m * xi[2]))
        wp.atomic_add(obs, row, 5, wp.float64(m * vi[2]))
        wp.atomic_max(obs, row, 6, wp.float64(wp.sqrt(xi[0] * xi[0] + xi[1] * xi[1])))
        wp.atomic_min(obs, row, 7, wp.float64(J[i]))
        wp.atomic_min(obs, row, 8, wp.float64(xi[2]))
        wp.atomic_add(obs, row, 9, wp.float64(bad))
        wp.atomic_add(obs, row, 10, wp.float64(m * g * xi[2]))

    out = {"observe": observe}
    out.update(make_frames(scalar, vec3, mat33))
    return out


def make_frames(scalar, vec3, mat33):
    @wp.kernel(module="unique")
    def save_frame(x: wp.array(dtype=vec3), v: wp.array(dtype=vec3), J: wp.array(dtype=scalar), frame: int,
                   pos: wp.array2d(dtype=vec3), vel: wp.array2d(dtype=vec3), Jf: wp.array2d(dtype=scalar)):
        """Copy positions [m], velocities [m/s] and J into row ``frame`` of the trajectory buffers."""
        i = wp.tid()
        pos[frame, i] = x[i]
        vel[frame, i] = v[i]
        Jf[frame, i] = J[i]

    return {"save_frame": save_frame}
