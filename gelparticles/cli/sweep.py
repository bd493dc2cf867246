"""`gelparticles sweep`: one run per impact speed; the V*/Vc bisection. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

import itertools
import math
import os
import sys
from pathlib import Path

from .. import jsonout, signals
from ..errorbar import CRITICAL_GRID_ND, DEFAULT_LADDER
from ..paper import EXPERIMENT_CROSSOVER_ND, EXPERIMENT_SECOND_PEAK_ND
from ..scene import Scene
from .common import (CLIError, _list, _replicas, _scene_text, _speed_flags, _speeds, _workers, check_scheduler,
                     writable_folder, writable_path)


SWEEP_HEADER = (f"{'V/Vc':>8} {'class':>8} {'peaks':>5} {'F_m/Fc':>8} {'t_c':>6} {'alpha_min':>9} "
                f"{'reliability':>11} {'status':>10} {'wall[s]':>7}")


def _sweep_line(r) -> str:
    """One printed sweep row (as each run finishes, or read back from summary.h5)."""
    def num(k, width, spec):
        v = r.get(k)
        return f"{float(v):{width}{spec}}" if isinstance(v, (int, float)) else f"{'-':>{width}}"
    reused = str(r.get("reused")) in ("True", "1", "true")
    n = r.get("n_peaks")
    return (f"{num('velocity_nd', 8, '.4g')} {str(r.get('classification') or '-'):>8} {int(n) if n is not None else '-':>5} "
            f"{num('peak_force_nd', 8, '.4g')} {num('contact_time_nd', 6, '.3g')} {num('alpha_min', 9, '.3g')} "
            f"{str(r.get('reliability')):>11} {str(r.get('status')):>10} "
            f"{'0' if reused else num('wall_time_s', 7, '.3g'):>7}" + ("  (reused)" if reused else ""))


def _counted_problems(crit: dict) -> tuple[list[str], int]:
    """The problems of the runs a V* search counted (completed runs: the others never enter a
    bracket) and how many runs did not complete."""
    from ..sweep import rung_problems
    runs = crit.get("runs") or []
    done = [r for r in runs if r.get("status", "completed") == "completed"]
    return rung_problems(done), len(runs) - len(done)


def _not_counted(n: int) -> str:
    return (f"; {n} run{'s' if n != 1 else ''} that did not complete do{'es' if n == 1 else ''} not count in "
            "the brackets") if n else ""


def _single_reliability(crit: dict, resolution: int) -> dict:
    """The reliability of one resolution's V*: no discretisation error in its bar, so at best
    ``indicative``; ``unvalidated`` where a counted run fails its checks or lies outside the studies."""
    bad, skipped = _counted_problems(crit)
    if crit["critical_velocity_nd"] is None:
        return {"reliability": "unvalidated", "reliability_note": "no bracket: no run below is single and above double"
                + _not_counted(skipped)}
    if bad:
        return {"reliability": "unvalidated", "reliability_note": "a run cannot back V*: " + "; ".join(bad)}
    if not crit["monotone_in_velocity"]:
        return {"reliability": "unvalidated", "reliability_note": (
            f"the verdict changes {len(crit['crossings_nd'])} times with V/Vc: the bisected one is the "
            "lowest")}
    return {"reliability": "indicative", "reliability_note": (
        f"the bisection bracket at resolution {resolution} alone; --error-bar adds the discretisation error"
        + _not_counted(skipped))}


def _ladder_reliability(crit: dict) -> dict:
    """The reliability of a V* ladder: ``unvalidated`` where a rung finds no bracket or a counted run
    fails its checks or lies outside the studies (at resolution 12 or more); otherwise
    ``converged`` where every rung bisected a peak count monotone in V/Vc and the bar u is within
    CONVERGED_CRITICAL_BAR, ``indicative`` where not."""
    from ..sweep import CONVERGED_CRITICAL_BAR
    bad, skipped = _counted_problems(crit)
    if crit["critical_velocity_nd"] is None:
        return {"reliability": "unvalidated", "reliability_note": f"no bracket at resolution {crit['open_at']}"
                + _not_counted(skipped)}
    if bad:
        return {"reliability": "unvalidated", "reliability_note": "a run cannot back V*: " + "; ".join(bad)}
    why = []
    if not crit["monotone_in_velocity"]:
        bad_res = [str(r) for r, c in crit["crossings_by_resolution"].items() if len(c) > 1]
        why.append("the verdict is not monotone in V/Vc at resolution " + ", ".join(bad_res)
                   + " (every crossing is listed; the bisected one is the lowest)")
    u = crit["critical_velocity_uncertainty_nd"]
    if u > CONVERGED_CRITICAL_BAR:
        why.append(f"the bar is +-{u:.3g} (> {CONVERGED_CRITICAL_BAR}; V* {crit['trend']} along the ladder)")
    if why:
        return {"reliability": "indicative", "reliability_note": "; ".join(why) + _not_counted(skipped)}
    return {"reliability": "converged", "reliability_note": (
        f"every rung bisects a count monotone in V/Vc and the bar is within +-{CONVERGED_CRITICAL_BAR} (the "
        "discretisation error" + ("" if crit.get("rung_value") == "crossing" else " and the widest bracket") + ")"
        + _not_counted(skipped))}


def cmd_sweep(args) -> int:
    from .. import sweep
    from ..plotting import plot_sweep
    from ..reduced import critical_state
    text, origin = _scene_text(args.scene)
    scene = Scene.from_toml_text(text, args.set or [], origin=origin)
    vels = _speeds(args, scene) or (list(CRITICAL_GRID_ND) if args.find_critical else [scene.velocity_nd])
    res = _list(args.resolution, int, "--resolution")
    nus = _list(args.nu, float, "--nu")
    gels = _list(args.gel, str, "--gel")
    out_dir = writable_folder(args.out or Path("out") / f"sweep_{scene.name}", "--out")
    replicas = args.replicas or 1
    if replicas > 1 and not (args.find_critical and args.error_bar):
        raise CLIError(f"--replicas {replicas}: only with --find-critical --error-bar (each rung bisected at K seeds)")
    if replicas > 1 and scene.lattice.points != "shells":
        raise CLIError(f"--replicas {replicas}: lattice.points = {scene.lattice.points!r} has no seed")
    swept = [k for k, v in (("resolution", args.resolution), ("nu", args.nu), ("gel", args.gel)) if v]
    if replicas > 1:
        swept.append("seed")
    workers = args.workers or (os.cpu_count() or 1)
    progress = not args.json and sys.stderr.isatty()
    if args.plot:
        writable_path(args.plot, "--plot")
    if not (args.bracket > 0 and math.isfinite(args.bracket)):
        raise CLIError(f"--bracket {args.bracket}: must be a width > 0 (V/Vc)")
    if args.refine is not None and args.refine < 0:
        raise CLIError(f"--refine {args.refine}: must be >= 0")
    if args.error_bar and not args.find_critical:
        raise CLIError("--error-bar: needs --find-critical (run SCENE --error-bar gives one impact's error bars)")
    if args.error_bar:
        from ..errorbar import DEFAULT_LADDER, LadderError, check_ladder
        res = _list(args.resolution or DEFAULT_LADDER, int, "--resolution")
        if len(res) < 2 or any(r < 2 for r in res):
            raise CLIError(f"--resolution {args.resolution!r}: an error bar needs at least two resolutions >= 2")
        try:
            check_ladder(res)
        except LadderError as err:
            raise CLIError(f"--resolution {args.resolution or DEFAULT_LADDER}: {err}") from None
        if args.refine is not None:
            raise CLIError("--refine: not used with --error-bar (each rung bisects to --bracket)")
    if args.find_critical and not args.error_bar and (len(res) > 1 or len(nus) > 1 or len(gels) > 1):
        raise CLIError("--find-critical sweeps velocity only: give one --resolution/--nu/--gel "
                       "(or --error-bar for a resolution ladder)")
    if args.find_critical and (len(nus) > 1 or len(gels) > 1):
        raise CLIError("--find-critical sweeps velocity only: give one --nu/--gel")
    if args.until != "rebound" and (args.find_critical or scene.run.duration):
        raise CLIError(f"--until {args.until}: " + ("--find-critical needs each run's whole rebound (its rules read "
                                                   "the second hill)" if args.find_critical
                                                   else f"the scene sets run.duration = {scene.run.duration} s; give one"))
    # every swept value, and every run's size, step count and (measured) bond weights at every rung
    # and seed, before anything runs: a ladder is refused now, not when its finest rung starts
    from ..sizing import check_size
    seeds = [None] if replicas <= 1 else [scene.lattice.seed + i for i in range(replicas)]
    for r, n, g, sd, v in itertools.product(res, nus, gels, seeds, vels):
        check_size(scene.with_overrides(sweep.point_overrides(
            {"velocity_nd": v, "resolution": r, "nu": n, "gel": g, "seed": sd})))
    check_scheduler(args.scheduler)
    # every flag is checked: only now is the folder claimed (made, its sweep.json written)
    try:
        sweep.claim_folder(out_dir, text, args.set or [], swept, overwrite=args.overwrite)
    except sweep.SweepFolderError as err:
        raise CLIError(str(err)) from None
    except OSError as err:
        raise CLIError(f"--out {out_dir}: cannot write there ({err.strerror or err})") from None
    if not args.json:
        print(SWEEP_HEADER, flush=True)
    done = []

    def on_row(r):
        # every finished run, as it finishes: a line on stdout (flushed), kept for an interruption
        done.append(r)
        if not args.json:
            print(_sweep_line(r), flush=True)
    try:
        if args.error_bar:
            crit = sweep.critical_ladder(text, vels, out_dir, scene.name, res, scene.ball.radius,
                                         [o for o in (args.set or []) if not (replicas > 1 and o.startswith("lattice.seed"))],
                                         workers, args.scheduler, width=args.bracket, progress=progress,
                                         base_point={"nu": nus[0], "gel": gels[0]}, on_row=on_row,
                                         rule=args.rule, replicas=replicas, seed=scene.lattice.seed)
            rows = crit["runs"]
            out = dict(crit)
            out.update(_ladder_reliability(crit))
        elif args.find_critical:
            crit = sweep.find_critical(text, vels, out_dir, scene.name, args.set or [], workers, args.scheduler,
                                       refine=args.refine if args.refine is not None else 0, progress=progress,
                                       width=None if args.refine is not None else args.bracket,
                                       base_point={"resolution": res[0], "nu": nus[0], "gel": gels[0]},
                                       on_row=on_row, rule=args.rule)
            rows = crit["runs"]
            out = dict(crit)
            out.update(_single_reliability(crit, res[0] or scene.lattice.resolution))
        else:
            rows = sweep.execute(text, sweep.grid(vels, res, nus, gels), out_dir, scene.name, args.set or [],
                                 workers, args.scheduler, progress, on_row, until=args.until)
            out = {"runs": rows}
    except KeyboardInterrupt as err:      # Ctrl-C or SIGTERM (gelparticles.signals)
        # nothing finished is lost: its files are in the folder, its rows in the summary and on stdout
        if done:
            sweep.write_summary(done, out_dir)
        if args.json:
            print(jsonout.dumps({"runs": done, "interrupted": True, "signal": signals.name(err), "out": str(out_dir)}), flush=True)
        else:
            print(f"interrupted by {signals.name(err)}: {len(done)} run{'s' if len(done) != 1 else ''} finished (rows above"
                  + (f", summary in {out_dir}" if done else "") + "); the same command resumes", flush=True)
        return signals.exit_status(err)
    sweep.write_summary(rows, out_dir)
    if args.plot:
        cv = out.get("critical_velocity_nd")
        plot_sweep(rows, args.plot, f"{scene.name}: $F_m$ against $V/V_c$",
                   critical=(cv, out.get("critical_velocity_uncertainty_nd") or 0.0) if cv else None)
    c = critical_state()
    out.update({"out": str(out_dir), "affine_critical_velocity_nd": c.velocity_nd,
                "experimental_crossover_nd": list(EXPERIMENT_CROSSOVER_ND),
                "experimental_second_peak_nd": EXPERIMENT_SECOND_PEAK_ND})
    if args.json:
        print(jsonout.dumps(out))
        return 0
    if args.error_bar:
        cv = out["critical_velocity_nd"]
        rungs = ", ".join(str(r) for r in out["resolutions"])
        if cv is not None:
            order = f", order {out['observed_order']:.2g}" if out["observed_order"] is not None else ""
            print(f"critical V*/Vc (simulation, resolutions {rungs}, {out['rule']}): {cv:.4g} +- "
                  f"{out['critical_velocity_uncertainty_nd']:.2g} (centred on the finest rung's "
                  f"{'crossing' if out.get('rung_value') == 'crossing' else 'bracket'}; extrapolated "
                  f"{out['extrapolated_nd']:.4g}, {out['trend']}{order}, fit {out.get('fit')}); "
                  f"{out['reliability']}: {out['reliability_note']}")
        else:
            print(f"critical V*/Vc (simulation, resolutions {rungs}): not bracketed at resolution {out['open_at']}; "
                  f"{out['reliability']}: {out['reliability_note']}")
        cross = dict(zip(out["resolutions"], out.get("crossing_nd") or []))
        for r, b in out["by_resolution"].items():
            v = b["critical_velocity_nd"]
            c = cross.get(int(r))
            print(f"  resolution {r}: " + (f"bracket {b['bracket_nd'][0]:.4g}-{b['bracket_nd'][1]:.4g}" if v else "not bracketed")
                  + (f", late hill's crossing {c:.4g}" if c is not None else "")
                  + ("" if b["monotone_in_velocity"] else "; not monotone in V/Vc, changes between "
                     + ", ".join(f"{a:.4g} and {c:.4g}" for a, c in b["crossings_nd"])))
    elif args.find_critical:
        cv = out["critical_velocity_nd"]
        rule = "5 % rule" if args.rule == "peaks" else "late hill >= 5 %"
        cr = out.get("crossing")
        print(f"critical V*/Vc (simulation, resolution {res[0] or scene.lattice.resolution}, {rule}): "
              + (f"{cv:.4g} +- {out['critical_velocity_uncertainty_nd']:.2g}" if cv else "not bracketed")
              + (f" (the late hill's depth crosses the bar at {cr['velocity_nd']:.4g}"
                 + (f" +- {cr['uncertainty_nd']:.2g}" if cr["uncertainty_nd"] is not None else "")
                 + f", fitted to {cr['runs']} runs)" if cr else "")
              + f"; {out['reliability']}: {out['reliability_note']}")
        if not out["monotone_in_velocity"]:
            print("  the peak count is not monotone in V/Vc: it changes between "
                  + ", ".join(f"{a:.4g} and {b:.4g}" for a, b in out["crossings_nd"])
                  + " (the bisected bracket is the lowest change to two peaks)")
        lo, hi = EXPERIMENT_CROSSOVER_ND
        print(f"  affine model: {c.velocity_nd:.3f}; experiment: shoulder {lo}-{hi}, second peak "
              f"{EXPERIMENT_SECOND_PEAK_ND}; "
              f"first shoulder in the simulation: {out['shoulder_velocity_nd']}")
    print(f"summary: {out_dir / 'summary.csv'}, {out_dir / 'summary.h5'}" + (f"; plot {args.plot}" if args.plot else ""))
    return 0


def add_parser(sub):
    w = sub.add_parser("sweep", help="one run per impact speed (and resolution/nu/gel); --find-critical")
    w.add_argument("scene", help="scene TOML file, or the start of a shipped scene's name")
    _speed_flags(w)
    w.add_argument("--resolution", help="comma list of lattice resolutions to sweep")
    w.add_argument("--nu", help="comma list of Poisson ratios to sweep")
    w.add_argument("--gel", help="comma list of Table I gels to sweep")
    w.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene value (TOML value)")
    w.add_argument("--workers", type=_workers, help="parallel processes (default: CPU count)")
    w.add_argument("--scheduler", metavar="ADDRESS", help="run on a Dask cluster (optional extra 'dask')")
    w.add_argument("--out", metavar="DIR", help="output folder (default out/sweep_<scene name>)")
    w.add_argument("--overwrite", action="store_true",
                   help="let this sweep replace the runs of a folder that holds another scene's or other --set values' sweep")
    w.add_argument("--find-critical", action="store_true",
                   help="bisect the single/double-peak boundary (from V/Vc = "
                        + ", ".join(f"{v:g}" for v in CRITICAL_GRID_ND) + " unless speeds are given)")
    w.add_argument("--bracket", type=float, default=0.04,
                   help="--find-critical bisects until the bracket is at most this wide (full width, V/Vc; "
                        "default 0.04, i.e. +-0.02), whatever the number of workers")
    w.add_argument("--refine", type=int, help="--find-critical: a fixed number of bisection rounds instead of --bracket")
    w.add_argument("--replicas", type=_replicas, metavar="K",
                   help="with --find-critical --error-bar: bisect each rung at K lattice seeds (the scene's "
                        "lattice.seed, +1, ...); their spread enters V*'s bar")
    w.add_argument("--until", choices=["rebound", "first-peak"], default="rebound",
                   help="stop each run once the answer is known: 'rebound' (the default) or 'first-peak' "
                        "(first_peak_force_nd; not with --find-critical)")
    w.add_argument("--rule", choices=["peaks", "late-hill"], default="peaks",
                   help="--find-critical: what counts as two peaks: 'peaks', the 5 %% rule's double class "
                        "(default), or 'late-hill', a late hill >= 5 %% of max F, whatever maxima the first hill has")
    w.add_argument("--error-bar", action="store_true",
                   help="with --find-critical: bisect at each resolution of a ladder (--resolution, default "
                        f"{DEFAULT_LADDER}) and report V* with its discretisation error")
    w.add_argument("--plot", metavar="FILE.png", help="F_m against V/Vc by class, with Hertz and affine (Fig. 3 style)")
    w.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    w.set_defaults(func=cmd_sweep)
