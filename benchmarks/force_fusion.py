"""Before/after of the force-pass change (issue 5): the old force kernel read A_j and F_j of every
neighbour and did two 3x3 products; the new one reads B_j = A_j - c_s F_j / 2 only.

    python benchmarks/force_fusion.py [RESOLUTION] [ROUNDS]

Times both kernels alternately (same process, same data) and prints min/median per pass.
"""
import sys
import time

import numpy as np
import warp as wp

from gelparticles.integrate import build
from gelparticles.scene import Scene

res = int(sys.argv[1]) if len(sys.argv) > 1 else 19
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 9
scene = Scene.from_dict({"ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 1.0}, "lattice": {"resolution": res}})
sim = build(scene)
m, st, el = sim.model, sim.state, sim.elastic
k = el.k
vec3, mat33, scalar = k.vec3, k.mat33, k.scalar
half = scalar(0.5)
quarter = scalar(0.25)


@wp.kernel(module="unique")
def old_force(x: wp.array(dtype=vec3), X: wp.array(dtype=vec3), offsets: wp.array(dtype=wp.int32),
              nbrs: wp.array(dtype=wp.int32), vol: wp.array(dtype=scalar), F: wp.array(dtype=mat33),
              A: wp.array(dtype=mat33), c_s: scalar, f: wp.array(dtype=vec3), e_stab: wp.array(dtype=scalar)):
    i = wp.tid()
    xi_ = x[i]
    Xi = X[i]
    Ai = A[i]
    Fi = F[i]
    acc = vec3()
    es = scalar(0.0)
    for kk in range(offsets[i], offsets[i + 1]):
        j = nbrs[kk]
        xi = X[j] - Xi
        eta = x[j] - xi_
        z = eta - Fi * xi
        acc += vol[j] * ((Ai + A[j]) * xi + c_s * (eta - half * ((Fi + F[j]) * xi)))
        es += vol[j] * wp.dot(z, z)
    f[i] = f[i] + vol[i] * acc
    e_stab[i] = quarter * c_s * vol[i] * es


el.apply(m, st)  # fills F and B
args_in = [st.x, m.X, m.offsets, m.nbrs, m.vol, el.F, el.A, scalar(el.c_s)]
args_out = [st.f, el.e_extra]
for kern in (old_force, k.nh_force):
    wp.launch(kern, m.count, inputs=args_in, outputs=args_out)
wp.synchronize()
times = {"before (A_j and F_j)": [], "after (B_j)": []}
for _ in range(rounds):
    for name, kern in (("before (A_j and F_j)", old_force), ("after (B_j)", k.nh_force)):
        t0 = time.perf_counter()
        for _ in range(20):
            wp.launch(kern, m.count, inputs=args_in, outputs=args_out)
        wp.synchronize()
        times[name].append((time.perf_counter() - t0) / 20)
print(f"resolution {res}: {m.count} particles, {m.lattice.bond_count} bonds; force pass (nh_force) per call:")
for name, ts in times.items():
    print(f"  {name:22s} min {1e3 * min(ts):.3f} ms  median {1e3 * float(np.median(ts)):.3f} ms")
