"""The property tests under many random seeds: what the derandomised CI draw cannot show.

    python studies/hypothesis_seeds.py [--seeds 1:20] [--json docs/data/hypothesis_seeds.json]

CI draws the same Hypothesis examples on every run (tests/conftest.py, profile "ci"). This study
runs the property-test files (tests/test_cli_errors.py, tests/test_scene_fuzz.py) once for each
seed with the "seeded" profile (``pytest --hypothesis-seed=N``) and records, per seed, the exit
status, the pass/fail counts and the wall time; any failure's pytest output is kept in the file.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

FILES = ["tests/test_cli_errors.py", "tests/test_scene_fuzz.py"]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seeds", default="1:20", help="first:last (inclusive)")
    p.add_argument("--json", default="docs/data/hypothesis_seeds.json")
    a = p.parse_args(argv)
    lo, hi = (int(x) for x in a.seeds.split(":"))
    root = Path(__file__).resolve().parent.parent
    env = dict(os.environ, GELPARTICLES_HYPOTHESIS="seeded")
    rows = []
    for seed in range(lo, hi + 1):
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-P", "-m", "pytest", "-q", *FILES, f"--hypothesis-seed={seed}"],
                           cwd=root, env=env, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        tail = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ""
        count = lambda word: int(m.group(1)) if (m := re.search(rf"(\d+) {word}", tail)) else 0  # noqa: E731
        row = {"seed": seed, "exit_status": r.returncode, "passed": count("passed"), "failed": count("failed"),
               "wall_s": round(wall, 1)}
        if r.returncode != 0:
            row["output"] = r.stdout[-4000:]
        rows.append(row)
        print(json.dumps(row), flush=True)
    out = {"command": "python studies/hypothesis_seeds.py --seeds " + a.seeds, "files": FILES,
           "profile": "seeded (derandomize off, no database)", "seeds": rows,
           "all_passed": all(r["exit_status"] == 0 for r in rows)}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0 if out["all_passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
