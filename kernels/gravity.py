"""Gravity: the weight -m g e_z of every particle and its potential energy m g z."""
import warp as wp


def make(scalar, vec3, mat33):
    @wp.kernel(module="unique")
    def gravity(x: wp.array(dtype=vec3), mass: wp.array(dtype=scalar), g: scalar,
                f: wp.array(dtype=vec3), energy: wp.array(dtype=scalar)):
        """Add the weight -m g e_z [N] to f; write m g z [J] per particle."""
        i = wp.tid()
        m = mass[i]
        f[i] = f[i] + vec3(scalar(0.0), scalar(0.0), -m * g)
        energy[i] = m * g * x[i][2]

    return {"gravity": gravity}
