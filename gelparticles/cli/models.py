"""`gelparticles models`: Hertz and affine reduced models. Its parser (``add_parser``) and its handler."""
from __future__ import annotations


from .. import jsonout
from .common import CLIError, _load_scene, _speed_flags, _speeds, writable_path


def cmd_models(args) -> int:
    from ..plotting import plot_models
    from ..reduced import affine_impact, critical_state, hertz_impact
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


def add_parser(sub):
    m = sub.add_parser("models", help="Hertz and affine reduced models (nondimensional)")
    m.add_argument("scene", nargs="?", help="optional scene TOML (its V/Vc if no speed is given; its gel for m/s)")
    _speed_flags(m)
    m.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene value")
    m.add_argument("--plot", metavar="FILE.png", help="draw F(t) of both models")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.set_defaults(func=cmd_models)
