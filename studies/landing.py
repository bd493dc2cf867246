"""Follow single outer-shell particles through their landing: do they stay on the floor or come off it again?

    python studies/landing.py --velocity-ratio 0.8 --resolution 12 [--set ground.contact=constraint]
        [--plot out/landing.png]

Runs fig2c_A10B4_3.0ms for 0.6 tau_c after the undeformed sphere's touch-down and follows the
outer-shell particles nearest the polar angles 0, 0.15, 0.3, 0.45, 0.6 rad from the bottom (and the
particle of the next shell below the bottom one). Prints, as JSON, per particle: when it first
carries a ground force, its largest upward speed after that (in V), and when it carries one again
after losing it (s = t / tau_c from the touch-down). --plot draws z/h, v_z/V and f_n against s.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

SCENE = Path(__file__).resolve().parent.parent / "scenes" / "fig2c_A10B4_3.0ms.toml"
ANGLES = (0.0, 0.15, 0.3, 0.45, 0.6)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", dest="velocity", type=float, default=0.8)
    p.add_argument("--resolution", type=int, default=12)
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--duration", type=float, default=0.6, help="after the touch-down [tau_c]")
    p.add_argument("--plot")
    a = p.parse_args(argv)
    from gelparticles.build import build
    from gelparticles.scene import Scene
    from gelparticles.stepper import Stepper

    sc = Scene.from_toml(SCENE, [f"impact.velocity_ratio={a.velocity}", f"lattice.resolution={a.resolution}"] + a.set)
    sim = build(sc)
    st = Stepper(sim)
    R, tau, V, h = sc.ball.radius, sc.scales.time, sc.velocity, sim.model.spacing
    X = sim.model.lattice.positions
    r = np.linalg.norm(X, axis=1)
    theta = np.arccos(np.clip(-X[:, 2] / np.maximum(r, 1e-30), -1.0, 1.0))
    outer = np.nonzero(sim.model.lattice.surface)[0]
    picks = [int(outer[np.argmin(abs(theta[outer] - t))]) for t in ANGLES]
    second = np.nonzero((~sim.model.lattice.surface) & (r > r[~sim.model.lattice.surface].max() - 0.25 * h))[0]
    picks.append(int(second[np.argmin(theta[second])]))
    names = [f"outer shell, {t:g} rad" for t in ANGLES] + ["next shell, bottom"]
    touch = (sim.initial_height - R) / V
    rows, i, t = [], 0, 0.0
    while t < touch + a.duration * tau:
        st.step(0, i)
        i += 1
        t = float(sim.t_device.numpy()[0])
        x, v, fn = sim.state.x.numpy(), sim.state.v.numpy(), sim.reaction.fn.numpy()
        rows.append([(t - touch) / tau] + list(x[picks, 2] / h) + list(v[picks, 2] / V) + list(fn[picks]))
    A = np.array(rows)
    s, n = A[:, 0], len(picks)
    out = []
    for k, name in enumerate(names):
        z, vz, fn = A[:, 1 + k], A[:, 1 + n + k], A[:, 1 + 2 * n + k]
        on = np.nonzero(fn > 0)[0]
        rec = {"particle": name, "first_contact_nd": float(s[on[0]]) if len(on) else None}
        if len(on):
            after = slice(on[0], None)
            rec["max_upward_speed_over_V"] = float(vz[after].max())
            off = on[0] + np.nonzero(fn[on[0]:] == 0)[0]
            if len(off):
                back = off[0] + np.nonzero(fn[off[0]:] > 0)[0]
                rec["left_floor_nd"] = float(s[off[0]])
                rec["landed_again_nd"] = float(s[back[0]]) if len(back) else None
        out.append(rec)
    print(json.dumps({"velocity_nd": a.velocity, "resolution": a.resolution, "overrides": a.set, "steps": i,
                      "particles": out}, indent=1))
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from gelparticles.plotting import save_figure
        fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        for k, name in enumerate(names):
            for j, lab in enumerate(("z / h", "v_z / V", "f_n [N]")):
                ax[j].plot(s, A[:, 1 + j * n + k], lw=1, label=name if j == 0 else None)
                ax[j].set_ylabel(lab)
        ax[0].legend(fontsize=7)
        ax[2].set_xlabel("s = t / tau_c (0: the undeformed sphere touches)")
        for x in ax:
            x.grid(alpha=0.3)
        save_figure(fig, a.plot)


if __name__ == "__main__":
    sys.exit(main())
