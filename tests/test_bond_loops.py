"""The two bond loops of the neo-Hookean term compute the same forces and energies: 'gather' (each
bond from both ends) and 'pairs' (each bond once, scattered to both ends)."""
import numpy as np
import pytest

from conftest import elastic_forces, make_scene
from gelparticles.build import build
from gelparticles.runner import simulate


def _deformed(sim, seed=0):
    """A smooth large deformation plus a 2 % h random part (non-affine: exercises every term)."""
    X = sim.model.lattice.positions
    h = sim.model.spacing
    rng = np.random.default_rng(seed)
    F = np.array([[1.1, 0.2, 0.0], [0.0, 0.8, 0.1], [0.05, 0.0, 1.05]])
    return X @ F.T + 0.02 * h * rng.standard_normal(X.shape) + 0.1 * h * np.sin(X / (3 * h))


@pytest.mark.parametrize("points", ["shells", "cubic"])
def test_pairs_equal_gather_in_float64(points):
    sims = {bl: build(make_scene(lattice__resolution=6, lattice__points=points, run__precision="float64",
                                 run__bond_loop=bl)) for bl in ("gather", "pairs")}
    x = _deformed(sims["gather"])
    f = {bl: elastic_forces(s, x) for bl, s in sims.items()}
    scale = np.abs(f["gather"]).max()
    # the same sums in another order: equal to float64 rounding
    assert np.abs(f["pairs"] - f["gather"]).max() < 1e-10 * scale
    for bl, s in sims.items():
        # Newton's third law: the elastic forces sum to zero (linear momentum is conserved)
        assert np.abs(f[bl].sum(axis=0)).max() < 1e-10 * scale * np.sqrt(len(x))
        s.elastic.update_energy(s.model, s.state)
    e = {bl: s.elastic.energy.numpy() for bl, s in sims.items()}
    assert np.allclose(e["pairs"], e["gather"], rtol=1e-10, atol=1e-12 * np.abs(e["gather"]).max())


def test_gather_impact_conserves_energy_and_matches_pairs():
    base = dict(lattice__resolution=5, impact__velocity_ratio=0.8)
    r = {bl: simulate(make_scene(run__bond_loop=bl, **base)) for bl in ("gather", "pairs")}
    for res in r.values():
        E0 = 0.5 * res.scene.scales.mass * res.scene.velocity**2
        # Verlet keeps the total energy to O(dt^2): the impact tests' 1e-2 bar
        assert np.max(np.abs(res.total_energy - E0)) / E0 < 1e-2
    # float32 sums in another order: F(t) agrees to rounding amplified over the impact
    s_g, f_g = r["gather"].smoothed_nd()
    s_p, f_p = r["pairs"].smoothed_nd()
    n = min(len(f_g), len(f_p))
    assert np.abs(f_p[:n] - f_g[:n]).max() < 1e-2 * f_g.max()


def test_auto_is_pairs_on_the_cpu():
    assert make_scene().bond_loop == "pairs"
    assert make_scene(run__bond_loop="gather").bond_loop == "gather"
