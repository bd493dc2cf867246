"""Extreme inputs: every scene that passes validation runs, or is refused in one line naming the key,
the figure and its unit; the nondimensional answer stays invariant under the ball's scale inside the
float range (the bound the precision check draws)."""
import math

import numpy as np
import pytest

from gelparticles.runner import simulate
from gelparticles.scene import (AUTO_MACH, MAX_PRESSURE_ROUNDING, UNIT_ROUNDOFF, Scene, SceneError,
                                lambda_over_mu, poisson_for_mach)
from gelparticles.sizing import check_size


def _load(*sets):
    return Scene.from_toml("fig2c", list(sets))


@pytest.mark.parametrize("setting, words", [
    # the 'auto' nu would reach 0.5 in floating point (was a ZeroDivisionError, then a math domain error)
    ("impact.velocity_ratio=1e9", ["impact.velocity_ratio = 1000000000.0", "lambda/mu", "mu"]),
    ("impact.velocity=1e9", ["impact.velocity = 1000000000.0 m/s", "lambda/mu"]),
    # the shape tensor K ~ h^5 overflows float32 (was an ArpackError on NaN forces)
    ("ball.radius=1e9", ["shape tensor h^5", "m^5", "ball.radius"]),
    ("ball.radius=1e-12", ["h^3", "m^3", "below"]),
    ("ball.poissons_ratio=0.4999999", ["ball.poissons_ratio = 0.4999999", "lambda/mu"]),
])
def test_extreme_inputs_refused_in_one_line(setting, words):
    with pytest.raises(SceneError) as e:
        _load(setting)
    msg = str(e.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_step_count_guard_names_its_key():
    # float64 carries lambda/mu = 3e10 (V/Vc = 1e4 with the 'auto' nu); the step count then guards
    scene = _load("impact.velocity_ratio=1e4", "run.precision=\"float64\"", "run.max_steps=1000")
    with pytest.raises(SceneError) as e:
        check_size(scene)
    assert "run.max_steps = 1,000" in str(e.value) and " s " in str(e.value) and "\n" not in str(e.value)


def test_auto_poisson_ratio_never_reaches_half():
    # root of 2 P nu^2 + (P - 1) nu - (P - 1) = 0, P = (V/Vc / mach)^2 (poisson_for_mach): at large P
    # nu -> 1/2 from below, and the stable form keeps 1 - 2 nu accurate to rounding
    for v in (1.0, 10.0, 100.0):
        nu = poisson_for_mach(v, AUTO_MACH)
        P = (v / AUTO_MACH) ** 2
        assert nu < 0.5
        assert 2 * P * nu ** 2 + (P - 1) * nu - (P - 1) == pytest.approx(0.0, abs=1e-9 * P)
    # the fastest impact the 'auto' nu carries in float32: lambda/mu eps32 = MAX_PRESSURE_ROUNDING
    lm = MAX_PRESSURE_ROUNDING / UNIT_ROUNDOFF["float32"]
    v_max = AUTO_MACH * math.sqrt((lm + 2) / (2 * 1.5))       # lambda/mu ~ 2 P (1 + nu) - 2 with nu ~ 1/2
    _load(f"impact.velocity_ratio={0.95 * v_max}")            # accepted
    with pytest.raises(SceneError):
        _load(f"impact.velocity_ratio={1.05 * v_max}")
    assert lambda_over_mu(0.499) == pytest.approx(499.0)


def test_scene_name_refused_in_words(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('name = "../../escape"\n[ball]\ngel = "A10B4"\n[impact]\nvelocity_ratio = 0.5\n')
    with pytest.raises(SceneError) as e:
        Scene.from_toml(p)
    assert str(e.value) == ("name = '../../escape': a scene name is letters, digits and . _ + -, starting with a "
                            "letter or digit, at most 128 characters")


@pytest.mark.slow
def test_nondimensional_answer_invariant_under_the_ball_scale():
    # F/(E R^2) against t/tau_c depends on V/Vc, nu and the lattice alone: balls of 10 um and 10 km
    # (inside float32's range with its room) give the 2.5 cm ball's curve to float32 rounding, which
    # the contact's on/off events amplify: F_m within 1e-4, F(t) within 1 % of F_m (seen: 2e-5, 0.19 %)
    curves = {}
    for R in (0.025, 1e4, 1e-5):
        scene = _load(f"ball.radius={R}", "lattice.resolution=3", "analysis.smoothing=0.33")
        r = simulate(scene)
        assert r.status == "completed"
        grid = np.linspace(0.0, 2.0, 400)
        curves[R] = (r.summary()["peak_force_nd"], np.interp(grid, r.s, r.force_nd))
    fm0, f0 = curves[0.025]
    for R in (1e4, 1e-5):
        fm, f = curves[R]
        assert fm == pytest.approx(fm0, rel=1e-4)
        assert np.abs(f - f0).max() < 1e-2 * f0.max()


def test_a_known_negative_bond_weight_is_refused_before_the_build(tmp_path, monkeypatch):
    import json

    from gelparticles import sizing
    table = tmp_path / "w.json"
    table.write_text(json.dumps({"entries": [{"resolution": 9, "horizon": 2.0, "seed": 0, "min_weight": -0.05,
                                              "max_weight": 1.7}]}))
    monkeypatch.setattr(sizing, "BOND_WEIGHTS_TABLE", table)
    with pytest.raises(SceneError) as e:
        check_size(_load("lattice.resolution=9"))
    assert "bond weight -0.05 <= 0 at resolution 9" in str(e.value) and "\n" not in str(e.value)
    check_size(_load("lattice.resolution=9", "lattice.seed=1"))      # another seed: not in the table


def test_the_shipped_weight_table_is_the_solve():
    # each entry is the build's own patch-weight solve (studies/weights_table.py), which the table
    # stands in for: recomputed here at the small resolutions
    import json

    from gelparticles.lattice import bond_weight_range
    from gelparticles.sizing import BOND_WEIGHTS_TABLE
    entries = json.loads(BOND_WEIGHTS_TABLE.read_text())["entries"]
    small = [e for e in entries if e["resolution"] <= 6]
    assert small
    for e in small:
        assert bond_weight_range(1.0, e["resolution"], e["horizon"], e["seed"])[0] == pytest.approx(e["min_weight"], rel=1e-9)


def test_dry_run_answers_from_estimates_without_building(monkeypatch, capsys):
    import json

    from gelparticles import build as build_module
    from gelparticles import cli

    def no_build(scene):
        raise AssertionError("--dry-run built the scene")
    monkeypatch.setattr(build_module, "build", no_build)
    assert cli.main(["run", "fig2c", "--dry-run", "--json", "--set", "lattice.resolution=60"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["estimate"]["particles"] > 900_000 and d["estimated_steps"] > 0 and "--dry-run --build" in d["needs_build"]
    assert cli.main(["run", "fig2c", "--build"]) == 2
    assert "--build: only with --dry-run" in capsys.readouterr().err


def test_a_second_sweep_into_a_folder_names_what_differs(tmp_path):
    from gelparticles import sweep
    text = open("scenes/fig2c_A10B4_3.0ms.toml").read()
    sweep.claim_folder(tmp_path, text, ["lattice.resolution=3"])
    sweep.check_folder(tmp_path, text, ["lattice.resolution=3"])          # the same: accepted
    with pytest.raises(sweep.SweepFolderError) as e:
        sweep.check_folder(tmp_path, text, ["lattice.resolution=4", "ground.friction=0.5"])
    msg = str(e.value)
    assert "lattice.resolution 3 there, 4 here" in msg and "ground.friction 0.0 there, 0.5 here" in msg
    assert "\n" not in msg


def test_the_api_names_its_entry_points_and_warns_below_the_validated_resolution():
    import warnings

    import gelparticles
    from gelparticles.runner import ResolutionWarning
    assert {"simulate", "load", "Scene", "Result"} <= set(dir(gelparticles))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gelparticles.simulate(_load("lattice.resolution=3", "run.max_duration_nd=0.01"))
    assert any(issubclass(w.category, ResolutionWarning) and "lattice.resolution = 3 < 12" in str(w.message)
               for w in caught)
