"""Gent's strain-stiffening gel (material.model = "gent", material.gent_limit = J_m): the shear part
-mu J_m/2 ln(1 - (I1 - 3)/J_m) in place of the neo-Hookean mu/2 (I1 - 3), checked against its
analytic stress under a homogeneous stretch, its neo-Hookean limit, and energy conservation."""
import math

import numpy as np
import pytest

from conftest import elastic_forces, make_scene
from gelparticles.build import build
from gelparticles.scene import SceneError

KERNEL_CUTOFF = 0.9     # kernels/neohookean.py GENT_CUTOFF


def _stretched(sim, lam):
    """Positions of the affine uniaxial stretch F = diag(1/sqrt(lam), 1/sqrt(lam), lam) (J = 1)."""
    X = sim.model.lattice.positions.astype(np.float64)
    F = np.diag([1 / math.sqrt(lam), 1 / math.sqrt(lam), lam])
    return X @ F.T, F


def _interior(sim):
    X = sim.model.lattice.positions
    r = np.linalg.norm(X - X.mean(axis=0), axis=1)
    return r < 0.4 * r.max()           # far from the surface: the patch test holds exactly there


def _stress(sim, xpos):
    """First Piola stress P = (B + c_s F / 2) K [Pa] of each particle at xpos."""
    elastic_forces(sim, xpos)
    t = sim.elastic
    B, F = t.B.numpy().astype(np.float64), t.F.numpy().astype(np.float64)
    K = np.linalg.inv(sim.model.Kinv.numpy().astype(np.float64))
    return np.einsum("nij,njk->nik", B + 0.5 * t.c_s * F, K), F


@pytest.mark.parametrize("lam, jm", [(1.3, 5.0), (1.8, 5.0), (2.5, 5.0), (3.0, 5.0), (1.8, 1e12)])
def test_uniaxial_stretch_gives_gents_stress(lam, jm):
    # J = 1: P = mu g F + lam' (1 - a) cof F with g = 1/(1 - x), x = (I1 - 3)/J_m, I1 = lam^2 + 2/lam
    # (continued quadratically beyond x = 0.9); the particle F is the affine F in the interior
    # (patch test), so the stress is the analytic one to round-off (float64)
    sim = build(make_scene(lattice__resolution=5, material__model="gent", material__gent_limit=jm,
                           run__precision="float64"))
    xpos, F = _stretched(sim, lam)
    P, Fp = _stress(sim, xpos)
    inner = _interior(sim)
    assert np.allclose(Fp[inner], F, atol=1e-9)
    t = sim.elastic
    I1 = lam**2 + 2 / lam
    x = (I1 - 3) / jm
    xc = KERNEL_CUTOFF
    g = 1 / (1 - x) if x < xc else 1 / (1 - xc) + (x - xc) / (1 - xc) ** 2
    cof = np.linalg.det(F) * np.linalg.inv(F).T
    want = t.mu * g * F + t.lam_p * (1.0 - t.a_rest) * cof
    assert np.allclose(P[inner], want, rtol=1e-7, atol=1e-7 * t.mu)
    # the stiffening against the neo-Hookean solid at the same stretch: the shear stress grows by g
    nh = build(make_scene(lattice__resolution=5, run__precision="float64"))
    Pn, _ = _stress(nh, xpos)
    dP = P[inner][:, 2, 2] - Pn[inner][:, 2, 2]
    assert np.allclose(dP, t.mu * (g - 1) * lam, rtol=1e-6, atol=1e-9 * t.mu)


def test_large_limit_is_the_neo_hookean_solid():
    # J_m -> infinity: the same forces as material.model = "neo-hookean" at a generic deformation
    rng = np.random.default_rng(1)
    nh = build(make_scene(lattice__resolution=4, run__precision="float64"))
    ge = build(make_scene(lattice__resolution=4, run__precision="float64", material__model="gent",
                          material__gent_limit=1e12))
    X = nh.model.lattice.positions.astype(np.float64)
    xpos = X @ np.array([[1.2, 0.1, 0.0], [0.0, 0.9, 0.05], [0.02, 0.0, 0.95]]).T \
        + 1e-3 * nh.model.spacing * rng.standard_normal(X.shape)
    f_nh, f_ge = elastic_forces(nh, xpos), elastic_forces(ge, xpos)
    assert np.allclose(f_ge, f_nh, rtol=1e-9, atol=1e-12 * np.abs(f_nh).max())


def test_the_continuation_is_smooth_at_the_cutoff():
    # g and the energy are continuous at x = 0.9 (the stress has no jump across the cutoff)
    jm = 2.0
    lam_c = None
    for lam in np.linspace(1.5, 2.5, 2001):       # the stretch at which x crosses 0.9
        if (lam**2 + 2 / lam - 3) / jm >= KERNEL_CUTOFF:
            lam_c = lam
            break
    sim = build(make_scene(lattice__resolution=4, material__model="gent", material__gent_limit=jm,
                           run__precision="float64"))
    inner = _interior(sim)
    p = [_stress(sim, _stretched(sim, lam)[0])[0][inner][:, 2, 2].mean() for lam in (lam_c - 1e-4, lam_c + 1e-4)]
    assert abs(p[1] - p[0]) < 1e-2 * abs(p[0])


def test_a_gent_impact_conserves_energy():
    # frictionless on the barrier (conservative): energy to the Verlet error, as the neo-Hookean run
    from gelparticles.runner import simulate
    s = simulate(make_scene(lattice__resolution=4, impact__velocity_ratio=0.8, material__model="gent",
                            material__gent_limit=3.0, ground__contact="barrier")).summary()
    assert s["status"] == "completed" and s["energy_error"] < 5e-3
    n = simulate(make_scene(lattice__resolution=4, impact__velocity_ratio=0.8, ground__contact="barrier")).summary()
    assert s["peak_force_nd"] > n["peak_force_nd"]      # the stiffer gel pushes harder


def test_gent_keys_are_checked():
    with pytest.raises(SceneError) as e:
        make_scene(material__model="gent")
    assert "material.gent_limit" in str(e.value)
    with pytest.raises(SceneError) as e:
        make_scene(material__gent_limit=10.0)
    assert "material.gent_limit" in str(e.value)
    with pytest.raises(SceneError):
        make_scene(material__model="gent", material__gent_limit=-1.0)


def test_the_step_bound_sees_the_shear_stiffening():
    # the stiffening factor of the global step bound grows with Gent's shear tangent (h = g + 2 g' I1 / J_m)
    # over the neo-Hookean value at the same stretch, and equals it for J_m -> infinity
    # (at nu = 0.499 lam' ~ 500 mu, so the shear adds a few % where the volumetric part dominates)
    def s_max(**over):
        sim = build(make_scene(lattice__resolution=4, run__precision="float64", **over))
        elastic_forces(sim, _stretched(sim, 2.0)[0])
        return float(sim.elastic.stiffening(sim.model).numpy()[0]), sim.elastic
    nh, _ = s_max()
    assert s_max(material__model="gent", material__gent_limit=1e12)[0] == pytest.approx(nh, rel=1e-9)
    ge, t = s_max(material__model="gent", material__gent_limit=3.0)
    I1 = 4.0 + 2 / 2.0                      # lam = 2: lam^2 + 2/lam, affine everywhere
    x = (I1 - 3) / 3.0
    g = 1 / (1 - x)
    h = g + 2 / 3.0 * g * g * I1
    assert ge == pytest.approx(nh * math.sqrt((t.lam_p + t.mu * h) / (t.lam_p + t.mu)), rel=1e-6)
    assert ge > nh
