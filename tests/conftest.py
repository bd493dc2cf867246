import sys
import numpy as np
import pytest
import warp as wp

from gelparticles.scene import Scene
from gelparticles.build import build

wp.config.quiet = True

#: the command line as a subprocess: -P keeps the working folder (the repository root) off sys.path,
#: so the child imports the installed package, as a user's shell does
CLI = [sys.executable, "-P", "-m", "gelparticles.cli"]


def make_scene(**over) -> Scene:
    """A small scene; keyword overrides as 'section.key' -> value (use __ for the dot)."""
    base = {"name": "t", "ball": {"gel": "A10B4", "radius": 0.025}, "impact": {"velocity_ratio": 0.5},
            "lattice": {"resolution": 5}}
    items = [f"{k.replace('__', '.')}={v!r}" if isinstance(v, str) else f"{k.replace('__', '.')}={str(v).lower() if isinstance(v, bool) else v}"
             for k, v in over.items()]
    return Scene.from_dict(base).with_overrides(items)


def elastic_forces(sim, xpos: np.ndarray) -> np.ndarray:
    """Forces [N] of the elastic term alone at positions xpos (N, 3)."""
    m = sim.model
    vec3 = wp.types.vector(3, m.scalar)
    sim.state.x.assign(wp.array(xpos, dtype=vec3, device=m.device))
    sim.state.f.zero_()
    sim.elastic.apply(m, sim.state)
    return sim.state.f.numpy().astype(np.float64)


@pytest.fixture
def built():
    def _b(**over):
        return build(make_scene(**over))
    return _b
