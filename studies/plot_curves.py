"""Overlay stored F(t) curves (.npz of studies/curve.py or studies/axisym_fe.py).

    python studies/plot_curves.py OUT.png --window 0.05 LABEL=run1.npz LABEL=run2.npz ...

Top: the raw F/Fc smoothed over ``--window`` tau_c (a short window shows the ripple the paper's
0.33 tau_c window hides); bottom: the stored smoothed curve (0.33 tau_c). Every curve is on the clock
of the undeformed sphere's touch-down (s = 0), as the files store it. Prints, per curve, the ripple
rms [Fc]: the raw F smoothed over ``--window`` minus the raw F smoothed over 0.5 tau_c, over
0.2 < s < 2 (docs/convergence.md, "The contact layer").
"""
from __future__ import annotations

import argparse
import sys

import numpy as np


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out")
    p.add_argument("curves", nargs="+", metavar="LABEL=FILE")
    p.add_argument("--window", type=float, default=0.05, help="smoothing of the top panel [tau_c]")
    p.add_argument("--xmax", type=float, default=2.0)
    a = p.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gelparticles import analysis
    from gelparticles.plotting import save_figure
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for item in a.curves:
        label, _, path = item.rpartition("=")
        d = np.load(path)
        s, f = analysis.smooth(d["s_raw"], d["f_raw"], a.window)
        print(f"{label or path}: ripple rms {analysis.ripple_rms(d['s_raw'], d['f_raw'], a.window):.3f} Fc")
        ax[0].plot(s, f, lw=0.9, label=label or path)
        ax[1].plot(d["s"], d["f"], lw=1.2, label=label or path)
    ax[0].set_ylabel(f"F/Fc ({a.window:g} tau_c window)")
    ax[1].set_ylabel("F/Fc (0.33 tau_c window)")
    ax[1].set_xlabel("s = t / tau_c (0: the undeformed sphere touches)")
    for x in ax:
        x.grid(alpha=0.3)
        x.legend(fontsize=8)
        x.set_xlim(-0.1, a.xmax)
    save_figure(fig, a.out)


if __name__ == "__main__":
    sys.exit(main())
