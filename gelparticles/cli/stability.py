"""`gelparticles stability`: the stiff and extreme cases. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

import os

from .. import jsonout
from .common import _workers


def cmd_stability(args) -> int:
    from ..stability import matrix, run_matrix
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


def add_parser(sub):
    sb = sub.add_parser("stability", help="stability matrix on stiff and extreme cases (coarsest resolution)")
    sb.add_argument("--resolution", type=int, help="override the resolution of every case (default 3)")
    sb.add_argument("--full", action="store_true", help="add the whole nu x E x V/Vc product")
    sb.add_argument("--step-bound", choices=["global", "measured"], default="global",
                    help="run.step_bound of every adaptive case (default global, the scene default)")
    sb.add_argument("--contact", choices=["barrier", "constraint"], default="constraint",
                    help="ground.contact of every case (default constraint, the scene default, which "
                         "leaves out the ground-stiffness rows)")
    sb.add_argument("--workers", type=_workers, help="parallel processes (default: CPU count)")
    sb.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    sb.set_defaults(func=cmd_stability)
