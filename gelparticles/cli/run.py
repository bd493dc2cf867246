"""`gelparticles run`: one impact: verdict, summary, H5MD file. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from .. import jsonout, signals
from ..scene import Scene
from ..errorbar import DEFAULT_LADDER
from ..result import UNTIL
from .common import (CLIError, _list, _load_scene, _replicas, _units_flag, _with_unit, _workers, check_scheduler,
                     scene_hash, writable_path)


def _run_file(scene: Scene, args) -> str:
    """The result file of ``run``: --out, else out/<name>.h5 (no overrides) or out/<name>-<hash>.h5.
    A file that holds a run of another scene is not overwritten without --overwrite."""
    if args.out:
        out = Path(args.out)
    elif args.set:
        out = Path("out") / f"{scene.name}-{scene_hash(scene)}.h5"
    else:
        out = Path("out") / f"{scene.name}.h5"
    writable_path(out, "--out")
    if out.exists() and not args.overwrite and not _same_scene(out, scene):
        raise CLIError(f"{out}: holds a run of another scene; give another --out, or --overwrite")
    return str(out)


def _same_scene(path: Path, scene: Scene) -> bool:
    """True if the result file at ``path`` was made from the same scene text with the same values
    (keys a newer schema added with their defaults do not count as a difference)."""
    from ..io import ResultFileError, read_result
    try:
        rf = read_result(path)
        stored = json.loads(rf.scene_json) if rf.scene_json else None
    except (ResultFileError, ValueError):
        return False
    if stored is None or rf.scene_text != scene.source_text:
        return False
    now = scene.identity_dict()

    def agree(a, b):
        if isinstance(a, dict) and isinstance(b, dict):
            return all(agree(a[k], b[k]) for k in a.keys() & b.keys())
        return a == b
    return agree(stored, now)


def cmd_error_bar(args, scene) -> int:
    """``run --error-bar``: the scene at each resolution of the ladder (in parallel, resumable, every
    file kept in a folder beside the main result), each quantity fitted against h
    (gelparticles.errorbar)."""
    from .. import sweep
    from ..sizing import check_size

    from ..errorbar import LadderError, check_ladder
    res = _list(args.resolution or DEFAULT_LADDER, int, "--resolution")
    if len(res) < 2 or any(r < 2 for r in res):
        raise CLIError(f"--resolution {args.resolution!r}: an error bar needs at least two resolutions >= 2")
    try:
        res = check_ladder(res)
    except LadderError as err:
        raise CLIError(f"--resolution {args.resolution or DEFAULT_LADDER}: {err}") from None
    k = args.replicas or 1
    if k > 1 and scene.lattice.points != "shells":
        raise CLIError(f"--replicas {k}: lattice.points = {scene.lattice.points!r} has no seed (only the shells' "
                       "rotations are drawn from lattice.seed)")
    seeds = [scene.lattice.seed + i for i in range(k)]
    for r in res:     # every rung and replica is checked before any runs
        for sd in seeds:
            check_size(scene.with_overrides([f"lattice.resolution={r}", f"lattice.seed={sd}"]))
    check_scheduler(args.scheduler)       # before the folder is claimed: a refusal leaves nothing behind
    main = Path(_run_file(scene, args))
    folder = main.with_name(main.stem + "_ladder")
    text = scene.source_text
    swept = ["resolution"] + (["seed"] if k > 1 else [])
    try:
        sweep.claim_folder(folder, text, args.set or [], swept, overwrite=args.overwrite)
    except sweep.SweepFolderError as err:
        raise CLIError(str(err)) from None
    extra = [o for o in (args.set or []) if not o.startswith(("impact.velocity", "lattice.resolution"))
             and not (k > 1 and o.startswith("lattice.seed"))]
    if not args.json:
        print(f"{scene.name}: {len(res) * k} runs: resolutions {', '.join(map(str, res))}"
              + (f" x {k} replicas at lattice.seed {seeds[0]}-{seeds[-1]}" if k > 1 else ""), flush=True)
    out = sweep.run_ladder(text, scene, res, folder, extra, workers=args.workers or 1, scheduler=args.scheduler,
                           replicas=k, until=args.until)
    main_q = "first_peak_force_nd" if args.until == "first-peak" else "peak_force_nd"
    bars, counts, fm = out["error_bar"], out["n_peaks_by_resolution"], out["error_bar"][main_q]
    rel, note = out["reliability"], out["reliability_note"]
    if args.json:
        print(jsonout.dumps(out))
        return 0
    print(f"{scene.name}: error bar from resolutions {', '.join(str(r) for r in res)} ({folder})")
    if "uncertainty" in fm:
        order = f", order {fm['observed_order']:.2g}" if fm["observed_order"] is not None else ""
        what = "first peak" if args.until == "first-peak" else "F_m"
        peaks = ("" if args.until == "first-peak" else "; peaks "
                 + ", ".join(f"{n if n is not None else 'mixed'} at {r}" for r, n in counts.items()))
        print(f"  verdict: {what} {fm['value']:.4g} +- {fm['uncertainty']:.2g} Fc (centred on resolution {max(res)}; "
              f"{fm['trend']}{order}, fit {fm['fit']}){peaks}; {rel}: {note}")
    else:
        print(f"  no verdict: {fm['error']}; {rel}: {note}")
    for q, b in bars.items():
        if "uncertainty" in b:
            drop = f", resolution {', '.join(map(str, b['dropped']))} dropped" if b.get("dropped") else ""
            print(f"  {q:22s} {b['value']:.5g} +- {b['uncertainty']:.2g}  (centred on the finest rung; extrapolated "
                  f"{b['extrapolated']:.5g}, {b['trend']}, fit {b['fit']}{drop})")
        else:
            print(f"  {q:22s} {b['error']}")
    return 0


def cmd_run(args) -> int:
    from ..sizing import check_size
    scene = _load_scene(args.scene, args.set)
    if args.until != "rebound" and scene.run.duration:
        raise CLIError(f"--until {args.until}: the scene sets run.duration = {scene.run.duration} s; give one of the two")
    if args.error_bar:
        return cmd_error_bar(args, scene)
    if args.resolution:
        raise CLIError("--resolution: only with --error-bar (a single run takes lattice.resolution)")
    if args.replicas:
        raise CLIError("--replicas: only with --error-bar (a single run takes lattice.seed)")
    if args.workers:
        raise CLIError(f"--workers {args.workers}: only with --error-bar (a single run takes run.threads)")
    if args.scheduler:
        raise CLIError(f"--scheduler {args.scheduler}: only with --error-bar (a single run runs here)")
    est = check_size(scene)          # refused here, before the solver is even loaded, if too large
    from ..build import WAVE_SPEED_WARN, build
    from ..result import SUMMARY_KEYS, absent_lines
    from ..runner import simulate
    r = scene.resolved()
    if r["velocity_over_wave_speed"] > WAVE_SPEED_WARN:
        print(f"gelparticles run: warning: V/c_d = {r['velocity_over_wave_speed']:.3g} > {WAVE_SPEED_WARN}: "
              "the impact compresses the gel's volume (shock), which nearly incompressible gels do not "
              "show; raise ball.poissons_ratio", file=sys.stderr)

    def say_estimate():
        if not args.json:
            print(f"{scene.name}: estimate before building: about {est['particles']:,} particles, "
                  f"{est['bonds']:,} bonds, {est['memory_mb']:.0f} MB", file=sys.stderr, flush=True)
    if args.build and not args.dry_run:
        raise CLIError("--build: only with --dry-run (a run always builds)")
    if args.dry_run:
        say_estimate()
        if args.build:
            sim = build(scene)
            d = sim.describe()
        else:
            # from the estimates alone, in a moment at every size the guards admit
            d = {"resolved": scene.resolved(), "resolution": scene.lattice.resolution,
                 "horizon": scene.lattice.horizon, "points": scene.lattice.points, "seed": scene.lattice.seed,
                 "dt": est["dt"], "estimated_steps": est["steps"],
                 "needs_build": "the bond weights, the shape tensors, the stable step of the spectrum, the terms "
                                "and the exact counts are checked by --dry-run --build"}
        d["estimate"] = est
        if args.json:
            print(jsonout.dumps(d))
        else:
            for k, v in d.items():
                if k == "resolved":
                    for kk, vv in v.items():
                        print(f"  {kk:26s} {_with_unit(kk, vv)}")
                elif k == "estimated_steps":
                    print(f"{k:28s} {v} (at the first step; the adaptive step shrinks as the ball stiffens)")
                elif k == "estimate":
                    print(f"{k:28s} " + ", ".join(f"{kk} {_with_unit(kk, vv)}" for kk, vv in v.items()))
                else:
                    print(f"{k:28s} {_with_unit(k, v)}")
        return 0

    out = _run_file(scene, args)
    if args.plot:
        writable_path(args.plot, "--plot")
    say_estimate()

    def started(sim):
        print(f"{scene.name}: {sim.model.count} particles, dt {sim.dt0:.3g} s; running "
              "(Ctrl-C stops and keeps what was computed)", file=sys.stderr, flush=True)

    res = simulate(scene, progress=not args.json and sys.stderr.isatty(), out=out,
                   on_start=None if args.json else started, until=args.until)
    summary = res.summary()
    summary["file"] = res.saved_to or out
    if res.save_error:
        print(f"gelparticles run: warning: {res.save_error}", file=sys.stderr)
    if args.plot:
        res.plot(args.plot, units=args.units)
        summary["plot"] = args.plot
    if args.json:
        print(jsonout.dumps(summary))
    else:
        print(f"{scene.name}: {summary['status']}" + (f" ({res.status_message})" if res.status_message else ""))
        # the verdict is the peak count: `classification`'s shoulder is not resolution-independent
        # (docs/reproducing.md), so it stays a label of the summary, not part of the verdict
        if res.status == "completed" and res.until == "first-peak":
            fp = summary["first_peak_force_nd"]
            print(f"  verdict: first peak " + (f"F/Fc {fp:.5g} at s = {summary['first_peak_time_nd']:.4g}" if fp is not None
                                               else "not final in the record")
                  + f" (--until first-peak); {summary['reliability']}: {summary['reliability_note']}")
        elif res.status == "completed":
            print(f"  verdict: {summary['n_peaks']} peak"
                  f"{'s' if summary['n_peaks'] != 1 else ''}, late hill {100 * summary['late_hill_prominence']:.1f} % "
                  f"of max F; {summary['reliability']}: {summary['reliability_note']}")
        else:
            # an incomplete record is not an impact: no peak count is offered as a verdict
            print(f"  no verdict: {res.stop_reason()}")
        absent = summary.get("absent") or {}
        for k in SUMMARY_KEYS[1:]:
            if k in ("reliability_note", "warnings", "checks_failed", "settings_note") or k in absent:   # verdict line, stderr, below
                continue
            v = summary.get(k)
            if isinstance(v, float):
                v = f"{v:.5g}"
            elif isinstance(v, list):
                v = "[" + ", ".join(f"{x:.4g}" if isinstance(x, float) else str(x) for x in v) + "]"
            print(f"  {k:26s} {v}")
        for line in absent_lines(summary):
            print(f"  {line}")
        if summary.get("contact_force"):     # with a force sensor: the contact force's own figures
            c = summary["contact_force"]
            print(f"  {'contact force (no sensor)':26s} F_m {c['peak_force_nd']:.5g}, {c['n_peaks']} peak"
                  f"{'s' if c['n_peaks'] != 1 else ''} at [" + ", ".join(f"{x:.4g}" for x in c["peak_times_nd"])
                  + f"], {c['classification']}")
        print(f"  result file                {out}")
        if args.plot:
            print(f"  plot                       {args.plot}")
    for w in summary["warnings"]:
        print(f"gelparticles run: warning: {w}", file=sys.stderr)
    if res.status == "interrupted":
        return signals.exit_status_of(res.status_message)      # 130 (SIGINT) or 143 (SIGTERM), as a shell says
    return 0 if res.status in ("completed", "ended_in_contact") else 1


def add_parser(sub):
    r = sub.add_parser("run", help="run a scene: F(t) of the bonded-particle ball")
    r.add_argument("scene", help="scene TOML file, or the start of a shipped scene's name (gelparticles scenes)")
    r.add_argument("--out", metavar="FILE.h5", help="result file (default out/<scene name>.h5; with --set "
                                                    "out/<scene name>-<8 hex of the scene>.h5)")
    r.add_argument("--overwrite", action="store_true", help="write over a result file of another scene")
    r.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene value (TOML value)")
    r.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    r.add_argument("--plot", metavar="FILE.png", help="F(t) with the Hertz and affine predictions")
    _units_flag(r)
    r.add_argument("--dry-run", action="store_true", help="check the scene and print the resolved parameters and the "
                                                          "estimated size, step and step count, without building")
    r.add_argument("--build", action="store_true", help="with --dry-run: build the scene too (bond weights, spectrum): "
                                                        "exact counts, time step and terms")
    r.add_argument("--error-bar", action="store_true",
                   help="run a resolution ladder and fit each quantity against h: value +- discretisation error")
    r.add_argument("--resolution", help=f"with --error-bar: the ladder, a comma list (default {DEFAULT_LADDER})")
    r.add_argument("--workers", type=_workers, help="with --error-bar: parallel processes (default 1)")
    r.add_argument("--scheduler", metavar="ADDRESS",
                   help="with --error-bar: run the ladder's runs on the Dask cluster at ADDRESS (optional extra 'dask')")
    r.add_argument("--until", choices=UNTIL, default="rebound",
                   help="stop once the answer is known: 'rebound' (the whole impact, the default) or 'first-peak' "
                        "(once the first peak is final: first_peak_force_nd; the whole-impact figures absent)")
    r.add_argument("--replicas", type=_replicas, metavar="K",
                   help="with --error-bar: run each rung at K lattice seeds (the scene's lattice.seed, +1, ...): "
                        "their spread, the lattice's seed-to-seed noise, enters the bar (default 1)")
    r.set_defaults(func=cmd_run)
