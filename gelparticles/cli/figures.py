"""`gelparticles figures`: the paper's Figs. 2, 3 and 5 from simulations. Its parser (``add_parser``) and its handler."""
from __future__ import annotations

import os
import sys
from pathlib import Path

from .. import jsonout
from ..scene import Scene
from ..shipped import scene_dir
from .common import CLIError, _parse_velocities, _speed_flags, _speeds, _units_flag, _workers, writable_folder


def cmd_figures(args) -> int:
    from ..figures import make_figures
    scenes = Path(args.scenes) if args.scenes else scene_dir()
    if not (scenes / "fig2c_A10B4_3.0ms.toml").exists():
        raise CLIError(f"--scenes {args.scenes!r}: the shipped Fig. 2 scenes are not there")
    extra = list(args.set or [])
    base = Scene.from_toml(scenes / "fig2c_A10B4_3.0ms.toml", extra)   # a bad --set fails here, in one line
    writable_folder(args.out, "--out")
    vels = _speeds(args, base) or _parse_velocities(FIG3_VELOCITIES)
    rep = make_figures(scenes, Path(args.out), args.resolution, vels, args.workers or (os.cpu_count() or 1),
                       progress=not args.json and sys.stderr.isatty(), extra=extra, units=args.units)
    if args.json:
        print(jsonout.dumps(rep))
    else:
        print(f"figures written to {args.out}: fig2.png fig3.png fig5.png energy.png figures.json")
    return 0


FIG3_VELOCITIES = "0.05:3.0:16"


def add_parser(sub):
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
