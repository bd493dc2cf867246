"""The term protocol: what a term declares reaches the observables, the energy, the step and F(t);
proved on ground adhesion, a term added by the recipe of docs/adding-a-term.md."""
import numpy as np
import pytest

from conftest import make_scene
from gelparticles.build import build
from gelparticles.runner import simulate
from gelparticles.scene import SceneError


def test_declared_columns_and_energies():
    sim = build(make_scene(lattice__resolution=3, gravity=9.8, ground__adhesion=0.01))
    names = sim.observables.names
    # each energy-carrying term adds its column; the total energy sums the kinetic and those
    for col in ("elastic_energy", "ground_dissipated_energy", "gravity_energy", "adhesion_energy", "min_J"):
        assert col in names
    assert set(sim.observables.energy_columns) == {"kinetic_energy_vertical", "kinetic_energy_lateral",
                                                   "elastic_energy", "ground_dissipated_energy", "gravity_energy",
                                                   "adhesion_energy"}
    assert sim.describe()["active_terms"] == ["neo-hookean", "gravity", "ground", "adhesion"]
    # a scene without adhesion builds neither the term nor its column
    sim = build(make_scene(lattice__resolution=3))
    assert "adhesion_energy" not in sim.observables.names and "adhesion" not in sim.describe()["active_terms"]


@pytest.fixture(scope="module")
def sticky():
    base = dict(lattice__resolution=5, impact__velocity_ratio=0.3)
    free = simulate(make_scene(**base))
    # gamma in units of E R: the impact energy is ~0.19 E R^3 at V/Vc = 0.3 and the contact area
    # ~(R/2)^2 pi, so gamma = 0.02 E R binds ~10 % of it
    E, R = free.scene.youngs_modulus, free.scene.ball.radius
    stuck = simulate(make_scene(ground__adhesion=0.02 * E * R, **base))
    return free, stuck


def test_adhesion_conserves_energy_and_momentum(sticky):
    free, r = sticky
    assert r.status == "completed"
    M, V = r.scene.scales.mass, r.scene.velocity
    E0 = 0.5 * M * V**2
    # the adhesive pull is conservative: kinetic + elastic + barrier + adhesion energy is constant to
    # the O(dt^2) error of Verlet; the 1e-2 bar is the impact tests' (we see ~1e-4)
    assert np.max(np.abs(r.total_energy - E0)) / E0 < 1e-2
    assert r.energies["adhesion_energy"].min() < 0
    # F(t) is the net normal force on the floor, the pull included: int F dt = M (V_in + V_out)
    assert r.force.min() < 0
    assert r.impulse() == pytest.approx(M * (V + r.vz_cm[-1]), rel=1e-3)


def test_adhesion_lowers_the_rebound(sticky):
    free, r = sticky
    # the ball leaves the well with gamma x (contact area) less kinetic energy
    assert r.summary()["restitution"] < free.summary()["restitution"] - 0.02


def test_adhesion_range_must_start_outside_the_well():
    with pytest.raises(SceneError, match="ground.adhesion_range"):
        make_scene(ground__adhesion=1.0, ground__adhesion_range=1.0)
