"""How stiff the ball's outer layer is on its own: the spectrum of K_LL, the stiffness of the outer
shell's particles with every interior particle held, which a massless contact layer (the
modified-mass method taken to mass zero) has to solve against each step.

    python studies/layer_stiffness.py --resolution 6,12 --json docs/data/layer_stiffness.json

K_LL u is applied matrix-free by central differences of the elastic force (the package's kernels,
default scene, A10B4, nu = 0.499) on the layer's degrees of freedom; ARPACK gives its largest and
smallest eigenvalues, and the random-sign probe of studies/variants.py (massless-layer) its mean
diagonal k. Rows: resolution, layer particles, k_mean, lambda_max, lambda_min (all in E h), the
condition number lambda_max / lambda_min, and the force evaluations a solve to 1e-3 needs: Jacobi
(Richardson) sweeps at the optimal step ~ (kappa / 2) ln(1e3), conjugate gradients
~ (sqrt(kappa) / 2) ln(2e3), against the one force evaluation a step of the constraint ground costs.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np


def spectrum(resolution: int) -> dict:
    import warp as wp
    from scipy.sparse.linalg import LinearOperator, eigsh

    from gelparticles.build import build
    from gelparticles.model import State
    from gelparticles.scene import Scene

    sc = Scene.from_dict({"ball": {"gel": "A10B4", "poissons_ratio": 0.499}, "impact": {"velocity_ratio": 0.8},
                          "lattice": {"resolution": resolution}, "run": {"precision": "float64"}})
    sim = build(sc)
    m, el = sim.model, sim.elastic
    lay = m.lattice.surface
    st = State.at_rest(m)
    x0 = m.lattice.positions.astype(np.float64)
    vec3 = wp.types.vector(3, m.scalar)
    eps = 1e-4 * m.spacing

    def force(xp):
        st.x.assign(wp.array(xp, dtype=vec3, device=m.device))
        st.f.zero_()
        el.apply(m, st)
        return st.f.numpy().astype(np.float64)

    nl = int(lay.sum())

    def Kv(u):
        xp, xm = x0.copy(), x0.copy()
        xp[lay] += eps * u.reshape(nl, 3)
        xm[lay] -= eps * u.reshape(nl, 3)
        return (-(force(xp) - force(xm))[lay] / (2 * eps)).reshape(-1)

    op = LinearOperator((3 * nl, 3 * nl), matvec=Kv, dtype=np.float64)
    lmax = float(eigsh(op, k=1, which="LA", tol=1e-4, return_eigenvectors=False)[0])
    lmin = float(eigsh(op, k=1, which="SA", tol=1e-4, return_eigenvectors=False, maxiter=3000)[0])
    rng = np.random.default_rng(0)
    ks = []
    for _ in range(8):
        sgn = rng.choice([-1.0, 1.0], size=3 * nl)
        ks.append(float(np.mean(Kv(sgn) * sgn)))
    Eh = m.youngs_modulus * m.spacing
    kappa = lmax / lmin
    return {"resolution": resolution, "layer_particles": nl, "k_mean_Eh": float(np.mean(ks)) / Eh,
            "lambda_max_Eh": lmax / Eh, "lambda_min_Eh": lmin / Eh, "condition": kappa,
            "jacobi_sweeps_to_1e-3": int(math.ceil(0.5 * kappa * math.log(1e3))),
            "cg_iterations_to_1e-3": int(math.ceil(0.5 * math.sqrt(kappa) * math.log(2e3)))}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", default="6,12")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    rows = [spectrum(int(r)) for r in a.resolution.split(",")]
    for r in rows:
        print(json.dumps(r), flush=True)
    Path(a.json).write_text(json.dumps({"command": "python studies/layer_stiffness.py " + " ".join(argv or sys.argv[1:]),
                                        "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
