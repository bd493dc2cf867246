"""The benchmark commands' inputs stay in step with the studies (speed itself is never asserted)."""
from gelparticles import bench

def test_time_to_answer_runs_both_ladders():
    # `bench --time-to-answer` times (a) run --error-bar at V/Vc = 1.5 and (b) sweep --find-critical
    # --error-bar, on the ladder asked for, and reports their widths (tiny ladder: the timings mean
    # nothing here, what each answer carries does)
    out = bench.time_to_answer(workers=1, ladder="3,4")
    assert out["ladder"] == [3, 4] and out["error_bar_wall_s"] > 0 and out["critical_velocity_wall_s"] > 0
    assert out["peak_force_uncertainty_nd"] >= 0 and out["peak_force_nd"] > 0
    assert out["peak_force_uncertainty_fraction"] == out["peak_force_uncertainty_nd"] / out["peak_force_nd"]
    assert (out["critical_velocity_nd"] is None) == (out["critical_velocity_open_at"] is not None)


def test_time_to_answer_reports_the_rungs_as_the_fit_read_them(monkeypatch):
    # a late-hill ladder's rungs are its crossings (sweep.critical_fit): the bench reports those,
    # the finest being the answer's centre, and says so; the bisection is a synthetic depth
    # 0.05 + 0.5 (V - V*(h)) with V*(h) = 1.10 + 0.4 (h/R)^2 (no simulation)
    import math

    from gelparticles import sweep
    true = {r: 1.10 + 0.4 / r ** 2 for r in (6, 8)}

    def fake(text, pts, *a, **k):
        return [{"velocity_nd": p["velocity_nd"], "resolution": p["resolution"], "status": "completed",
                 "late_hill_prominence": 0.05 + 0.5 * (p["velocity_nd"] - true[p["resolution"]])
                 + 0.002 * math.sin(4000.0 * p["velocity_nd"])} for p in pts]
    monkeypatch.setattr(sweep, "execute", fake)
    out = bench.time_to_answer(workers=2, error_bar=False, ladder="6,8")
    assert out["critical_velocity_rung_value"] == "crossing"
    assert out["critical_velocity_by_resolution"][8] == out["critical_velocity_nd"]
    assert all(abs(out["critical_velocity_by_resolution"][r] - true[r]) < 0.01 for r in (6, 8))


def test_profile_accounts_for_the_step():
    p = bench.profile_case(4, repeats=1, calls=2)
    names = [r["piece"] for r in p["pieces"]]
    assert "term neo-hookean: apply" in names and "term ground: apply" in names
    assert p["step_ms"] > 0 and 0.0 <= p["outside_share"] <= 1.0
    assert all(r["ms_per_step"] >= 0 for r in p["pieces"])


def test_bench_vs_lammps_runs_or_says_why(capsys):
    # the comparison is optional: without LAMMPS (PyPI `lammps` with PERI) it is skipped with the
    # reason, never a traceback (it once failed on a moved import)
    # where LAMMPS is installed (the extra 'lammps': .ci/run installs it in a step of its own), the
    # comparison must give a row a case, each with its speed ratio
    import json

    from gelparticles import cli
    from gelparticles.lammps_bench import lammps_available
    assert cli.main(["bench", "--particles", "500", "--repeats", "1", "--vs-lammps", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    if lammps_available() is not None:
        assert "skipped" in d["lammps"]
        return
    rows = d["lammps"]["cases"]
    assert len(rows) == len(d["cases"]) and all("error" not in r for r in rows), rows
    assert all(r["speed_ratio_gelparticles_over_lammps"] > 0 and r["particles"] == c["particles"]
               for r, c in zip(rows, d["cases"]))


def test_bench_vs_lammps_on_the_shells_points_and_the_impacts(capsys):
    # LAMMPS reads the shells' points (each with its own volume): the bare step on them, and with
    # --impact the impact's own lattice, LAMMPS's row holding the same atoms as gelparticles' case
    import json

    from gelparticles import cli
    from gelparticles.lammps_bench import lammps_available
    assert cli.main(["bench", "--particles", "500", "--repeats", "1", "--points", "shells", "--vs-lammps",
                     "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert all(c["points"] == "shells" for c in d["cases"])
    assert cli.main(["bench", "--impact", "--resolution", "4", "--threads", "1", "--repeats", "1", "--vs-lammps",
                     "--json"]) == 0
    imp = json.loads(capsys.readouterr().out)
    if lammps_available() is not None:
        assert "skipped" in d["lammps"] and "skipped" in imp["lammps"]
        return
    for rows, cases, timed in ((d["lammps"]["cases"], d["cases"], "step"), (imp["lammps"]["cases"], imp["impact"], "impact")):
        assert len(rows) == len(cases) and all("error" not in r for r in rows), rows
        for r, c in zip(rows, cases):
            assert r["points"] == "shells" and r["particles"] == c["particles"] and r["gelparticles_timed"] == timed
            assert r["speed_ratio_gelparticles_over_lammps"] > 0


def test_bench_impact_times_what_users_run(capsys):
    # `bench --impact`: whole default impacts (shells, contact, observables, guards, adaptive step)
    # on each thread count; the particle-steps per second count the stepping only (timings mean
    # nothing at this size: what each row carries does)
    import json

    from gelparticles import cli
    from gelparticles.threads import available_cores
    counts = "1,2" if len(available_cores()) >= 2 else "1"
    assert cli.main(["bench", "--impact", "--resolution", "4", "--threads", counts, "--repeats", "1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    rows = d["impact"]
    assert [r["threads"] for r in rows] == [int(c) for c in counts.split(",")]
    for r in rows:
        assert r["status"] == "completed" and r["steps"] > 100 and r["stepping_s"] <= r["wall_s"]
        assert r["particle_steps_per_s"] == r["particles"] * r["steps"] / r["stepping_s"]
    # a count outside 1 to the cores: one line, exit 2
    assert cli.main(["bench", "--impact", "--threads", "0"]) == 2
    assert "--threads 0: 0 is not between 1 and the" in capsys.readouterr().err

