"""Plausible mistakes get one clear line each, and units cannot be mixed up silently."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import CLI, make_scene
from gelparticles.io import is_complete_result, read_result
from gelparticles.runner import simulate

ROOT = Path(__file__).resolve().parent.parent
SCENE = str(ROOT / "scenes" / "fig2c_A10B4_3.0ms.toml")


def cli(*args, cwd=None):
    return subprocess.run([*CLI, *args], capture_output=True, text=True,
                          cwd=cwd)


def test_smoothing_window_in_the_wrong_unit_warns():
    # 2.4 s where 2.4 ms was meant: a window hundreds of contact times long
    r = simulate(make_scene(lattice__resolution=3, analysis__smoothing_s=2.4))
    w = r.summary()["warnings"]
    assert any("analysis.smoothing_s" in x and "half the contact time" in x for x in w)
    assert simulate(make_scene(lattice__resolution=3)).summary()["warnings"] == []


def test_radius_outside_the_plausible_range_warns():
    r = simulate(make_scene(lattice__resolution=3, ball__radius=2.5, run__max_duration_nd=0.5))
    assert any("ball.radius = 2.5 m" in x for x in r.summary()["warnings"])


@pytest.mark.slow
def test_run_ended_in_contact_is_not_completed(tmp_path):
    out = tmp_path / "cut.h5"
    p = cli("run", SCENE, "--set", "lattice.resolution=3", "--set", "run.duration=0.001", "--out", str(out), "--json")
    assert p.returncode == 0, p.stderr
    s = json.loads(p.stdout)
    assert s["status"] == "ended_in_contact"
    assert any("ended_in_contact" in w for w in s["warnings"])
    assert "warning:" in p.stderr and "Traceback" not in p.stderr
    # a sweep never takes it for a complete impact
    assert read_result(out).status == "ended_in_contact" and not is_complete_result(out)


@pytest.mark.parametrize("args,needle", [
    (("sweep", SCENE, "--velocity-ratio", "0.5", "--workers", "0"), "--workers"),
    (("models", "--velocity", "3.0"), "--velocity-ratio"),
    (("models", SCENE, "--velocity", "3.0"), "3.0m/s"),
    (("models", "--velocity", "3.0m/s"), "needs the gel"),
    (("models", SCENE, "--velocity", "3m/s", "--velocity-ratio", "1"), "not both"),
])
@pytest.mark.slow
def test_units_and_counts_fail_loudly(args, needle):
    p = cli(*args)
    assert p.returncode == 2
    assert needle in p.stderr and "Traceback" not in p.stderr
    # one line from the package; argparse's own errors add its usage line
    assert len([ln for ln in p.stderr.strip().splitlines() if "error:" in ln]) == 1   # not the usage's --error-bar


@pytest.mark.slow
def test_velocity_in_metres_per_second_is_converted():
    p = cli("models", SCENE, "--velocity", "3.0m/s", "--json")
    assert p.returncode == 0, p.stderr
    v = json.loads(p.stdout)["results"][0]["velocity_nd"]
    assert v == pytest.approx(0.877, abs=1e-3)     # 3.0 m/s over Vc = 3.42 m/s (A10B4, Table I)
