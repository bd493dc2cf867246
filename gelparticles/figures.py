"""The paper's figures from simulations (``gelparticles figures``), written as PNG plus a JSON of the
numbers behind them. Every run goes through ``sweep.execute`` (one H5MD file each, resumable).

* fig2.png: F(t) of the four Fig. 2 conditions (raw and 2.4 ms-smoothed, with the affine F) and side
  views of the particle ball at initial contact, maximal deformation and take-off.
* fig3.png: F_m/Fc against V/Vc (log-log): simulation (first and second peaks), Hertz (consistent and
  printed Eq. 4), affine, the affine V*/Vc arrow, the experimental crossover band.
* fig5.png: alpha(s) and F(s) of the simulation against the affine model at three V/Vc.
* energy.png: K_alpha and K_beta (and elastic energy) over one impact.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from . import sweep
from .paper import EXPERIMENT_CROSSOVER_ND, FIG2_SCENES
from .plotting import (E_ND, F_ND, FM_ND, T_ND, V_ND, axes_scale, log_ticks, model_line, outside_legend, plt, runs_tag,
                       save_figure, side_view, snapshot_frames, window_full)
from .reduced import affine_impact, critical_state, hertz_impact, hertz_peak_force_printed
from .result import Result
from .scene import Scene


def _scene_text(scenes_dir: Path, name: str) -> str:
    return (scenes_dir / f"{name}.toml").read_text()


def fig2_runs(scenes_dir, out_dir, resolution, workers, save_every=25, extra=()):
    """Run the four Fig. 2 scenes (physical speeds of the scene files) with trajectories."""
    rows = []
    for name in FIG2_SCENES:
        text = _scene_text(scenes_dir, name)
        v = Scene.from_toml_text(text).velocity_nd
        ov = [f"lattice.resolution={resolution}", f"run.save_every={save_every}", *extra]
        rows += sweep.execute(text, [{"velocity_nd": v}], out_dir, name, ov, workers=1)
    return rows


def plot_fig2(rows, path, units: str = "nd"):
    # the four F(t) panels in a row; under them each condition's three side views, two conditions a
    # row, so that a view is a sixth of the figure's width
    fig = plt.figure(figsize=(16, 9.5))
    gs = fig.add_gridspec(3, 12, height_ratios=[2.2, 1.0, 1.0], hspace=0.5, wspace=0.6)
    snap_axes, sc = [], None
    results = [Result.load(row["file"]) for row in rows]
    # one box for every side view: the widest spread and the highest frame of all four impacts
    frames = [(res, lab, i) for res in results if res.trajectory is not None for lab, i in snapshot_frames(res)]
    limits = None
    if frames:
        xs = [np.abs(res.trajectory["position"][i][:, 0]).max() / res.scene.ball.radius for res, _, i in frames]
        zs = [res.trajectory["position"][i][:, 2].max() / res.scene.ball.radius for res, _, i in frames]
        limits = (max(1.2, max(xs) + 0.1), max(2.2, max(zs) + 0.1))
    handles = None
    for k, (row, res) in enumerate(zip(rows, results)):
        ax = fig.add_subplot(gs[0, 3 * k:3 * k + 3])
        kt, kf, xl, yl = axes_scale(res, units)
        keep = res.s >= 0.0                  # both curves from first contact (docs/commands.md)
        model_line(ax, kt * res.s[keep], kf * res.force_nd[keep], "raw")
        s, f = res.smoothed_nd()
        on = window_full(res, s)            # where the moving average's window is full
        model_line(ax, kt * s[on], kf * f[on], "smoothed", f" ({1e3 * res.scene.smoothing_nd * res.scene.scales.time:.2g} ms)")
        a = affine_impact(res.scene.velocity_nd)
        model_line(ax, kt * a.s, kf * a.force_nd, "affine")
        letter = "abcd"[k]
        ax.set_title(f"({letter}) {res.scene.ball.gel}, $V$ = {res.scene.velocity:g} m/s, $V/V_c$ = "
                     f"{res.scene.velocity_nd:.2f}\n{row.get('reliability', '')}", fontsize=9)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        handles = ax.get_legend_handles_labels()
        if res.trajectory is not None:
            short = {"initial contact": "contact", "maximal deformation": "max. deform.", "take-off": "take-off"}
            row, col0 = 1 + k // 2, 6 * (k % 2)
            for j, (lab, i) in enumerate(snapshot_frames(res)):
                axs = fig.add_subplot(gs[row, col0 + 2 * j:col0 + 2 * j + 2])
                sc = side_view(axs, res.trajectory["position"][i], res.scene.ball.radius,
                               f"({letter}) {res.scene.ball.gel}: {short.get(lab, lab)}", res.trajectory["J"][i],
                               limits=limits)
                snap_axes.append(axs)
                axs.tick_params(labelsize=7)
                axs.set_xlabel("$x/R$", fontsize=8)
                if j == 0:
                    axs.set_ylabel("$z/R$", fontsize=8)
                else:
                    axs.set_ylabel("")
                    axs.set_yticklabels([])
    if handles is not None:
        fig.legend(*handles, loc="upper center", bbox_to_anchor=(0.5, 0.97), ncol=3, fontsize=9, frameon=False)
    if sc is not None:
        fig.colorbar(sc, ax=snap_axes, label="J (volume ratio)", shrink=0.8, pad=0.01)
    fig.suptitle("Fig. 2 conditions (bonded-particle simulation; "
                 + runs_tag([r.get("resolution") for r in rows], [r.get("reliability") for r in rows],
                            [r.get("velocity_nd") for r in rows])
                 + "; side views coloured by $J$). A6B6 at 6.0 m/s is $V/V_c$ = 2.50 with "
                 "Table I's $V_c$ (caption: 2.56)", fontsize=10, y=1.0)
    save_figure(fig, path, dpi=100, tight=False)


def plot_fig3(rows, path):
    """F_m/Fc against V/Vc (first and second peaks) with Hertz, the printed Eq. 4, the affine model,
    both V* markers and the experiment's band; the title states the resolution."""
    v = np.array([r["velocity_nd"] for r in rows])
    first = np.array([r["peak_forces_nd"][0] if r.get("peak_forces_nd") else np.nan for r in rows])
    second = np.array([r["peak_forces_nd"][1] if (r.get("n_peaks") or 0) >= 2 else np.nan for r in rows])
    vv = np.geomspace(0.01, 5, 200)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    ax.loglog(v, first, "o", label="simulation, first peak")
    ax.loglog(v, second, "s", mfc="none", label="simulation, second peak")
    model_line(ax, vv, [hertz_impact(x).peak_force_nd for x in vv], "hertz")
    model_line(ax, vv, [hertz_peak_force_printed(x) for x in vv], "hertz_printed")
    va = np.geomspace(0.02, 5, 80)
    model_line(ax, va, [affine_impact(x, n=1001).peak_force_nd for x in va], "affine")
    c = critical_state()
    ax.annotate("$V^*/V_c$ (affine)", xy=(c.velocity_nd, 0.5), xytext=(c.velocity_nd, 0.08),
                arrowprops={"arrowstyle": "->"}, ha="center", fontsize=8)
    # the simulated boundary on this sweep's grid: between the fastest run below the first
    # double-peaked run and that run (geometric midpoint; `sweep --find-critical` refines it)
    dbl = [i for i, r in enumerate(rows) if r.get("classification") == "double"]
    if dbl and dbl[0] > 0:
        vs = float(np.sqrt(v[dbl[0] - 1] * v[dbl[0]]))
        ax.annotate("$V^*/V_c$ (simulation,\nsweep grid)", xy=(vs, 0.3 * np.nanmax(first)),
                    xytext=(vs, 2.0 * np.nanmax(first)), arrowprops={"arrowstyle": "->", "color": "C0"}, ha="right",
                    fontsize=8, color="C0")
    ax.axvspan(*EXPERIMENT_CROSSOVER_ND, color="0.85", label="experimental crossover")
    ax.set_xlabel(V_ND)
    ax.set_ylabel(FM_ND)
    log_ticks(ax)
    ax.set_title("Fig. 3: peak force against impact speed\n(simulation: "
                 + runs_tag([r.get("resolution") for r in rows], [r.get("reliability") for r in rows],
                            [r.get("velocity_nd") for r in rows]) + ")", fontsize=9)
    outside_legend(ax)
    save_figure(fig, path)


def plot_fig5(files, path):
    """alpha(s) and the smoothed F(s) of each run against the affine model, one column a run."""
    fig, axes = plt.subplots(2, len(files), figsize=(4.5 * len(files), 6), squeeze=False)
    results = [Result.load(f) for f in files]
    sums = [r.summary() for r in results]
    for k, res in enumerate(results):
        a = affine_impact(res.scene.velocity_nd)
        so = res.t_obs / res.scene.scales.time
        axes[0, k].plot(so, res.alpha, label=r"simulation $\alpha = z_{cm}/R$")
        model_line(axes[0, k], a.s, a.alpha, "affine")
        axes[0, k].set_title(f"({'abcdefgh'[k]}) $V/V_c$ = {res.scene.velocity_nd:.3g}: "
                             + runs_tag([res.scene.lattice.resolution], [sums[k]["reliability"]],
                                        [res.scene.velocity_nd]).replace("; ", "\n", 1), fontsize=9)
        axes[0, k].set_xlabel(T_ND)
        axes[0, k].set_ylabel(r"$\alpha = z_{cm}/R$")
        s, f = res.smoothed_nd()
        on = window_full(res, s)
        axes[1, k].plot(s[on], f[on], label="simulation (smoothed)")
        axes[1, k].set_title(f"({'abcdefgh'[len(results) + k]}) $V/V_c$ = {res.scene.velocity_nd:.3g}", fontsize=9)
        model_line(axes[1, k], a.s, a.force_nd, "affine", r", $(4\pi/3)\,\alpha''$")
        axes[1, k].set_xlabel(T_ND)
        axes[1, k].set_ylabel(F_ND)
    outside_legend(axes[0, -1])
    outside_legend(axes[1, -1])
    fig.suptitle("Fig. 5: the mass centre's height and F(t) against the affine model", fontsize=10)
    save_figure(fig, path, dpi=110)


def plot_energy(fpath, path):
    res = Result.load(fpath)
    E0 = 0.5 * res.scene.scales.mass * res.scene.velocity**2
    so = res.t_obs / res.scene.scales.time
    a = affine_impact(res.scene.velocity_nd)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(so, res.k_vertical / E0, label=r"$K_\alpha$ (simulation: $\sum m v_z^2/2$)")
    ax.plot(so, res.k_lateral / E0, label=r"$K_\beta$ (simulation: $\sum m (v_x^2+v_y^2)/2$)")
    ax.plot(so, res.elastic / E0, label="elastic (simulation)")
    e0 = res.scene.velocity_nd**2 / 2
    ax.plot(a.s, a.k_alpha / e0, "C0--", label=r"$K_\alpha$ (affine)")
    ax.plot(a.s, a.k_beta / e0, "C1--", label=r"$K_\beta$ (affine)")
    ax.plot(a.s, a.potential / e0, "C2--", label="potential (affine)")
    taken = res.energies.get("ground_dissipated_energy")
    if taken is not None and len(taken):
        ax.plot(so, taken / E0, color="0.4", label="taken by the ground (the landings)")
    ax.set_xlabel(T_ND)
    ax.set_ylabel(E_ND)
    ax.set_title(f"energy exchange, $V/V_c$ = {res.scene.velocity_nd:.3g}\n"
                 + runs_tag([res.scene.lattice.resolution], [res.summary()["reliability"]], [res.scene.velocity_nd]),
                 fontsize=9)
    outside_legend(ax)
    save_figure(fig, path)


def make_figures(scenes_dir: Path, out_dir: Path, resolution: int, velocities, workers: int, progress=False,
                 extra=(), units: str = "nd"):
    """``extra``: --set overrides applied to every run (after the resolution and smoothing)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    runs_dir = out_dir / "runs"
    f2 = fig2_runs(scenes_dir, runs_dir, resolution, workers, extra=tuple(extra))
    plot_fig2(f2, out_dir / "fig2.png", units)
    text = _scene_text(scenes_dir, "fig2c_A10B4_3.0ms")
    sw = sweep.execute(text, sweep.grid(velocities), runs_dir / "sweep", "fig2c_A10B4_3.0ms",
                       [f"lattice.resolution={resolution}", "analysis.smoothing=0.33", *extra], workers=workers,
                       progress=progress)
    sweep.write_summary(sw, runs_dir / "sweep")
    plot_fig3(sw, out_dir / "fig3.png")
    pick = [min(sw, key=lambda r: abs(r["velocity_nd"] - x))["file"] for x in (0.3, 1.0, 3.0)]
    plot_fig5(pick, out_dir / "fig5.png")
    plot_energy(min(sw, key=lambda r: abs(r["velocity_nd"] - 2.5))["file"], out_dir / "energy.png")
    table = []
    for r in sw:
        v = r["velocity_nd"]
        table.append({"velocity_nd": v, "sim_first_peak_nd": r["peak_forces_nd"][0] if r["peak_forces_nd"] else None,
                      "sim_peak_force_nd": r["peak_force_nd"], "sim_n_peaks": r["n_peaks"],
                      "classification": r["classification"], "hertz_peak_force_nd": hertz_impact(v).peak_force_nd,
                      "affine_peak_force_nd": affine_impact(v).peak_force_nd, "wall_time_s": r["wall_time_s"]})
    report = {"resolution": resolution, "overrides": list(extra), "fig2": f2, "sweep": table}
    (out_dir / "figures.json").write_text(json.dumps(report, indent=1, default=float))
    return report
