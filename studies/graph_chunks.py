"""Each chunk replayed as a captured graph against launch by launch: wall and CPU time of whole
runs (build included, caches warm), interleaved, min and median of the repeats.

    python studies/graph_chunks.py --resolution 8,12 --velocity-ratio 1.0 --repeats 5 --json docs/data/graph_chunks.json

GELPARTICLES_NO_GRAPH=1 is the launch-by-launch loop. F(t) is the same bit for bit
(tests/test_solver.py checks it).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", default="8,12")
    p.add_argument("--velocity-ratio", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    import warp as wp
    wp.config.quiet = True
    from gelparticles import runner
    from gelparticles.scene import Scene
    rows = []
    for res in (int(x) for x in a.resolution.split(",")):
        sc = Scene.from_toml("fig2c").with_overrides([f"impact.velocity_ratio={a.velocity_ratio}",
                                                      f"lattice.resolution={res}", "analysis.smoothing=0.33"])
        runner.simulate(sc)          # the caches warm
        t = {"launches": [], "graph": []}
        for _ in range(a.repeats):
            for mode in ("launches", "graph"):
                if mode == "launches":
                    os.environ["GELPARTICLES_NO_GRAPH"] = "1"
                else:
                    os.environ.pop("GELPARTICLES_NO_GRAPH", None)
                w0, c0 = time.perf_counter(), time.process_time()
                r = runner.simulate(sc)
                t[mode].append((time.perf_counter() - w0, time.process_time() - c0, len(r.t)))
        os.environ.pop("GELPARTICLES_NO_GRAPH", None)
        row = {"resolution": res, "velocity_nd": a.velocity_ratio, "particles": r.params["particles"], "steps": len(r.t)}
        for mode, vals in t.items():
            row[mode] = {"wall_min_s": min(v[0] for v in vals), "wall_median_s": float(np.median([v[0] for v in vals])),
                         "cpu_min_s": min(v[1] for v in vals)}
        row["speedup_wall_min"] = row["launches"]["wall_min_s"] / row["graph"]["wall_min_s"]
        rows.append(row)
        print(json.dumps(row), flush=True)
    Path(a.json).write_text(json.dumps({"command": "python studies/graph_chunks.py --resolution " + a.resolution
                                        + f" --velocity-ratio {a.velocity_ratio} --repeats {a.repeats} --json {a.json}",
                                        "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
