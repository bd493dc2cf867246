"""The command-line contract (subprocess where exit codes and streams matter)."""
import json
import subprocess
import sys

import pytest

from conftest import CLI

from gelparticles.reduced import critical_state


def run(*args):
    return subprocess.run([*CLI, *args], capture_output=True, text=True)


@pytest.mark.slow
def test_models_json_contract():
    p = run("models", "--velocity-ratio", "0.3,1.5", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert [r["velocity_nd"] for r in out["results"]] == [0.3, 1.5]
    r0, r1 = out["results"]
    for key in ("peak_force_nd", "max_indentation_nd", "deformation_time_nd", "contact_time_nd"):
        assert isinstance(r0["hertz"][key], float)
    for key in ("peak_force_nd", "n_peaks", "peak_times_nd", "contact_time_nd", "alpha_min"):
        assert key in r0["affine"]
    assert isinstance(r0["affine"]["n_peaks"], int)
    assert r0["affine"]["n_peaks"] == 1 and r1["affine"]["n_peaks"] == 2
    assert out["critical"]["velocity_nd"] == pytest.approx(critical_state().velocity_nd)


@pytest.mark.slow
def test_models_table_and_plot(tmp_path):
    png = tmp_path / "m.png"
    p = run("models", "scenes/fig2c_A10B4_3.0ms.toml", "--plot", str(png))
    assert p.returncode == 0, p.stderr
    assert "V*/Vc = 0.6500" in p.stdout and png.stat().st_size > 1000


@pytest.mark.parametrize("args,needle", [
    (("models", "--velocity-ratio", "-1"), "--velocity-ratio"),
    (("models", "scenes/fig2c_A10B4_3.0ms.toml", "--set", "ball.radius=-2"), "ball.radius = -2"),
    (("models", "no_such.toml"), "no_such.toml"),
    (("info", "no_such.h5"), "no such file"),
])
@pytest.mark.slow
def test_bad_input_one_line_exit_2(args, needle):
    p = run(*args)
    assert p.returncode == 2
    assert needle in p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_figures_command_with_overrides(tmp_path):
    # the figures command end to end at the smallest size: four Fig. 2 runs and a two-point sweep,
    # --set applied to every run (recorded in figures.json); a bad --set is one line, exit 2
    out = tmp_path / "fig"
    p = run("figures", "--resolution", "3", "--velocity-ratio", "0.3,2.5", "--out", str(out), "--workers", "1",
            "--set", "analysis.prominence=0.15", "--json")
    assert p.returncode == 0, p.stderr
    rep = json.loads(p.stdout)
    assert rep["overrides"] == ["analysis.prominence=0.15"] and len(rep["sweep"]) == 2 and len(rep["fig2"]) == 4
    for name in ("fig2.png", "fig3.png", "fig5.png", "energy.png", "figures.json"):
        assert (out / name).stat().st_size > 1000
    bad = run("figures", "--resolution", "3", "--out", str(out), "--set", "analysis.prominence=2")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "analysis.prominence" in bad.stderr


@pytest.mark.slow
def test_run_json_contract(tmp_path):
    p = run("run", "scenes/fig2a_A10B30_2.0ms.toml", "--set", "lattice.resolution=3", "--out", str(tmp_path / "a.h5"), "--json")
    assert p.returncode == 0, p.stderr
    def no_nan(c):
        raise ValueError(f"non-JSON constant {c}")
    d = json.loads(p.stdout, parse_constant=no_nan)   # strict JSON: no NaN/Infinity literals
    for key in ("status", "velocity_nd", "peak_force_nd", "n_peaks", "peak_times_nd", "peak_forces_nd", "classification",
                "late_hill_prominence", "late_hill_time_nd", "contact_time_nd", "restitution", "alpha_min",
                "velocity_over_wave_speed", "impulse_nd", "energy_error", "particles", "bonds", "steps", "dt", "file"):
        assert key in d, key
    assert 0.0 <= d["late_hill_prominence"] < 1.0
    assert d["late_hill_time_nd"] is None or d["late_hill_time_nd"] > 1.5


@pytest.mark.slow
def test_verdict_line_is_the_peak_count_not_the_shape_label(tmp_path):
    # the verdict reports the 5 % rule's peak count; `shoulder` is not resolution-independent
    # (docs/reproducing.md), so the classification is printed as a summary key only
    p = run("run", "scenes/fig2a_A10B30_2.0ms.toml", "--set", "lattice.resolution=3", "--out", str(tmp_path / "a.h5"))
    assert p.returncode == 0, p.stderr
    verdict = [line for line in p.stdout.splitlines() if line.strip().startswith("verdict:")]
    assert len(verdict) == 1
    head = verdict[0].split(":", 1)[1].split(",")[0].strip()
    n = int(head.split()[0])
    assert head == f"{n} peak{'s' if n != 1 else ''}"
    assert not any(w in verdict[0].split(";")[0] for w in ("single", "shoulder", "double"))
    assert any(line.split()[:1] == ["classification"] for line in p.stdout.splitlines())


def test_every_option_has_help_text():
    import argparse

    from gelparticles.cli import build_parser

    p = build_parser()
    missing = [(name, a.option_strings or a.dest) for name, sp in p._subparsers._group_actions[0].choices.items()
               for a in sp._actions if not isinstance(a, argparse._HelpAction) and not a.help]
    assert missing == []
    assert "Double-peaked impact force" in p.description


@pytest.mark.parametrize("args", [("models", "--velocity-ratio", "inf"), ("models", "--velocity-ratio", "nan"),
                                  ("models", "--velocity-ratio", "1:2:100000")])
@pytest.mark.slow
def test_non_finite_or_huge_speed_lists_are_one_line(args):
    # found by tests/test_cli_errors.py: inf reached the Hertz integrator as an initial speed
    p = run(*args)
    assert p.returncode == 2 and "--velocity-ratio" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.slow
def test_a_guard_stopped_run_gives_no_verdict(tmp_path):
    # run.dt = 1 s is far above the stable step: the non-finite guard stops the run
    p = run("run", "scenes/hertz_low_speed.toml", "--set", "lattice.resolution=4", "--set", "run.dt=1",
            "--out", str(tmp_path / "g.h5"))
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert "no verdict: stopped by the " in p.stdout and " guard at s = " in p.stdout
    assert "  verdict:" not in p.stdout
    pj = run("run", "scenes/hertz_low_speed.toml", "--set", "lattice.resolution=4", "--set", "run.dt=1",
             "--out", str(tmp_path / "g2.h5"), "--json")
    s = json.loads(pj.stdout)
    assert s["status"] == "stopped_by_guard" and s["reliability"] == "unvalidated"
    assert s["reliability_note"].startswith("no verdict")


@pytest.mark.parametrize("flag, target", [
    ("--out", "{f}/x.h5"),            # the parent is a file
    ("--out", "/proc/x.h5"),          # a folder nobody may write in
    ("--out", "{d}"),                 # a folder, not a file
    ("--plot", "{f}/p.png"),
    ("--plot", "{d}"),
])
@pytest.mark.slow
def test_output_paths_are_checked_before_the_run(tmp_path, flag, target):
    f = tmp_path / "fig.png"
    f.write_text("not a folder")
    d = tmp_path / "folder"
    d.mkdir()
    path = target.format(f=f, d=d)
    p = run("run", "scenes/fig2a_A10B30_2.0ms.toml", "--set", "lattice.resolution=3", flag, path,
            *(["--out", str(tmp_path / "ok.h5")] if flag != "--out" else []))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.count("\n") == 1 and flag in p.stderr and path in p.stderr
    assert "particles, dt" not in p.stderr        # refused before building or running anything


@pytest.mark.slow
def test_compare_plot_path_is_checked(tmp_path):
    from gelparticles.runner import simulate
    from conftest import make_scene
    a = simulate(make_scene(lattice__resolution=3)).save(tmp_path / "a.h5")
    f = tmp_path / "fig.png"
    f.write_text("x")
    p = run("compare", str(a), str(a), "--plot", f"{f}/c.png")
    assert p.returncode == 2 and "Traceback" not in p.stderr and "--plot" in p.stderr


def test_a_result_that_cannot_be_saved_is_kept(tmp_path, monkeypatch):
    # a save that fails after the run (the disk fills, the folder goes away) leaves the result in
    # gelparticles-unsaved-<time>.h5 in the current folder, and says so
    from conftest import make_scene
    from gelparticles import result as R
    from gelparticles.io import read_result
    from gelparticles.runner import simulate

    monkeypatch.chdir(tmp_path)
    real = R.Result.save
    calls = []

    def failing(self, path):
        calls.append(path)
        if len(calls) == 1:
            raise OSError(28, "No space left on device")
        return real(self, path)
    monkeypatch.setattr(R.Result, "save", failing)
    res = simulate(make_scene(lattice__resolution=3), out=tmp_path / "target.h5")
    assert "No space left on device" in res.save_error and "gelparticles-unsaved-" in res.saved_to
    assert read_result(res.saved_to).status == "completed"


@pytest.mark.slow
def test_size_guard_refuses_before_building(monkeypatch):
    # resolution 200 is about 33.5 million particles: refused from the estimate, before a lattice
    # is built (build_lattice would take minutes and tens of GB), in one line naming the key
    from conftest import make_scene
    from gelparticles import build as B
    from gelparticles.scene import SceneError

    def never(*a, **k):
        raise AssertionError("the lattice was built")
    monkeypatch.setattr(B, "build_lattice", never)
    with pytest.raises(SceneError) as e:
        B.build(make_scene(lattice__resolution=200))
    assert "run.max_particles" in str(e.value) and "\n" not in str(e.value)
    p = run("run", "scenes/fig2a_A10B30_2.0ms.toml", "--set", "lattice.resolution=200", "--dry-run")
    assert p.returncode == 2 and "run.max_particles" in p.stderr and "Traceback" not in p.stderr


def test_size_estimate_matches_the_built_ball():
    # the estimate (4/3 pi res^3 particles, 2/3 pi horizon^3 bonds each) against a real build
    from conftest import make_scene
    from gelparticles.build import build
    from gelparticles.sizing import estimate_size
    sc = make_scene(lattice__resolution=8)
    est, sim = estimate_size(sc), build(sc)
    assert est["particles"] == pytest.approx(sim.model.count, rel=0.05)
    assert est["bonds"] == pytest.approx(sim.model.lattice.bond_count, rel=0.25)
