"""The error-bar estimator (gelparticles.errorbar.fit) on synthetic ladders with a known limit.

    python studies/estimator_benchmark.py [--ladders 2000] [--json docs/data/estimator_benchmark.json]

Ladders phi(h) = phi_0 + c h^p with phi_0 = 1: 2-6 rungs, even (resolutions 12, 16, 20, ... in
steps of 4) or uneven (distinct resolutions drawn from 10-40, neighbours at least 1.1 apart),
orders 0.3-4, the finest rung's error |c| h_1^p drawn log-uniform in 0.5-8 % of phi_0 (either sign).
Noise classes: ``none``; ``blind`` (Gaussian noise, standard deviation drawn in 0.2-1 % of phi_0,
on each rung, the estimator told nothing); ``replicas`` (the same noise, each rung the mean of 3
replicas, the estimator given the pooled standard deviation of the mean, as ``--replicas 3``
measures it). For each class: the coverage (the fraction of bars U that hold phi_0 about the stated
centre) and the median of U over the centre's true error. A fixed random seed (0).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ORDERS = (0.3, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0)
RUNGS = (2, 3, 4, 5, 6)
NOISES = ("none", "blind", "replicas")
REPLICAS = 3


def _ladder(rng, n, even):
    if even:
        return np.arange(12, 12 + 4 * n, 4)
    while True:
        r = np.sort(rng.choice(np.arange(10, 41), n, replace=False))
        if np.all(r[1:] >= 1.1 * r[:-1]):
            return r


def run_class(fit, rng, n, even, p, noise, count):
    held, ratio = 0, []
    for _ in range(count):
        res = _ladder(rng, n, even)
        h = 1.0 / res
        err = float(np.exp(rng.uniform(np.log(0.005), np.log(0.08))))
        exact = 1.0 + err * rng.choice([-1.0, 1.0]) * (h / h.min()) ** p
        kw = {}
        if noise == "none":
            phi = exact
        else:
            sd = rng.uniform(0.002, 0.01)
            k = 1 if noise == "blind" else REPLICAS
            draws = exact + rng.normal(0.0, sd, (k, n))
            phi = draws.mean(axis=0)
            if noise == "replicas":
                pooled = float(np.sqrt(np.sum((draws - phi) ** 2) / (n * (k - 1))))
                kw["noise"] = pooled / np.sqrt(k)
        b = fit(h, phi, res, **kw)
        true = abs(b["value"] - 1.0)
        held += true <= b["uncertainty"]
        ratio.append(b["uncertainty"] / max(true, 1e-300))
    return {"rungs": n, "spacing": "even" if even else "uneven", "order": p, "noise": noise, "ladders": count,
            "coverage": held / count, "median_u_over_error": float(np.median(ratio))}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ladders", type=int, default=2000, help="ladders a class")
    ap.add_argument("--json", default="docs/data/estimator_benchmark.json")
    a = ap.parse_args(argv)
    from gelparticles.errorbar import fit
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    rows = []
    for noise in NOISES:
        for p in ORDERS:
            for n in RUNGS:
                for even in (True, False):
                    rows.append(run_class(fit, rng, n, even, p, noise, a.ladders))
                    print(json.dumps(rows[-1]), flush=True)

    def pooled(sel):
        rs = [r for r in rows if sel(r)]
        return {"classes": len(rs), "min_coverage": min(r["coverage"] for r in rs),
                "mean_coverage": float(np.mean([r["coverage"] for r in rs])),
                "max_median_u_over_error": max(r["median_u_over_error"] for r in rs)}
    targets = {
        "no noise, p >= 0.5 (target: coverage >= 0.98)": pooled(lambda r: r["noise"] == "none" and r["order"] >= 0.5),
        "no noise, p >= 0.5, >= 3 rungs": pooled(lambda r: r["noise"] == "none" and r["order"] >= 0.5 and r["rungs"] >= 3),
        "replicas, p 1-3, >= 3 rungs (target: coverage >= 0.90)":
            pooled(lambda r: r["noise"] == "replicas" and 1 <= r["order"] <= 3 and r["rungs"] >= 3),
        "blind noise, p 1-3, >= 3 rungs": pooled(lambda r: r["noise"] == "blind" and 1 <= r["order"] <= 3 and r["rungs"] >= 3),
        "no noise, p 1-3, >= 3 rungs (target: median U / error <= 3)":
            pooled(lambda r: r["noise"] == "none" and 1 <= r["order"] <= 3 and r["rungs"] >= 3),
    }
    out = {"command": f"python studies/estimator_benchmark.py --ladders {a.ladders} --json {a.json}",
           "seed": 0, "replicas": REPLICAS, "targets": targets, "classes": rows,
           "wall_s": round(time.perf_counter() - t0, 1)}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
