"""The measured stable-step bound (run.step_bound = "measured", gelparticles.stepper.MeasuredBound):
its estimate against ARPACK at deformed states, its clamps, and that a run on it keeps the
conservation laws with fewer steps."""
import numpy as np
import pytest

from conftest import make_scene
from gelparticles import analysis
from gelparticles.build import build
from gelparticles.runner import simulate
from gelparticles.stepper import ADAPT_EVERY, MEASURE_EVERY, MEASURE_MARGIN, Stepper
from gelparticles.terms import stable_frequency_sq


def test_measured_bound_is_a_margin_over_the_largest_eigenvalue_and_below_the_stiffening_bound():
    # Power iteration's Rayleigh quotient u.Ku / u.Mu is a lower bound of lambda_max (up to the
    # forward difference's O(eps) error, eps = 1e-3 h); warm-started every MEASURE_EVERY steps it
    # follows the deformed ball. At states through the pancake (V/Vc = 1.5, resolution 6) the
    # measured estimate must lie within [0.6, 1.01] x ARPACK's value (0.76-1.00 measured here), so
    # that MEASURE_MARGIN = 2 over it stays at least 1.2x above the largest eigenvalue; and w2_step must stay within [lambda at rest, the stiffening bound w2_el] at every step.
    sim = build(make_scene(impact__velocity_ratio=1.5, lattice__resolution=6, ground__contact="constraint",
                           run__step_bound="measured"))
    st = Stepper(sim)
    mb = st.measured
    assert mb is not None and st.adapt_args[0] is mb.w2_step
    lam_rest = sim.lam_bands[0]
    checked = 0
    for i in range(1, 8 * MEASURE_EVERY + 1):
        x_before = sim.state.x.numpy().astype(np.float64) if i % MEASURE_EVERY == 0 else None
        st.step(i % 256, i)
        w2_step = float(mb.w2_step.numpy()[0])
        w2_el = float(sim.control.w2_el.numpy()[0])
        assert lam_rest * (1 - 1e-6) <= w2_step <= w2_el * (1 + 1e-6)
        if x_before is not None and i >= 2 * MEASURE_EVERY:
            # the estimate this step took at its start positions: lam_meas[0] = margin x estimate
            est = float(mb.lam_meas.numpy()[0]) / MEASURE_MARGIN
            if est * MEASURE_MARGIN > lam_rest * 1.001:      # not clamped to the rest value
                # ARPACK at the same positions, as at build time
                ref = stable_frequency_sq(sim.model, [t for t in sim.terms if t.elastic], positions=x_before)
                assert 0.6 * ref <= est <= 1.01 * ref, (i, est / ref)
                checked += 1
    assert checked >= 3


@pytest.mark.slow
def test_run_on_the_measured_bound_conserves_and_takes_fewer_steps():
    # The same scene on both bounds (V/Vc = 1.5, resolution 8, constraint ground): impulse =
    # M (V_in + V_out) (1 % bar, the force summed as the kicks apply it); the energy balance with
    # the constraint's accounted loss no worse than the global bound's (2.0e-3 both, measured: it
    # is set by the landings, not by the step in the pancake; 5 % slack); the smoothed F(t) within
    # 2 % L2 of the global bound's (time discretisation only: 0.6 % measured); and at least 25 %
    # fewer steps (2 816 -> 1 792 measured, 36 %; 38 % at resolutions 12 and 16: docs/speed.md).
    def run(bound):
        return simulate(make_scene(impact__velocity_ratio=1.5, lattice__resolution=8, ground__contact="constraint",
                                   run__step_bound=bound))
    g, m = run("global"), run("measured")
    assert g.status == m.status == "completed"
    sc = m.scene.scales
    assert m.impulse() == pytest.approx(sc.mass * (m.scene.velocity + m.vz_cm[-1]), rel=0.01)
    assert m.summary()["energy_error"] <= 1.05 * g.summary()["energy_error"]
    assert m.summary()["steps"] < 0.75 * g.summary()["steps"]
    assert analysis.relative_l2(*g.smoothed_nd(), *m.smoothed_nd()) < 0.02


def test_the_barrier_keeps_its_proposals_on_the_stiffening_bound():
    # With the barrier, the contact's step proposals read control.w2_el (GroundContactTerm.apply),
    # which must stay the stiffening bound lambda_rest max(1, s)^2 with the measured bound on:
    # relaxing the proposals adds energy at V/Vc = 2.56 (docs/speed.md). Only the global step
    # (adapt_dt's first input) reads the measured w2_step, which never exceeds it.
    sim = build(make_scene(impact__velocity_ratio=1.5, lattice__resolution=4, run__step_bound="measured"))
    st = Stepper(sim)
    assert st.adapt_args[0] is st.measured.w2_step
    lam_rest = sim.lam_bands[0]
    for i in range(1, 3 * MEASURE_EVERY):
        st.step(i % 256, i)
        if i % ADAPT_EVERY == 0:
            s = max(1.0, float(sim.elastic.s_max.numpy()[0]))
            assert float(sim.control.w2_el.numpy()[0]) == pytest.approx(lam_rest * s * s, rel=1e-5)
            assert float(st.measured.w2_step.numpy()[0]) <= float(sim.control.w2_el.numpy()[0]) * (1 + 1e-6)


def test_stability_matrix_runs_every_case_on_the_chosen_bound_and_ground():
    # `gelparticles stability --step-bound B --contact C`: every case carries B and C; the
    # constraint has no stiffness, so its matrix leaves out the ground-stiffness rows
    from gelparticles.stability import matrix

    base = matrix(contact="barrier")
    assert {r["step_bound"] for r in base} == {"global"} and {r["contact"] for r in base} == {"barrier"}
    cm = matrix(step_bound="measured")          # the scene default ground: the constraint
    assert {r["step_bound"] for r in cm} == {"measured"} and {r["contact"] for r in cm} == {"constraint"}
    assert all(r["ground_stiffness"] == "auto" for r in cm)
    assert len(cm) == len(base) - sum(r["ground_stiffness"] != "auto" for r in base)


def test_the_measured_bound_stays_above_arpack_through_the_impact_and_the_flight():
    # The global step reads w2_step >= margin x the estimate, grown with the stiffening since it
    # was taken; the step is stable while w2_step covers the largest eigenvalue lambda_max of
    # M^-1 K (run.safety < 1 adds the rest). At every measurement of a whole impact and the flight
    # after it (V/Vc = 0.88, resolution 6; the ball leaves the ground near s = 4) the bound the step
    # reads, margin x the estimate, must hold 1.4 x ARPACK's lambda_max at the same positions
    # (measured: at least 1.69 with MEASURE_MIX = 0.5; a pure warm start, MEASURE_MIX = 0, falls to
    # 1.30 here after take-off, 1.17 at resolution 8, and to 0.96 at resolution 14, where the run
    # then blew up: docs/data/measured_bound_c14_v0.88_warm.json).
    sim = build(make_scene(impact__velocity_ratio=0.88, lattice__resolution=6, ground__contact="constraint",
                           run__step_bound="measured"))
    st = Stepper(sim)
    mb = st.measured
    tau = sim.scene.scales.time
    elastic = [t for t in sim.terms if t.elastic]
    worst, checked, i = np.inf, 0, 0
    while float(sim.t_device.numpy()[0]) < 5.0 * tau:
        i += 1
        x_before = sim.state.x.numpy().astype(np.float64) if i % MEASURE_EVERY == 0 else None
        st.step(i % 256, i)
        if x_before is not None:
            ref = stable_frequency_sq(sim.model, elastic, positions=x_before)
            worst = min(worst, float(mb.lam_meas.numpy()[0]) / ref)
            checked += 1
    assert checked >= 5
    assert worst >= 1.4, worst
