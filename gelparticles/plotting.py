"""Matplotlib figures (Agg backend: files only, no screen needed)."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .reduced import affine_impact, hertz_impact  # noqa: E402


#: axis labels (mathtext), one spelling across every plot
T_ND = r"$t/\tau_c$"
F_ND = r"$F/(E R^2)$"
FM_ND = r"$F_m/(E R^2)$"
V_ND = r"$V/V_c$"
E_ND = r"energy $/\,(M V^2/2)$"
#: one marker and colour per shape class, in every plot that shows classes
CLASS_STYLE = {"single": ("o", "C0"), "shoulder": ("s", "C2"), "double": ("^", "C3"), "none": ("x", "0.5")}
#: one name, colour and line style for each model on every figure (docs/commands.md lists them)
MODEL_STYLE = {
    "hertz": {"label": "Hertz (Eq. 1 at Eq. 3)", "color": "k", "ls": ":", "lw": 1.5},
    "hertz_printed": {"label": "Hertz, Eq. (4) as printed", "color": "0.55", "ls": "-.", "lw": 1.2},
    # the affine F = (4 pi/3) Fc alpha'' jumps to (4 pi/3)(3/26) alpha'(0)^2 at contact and back
    # from it at separation (gelparticles.reduced.affine): its curve starts and ends above 0
    "affine": {"label": "affine model (Eqs. 6-12; F jumps at contact and take-off)", "color": "k", "ls": "--",
               "lw": 1.5},
    "raw": {"label": "simulation, raw", "color": "0.6", "ls": "-", "lw": 0.6},
    "smoothed": {"label": "simulation, smoothed", "color": "C0", "ls": "-", "lw": 2.0},
}
#: what the legend adds to Hertz where its contact is no longer small against R
HERTZ_LARGE_STRAIN = " (its strain is not small here)"


def validity_tag(resolution, velocities=()) -> str:
    """What a figure's title says where its runs lie outside what the studies validate: a
    resolution below RELIABLE_RESOLUTION, or speeds above STUDIED_VELOCITY_ND ("" where none)."""
    from .result import RELIABLE_RESOLUTION, STUDIED_VELOCITY_ND
    why = []
    res = [r for r in (resolution if isinstance(resolution, (list, tuple, set)) else [resolution]) if r is not None]
    if res and min(res) < RELIABLE_RESOLUTION:
        why.append(f"resolution {min(res)} < {RELIABLE_RESOLUTION}")
    fast = [v for v in velocities if v is not None and v > STUDIED_VELOCITY_ND]
    if fast:
        why.append(f"V/Vc {max(fast):.3g} above the studied {STUDIED_VELOCITY_ND:g}")
    return f" [unvalidated: {'; '.join(why)}]" if why else ""


#: the labels a run's reliability takes (gelparticles.result.reliability), weakest last
RELIABILITY_WORDS = ("converged", "indicative", "unvalidated")


def runs_tag(resolutions, reliabilities, velocities=()) -> str:
    """What a figure of simulations names in its title: "resolution 12, 16; indicative, unvalidated"
    (the distinct resolutions and reliability labels of its runs, weakest label first), plus the
    validity tag where its runs lie outside the validated range."""
    res = sorted({int(r) for r in resolutions if r is not None})
    rel = sorted({r for r in reliabilities if r}, key=lambda r: -RELIABILITY_WORDS.index(r)
                 if r in RELIABILITY_WORDS else 0)
    text = f"resolution {', '.join(str(r) for r in res) or '?'}; " + (", ".join(rel) or "reliability unknown")
    return text + validity_tag(res, velocities)


def log_ticks(ax):
    """Plain-number tick labels on a log-log panel (call it once the data are drawn): at 1, 2 and 5
    of each decade where an axis spans 2.5 decades or less, so that a narrow range still shows
    several labelled ticks, and at the decades alone on a wider one, where 1-2-5 labels crowd."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        lo, hi = sorted(lim)
        span = np.log10(hi / lo) if lo > 0 else np.inf
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0) if span <= 2.5 else (1.0,)))
        axis.set_major_formatter(FuncFormatter(lambda y, _: f"{y:g}"))
        axis.set_minor_formatter(NullFormatter())


def model_line(ax, x, y, model: str, note: str = "", **extra):
    """Plot a model's curve in its one style (MODEL_STYLE) with its one name (plus ``note``)."""
    st = MODEL_STYLE[model]
    return ax.plot(x, y, color=st["color"], ls=st["ls"], lw=st["lw"], label=st["label"] + note,
                   **extra)


def outside_legend(ax, below: bool = False, **kw):
    """A legend outside the data: right of the axes, or below it (``below``, for rows of panels)."""
    kw.setdefault("fontsize", 7)
    if below:
        return ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, borderaxespad=0, **kw)
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0, **kw)


#: the last figure save_figure wrote (tests inspect its axes and legends)
last_figure = None


def save_figure(fig, path, dpi: int = 120, tight: bool = True):
    """Lay out, write and close a figure (every plot of the package ends here); the bounding box
    takes in the legends outside the axes."""
    global last_figure
    if tight:
        fig.tight_layout()
    if isinstance(path, (str, os.PathLike)):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    last_figure = fig
    plt.close(fig)


def plot_models(velocities, path):
    """F(s) of the Hertz and affine models for each V/Vc, one panel each; written to ``path``."""
    n = len(velocities)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.4), squeeze=False)
    for k, (ax, v) in enumerate(zip(axes[0], velocities)):
        h = hertz_impact(v)
        a = affine_impact(v)
        model_line(ax, h.s, h.force_nd, "hertz")
        model_line(ax, a.s, a.force_nd, "affine")
        # one legend serves every panel: where Hertz's strain is not small, the panel's title says so
        ax.set_title(f"({chr(ord('a') + k)}) $V/V_c$ = {v:g}" + ("" if h.valid else "\nHertz: its strain is not small here"),
                     fontsize=10)
        ax.set_xlabel(T_ND)
        ax.set_ylabel(F_ND)
    fig.suptitle("reduced models only (no simulation): Hertz, Eqs. 1-5, and the affine model, Eqs. 6-12", fontsize=10)
    outside_legend(axes[0][-1])            # one legend for the figure, right of the last panel
    save_figure(fig, path)
    return path


#: plot units: "nd" (t / tau_c, F / (E R^2)), the default everywhere, or "si" (ms, N)
UNITS = ("nd", "si")


def axes_scale(res, units: str = "nd"):
    """(time factor, force factor, time label, force label) that turn s = t/tau_c and F/Fc into the
    plot's units."""
    if units == "si":
        return (res.scene.scales.time * 1e3, res.scene.scales.force, "$t$ [ms] (from first contact)", "$F$ [N]")
    return 1.0, 1.0, T_ND + " (from first contact)", F_ND


def window_full(res, s):
    """(len(s),) bool: where the smoothed curve of ``res`` is drawn (on the grid s of
    ``res.smoothed_nd()``): from first contact (s = 0) on, and only where its centred window
    (width smoothing_nd) lies inside the record, from half a window after the record's first step
    to half a window before its last."""
    half = 0.5 * res.scene.smoothing_nd
    return (s >= max(0.0, res.s[0] + half)) & (s <= res.s[-1] - half)


def plot_result(res, path=None, ax=None, units: str = "nd"):
    """F(t) of a run (raw and smoothed) with the Hertz and affine predictions, in ``units``."""
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7, 4))
    v = res.scene.velocity_nd
    w = res.scene.smoothing_nd
    kt, kf, xl, yl = axes_scale(res, units)
    ax.plot(kt * res.s, kf * res.force_nd, lw=0.6, color="0.6", label="simulation, raw")
    # the smoothed record (the peak rule's curve) drawn from first contact where its window is full
    # (window_full): nearer the record's ends the moving average counts samples outside it as zeros
    s, f = res.smoothed_nd()
    on = window_full(res, s)
    ax.plot(kt * s[on], kf * f[on], lw=2, color="C0", label=rf"simulation, smoothed ({w:.2g} $\tau_c$)")
    h = hertz_impact(v)
    a = affine_impact(v)
    model_line(ax, kt * h.s, kf * h.force_nd, "hertz", "" if h.valid else HERTZ_LARGE_STRAIN)
    model_line(ax, kt * a.s, kf * a.force_nd, "affine")
    p = res.peaks_nd()
    ax.plot(kt * p.times, kf * p.values, "rv", label=f"peaks ({p.count})")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    d = res.summary()
    verdict = (f"{d['n_peaks']} peak{'s' if d['n_peaks'] != 1 else ''}, {d['reliability']} (shape: {d['classification']})"
               if res.status == "completed" else f"no verdict: {res.stop_reason()}")
    ax.set_title(f"{res.scene.name}: $V/V_c$ = {v:.3g}, resolution {res.scene.lattice.resolution}, "
                 f"$\\nu$ = {res.scene.poissons_ratio:.4g}\n{verdict}"
                 + validity_tag(res.scene.lattice.resolution, [v]), fontsize=9)
    outside_legend(ax, below=not own)
    if own:
        if path:
            save_figure(fig, path)
        else:
            plt.close(fig)
    return path


def side_view(ax, pos, R, title="", J=None, limits=None):
    """Side view (x-z projection) of particle positions (N, 3) [m], coloured by J if given;
    ``limits`` (x_extent, z_top) in R gives every view of a figure the same box."""
    # a slab |y| < R/8 around the symmetry plane
    sl = np.abs(pos[:, 1]) < R / 8
    sel = pos[sl] if sl.sum() > 10 else pos
    c = J[sl] if (J is not None and sl.sum() > 10) else ("C0" if J is None else J)
    sc = ax.scatter(sel[:, 0] / R, sel[:, 2] / R, s=3, c=c, cmap="coolwarm", vmin=0.9, vmax=1.1)
    ax.axhline(0, color="k", lw=1)
    ax.set_aspect("equal")
    if limits is None:
        limits = (max(1.2, float(np.abs(sel[:, 0]).max() / R) + 0.1), max(2.2, float(sel[:, 2].max() / R) + 0.1))
    ax.set_xlim(-limits[0], limits[0])
    ax.set_ylim(-0.1, limits[1])
    ax.set_title(title, fontsize=8)
    ax.set_xlabel("$x/R$")
    ax.set_ylabel("$z/R$")
    return sc


def snapshot_frames(res):
    """Frame indices at initial contact, maximal deformation (lowest mass centre) and take-off."""
    tr = res.trajectory
    t = tr["time"]
    i0 = int(np.argmin(np.abs(t - 0.0)))
    t_low = res.t_obs[int(np.argmin(res.z_cm))] if len(res.z_cm) else 0.0
    i1 = int(np.argmin(np.abs(t - t_low)))
    on = np.nonzero(res.force > 0)[0]
    t_off = res.t[on[-1]] if len(on) else t[-1]
    i2 = int(np.argmin(np.abs(t - t_off)))
    return [("initial contact", i0), ("maximal deformation", i1), ("take-off", i2)]


def plot_file(res, path, snapshots=False, times=None, units: str = "nd"):
    """F(t) with Hertz/affine, energies and alpha(t), R_m(t); with ``snapshots`` also side views
    (coloured by J, with a colour bar)."""
    nrow = 2 if snapshots else 1
    fig = plt.figure(figsize=(13, 4.6 * nrow))
    if snapshots:   # room under the top row for its legends, above the side views' titles
        fig.subplots_adjust(hspace=0.75, wspace=0.3)
    ax1 = fig.add_subplot(nrow, 3, 1)
    plot_result(res, ax=ax1, units=units)
    ax2 = fig.add_subplot(nrow, 3, 2)
    E0 = 0.5 * res.scene.scales.mass * res.scene.velocity**2
    kt, _, xl, _ = axes_scale(res, units)
    ke, el = (1.0, "energy [J]") if units == "si" else (1.0 / E0, E_ND)
    s_obs = res.t_obs / res.scene.scales.time
    from .result import DISSIPATED_COLUMN   # result imports this module: read it at call time
    curves = [(res.k_vertical, r"$K_\alpha = \sum m v_z^2/2$"), (res.k_lateral, r"$K_\beta = \sum m (v_x^2+v_y^2)/2$"),
              (res.elastic, "elastic")]
    if DISSIPATED_COLUMN in res.energies:                # the constraint ground: what its landings took
        curves.append((res.energy(DISSIPATED_COLUMN), "taken by the ground (constraint)"))
    else:
        curves.append((res.contact, "ground barrier"))
    for y, lab in curves + [(res.total_energy, "total")]:
        ax2.plot(kt * s_obs, ke * y, label=lab)
    ax2.set_xlabel(xl)
    ax2.set_ylabel(el)
    outside_legend(ax2, below=True)
    ax3 = fig.add_subplot(nrow, 3, 3)
    ax3.plot(kt * s_obs, res.alpha, label=r"$\alpha = z_{cm}/R$")
    ax3.plot(kt * s_obs, res.spreading_radius / res.scene.ball.radius, label="$R_m/R$")
    a = affine_impact(res.scene.velocity_nd)
    model_line(ax3, kt * a.s, a.alpha, "affine", r", $\alpha$")
    model_line(ax3, kt * a.s, a.alpha ** -0.5, "affine", r", $\beta$", alpha=0.5)
    ax3.set_xlabel(xl)
    ax3.set_ylabel(r"$\alpha$, $R_m/R$ (lengths / R)")
    outside_legend(ax3, below=True)
    if snapshots:
        tr = res.trajectory
        if tr is None or not len(tr["time"]):
            plt.close(fig)
            raise ValueError("no trajectory in the file: run the scene with --set run.save_every=K")
        if times:
            frames = [(f"$t/\\tau_c$ = {t:g}", int(np.argmin(np.abs(tr["time"] / res.scene.scales.time - t)))) for t in times]
        else:
            frames = snapshot_frames(res)
        sc = None
        for k, (lab, i) in enumerate(frames[:3]):
            ax = fig.add_subplot(nrow, 3, 4 + k)
            sc = side_view(ax, tr["position"][i], res.scene.ball.radius,
                           f"{lab}: $t/\\tau_c$ = {tr['time'][i] / res.scene.scales.time:.2f}", tr.get("J", [None] * (i + 1))[i])
        if sc is not None and tr.get("J") is not None:
            fig.colorbar(sc, ax=fig.axes[-len(frames[:3]):], label="J (volume ratio)", shrink=0.8)
    save_figure(fig, path, dpi=110, tight=not snapshots)
    return path


def plot_compare(a, b, path):
    """F(t)/Fc of two runs (raw thin, smoothed thick) on the clock of the undeformed sphere's touch,
    with the relative L2 of the smoothed curves and the F_m ratio in the title; the y range is the
    smoothed curves' (a raw spike does not set it)."""
    from . import analysis
    fig, ax = plt.subplots(figsize=(7, 4))
    top = 0.0
    curves, sums = [], []
    for res, name, c in ((a, "A", "C0"), (b, "B", "C3")):
        s0 = res.touch_time_nd
        ax.plot(res.s - s0, res.force_nd, lw=0.5, color=c, alpha=0.4, label=f"{name}, raw")
        s, f = res.smoothed_nd()
        on = window_full(res, s)
        d = res.summary()
        sums.append(d)
        n = d["n_peaks"]
        count = f"{n} peak{'s' if n != 1 else ''}" if n is not None else f"no verdict: {res.stop_reason()}"
        ax.plot(s[on] - s0, f[on], lw=2, color=c, label=f"{name}, smoothed: $V/V_c$ {d['velocity_nd']:.3g}, resolution "
                                                      f"{d['resolution']}, {count}, {d['reliability']}")
        top = max(top, float(f[on].max()) if on.any() else 0.0)
        curves.append((s - s0, f))
    (sa, fa), (sb, fb) = curves
    l2 = analysis.relative_l2(sa, fa, sb, fb)
    ratio = float(fb.max() / fa.max()) if fa.max() > 0 else float("nan")
    ax.set_title(f"B against A: L2 of the smoothed F(t) {100 * l2:.1f} %, F_m ratio {ratio:.3f}\n"
                 + runs_tag([d["resolution"] for d in sums], [d["reliability"] for d in sums],
                            [d["velocity_nd"] for d in sums]), fontsize=9)
    if top > 0:
        ax.set_ylim(-0.05 * top, 1.35 * top)
    ax.set_xlabel(T_ND + " (0: the undeformed sphere touches)")
    ax.set_ylabel(F_ND)
    outside_legend(ax)
    save_figure(fig, path)


def plot_sweep(rows, path, title="", critical=None):
    """F_m/Fc against V/Vc (log-log) of sweep rows, marked by class (CLASS_STYLE), with the Hertz and
    affine models; the resolution(s) and reliability in the title, and V*/Vc (``critical``: a value,
    or a (value, uncertainty) pair) as a vertical line with its band."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    v = np.array([r["velocity_nd"] for r in rows], dtype=float)
    fm = np.array([r["peak_force_nd"] if r["peak_force_nd"] is not None else np.nan for r in rows], dtype=float)
    grid = np.geomspace(max(min(v.min(), 0.05), 1e-3), max(v.max(), 0.1), 60) if len(v) else np.geomspace(0.05, 3, 60)
    model_line(ax, grid, [hertz_impact(x).peak_force_nd for x in grid], "hertz")
    model_line(ax, grid, [affine_impact(x).peak_force_nd for x in grid], "affine")
    ax.set_xscale("log")
    ax.set_yscale("log")
    for cls, (marker, color) in CLASS_STYLE.items():
        sel = np.array([r.get("classification") == cls for r in rows], dtype=bool)
        if sel.any():
            ax.loglog(v[sel], fm[sel], marker, color=color, ls="none", label=f"simulation: {cls}")
    if critical is not None:
        vc, u = critical if isinstance(critical, (tuple, list)) else (critical, 0.0)
        if vc:
            ax.axvline(vc, color="C3", lw=1, label=f"$V^*/V_c$ = {vc:.3g}" + (f" $\\pm$ {u:.2g}" if u else ""))
            if u:
                ax.axvspan(vc - u, vc + u, color="C3", alpha=0.15)
    ax.set_xlabel(V_ND)
    ax.set_ylabel(FM_ND)
    log_ticks(ax)
    sub = runs_tag([r.get("resolution") for r in rows], [r.get("reliability") for r in rows],
                   [r.get("velocity_nd") for r in rows])
    ax.set_title((title or "largest smoothed peak against impact speed") + f"\n{sub}", fontsize=9)
    outside_legend(ax)
    save_figure(fig, path)
