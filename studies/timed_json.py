"""Run a command that prints one JSON object, and record it with its wall time and the command.

    python studies/timed_json.py --json docs/data/F.json -- gelparticles sweep SCENE ... --json

The object the command printed is written to F with three keys added: ``command`` (the command as
given), ``wall_s`` (its wall-clock time, the whole command: build, runs, analysis) and ``cores``
(the cores the process could use). A command that fails writes nothing and passes its exit status on.
"""
from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import time
from pathlib import Path


def command_args(argv, name: str, description: str, extra=()):
    """(options, command) from ``OPTIONS -- COMMAND...``: ``--json F`` required, ``extra`` more
    (name, add_argument keywords); None where no ``--`` is given (said on stderr)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--" not in argv:
        print(f"{name}: give the command after --", file=sys.stderr)
        return None
    cut = argv.index("--")
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--json", required=True)
    for flag, kw in extra:
        p.add_argument(flag, **kw)
    return p.parse_args(argv[:cut]), argv[cut + 1:]


def main(argv=None):
    parsed = command_args(argv, "timed_json", __doc__.split("\n")[0])
    if parsed is None:
        return 2
    a, cmd = parsed
    t0 = time.perf_counter()
    pr = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if pr.returncode != 0:
        return pr.returncode
    d = json.loads(pr.stdout)
    d.update({"command": shlex.join(cmd), "wall_s": wall, "cores": len(os.sched_getaffinity(0))})
    Path(a.json).write_text(json.dumps(d, indent=1) + "\n")
    print(f"{wall:.1f} s: {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
