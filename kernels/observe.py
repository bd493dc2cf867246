"""Observables reduced on the device into a preallocated row of ``obs`` (one row per sample).

The first columns are the kinematic ones, in the order of ``KINEMATIC_COLUMNS`` (SI):
kinetic_energy_vertical K_z = sum m v_z^2/2 [J], kinetic_energy_lateral K_xy = sum m (v_x^2+v_y^2)/2
[J], mass_moment_z sum m z [kg m], momentum_z sum m v_z [kg m/s], radial_extent max distance from
the axis [m], min_z [m], nonfinite (count of non-finite positions / velocities). The columns after
them are the terms' own (energies and diagnostics, gelparticles.observables), each reduced by
``observe_sum`` or ``observe_min`` from a per-particle array.
"""
import warp as wp

KINEMATIC_COLUMNS = ("kinetic_energy_vertical", "kinetic_energy_lateral", "mass_moment_z", "momentum_z",
                     "radial_extent", "min_z", "nonfinite")


def make(scalar, vec3, mat33):
    half = scalar(0.5)

    @wp.kernel(module="unique")
    def observe_kinematics(x: wp.array(dtype=vec3), v: wp.array(dtype=vec3), mass: wp.array(dtype=scalar),
                           row: int, obs: wp.array2d(dtype=wp.float64)):
        """The KINEMATIC_COLUMNS of row ``row``."""
        i = wp.tid()
        xi = x[i]
        vi = v[i]
        m = mass[i]
        bad = int(0)
        if not (wp.isfinite(xi) and wp.isfinite(vi)):
            bad = 1
        wp.atomic_add(obs, row, 0, wp.float64(half * m * vi[2] * vi[2]))
        wp.atomic_add(obs, row, 1, wp.float64(half * m * (vi[0] * vi[0] + vi[1] * vi[1])))
        wp.atomic_add(obs, row, 2, wp.float64(m * xi[2]))
        wp.atomic_add(obs, row, 3, wp.float64(m * vi[2]))
        wp.atomic_max(obs, row, 4, wp.float64(wp.sqrt(xi[0] * xi[0] + xi[1] * xi[1])))
        wp.atomic_min(obs, row, 5, wp.float64(xi[2]))
        wp.atomic_add(obs, row, 6, wp.float64(bad))

    @wp.kernel(module="unique")
    def observe_sum(a: wp.array(dtype=scalar), row: int, col: int, obs: wp.array2d(dtype=wp.float64)):
        """obs[row, col] += sum_i a_i (a term's energy per particle [J])."""
        i = wp.tid()
        wp.atomic_add(obs, row, col, wp.float64(a[i]))

    @wp.kernel(module="unique")
    def observe_min(a: wp.array(dtype=scalar), row: int, col: int, obs: wp.array2d(dtype=wp.float64)):
        """obs[row, col] = min(obs[row, col], min_i a_i)."""
        i = wp.tid()
        wp.atomic_min(obs, row, col, wp.float64(a[i]))

    @wp.kernel(module="unique")
    def save_frame(x: wp.array(dtype=vec3), v: wp.array(dtype=vec3), J: wp.array(dtype=scalar), frame: int,
                   pos: wp.array2d(dtype=vec3), vel: wp.array2d(dtype=vec3), Jf: wp.array2d(dtype=scalar)):
        """Copy positions [m], velocities [m/s] and J into row ``frame`` of the trajectory buffers."""
        i = wp.tid()
        pos[frame, i] = x[i]
        vel[frame, i] = v[i]
        Jf[frame, i] = J[i]

    return {"observe_kinematics": observe_kinematics, "observe_sum": observe_sum, "observe_min": observe_min,
            "save_frame": save_frame}
