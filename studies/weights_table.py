"""The smallest patch-test bond weight of the shell points by resolution, horizon and seed: the
table the size check reads to refuse, before the build, a point set whose weights the build would
refuse (a weight <= 0).

    python studies/weights_table.py --resolution 2:32 --horizon 2.0 --seed 0 [--table gelparticles/data/bond_weights.json]

The weights depend on the point set alone (resolution, horizon, seed; not on the radius, which
scales the points): each entry is measured once, by the build's own solve (cached in
~/.cache/gelparticles like every build's), and merged into the table.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


def _range(text):
    if ":" in text:
        a, b = (int(x) for x in text.split(":"))
        return list(range(a, b + 1))
    return [int(x) for x in text.split(",")]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", default="2:24")
    p.add_argument("--horizon", default="2.0")
    p.add_argument("--seed", default="0")
    p.add_argument("--table", default=str(Path(__file__).resolve().parent.parent / "gelparticles" / "data" /
                                          "bond_weights.json"))
    a = p.parse_args(argv)
    from gelparticles.lattice import bond_weight_range

    path = Path(a.table)
    table = json.loads(path.read_text()) if path.exists() else {"command": "python studies/weights_table.py", "entries": []}
    have = {(e["resolution"], e["horizon"], e["seed"]) for e in table["entries"]}
    for hz in (float(x) for x in a.horizon.split(",")):
        for seed in _range(a.seed):
            for res in _range(a.resolution):
                if (res, hz, seed) in have:
                    continue
                t0 = time.perf_counter()
                w_min, w_max = bond_weight_range(1.0, res, hz, seed)
                e = {"resolution": res, "horizon": hz, "seed": seed, "min_weight": w_min, "max_weight": w_max,
                     "wall_s": round(time.perf_counter() - t0, 2)}
                print(json.dumps(e), flush=True)
                table["entries"].append(e)
                table["entries"].sort(key=lambda e: (e["horizon"], e["seed"], e["resolution"]))
                path.write_text(json.dumps(table, indent=1) + "\n")     # after each: an interruption keeps them
    # the pages cite their figures from docs/data: a copy of the table there
    docs = Path(__file__).resolve().parent.parent / "docs" / "data" / "bond_weights.json"
    if docs.parent.is_dir():
        docs.write_text(path.read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
