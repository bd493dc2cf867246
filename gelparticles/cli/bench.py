"""`gelparticles bench`: speed. Its parser (``add_parser``) and its handler."""
from __future__ import annotations


from .. import jsonout
from .common import CLIError, _list, _workers


def _thread_counts(text: str | None, default: list[int]) -> list[int]:
    """--threads N[,M...]: each a count of CPU threads between 1 and the cores this process may use."""
    from ..threads import available_cores
    if text is None:
        return default
    cores = len(available_cores())
    try:
        counts = [int(v) for v in text.split(",")]
    except ValueError:
        raise CLIError(f"--threads {text!r}: a comma-separated list of thread counts") from None
    bad = [n for n in counts if not 1 <= n <= cores]
    if bad:
        raise CLIError(f"--threads {text}: {bad[0]} is not between 1 and the {cores} cores this process may use")
    return counts


def cmd_bench(args) -> int:
    from ..bench import impact_case, profile_case, resolution_for, run_isolated, time_to_answer
    from ..threads import available_cores
    if args.workers is not None and args.workers < 1:
        raise CLIError(f"--workers {args.workers}: must be >= 1")
    cores = len(available_cores())
    if args.impact:
        counts = _thread_counts(args.threads, sorted({1, cores}))
        res = _list(args.resolution or "8,12,16", int, "--resolution")
        rows = []
        for r in res:
            for n in counts:
                row = impact_case(r, threads=n, repeats=args.repeats or 2)
                rows.append(row)
                if not args.json:
                    print(f"resolution {r:>3} ({row['particles']:>7} particles, {row['steps']:>6} steps), {n} thread"
                          f"{'s' if n > 1 else ' '}: {row['particle_steps_per_s']:.3g} particle-steps/s stepping, "
                          f"run {row['wall_s']:.1f} s (build {row['build_s']:.2f} s)", flush=True)
        out = {"impact": rows, "cores": cores}
        if args.vs_lammps:
            from ..lammps_bench import compare
            # LAMMPS's bare peri/lps step on each impact's own shell points (one thread)
            out["lammps"] = compare([r for r in rows if r["threads"] == min(counts)], quiet=args.json,
                                    repeats=max(3, args.repeats or 2))
        if args.json:
            print(jsonout.dumps(out))
        return 0
    threads = _thread_counts(args.threads, [1])
    args.repeats = args.repeats or 5
    if args.time_to_answer:
        out = time_to_answer(args.workers, error_bar=not args.skip_converged, ladder=args.ladder, rule=args.rule,
                             until=args.until)
        if args.json:
            print(jsonout.dumps(out))
            return 0
        rungs = ", ".join(str(r) for r in out["ladder"])
        if out["error_bar_wall_s"] is not None:
            u = out["peak_force_uncertainty_nd"]
            print(f"(a) run --error-bar, V/Vc = 1.5, resolutions {rungs}: {out['error_bar_wall_s']:.1f} s -> F_m "
                  + (f"{out['peak_force_nd']:.4g} +- {u:.2g} Fc ({100 * out['peak_force_uncertainty_fraction']:.1f} %)"
                     if u is not None else "no bar"))
        else:
            print("(a) run --error-bar: skipped")
        cv = out["critical_velocity_nd"]
        print(f"(b) sweep --find-critical --error-bar --rule {args.rule}, resolutions {rungs} "
              f"({out['critical_velocity_runs']} runs, "
              f"{out['workers']} workers): {out['critical_velocity_wall_s']:.1f} s -> "
              + (f"V*/Vc {cv:.3f} +- {out['critical_velocity_uncertainty_nd']:.3f}" if cv
                 else f"not bracketed at resolution {out['critical_velocity_open_at']}"))
        return 0
    if args.profile:
        res = resolution_for(_list(args.particles, int, "--particles")[0] if args.particles else 30000)
        p = profile_case(res, repeats=args.repeats, bond_loop=args.bond_loop, threads=threads[0])
        if args.json:
            print(jsonout.dumps(p))
            return 0
        print(f"{p['particles']} particles, {p['bonds']} bonds, bond loop {p['bond_loop']}, {p['threads']} thread(s): "
              f"step {p['step_ms']:.3f} ms")
        print(f"{'piece':36s} {'ms/call':>9} {'calls/step':>10} {'ms/step':>9} {'share':>6}")
        for r in p["pieces"]:
            print(f"{r['piece']:36s} {r['ms_per_call']:9.3f} {r['calls_per_step']:10.3g} {r['ms_per_step']:9.3f} "
                  f"{100 * r['share']:5.1f}%")
        print(f"{'outside the pieces (launches, Python)':36s} {'':>9} {'':>10} {'':>9} {100 * p['outside_share']:5.1f}%")
        return 0
    sizes = _list(args.particles, int, "--particles") if args.particles else [4000, 30000, 250000]
    cases = []
    for n, nt in [(n, nt) for n in sizes for nt in threads]:
        res = resolution_for(n)
        steps = max(3, int(4e6 / max(n, 1)) // 10) if n > 0 else 10
        c = run_isolated(res, repeats=args.repeats, steps=min(steps, 50), precision=args.precision, device=args.device,
                         bond_loop=args.bond_loop, threads=nt, points=args.points)
        cases.append(c)
        if not args.json:
            print(f"{c['particles']:>8} particles {c['bonds']:>9} bonds, {nt} thread(s): force {c['force_particle_steps_per_s']:.3g} "
                  f"particle-steps/s ({c['force_bond_visits_per_s']:.3g} bond-visits/s), step "
                  f"{c['step_particle_steps_per_s']:.3g} particle-steps/s, peak {c['peak_memory_mb']:.0f} MB", flush=True)
    out = {"cases": cases}
    if args.vs_lammps:
        from ..lammps_bench import compare

        out["lammps"] = compare(cases, quiet=args.json, repeats=max(3, args.repeats))
    if args.json:
        print(jsonout.dumps(out))
    return 0


def add_parser(sub):
    bn = sub.add_parser("bench", help="particle-steps and bond-visits per second, peak memory")
    bn.add_argument("--particles", metavar="N[,M...]",
                    help="the sizes, about N particles each (default: about 4000, 30000 and 250000)")
    bn.add_argument("--repeats", type=int, help="timed repeats (min and median reported; default 5, with --impact 2)")
    bn.add_argument("--precision", choices=["float32", "float64"], default="float32", help="kernel precision")
    bn.add_argument("--device", default="cpu", help="warp device: cpu or cuda[:N]")
    bn.add_argument("--vs-lammps", action="store_true",
                    help="compare with LAMMPS peri/lps on the same points (with --impact: each impact's shell points)")
    bn.add_argument("--points", choices=["cubic", "shells"], default="cubic",
                    help="the bare-step cases' points (lattice.points; default cubic)")
    bn.add_argument("--bond-loop", choices=["auto", "pairs", "gather"], default="auto",
                    help="bond loop of the neo-hookean force (run.bond_loop)")
    bn.add_argument("--profile", action="store_true",
                    help="time each piece of a step (about --particles, default 30000) and the share outside them")
    bn.add_argument("--time-to-answer", action="store_true",
                    help="wall time of (a) one converged run at V/Vc = 1.5 and (b) the V*/Vc bisection")
    bn.add_argument("--skip-converged", action="store_true",
                    help="with --time-to-answer: time (b), the V* ladder, only")
    bn.add_argument("--rule", choices=["peaks", "late-hill"], default="late-hill",
                    help="with --time-to-answer: the rule of (b) (default late-hill)")
    bn.add_argument("--ladder", metavar="R1,R2,...",
                    help="with --time-to-answer: the resolution ladder (default that of run --error-bar)")
    bn.add_argument("--workers", type=_workers, help="with --time-to-answer: processes (default: every core)")
    bn.add_argument("--threads", metavar="N[,M...]",
                    help="run.threads of each case (default 1: one core; with --impact 1 and every core)")
    bn.add_argument("--impact", action="store_true",
                    help="whole default impacts (the Fig. 2(c) scene at V/Vc = 1.0, shells, contact, observables, "
                         "guards, the adaptive step) at --resolution, on each --threads count")
    bn.add_argument("--resolution", metavar="R1,R2,...", help="with --impact: resolutions (default 8,12,16)")
    bn.add_argument("--until", choices=["rebound", "first-peak"], default="rebound",
                    help="with --time-to-answer: where (a)'s runs stop (first-peak: its bar on the first peak)")
    bn.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    bn.set_defaults(func=cmd_bench)
