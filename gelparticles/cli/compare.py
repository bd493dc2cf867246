"""`gelparticles compare`: two runs on one clock. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

from typing import TYPE_CHECKING

from .. import jsonout
from .common import writable_path

if TYPE_CHECKING:
    from ..result import Result


def compare_results(a: Result, b: Result) -> dict:
    """Two runs on one clock (s = 0 where each undeformed sphere would touch): the relative L2 of B's
    smoothed F against A's, and their peaks side by side."""
    from .. import analysis
    sa, fa = a.smoothed_nd()
    sb, fb = b.smoothed_nd()
    sa, sb = sa - a.touch_time_nd, sb - b.touch_time_nd
    side = {}
    for key, r in (("a", a), ("b", b)):
        d = r.summary()
        side[key] = {k: d[k] for k in ("velocity_nd", "resolution", "points", "n_peaks", "peak_times_nd",
                                       "peak_forces_nd", "classification", "late_hill_prominence",
                                       "contact_time_nd", "restitution", "reliability")}
        side[key]["absent"] = d.get("absent", {})
    return {"l2_smoothed": analysis.relative_l2(sa, fa, sb, fb),
            "peak_force_ratio": float(fb.max() / fa.max()) if fa.max() > 0 else float("nan"),
            "smoothing_nd": [a.scene.smoothing_nd, b.scene.smoothing_nd], **side}


def cmd_compare(args) -> int:
    from ..plotting import plot_compare
    from ..result import Result, absent_lines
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
        head = f"  {key.upper()}: {args.a if key == 'a' else args.b}: V/Vc {r['velocity_nd']:.4g}, resolution {r['resolution']}, "
        if r["n_peaks"] is None:      # a run that did not complete: no peaks offered (absent, with the reason)
            print(head + "; ".join(absent_lines(r)))
            continue
        n = r["n_peaks"]
        print(head + f"{r['classification']}, {n} peak{'s' if n != 1 else ''} at s = {', '.join(f'{x:.3g}' for x in r['peak_times_nd'])} "
              f"(F/Fc {', '.join(f'{x:.4g}' for x in r['peak_forces_nd'])})")
    if args.plot:
        print(f"  plot {args.plot}")
    return 0


def add_parser(sub):
    cp = sub.add_parser("compare", help="two result files on one clock: L2 of the smoothed F, peaks, overlay")
    cp.add_argument("a", help="reference result file")
    cp.add_argument("b", help="result file compared with it")
    cp.add_argument("--plot", metavar="FILE.png", help="overlay of the raw and smoothed F(t)")
    cp.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    cp.set_defaults(func=cmd_compare)
