"""Sweeps: summary table, resumption, parallel and Dask paths, critical-velocity bisection."""
import csv
import math
import json
import subprocess
import sys

import h5py
import pytest

from conftest import CLI

from gelparticles import sweep

SCENE = """name = "tiny"
[ball]
gel = "A10B4"
[impact]
velocity_ratio = 0.5
[lattice]
resolution = 3
"""


@pytest.mark.slow
def test_sweep_summary_and_resume(tmp_path):
    pts = sweep.grid([0.3, 1.2])
    rows = sweep.execute(SCENE, pts, tmp_path, "tiny", workers=2)
    sweep.write_summary(rows, tmp_path)
    assert [r["velocity_nd"] for r in rows] == [0.3, 1.2]
    assert all(r["status"] == "completed" and not r["reused"] for r in rows)
    with open(tmp_path / "summary.csv") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == 2 and {"velocity_nd", "peak_force_nd", "classification", "n_peaks"} <= set(table[0])
    with h5py.File(tmp_path / "summary.h5") as f:
        assert f["runs/velocity_nd"][()].tolist() == [0.3, 1.2]
    # re-running recomputes nothing that was complete
    again = sweep.execute(SCENE, pts, tmp_path, "tiny", workers=1)
    assert all(r["reused"] for r in again)
    assert [r["peak_force_nd"] for r in again] == [r["peak_force_nd"] for r in rows]
    # a file run from another scene (here another Poisson ratio) is not taken for this one
    other = sweep.execute(SCENE, pts[:1], tmp_path, "tiny", overrides=["ball.poissons_ratio=0.49"], workers=1)
    assert not other[0]["reused"]
    assert other[0]["peak_force_nd"] != rows[0]["peak_force_nd"]
    # a change of the analysis only (the peak bar) re-analyses the stored run instead of re-running it
    bar = sweep.execute(SCENE, pts[1:], tmp_path, "tiny", overrides=["analysis.prominence=0.99"], workers=1)
    assert bar[0]["reused"] and bar[0]["wall_time_s"] == rows[1]["wall_time_s"]
    assert bar[0]["n_peaks"] == 1
    # a file made by other code (another commit, version, point generator or seed in its provenance)
    # is never reused, even when its stored scene matches the current one after normalisation
    import h5py as _h5

    fresh = sweep.execute(SCENE, pts[:1], tmp_path, "tiny", workers=1)   # this scene's file again
    assert not fresh[0]["reused"] and sweep.execute(SCENE, pts[:1], tmp_path, "tiny", workers=1)[0]["reused"]
    f0 = fresh[0]["file"]
    with _h5.File(f0, "r+") as f:
        f["parameters"].attrs["provenance_git_commit"] = "0" * 40
    stale = sweep.execute(SCENE, pts[:1], tmp_path, "tiny", workers=1)
    assert not stale[0]["reused"]
    with _h5.File(f0, "r") as f:
        from gelparticles.provenance import provenance
        from gelparticles.scene import Scene

        want = provenance(Scene.from_toml_text(SCENE))
        assert f["parameters"].attrs["provenance_git_commit"] == want["git_commit"]
        assert f["parameters"].attrs["provenance_points"] == want["points"] == "shells"


def test_killed_run_is_not_a_result(tmp_path):
    # a run killed mid-write leaves only a temporary file; re-running computes it
    (tmp_path / ".tiny_v0.3.h5.partial-123-abcd").write_bytes(b"half")
    rows = sweep.execute(SCENE, sweep.grid([0.3]), tmp_path, "tiny")
    assert not rows[0]["reused"]


@pytest.mark.slow
def test_cli_sweep_kill_and_resume(tmp_path):
    out = tmp_path / "sw"
    cmd = [*CLI, "sweep", "scenes/fig2a_A10B30_2.0ms.toml",
           "--velocity-ratio", "0.2,0.6", "--set", "lattice.resolution=3", "--out", str(out), "--json", "--workers", "1"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert len(d["runs"]) == 2 and d["affine_critical_velocity_nd"] == pytest.approx(0.65, abs=1e-3)
    files = sorted(out.glob("*.h5"))
    # delete one result (as if the sweep had been killed before it): only that one is recomputed
    victim = [f for f in files if "v0.6" in f.name][0]
    victim.unlink()
    p = subprocess.run(cmd, capture_output=True, text=True)
    d2 = json.loads(p.stdout)
    reused = {r["velocity_nd"]: r["reused"] for r in d2["runs"]}
    assert reused == {0.2: True, 0.6: False}


@pytest.mark.slow
def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        rows = sweep.execute(SCENE, sweep.grid([0.4, 0.9]), tmp_path, "tiny", scheduler=client)
    assert [r["status"] for r in rows] == ["completed", "completed"]
    assert len(list(tmp_path.glob("tiny_v*.h5"))) == 2


def test_find_critical_brackets_the_classification(tmp_path, monkeypatch):
    # a synthetic sweep (no simulation): classification switches at V/Vc = 0.7
    def fake_execute(text, points, out_dir, name, overrides=(), workers=1, scheduler=None, progress=False,
                     on_row=None):
        return [{"velocity_nd": p["velocity_nd"],
                 "classification": "double" if p["velocity_nd"] > 0.7 else ("shoulder" if p["velocity_nd"] > 0.6 else "single")}
                for p in points]
    monkeypatch.setattr(sweep, "execute", fake_execute)
    out = sweep.find_critical(SCENE, [0.3, 0.5, 1.0, 2.0], tmp_path, "tiny", workers=2, refine=4)
    assert abs(out["critical_velocity_nd"] - 0.7) <= out["critical_velocity_uncertainty_nd"]
    assert out["critical_velocity_uncertainty_nd"] < 0.02
    assert out["shoulder_velocity_nd"] is not None and 0.6 < out["shoulder_velocity_nd"] <= 0.7
    # refined to a bracket width instead of a round count
    w = sweep.find_critical(SCENE, [0.5, 0.8, 1.1, 1.5], tmp_path, "tiny", workers=2, width=0.04)
    lo, hi = w["bracket_nd"]
    assert hi - lo <= 0.04 and lo <= 0.7 < hi


@pytest.mark.slow
def test_a_sweep_never_overwrites_another_sweep(tmp_path):
    # the runs of a folder belong to one scene and one set of --set values (sweep.json); a sweep of
    # other values into it is refused in one line, the first sweep's files untouched; --overwrite
    # lets it replace them
    import subprocess
    from conftest import CLI
    out = tmp_path / "sw"
    base = [*CLI, "sweep", "scenes/fig2a_A10B30_2.0ms.toml", "--velocity-ratio", "0.3", "--workers", "1",
            "--out", str(out), "--json"]
    p = subprocess.run([*base, "--set", "lattice.resolution=3"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    files = sorted(out.glob("*.h5"))
    stamp = {f: f.stat().st_mtime_ns for f in files}
    p2 = subprocess.run([*base, "--set", "lattice.resolution=4"], capture_output=True, text=True)
    assert p2.returncode == 2 and "Traceback" not in p2.stderr and "--overwrite" in p2.stderr
    assert {f: f.stat().st_mtime_ns for f in files} == stamp
    # the same values resume (nothing re-run)
    p3 = subprocess.run([*base, "--set", "lattice.resolution=3"], capture_output=True, text=True)
    assert p3.returncode == 0 and all(r["reused"] for r in json.loads(p3.stdout)["runs"])
    p4 = subprocess.run([*base, "--set", "lattice.resolution=4", "--overwrite"], capture_output=True, text=True)
    assert p4.returncode == 0, p4.stderr
    assert json.loads(p4.stdout)["runs"][0]["resolution"] == 4


@pytest.mark.slow
@pytest.mark.parametrize("signame, status", [("SIGINT", 130), ("SIGTERM", 143)])
def test_an_interrupted_sweep_keeps_its_rows(tmp_path, signame, status):
    # rows go to stdout as the runs finish (flushed), so a redirected sweep keeps them; SIGINT ends
    # the sweep with a last line saying so, the finished runs in the summary, and exit status 130
    import signal
    import subprocess
    import time
    from conftest import CLI
    out = tmp_path / "sw"
    cmd = [*CLI, "sweep", "scenes/fig2a_A10B30_2.0ms.toml", "--velocity-ratio", "0.3,0.5,0.7,0.9,1.1,1.3",
           "--workers", "1", "--set", "lattice.resolution=6", "--out", str(out)]
    # the child takes SIGINT as a user's Ctrl-C even where the test runner was started with SIGINT
    # ignored (a background job of a non-interactive shell), which a child would inherit
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    while len(lines) < 2:                   # the header, then the first finished run
        line = p.stdout.readline()
        assert line, "the sweep ended early: " + p.stderr.read()
        lines.append(line)
    time.sleep(0.5)
    p.send_signal(getattr(signal, signame))
    rest, err = p.communicate(timeout=120)
    assert p.returncode == status and "Traceback" not in err
    last = rest.strip().splitlines()[-1]
    assert last.startswith(f"interrupted by {signame}: ") and "resumes" in last
    assert (out / "summary.csv").exists()
    # the run the signal cut short keeps its file, marked interrupted; a signal that lands between
    # two runs (or while a finished run is written, which it waits for) cuts none, and every file
    # is then a finished run's
    from gelparticles.io import read_result
    files = [read_result(f) for f in out.glob("*.h5") if f.name != "summary.h5"]
    assert files and all(rf.status in ("completed", "interrupted") for rf in files)
    assert all(signame in rf.status_message for rf in files if rf.status == "interrupted")
    assert sum(rf.status == "completed" for rf in files) >= 1


def test_sweep_rows_carry_their_provenance(tmp_path):
    from gelparticles import sweep
    from gelparticles.provenance import provenance
    from gelparticles.scene import Scene
    text = open("scenes/fig2a_A10B30_2.0ms.toml").read()
    rows = sweep.execute(text, [{"velocity_nd": 0.3}], tmp_path, "p", ["lattice.resolution=3"], workers=1)
    sweep.write_summary(rows, tmp_path)
    want = provenance(Scene.from_toml_text(text, ["lattice.resolution=3"]))
    assert rows[0]["provenance"] == want
    assert sweep.read_summary(tmp_path / "summary.h5")[0]["provenance"] == want


def test_find_critical_reports_every_crossing(monkeypatch, tmp_path):
    # a verdict that is not monotone in V (double at 0.4-0.6, single at 0.8, double from 1.2): the
    # result lists every change and says the count is not monotone; none is dropped silently
    cls = {0.2: "single", 0.4: "double", 0.6: "double", 0.8: "single", 1.0: "single", 1.2: "double"}

    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "classification": cls.get(round(p["velocity_nd"], 6),
                 "double" if p["velocity_nd"] > 0.3 else "single")} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.find_critical("", sorted(cls), tmp_path, "x", refine=0)
    assert out["crossings_nd"] == [[0.2, 0.4], [0.6, 0.8], [1.0, 1.2]]
    assert out["monotone_in_velocity"] is False


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_the_bracket_is_as_narrow_on_any_number_of_workers(monkeypatch, tmp_path, workers):
    # bisection to a bracket width (V/Vc): the workers only parallelise each round, the final
    # bracket is at most the width asked for and holds the true boundary (here 1.113)
    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "classification": "double" if p["velocity_nd"] > 1.113 else "single"}
                for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.find_critical("", [0.5, 0.8, 1.1, 1.5], tmp_path, "x", workers=workers, width=0.04)
    lo, hi = out["bracket_nd"]
    assert hi - lo <= 0.04 and lo <= 1.113 < hi
    assert out["critical_velocity_uncertainty_nd"] <= 0.02


def test_critical_ladder_extrapolates_a_known_limit(monkeypatch, tmp_path):
    # a synthetic V*(h) = 1.10 + 0.4 (h/R)^2 at resolutions 6, 8, 12 (no simulation): the ladder
    # bisects each rung to the bracket width, seeds the finer rungs from the coarser V*, and its bar
    # V* +- u holds the limit 1.10 with u no wider than the fit needs plus the widest half-bracket
    R = 0.025
    true = {r: 1.10 + 0.4 / r ** 2 for r in (6, 8, 12)}

    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "resolution": p["resolution"],
                 "classification": "double" if p["velocity_nd"] > true[p["resolution"]] else "single"} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.critical_ladder("", [0.5, 0.8, 1.1, 1.5], tmp_path, "x", [12, 6, 8], R, workers=2, width=0.01)
    assert out["resolutions"] == [6, 8, 12] and out["open_at"] is None
    for r, b in out["by_resolution"].items():
        lo, hi = b["bracket_nd"]
        assert hi - lo <= 0.01 and lo <= true[r] < hi
    v, u = out["critical_velocity_nd"], out["critical_velocity_uncertainty_nd"]
    assert abs(v - 1.10) <= u
    assert u <= out["discretisation_uncertainty_nd"] + out["bracket_half_width_nd"] + 1e-12
    assert out["bracket_half_width_nd"] <= 0.005
    # the finer rungs start next to the coarser V*: far fewer runs than a fresh grid each
    assert len([r for r in out["runs"] if r["resolution"] == 12]) <= 8      # a fresh grid takes 12


def test_critical_ladder_says_where_it_finds_no_bracket(monkeypatch, tmp_path):
    # every run single at resolution 8: the ladder stops there and says so, no V* is made up
    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "resolution": p["resolution"],
                 "classification": "double" if (p["resolution"] == 6 and p["velocity_nd"] > 1.0) else "single"}
                for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.critical_ladder("", [0.5, 0.8, 1.1, 1.5], tmp_path, "x", [6, 8], 0.025, width=0.04)
    assert out["open_at"] == 8 and out["critical_velocity_nd"] is None


def test_the_late_hill_rule_ignores_the_first_hills_maxima(monkeypatch, tmp_path):
    # rule "late-hill": two peaks where the late hill is >= 5 % of max F deep, whatever the 5 % rule
    # counts on the first hill (a false "double" window at 0.86-0.90 here); the bisection finds the
    # late hill's 5 % depth, 0.05 at V/Vc = 1.1 for a depth growing as 0.5 (V - 1)
    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "late_hill_prominence": max(0.0, 0.5 * (p["velocity_nd"] - 1.0)),
                 "classification": "double" if 0.86 <= p["velocity_nd"] <= 0.90 else "single"} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.find_critical("", [0.5, 0.88, 1.0, 1.5], tmp_path, "x", width=0.01, rule="late-hill")
    lo, hi = out["bracket_nd"]
    assert lo <= 1.1 <= hi and hi - lo <= 0.01 and out["rule"] == "late-hill" and out["monotone_in_velocity"]
    with pytest.raises(ValueError):
        sweep.find_critical("", [0.5, 1.5], tmp_path, "x", rule="dips")


def test_the_late_hill_rule_reads_each_runs_bar(monkeypatch, tmp_path):
    # a run's late_hill_bar (analysis.prominence) sets what the late-hill rule counts: the same
    # depths 0.5 (V - 1) cross a bar of 0.02 at V/Vc = 1.04 instead of 0.05's 1.1
    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "late_hill_prominence": max(0.0, 0.5 * (p["velocity_nd"] - 1.0)),
                 "late_hill_bar": 0.02} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    lo, hi = sweep.find_critical("", [0.5, 0.88, 1.0, 1.5], tmp_path, "x", width=0.01, rule="late-hill")["bracket_nd"]
    assert lo <= 1.04 <= hi and hi - lo <= 0.01


def test_a_run_that_did_not_complete_never_counts_in_a_bracket(monkeypatch, tmp_path):
    # the run at 1.1 was stopped by a guard (its classification would have said double): the
    # bracket is drawn between completed runs, so it stays 0.8-1.5 and says which run did not count
    def fake(text, pts, *a, **k):
        out = []
        for p in pts:
            v = p["velocity_nd"]
            if abs(v - 1.1) < 1e-9:
                out.append({"velocity_nd": v, "classification": "double", "status": "stopped_by_guard"})
            else:
                out.append({"velocity_nd": v, "classification": "double" if v > 1.2 else "single", "status": "completed"})
        return out
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.find_critical("", [0.5, 0.8, 1.1, 1.5], tmp_path, "x", refine=0)
    assert out["bracket_nd"] == [0.8, 1.5] and out["not_counted_nd"] == [1.1]
    from gelparticles.cli.sweep import _single_reliability
    assert "did not complete" in _single_reliability(out, 12)["reliability_note"]


def test_a_ladder_label_is_earned_by_its_rungs():
    from gelparticles.sweep import ladder_label
    ok = {"velocity_nd": 0.3, "status": "completed", "checks_failed": [], "settings_reliability": "converged"}
    fm = {"value": 1.0, "uncertainty": 0.01}
    rows = [dict(ok, resolution=r) for r in (12, 16, 20)]
    assert ladder_label(rows, fm, {12: 1, 16: 1, 20: 1})[0] == "converged"
    assert ladder_label(rows, dict(fm, uncertainty=0.05), {12: 1, 16: 1, 20: 1})[0] == "indicative"
    # a rung outside the studied settings, or one that fails its checks, voids the ladder's label
    for bad in (dict(ok, resolution=20, settings_reliability="unvalidated", reliability_note="nu 0.45"),
                dict(ok, resolution=20, checks_failed=["energy_error = 0.02"]),
                dict(ok, resolution=20, status="stopped_by_guard")):
        rel, note = ladder_label(rows[:2] + [bad], fm, {12: 1, 16: 1, 20: 1})
        assert rel == "unvalidated" and "resolution 20" in note


def test_critical_ladder_with_replicas_takes_the_seeds_spread(monkeypatch, tmp_path):
    # V*(h, seed) = 1.10 + 0.4 (h/R)^2 + 0.02 (-1)^seed: two seeds a rung; the rung's V* is their
    # mean, and the bar carries their spread (it holds 1.10 and is wider than without replicas)
    R = 0.025

    def vstar(res, seed):
        return 1.10 + 0.4 / res ** 2 + 0.02 * (-1) ** seed

    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "resolution": p["resolution"], "status": "completed",
                 "classification": "double" if p["velocity_nd"] > vstar(p["resolution"], p.get("seed", 0)) else "single"}
                for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.critical_ladder("", [0.5, 0.8, 1.1, 1.5], tmp_path, "x", [6, 8, 12], R, width=0.01, replicas=2)
    assert out["replicas"] == 2 and out["open_at"] is None
    for r, b in out["by_resolution"].items():
        assert len(b["replica_values"]) == 2 and b["replica_values"][0] > b["replica_values"][1]
        assert (tmp_path / f"res{r}_seed0").is_dir() and (tmp_path / f"res{r}_seed1").is_dir()
    assert abs(out["critical_velocity_nd"] - 1.10) <= out["critical_velocity_uncertainty_nd"]
    assert min(out["noise_nd"]) > 0.01          # the seeds' spread (0.02 either side), of a mean of 2


def _rough_depth(v, v_star, slope=0.5):
    # a late hill's depth that rises through the 0.05 bar at v_star, with a deterministic roughness
    # of +-0.002 (a lattice's, ~ the recorded residuals of 0.001-0.004): nothing is random
    return 0.05 + slope * (v - v_star) + 0.002 * math.sin(4000.0 * v)


def test_the_late_hill_crossing_is_fitted_to_the_depths(monkeypatch, tmp_path):
    # depth = 0.05 + 0.5 (V - 1.1): the line through the depths near the bracket crosses the bar at
    # 1.1 exactly (to rounding), where the bracket only says within its half width
    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "status": "completed",
                 "late_hill_prominence": 0.05 + 0.5 * (p["velocity_nd"] - 1.1)} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.find_critical("", [0.5, 0.8, 1.05, 1.5], tmp_path, "x", workers=2, width=0.04, rule="late-hill")
    c = out["crossing"]
    assert abs(c["velocity_nd"] - 1.1) < 1e-9 and c["runs"] >= 3 and abs(c["slope"] - 0.5) < 1e-9
    assert c["uncertainty_nd"] == pytest.approx(0.0, abs=1e-9)
    assert out["critical_velocity_uncertainty_nd"] > 5e-3      # the bracket's half width
    # with the roughness the root's standard deviation holds it: |V0 - 1.1| <= 2 sd, and the sd is
    # the size the roughness gives (0.002 / 0.5 = 0.004 in V, over >= 3 runs), not the bracket's
    def rough(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "status": "completed",
                 "late_hill_prominence": _rough_depth(p["velocity_nd"], 1.1)} for p in pts]
    monkeypatch.setattr(sweep, "execute", rough)
    c = sweep.find_critical("", [0.5, 0.8, 1.05, 1.5], tmp_path, "y", workers=2, width=0.04, rule="late-hill")["crossing"]
    assert abs(c["velocity_nd"] - 1.1) <= 2.0 * c["uncertainty_nd"] and 0.0 < c["uncertainty_nd"] < 0.02
    # no crossing with the peaks rule (a class has no depth), with too few runs near the change,
    # with a depth that falls as V rises, or with a root beyond the runs' speeds (a rough line)
    assert sweep.crossing_fit([{"velocity_nd": 1.0, "late_hill_prominence": 0.0},
                               {"velocity_nd": 1.2, "late_hill_prominence": 0.1}]) is None
    assert sweep.crossing_fit([{"velocity_nd": v, "late_hill_prominence": d} for v, d in
                               ((1.0, 0.04), (1.02, 0.06), (1.04, 0.03))]) is None
    assert sweep.crossing_fit([{"velocity_nd": v, "late_hill_prominence": d} for v, d in
                               ((1.0, 0.049), (1.02, 0.0505), (1.04, 0.0492))]) is None
    assert sweep.crossing_fit([{"velocity_nd": v, "late_hill_prominence": d} for v, d in     # a flat line
                               ((1.0, 0.04), (1.02, 0.06), (1.04, 0.04))]) is None


def test_a_late_hill_ladder_fits_the_crossings(monkeypatch, tmp_path):
    # V*(h) = 1.10 + 0.4 (h/R)^2 at resolutions 6, 8, 12, each rung's depth rough (+-0.002): the
    # ladder's rungs are the crossings, each with its pooled standard deviation as noise; the bar
    # holds 1.10 and, with no half bracket added, is narrower than the bracket-centre ladder's
    R = 0.025
    true = {r: 1.10 + 0.4 / r ** 2 for r in (6, 8, 12)}

    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "resolution": p["resolution"], "status": "completed",
                 "late_hill_prominence": _rough_depth(p["velocity_nd"], true[p["resolution"]])} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = sweep.critical_ladder("", [0.5, 0.8, 1.1, 1.5], tmp_path, "x", [6, 8, 12], R, workers=2, width=0.04,
                                rule="late-hill")
    assert out["rung_value"] == "crossing" and out["crossing_pooled_dof"] >= 3
    for r, v in zip(out["resolutions"], out["crossing_nd"]):
        sd = out["by_resolution"][r]["crossing"]["uncertainty_nd"]
        assert abs(v - true[r]) <= 0.01 and (sd is None or abs(v - true[r]) <= 2 * sd + 1e-12)
    v, u = out["critical_velocity_nd"], out["critical_velocity_uncertainty_nd"]
    assert v == out["crossing_nd"][-1] and abs(v - 1.10) <= u
    assert u == out["discretisation_uncertainty_nd"]
    # the same rungs read as their brackets' centres (the peaks rule's way) take the half bracket too
    by = {r: {k: b for k, b in out["by_resolution"][r].items() if k != "crossing"} for r in out["resolutions"]}
    old = sweep.critical_fit(by, out["resolutions"], R)
    assert old["rung_value"] == "bracket centre" and u < old["critical_velocity_uncertainty_nd"]


@pytest.mark.slow
def test_run_error_bar_on_a_dask_cluster(tmp_path):
    # `run --error-bar --scheduler ADDRESS`: the ladder's runs go to the cluster's workers and give
    # the same rows as on local processes (one thread a run either way: run.threads = 1)
    distributed = pytest.importorskip("dask.distributed")
    base = [*CLI, "run", "scenes/fig2c_A10B4_3.0ms.toml", "--error-bar", "--resolution", "3,4", "--json",
            "--set", "run.threads=1"]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        p = subprocess.run([*base, "--scheduler", cl.scheduler_address, "--out", str(tmp_path / "d.h5")],
                           capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    q = subprocess.run([*base, "--workers", "2", "--out", str(tmp_path / "l.h5")], capture_output=True, text=True)
    assert q.returncode == 0, q.stderr
    d, loc = json.loads(p.stdout), json.loads(q.stdout)
    assert sorted(r["resolution"] for r in d["runs"]) == [3, 4]
    assert all(r["status"] == "completed" for r in d["runs"])
    assert d["error_bar"]["peak_force_nd"]["value"] == loc["error_bar"]["peak_force_nd"]["value"]
    assert len(list((tmp_path / "d_ladder").glob("*.h5"))) == 2


def test_a_scheduler_that_does_not_answer_is_refused_in_one_line(tmp_path, monkeypatch, capsys):
    # --scheduler is checked before any folder is made: no Dask extra, or nothing listening at the
    # address, is a one-line error naming the flag and the address, exit status 2
    from gelparticles import cli
    from gelparticles.cli import common
    monkeypatch.setattr(common, "SCHEDULER_TIMEOUT_S", 1)
    scene = "scenes/fig2c_A10B4_3.0ms.toml"
    for argv in (["sweep", scene, "--velocity-ratio", "0.5", "--out", str(tmp_path / "s")],
                 ["run", scene, "--error-bar", "--resolution", "3,4", "--out", str(tmp_path / "r.h5")]):
        pytest.importorskip("dask.distributed")
        assert cli.main([*argv, "--scheduler", "tcp://127.0.0.1:9"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "--scheduler tcp://127.0.0.1:9" in err[0], err
        monkeypatch.setitem(sys.modules, "dask.distributed", None)       # the extra not installed
        assert cli.main([*argv, "--scheduler", "tcp://127.0.0.1:9"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "pip install 'gelparticles[dask]'" in err[0], err
        monkeypatch.delitem(sys.modules, "dask.distributed")
    assert not list(tmp_path.iterdir())
    # a single run has nothing to hand out: --workers and --scheduler are refused without --error-bar
    assert cli.main(["run", scene, "--workers", "2"]) == 2
    assert "--workers 2: only with --error-bar" in capsys.readouterr().err


def test_a_ladder_is_refused_before_its_first_run_where_a_rung_would_be(tmp_path, capsys):
    # resolution 28 at lattice.seed 0 has a negative bond weight (gelparticles/data/bond_weights.json):
    # a ladder that holds it is refused in one line before any folder is made, not after its coarser
    # rungs have run
    from gelparticles import cli
    out = tmp_path / "v"
    assert cli.main(["sweep", "scenes/fig2c_A10B4_3.0ms.toml", "--find-critical", "--error-bar", "--rule", "late-hill",
                     "--resolution", "20,24,28", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bond weight" in err[0] and "resolution 28" in err[0], err
    assert not out.exists()
