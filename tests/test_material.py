"""The lattice material is what it claims: neo-Hookean stress, wave speeds, hourglass control,
and Lamb's vibration frequency of a free sphere."""
import math

import numpy as np
import pytest

from conftest import elastic_forces, make_scene
from lamb import spheroidal_frequency
from gelparticles.materials import lame_parameters, wave_speeds
from gelparticles.build import build
from gelparticles.runner import RawRecord, run_loop


def analytic_P(F, E, nu):
    """Our energy W = mu/2 (tr C - 3) + lam'/2 (J - a)^2 (lam' = lam + mu, a = 1 + mu/lam'):
    P = mu F + lam' (J - a) J F^-T."""
    lam, mu = lame_parameters(E, nu)
    lp = lam + mu
    J = np.linalg.det(F)
    return mu * F + lp * (J - (1 + mu / lp)) * J * np.linalg.inv(F).T


def virial_stress(sim, F):
    """-(1/V) sum_i f_i (x) X_i for the homogeneous deformation x = F X: equals dW/dF = P(F)
    exactly when the forces are the gradient of sum_i V_i W(F_i)."""
    X = sim.model.lattice.positions
    f = elastic_forces(sim, X @ F.T)
    return -(f.T @ X) / sim.model.lattice.volumes.sum()


STRETCH = 1.5
CASES = {
    "uniaxial_stretch_isochoric": np.diag([STRETCH ** -0.5, STRETCH ** -0.5, STRETCH]),
    "uniaxial_compression_isochoric": np.diag([0.6 ** -0.5, 0.6 ** -0.5, 0.6]),
    "simple_shear": np.array([[1.0, 0.8, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    "compression_J_0.97": np.diag([1.0, 1.0, 0.97]),
}


@pytest.mark.parametrize("points", ["shells", "cubic"])
@pytest.mark.parametrize("name", list(CASES))
def test_homogeneous_deformation_gives_analytic_stress(name, points):
    F = CASES[name]
    sim = build(make_scene(ball__poissons_ratio=0.49, run__precision="float64", lattice__resolution=4,
                           lattice__points=points))
    E = sim.scene.youngs_modulus
    X = sim.model.lattice.positions
    elastic_forces(sim, X @ F.T)
    # the correspondence deformation gradient is exact for affine fields, surface particles too
    Fi = sim.elastic.F.numpy()
    np.testing.assert_allclose(Fi, np.broadcast_to(F, Fi.shape), atol=1e-10)
    # lattice stress (virial) = analytic P(F); float64 assembly -> relative 1e-9
    P = virial_stress(sim, F)
    Pa = analytic_P(F, E, 0.49)
    np.testing.assert_allclose(P, Pa, atol=1e-9 * np.abs(Pa).max())
    if abs(np.linalg.det(F) - 1) < 1e-12:
        # at J = 1 this is the classical incompressible neo-Hookean P = mu (F - F^-T)
        mu = lame_parameters(E, 0.49)[1]
        np.testing.assert_allclose(P, mu * (F - np.linalg.inv(F).T), atol=1e-9 * np.abs(Pa).max())


def wave_speed_on_lattice(sim, polar, wavelength_h):
    """c(k) from the interior response to a plane wave u = a e sin(k X_x)."""
    lat = sim.model.lattice
    h = lat.spacing
    X = lat.positions
    k = 2 * math.pi / (wavelength_h * h)
    a = 1e-4 * h
    comp = 0 if polar == "longitudinal" else 2
    e = np.eye(3)[comp]
    u = a * np.sin(k * X[:, 0])[:, None] * e[None, :]
    f = elastic_forces(sim, X + u)
    inner = (np.linalg.norm(X, axis=1) < X[:, 0].max() - 4.5 * h) & (np.abs(u[:, comp]) > 0.5 * a)
    m = sim.scene.density * lat.volumes[inner]
    w2 = -(f[inner] * u[inner]).sum(axis=1) / (m * (u[inner] ** 2).sum(axis=1))
    assert np.std(w2) / np.mean(w2) < 1e-3      # an eigenmode of the interior lattice
    return np.sqrt(np.mean(w2)) / k, k


@pytest.mark.parametrize("polar", ["longitudinal", "shear"])
def test_plane_wave_speed_matches_continuum(polar):
    # Interior particles (farther than 2 horizons from the surface) see the infinite lattice, where a
    # plane wave is an eigenmode: f_i = -m omega(k)^2 u_i. The lattice disperses as
    # omega^2 = c^2 k^2 (1 - beta k^2 + ...); Richardson extrapolation of c(k)^2 from two wavelengths
    # gives the long-wave speed, which must be the continuum c_d = sqrt((lam + 2 mu)/rho) or
    # c_s = sqrt(mu/rho).
    nu = 0.3
    sim = build(make_scene(ball__poissons_ratio=nu, run__precision="float64", lattice__resolution=14,
                           lattice__points="cubic"))   # plane waves are eigenmodes of the interior lattice
    c1, k1 = wave_speed_on_lattice(sim, polar, 16)
    c2, k2 = wave_speed_on_lattice(sim, polar, 24)
    c0 = math.sqrt((c2**2 * k1**2 - c1**2 * k2**2) / (k1**2 - k2**2))
    cd, cs = wave_speeds(sim.scene.youngs_modulus, sim.scene.density, nu)
    ref = cd if polar == "longitudinal" else cs
    # neglected O(k^4) term: with k h <= 0.4 the extrapolated speed is within 1.5 %
    assert c0 == pytest.approx(ref, rel=0.015)
    # and the finite-k speeds approach it from one side, monotonically
    assert abs(c2 - ref) < abs(c1 - ref)


def checkerboard(lat):
    return ((-1.0) ** lat.lattice_index.sum(axis=1))[:, None] * np.array([0, 0, 1.0])[None, :]


def test_hourglass_mode_zero_energy_without_stabilisation():
    # the cubic lattice's checkerboard (the shells have no such mode: test_points.test_zero_energy_modes)
    for G, expect_zero in ((0.0, True), (0.1, False)):
        sim = build(make_scene(material__stabilization=G, run__precision="float64", lattice__resolution=8,
                               lattice__points="cubic"))
        lat = sim.model.lattice
        u = 1e-4 * lat.spacing * checkerboard(lat)
        f = elastic_forces(sim, lat.positions + u)
        inner = np.linalg.norm(lat.positions, axis=1) < lat.positions[:, 0].max() - 4.5 * lat.spacing
        fi = f[inner]
        scale = sim.scene.youngs_modulus * lat.spacing * 1e-4 * lat.spacing
        if expect_zero:
            # the checkerboard leaves every interior F_i = I: a zero-energy mode of correspondence PD
            assert np.abs(fi).max() < 1e-6 * scale
        else:
            # the bond-level term resists it: restoring force on every interior particle
            assert np.all((fi * u[inner]).sum(axis=1) < 0)
            assert np.abs(fi).max() > 1e-2 * scale


def free_ball(sim, u0=None, v0=None, duration_nd=4.0):
    """Run the ball far from the ground with initial displacement u0 / velocity v0 (N, 3)."""
    import warp as wp
    m = sim.model
    vec3 = wp.types.vector(3, m.scalar)
    X = m.lattice.positions + np.array([0, 0, 50 * sim.scene.ball.radius])
    x = X + (u0 if u0 is not None else 0)
    sim.state.x.assign(wp.array(x, dtype=vec3))
    sim.state.v.assign(wp.array(v0 if v0 is not None else np.zeros_like(x), dtype=vec3))
    sim.scene.run.duration = duration_nd * sim.scene.scales.time
    rec = RawRecord()
    run_loop(sim, rec)
    return rec, sim.state.x.numpy() - np.array([0, 0, 50 * sim.scene.ball.radius]), m.lattice.positions


@pytest.mark.slow
def test_hourglass_mode_stays_bounded_with_stabilisation():
    amps = {}
    for G in (0.0, 0.1):
        sim = build(make_scene(material__stabilization=G, lattice__resolution=10, impact__velocity_ratio=0.01,
                               run__precision="float64", lattice__points="cubic"))
        lat = sim.model.lattice
        v0 = 1e-3 * sim.scene.scales.velocity * checkerboard(lat)
        rec, x, X = free_ball(sim, v0=v0, duration_nd=3.0)
        cb = checkerboard(lat)[:, 2]
        t_end = np.concatenate(rec.t)[-1]
        inner = np.linalg.norm(X, axis=1) < 0.4 * sim.scene.ball.radius
        amps[G] = np.mean(np.abs(((x - X)[:, 2] * cb)[inner])) / (1e-3 * sim.scene.scales.velocity * t_end)
    # G = 0: a zero-frequency mode drifts freely, |u| = v0 t (ratio ~1)
    assert amps[0.0] > 0.7
    # G = 0.1: it oscillates instead (ratio = |sin(w t)|/(w t) << 1)
    assert amps[0.1] < 0.1


@pytest.mark.slow
def test_lamb_fundamental_spheroidal_mode():
    # free ball in the l = 2 shape (v = a (x, y, -2z)): elastic energy oscillates at 2 omega, with
    # omega R / c_s from Lamb's frequency equation (tests/lamb.py)
    nu = 0.45
    res = 7
    sim = build(make_scene(ball__poissons_ratio=nu, lattice__resolution=res, impact__velocity_ratio=0.01,
                           run__precision="float64", run__observe_every=1))
    X = sim.model.lattice.positions
    a = 1e-3 * sim.scene.scales.velocity / sim.scene.ball.radius
    v0 = a * X * np.array([1.0, 1.0, -2.0])
    rec, _, _ = free_ball(sim, v0=v0, duration_nd=12.0)
    obs = np.concatenate(rec.obs)
    t = np.concatenate(rec.t_obs)
    ke = obs[:, 0] + obs[:, 1]
    # period of the kinetic energy = half the mode period: mean spacing of its maxima
    from scipy.signal import find_peaks
    idx, _ = find_peaks(ke, prominence=0.2 * ke.max())
    T_half = np.mean(np.diff(t[idx]))
    omega = math.pi / T_half
    _, cs = wave_speeds(sim.scene.youngs_modulus, sim.scene.density, nu)
    xi = omega * sim.scene.ball.radius / cs
    xi_lamb = spheroidal_frequency(2, nu)       # 2.661 at nu = 0.45
    # measured: -3.4 %, -0.9 %, -0.7 % at resolution 5, 7, 9 (README); 5 % at resolution 7 leaves room
    # for the float32/float64 and step-size differences without hiding a wrong modulus (nu = 0.25 vs
    # 0.45 differ by 0.8 % only, but a 10 % error in mu shifts it by 5 %)
    assert xi == pytest.approx(xi_lamb, rel=0.05)


@pytest.mark.slow
def test_lamb_reference_values():
    # Lamb (1882): l = 2 fundamental omega R/c_s = 2.640 at nu = 1/4, -> 2.666 incompressible
    assert spheroidal_frequency(2, 0.25) == pytest.approx(2.6399, abs=2e-4)
    assert spheroidal_frequency(2, 0.4999) == pytest.approx(2.6656, abs=2e-3)
