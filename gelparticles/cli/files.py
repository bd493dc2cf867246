"""`gelparticles info / plot / export`: read, plot and convert result files. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .. import jsonout
from .common import CLIError, _list, _units_flag, writable_path
from .sweep import SWEEP_HEADER, _sweep_line


def cmd_plot(args) -> int:
    from .. import sweep
    from ..plotting import plot_file, plot_sweep
    from ..result import Result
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


CSV_COLUMNS = ("step", "time_s", "force_N", "time_nd", "force_nd", "force_smoothed_nd")


def cmd_export(args) -> int:
    from ..io import read_result
    from ..io.xdmf import write_xdmf
    from ..result import Result
    read_result(args.file)  # clear error for foreign/truncated files
    if args.xdmf == args.csv:
        raise CLIError("export: choose one format, --xdmf or --csv")
    if args.csv:
        res = Result.load(args.file)
        path = Path(writable_path(args.out or Path(args.file).with_suffix(".csv"), "--out"))
        s_sm, f_sm = res.smoothed_nd()
        f_on_steps = np.interp(res.s, s_sm, f_sm)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(CSV_COLUMNS)
            for row in zip(res.steps, res.t, res.force, res.s, res.force_nd, f_on_steps):
                w.writerow([int(row[0])] + [f"{x:.9g}" for x in row[1:]])
        print(jsonout.dumps({"csv": str(path), "columns": list(CSV_COLUMNS), "rows": int(len(res.t))}) if args.json
              else f"CSV written to {path} ({len(res.t)} rows: {', '.join(CSV_COLUMNS)})")
        return 0
    if args.out:
        writable_path(args.out, "--out")
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    try:
        path = write_xdmf(args.file, args.out)
    except ValueError as err:
        raise CLIError(str(err)) from None
    print(jsonout.dumps({"xdmf": str(path)}) if args.json else f"XDMF written to {path}")
    return 0


def cmd_info(args) -> int:
    from .. import sweep
    from ..io import read_result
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
        from ..result import absent_lines
        absent = res.summary.get("absent") or {}
        for k, v in res.summary.items():
            if k not in absent and k != "absent":
                print(f"    {k:26s} {v}")
        for line in absent_lines(res.summary):
            print(f"    {line}")
    return 0


def add_parser(sub):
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
    i = sub.add_parser("info", help="summarise a result file")
    i.add_argument("file", help="a result file (.h5) or a sweep's summary.h5")
    i.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    i.set_defaults(func=cmd_info)
