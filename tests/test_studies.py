"""Study commands at toy size: convergence (work-precision), stability matrix, bench; the Fig. 2
scenes run; the single/double-peak transition at CI resolution."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import CLI, make_scene
from gelparticles.runner import simulate
from gelparticles.scene import Scene

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def cli(*args):
    p = subprocess.run([*CLI, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


@pytest.mark.slow
def test_convergence_command_json(tmp_path):
    # the work-precision study at V/Vc = 0.05 (resolutions 4-6): its rows, and the error bar it fits
    # like run --error-bar, which must hold an independent continuum value, the Q2/P1 finite
    # elements' F_m on 6 cells (docs/data/q2p1_study.json, nu = 0.499 as the scene resolves it;
    # mesh-converged to 0.3 % between 4 and 6 cells); at these resolutions the bar is wide: three
    # rungs give a free order of 4.9, which three rungs cannot check, so the p = 2 fit stands in with
    # the safety factor 3 (82 % of F_m where the finest rung is 3.5 % off; at most F_m itself)
    d = cli("convergence", "scenes/hertz_low_speed.toml", "--resolution", "4,5,6", "--json",
            "--plot", str(tmp_path / "wp.png"))
    assert d["reference"] == {"method": "finest", "resolution": 6, "material": "neo-hookean", "horizon": 2.0}
    assert [r["resolution"] for r in d["rows"]] == [4, 5, 6]
    for r in d["rows"]:
        for k in ("particles", "wall_time_s", "peak_force_error", "contact_time_error", "force_l2_error"):
            assert k in r
    q2p1 = json.loads((SCENES.parent / "docs" / "data" / "q2p1_study.json").read_text())["rows"]
    ref = next(r["peak_force_nd"] for r in q2p1 if r["velocity_ratio"] == 0.05 and r["cells"] == 6)
    b = d["error_bar"]["peak_force_nd"]
    assert b["resolutions"] == [4, 5, 6]
    assert abs(b["value"] - ref) <= b["uncertainty"] <= 1.0 * b["value"]
    # the free order is reported where it was fitted (off its bounds [0.1, 8]); outside [0.5, 2.1]
    # the bar is the free fit's with the poor safety factor, or (three rungs) the fixed-order fit's
    # under the range cap (Eca & Hoekstra)
    assert b["observed_order"] is None or 0.1 < b["observed_order"] < 8.0
    assert b["observed_order"] is None or 0.5 <= b["observed_order"] <= 2.1 or b["safety_factor"] >= 3.0 \
        or b["fit"] in ("p=1", "p=2")
    assert {m["model"] for m in d["reduced_models"]} == {"hertz", "affine"}
    assert (tmp_path / "wp.png").stat().st_size > 10000


def test_stability_cases_never_fail_silently():
    from gelparticles.stability import BASE, run_case
    # a step beyond the stable limit without adaptation must be stopped by a guard; the default runs ok
    bad = run_case(dict(BASE, safety=3.0, adaptive=False, velocity_nd=0.3))
    assert bad["status"] in ("nonfinite", "energy_growth", "penetration") and bad["message"]
    ok = run_case(dict(BASE, velocity_nd=0.3))
    assert ok["status"] == "ok" and ok["energy_error"] < 0.01
    # a supersonic impact (V/c_d > 1 at nu = 0.45) is stopped by a guard, not a silent NaN
    sup = run_case(dict(BASE, nu=0.45, velocity_nd=5.0))
    assert sup["status"] != "ok" or sup["energy_error"] < 0.05


@pytest.mark.slow
def test_bench_command_json():
    d = cli("bench", "--particles", "300", "--repeats", "1", "--json")
    c = d["cases"][0]
    for k in ("particles", "bonds", "step_particle_steps_per_s", "force_bond_visits_per_s", "peak_memory_mb"):
        assert k in c and c[k] > 0


@pytest.mark.parametrize("path", sorted(SCENES.glob("fig2*.toml")), ids=lambda p: p.name)
def test_fig2_scenes_run_at_ci_size(path):
    r = simulate(Scene.from_toml(path, ["lattice.resolution=4"]))
    assert r.status == "completed", r.status_message
    assert r.summary()["peak_force_nd"] > 0


@pytest.mark.slow
def test_single_to_double_peak_transition():
    # paper Fig. 2: one peak at V/Vc = 0.26, two at 1.5 and 2.56 (the second hill late in the
    # contact, after the pancake phase), F between them well below the first peak at 2.56.
    # Resolution 10 (CI size) with a 15 % peak bar: at this resolution the smoothed F carries a
    # lattice ripple of ~5-10 % of the peak (README "Ground contact"), which the default 5 % bar
    # would count; README records the 5 % bar at finer resolutions.
    def run(v):
        return simulate(make_scene(impact__velocity_ratio=v, lattice__resolution=10, analysis__prominence=0.15))
    low = run(0.26).summary()
    assert low["n_peaks"] == 1, low["peak_forces_nd"]
    mid = run(1.5).summary()
    assert mid["n_peaks"] >= 2 and mid["peak_times_nd"][-1] > 1.5
    hi = run(2.56)
    s = hi.summary()
    assert s["n_peaks"] >= 2 and s["peak_times_nd"][-1] > 1.5
    t, f = hi.smoothed_nd()
    t1, t2 = s["peak_times_nd"][0], s["peak_times_nd"][-1]
    between = f[(t > t1) & (t < t2)].min()
    assert between < 0.25 * s["peak_forces_nd"][0]


@pytest.mark.slow
def test_low_speed_run_has_one_peak_by_the_default_rule():
    # V/Vc = 0.26 (the paper's single-peak Fig. 2a) with the default 5 % bar and 0.33 tau_c window at
    # resolution 12, the shipped scenes' default: one peak (the continuum's answer too,
    # studies/axisym_fe.py); at resolution 8-10 a bump on the rising branch still passes the bar.
    r = simulate(make_scene(impact__velocity_ratio=0.26, lattice__resolution=12))
    s = r.summary()
    assert s["n_peaks"] == 1, s["peak_forces_nd"]
    assert s["classification"] in ("single", "shoulder")


@pytest.mark.slow
def test_first_peak_follows_the_affine_model_in_the_pancake():
    # Fig. 3: above V/Vc ~ 1.3 the first peak follows the affine model (Eqs. 9-11, F = (4 pi/3) Fc
    # alpha''), not Hertz. V/Vc = 1.5 at resolution 10: measured 7.96 against affine 7.88 (+1 %) and
    # Hertz 5.53; 10 % bar (the first peak converges from above, ~3 % per resolution step).
    from gelparticles.reduced import affine_impact, hertz_impact

    s = simulate(make_scene(impact__velocity_ratio=1.5, lattice__resolution=10)).summary()
    assert s["peak_force_nd"] == pytest.approx(affine_impact(1.5).peak_force_nd, rel=0.10)
    assert s["peak_force_nd"] > 1.25 * hertz_impact(1.5).peak_force_nd


STUDIES = Path(__file__).resolve().parent.parent / "studies"


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["thin-skin", "mass-shift", "spread-contact"])
def test_discretisation_variants_keep_mass_and_momentum(tmp_path, variant):
    # studies/variants.py swaps the point set or the masses; the ball must keep its mass M, so the
    # impulse law holds: J = M (V_in + V_out), i.e. impulse_nd = J / (M V) = 1 + e, to the
    # accuracy of the recorded ground force (float32 sum per step, trapezoid in time: 1e-3)
    out = tmp_path / "v.npz"
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "variants.py"), variant, str(SCENES / "fig2c_A10B4_3.0ms.toml"),
                        str(out), "--set", "lattice.resolution=5", "--set", "impact.velocity_ratio=0.5"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import numpy as np
    s = json.loads(str(np.load(out)["summary"]))
    assert s["status"] == "completed"
    assert s["impulse_nd"] == pytest.approx(1.0 + s["restitution"], abs=1e-3)
    assert s["energy_error"] < 5e-3


@pytest.mark.parametrize("variant,extra,accounted", [
    ("bulk-viscosity", ["--coefficient", "0.3"], False),
    ("constraint-height", ["--height", "0.3"], True),
    ("hold-contact", [], True),
])
@pytest.mark.slow
def test_contact_and_viscosity_variants_keep_momentum_and_never_gain_energy(tmp_path, variant, extra, accounted):
    # the internal forces of every variant are equal and opposite (the viscous force has the elastic
    # assembly; the constraints act only between a particle and the ground), so the impulse law
    # J = M (V_in + V_out) holds: impulse_nd = 1 + e to the accuracy of the recorded force (1e-3).
    # The volumetric viscosity dissipates: the total energy ends below its start and never rises
    # above it by more than the integrator's error (1e-3 at this resolution, as for the
    # conservative runs). The constraints stop landing particles inelastically and account for it
    # (the ground_dissipated_energy column): the total with it stays within 2e-3 (the package's
    # constraint test) while the accounted loss is larger than that
    out = tmp_path / "v.npz"
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "variants.py"), variant, str(SCENES / "fig2c_A10B4_3.0ms.toml"),
                        str(out), *extra, "--set", "lattice.resolution=5", "--set", "impact.velocity_ratio=0.5"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import numpy as np
    s = json.loads(str(np.load(out)["summary"]))
    assert s["status"] == "completed"
    assert s["impulse_nd"] == pytest.approx(1.0 + s["restitution"], abs=1e-3)
    e = np.load(out)["energy"]
    if accounted:
        assert np.max(np.abs(e - 1.0)) < 2e-3
        assert s["energy_dissipated_fraction"] > 1e-2
    else:
        assert e.max() <= 1.0 + 1e-3
        assert e[-1] < 1.0 - 1e-3


@pytest.mark.slow
def test_tracked_step_study_finds_the_bound_above_the_measured_frequency():
    # studies/tracked_step.py ratios: the package's elastic bound omega_0^2 max(1, s1 s2)^2 must not
    # fall below the largest eigenvalue of M^-1 K at the deformed state (ARPACK to 1e-3), or the
    # default step would be unstable; 0.95 allows the eigen-solver's tolerance and the 4-step lag
    # of the stiffening update
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "tracked_step.py"), "ratios", "--resolution", "4",
                        "--velocity-ratio", "1.5", "--at", "0.4,0.8", "--every", "32"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = [line.split("|") for line in p.stdout.splitlines() if line.startswith("| 0.")]
    assert len(rows) == 2
    assert all(float(r[4]) >= 0.95 for r in rows)


@pytest.mark.slow
@pytest.mark.parametrize("extra", [[], ["--barrier-on-measured"]], ids=["package", "barrier-on-measured"])
def test_measured_bound_study_runs_both_bounds(tmp_path, extra):
    # studies/measured_bound.py: one scene on run.step_bound = global and measured; on the constraint
    # ground the measured run takes fewer steps (no contact proposals hold it) and stays within
    # 2 % L2 of the global run's F(t); with the barrier and --barrier-on-measured both complete
    contact = "barrier" if extra else "constraint"
    out = tmp_path / "mb.json"
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "measured_bound.py"), "--resolution", "6",
                        "--velocity-ratio", "1.5", "--contact", contact, "--json", str(out)] + extra,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(out.read_text())
    g, m = d["rows"]
    assert g["step_bound"] == "global" and m["step_bound"] == "measured"
    assert g["status"] == m["status"] == "completed"
    assert m["l2_to_global"] < 0.02
    if contact == "constraint":
        assert d["step_reduction"] > 0.1


@pytest.mark.slow
@pytest.mark.parametrize("kernel", ["nh_shape_pairs", "nh_stress", "nh_force_pairs", "nh_deformation", "nh_force", "step"])
def test_callgrind_study_launches_each_kernel(kernel):
    # studies/callgrind_kernels.py counts a kernel by launching it alone N times in a built scene
    # (here without valgrind): every launch signature must match its kernel, and the bond count it
    # divides by is the scene's unordered pairs
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "callgrind_kernels.py"), "--worker", "--kernel", kernel,
                        "--launches", "2", "--resolution", "4"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    info = json.loads(p.stdout.strip().splitlines()[-1])
    assert info["particles"] > 100 and info["bonds"] > 5 * info["particles"]


@pytest.mark.slow
def test_plot_curves(tmp_path):
    out = tmp_path / "c.npz"
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "curve.py"), str(SCENES / "fig2c_A10B4_3.0ms.toml"), str(out),
                        "--set", "lattice.resolution=4"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    png = tmp_path / "c.png"
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "plot_curves.py"), str(png), f"res 4={out}", "--window", "0.1"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert png.stat().st_size > 10000


@pytest.mark.slow
def test_landing_study_follows_particles_to_the_floor():
    # studies/landing.py: the particle nearest the axis is the first of those followed to carry a
    # ground force, and the ones further out land later (the contact patch grows outward)
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "landing.py"), "--resolution", "6", "--duration", "0.4"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    first = [q["first_contact_nd"] for q in d["particles"][:5] if q["first_contact_nd"] is not None]
    assert len(first) >= 3 and first == sorted(first)


@pytest.mark.slow
def test_surface_patch_contact_keeps_momentum(tmp_path):
    # the reconstructed-surface contact acts between each particle and the ground only, so the
    # impulse law J = M (V_in + V_out) holds to the recorded force's accuracy (1e-3). Its force
    # leaves out the patch normal's dependence on the neighbours, so it is not conservative: the
    # energy is only bounded (at resolution 6, V/Vc = 0.5 it ends within 5 %)
    out = tmp_path / "p.npz"
    p = subprocess.run([sys.executable, "-P", str(STUDIES / "variants.py"), "surface-patch",
                        str(SCENES / "fig2c_A10B4_3.0ms.toml"), str(out), "--set", "lattice.resolution=5",
                        "--set", "impact.velocity_ratio=0.5"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import numpy as np
    s = json.loads(str(np.load(out)["summary"]))
    assert s["status"] == "completed" and s["n_peaks"] >= 1
    assert s["impulse_nd"] == pytest.approx(1.0 + s["restitution"], abs=1e-3)
    assert s["energy_error"] < 0.1


def test_layer_spectrum_is_stiff_and_ill_conditioned(tmp_path):
    # the outer layer with the interior held is positive definite (lambda_min > 0), its mean
    # diagonal lies between its extreme eigenvalues, and its condition number is far above the
    # few sweeps per step a massless layer could afford (docs/contact.md: ~700-1000 at 6-12)
    sys.path.insert(0, str(STUDIES))
    import layer_stiffness
    r = layer_stiffness.spectrum(4)
    assert 0 < r["lambda_min_Eh"] < r["k_mean_Eh"] < r["lambda_max_Eh"]
    assert r["condition"] > 100


def test_transition_map_writes_a_row_per_value(tmp_path):
    # studies/transition_map.py at toy size: one --find-critical per value of the factor, each in
    # its own folder (a second call reuses every run), the table and the figure written
    sys.path.insert(0, str(SCENES.parent / "studies"))
    import transition_map
    argv = [str(SCENES / "fig2c_A10B4_3.0ms.toml"), "--factor", "ground.friction=0,0.5", "--resolution", "3",
            "--workers", "1", "--out", str(tmp_path / "map"), "--json", str(tmp_path / "m.json"),
            "--plot", str(tmp_path / "m.png")]
    transition_map.main(argv)
    d = json.loads((tmp_path / "m.json").read_text())
    assert d["factor"] == "ground.friction" and [r["value"] for r in d["rows"]] == ["0", "0.5"]
    assert all(r["runs"] >= 4 and r["curve"] for r in d["rows"])
    assert (tmp_path / "m.png").stat().st_size > 10000
    transition_map.main(argv)
    again = json.loads((tmp_path / "m.json").read_text())
    assert all(r["reused"] == r["runs"] for r in again["rows"])
    with pytest.raises(SystemExit):
        transition_map.main([*argv[:2], "ground.friction=-1", *argv[3:]])


def test_transition_map_of_an_analysis_key_reuses_the_runs(tmp_path):
    # a sensor factor changes no run: its values share one folder, so the second value re-analyses
    # the first value's runs at the speeds both try (at least the four first speeds)
    sys.path.insert(0, str(SCENES.parent / "studies"))
    import transition_map
    argv = [str(SCENES / "fig2c_A10B4_3.0ms.toml"), "--factor", "analysis.sensor_frequency=0,400",
            "--resolution", "3", "--workers", "1", "--velocities", "0.5,1.5,2.0", "--out", str(tmp_path / "map"),
            "--json", str(tmp_path / "m.json")]
    transition_map.main(argv)
    d = json.loads((tmp_path / "m.json").read_text())
    assert (tmp_path / "map" / "analysis_sensor_frequency" / "runs").is_dir()
    first, second = d["rows"]
    assert first["reused"] == 0 and second["reused"] >= 3
    assert {c["velocity_nd"] for c in first["curve"]} >= {0.5, 1.5, 2.0}


def test_physics_facts_rows(tmp_path):
    # studies/physics_facts.py at toy size: a row per setting and speed, Hertz and affine beside
    # F_m, the sensor setting sharing the reference's runs; the loss 1 - e^2 exceeds the ground's
    # own share when friction acts (friction takes energy the ground does not account)
    sys.path.insert(0, str(SCENES.parent / "studies"))
    import physics_facts
    argv = [str(SCENES / "fig2c_A10B4_3.0ms.toml"), "--setting", "ref:", "--setting",
            "sensor:analysis.sensor_frequency=400.0", "--setting", "mu:ground.friction=0.5",
            "--velocities", "0.5,1.5", "--resolution", "3", "--workers", "1", "--out", str(tmp_path / "f"),
            "--json", str(tmp_path / "f.json"), "--plot", str(tmp_path / "f.png")]
    physics_facts.main(argv)
    assert (tmp_path / "f.png").stat().st_size > 10000
    rows = json.loads((tmp_path / "f.json").read_text())["rows"]
    assert [(r["setting"], r["velocity_nd"]) for r in rows] == [
        ("ref", 0.5), ("ref", 1.5), ("sensor", 0.5), ("sensor", 1.5), ("mu", 0.5), ("mu", 1.5)]
    assert all(r["reused"] for r in rows if r["setting"] == "sensor")
    assert all(r["hertz_peak_force_nd"] > 0 and r["affine_peak_force_nd"] > 0 for r in rows)
    mu = [r for r in rows if r["setting"] == "mu"]
    assert all(r["energy_lost_fraction"] > r["energy_dissipated_fraction"] for r in mu)
    with pytest.raises(SystemExit):
        physics_facts.main([*argv[:2], "bad", *argv[3:]])
