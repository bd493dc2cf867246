"""Impact physics at CI size: conservation laws, Hertz at low speed, scale invariance, guards,
and that a scene builds only the terms it uses."""
import math

import numpy as np
import pytest
import warp as wp

from conftest import make_scene
from gelparticles import analysis, kernels_loader
from gelparticles.reduced import hertz_impact
from gelparticles.result import CONTACT_THRESHOLD
from gelparticles.runner import simulate
from gelparticles.build import build


@pytest.fixture(scope="module")
def impact_05():
    return simulate(make_scene(impact__velocity_ratio=0.5, lattice__resolution=6, ball__poissons_ratio=0.49))


def test_impulse_balance(impact_05):
    r = impact_05
    sc = r.scene.scales
    V_in = r.scene.velocity
    V_out = r.vz_cm[-1]
    # int F dt = M (V_in + V_out) (no other external force); F is summed exactly as the kicks apply it,
    # the 1 % bar is the issue's; we see ~1e-5 (float32 sums)
    assert r.impulse() == pytest.approx(sc.mass * (V_in + V_out), rel=0.01)
    assert r.summary()["impulse_nd"] == pytest.approx(1 + r.summary()["restitution"], rel=0.01)


def test_energy_conservation_without_damping(impact_05):
    r = impact_05
    E0 = 0.5 * r.scene.scales.mass * r.scene.velocity**2
    # kinetic + elastic (neo-Hookean + stabilisation) + barrier energy is conserved by the
    # (variational) forces; velocity Verlet keeps it to O(dt^2): 1 % bar
    assert np.max(np.abs(r.total_energy - E0)) / E0 < 0.01
    assert r.status == "completed"
    assert r.vz_cm[-1] > 0   # it left the ground


def test_observables_consistent(impact_05):
    r = impact_05
    s = r.summary()
    assert s["alpha_min"] < 1 and s["spreading_radius_max_nd"] > 1
    assert 0 < s["deformation_time_nd"] < s["contact_time_nd"]
    assert s["n_peaks"] == len(s["peak_times_nd"]) == len(s["peak_forces_nd"])
    assert s["peak_force_raw_nd"] >= s["peak_force_nd"] * 0.99
    # V / c_d with c_d = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)), from the scene's E, nu, rho
    E, nu, rho = r.scene.youngs_modulus, r.scene.poissons_ratio, r.scene.density
    c_d = math.sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * rho))
    assert s["velocity_over_wave_speed"] == pytest.approx(r.scene.velocity / c_d, rel=1e-9)
    # K_alpha + K_beta at the start is the impact energy; lateral share grows during spreading
    assert r.k_lateral.max() > 0.05 * r.k_vertical[0]


@pytest.mark.slow
def test_hertz_at_low_speed():
    # V/Vc = 0.05 at resolution 10 (CI size; README records 8-16): peak force and contact time within
    # 15 % of Hertz, Eq. (1) at Y_m of Eq. (3) and Eq. (5). The contact time of both is taken with the
    # same 1 % threshold of the peak (gelparticles.result.CONTACT_THRESHOLD).
    r = simulate(make_scene(impact__velocity_ratio=0.05, lattice__resolution=10, ball__poissons_ratio=0.499))
    h = hertz_impact(0.05)
    s = r.summary()
    assert s["peak_force_nd"] == pytest.approx(h.peak_force_nd, rel=0.15)
    t0, t1 = analysis.contact_interval(h.s, h.force_nd, CONTACT_THRESHOLD * h.force_nd.max())
    assert s["contact_time_nd"] == pytest.approx(t1 - t0, rel=0.15)
    assert s["n_peaks"] == 1


def test_scale_invariance():
    # same V/Vc and nu, different gel and radius: F/Fc (t/tau_c) must be the same curve
    a = simulate(make_scene(ball__gel="A6B6", ball__radius=0.01, impact__velocity_ratio=0.8, lattice__resolution=5,
                            run__precision="float64"))
    b = simulate(make_scene(ball__gel="A10B30", ball__radius=0.03, impact__velocity_ratio=0.8, lattice__resolution=5,
                            run__precision="float64"))
    assert len(a.s) == len(b.s)
    np.testing.assert_allclose(a.s, b.s, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(a.force_nd, b.force_nd, rtol=1e-6, atol=1e-7 * a.force_nd.max())


def test_deterministic_on_cpu():
    a = simulate(make_scene(lattice__resolution=4))
    b = simulate(make_scene(lattice__resolution=4))
    np.testing.assert_array_equal(a.force, b.force)


def test_only_the_terms_a_scene_needs():
    sim = build(make_scene(lattice__resolution=3))
    d = sim.describe()
    assert d["active_terms"] == ["neo-hookean", "ground"]     # no friction, gravity or damping
    assert d["trajectory_buffer"] is False
    sim = build(make_scene(lattice__resolution=3, ground__friction=0.5, gravity=9.8, material__viscosity=0.1))
    assert sim.describe()["active_terms"] == ["neo-hookean", "viscosity", "gravity", "ground", "friction"]
    sim = build(make_scene(lattice__resolution=3, material__model="spring"))
    assert sim.describe()["active_terms"] == ["spring", "ground"]


@pytest.mark.slow
def test_spring_material_runs_and_conserves_energy():
    # on the conservative barrier: the spring solid's own energy balance (the constraint ground
    # takes the landings' energy and adds its one-step stops to the integration error)
    r = simulate(make_scene(lattice__resolution=5, material__model="spring", impact__velocity_ratio=0.3,
                            ground__contact="barrier"))
    E0 = 0.5 * r.scene.scales.mass * r.scene.velocity**2
    assert r.status == "completed"
    assert np.max(np.abs(r.total_energy - E0)) / E0 < 0.01


@pytest.mark.slow
def test_friction_and_damping_dissipate():
    base = dict(lattice__resolution=5, impact__velocity_ratio=0.8)
    e_free = simulate(make_scene(**base)).summary()["restitution"]
    r_fric = simulate(make_scene(ground__friction=0.5, **base))
    r_visc = simulate(make_scene(material__viscosity=5.0, **base))
    r_cdmp = simulate(make_scene(ground__damping=0.3, ground__contact="barrier", **base))   # the barrier's damping
    for r in (r_fric, r_visc, r_cdmp):
        assert r.status == "completed"
        E0 = 0.5 * r.scene.scales.mass * r.scene.velocity**2
        assert r.total_energy[-1] < E0          # energy only leaves the ball
    assert r_visc.summary()["restitution"] < e_free


def test_friction_energy_only_decreases():
    # Coulomb friction opposes sliding, so its power is <= 0: on the constraint ground (whose own take
    # is in the total) the total energy may only fall, step on step, beyond the integration error
    # of the same frictionless impact (bar: that run's largest excursion, ~1e-3 at resolution 4), and
    # it falls by much more than that error overall
    base = dict(lattice__resolution=4, impact__velocity_ratio=1.0)
    free = simulate(make_scene(**base))
    fric = simulate(make_scene(ground__friction=0.5, **base))
    E0 = 0.5 * free.scene.scales.mass * free.scene.velocity**2
    eps = np.max(np.abs(free.total_energy - E0)) / E0
    e = fric.total_energy / E0
    assert fric.status == "completed"
    assert np.all(np.diff(e) < eps)            # never a rise beyond the integration error
    assert np.max(e) < 1.0 + eps
    assert e[-1] < 1.0 - 5 * eps               # and a loss well beyond it


def test_guard_stops_an_unstable_step(tmp_path):
    # a time step 3x beyond the stable limit must be stopped by a guard, never give NaN silently
    out = tmp_path / "bad.h5"
    r = simulate(make_scene(lattice__resolution=4, run__safety=3.0, run__adaptive=False), out=out)
    assert r.status == "stopped_by_guard"
    assert r.status_message
    from gelparticles.io import read_result
    rf = read_result(out)
    assert rf.status == "stopped_by_guard" and len(rf.observables["ground_force"]["time"]) > 0


def test_nearly_incompressible_pancake_is_stable():
    # nu = 0.499 at V/Vc = 3: no NaN, guards silent, the ball flattens and leaves
    r = simulate(make_scene(lattice__resolution=5, ball__poissons_ratio=0.499, impact__velocity_ratio=3.0))
    s = r.summary()
    assert s["status"] == "completed", s.get("status_message")
    assert math.isfinite(s["peak_force_nd"]) and s["alpha_min"] < 0.5
    assert s["energy_error"] < 0.02


@pytest.mark.slow
def test_ground_stiffness_auto_is_the_rigid_floor_limit():
    # A rigid floor: F(t) must not depend on the ground stiffness once the ground is no softer
    # than the gel itself. 'auto' = rho c_d^2 / E (the P-wave modulus, 167 E at nu = 0.499);
    # x4 changes the smoothed F(t) by 3.5 % L2 (shells, resolution 8, V/Vc = 0.8; 8-9 % on the
    # aligned cubic lattice), whereas a soft ground (1 E) adds a contact-layer mode (period ~7 h/Vc)
    # that changes it by 17 % (32 % with the old activation distance of h). Bars: 8 % and 12 %.
    def curve(**kw):     # the barrier ground, whose stiffness this is
        return simulate(make_scene(impact__velocity_ratio=0.8, lattice__resolution=8, ground__contact="barrier", **kw))
    base = curve()
    k = base.scene.ground_stiffness
    assert k == pytest.approx(0.501 / (1.499 * 0.002), rel=1e-3)   # (1-nu)/((1+nu)(1-2nu))
    from gelparticles.analysis import relative_l2

    def l2(r):
        return relative_l2(*base.smoothed_nd(), *r.smoothed_nd())
    assert l2(curve(ground__stiffness=4 * k)) < 0.08
    assert l2(curve(ground__stiffness=1.0)) > 0.12


def test_constraint_contact_balances_momentum_and_only_dissipates():
    # ground.contact = 'constraint': z_i >= h/2 enforced one step ahead. Impulse = M (V_in + V_out)
    # (the force is summed as the kicks apply it; 1 % bar); no particle centre below h/2 (float32
    # round-off: 1e-3 h); the landing particles' approach energy is lost, never gained.
    r = simulate(make_scene(impact__velocity_ratio=0.5, lattice__resolution=6, ground__contact="constraint"))
    assert r.status == "completed"
    assert r.impulse() == pytest.approx(r.scene.scales.mass * (r.scene.velocity + r.vz_cm[-1]), rel=0.01)
    h = r.scene.lattice_spacing
    assert r.min_z.min() > 0.5 * h - 1e-3 * h
    # energy balance: kinetic + elastic + what the constraint took (its accumulated work, the
    # ground_dissipated_energy column) is conserved to Verlet's O(dt^2) oscillation plus the error
    # of the work's trapezoid rule over steps where the landing is not completed in one step
    # (7.9e-4 measured here, 2.4e-4 for the barrier; the 4.6 % loss itself is 60x larger); what it
    # took is positive and never decreases
    E = r.total_energy
    lost = r.energy("ground_dissipated_energy")
    assert np.max(np.abs(E - E[0])) < 2e-3 * E[0]
    assert np.all(np.diff(lost) >= -1e-9 * E[0])
    s = r.summary()
    assert 0.02 < s["energy_dissipated_fraction"] < 0.2 and s["energy_error"] < 2e-3
    assert s["energy_dissipated_fraction"] == pytest.approx(lost[-1] / (0.5 * r.scene.scales.mass * r.scene.velocity**2))
    assert r.vz_cm[-1] > 0


@pytest.mark.parametrize("step_ratio", [1.0, 0.6, 1.7])
def test_constraint_accounts_its_work_in_the_half_kicks_that_apply_it(step_ratio):
    # One free particle (no other force) that would pass the plane z0 at the next drift: the
    # constraint's lambda acts in this step's closing half kick (v_a -> v_b) and the next step's
    # opening one, whose step dt' = step_ratio dt the adaptive control may have changed. At each
    # full step, where energies are sampled, kinetic energy + the accounted loss must equal the
    # energy before, exactly: a half kick of lambda over dt/2 from v to v' does the work
    # lambda dt/2 (v + v')/2 = 1/2 m (v'^2 - v^2) (no other force). float64: round-off only.
    # With dt' = dt the opening kick leaves v_c = (z0 - z)/dt and the particle lands on the plane.
    k = kernels_loader.get(wp.float64)
    m, h, z0, v_a = 2.0, 1e-3, 0.01, -1.5
    x = wp.array([[0.0, 0.0, z0 + 0.4 * h * abs(v_a)]], dtype=k.vec3)
    v = wp.array([[0.0, 0.0, v_a]], dtype=k.vec3)
    f = wp.zeros(1, dtype=k.vec3)
    mass = wp.array([m], dtype=wp.float64)
    inv = wp.array([1.0 / m], dtype=wp.float64)
    dt = wp.array([h], dtype=wp.float64)
    fn, e_c, v_kick, gf = (wp.zeros(1, dtype=wp.float64) for _ in range(4))
    wp.launch(k.ground_constraint, 1, inputs=[x, v, mass, z0, dt, 0], outputs=[f, fn, e_c, v_kick, gf])
    assert fn.numpy()[0] > 0
    wp.launch(k.kick, 1, inputs=[f, inv, dt], outputs=[v])               # closes the step: v_b
    ke0 = 0.5 * m * v_a**2
    v_b = v.numpy()[0][2]
    assert 0.5 * m * v_b**2 + e_c.numpy()[0] == pytest.approx(ke0, rel=1e-12)
    dt.assign(np.array([step_ratio * h]))                                 # the step changes here
    wp.launch(k.kick_drift, 1, inputs=[f, inv, dt], outputs=[v, x])      # opens the next
    if step_ratio == 1.0:
        assert x.numpy()[0][2] == pytest.approx(z0, rel=1e-12)            # on the plane
    f.zero_()
    wp.launch(k.ground_constraint, 1, inputs=[x, v, mass, z0, dt, 0], outputs=[f, fn, e_c, v_kick, gf])
    # this call adds the first lambda's opening-kick half (over dt') and the closing half of the new
    # lambda, which stops the particle on the plane (or slows it towards it)
    wp.launch(k.kick, 1, inputs=[f, inv, dt], outputs=[v])
    assert 0.5 * m * v.numpy()[0][2] ** 2 + e_c.numpy()[0] == pytest.approx(ke0, rel=1e-12)
    # and the next pair of half kicks, at yet another step, closes the account as well
    dt.assign(np.array([h]))
    wp.launch(k.kick_drift, 1, inputs=[f, inv, dt], outputs=[v, x])
    f.zero_()
    wp.launch(k.ground_constraint, 1, inputs=[x, v, mass, z0, dt, 0], outputs=[f, fn, e_c, v_kick, gf])
    wp.launch(k.kick, 1, inputs=[f, inv, dt], outputs=[v])
    assert 0.5 * m * v.numpy()[0][2] ** 2 + e_c.numpy()[0] == pytest.approx(ke0, rel=1e-12)
    assert x.numpy()[0][2] >= z0 - 1e-12                                  # never below the plane


@pytest.mark.slow
def test_elastic_landings_on_the_barrier_ripple_inelastic_ones_on_the_constraint_do_not():
    # The ripple of the raw F(t) (0.05 tau_c window minus 0.5 tau_c window, rms over 0.2 < s < 2,
    # V/Vc = 0.8) comes from the elastic landings of particles on the barrier, each a short force
    # pulse (docs/convergence.md, "The contact layer"): 0.99 Fc with the barrier at resolution 8,
    # 0.49 with the constraint, whose landings are inelastic (0.56 / 0.20 at resolution 12). The mean force over
    # the same interval is the same within 1 % (the impulse does not depend on the contact model).
    def ripple(r):
        s, f = r.s - r.touch_time_nd, r.force_nd
        s2, f2 = analysis.smooth(s, f, 0.5)
        return analysis.ripple_rms(s, f), float(np.mean(f2[(s2 > 0.2) & (s2 < 2.0)]))
    rb, mb = ripple(simulate(make_scene(impact__velocity_ratio=0.8, lattice__resolution=8, ground__contact="barrier")))
    rc, mc = ripple(simulate(make_scene(impact__velocity_ratio=0.8, lattice__resolution=8, ground__contact="constraint")))
    assert rc < 0.65 * rb
    assert mc == pytest.approx(mb, rel=0.01)


@pytest.mark.slow
def test_lattice_rotation():
    # (the cubic lattice; the shells' orientation independence is in test_points) a cubic lattice turned by 90 degrees about z is the same lattice: the same F(t) up to float32
    # summation order; a generic orientation keeps the conservation laws (impulse = M (V_in + V_out),
    # energy without damping, 1 % bars) and changes F_m only by the discretisation (15 % bar at
    # resolution 6, where the lattice ripple is 20-25 % rms of the peak; measured 11 %)
    def run(rot):
        return simulate(make_scene(impact__velocity_ratio=0.5, lattice__resolution=6, lattice__rotation=rot,
                                   lattice__points="cubic", ground__contact="barrier"))   # as its studies ran
    base, quarter, generic = run([0, 0, 0]), run([0, 0, 90]), run([37, 23, 11])
    s0, f0 = base.smoothed_nd()
    s1, f1 = quarter.smoothed_nd()
    assert np.max(np.abs(np.interp(s0, s1, f1) - f0)) < 2e-3 * f0.max()
    r = generic
    assert r.status == "completed"
    assert r.impulse() == pytest.approx(r.scene.scales.mass * (r.scene.velocity + r.vz_cm[-1]), rel=0.01)
    E0 = 0.5 * r.scene.scales.mass * r.scene.velocity ** 2
    assert np.max(np.abs(r.total_energy - E0)) / E0 < 0.01
    assert r.summary()["peak_force_nd"] == pytest.approx(base.summary()["peak_force_nd"], rel=0.15)


@pytest.mark.parametrize("contact", ["barrier", "constraint"])
def test_energy_error_counts_the_weight_in_its_reference(contact):
    # with gravity the total energy holds m g z: the reference of energy_error is the energy the
    # run starts with (kinetic + m g z above the ground), so energy_error is the integration's drift
    # alone, of the order of the run without gravity (velocity Verlet: O(dt^2)). Counted against
    # the kinetic energy alone it was 0.5 here. On the barrier the drift is ~2e-4; the constraint
    # stops a landing particle in one step, which at resolution 4 (a few particles per landing
    # ring) leaves ~1e-3 with or without gravity.
    from gelparticles.runner import simulate
    runs = {g: simulate(make_scene(lattice__resolution=4, impact__velocity_ratio=0.3, gravity=g,
                                   ground__contact=contact)).summary() for g in (0.0, 9.8)}
    assert all(s["status"] == "completed" for s in runs.values())
    assert abs(runs[9.8]["energy_error"] - runs[0.0]["energy_error"]) < 5e-4
    assert runs[9.8]["energy_error"] < (1e-3 if contact == "barrier" else 2e-3)


def test_summary_steps_are_the_run_s_own():
    # dt_initial is the step the run began with, so the smallest step is never above it, and the
    # cap's warning names the key that ended the run
    r = simulate(make_scene(lattice__resolution=3, run__max_duration_nd=0.1))
    s = r.summary()
    assert s["dt"] <= s["dt_initial"] == r.dt[0]
    if s["status"] == "ended_in_contact":
        assert any("run.max_duration_nd" in w for w in s["warnings"])


@pytest.mark.parametrize("extra", [{}, {"ground__contact": "barrier"}, {"run__step_bound": "measured"},
                                   {"run__save_every": 64}, {"material__loss_tangent": 0.07, "ball__gel": "A10B4"}])
def test_a_replayed_chunk_is_the_launch_by_launch_chunk(monkeypatch, extra):
    # from the second chunk on the runner replays a captured graph of a chunk's launches: the
    # record is the launch-by-launch loop's, bit for bit (the same kernels in the same order)
    from gelparticles import runner
    # (one thread: the split launches of run.threads > 1 are not replayed)
    scene = make_scene(lattice__resolution=4, impact__velocity_ratio=1.2, run__threads=1, **extra)
    monkeypatch.setenv("GELPARTICLES_NO_GRAPH", "1")
    a = runner.simulate(scene)
    monkeypatch.delenv("GELPARTICLES_NO_GRAPH")
    b = runner.simulate(scene)
    assert len(a.t) >= 2 * 256 and np.array_equal(a.force, b.force) and np.array_equal(a.t, b.t)
    assert np.array_equal(a.t_obs, b.t_obs) and all(np.array_equal(a.energies[k], b.energies[k]) for k in a.energies)
    if a.trajectory is not None:
        assert np.array_equal(a.trajectory["position"], b.trajectory["position"])
