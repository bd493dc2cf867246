"""The ``gelparticles`` command line: parse, call the library, print.

Every subcommand that reports figures has ``--json`` (one JSON object on stdout). Bad input gives
one line on stderr and exit status 2.
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from . import __version__, analysis, jsonout, sweep
from .bench import profile_case, resolution_for, run_isolated, time_to_answer
from .build import WAVE_SPEED_WARN, build, check_size
from .convergence import convergence_study, plot_work_precision
from .figures import make_figures
from .io import ResultFileError, read_result
from .io.xdmf import write_xdmf
from .paper import EXPERIMENT_CROSSOVER_ND, EXPERIMENT_SECOND_PEAK_ND
from .plotting import plot_compare, plot_file, plot_models, plot_sweep
from .reduced import affine_impact, critical_state, hertz_impact
from .result import SUMMARY_KEYS, Result
from .runner import simulate
from .scene import Scene, SceneError, read_scene_text
from .shipped import resolve, scene_dir, shipped
from .stability import matrix, run_matrix

EXIT_USAGE = 2


class CLIError(Exception):
    """A one-line user error (exit status 2)."""


def _parse_velocities(text: str, flag: str = "--velocity-ratio") -> list[float]:
    """``a,b,c`` or ``start:stop:count`` (count geometrically spaced values)."""
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
            if not (math.isfinite(a) and math.isfinite(b) and a > 0 and b > 0 and 1 <= n <= 10000):
                raise ValueError
            return [float(x) for x in np.geomspace(a, b, n)]
        vals = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise CLIError(f"{flag} {text!r}: expected a comma list of values > 0, or start:stop:count with a count of 1 to 10000") from None
    if not vals or any(not (math.isfinite(v) and v > 0) for v in vals):
        raise CLIError(f"{flag} {text!r}: every value must be finite and > 0")
    return vals


UNIT_MPS = "m/s"


def _speeds(args, scene: Scene | None) -> list[float] | None:
    """V/Vc values from ``--velocity-ratio`` (V/Vc) or ``--velocity`` (m/s, each value with its unit:
    ``3.0m/s``, ``1m/s,2m/s`` or ``1m/s:4m/s:5``); None if neither is given. A bare number given to
    --velocity is refused, never read as V/Vc."""
    vr, vm = getattr(args, "velocity_ratio", None), getattr(args, "velocity", None)
    if vr and vm:
        raise CLIError("give --velocity-ratio (V/Vc) or --velocity (m/s), not both")
    if vr:
        return _parse_velocities(vr, "--velocity-ratio")
    if not vm:
        return None
    tokens = [t.strip() for t in re.split(r"[,:]", vm) if t.strip()]
    n_range = vm.count(":") == 2
    for k, t in enumerate(tokens):
        if n_range and k == 2:
            continue   # the count of start:stop:count
        if not t.endswith(UNIT_MPS):
            raise CLIError(f"--velocity {vm!r}: give each speed with its unit ({t}{UNIT_MPS}), or use "
                           "--velocity-ratio for V/Vc")
    if scene is None:
        raise CLIError(f"--velocity {vm!r}: converting m/s to V/Vc needs the gel: give a SCENE, or use --velocity-ratio")
    vc = scene.scales.velocity
    vals = _parse_velocities(vm.replace(UNIT_MPS, ""), "--velocity")
    return [v / vc for v in vals]


def _load_scene(path, overrides) -> Scene:
    return Scene.from_toml(resolve(path), overrides or [])


def _scene_text(arg) -> tuple[str, str]:
    """(text, path) of a scene argument: a file, or a shipped scene's name prefix."""
    path = resolve(arg)
    return read_scene_text(path), str(path)


# ---- models ---------------------------------------------------------------------------------
def cmd_models(args) -> int:
    scene = _load_scene(args.scene, args.set) if args.scene else None
    vels = _speeds(args, scene)
    if vels is None:
        if scene is None:
            raise CLIError("models: give --velocity-ratio V1,V2,... (V/Vc) or a SCENE")
        vels = [scene.velocity_nd]
    crit = critical_state()
    results = []
    for v in vels:
        h = hertz_impact(v)
        a = affine_impact(v)
        results.append({"velocity_nd": v, "hertz": h.summary(), "affine": a.summary()})
    out = {"results": results, "critical": {"alpha": crit.alpha, "velocity_nd": crit.velocity_nd}}
    if scene is not None:
        sc = scene.scales
        out["scene"] = {"name": scene.name, "Vc": sc.velocity, "Fc": sc.force, "tau_c": sc.time}
    if args.plot:
        writable_path(args.plot, "--plot")
        plot_models(vels, args.plot)
        out["plot"] = args.plot
    if args.json:
        print(jsonout.dumps(out))
        return 0
    print(f"critical state (affine): alpha* = {crit.alpha:.4f}, V*/Vc = {crit.velocity_nd:.4f}")
    print(f"{'V/Vc':>8} | {'Hertz F_m/Fc':>12} {'Y_m/R':>7} {'tau_m':>7} {'t_c':>7} {'ok':>3} | "
          f"{'affine F_m/Fc':>13} {'peaks':>5} {'t_c':>7} {'alpha_min':>9}")
    for r in results:
        h, a = r["hertz"], r["affine"]
        print(f"{r['velocity_nd']:8.4g} | {h['peak_force_nd']:12.4g} {h['max_indentation_nd']:7.3g} "
              f"{h['deformation_time_nd']:7.3g} {h['contact_time_nd']:7.3g} "
              f"{'yes' if h['valid'] else 'no':>3} | {a['peak_force_nd']:13.4g} {a['n_peaks']:5d} "
              f"{a['contact_time_nd']:7.3g} {a['alpha_min']:9.4g}")
    print("(nondimensional: F/(E R^2), lengths/R, times/tau_c; 'ok' = Y_m/R within Hertz's "
          "small-strain bound 0.2)")
    if args.plot:
        print(f"plot written to {args.plot}")
    return 0


# ---- scenes ---------------------------------------------------------------------------------
def cmd_scenes(args) -> int:
    rows = shipped()
    if args.json:
        print(jsonout.dumps({"scenes": rows}))
        return 0
    for r in rows:
        print(f"{r['name']:24s} {r['description']}")
    print(f"({scene_dir()}; `gelparticles run NAME` takes any unique start of a name)")
    return 0


# ---- run ------------------------------------------------------------------------------------
#: units of the dry run's quantities (nondimensional ones end in _nd or are ratios)
DRY_RUN_UNITS = {"radius": "m", "youngs_modulus": "Pa", "density": "kg/m^3", "shear_modulus": "Pa",
                 "lame_lambda": "Pa", "velocity": "m/s", "Vc": "m/s", "Fc": "N", "tau_c": "s", "mass": "kg",
                 "dilatational_wave_speed": "m/s", "shear_wave_speed": "m/s", "lattice_spacing": "m",
                 "smoothing_nd": "tau_c", "ground_stiffness_resolved": "E", "dt_silling_askari": "s", "dt": "s",
                 "dt_critical": "s", "dt_nd": "tau_c", "horizon": "h"}


def _with_unit(key: str, value) -> str:
    """A dry-run value to 4 significant digits with its unit."""
    if isinstance(value, float):
        text = f"{value:.4g}"
    elif isinstance(value, list):
        text = ", ".join(map(str, value))
    else:
        text = str(value)
    unit = DRY_RUN_UNITS.get(key)
    return f"{text} {unit}" if unit else text


def scene_hash(scene: Scene) -> str:
    """8 hex digits of the resolved scene (the file name of a run with overrides)."""
    return hashlib.sha256(json.dumps(scene.to_dict(), sort_keys=True).encode()).hexdigest()[:8]


def writable_path(path, what: str) -> str:
    """Check, before any work, that a file can be written at ``path`` (its folder made if missing,
    a probe file written and removed there); a CLIError naming the path and the reason if not.
    ``what`` names the option (``--out``, ``--plot``)."""
    p = Path(path)
    if p.is_dir():
        raise CLIError(f"{what} {path}: is a folder; give a file name")
    parent = p.parent if str(p.parent) else Path(".")
    for up in [parent, *parent.parents]:
        if up.exists():
            if not up.is_dir():
                raise CLIError(f"{what} {path}: {up} is a file, not a folder")
            break
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CLIError(f"{what} {path}: cannot make its folder {parent} ({err.strerror or err})") from None
    probe = parent / f".gelparticles-probe-{os.getpid()}"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise CLIError(f"{what} {path}: cannot write in {parent} ({err.strerror or err})") from None
    return str(p)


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
    try:
        rf = read_result(path)
        stored = json.loads(rf.scene_json) if rf.scene_json else None
    except (ResultFileError, ValueError):
        return False
    if stored is None or rf.scene_text != scene.source_text:
        return False
    now = scene.to_dict()

    def agree(a, b):
        if isinstance(a, dict) and isinstance(b, dict):
            return all(agree(a[k], b[k]) for k in a.keys() & b.keys())
        return a == b
    return agree(stored, now)



def cmd_run(args) -> int:
    scene = _load_scene(args.scene, args.set)
    r = scene.resolved()
    if r["velocity_over_wave_speed"] > WAVE_SPEED_WARN:
        print(f"gelparticles run: warning: V/c_d = {r['velocity_over_wave_speed']:.3g} > {WAVE_SPEED_WARN}: "
              "the impact compresses the gel's volume (shock), which nearly incompressible gels do not "
              "show; raise ball.poissons_ratio", file=sys.stderr)
    est = check_size(scene)          # refused here, before anything is built, if too large

    def say_estimate():
        if not args.json:
            print(f"{scene.name}: estimate before building: about {est['particles']:,} particles, "
                  f"{est['bonds']:,} bonds, {est['memory_mb']:.0f} MB", file=sys.stderr, flush=True)
    if args.dry_run:
        say_estimate()
        sim = build(scene)
        d = sim.describe()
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
                   on_start=None if args.json else started)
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
        if res.status == "completed":
            print(f"  verdict: {summary['n_peaks']} peak"
                  f"{'s' if summary['n_peaks'] != 1 else ''}, late hill {100 * summary['late_hill_prominence']:.1f} % "
                  f"of max F; {summary['reliability']}: {summary['reliability_note']}")
        else:
            # an incomplete record is not an impact: no peak count is offered as a verdict
            print(f"  no verdict: {res.stop_reason()}")
        for k in SUMMARY_KEYS[1:]:
            if k in ("reliability_note", "warnings"):     # in the verdict line and on stderr
                continue
            v = summary.get(k)
            if isinstance(v, float):
                v = f"{v:.5g}"
            elif isinstance(v, list):
                v = "[" + ", ".join(f"{x:.4g}" if isinstance(x, float) else str(x) for x in v) + "]"
            print(f"  {k:26s} {v}")
        print(f"  result file                {out}")
        if args.plot:
            print(f"  plot                       {args.plot}")
    for w in summary["warnings"]:
        print(f"gelparticles run: warning: {w}", file=sys.stderr)
    if res.status == "interrupted":
        return 130          # as a shell reports SIGINT (sweep does the same)
    return 0 if res.status in ("completed", "ended_in_contact") else 1


# ---- convergence ----------------------------------------------------------------------------
def _list(text, conv, key):
    if text is None:
        return [None]
    try:
        vals = [conv(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise CLIError(f"{key} {text!r}: expected a comma list") from None
    if not vals:
        raise CLIError(f"{key} {text!r}: empty list")
    return vals


def cmd_convergence(args) -> int:
    text, origin = _scene_text(args.scene)
    scene = Scene.from_toml_text(text, args.set or [], origin=origin)
    vels = _speeds(args, scene)
    if vels is not None:
        if len(vels) != 1:
            raise CLIError("convergence: give one impact speed")
        args.set = list(args.set or []) + ["impact.velocity=null", f"impact.velocity_ratio={vels[0]!r}"]
    res = _list(args.resolution, int, "--resolution")
    if any(r is None or r < 2 for r in res):
        raise CLIError(f"--resolution {args.resolution!r}: every resolution must be >= 2")
    if args.plot:
        writable_path(args.plot, "--plot")
    prog = None
    if not args.json:
        def prog(i, n):
            print(f"  run {i}/{n} done", file=sys.stderr, flush=True)
    study = convergence_study(text, res, _list(args.horizon, float, "--horizon"),
                              _list(args.material, str, "--material"), _list(args.safety, float, "--safety"),
                              args.set or [], workers=args.workers, progress=prog)
    if args.plot:
        plot_work_precision(study, args.plot)
        study["plot"] = args.plot
    if args.json:
        print(jsonout.dumps(study))
        return 0
    ref = study["reference"]
    print(f"{study['scene']}: V/Vc = {study['velocity_nd']:.4g}; reference: {ref['method']} "
          f"(resolution {ref['resolution']}, {ref['material']}, horizon {ref['horizon']:g})")
    print(f"{'material':>11} {'hor':>4} {'safety':>6} {'res':>4} {'particles':>9} {'steps':>6} {'wall[s]':>8} "
          f"{'F_m/Fc':>8} {'t_c':>6} {'err F_m':>8} {'err t_c':>8} {'err L2':>8}")
    for r in study["rows"]:
        print(f"{r['material']:>11} {r['horizon']:4.2g} {r['safety']:6.3g} {r['resolution']:4d} {r['particles']:9d} "
              f"{r['steps']:6d} {r['wall_time_s']:8.3g} {r['peak_force_nd']:8.4g} {r['contact_time_nd']:6.3g} "
              f"{r['peak_force_error']:8.2e} {r['contact_time_error']:8.2e} {r['force_l2_error']:8.2e}")
    for m in study["reduced_models"]:
        print(f"{m['model']:>11} {'':>4} {'':>6} {'':>4} {'':>9} {'':>6} {m['wall_time_s']:8.2g} {'':>8} {'':>6} "
              f"{m['peak_force_error']:8.2e} {m['contact_time_error']:8.2e} {m['force_l2_error']:8.2e}")
    print(f"observed order of the peak-force error: {study['observed_order']}")
    return 0


# ---- sweep ----------------------------------------------------------------------------------
SWEEP_HEADER = (f"{'V/Vc':>8} {'class':>8} {'peaks':>5} {'F_m/Fc':>8} {'t_c':>6} {'alpha_min':>9} "
                f"{'reliability':>11} {'status':>10} {'wall[s]':>7}")


def _sweep_line(r) -> str:
    """One printed sweep row (as each run finishes, or read back from summary.h5)."""
    def num(k, width, spec):
        v = r.get(k)
        return f"{float(v):{width}{spec}}" if isinstance(v, (int, float)) else f"{'-':>{width}}"
    reused = str(r.get("reused")) in ("True", "1", "true")
    n = r.get("n_peaks")
    return (f"{num('velocity_nd', 8, '.4g')} {str(r.get('classification')):>8} {int(n) if n is not None else '-':>5} "
            f"{num('peak_force_nd', 8, '.4g')} {num('contact_time_nd', 6, '.3g')} {num('alpha_min', 9, '.3g')} "
            f"{str(r.get('reliability')):>11} {str(r.get('status')):>10} "
            f"{'0' if reused else num('wall_time_s', 7, '.3g'):>7}" + ("  (reused)" if reused else ""))


def cmd_sweep(args) -> int:
    text, origin = _scene_text(args.scene)
    scene = Scene.from_toml_text(text, args.set or [], origin=origin)
    vels = _speeds(args, scene) or [scene.velocity_nd]
    res = _list(args.resolution, int, "--resolution")
    nus = _list(args.nu, float, "--nu")
    gels = _list(args.gel, str, "--gel")
    # validate every swept value before running anything
    for r, n, g in [(r, n, g) for r in res for n in nus for g in gels]:
        Scene.from_toml_text(text, (args.set or []) + sweep.point_overrides(
            {"velocity_nd": vels[0], "resolution": r, "nu": n, "gel": g}), origin=origin)
    out_dir = Path(args.out or Path("out") / f"sweep_{scene.name}")
    if out_dir.exists() and not out_dir.is_dir():
        raise CLIError(f"--out {out_dir}: is a file, not a folder")
    try:
        swept = [k for k, v in (("resolution", args.resolution), ("nu", args.nu), ("gel", args.gel)) if v]
        sweep.claim_folder(out_dir, text, args.set or [], swept, overwrite=args.overwrite)
    except sweep.SweepFolderError as err:
        raise CLIError(str(err)) from None
    except OSError as err:
        raise CLIError(f"--out {out_dir}: cannot write there ({err.strerror or err})") from None
    workers = args.workers or (os.cpu_count() or 1)
    progress = not args.json and sys.stderr.isatty()
    if not args.json:
        print(SWEEP_HEADER, flush=True)
    on_row = None if args.json else (lambda r: print(_sweep_line(r), flush=True))
    if args.find_critical:
        if len(res) > 1 or len(nus) > 1 or len(gels) > 1:
            raise CLIError("--find-critical sweeps velocity only: give one --resolution/--nu/--gel")
        crit = sweep.find_critical(text, vels, out_dir, scene.name, args.set or [], workers, args.scheduler,
                                   refine=args.refine, progress=progress,
                                   base_point={"resolution": res[0], "nu": nus[0], "gel": gels[0]}, on_row=on_row)
        rows = crit["runs"]
        out = dict(crit)
    else:
        rows = sweep.execute(text, sweep.grid(vels, res, nus, gels), out_dir, scene.name, args.set or [],
                             workers, args.scheduler, progress, on_row)
        out = {"runs": rows}
    sweep.write_summary(rows, out_dir)
    if args.plot:
        writable_path(args.plot, "--plot")
        plot_sweep(rows, args.plot, f"{scene.name}: F_m against V/Vc")
    c = critical_state()
    out.update({"out": str(out_dir), "affine_critical_velocity_nd": c.velocity_nd,
                "experimental_crossover_nd": list(EXPERIMENT_CROSSOVER_ND),
                "experimental_second_peak_nd": EXPERIMENT_SECOND_PEAK_ND})
    if args.json:
        print(jsonout.dumps(out))
        return 0
    if args.find_critical:
        cv = out["critical_velocity_nd"]
        print("critical V*/Vc (simulation): " + (f"{cv:.4g} +- {out['critical_velocity_uncertainty_nd']:.2g}"
                                                if cv else "not bracketed"))
        lo, hi = EXPERIMENT_CROSSOVER_ND
        print(f"  affine model: {c.velocity_nd:.3f}; experiment: shoulder {lo}-{hi}, second peak "
              f"{EXPERIMENT_SECOND_PEAK_ND}; "
              f"first shoulder in the simulation: {out['shoulder_velocity_nd']}")
    print(f"summary: {out_dir / 'summary.csv'}, {out_dir / 'summary.h5'}" + (f"; plot {args.plot}" if args.plot else ""))
    return 0


# ---- plot / export --------------------------------------------------------------------------
def cmd_plot(args) -> int:
    if sweep.is_summary(args.file):
        out = writable_path(args.out or str(Path(args.file).with_suffix(".png")), "--out")
        plot_sweep(sweep.read_summary(args.file), out, f"{args.file}: F_m against V/Vc")
        print(jsonout.dumps({"plot": out}) if args.json else f"plot written to {out}")
        return 0
    res = Result.load(args.file)
    out = writable_path(args.out or str(Path(args.file).with_suffix(".png")), "--out")
    times = _list(args.times, float, "--times") if args.times else None
    try:
        plot_file(res, out, snapshots=args.snapshots or bool(times), times=times, units=args.units)
    except ValueError as err:
        raise CLIError(str(err)) from None
    print(jsonout.dumps({"plot": out}) if args.json else f"plot written to {out}")
    return 0


#: columns of ``export --csv``: step, time [s] from first contact, F [N], s = t / tau_c,
#: F / Fc, and the smoothed F / Fc of the peak rule (interpolated onto the step times)
CSV_COLUMNS = ("step", "time_s", "force_N", "time_nd", "force_nd", "force_smoothed_nd")


def cmd_export(args) -> int:
    read_result(args.file)  # clear error for foreign/truncated files
    if args.xdmf == args.csv:
        raise CLIError("export: choose one format, --xdmf or --csv")
    if args.csv:
        res = Result.load(args.file)
        path = Path(args.out or Path(args.file).with_suffix(".csv"))
        path.parent.mkdir(parents=True, exist_ok=True)
        s_sm, f_sm = res.smoothed_nd()
        f_on_steps = np.interp(res.s, s_sm, f_sm)
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(CSV_COLUMNS)
            for row in zip(res.steps, res.t, res.force, res.s, res.force_nd, f_on_steps):
                w.writerow([int(row[0])] + [f"{x:.9g}" for x in row[1:]])
        print(jsonout.dumps({"csv": str(path), "columns": list(CSV_COLUMNS), "rows": int(len(res.t))}) if args.json
              else f"CSV written to {path} ({len(res.t)} rows: {', '.join(CSV_COLUMNS)})")
        return 0
    try:
        path = write_xdmf(args.file, args.out)
    except ValueError as err:
        raise CLIError(str(err)) from None
    print(jsonout.dumps({"xdmf": str(path)}) if args.json else f"XDMF written to {path}")
    return 0


# ---- compare --------------------------------------------------------------------------------
def compare_results(a: Result, b: Result) -> dict:
    """Two runs on one clock (s = 0 where each undeformed sphere would touch): the relative L2 of B's
    smoothed F against A's, and their peaks side by side."""
    sa, fa = a.smoothed_nd()
    sb, fb = b.smoothed_nd()
    sa, sb = sa - a.touch_time_nd, sb - b.touch_time_nd
    side = {}
    for key, r in (("a", a), ("b", b)):
        d = r.summary()
        side[key] = {k: d[k] for k in ("velocity_nd", "resolution", "points", "n_peaks", "peak_times_nd",
                                       "peak_forces_nd", "classification", "late_hill_prominence",
                                       "contact_time_nd", "restitution", "reliability")}
    return {"l2_smoothed": analysis.relative_l2(sa, fa, sb, fb),
            "peak_force_ratio": float(fb.max() / fa.max()) if fa.max() > 0 else float("nan"),
            "smoothing_nd": [a.scene.smoothing_nd, b.scene.smoothing_nd], **side}


def cmd_compare(args) -> int:
    a, b = Result.load(args.a), Result.load(args.b)
    out = {"file_a": args.a, "file_b": args.b, **compare_results(a, b)}
    if args.plot:
        writable_path(args.plot, "--plot")
        plot_compare(a, b, args.plot)
        out["plot"] = args.plot
    if args.json:
        print(jsonout.dumps(out))
        return 0
    print(f"B against A: relative L2 of the smoothed F(t) {out['l2_smoothed']:.4f}, F_m ratio {out['peak_force_ratio']:.4f}")
    for key in ("a", "b"):
        r = out[key]
        print(f"  {key.upper()}: {args.a if key == 'a' else args.b}: V/Vc {r['velocity_nd']:.4g}, resolution {r['resolution']}, "
              f"{r['classification']}, {r['n_peaks']} peaks at s = {', '.join(f'{x:.3g}' for x in r['peak_times_nd'])} "
              f"(F/Fc {', '.join(f'{x:.4g}' for x in r['peak_forces_nd'])})")
    if args.plot:
        print(f"  plot {args.plot}")
    return 0


# ---- figures --------------------------------------------------------------------------------
def cmd_figures(args) -> int:
    scenes = Path(args.scenes) if args.scenes else scene_dir()
    if not (scenes / "fig2c_A10B4_3.0ms.toml").exists():
        raise CLIError(f"--scenes {args.scenes!r}: the shipped Fig. 2 scenes are not there")
    extra = list(args.set or [])
    base = Scene.from_toml(scenes / "fig2c_A10B4_3.0ms.toml", extra)   # a bad --set fails here, in one line
    vels = _speeds(args, base) or _parse_velocities(FIG3_VELOCITIES)
    rep = make_figures(scenes, Path(args.out), args.resolution, vels, args.workers or (os.cpu_count() or 1),
                       progress=not args.json and sys.stderr.isatty(), extra=extra, units=args.units)
    if args.json:
        print(jsonout.dumps(rep))
    else:
        print(f"figures written to {args.out}: fig2.png fig3.png fig5.png energy.png figures.json")
    return 0


# ---- stability ------------------------------------------------------------------------------
def cmd_stability(args) -> int:
    cases = matrix(full=args.full, step_bound=args.step_bound, contact=args.contact)
    if args.resolution:
        for c in cases:
            c["resolution"] = args.resolution
    rows = run_matrix(cases, workers=args.workers or (os.cpu_count() or 1))
    if args.json:
        print(jsonout.dumps({"rows": rows}))
        return 0
    def ground(r):   # the barrier's stiffness, or "constr." for the constraint ground
        return "constr." if r.get("contact") == "constraint" else str(r["ground_stiffness"])
    print(f"{'nu':>6} {'E[Pa]':>8} {'V/Vc':>5} {'res':>3} {'safety':>6} {'adapt':>5} {'ground':>6} {'status':>13} "
          f"{'E err':>8} {'pen/R':>8} {'min J':>7} {'steps':>6} {'V/c_d':>6}  message")
    for r in rows:
        print(f"{r['nu']:6.4g} {r['youngs_modulus']:8.0e} {r['velocity_nd']:5.3g} {r['resolution']:3d} {r['safety']:6.2g} "
              f"{str(r['adaptive']):>5} {ground(r):>6} {r['status']:>13} {r['energy_error']:8.2e} "
              f"{r['max_penetration_nd']:8.2e} {r['min_J']:7.3f} {r['steps']:6d} {r['velocity_over_wave_speed']:6.3f}  "
              f"{r['message'][:70]}")
    return 0


# ---- bench ----------------------------------------------------------------------------------
def cmd_bench(args) -> int:
    if args.workers is not None and args.workers < 1:
        raise CLIError(f"--workers {args.workers}: must be >= 1")
    if args.time_to_answer:
        out = time_to_answer(args.workers, converged=not args.skip_converged)
        if args.json:
            print(jsonout.dumps(out))
            return 0
        conv = out["converged_force_wall_s"]
        print(f"(a) one converged run, V/Vc = 1.5, resolution {out['resolution']}: "
              + (f"{conv:.1f} s" if conv is not None else "skipped"))
        cv = out["critical_velocity_nd"]
        print(f"(b) V*/Vc by bisection at resolution {out['critical_velocity_resolution']} ({out['critical_velocity_runs']} "
              f"runs, {out['workers']} workers): {out['critical_velocity_wall_s']:.1f} s -> "
              + (f"{cv:.3f} +- {out['critical_velocity_uncertainty_nd']:.3f}" if cv else "not bracketed"))
        return 0
    if args.profile:
        res = resolution_for(args.particles or 30000)
        p = profile_case(res, repeats=args.repeats, bond_loop=args.bond_loop)
        if args.json:
            print(jsonout.dumps(p))
            return 0
        print(f"{p['particles']} particles, {p['bonds']} bonds, bond loop {p['bond_loop']}: step {p['step_ms']:.3f} ms")
        print(f"{'piece':36s} {'ms/call':>9} {'calls/step':>10} {'ms/step':>9} {'share':>6}")
        for r in p["pieces"]:
            print(f"{r['piece']:36s} {r['ms_per_call']:9.3f} {r['calls_per_step']:10.3g} {r['ms_per_step']:9.3f} "
                  f"{100 * r['share']:5.1f}%")
        print(f"{'outside the pieces (launches, Python)':36s} {'':>9} {'':>10} {'':>9} {100 * p['outside_share']:5.1f}%")
        return 0
    sizes = [args.particles] if args.particles else [4000, 30000, 250000]
    cases = []
    for n in sizes:
        res = resolution_for(n)
        steps = max(3, int(4e6 / max(n, 1)) // 10) if n > 0 else 10
        c = run_isolated(res, repeats=args.repeats, steps=min(steps, 50), precision=args.precision, device=args.device,
                         bond_loop=args.bond_loop)
        cases.append(c)
        if not args.json:
            print(f"{c['particles']:>8} particles {c['bonds']:>9} bonds: force {c['force_particle_steps_per_s']:.3g} "
                  f"particle-steps/s ({c['force_bond_visits_per_s']:.3g} bond-visits/s), step "
                  f"{c['step_particle_steps_per_s']:.3g} particle-steps/s, peak {c['peak_memory_mb']:.0f} MB", flush=True)
    out = {"cases": cases}
    if args.vs_lammps:
        from .lammps_bench import compare

        out["lammps"] = compare(cases, quiet=args.json)
    if args.json:
        print(jsonout.dumps(out))
    return 0


# ---- info -----------------------------------------------------------------------------------
def cmd_info(args) -> int:
    if sweep.is_summary(args.file):
        rows = sweep.read_summary(args.file)
        if args.json:
            print(jsonout.dumps({"file": args.file, "kind": "sweep summary", "runs": rows}))
            return 0
        print(f"{args.file}: gelparticles sweep summary, {len(rows)} runs")
        print(SWEEP_HEADER)
        for r in sorted(rows, key=lambda r: r["velocity_nd"]):
            print(_sweep_line(r))
        return 0
    res = read_result(args.file)
    out = {"file": str(res.path), "format": res.format, "status": res.status,
           "status_message": res.status_message,
           "observables": {k: {"samples": int(len(v["time"])), "unit": v["unit"]}
                           for k, v in res.observables.items()},
           "parameters": res.parameters, "summary": res.summary}
    if args.json:
        print(jsonout.dumps(out))
        return 0
    print(f"{res.path}: gelparticles result, format {res.format}, status {res.status}"
          + (f" ({res.status_message})" if res.status_message else ""))
    p = res.parameters
    for k in ("gel", "radius", "youngs_modulus", "density", "poissons_ratio", "velocity",
              "velocity_nd", "resolution", "material", "particles", "bonds"):
        if k in p and p[k] != "":
            print(f"  {k:24s} {p[k]}")
    for k, v in out["observables"].items():
        print(f"  observable {k:18s} {v['samples']} samples [{v['unit']}]")
    if res.summary:
        print("  summary:")
        for k, v in res.summary.items():
            print(f"    {k:26s} {v}")
    return 0


FIG3_VELOCITIES = "0.05:3.0:16"


def _speed_flags(p, what: str = ""):
    p.add_argument("--velocity-ratio", metavar="V/Vc", help="impact speeds as V/Vc: a,b,c or start:stop:count "
                                                           "(geometric)" + what)
    p.add_argument("--velocity", metavar="SPEED", help="impact speeds in m/s, each with its unit: 3.0m/s, "
                                                       "1m/s,2m/s or 1m/s:4m/s:5 (converted with the scene's Vc)")


def _units_flag(p):
    p.add_argument("--units", choices=["nd", "si"], default="nd",
                   help="plot units: nd (t/tau_c, F/(E R^2), the default) or si (ms, N)")


def _workers(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number of processes >= 1") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n}: must be >= 1")
    return n


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="gelparticles",
        description="Very soft gel balls hitting a rigid floor: a bonded-particle (peridynamic) simulation "
                    "of the ground reaction F(t), with the Hertz and affine reduced models of \"Double-peaked "
                    "impact force of very soft gel balls\".",
        epilog="Start with `gelparticles scenes` and `gelparticles run fig2c`. Every command takes --help; the "
               "documentation is the docs/ folder of the source tree (not installed with the package; "
               "scene keys: docs/scene-keys.md, also printed by `python -m gelparticles.scene`).")
    p.add_argument("--version", action="version", version=f"gelparticles {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    m = sub.add_parser("models", help="Hertz and affine reduced models (nondimensional)")
    m.add_argument("scene", nargs="?", help="optional scene TOML (its V/Vc if no speed is given; its gel for m/s)")
    _speed_flags(m)
    m.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene value")
    m.add_argument("--plot", metavar="FILE.png", help="draw F(t) of both models")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.set_defaults(func=cmd_models)

    sc = sub.add_parser("scenes", help="list the shipped scenes (name, file, description)")
    sc.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    sc.set_defaults(func=cmd_scenes)

    r = sub.add_parser("run", help="run a scene: F(t) of the bonded-particle ball")
    r.add_argument("scene", help="scene TOML file, or the start of a shipped scene's name (gelparticles scenes)")
    r.add_argument("--out", metavar="FILE.h5", help="result file (default out/<scene name>.h5; with --set "
                                                    "out/<scene name>-<8 hex of the scene>.h5)")
    r.add_argument("--overwrite", action="store_true", help="write over a result file of another scene")
    r.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene value (TOML value)")
    r.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    r.add_argument("--plot", metavar="FILE.png", help="F(t) with the Hertz and affine predictions")
    _units_flag(r)
    r.add_argument("--dry-run", action="store_true", help="build only: parameters, counts, time step, terms")
    r.set_defaults(func=cmd_run)

    c = sub.add_parser("convergence", help="error against run time over resolutions (work-precision)")
    c.add_argument("scene", help="scene TOML file, or the start of a shipped scene's name")
    c.add_argument("--resolution", required=True, help="comma list, e.g. 4,6,8,12,16")
    c.add_argument("--horizon", help="comma list of horizons (in h)")
    c.add_argument("--material", help="comma list: neo-hookean,spring")
    c.add_argument("--safety", help="comma list of time-step safety factors")
    c.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene value (TOML value)")
    _speed_flags(c, " (one value; default: the scene's)")
    c.add_argument("--workers", type=_workers, default=1, help="parallel processes (default 1: clean timings)")
    c.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    c.add_argument("--plot", metavar="FILE.png", help="log-log error against wall time")
    c.set_defaults(func=cmd_convergence)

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
    w.add_argument("--find-critical", action="store_true", help="bisect the single/double-peak boundary")
    w.add_argument("--refine", type=int, default=4, help="bisection rounds for --find-critical (default 4)")
    w.add_argument("--plot", metavar="FILE.png", help="F_m against V/Vc by class, with Hertz and affine (Fig. 3 style)")
    w.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    w.set_defaults(func=cmd_sweep)

    pl = sub.add_parser("plot", help="draw a result file: F(t), energies, alpha(t); --snapshots side views")
    pl.add_argument("file", help="a result file (.h5) or a sweep's summary.h5")
    pl.add_argument("--out", metavar="FILE.png", help="default: FILE with .png")
    pl.add_argument("--snapshots", action="store_true", help="side views at contact, max deformation, take-off")
    pl.add_argument("--times", help="snapshot times in tau_c (comma list), implies --snapshots")
    _units_flag(pl)
    pl.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    pl.set_defaults(func=cmd_plot)

    ex = sub.add_parser("export", help="write sidecars for an existing result file")
    ex.add_argument("file", help="a result file (.h5)")
    ex.add_argument("--xdmf", action="store_true", help="XDMF sidecar for ParaView (needs a trajectory)")
    ex.add_argument("--csv", action="store_true", help="F(t) as CSV: " + ", ".join(CSV_COLUMNS))
    ex.add_argument("--out", help="output path (default FILE.xdmf or FILE.csv)")
    ex.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    ex.set_defaults(func=cmd_export)

    cp = sub.add_parser("compare", help="two result files on one clock: L2 of the smoothed F, peaks, overlay")
    cp.add_argument("a", help="reference result file")
    cp.add_argument("b", help="result file compared with it")
    cp.add_argument("--plot", metavar="FILE.png", help="overlay of the raw and smoothed F(t)")
    cp.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    cp.set_defaults(func=cmd_compare)

    fg = sub.add_parser("figures", help="the paper's Fig. 2, 3, 5 and the energy exchange from simulations")
    fg.add_argument("--resolution", type=int, default=10, help="lattice resolution of every run (default 10)")
    _speed_flags(fg, f" of the Fig. 3 sweep (default V/Vc {FIG3_VELOCITIES})")
    fg.add_argument("--scenes", help="folder with the Fig. 2 scenes (default: the shipped scenes)")
    _units_flag(fg)
    fg.add_argument("--out", default="out/figures", help="output folder")
    fg.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene key in every run")
    fg.add_argument("--workers", type=_workers, help="parallel processes (default: CPU count)")
    fg.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    fg.set_defaults(func=cmd_figures)

    sb = sub.add_parser("stability", help="stability matrix on stiff and extreme cases (coarsest resolution)")
    sb.add_argument("--resolution", type=int, help="override the resolution of every case (default 3)")
    sb.add_argument("--full", action="store_true", help="add the whole nu x E x V/Vc product")
    sb.add_argument("--step-bound", choices=["global", "measured"], default="global",
                    help="run.step_bound of every case (default global)")
    sb.add_argument("--contact", choices=["barrier", "constraint"], default="barrier",
                    help="ground.contact of every case (default barrier; constraint leaves out the "
                         "ground-stiffness rows)")
    sb.add_argument("--workers", type=_workers, help="parallel processes (default: CPU count)")
    sb.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    sb.set_defaults(func=cmd_stability)

    bn = sub.add_parser("bench", help="particle-steps and bond-visits per second, peak memory")
    bn.add_argument("--particles", type=int, help="one size (default: about 4000, 30000 and 250000)")
    bn.add_argument("--repeats", type=int, default=5, help="timed repeats (min and median reported)")
    bn.add_argument("--precision", choices=["float32", "float64"], default="float32", help="kernel precision")
    bn.add_argument("--device", default="cpu", help="warp device: cpu or cuda[:N]")
    bn.add_argument("--vs-lammps", action="store_true", help="compare with LAMMPS peri/lps on the same lattice")
    bn.add_argument("--bond-loop", choices=["auto", "pairs", "gather"], default="auto",
                    help="bond loop of the neo-hookean force (run.bond_loop)")
    bn.add_argument("--profile", action="store_true",
                    help="time each piece of a step (about --particles, default 30000) and the share outside them")
    bn.add_argument("--time-to-answer", action="store_true",
                    help="wall time of (a) one converged run at V/Vc = 1.5 and (b) the V*/Vc bisection")
    bn.add_argument("--skip-converged", action="store_true", help="with --time-to-answer: time (b) only")
    bn.add_argument("--workers", type=_workers, help="with --time-to-answer: processes (default: every core)")
    bn.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    bn.set_defaults(func=cmd_bench)

    i = sub.add_parser("info", help="summarise a result file")
    i.add_argument("file", help="a result file (.h5) or a sweep's summary.h5")
    i.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    i.set_defaults(func=cmd_info)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)

    try:
        return int(args.func(args) or 0)
    except (SceneError, CLIError, ResultFileError) as err:
        print(f"gelparticles {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"gelparticles {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `gelparticles info F.h5 | head`: stop quietly

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
