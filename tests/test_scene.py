"""Scene validation: one-line errors naming the key; resolution of gels and speeds."""
import math
from pathlib import Path

import pytest

from gelparticles.materials import GELS
from pydantic import ValidationError

from gelparticles.scene import Scene, SceneError

#: the shipped scenes, found from this file (the tests may run from any folder)
SHIPPED = sorted((Path(__file__).resolve().parent.parent / "scenes").glob("*.toml"))
BASE = '[ball]\ngel = "A10B4"\n[impact]\nvelocity_ratio = 0.5\n'


def load(text, overrides=None):
    return Scene.from_toml_text(text, overrides)


def test_table_one_gels():
    # rho = E / Vc^2 ~ 1060 kg/m^3 for all four gels of Table I
    for g in GELS.values():
        assert 1040 < g.density < 1080
    s = load(BASE)
    assert s.scales.velocity == pytest.approx(3.42, rel=1e-12)
    assert s.velocity == pytest.approx(0.5 * 3.42)


@pytest.mark.parametrize("text,needle", [
    ('[ball]\ngel = "A10B4"\nyoungs_modulus = 1e4\n[impact]\nvelocity = 1.0', "ball.gel and ball.youngs_modulus"),
    ('[ball]\ngel = "A10B4"\n[impact]\nvelocity = 1.0\nvelocity_ratio = 0.3', "impact.velocity and impact.velocity_ratio"),
    (BASE + "[ball2]\nx = 1", "ball2"),
    ('[ball]\nyoungs_modulus = -3\ndensity = 1000\n[impact]\nvelocity = 1', "ball.youngs_modulus = -3"),
    ('[ball]\nradius = 0\ngel = "A6B6"\n[impact]\nvelocity = 1', "ball.radius = 0"),
    ('[ball]\nyoungs_modulus = 1e4\ndensity = 0\n[impact]\nvelocity = 1', "ball.density = 0"),
    ('[ball]\ngel = "A6B6"\npoissons_ratio = 0.5\n[impact]\nvelocity = 1', "ball.poissons_ratio = 0.5"),
    ('[ball]\ngel = "A6B6"\npoissons_ratio = 0.0\n[impact]\nvelocity = 1', "ball.poissons_ratio = 0.0"),
    (BASE + "[lattice]\nresolution = 1", "lattice.resolution = 1"),
    (BASE + '[lattice]\nresolution = "8"', "lattice.resolution = '8'"),
    (BASE + '[material]\nmodel = "linear"', "material.model = 'linear'"),
    ('[material]\nmodel = "spring"\n' + BASE.replace('gel = "A10B4"', 'gel = "A10B4"\npoissons_ratio = 0.45'), "0.25"),
    (BASE + "[ball]\n", "not valid TOML"),
    ('[ball]\ngel = "B1"\n[impact]\nvelocity = 1', "ball.gel = 'B1'"),
    ('[ball]\ngel = "A6B6"', "impact"),
    (BASE + '[ground]\ncontact = "constraint"\ndamping = 0.2', "ground.damping = 0.2: not used with ground.contact"),
    (BASE + '[ground]\ncontact = "constraint"\nstiffness = 10.0', "ground.stiffness = 10.0: not used"),
    (BASE + '[lattice]\nrotation = [30.0, 0.0]', "lattice.rotation"),
])
def test_rejections_are_one_line(text, needle):
    with pytest.raises(SceneError) as e:
        load(text)
    msg = str(e.value)
    assert needle in msg
    assert "\n" not in msg


def test_spring_default_poisson_is_its_fixed_value():
    s = load('[material]\nmodel = "spring"\n' + BASE)
    assert s.poissons_ratio == 0.25


def test_overrides_parse_toml_values():
    s = load(BASE, ["lattice.resolution=12", "impact.velocity=2.5", "material.model=spring",
                    "ground.friction=0.5", "run.adaptive=false"])
    assert s.lattice.resolution == 12 and isinstance(s.lattice.resolution, int)
    assert s.velocity == 2.5 and s.impact.velocity_ratio is None
    assert s.material.model == "spring" and s.ground.friction == 0.5 and s.run.adaptive is False
    with pytest.raises(SceneError, match="lattice.resolution = 0"):
        load(BASE, ["lattice.resolution=0"])
    with pytest.raises(SceneError, match="expected key.path=value"):
        load(BASE, ["lattice.resolution"])


def test_keyword_construction_validates():
    s = Scene(ball={"gel": "A6B6"}, impact={"velocity": 6.0})
    assert s.velocity_nd == pytest.approx(2.5)  # Table I Vc: 6.0 / 2.40 = 2.50 (caption says 2.56)
    with pytest.raises(ValidationError, match="impact.velocity"):
        Scene(ball={"gel": "A6B6"})


def test_smoothing_in_seconds():
    s = load(BASE + "[analysis]\nsmoothing_s = 0.0024")
    assert s.smoothing_nd == pytest.approx(0.0024 / s.scales.time)
    # the default 0.33 tau_c is the paper's 2.4 ms for A10B4 with R = 2.5 cm
    assert 0.0024 / load(BASE).scales.time == pytest.approx(0.33, abs=0.005)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_scenes_load(path):
    assert len(SHIPPED) >= 6
    s = Scene.from_toml(path)
    assert s.velocity > 0 and math.isfinite(s.velocity_nd)


def test_scene_key_reference_is_the_schemas():
    # docs/scene-keys.md carries the table generated from the schema: it cannot drift from it
    from gelparticles.scene import scene_key_reference

    doc = (Path(__file__).resolve().parent.parent / "docs" / "scene-keys.md").read_text()
    block = doc.split("<!-- scene-keys -->\n", 1)[1].split("<!-- /scene-keys -->", 1)[0]
    assert block == scene_key_reference()
    for key in ("ball.radius", "ground.adhesion", "run.bond_loop", "lattice.points"):
        assert f"`{key}`" in block


@pytest.mark.parametrize("over, key", [
    (["run.dt=1e-5", "run.safety=0.5"], "run.safety"),
    (["run.dt=1e-5", 'run.step_bound="measured"'], "run.step_bound"),
    (["run.adaptive=false", 'run.step_bound="measured"'], "run.step_bound"),
    (['run.step_bound="banded"'], "run.step_bound"),
])
def test_keys_a_fixed_step_would_drop_are_refused(over, key):
    from gelparticles.scene import Scene, SceneError
    base = {"ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 0.5}}
    with pytest.raises(SceneError) as e:
        Scene.from_dict(base).with_overrides(over)
    assert key in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("name", ["../../escape", "/abs", "a/b", "", ".hidden"])
def test_scene_name_is_a_file_name_never_a_path(name):
    from gelparticles.scene import Scene, SceneError
    with pytest.raises(SceneError) as e:
        Scene.from_dict({"name": name, "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 0.5}})
    assert "name" in str(e.value) and "\n" not in str(e.value)


def test_provenance_names_a_commit_or_says_unknown():
    # from a checkout: the git commit; from an installed copy: the commit setup.py recorded at
    # build time, or 'unknown' (a tree without git): never empty
    from gelparticles.provenance import source_commit
    c = source_commit()
    assert c == "unknown" or len(c.split("-")[0]) == 40


def test_from_toml_takes_a_shipped_name_as_the_cli_does():
    from gelparticles.scene import Scene, SceneError
    assert Scene.from_toml("fig2c").name == "fig2c_A10B4_3.0ms"
    with pytest.raises(SceneError):
        Scene.from_toml("no_such_scene_anywhere")


def test_an_override_that_replaces_a_key_says_so(tmp_path):
    # --set ball.gel on a scene that gives E and density replaces both: never silently
    from gelparticles.scene import Scene
    p = tmp_path / "e.toml"
    p.write_text('name = "e"\n[ball]\nyoungs_modulus = 1e4\ndensity = 1000.0\n[impact]\nvelocity_ratio = 0.5\n')
    sc = Scene.from_toml(p, ['ball.gel="A6B6"'])
    assert sc.ball.gel == "A6B6" and sc.ball.youngs_modulus is None
    assert len(sc.override_notes) == 2 and all("ball.gel replaces" in n for n in sc.override_notes)
    assert Scene.from_toml(p).override_notes == []
