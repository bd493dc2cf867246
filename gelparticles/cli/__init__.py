"""The ``gelparticles`` command line: parse, call the library, print.

One module per command, its parser (``add_parser``) beside its handler; common.py holds what they
share. Every subcommand that reports figures has ``--json`` (one JSON object on stdout). Bad input
gives one line on stderr and exit status 2.
"""
from __future__ import annotations

import argparse
import os
import sys
import warnings

from .. import __version__, signals
from ..errors import ResultFileError
from ..scene import SceneError
from . import bench, compare, convergence, figures, files, models, run, scenes, stability, sweep
from .common import EXIT_USAGE, CLIError

#: the order of the commands in --help
COMMANDS = (models, scenes, run, convergence, sweep, files, compare, figures, stability, bench)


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
    for module in COMMANDS:
        module.add_parser(sub)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    signals.install()          # SIGTERM like Ctrl-C: what was computed is kept
    # the command line says each run's reliability itself: the API's low-resolution warning is not shown
    # (the pattern of gelparticles.runner.LOW_RESOLUTION_MESSAGE, written here so that the parser
    # stays free of the solver's imports)
    warnings.filterwarnings("ignore", message=r"lattice\.resolution = \d+ < \d+, the validated resolution")

    try:
        return int(args.func(args) or 0)
    except (SceneError, CLIError, ResultFileError) as err:
        print(f"gelparticles {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as err:
        print(f"gelparticles {args.command}: interrupted by {signals.name(err)}", file=sys.stderr)
        return signals.exit_status(err)
    except BrokenPipeError:  # e.g. `gelparticles info F.h5 | head`: stop quietly

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
