"""The command line's error paths, explored by hypothesis: whatever the arguments, a command ends with
exit status 0, 1 or 2 and one-line messages, never a traceback. In-process (cli.main), so that an
unexpected exception fails the test instead of being printed by a child process."""
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from gelparticles import cli

ROOT = Path(__file__).resolve().parent.parent
SCENE = str(ROOT / "scenes" / "hertz_low_speed.toml")
ODD = ["0", "-1", "0.3", "2.5", "1e9", "nan", "inf", "x", "", ",", "0.5,1.0", "1:2:3", "1:2:0", "a:b:c",
       "3.0m/s", "3m/s,1", "-2m/s", "m/s", "[1, 2]", "true", '"text"']
KEYS = ["ball.radius", "ball.gel", "ball.poissons_ratio", "impact.velocity", "impact.velocity_ratio",
        "lattice.points", "lattice.horizon", "lattice.rotation", "material.model", "material.stabilization",
        "material.viscosity", "ground.contact", "ground.stiffness", "ground.ramp", "ground.adhesion",
        "ground.adhesion_range", "analysis.smoothing", "analysis.smoothing_s", "analysis.prominence",
        "run.safety", "run.dt", "run.device", "run.bond_loop", "run.precision", "no.such", "ball"]
PATHS = [SCENE, "fig2c", "fig2", "no_such.toml", "no_such.h5", str(ROOT / "README.md"), str(ROOT / "scenes"), ""]

odd = st.sampled_from(ODD)
override = st.tuples(st.sampled_from(KEYS), odd).map(lambda kv: f"{kv[0]}={kv[1]}")


def _opt(flag, values):
    return st.one_of(st.just([]), values.map(lambda v: [flag, v]))


models = st.tuples(st.just(["models"]), st.one_of(st.just([]), st.sampled_from(PATHS).map(lambda p: [p])),
                   _opt("--velocity-ratio", odd), _opt("--velocity", odd), _opt("--json", st.just(""))
                   .map(lambda a: a[:1]))
# run: only dry runs at resolution 2 that build (building is the path under test; no long simulation)
run = st.tuples(st.just(["run"]), st.sampled_from(PATHS).map(lambda p: [p]), st.just(["--dry-run", "--build", "--set",
                "lattice.resolution=2"]), st.lists(override, max_size=3).map(lambda os_: [x for o in os_ for x in ("--set", o)]),
                _opt("--json", st.just("")).map(lambda a: a[:1]))
files = st.tuples(st.sampled_from([["info"], ["plot"], ["export", "--csv"], ["export", "--xdmf"], ["compare"]]),
                  st.lists(st.sampled_from(PATHS), min_size=1, max_size=2))
# commands that would run simulations get one argument that cannot be valid, so they stop at validation
bad_workers = st.sampled_from(["0", "-1", "x", "2.5"])
heavy = st.tuples(st.sampled_from([["sweep", SCENE, "--velocity-ratio", "0.5"], ["convergence", SCENE, "--resolution", "2"],
                                   ["stability"], ["figures", "--resolution", "2"]]),
                  bad_workers.map(lambda w: ["--workers", w]))
# output paths that cannot be written: a file as a parent, a folder where a file goes, a folder
# nobody may write in, an empty name (the fixture makes "afile" a file and "afolder" a folder)
BAD_OUT = ["afile/x.h5", "afile/p.png", "afolder", "/proc/x.h5", "/proc/p.png", "afile/sub/x.csv"]
outputs = st.one_of(
    st.tuples(st.just(["run", SCENE, "--set", "lattice.resolution=2"]),
              st.sampled_from(["--out", "--plot"]).flatmap(lambda f: st.sampled_from(BAD_OUT).map(lambda p: [f, p]))),
    st.tuples(st.just(["models", "--velocity-ratio", "0.3"]), st.sampled_from(BAD_OUT).map(lambda p: ["--plot", p])),
    st.tuples(st.just(["sweep", SCENE, "--velocity-ratio", "0.5", "--set", "lattice.resolution=2"]),
              st.sampled_from(BAD_OUT).map(lambda p: ["--out", p])),
    st.tuples(st.sampled_from([["export", "--csv"], ["export", "--xdmf"], ["plot"]]),
              st.sampled_from(BAD_OUT).map(lambda p: ["no_such.h5", "--out", p])))
ARGV = st.one_of(models, run, files, heavy, outputs).map(lambda parts: [x for part in parts for x in part])


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(argv=ARGV)
# the draws that once gave tracebacks: the 'auto' nu at 0.5 (ZeroDivisionError, then a math domain
# error) and a ball whose shape tensor overflows float32 (an ArpackError on NaN forces)
@example(argv=["run", SCENE, "--dry-run", "--build", "--set", "lattice.resolution=2", "--set", "impact.velocity_ratio=1e9"])
@example(argv=["run", SCENE, "--dry-run", "--build", "--set", "lattice.resolution=2", "--set", "impact.velocity=1e9"])
@example(argv=["run", SCENE, "--dry-run", "--build", "--set", "lattice.resolution=2", "--set", "ball.radius=1e9"])
def test_no_traceback_whatever_the_arguments(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    Path("afile").write_text("a file, not a folder")
    Path("afolder").mkdir(exist_ok=True)
    try:
        rc = cli.main(argv)
    except SystemExit as e:       # argparse's own usage errors
        rc = e.code
    out = capsys.readouterr()
    assert rc in (0, 1, 2), (argv, rc, out.err)
    assert "Traceback" not in out.err
    errors = [ln for ln in out.err.splitlines() if "error:" in ln]      # not the usage line's --error-bar
    assert len(errors) <= 1, (argv, out.err)
