"""Many runs: velocity (and resolution / nu / gel) sweeps in parallel processes or on Dask,
resumable, with a summary table and the critical velocity of the single/double-peak transition.

Each run writes its own H5MD file (atomically, see io.h5md) into the output folder; a run whose
file exists with status ``completed`` is not recomputed. Only the parent writes ``summary.csv`` and
``summary.h5``.
"""
from __future__ import annotations

import csv
import itertools
import json
import math
import os
import warnings
from pathlib import Path

import h5py
import numpy as np
from tqdm import tqdm

from .io import is_complete_result, read_result
from . import signals
from .parallel import map_jobs
from .provenance import provenance, same_provenance
from .result import SUMMARY_KEYS, Result
from .runner import LOW_RESOLUTION_MESSAGE, simulate
from .scene import Scene

#: keys of ``run --json`` copied into each summary row (lists are stored as JSON text in the CSV)
ROW_KEYS = [k for k in SUMMARY_KEYS if k != "velocity_nd"]


def run_file_name(scene_name: str, point: dict) -> str:
    """The run file of a point: the scene name and each swept value (``seed`` for replicas, so
    replicas never overwrite each other)."""
    parts = [scene_name, f"v{point['velocity_nd']:.6g}"]
    for k in ("resolution", "nu", "gel", "seed"):
        if point.get(k) is not None:
            parts.append(f"{k}{point[k]}")
    return "_".join(parts) + ".h5"


def point_overrides(point: dict) -> list[str]:
    ov = [f"impact.velocity_ratio={point['velocity_nd']!r}"]
    if point.get("resolution") is not None:
        ov.append(f"lattice.resolution={int(point['resolution'])}")
    if point.get("nu") is not None:
        ov.append(f"ball.poissons_ratio={float(point['nu'])!r}")
    if point.get("gel") is not None:
        ov.append(f'ball.gel="{point["gel"]}"')
    if point.get("seed") is not None:
        ov.append(f"lattice.seed={int(point['seed'])}")
    return ov


#: scene sections that change only the analysis of a run, not the run itself
ANALYSIS_ONLY = ("analysis", "name", "description")


def _physics(scene_dict: dict) -> dict:
    return {k: v for k, v in scene_dict.items() if k not in ANALYSIS_ONLY}


#: what each ``until`` needs of a stored run: a file made to a later stop serves an earlier one
UNTIL_SERVES = {"rebound": ("rebound",), "first-peak": ("rebound", "first-peak")}


def run_job(scene_text: str, overrides: list[str], path: str, until: str = "rebound") -> dict:
    """Run one point (in a worker process too: SIGTERM there ends the run as SIGINT does,
    gelparticles.signals), or read it back if its file is complete, was made by the same code and point
    set (gelparticles.provenance) and run from the same scene (the resolved scene, overrides
    applied, stored in the file; a file from another scene or other code is run again and replaced),
    and to a stop that serves ``until`` (a run stopped at its first peak never serves a request for
    the rebound: UNTIL_SERVES). A file that differs only in the analysis keys (smoothing, peak bar) is
    re-analysed, not re-run. Returns the summary row."""



    signals.install()
    # each row carries its reliability: the API's low-resolution warning is not shown (a worker's too)
    warnings.filterwarnings("ignore", message=LOW_RESOLUTION_MESSAGE)
    scene = Scene.from_toml_text(scene_text, overrides)
    want = json.loads(json.dumps(scene.identity_dict()))
    summary = None
    rf = read_result(path) if is_complete_result(path) else None
    if rf is not None and str(rf.parameters.get("until", "rebound")) in UNTIL_SERVES[until]:
        stored = {k[len("provenance_"):]: v for k, v in rf.parameters.items() if k.startswith("provenance_")}
        have = json.loads(rf.scene_json) if rf.scene_json and same_provenance(stored, provenance(scene)) else None
        if have is not None:
            try:   # through the current schema: keys added since the file was written take their defaults
                have = json.loads(json.dumps(Scene.from_dict(have).identity_dict()))
            except Exception:   # a scene this version no longer accepts: run again
                have = None
        if have == want:
            summary = dict(rf.summary)
        elif have is not None and _physics(have) == _physics(want):
            res = Result.load(path)
            res.scene = scene
            summary = res.summary()
    if summary is not None:
        summary["reused"] = True
        summary.setdefault("late_hill_bar", float(scene.analysis.prominence))   # files older than the key
    else:
        res = simulate(scene, out=path, until=until)
        if res.status == "interrupted":      # Ctrl-C or SIGTERM ends the sweep, not only this run (its file is kept)
            raise signals.Terminated() if "SIGTERM" in res.status_message else KeyboardInterrupt()
        summary = res.summary()
        summary["reused"] = False
    summary["file"] = str(path)
    return summary


def _row(point: dict, summary: dict) -> dict:
    row = {"velocity_nd": float(point["velocity_nd"])}
    for k in ("resolution", "nu", "gel", "seed"):
        if point.get(k) is not None:
            row[f"swept_{k}"] = point[k]
    for k in ROW_KEYS:
        row[k] = summary.get(k)
    row["file"] = summary.get("file")
    row["reused"] = bool(summary.get("reused", False))
    row["provenance"] = summary.get("provenance")        # which code and point set made the run
    if summary.get("absent"):
        row["absent"] = summary["absent"]
    return row


#: the file in a sweep's folder that says which scene and overrides its runs belong to
FOLDER_FILE = "sweep.json"


class SweepFolderError(ValueError):
    """The output folder holds a sweep of another scene or other overrides."""


def folder_identity(scene_text: str, overrides=(), swept=()) -> dict:
    """What a sweep folder's runs share: the resolved scene with the --set overrides, less the
    keys each run's file name carries (the speed always; resolution, nu and gel where ``swept``
    names them) and the analysis keys (a change of those is re-analysed, not re-run)."""
    d = _physics(json.loads(json.dumps(Scene.from_toml_text(scene_text, list(overrides)).identity_dict())))
    d.get("impact", {}).clear()
    if "resolution" in swept:
        d.get("lattice", {}).pop("resolution", None)
    ball = d.get("ball", {})
    if "nu" in swept:
        ball.pop("poissons_ratio", None)
    if "gel" in swept:
        for k in ("gel", "youngs_modulus", "density"):
            ball.pop(k, None)
    if "seed" in swept:       # replicas: each run's file name carries its seed
        d.get("lattice", {}).pop("seed", None)
    return d


def _differences(have, want, prefix="") -> list[str]:
    """``key: there -> here`` for every value of two folder identities that differs."""
    if isinstance(have, dict) and isinstance(want, dict):
        out = []
        for k in sorted(set(have) | set(want)):
            out += _differences(have.get(k), want.get(k), f"{prefix}{k}.")
        return out
    if have == want:
        return []
    show = lambda v: "unset" if v is None else json.dumps(v)  # noqa: E731
    return [f"{prefix[:-1]} {show(have)} there, {show(want)} here"]


def check_folder(out_dir: Path, scene_text: str, overrides=(), swept=(), overwrite: bool = False):
    """Refuse (SweepFolderError, one line naming the values that differ) a folder whose sweep.json
    names another scene or other overrides, unless ``overwrite``. Writes nothing."""
    f = Path(out_dir) / FOLDER_FILE
    if f.exists() and not overwrite:
        ident = folder_identity(scene_text, overrides, swept)
        try:
            have = json.loads(f.read_text()).get("scene")
        except (OSError, ValueError):
            have = None
        if have != ident:
            what = ("; ".join(_differences(have, ident)) if isinstance(have, dict)
                    else f"its {FOLDER_FILE} cannot be read")
            raise SweepFolderError(f"{out_dir}: holds a sweep of another scene or other --set values ({what}); give "
                                   "another --out, or --overwrite to replace its runs")


def claim_folder(out_dir: Path, scene_text: str, overrides=(), swept=(), overwrite: bool = False):
    """Make ``out_dir`` this sweep's folder (``check_folder`` first); a folder without a sweep.json
    (made before it was written) is taken as it is. Call it once every other check has passed:
    it makes the folder."""
    out_dir = Path(out_dir)
    check_folder(out_dir, scene_text, overrides, swept, overwrite)
    ident = folder_identity(scene_text, overrides, swept)
    f = out_dir / FOLDER_FILE
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / f".{FOLDER_FILE}.partial-{os.getpid()}"
    tmp.write_text(json.dumps({"scene": ident, "overrides": list(overrides)}, indent=1, sort_keys=True))
    os.replace(tmp, f)


def job_costs(jobs: list) -> tuple[list[float], list[int | None]]:
    """(cost, want) of run_job's jobs: the estimated particle-steps, resolution^4 x the expected
    duration in tau_c (particles ~ resolution^3, steps ~ resolution x duration), and the explicit
    run.threads of each (None for 'auto')."""
    from .sizing import expected_duration
    cost, want = [], []
    for text, overrides, *_ in jobs:
        sc = Scene.from_toml_text(text, list(overrides))
        cost.append(float(sc.lattice.resolution) ** 4 * expected_duration(sc) / sc.scales.time)
        want.append(None if sc.run.threads == "auto" else int(sc.run.threads))
    return cost, want


def execute(scene_text: str, points: list[dict], out_dir: Path, scene_name: str, overrides=(),
            workers: int | None = None, scheduler: str | None = None, progress: bool = False,
            on_row=None, until: str = "rebound") -> list[dict]:
    """Run every point (to ``until``: gelparticles.result.UNTIL); returns the rows in the order of
    ``points``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = [(scene_text, list(overrides) + point_overrides(p), str(out_dir / run_file_name(scene_name, p)), until)
            for p in points]
    results: list[dict | None] = [None] * len(jobs)
    bar = None
    if progress:

        bar = tqdm(total=len(jobs), desc="sweep", unit="run")
    try:
        if scheduler:
            try:
                from dask.distributed import Client
                from dask.distributed import as_completed as dask_completed
            except ImportError:
                raise RuntimeError("--scheduler needs the optional Dask extra: pip install 'gelparticles[dask]'") from None
            client = scheduler if not isinstance(scheduler, str) else Client(scheduler)
            futs = {client.submit(run_job, *j, pure=False): i for i, j in enumerate(jobs)}
            for fut in dask_completed(list(futs)):
                results[futs[fut]] = fut.result()
                if on_row:
                    on_row(_row(points[futs[fut]], results[futs[fut]]))
                if bar:
                    bar.update(1)
            if isinstance(scheduler, str):
                client.close()
        else:
            # the finest (costliest) runs start first, each on the cores free at its start
            cost, want = job_costs(jobs)
            results[:] = map_jobs(run_job, jobs, workers, (lambda done, total: bar.update(1)) if bar else None,
                                  (lambda i, r: on_row(_row(points[i], r))) if on_row else None, cost=cost, want=want)
    finally:
        if bar:
            bar.close()
    return [_row(p, r) for p, r in zip(points, results)]


def write_summary(rows: list[dict], out_dir: Path):
    """summary.csv and summary.h5 (one dataset per column under /runs), written atomically."""
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    tmp = out_dir / f".summary.csv.partial-{os.getpid()}"
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        for r in rows:
            w.writerow([json.dumps(r.get(k)) if isinstance(r.get(k), (list, dict)) else r.get(k) for k in keys])
    os.replace(tmp, out_dir / "summary.csv")
    tmp = out_dir / f".summary.h5.partial-{os.getpid()}"
    with h5py.File(tmp, "w") as f:
        g = f.create_group("runs")
        for k in keys:
            vals = [r.get(k) for r in rows]
            if all(isinstance(v, (int, float, bool)) and not isinstance(v, bool) or v is None for v in vals) \
                    and any(v is not None for v in vals):
                g.create_dataset(k, data=np.array([np.nan if v is None else v for v in vals], dtype=float))
            else:
                g.create_dataset(k, data=[json.dumps(v) if isinstance(v, (list, dict)) else str(v) for v in vals])
        f.attrs["rows"] = len(rows)
    os.replace(tmp, out_dir / "summary.h5")


def is_summary(path) -> bool:
    """True if ``path`` is a sweep's summary.h5 (one dataset per column under /runs)."""
    try:
        with h5py.File(path, "r") as f:
            return "runs" in f and "rows" in f.attrs and "gelparticles_format" not in f.attrs
    except OSError:
        return False


def read_summary(path) -> list[dict]:
    """The rows of a sweep's summary.h5 (lists and dicts decoded from their JSON text)."""
    with h5py.File(path, "r") as f:
        g = f["runs"]
        n = int(f.attrs["rows"])
        cols = {k: g[k][()] for k in g}
    rows = []
    for i in range(n):
        r = {}
        for k, v in cols.items():
            x = v[i]
            if isinstance(x, bytes):
                x = x.decode()
            if isinstance(x, str):
                try:
                    x = json.loads(x) if x[:1] in "[{" else (None if x == "None" else x)
                except ValueError:
                    pass
            elif isinstance(x, np.floating):
                x = None if np.isnan(x) else float(x)
            elif isinstance(x, np.integer):
                x = int(x)
            r[k] = x
        rows.append(r)
    return rows


def grid(velocities, resolutions=(None,), nus=(None,), gels=(None,)) -> list[dict]:
    return [{"velocity_nd": v, "resolution": r, "nu": n, "gel": g}
            for g, n, r, v in itertools.product(gels, nus, resolutions, velocities)]


#: what counts as two peaks for ``find_critical``: ``peaks``, the 5 % rule's ``double``
#: classification; ``late-hill``, a late hill (the rebound's second hill after the first peak's
#: dip) at least the peak rule's bar (analysis.prominence, the row's late_hill_bar; LATE_HILL_BAR
#: = 0.05 by default) of max F deep, whatever maxima the first hill carries
RULES = ("peaks", "late-hill")
LATE_HILL_BAR = 0.05


def has_two(row, rule: str = "peaks") -> bool:
    """Whether a sweep row (or a map's curve point) counts as two peaks by ``rule`` (RULES)."""
    if rule == "late-hill":
        v = row.get("late_hill_prominence")
        bar = row.get("late_hill_bar")
        return v is not None and float(v) >= (LATE_HILL_BAR if bar is None else float(bar))
    return row.get("classification") == "double"


#: half-width [V/Vc] beyond the final bracket of the runs a late-hill crossing is fitted to
CROSSING_WINDOW = 0.06


def _late_hill_excess(row) -> float | None:
    """A completed run's late-hill depth above its bar (late_hill_prominence - late_hill_bar,
    fractions of max F), None where the run has none."""
    if row.get("status", "completed") != "completed" or row.get("late_hill_prominence") is None:
        return None
    bar = row.get("late_hill_bar")
    return float(row["late_hill_prominence"]) - (LATE_HILL_BAR if bar is None else float(bar))


def late_hill_excesses(rows) -> list[tuple[float, float]]:
    """(V/Vc, late-hill depth - bar) of every completed run that has a depth, sorted by V."""
    return sorted((float(r["velocity_nd"]), g) for r in rows if (g := _late_hill_excess(r)) is not None)


def late_hill_bracket(pts) -> tuple[float, float] | None:
    """The lowest change of sign of ``pts`` (late_hill_excesses): the neighbouring speeds between
    which the depth first reaches its bar, or None."""
    for (v0, g0), (v1, g1) in zip(pts[:-1], pts[1:]):
        if g0 < 0.0 <= g1:
            return v0, v1
    return None


def crossing_fit(rows, window: float = CROSSING_WINDOW) -> dict | None:
    """Where the late hill's depth crosses its bar, from the depths themselves rather than their
    sign: a least-squares line g = a + b (V - mean V) through the excess g = depth - bar of every
    completed run within ``window`` (V/Vc) of the lowest change of sign, and its root
    V0 = mean V - a / b.

    The depth is continuous in V, so the root is known far better than the bracket it lies in; its
    standard deviation is the delta method's, s sqrt(q), with the line's residual standard
    deviation s (``dof`` = runs - 2 degrees of freedom) and q = 1 / (n b^2) + a^2 / (b^4 Sxx).

    Returns {"velocity_nd" (V0), "uncertainty_nd" (s sqrt(q) scaled by t_0.975(dof) / 1.96, so that
    twice it is a 95 % interval with so few runs; None with dof 0), "runs", "dof", "ssr" (the
    residuals' sum of squares), "leverage" (q), "slope" (b, per V/Vc), "window_nd"}, or None where no
    change of sign, fewer than three runs in the window, a depth that does not rise with V, or a
    root outside the speeds of the runs it is fitted to."""
    pts = late_hill_excesses(rows)
    br = late_hill_bracket(pts)
    if br is None:
        return None
    lo, hi = br
    sel = [(v, g) for v, g in pts if lo - window - 1e-9 <= v <= hi + window + 1e-9]
    n = len(sel)
    if n < 3:
        return None
    x = np.array([v for v, _ in sel])
    y = np.array([g for _, g in sel])
    xc = x - x.mean()
    sxx = float(xc @ xc)
    b = float(xc @ y) / sxx
    a = float(y.mean())
    if not b > 0.0:                  # a depth that does not rise with V has no crossing to fit
        return None
    v0 = float(x.mean() - a / b)
    if not x.min() <= v0 <= x.max():      # a root the runs do not span
        return None
    ssr = float(np.sum((y - a - b * xc) ** 2))
    dof = n - 2
    q = 1.0 / (n * b * b) + a * a / (b ** 4 * sxx)
    return {"velocity_nd": v0, "uncertainty_nd": crossing_sd(ssr, dof, q),
            "runs": n, "dof": dof, "ssr": ssr, "leverage": float(q), "slope": b, "window_nd": float(window)}


def crossing_sd(ssr: float, dof: int, q: float) -> float | None:
    """A crossing's standard deviation from a residual sum of squares ``ssr`` over ``dof`` degrees
    of freedom and its leverage ``q`` (crossing_fit): s sqrt(q), scaled by t_0.975(dof) / 1.96
    (Student's t for so few runs). None with dof 0."""
    if dof < 1:
        return None
    from scipy.stats import norm, t
    return float(math.sqrt(ssr / dof * q) * t.ppf(0.975, dof) / norm.ppf(0.975))


def find_critical(scene_text: str, velocities, out_dir: Path, scene_name: str, overrides=(), workers=1,
                  scheduler=None, refine: int = 4, progress=False, base_point=None,
                  width: float | None = None, on_row=None, rule: str = "peaks") -> dict:
    """Sweep ``velocities``, then bisect (geometric midpoints, ``workers`` points per round) the
    bracket between the lowest two-peaked run (by ``rule``, RULES) and the run just below it:
    ``refine`` rounds, or, with ``width``, as many rounds as it takes to narrow the bracket to
    ``width`` (V/Vc).

    Returns {"critical_velocity_nd", "critical_velocity_uncertainty_nd", "shoulder_velocity_nd",
    "bracket_nd", "runs", "crossing"}; the critical velocity is the centre of the final bracket and
    its uncertainty half the bracket's width. If no run is double, or the lowest is, the bracket is
    open and the critical velocity is None. With the late-hill rule, ``crossing`` is where the late
    hill's depth crosses its bar, fitted to the depths near the bracket (crossing_fit; None with
    the peaks rule, whose verdict is not a continuous quantity)."""
    if rule not in RULES:
        raise ValueError(f"rule = {rule!r}: choose from {RULES}")
    base_point = base_point or {}
    pts = [dict(base_point, velocity_nd=float(v)) for v in sorted(velocities)]
    rows = execute(scene_text, pts, out_dir, scene_name, overrides, workers, scheduler, progress, on_row)

    def two(r):
        return has_two(r, rule)

    def bracket(rs):
        # a run that did not complete has no verdict: the bracket is drawn between completed runs
        rs = sorted((r for r in rs if r.get("status", "completed") == "completed"), key=lambda r: r["velocity_nd"])
        for lo, hi in zip(rs[:-1], rs[1:]):
            if not two(lo) and two(hi):
                return lo["velocity_nd"], hi["velocity_nd"]
        return None

    br = bracket(rows)
    rounds = 0
    while br and rounds < 50 and (rounds < refine if width is None else br[1] - br[0] > width):
        rounds += 1
        lo, hi = br
        n = max(1, int(workers or 1))
        new = [float(lo * (hi / lo) ** ((k + 1) / (n + 1))) for k in range(n)]
        rows += execute(scene_text, [dict(base_point, velocity_nd=v) for v in new], out_dir, scene_name,
                        overrides, workers, scheduler, progress, on_row)
        nb = bracket([r for r in rows if lo <= r["velocity_nd"] <= hi])
        if nb is None or tuple(nb) == tuple(br):     # no new completed run inside: the bracket stays
            break
        br = nb
    rows = sorted(rows, key=lambda r: r["velocity_nd"])
    shoulders = [r["velocity_nd"] for r in rows if r.get("classification") == "shoulder"]
    out = {"critical_velocity_nd": None, "critical_velocity_uncertainty_nd": None,
           "shoulder_velocity_nd": min(shoulders) if shoulders else None, "bracket_nd": list(br) if br else None,
           "runs": rows}
    if br:
        out["critical_velocity_nd"] = 0.5 * (br[0] + br[1])
        out["critical_velocity_uncertainty_nd"] = 0.5 * (br[1] - br[0])
    # every change of the verdict between neighbouring speeds: a peak count that is not monotone in
    # V has several, and the bisected one (the lowest single -> two) is then not the only answer
    from .errorbar import crossings
    counted = [r for r in rows if r.get("status", "completed") == "completed"]
    out["crossings_nd"] = [list(c) for c in crossings([r["velocity_nd"] for r in counted],
                                                      [2 if two(r) else 1 for r in counted])]
    out["not_counted_nd"] = [r["velocity_nd"] for r in rows if r.get("status", "completed") != "completed"]
    out["rule"] = rule
    out["monotone_in_velocity"] = len(out["crossings_nd"]) <= 1
    # the late hill's depth is continuous in V: where it crosses its bar is fitted (crossing_fit)
    out["crossing"] = crossing_fit(rows) if rule == "late-hill" and br else None
    return out


#: half-width [V/Vc] of the first speeds a finer rung of a V* ladder tries around the coarser
#: rung's V* (widened by as much again, up to SEED_TRIES times, until they bracket it)
SEED_HALF_WIDTH = 0.05
SEED_TRIES = 4


def critical_ladder(scene_text: str, velocities, out_dir: Path, scene_name: str, resolutions, radius: float,
                    overrides=(), workers=1, scheduler=None, width: float = 0.04, progress=False,
                    base_point=None, on_row=None, rule: str = "peaks", replicas: int = 1, seed: int = 0) -> dict:
    """V*/Vc with its discretisation error: ``find_critical`` at each resolution of the ladder
    (coarsest first, in ``out_dir/res<N>``; the coarsest from ``velocities``, each finer one from
    SEED_HALF_WIDTH either side of the coarser V*, widened until it brackets), every bracket at most
    ``width`` wide, then V*(h) fitted like any ladder quantity (gelparticles.errorbar.fit).

    Returns {"critical_velocity_nd" (finest rung's V*), "critical_velocity_uncertainty_nd" (u: the
    fit's uncertainty, plus the widest bracket half-width where the rungs are their brackets'
    centres, so both the discretisation and the bisection are in it; critical_fit), "rung_value"
    ("crossing" with the late-hill rule: each rung's V* where its late hill's depth crosses the bar,
    crossing_fit), "extrapolated_nd", "trend", "observed_order", "by_resolution" ({N:
    find_critical's result without its runs}), "monotone_in_velocity" (at every rung),
    "crossings_by_resolution", "runs" (all, each with its resolution), "resolutions", "rule"}.
    Where a rung finds no bracket, the V* entries are None and ``open_at`` names the rung.

    ``replicas`` > 1: each rung is bisected at lattice seeds ``seed``, +1, ... (in
    ``out_dir/res<N>_seed<S>``); the rung's V* is their mean, its noise their spread pooled over the
    rungs (for a mean of ``replicas``) with each bracket's half width / sqrt(3), and
    ``by_resolution`` carries each seed's V* (``replica_values``)."""
    base_point = dict(base_point or {})
    res = sorted(int(r) for r in resolutions)
    seeds_k = [None] if replicas <= 1 else [seed + i for i in range(replicas)]
    by, runs, v_prev = {}, [], None
    for r in res:
        outs = []
        for sd in seeds_k:
            sub = Path(out_dir) / (f"res{r}" if sd is None else f"res{r}_seed{sd}")
            sub.mkdir(parents=True, exist_ok=True)
            point = dict(base_point, resolution=r) | ({"seed": sd} if sd is not None else {})
            if v_prev is None:
                out = find_critical(scene_text, velocities, sub, scene_name, overrides, workers, scheduler,
                                    progress=progress, base_point=point, width=width, on_row=on_row, rule=rule)
            else:
                out = None
                for k in range(1, SEED_TRIES + 1):
                    half = SEED_HALF_WIDTH * k
                    starts = sorted({round(v_prev - half, 6), round(v_prev + half, 6)}
                                    | {round(r0["velocity_nd"], 6) for r0 in (out or {}).get("runs", [])})
                    out = find_critical(scene_text, starts, sub, scene_name, overrides, workers, scheduler,
                                        progress=progress, base_point=point, width=width, on_row=on_row, rule=rule)
                    if out["critical_velocity_nd"] is not None:
                        break
            runs += [dict(x, resolution=r) for x in out["runs"]]
            outs.append(out)
            if out["critical_velocity_nd"] is None:
                break
        if len(outs) == 1:
            by[r] = {k: v for k, v in outs[0].items() if k != "runs"}
        else:
            vals = [o["critical_velocity_nd"] for o in outs]
            ok = all(v is not None for v in vals) and len(vals) == len(seeds_k)
            by[r] = {"critical_velocity_nd": float(np.mean(vals)) if ok else None,
                     "critical_velocity_uncertainty_nd": max(o["critical_velocity_uncertainty_nd"] or 0.0 for o in outs),
                     "replica_values": vals, "seeds": seeds_k[:len(outs)],
                     "bracket_nd": [min(o["bracket_nd"][0] for o in outs if o["bracket_nd"]),
                                    max(o["bracket_nd"][1] for o in outs if o["bracket_nd"])] if ok else None,
                     "monotone_in_velocity": all(o["monotone_in_velocity"] for o in outs),
                     "crossings_nd": [c for o in outs for c in o["crossings_nd"]],
                     "crossing_by_seed": [o.get("crossing") for o in outs]}
        if by[r]["critical_velocity_nd"] is None:
            break
        v_prev = by[r]["critical_velocity_nd"]
    what = ("a double classification (5 % rule)" if rule == "peaks"
            else "a late hill >= the bar (analysis.prominence) of max F")
    result = {"resolutions": res, "by_resolution": by, "runs": runs, "rule": "the lowest change to " + what,
              "monotone_in_velocity": all(b["monotone_in_velocity"] for b in by.values()),
              "crossings_by_resolution": {r: b["crossings_nd"] for r, b in by.items()},
              "critical_velocity_nd": None, "critical_velocity_uncertainty_nd": None,
              "extrapolated_nd": None, "trend": None, "observed_order": None, "open_at": None}
    open_at = [r for r in res if r not in by or by[r]["critical_velocity_nd"] is None]
    if open_at:
        result["open_at"] = open_at[0]
        return result
    result.update(critical_fit(by, res, radius, replicas))
    return result


def rung_crossings(b: dict) -> list:
    """The late-hill crossings (crossing_fit) of a V* ladder's rung ``b`` (critical_ladder's
    ``by_resolution`` entry), one a seed; [None] where it has none."""
    if "crossing_by_seed" in b:
        return list(b["crossing_by_seed"])
    return [b.get("crossing")]


def critical_fit(by, res, radius: float, replicas: int = 1) -> dict:
    """V*(h) fitted over the rungs ``res`` of a V* ladder: ``by`` {resolution: that rung's
    --find-critical keys, with ``replica_values`` where replicas > 1}, ``radius`` [m] (h = radius /
    resolution). Returns the ladder's V* keys (``critical_velocity_nd``, its uncertainty, ...).

    Where every rung (and seed) has a late-hill crossing (crossing_fit), the rungs' values are the
    crossings (``rung_value`` "crossing"): their lines' residuals pooled over every rung and seed
    give each its standard deviation (crossing_sd), which is the rung's noise in the fit, with the
    seeds' spread where the rungs were replicated; the uncertainty is the fit's. Otherwise each
    rung is its bracket's centre (``rung_value`` "bracket centre"), its noise the bracket's half
    width / sqrt(3), and the uncertainty the fit's plus the widest half bracket."""
    from .errorbar import fit
    h = [radius / r for r in res]
    halves = [by[r]["critical_velocity_uncertainty_nd"] for r in res]
    half = max(halves)
    cross = {r: rung_crossings(by[r]) for r in res}
    pooled_dof = sum(c["dof"] for r in res for c in cross[r] if c is not None)
    use_crossing = all(c is not None for r in res for c in cross[r]) and pooled_dof >= 1
    extra = {}
    if use_crossing:
        ssr = sum(c["ssr"] for r in res for c in cross[r])
        vals_k = [[c["velocity_nd"] for c in cross[r]] for r in res]
        vs = [float(np.mean(v)) for v in vals_k]
        sds = [[crossing_sd(ssr, pooled_dof, c["leverage"]) for c in cross[r]] for r in res]
        noise = [math.sqrt(sum(u * u for u in su)) / len(su) for su in sds]
        if replicas > 1:       # the seeds' spread, pooled over the rungs, for a mean of `replicas`
            _, seed_noise = replica_noise(vals_k)
            noise = [math.hypot(a, b) for a, b in zip(seed_noise, noise)]
        added = 0.0
        extra = {"crossing_nd": vs, "crossing_values_nd": vals_k, "crossing_sd_nd": sds,
                 "crossing_pooled_dof": int(pooled_dof)}
    else:
        vs = [by[r]["critical_velocity_nd"] for r in res]
        # each rung's V* is a bracket: its half width / sqrt(3) is the standard deviation of a value
        # anywhere in it, the data's own noise, which decides the trend and floors the fit's scatter
        noise = [w / math.sqrt(3.0) for w in halves]
        if replicas > 1:       # the seeds' spread, pooled over the rungs, for a mean of `replicas`
            _, seed_noise = replica_noise([by[r]["replica_values"] for r in res])
            noise = [math.hypot(a, b / math.sqrt(replicas)) for a, b in zip(seed_noise, noise)]
        added = half
    bar = fit(h, vs, res, noise=noise)
    return {"critical_velocity_nd": bar["value"], "critical_velocity_uncertainty_nd": bar["uncertainty"] + added,
            "extrapolated_nd": bar["extrapolated"], "trend": bar["trend"],
            "observed_order": bar["observed_order"], "discretisation_uncertainty_nd": bar["uncertainty"],
            "bracket_half_width_nd": half, "fit": bar["fit"], "centre": bar["centre"],
            "dropped": bar["dropped"], "replicas": int(replicas), "noise_nd": bar.get("noise"),
            "rung_value": "crossing" if use_crossing else "bracket centre", **extra}


#: the quantities a resolution ladder fits (``run --error-bar``), with how each is read off a
#: run's summary
LADDER_QUANTITIES = {
    "peak_force_nd": lambda s: s["peak_force_nd"],
    "first_peak_time_nd": lambda s: s["peak_times_nd"][0] if s["peak_times_nd"] else float("nan"),
    "contact_time_nd": lambda s: s["contact_time_nd"],
    "restitution": lambda s: s["restitution"],
    "late_hill_prominence": lambda s: s["late_hill_prominence"],
}
#: the F_m bar (a fraction of F_m) within which a ladder whose peak count agrees is "converged"
CONVERGED_BAR = 0.02
#: the V* bar [V/Vc] within which a V* ladder whose every rung is monotone in V/Vc is "converged"
CONVERGED_CRITICAL_BAR = 0.05


def rung_problems(rows) -> list[str]:
    """Why the rungs (or the runs of a V* search) cannot back a label: a run that did not complete
    or fails its own checks, or settings and speed outside what the studies cover at resolution 12
    or more (``settings_reliability``; files older than the key read as their own label)."""
    why = []
    for r in rows:
        tag = f"resolution {r.get('resolution')} at V/Vc {float(r['velocity_nd']):.4g}"
        if r.get("status", "completed") != "completed":
            why.append(f"{tag} {r['status']}")
            continue
        if r.get("checks_failed"):
            why.append(f"{tag} fails its checks ({'; '.join(r['checks_failed'])})")
        if r.get("settings_reliability", r.get("reliability")) == "unvalidated":
            why.append(f"{tag}: {r.get('settings_note') or r.get('reliability_note', 'outside the studies')}")
    return why


def ladder_label(rows, fm: dict, counts: dict) -> tuple[str, str]:
    """(reliability, note) of a ladder: ``unvalidated`` where a rung fails (``rung_problems``);
    otherwise ``converged`` where the F_m bar is within CONVERGED_BAR and every rung gives the
    same peak count, ``indicative`` where not."""
    bad = rung_problems(rows)
    if bad:
        return "unvalidated", "a rung cannot back the bar: " + "; ".join(bad)
    agree = len(set(counts.values())) == 1
    within = fm.get("uncertainty") is not None and fm["uncertainty"] <= CONVERGED_BAR * abs(fm["value"])
    if within and agree:
        return "converged", (f"the F_m bar is within {100 * CONVERGED_BAR:.0f} % and every resolution of the "
                             "ladder gives the same peak count")
    why = []
    if fm.get("uncertainty") is not None and not within:
        why.append(f"the F_m bar is {100 * fm['uncertainty'] / abs(fm['value']):.1f} % (> {100 * CONVERGED_BAR:.0f} %)")
    if not agree:
        why.append("the peak count changes along the ladder")
    return "indicative", "; ".join(why)


def replica_noise(values_by_rung: list[list[float]]) -> tuple[list[float], list[float]]:
    """The mean of each rung's replicas and its standard deviation (of the mean), from the spread
    pooled over every rung (the lattice's seed-to-seed scatter, taken as one figure for the
    ladder): (means, noise). One replica a rung gives no noise (zeros)."""
    means = [float(np.mean(v)) for v in values_by_rung]
    k = [len(v) for v in values_by_rung]
    dof = sum(n - 1 for n in k)
    if dof <= 0:
        return means, [0.0] * len(means)
    pooled = math.sqrt(sum(float(np.sum((np.asarray(v) - m) ** 2)) for v, m in zip(values_by_rung, means)) / dof)
    return means, [pooled / math.sqrt(n) for n in k]


#: what a ladder stopped at each rung's first peak fits (``--until first-peak``)
FIRST_PEAK_QUANTITIES = {
    "first_peak_force_nd": lambda s: s["first_peak_force_nd"],
    "first_peak_time_nd": lambda s: s["first_peak_time_nd"],
}


def run_ladder(scene_text: str, scene, resolutions, folder: Path, overrides=(), workers=1, scheduler=None,
               replicas: int = 1, until: str = "rebound") -> dict:
    """One impact at each resolution of a ladder (in parallel, resumable, every run file in
    ``folder``), each of LADDER_QUANTITIES fitted against h = R / resolution
    (gelparticles.errorbar.fit). Returns {"scene", "velocity_nd", "error_bar" {quantity: fit},
    "n_peaks_by_resolution", "reliability", "reliability_note", "runs", "folder"}: ``converged``
    where the F_m bar is at most CONVERGED_BAR of F_m and every rung completed with the same peak
    count."""
    from .errorbar import fit
    s0 = int(scene.lattice.seed)
    seeds = [None] if replicas <= 1 else [s0 + k for k in range(replicas)]
    # finest first: the rung that sets the wall time starts first
    points = [{"velocity_nd": scene.velocity_nd, "resolution": int(r), "seed": sd}
              for r in sorted(resolutions, reverse=True) for sd in seeds]
    rows = execute(scene_text, points, folder, scene.name, list(overrides), workers=workers, scheduler=scheduler,
                   until=until)
    rows.sort(key=lambda r: (r["resolution"], r.get("swept_seed") or 0))
    res = sorted({int(r["resolution"]) for r in rows})
    quantities = FIRST_PEAK_QUANTITIES if until == "first-peak" else LADDER_QUANTITIES
    absent = [f"resolution {r['resolution']} {r['status']}" for r in rows if r.get("status") != "completed"]
    absent += [f"resolution {r['resolution']}: {why}" for r in rows if r.get("status") == "completed"
               for q, why in (r.get("absent") or {}).items() if q == next(iter(quantities))]
    by_rung = {q: [[get(r) for r in rows if r["resolution"] == n] for n in res]
               for q, get in quantities.items()} if not absent else {}
    h = [scene.ball.radius / n for n in res]
    bars = {}
    for q in quantities:
        if absent:      # a rung that did not complete has none of these figures (absent, with the reason)
            bars[q] = {"error": "absent: " + ", ".join(absent)}
            continue
        try:
            vals = by_rung[q]
            if replicas > 1:
                means, noise = replica_noise(vals)
                bars[q] = fit(h, means, res, noise=noise)
                bars[q]["replicas"] = replicas
                bars[q]["replica_values"] = vals
            else:
                bars[q] = fit(h, [v[0] for v in vals], res)
        except ValueError as err:
            bars[q] = {"error": str(err)}
    counts = {}
    for r in rows:
        n = int(r["n_peaks"]) if r.get("n_peaks") is not None else None
        counts.setdefault(int(r["resolution"]), n)
        if counts[int(r["resolution"])] != n:          # replicas that disagree on the count
            counts[int(r["resolution"])] = None
    fm = bars[next(iter(quantities))]
    rel, note = ladder_label(rows, fm, counts)
    return {"scene": scene.name, "velocity_nd": scene.velocity_nd, "error_bar": bars,
            "n_peaks_by_resolution": counts, "reliability": rel, "reliability_note": note,
            "replicas": int(replicas), "seeds": [sd for sd in seeds if sd is not None] or [s0], "until": until,
            "runs": rows, "folder": str(folder)}
