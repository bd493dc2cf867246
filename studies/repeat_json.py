"""Run a command that prints one JSON object several times, and record every run: on a shared
machine a speed figure is known only as the spread of repeated commands.

    python studies/repeat_json.py --times 3 --json docs/data/F.json -- gelparticles bench ... --json

F gets {"command" (as given), "times", "runs" [the objects, in order]}. A run that fails writes
nothing and passes its exit status on.
"""
from __future__ import annotations

import json
import shlex
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def main(argv=None):
    from timed_json import command_args
    parsed = command_args(argv, "repeat_json", __doc__.split("\n")[0],
                          extra=[("--times", {"type": int, "default": 3})])
    if parsed is None:
        return 2
    a, cmd = parsed
    runs = []
    for _ in range(max(1, a.times)):
        pr = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
        if pr.returncode != 0:
            return pr.returncode
        runs.append(json.loads(pr.stdout))
    out = {"command": " ".join(shlex.quote(c) for c in cmd), "times": len(runs), "runs": runs}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
