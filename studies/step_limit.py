"""What sets the adaptive time step during an impact, and which particles stiffen the most.

    python studies/step_limit.py --resolution 10 --velocity-ratio 1.5 [--at 1.6]

Steps a default A10B4 scene and prints, per 0.25 tau_c: the mean step against the step at rest, the
elastic bound safety x 2 / sqrt(w2_el + floor) (w2_el = omega_0^2 max(1, sigma_1 sigma_2)^2), the
share of steps the contact's proposals cut below it, and the largest sigma_1 sigma_2. At ``--at``
(tau_c) it lists the particles with the largest sigma_1 sigma_2 (singular values, J, position).
"""
from __future__ import annotations

import argparse

import numpy as np

from gelparticles.build import build
from gelparticles.scene import Scene
from gelparticles.stepper import Stepper


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=10)
    p.add_argument("--velocity-ratio", dest="velocity", type=float, default=1.5)
    p.add_argument("--at", type=float, default=1.6)
    p.add_argument("--until", type=float, default=3.5)
    a = p.parse_args(argv)
    sc = Scene.from_dict({"name": "step", "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": a.velocity},
                          "lattice": {"resolution": a.resolution}})
    sim = build(sc)
    st = Stepper(sim)
    c, tau, safety = sim.control, sc.scales.time, sc.run.safety
    w2f = st.adapt_args[1]
    floor_w2 = float(w2f.value if hasattr(w2f, "value") else w2f)
    rows, t, shown = [], 0.0, False
    for i in range(10**7):
        st.step(i % 256, i)
        dt = float(c.dt.numpy()[0])
        w2 = float(c.w2_el.numpy()[0])
        rows.append((t / tau, dt, safety * 2.0 / np.sqrt(w2 + floor_w2), float(sim.elastic.s_max.numpy()[0])))
        t += dt
        if not shown and t / tau >= a.at:
            shown = True
            F = sim.elastic.F.numpy().astype(float)
            sv = np.linalg.svd(F, compute_uv=False)
            s = np.maximum(sv[:, 0] * sv[:, 1], sv[:, 0])
            x, h = sim.state.x.numpy(), sim.model.spacing
            print(f"s = {t / tau:.2f}: {np.sum(s > 3)} of {len(s)} particles with sigma_1 sigma_2 > 3, "
                  f"{np.sum(s > 5)} > 5")
            for k in np.argsort(-s)[:8]:
                print(f"  sigma_1 sigma_2 {s[k]:6.2f}  sigma {np.round(sv[k], 3)}  J {np.prod(sv[k]):.3f}  "
                      f"z/h {x[k, 2] / h:5.2f}  r/h {np.hypot(x[k, 0], x[k, 1]) / h:5.2f}")
        if t / tau > a.until:
            break
    r = np.array(rows)
    dt0 = r[0, 1]
    print(f"{len(r)} steps; s, dt/dt0, elastic bound/dt0, share cut by the contact, max sigma_1 sigma_2")
    for s0 in np.arange(0.0, a.until, 0.25):
        sel = (r[:, 0] >= s0) & (r[:, 0] < s0 + 0.25)
        if sel.any():
            b = r[sel]
            print(f"  {s0:4.2f}  {b[:, 1].mean() / dt0:.3f}  {b[:, 2].mean() / dt0:.3f}  "
                  f"{np.mean(b[:, 1] < 0.999 * b[:, 2]):.2f}  {b[:, 3].max():.2f}")


if __name__ == "__main__":
    main()
