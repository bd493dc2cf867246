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
    (dict(lattice__resolution=12, impact__velocity_ratio=0.8, ground__contact="constraint"), 0.005, "indicative"),
    (dict(lattice__resolution=8, impact__velocity_ratio=0.8, ground__contact="constraint"), 0.005, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=2.5, ground__contact="constraint"), 0.3, "unvalidated"),
    (dict(lattice__resolution=12, impact__velocity_ratio=0.8, ground__contact="constraint", ground__friction=0.5), 0.0,
     "unvalidated"),
])
def test_reliability_rule(over, late_hill, expected):
    r, note = reliability(make_scene(**over), "shoulder", late_hill)
    assert r == expected and note and "\n" not in note


def test_note_names_the_setting_outside_the_studies():
    r, note = reliability(make_scene(lattice__resolution=12, material__stabilization=2.0), "shoulder", 0.0)
    assert r == "unvalidated" and "material.stabilization = 2.0" in note


def test_constraint_note_names_its_energy_cost():
    r, note = reliability(make_scene(lattice__resolution=12, impact__velocity_ratio=1.5, ground__contact="constraint"),
                          "double", 0.15)
    assert r == "indicative" and "constraint" in note and "energy" in note
