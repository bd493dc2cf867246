"""The verdict's reliability follows what the convergence studies show (docs/convergence.md)."""
import pytest

from conftest import make_scene
from gelparticles.result import reliability


@pytest.mark.parametrize("over, late_hill, expected", [
    (dict(lattice__resolution=12, impact__velocity_ratio=0.26), 0.0, "converged"),
    (dict(lattice__resolution=24, impact__velocity_ratio=0.3), 0.0, "converged"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.8), 0.005, "indicative"),
    (dict(lattice__resolution=16, impact__velocity_ratio=1.5), 0.13, "indicative"),
    (dict(lattice__resolution=8, impact__velocity_ratio=0.26), 0.0, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=3.0), 0.3, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.26, lattice__points="cubic"), 0.0, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.26, ground__friction=0.5), 0.0, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.8, ground__contact="barrier"), 0.005, "indicative"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.26, ground__contact="barrier"), 0.0, "indicative"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.26, run__step_bound="measured"), 0.0, "indicative"),
    (dict(lattice__resolution=8, impact__velocity_ratio=0.8, ground__contact="barrier"), 0.005, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=2.5, ground__contact="barrier"), 0.3, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.8, ground__contact="barrier", ground__friction=0.5), 0.0,
     "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.8, ground__contact="barrier", ground__stiffness=30.0),
     0.0, "unvalidated"),
])
def test_reliability_rule(over, late_hill, expected):
    r, note = reliability(make_scene(**over), "shoulder", late_hill)
    assert r == expected and note and "\n" not in note


def test_note_names_the_setting_outside_the_studies():
    r, note = reliability(make_scene(lattice__resolution=12, material__stabilization=2.0), "shoulder", 0.0)
    assert r == "unvalidated" and "material.stabilization = 2.0" in note


def test_barrier_note_names_its_cost():
    r, note = reliability(make_scene(lattice__resolution=12, impact__velocity_ratio=1.5, ground__contact="barrier"),
                          "double", 0.15)
    assert r == "indicative" and "barrier" in note and "first peak" in note


def test_the_barrier_written_out_at_its_defaults_is_the_barrier_variant():
    # its own keys are compared against the barrier's defaults, "auto" resolved
    base = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26, ground__contact="barrier")
    written = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26, ground__contact="barrier",
                         ground__stiffness=float(base.ground_stiffness), ground__ramp=0.5)
    assert reliability(written, "single", 0.0) == reliability(base, "single", 0.0)
    assert reliability(base, "single", 0.0)[0] == "indicative"


# settings are compared by resolved value: "auto" written out is the same setting, and any key off
# the studied set makes the run unvalidated with the key named
@pytest.mark.parametrize("over, key", [
    (dict(ball__poissons_ratio=0.3), "ball.poissons_ratio"),
    (dict(analysis__prominence=0.01), "analysis.prominence"),
    (dict(run__dt=1e-5), "run.dt"),
    (dict(run__safety=0.5), "run.safety"),
    (dict(run__precision="float64"), "run.precision"),
])
def test_any_key_off_the_studied_set_is_unvalidated(over, key):
    r, note = reliability(make_scene(lattice__resolution=12, impact__velocity_ratio=0.26, **over), "single", 0.0)
    assert r == "unvalidated" and key in note


def test_an_auto_value_written_out_is_the_same_setting():
    base = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26)
    written = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26,
                         material__stabilization=float(base.stabilization),
                         ball__poissons_ratio=float(base.poissons_ratio),
                         ground__contact="constraint", run__step_bound="global")
    assert reliability(written, "single", 0.0) == reliability(base, "single", 0.0)
    assert reliability(base, "single", 0.0)[0] == "converged"


def test_free_keys_keep_the_label():
    # orientation, seed and the analysis window were studied (docs/convergence.md) or do not touch F(t)
    sc = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26, lattice__seed=3,
                    analysis__smoothing=0.5, run__bond_loop="gather")
    assert reliability(sc, "single", 0.0)[0] == "converged"


@pytest.mark.parametrize("status, reason", [("stopped_by_guard", "stopped by the nonfinite guard at s = 0.01"),
                                            ("interrupted", "interrupted at s = 1.2"),
                                            ("ended_in_contact", "ended in contact at s = 2")])
def test_an_incomplete_run_is_unvalidated(status, reason):
    sc = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26)     # converged if it completed
    r, note = reliability(sc, "single", 0.0, status, reason)
    assert r == "unvalidated" and note.startswith("no verdict") and reason in note


@pytest.mark.parametrize("v, res, expected", [
    (0.3, 12, "converged"), (0.3001, 12, "indicative"),          # CONVERGED_VELOCITY_ND
    (0.05, 12, "converged"), (0.0499, 12, "indicative"),
    (2.0, 12, "indicative"), (2.001, 12, "unvalidated"),         # STUDIED_VELOCITY_ND
    (0.26, 11, "unvalidated"), (0.26, 12, "converged"),          # RELIABLE_RESOLUTION
])
def test_each_threshold_boundary(v, res, expected):
    assert reliability(make_scene(lattice__resolution=res, impact__velocity_ratio=v), "single", 0.0)[0] == expected


def test_late_hill_threshold_boundary():
    sc = make_scene(lattice__resolution=12, impact__velocity_ratio=1.5)
    lo = reliability(sc, "double", 0.0499)[1]
    hi = reliability(sc, "double", 0.05)[1]
    assert "below the 5 %" in lo and "seen at resolutions 12 and 24 alike" in hi


@pytest.fixture(scope="module")
def small_run():
    from gelparticles.runner import simulate
    return simulate(make_scene(lattice__resolution=4, impact__velocity_ratio=0.26))


def test_a_run_its_guards_never_watched_is_unvalidated():
    # observation rows further apart than the run: no guard ran, and run.observe_every is compared
    # like any studied setting
    from gelparticles.runner import simulate
    r = simulate(make_scene(lattice__resolution=4, impact__velocity_ratio=0.26, run__observe_every=100000))
    s = r.summary()
    assert r.status == "completed" and s["reliability"] == "unvalidated"
    assert any("no observation rows" in c for c in s["checks_failed"])
    sc = make_scene(lattice__resolution=12, impact__velocity_ratio=0.26, run__observe_every=8)
    rel, note = reliability(sc, "single", 0.0)
    assert rel == "unvalidated" and "run.observe_every = 8" in note


def test_run_checks_read_the_run(small_run):
    s = small_run.summary()
    assert s["checks_failed"] == [] and s["settings_reliability"] == "converged", s["checks_failed"]
    assert s["reliability"] == "unvalidated"           # resolution 4: the settings at 12 would be converged
    # each check can fail: energy error above the studies', a non-finite figure, no classification
    bad = dict(s, energy_error=0.02, restitution=float("nan"), classification="none")
    checks = small_run.run_checks(bad)
    assert any("energy_error = 0.02" in c for c in checks)
    assert any("non-finite figures: restitution" in c for c in checks)
    assert any("no classification" in c for c in checks)
    rel, note = reliability(make_scene(lattice__resolution=12, impact__velocity_ratio=0.26), "single", 0.0,
                            checks=checks)
    assert rel == "unvalidated" and "energy_error" in note


@pytest.mark.parametrize("over, expected", [
    (dict(analysis__smoothing=0.33), "converged"),       # the default window
    (dict(analysis__smoothing=0.7), "converged"),        # inside the studied windows (0.23-0.75 tau_c)
    (dict(analysis__smoothing=1.5), "unvalidated"),      # outside the studied windows
    (dict(analysis__smoothing=0.1), "unvalidated"),
    (dict(run__duration=0.01), "unvalidated"),            # compared like any setting now
    (dict(run__energy_tolerance=0.5), "unvalidated"),
    (dict(run__max_duration_nd=5.0), "unvalidated"),
    (dict(run__max_steps=1000), "converged"),             # a size guard does not touch F(t)
])
def test_analysis_and_run_keys_are_compared(over, expected):
    r, note = reliability(make_scene(lattice__resolution=12, impact__velocity_ratio=0.26, **over), "single", 0.0)
    assert r == expected, note
