import os
import sys
from pathlib import Path

# the suite writes nothing into the source tree, Python's bytecode caches included (the children
# that the command-line tests start inherit it): tests/test_zz_source_tree.py checks
sys.dont_write_bytecode = True
os.environ["PYTHONDONTWRITEBYTECODE"] = "1"

import numpy as np
import pytest
import warp as wp
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

#: Hypothesis draws the same examples on every run ("ci", the default: a test fails or passes by the
#: code, never by the draw) and keeps no example database in the source tree. "seeded" draws from
#: pytest's --hypothesis-seed=N instead (studies/hypothesis_seeds.py runs it under 20 seeds).
set_hypothesis_home_dir(Path.home() / ".cache" / "gelparticles" / "hypothesis")   # its caches, not ./.hypothesis
settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
settings.register_profile("seeded", derandomize=False, database=None, print_blob=True)
settings.load_profile(os.environ.get("GELPARTICLES_HYPOTHESIS", "ci"))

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


ROOT = Path(__file__).resolve().parent.parent


def tree_state(root: Path = ROOT) -> dict:
    """Every file and folder under the source tree, ignored ones included (.git left out): relative
    path -> (size, mtime_ns) for files, None for folders."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        if Path(dirpath) == root:
            dirnames[:] = [d for d in dirnames if d != ".git"]
        out[os.path.relpath(dirpath, root) + "/"] = None
        for f in filenames:
            p = os.path.join(dirpath, f)
            st = os.lstat(p)
            out[os.path.relpath(p, root)] = (st.st_size, st.st_mtime_ns)
    return out


def pytest_sessionstart(session):
    session.config.stash[TREE_KEY] = tree_state()


TREE_KEY = pytest.StashKey[dict]()
