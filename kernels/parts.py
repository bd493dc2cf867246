"""Sums of the private buffers of a launch split over threads (run.threads > 1, gelparticles.threads).

A pair kernel (kernels/neohookean.py) run on the particle range of thread t scatters into particles
of every range, so each thread t > 0 adds into its own buffer parts[t - 1] (N,) and thread 0 into
the real one. These kernels then add, over the particles from ``first`` on (nh_stress adds the
shape sums itself),

    out[i] = (((out[i] + parts[0, i]) + parts[1, i]) + ...)

always in that order, so a given thread count gives the same sums bit for bit. ``max_parts``
does the same for a largest value (exact in any order).
"""
from typing import Any

import warp as wp


def make(scalar, vec3, mat33):
    @wp.kernel(module="unique")
    def add_parts(first: wp.int32, parts: wp.array2d(dtype=Any), out: wp.array(dtype=Any)):
        """out[i] += parts[0, i] + parts[1, i] + ... in that order (the unit of out: a force [N]
        or an energy [J]; generic over the array's type)."""
        i = wp.tid() + first
        acc = out[i]
        for t in range(parts.shape[0]):
            acc = acc + parts[t, i]
        out[i] = acc

    @wp.kernel(module="unique")
    def max_parts(parts: wp.array2d(dtype=scalar), out: wp.array(dtype=scalar)):
        """out[b] = max(out[b], parts[0, b], parts[1, b], ...) (the unit of out)."""
        b = wp.tid()
        m = out[b]
        for t in range(parts.shape[0]):
            m = wp.max(m, parts[t, b])
        out[b] = m

    return {"add_parts": add_parts, "max_parts": max_parts}
