"""Matplotlib figures (Agg backend: files only, no screen needed)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .reduced import affine_impact, hertz_impact  # noqa: E402


def plot_models(velocities, path):
    """F(s) of the Hertz and affine models for each V/Vc, one panel each; written to ``path``."""
    n = len(velocities)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.4), squeeze=False)
    for ax, v in zip(axes[0], velocities):
        h = hertz_impact(v)
        a = affine_impact(v)
        ax.plot(h.s, h.force_nd, label="Hertz (Eq. 1, nu=1/2)" + ("" if h.valid else " [outside small strain]"))
        ax.plot(a.s, a.force_nd, label="affine (Eqs. 9-11)")
        ax.set_title(f"V/Vc = {v:g}")
        ax.set_xlabel("t / tau_c")
        ax.set_ylabel("F / (E R^2)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_result(res, path=None, ax=None):
    """F(t)/Fc of a run (raw and smoothed) with the Hertz and affine predictions."""
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7, 4))
    v = res.scene.velocity_nd
    ax.plot(res.s, res.force_nd, lw=0.6, color="0.6", label="simulation, raw")
    s, f = res.smoothed_nd()
    ax.plot(s, f, lw=2, color="C0", label=f"simulation, smoothed ({res.scene.smoothing_nd:.2g} tau_c)")
    h = hertz_impact(v)
    a = affine_impact(v)
    ax.plot(h.s, h.force_nd, "k:", label="Hertz" + ("" if h.valid else " (outside small strain)"))
    ax.plot(a.s, a.force_nd, "k--", label="affine")
    p = res.peaks_nd()
    ax.plot(p.times, p.values, "rv", label=f"peaks ({p.count})")
    ax.set_xlabel("t / tau_c (from first contact)")
    ax.set_ylabel("F / (E R^2)")
    ax.set_title(f"{res.scene.name}: V/Vc = {v:.3g}, resolution {res.scene.lattice.resolution}, "
                 f"{res.scene.material.model}, nu = {res.scene.poissons_ratio}", fontsize=9)
    ax.legend(fontsize=7)
    if own:
        fig.tight_layout()
        if path:
            fig.savefig(path, dpi=120)
        plt.close(fig)
    return path
