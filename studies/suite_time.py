"""Wall time of the README's test command, recorded with what else ran on the machine.

    python studies/suite_time.py --label "two idle cores" [--json docs/data/suite_time.json]

Runs `python -P -m pytest -q` in the source tree (the package installed as the README installs
it), reads pytest's closing line, and appends {label, wall_s, summary, load average before} to the
file's rows.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--label", required=True, help="what else ran on the machine")
    p.add_argument("--json", default=str(ROOT / "docs" / "data" / "suite_time.json"))
    a = p.parse_args(argv)
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-P", "-m", "pytest", "-q"], cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    last = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ""
    path = Path(a.json)
    d = json.loads(path.read_text()) if path.exists() else {"command": "python studies/suite_time.py --label LABEL",
                                                              "rows": []}
    failed = [ln for ln in r.stdout.splitlines() if ln.startswith(("FAILED", "ERROR"))]
    d["rows"].append({"label": a.label, "wall_s": round(wall, 1), "exit_status": r.returncode, "summary": last,
                      "failed": failed,
                      "load_average_1min_before": round(load, 2), "cores": os.cpu_count()})
    path.write_text(json.dumps(d, indent=1) + "\n")
    print(json.dumps(d["rows"][-1]))
    return r.returncode


if __name__ == "__main__":
    sys.exit(main())
