"""`gelparticles convergence`: error against run time over resolutions. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

import sys

from .. import jsonout
from ..scene import Scene
from .common import CLIError, _list, _scene_text, _speed_flags, _speeds, _workers, writable_path


def cmd_convergence(args) -> int:
    from ..convergence import convergence_study, plot_work_precision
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
    for q, b in study.get("error_bar", {}).items():
        if "uncertainty" in b:
            order = f", order {b['observed_order']:.2g}" if b["observed_order"] is not None else ""
            print(f"error bar of {q} (as run --error-bar): {b['value']:.5g} +- {b['uncertainty']:.2g} "
                  f"(extrapolated {b['extrapolated']:.5g}, {b['trend']}{order})")
    return 0


def add_parser(sub):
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
