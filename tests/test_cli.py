"""The command-line contract (subprocess where exit codes and streams matter)."""
import json
import subprocess
import sys

import pytest

from gelparticles.reduced import critical_state


def run(*args):
    return subprocess.run([sys.executable, "-m", "gelparticles.cli", *args], capture_output=True, text=True)


def test_models_json_contract():
    p = run("models", "--velocity", "0.3,1.5", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert [r["velocity_nd"] for r in out["results"]] == [0.3, 1.5]
    r0, r1 = out["results"]
    for key in ("peak_force_nd", "max_indentation_nd", "deformation_time_nd", "contact_time_nd"):
        assert isinstance(r0["hertz"][key], float)
    for key in ("peak_force_nd", "n_peaks", "peak_times_nd", "contact_time_nd", "alpha_min"):
        assert key in r0["affine"]
    assert isinstance(r0["affine"]["n_peaks"], int)
    assert r0["affine"]["n_peaks"] == 1 and r1["affine"]["n_peaks"] == 2
    assert out["critical"]["velocity_nd"] == pytest.approx(critical_state().velocity_nd)


def test_models_table_and_plot(tmp_path):
    png = tmp_path / "m.png"
    p = run("models", "scenes/fig2c_A10B4_3.0ms.toml", "--plot", str(png))
    assert p.returncode == 0, p.stderr
    assert "V*/Vc = 0.6500" in p.stdout and png.stat().st_size > 1000


@pytest.mark.parametrize("args,needle", [
    (("models", "--velocity", "-1"), "--velocity"),
    (("models", "scenes/fig2c_A10B4_3.0ms.toml", "--set", "ball.radius=-2"), "ball.radius = -2"),
    (("models", "no_such.toml"), "no_such.toml"),
    (("info", "no_such.h5"), "no such file"),
])
def test_bad_input_one_line_exit_2(args, needle):
    p = run(*args)
    assert p.returncode == 2
    assert needle in p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1
