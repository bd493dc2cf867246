"""Scenes ship with the package and resolve by name from any folder; runs never overwrite another
scene's file silently."""
import json
import subprocess
import sys

import pytest

from conftest import CLI

from gelparticles.scene import SceneError
from gelparticles.shipped import resolve, shipped


def cli(*args, cwd):
    return subprocess.run([*CLI, *args], capture_output=True, text=True,
                          cwd=cwd)


def test_shipped_scenes_listed_and_resolved_by_prefix():
    names = [s["name"] for s in shipped()]
    assert "fig2c_A10B4_3.0ms" in names and "hertz_low_speed" in names
    assert resolve("fig2c").name == "fig2c_A10B4_3.0ms.toml"
    with pytest.raises(SceneError, match="more than one shipped scene"):
        resolve("fig2")
    with pytest.raises(SceneError, match="no shipped scene starts with"):
        resolve("nothing_like_it")


@pytest.mark.slow
def test_scenes_command_and_run_by_name_outside_the_tree(tmp_path):
    p = cli("scenes", "--json", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert any(s["name"] == "hertz_low_speed" for s in json.loads(p.stdout)["scenes"])
    # a run by name from an empty folder; overrides give the file a name of its own
    p = cli("run", "hertz", "--set", "lattice.resolution=3", "--json", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    f = json.loads(p.stdout)["file"]
    assert f.startswith("out/hertz_low_speed-") and (tmp_path / f).exists()
    p2 = cli("run", "hertz", "--set", "lattice.resolution=4", "--json", cwd=tmp_path)
    assert json.loads(p2.stdout)["file"] != f


@pytest.mark.slow
def test_another_scenes_file_is_not_overwritten(tmp_path):
    out = str(tmp_path / "r.h5")
    assert cli("run", "hertz", "--set", "lattice.resolution=3", "--out", out, "--json", cwd=tmp_path).returncode == 0
    # the same scene again: fine; another scene into the same file: refused, then allowed by --overwrite
    assert cli("run", "hertz", "--set", "lattice.resolution=3", "--out", out, "--json", cwd=tmp_path).returncode == 0
    p = cli("run", "hertz", "--set", "lattice.resolution=4", "--out", out, cwd=tmp_path)
    assert p.returncode == 2 and "another scene" in p.stderr and "Traceback" not in p.stderr
    assert cli("run", "hertz", "--set", "lattice.resolution=4", "--out", out, "--overwrite", "--json",
               cwd=tmp_path).returncode == 0


@pytest.mark.slow
def test_result_file_given_as_scene_is_one_line(tmp_path):
    out = tmp_path / "r.h5"
    assert cli("run", "hertz", "--set", "lattice.resolution=3", "--out", str(out), cwd=tmp_path).returncode == 0
    p = cli("run", str(out), cwd=tmp_path)
    assert p.returncode == 2 and "not a text (TOML) file" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.slow
def test_plot_into_a_new_folder(tmp_path):
    png = tmp_path / "new" / "deeper" / "f.png"
    p = cli("run", "hertz", "--set", "lattice.resolution=3", "--plot", str(png), cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert png.stat().st_size > 1000


def test_fig2_descriptions_quote_the_recorded_peak_counts():
    # each Fig. 2 scene says what it gives at its defaults: the count recorded by
    # studies/shipped_scenes.py (docs/data/shipped_scenes.json), which a change of the defaults
    # must re-record
    import re
    from pathlib import Path
    from gelparticles.scene import Scene
    rec = json.loads((Path(__file__).resolve().parent.parent / "docs" / "data" / "shipped_scenes.json").read_text())
    for row in rec["rows"]:
        sc = Scene.from_toml(row["scene"])
        n = int(re.search(r"(\d+) peaks?", sc.description).group(1))
        assert n == row["n_peaks"], (row["scene"], sc.description)
        assert sc.lattice.resolution == row["resolution"]
