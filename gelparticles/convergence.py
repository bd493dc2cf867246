"""Error against run time: one scene at several resolutions (and horizons, materials, safety factors).

Each setting is run once; its smoothed F(t) is compared with a reference run, every curve on one
clock (s = 0 where the undeformed sphere of radius R would touch the floor, ``Result.touch_time_nd``):
    reference = the finest resolution of the first material/horizon/safety series ("finest").
Errors are relative fractions:
    peak_force_error   = |F_m - F_m,ref| / F_m,ref          (largest smoothed peak)
    contact_time_error = |t_c - t_c,ref| / t_c,ref       (t_c of run --json: raw F above 1 % of its max)
    force_l2_error     = ||F_s - F_s,ref||_2 / ||F_s,ref||_2  (smoothed F/Fc on the reference grid)
    raw_force_l2_error = the same for the raw (unsmoothed) F(t)
observed_order = least-squares slope of log(peak_force_error) against log(h) over the rows of the
reference series that are coarser than the reference (needs at least two).
error_bar = the fit ``run --error-bar`` makes (gelparticles.errorbar.fit) of F_m and the contact time
against h over the reference series: the finest value +- its uncertainty, the extrapolated value,
the observed order and the trend, so the study's own rows say how far its finest run is from h = 0.
The Hertz and affine models are scored against the same reference, with their (tiny) run time.
"""
from __future__ import annotations

import itertools
import time

import numpy as np

from . import analysis
from .parallel import map_jobs
from .plotting import plt
from .reduced import affine_impact, hertz_impact
from .result import CONTACT_THRESHOLD
from .runner import simulate
from .scene import Scene


def _run_one(args):
    text, overrides = args

    scene = Scene.from_toml_text(text, overrides)
    r = simulate(scene)
    s_u, f_u = r.smoothed_nd()
    d = r.summary()
    s0 = r.touch_time_nd   # one clock for every run: the undeformed sphere's touch-down
    return {"summary": d, "s": s_u - s0, "f": f_u, "s_raw": r.s - s0, "f_raw": r.force_nd}


def _contact_time(s, f):
    t0, t1 = analysis.contact_interval(s, f, CONTACT_THRESHOLD * f.max())
    return t1 - t0


def convergence_study(scene_text: str, resolutions, horizons=(None,), materials=(None,), safeties=(None,),
                      overrides=(), workers: int = 1, progress=None) -> dict:
    """Run the grid of settings; return {"rows", "reference", "observed_order", "reduced_models"}."""
    base = Scene.from_toml_text(scene_text, list(overrides))
    settings = []
    for mat, hor, saf, res in itertools.product(materials, horizons, safeties, sorted(resolutions)):
        ov = list(overrides) + [f"lattice.resolution={int(res)}"]
        if mat:
            ov.append(f"material.model={mat}")
        if hor:
            ov.append(f"lattice.horizon={float(hor)}")
        if saf:
            ov.append(f"run.safety={float(saf)}")
        Scene.from_toml_text(scene_text, ov)  # validate before spending time
        settings.append(({"material": mat or base.material.model, "horizon": float(hor or base.lattice.horizon),
                          "safety": float(saf or base.run.safety), "resolution": int(res)}, ov))
    jobs = [(scene_text, ov) for _, ov in settings]
    outs = map_jobs(_run_one, [(j,) for j in jobs], workers, progress)
    first = settings[0][0]
    series0 = [i for i, (st, _) in enumerate(settings)
               if (st["material"], st["horizon"], st["safety"]) == (first["material"], first["horizon"], first["safety"])]
    iref = max(series0, key=lambda i: settings[i][0]["resolution"])
    ref = outs[iref]
    fm_ref = ref["summary"]["peak_force_nd"]
    tc_ref = ref["summary"]["contact_time_nd"]   # raw F above 1 % of its maximum (run --json)
    rows = []
    for (st, _), o in zip(settings, outs):
        d = o["summary"]
        rows.append({**st, "particles": d["particles"], "bonds": d["bonds"], "steps": d["steps"],
                     "wall_time_s": d["wall_time_s"], "status": d["status"],
                     "peak_force_nd": d["peak_force_nd"], "contact_time_nd": d["contact_time_nd"],
                     "n_peaks": d["n_peaks"], "reliability": d.get("reliability"),
                     "peak_force_error": abs(d["peak_force_nd"] - fm_ref) / fm_ref,
                     "contact_time_error": abs(d["contact_time_nd"] - tc_ref) / tc_ref,
                     "force_l2_error": analysis.relative_l2(ref["s"], ref["f"], o["s"], o["f"]),
                     "raw_force_l2_error": analysis.relative_l2(ref["s_raw"], ref["f_raw"], o["s_raw"], o["f_raw"])})
    coarse = [rows[i] for i in series0 if i != iref and rows[i]["peak_force_error"] > 0]
    order = None
    if len(coarse) >= 2:
        h = np.log([1.0 / r["resolution"] for r in coarse])
        e = np.log([r["peak_force_error"] for r in coarse])
        order = float(np.polyfit(h, e, 1)[0])
    from .errorbar import fit
    h0 = [base.ball.radius / rows[i]["resolution"] for i in series0]
    bars = {}
    if len(series0) >= 2:
        for key in ("peak_force_nd", "contact_time_nd"):
            try:
                bars[key] = fit(h0, [rows[i][key] for i in series0], [rows[i]["resolution"] for i in series0])
            except ValueError as err:
                bars[key] = {"error": str(err)}
    v = base.velocity_nd
    smooth_nd = base.smoothing_nd
    reduced = []
    for name, fn in (("hertz", hertz_impact), ("affine", affine_impact)):
        t0 = time.perf_counter()
        m = fn(v)
        s_u, f_u = analysis.smooth(m.s, m.force_nd, smooth_nd)
        wall = time.perf_counter() - t0
        fm = float(analysis.find_force_peaks(s_u, f_u).values.max()) if f_u.max() > 0 else 0.0
        reduced.append({"model": name, "wall_time_s": wall,
                        "peak_force_error": abs(fm - fm_ref) / fm_ref,
                        "contact_time_error": abs(_contact_time(m.s, m.force_nd) - tc_ref) / tc_ref,
                        "force_l2_error": analysis.relative_l2(ref["s"], ref["f"], s_u, f_u)})
    return {"scene": base.name, "velocity_nd": v, "rows": rows,
            "reference": {"method": "finest", "resolution": settings[iref][0]["resolution"],
                          "material": first["material"], "horizon": first["horizon"]},
            "observed_order": order, "error_bar": bars, "reduced_models": reduced}


def plot_work_precision(study: dict, path: str):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ref = study["reference"]
    for key, ax in zip(("force_l2_error", "peak_force_error"), axes):
        groups = {}
        for r in study["rows"]:
            if r["resolution"] == ref["resolution"] and r["material"] == ref["material"] and r["horizon"] == ref["horizon"]:
                continue
            groups.setdefault((r["material"], r["horizon"], r["safety"]), []).append(r)
        for (mat, hor, saf), rs in groups.items():
            rs = sorted(rs, key=lambda r: r["wall_time_s"])
            ax.loglog([r["wall_time_s"] for r in rs], [max(r[key], 1e-6) for r in rs], "o-",
                      label=f"{mat}, horizon {hor:g} h, safety {saf:g}")
            for r in rs:
                ax.annotate(str(r["resolution"]), (r["wall_time_s"], max(r[key], 1e-6)), fontsize=7)
        for m in study["reduced_models"]:
            ax.loglog([max(m["wall_time_s"], 1e-4)], [max(m[key], 1e-6)], "s", label=f"{m['model']} model")
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel(key.replace("_", " ") + " (relative)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    from .plotting import runs_tag, save_figure
    fig.suptitle(f"{study['scene']}: V/Vc = {study['velocity_nd']:.3g}, errors against the finest run, resolution "
                 f"{ref['resolution']} (numbers: resolution)\nruns: "
                 + runs_tag([r["resolution"] for r in study["rows"]], [r.get("reliability") for r in study["rows"]],
                            [study["velocity_nd"]]), fontsize=9)
    save_figure(fig, path, dpi=120)
