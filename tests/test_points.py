"""The shell point set (lattice.points = "shells"): exact volumes, patch-test weights, the bulk
modulus in an inhomogeneous deformation, hourglass control, and independence of orientation/seed."""
import math

import numpy as np
import pytest

from conftest import elastic_forces, make_scene
from gelparticles.build import build
from gelparticles.lattice import _patch_residual, build_lattice
from gelparticles.runner import simulate
from gelparticles.analysis import relative_l2

R = 0.025


@pytest.mark.slow
@pytest.mark.parametrize("res", [3, 6, 9])
def test_shell_volumes_masses_and_bonds(res):
    lat = build_lattice(R, res, 2.0, points="shells")
    # volumes sum to the exact sphere (4 pi/3) R^3: each shell's volume is split equally
    assert lat.volumes.sum() == pytest.approx(4 / 3 * math.pi * R**3, rel=1e-12)
    # one particle per h^3 (shell counts are rounded: within 10 % of the cell volume)
    h = lat.spacing
    assert np.all(np.abs(lat.volumes / h**3 - 1) < 0.1)
    # the outer shell is a sphere, half a shell inside R
    r = np.linalg.norm(lat.positions, axis=1)
    assert np.ptp(r[lat.surface]) < 1e-12 * R
    assert r[lat.surface][0] < R and r.max() == pytest.approx(r[lat.surface][0])
    # bonds symmetric, weights symmetric and positive
    rows = np.repeat(np.arange(lat.count), lat.neighbor_counts())
    w = {(i, j): wij for i, j, wij in zip(rows.tolist(), lat.neighbors.tolist(), lat.weights().tolist())}
    assert all(w[(j, i)] == pytest.approx(wij, rel=1e-12) for (i, j), wij in w.items())
    assert min(w.values()) > 0
    # masses follow the volumes
    sim = build(make_scene(lattice__resolution=res))
    assert sim.model.mass.numpy().sum() == pytest.approx(sim.scene.scales.mass, rel=1e-6)


def test_seed_changes_the_points_not_the_ball():
    a = build_lattice(R, 6, 2.0, points="shells", seed=0)
    b = build_lattice(R, 6, 2.0, points="shells", seed=1)
    assert a.count == b.count
    assert not np.allclose(np.sort(a.positions[:, 2]), np.sort(b.positions[:, 2]))
    assert a.volumes.sum() == pytest.approx(b.volumes.sum(), rel=1e-12)


@pytest.mark.parametrize("deformation", ["dilatation", "shear"])
def test_patch_test_on_shells(deformation):
    # A homogeneous deformation x = F X gives every particle the same F and hence the same stress P;
    # the correspondence force on an interior particle is then f_i = V_i P r_i with
    # r_i = sum_j w_ij V_j (K_i^-1 + K_j^-1) xi_ij, which vanishes for a symmetric neighbourhood. On
    # shells the weights make r_i ~ 0; without them the interior feels a spurious force of the order of
    # the surface traction. Scale: the traction force on one particle, stress x h^2.
    sim = build(make_scene(ball__poissons_ratio=0.499, lattice__resolution=8, run__precision="float64"))
    lat = sim.model.lattice
    X, h = lat.positions, lat.spacing
    eps = 1e-4
    if deformation == "dilatation":
        F = np.eye(3) * (1 + eps)
        lam, mu = sim.model.lame
        scale = (lam + 2 * mu) * eps * h * h
    else:
        F = np.eye(3) + eps * np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0]])
        scale = sim.model.lame[1] * eps * h * h
    f = elastic_forces(sim, X @ F.T)
    interior = np.linalg.norm(X, axis=1) <= R - lat.horizon
    surface_typical = np.median(np.linalg.norm(f[lat.surface], axis=1)) / scale
    assert surface_typical > 0.5                       # the free surface carries the traction
    # measured 1e-2 at resolution 8-10 (the iteration leaves ~1 % of the unweighted residual)
    assert np.abs(f[interior]).max() / scale < 0.05
    # the residual the weights remove is large: the test can fail
    pairs = lat.bonds()
    r1, _, _ = _patch_residual(X, lat.volumes, pairs, np.ones(len(pairs)))
    before, after = lat.patch_residual
    assert before == pytest.approx(np.abs(r1[interior]).max(), rel=1e-6)
    assert after < 0.05 * before


def test_breathing_mode_honours_the_bulk_modulus():
    # Free ball in the l = 0 shape (v = a X) at nu = 0.499: the breathing frequency from Lamb's
    # equation (lambda/mu + 2) x j0(x) = 4 j1(x), x = omega R / c_d (tests/lamb.py), probes the
    # bulk modulus in an inhomogeneous (radially varying) deformation. Kinetic energy oscillates at
    # twice the mode frequency; its dominant spectral line gives omega. Measured at resolution 8:
    # -1.0 % (shells), -2.4 % (cubic); a 1 % error in lambda + 2 mu moves it by 0.5 %, and an
    # unweighted shell ball gives x ~ 0.4 (a spurious shear response dominates): 3 % bar.
    from test_material import free_ball
    from lamb import breathing_frequency
    from gelparticles.materials import wave_speeds

    nu = 0.499
    for points in ("shells", "cubic"):
        sim = build(make_scene(ball__poissons_ratio=nu, lattice__resolution=8, lattice__points=points,
                               impact__velocity_ratio=0.01, run__precision="float64", run__observe_every=1))
        X = sim.model.lattice.positions
        a = 1e-4 * sim.scene.scales.velocity / R
        rec, _, _ = free_ball(sim, v0=a * X, duration_nd=1.0)
        t = np.concatenate(rec.t_obs)
        obs = np.concatenate(rec.obs)
        ke = obs[:, 0] + obs[:, 1]
        tu = np.linspace(t[0], t[-1], 4096)
        ku = np.interp(tu, t, ke) - ke.mean()
        spec = np.abs(np.fft.rfft(ku * np.hanning(len(ku))))
        freq = np.fft.rfftfreq(len(ku), tu[1] - tu[0])
        cd, _ = wave_speeds(sim.scene.youngs_modulus, sim.scene.density, nu)
        x = 2 * math.pi * freq[np.argmax(spec)] / 2 * R / cd
        assert x == pytest.approx(breathing_frequency(nu), rel=0.03), points


def _strain_operator(lat):
    """Dense (6N, 3N) map u -> sym(dF_i) of the linearised correspondence gradient
    dF_i = sum_j w_ij V_j (u_j - u_i) (x) xi_ij K_i^-1 (the operator whose null space is the
    zero-energy modes of the unstabilised model)."""
    from gelparticles.model import shape_tensors

    n = lat.count
    Kinv = np.linalg.inv(shape_tensors(lat))
    rows = np.repeat(np.arange(n), lat.neighbor_counts())
    xi = lat.positions[lat.neighbors] - lat.positions[rows]
    g = np.einsum("bl,blm->bm", (lat.weights() * lat.volumes[lat.neighbors])[:, None] * xi, Kinv[rows])
    B = np.zeros((n, 3, 3, n, 3))   # dF_i[k, m] / du_j[k'] = delta_kk' g_m
    for k in range(3):
        np.add.at(B, (rows, k, slice(None), lat.neighbors, k), g)
        np.add.at(B, (rows, k, slice(None), rows, k), -g)
    S = 0.5 * (B + B.transpose(0, 2, 1, 3, 4))
    iu = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
    return np.stack([S[:, a, b] for a, b in iu], axis=1).reshape(6 * n, 3 * n)


@pytest.mark.slow
def test_zero_energy_modes():
    # Without the bond-level term the correspondence energy is sum_i V_i W(F_i): a displacement that
    # leaves every sym(dF_i) zero costs nothing. Only the six rigid motions may do so. On the cubic
    # lattice the interior checkerboard family is such a mode (test_material), lifted here only by the
    # surface; the shells have no symmetric neighbourhoods, and their softest non-rigid field strains
    # the ball more than the cubic lattice's (singular values relative to the largest, resolution 6:
    # 0.044 against 0.030).
    lowest = {}
    for points in ("shells", "cubic"):
        lat = build_lattice(R, 6, 2.0, points=points)
        sv = np.sort(np.linalg.svd(_strain_operator(lat), compute_uv=False))
        sv = sv / sv.max()
        assert np.all(sv[:6] < 1e-10)                # translations and (infinitesimal) rotations
        lowest[points] = sv[6]
    assert lowest["shells"] > 1e-3
    assert lowest["shells"] > lowest["cubic"]


@pytest.mark.slow
def test_orientation_and_seed_independence():
    # Shells have no lattice planes: turning the ball or drawing other shell rotations changes the
    # smoothed F(t) only by the discretisation noise. Resolution 8, V/Vc = 0.5 (CI size): measured
    # worst L2 to the mean of the four runs 2.8 % (shells), 6.8 % for the same turns of the cubic
    # lattice, whose aligned and turned runs differ by ~12 %. Bars: 4.5 % and 9 %.
    def curve(points, rot, seed=0):
        r = simulate(make_scene(impact__velocity_ratio=0.5, lattice__resolution=8, lattice__rotation=rot,
                                lattice__seed=seed, lattice__points=points))
        s, f = r.smoothed_nd()
        return s - r.touch_time_nd, f
    runs = [curve("shells", rot, seed) for rot, seed in
            (([0.0, 0.0, 0.0], 0), ([37.0, 23.0, 11.0], 0), ([0.0, 0.0, 0.0], 1), ([53.0, 17.0, 29.0], 2))]
    s0 = runs[0][0]
    F = np.array([np.interp(s0, s, f, left=0, right=0) for s, f in runs])
    mean = F.mean(axis=0)
    errs = [relative_l2(s0, mean, s0, f) for f in F]
    assert max(errs) < 0.045, errs
    # the same test on the cubic lattice fails: its F(t) depends on the orientation
    aligned, turned = curve("cubic", [0.0, 0.0, 0.0]), curve("cubic", [37.0, 23.0, 11.0])
    assert relative_l2(*aligned, *turned) > 0.09


def test_p_wave_speed_on_shells_at_nu_0499():
    # A longitudinal plane wave u = a e_x sin(k X_x) in the interior of the shell ball at nu = 0.499:
    # omega(k)^2 from the interior Rayleigh quotient -sum f.u / sum m u^2 at wavelengths 16 h and 24 h,
    # Richardson-extrapolated in k^2 (omega^2 = c^2 k^2 (1 - beta k^2)), must be the continuum
    # c_d = sqrt((lambda + 2 mu)/rho): the ball honours its bulk modulus in an inhomogeneous
    # deformation. Measured -0.14 % at resolution 14 (cubic lattice at nu = 0.3: test_material);
    # neglected O(k^4): 1.5 % bar.
    from gelparticles.materials import wave_speeds

    nu = 0.499
    sim = build(make_scene(ball__poissons_ratio=nu, run__precision="float64", lattice__resolution=14))
    lat = sim.model.lattice
    h, X = lat.spacing, lat.positions
    inner = np.linalg.norm(X, axis=1) < R - 4.5 * h
    speeds = []
    for wavelength_h in (16, 24):
        k = 2 * math.pi / (wavelength_h * h)
        u = 1e-4 * h * np.sin(k * X[:, 0])[:, None] * np.array([1.0, 0.0, 0.0])[None, :]
        f = elastic_forces(sim, X + u)
        m = sim.scene.density * lat.volumes[inner][:, None]
        w2 = -(f[inner] * u[inner]).sum() / (m * u[inner] ** 2).sum()
        speeds.append((math.sqrt(w2) / k, k))
    (c1, k1), (c2, k2) = speeds
    c0 = math.sqrt((c2**2 * k1**2 - c1**2 * k2**2) / (k1**2 - k2**2))
    cd, _ = wave_speeds(sim.scene.youngs_modulus, sim.scene.density, nu)
    assert c0 == pytest.approx(cd, rel=0.015)
    assert abs(c2 - cd) < abs(c1 - cd)          # the longer wave is the closer one
