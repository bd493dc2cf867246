"""`--until first-peak`: the run stops once its first peak is final and gives that peak exactly as
the whole run finds it; what it cannot give is absent with the reason; its file never serves a
request that needs the rebound."""
import pytest

from conftest import make_scene
from gelparticles import sweep
from gelparticles.runner import simulate
from gelparticles.scene import SceneError


@pytest.mark.parametrize("v", [0.3, 1.5])
def test_first_peak_stop_gives_the_whole_runs_first_peak_exactly(v):
    scene = make_scene(impact__velocity_ratio=v, lattice__resolution=5)
    full, short = simulate(scene), simulate(scene, until="first-peak")
    a, b = full.summary(), short.summary()
    # the same figure, bit for bit: both read the record up to the same look (every 256 steps)
    assert b["first_peak_force_nd"] == a["first_peak_force_nd"] and b["first_peak_time_nd"] == a["first_peak_time_nd"]
    # and the 5 % rule's first peak of the whole run, read on the whole record's grid: its step is
    # the record's smallest dt, which the rest of the run shrinks, and the window is a whole number
    # of steps, so the two windows differ by up to a step (0.6 % in F at resolution 5, V/Vc = 1.5)
    assert b["first_peak_force_nd"] == pytest.approx(a["peak_forces_nd"][0], rel=1e-2)
    assert len(short.t) < len(full.t) and short.status == "completed" and "first peak" in short.status_message
    # what a run stopped at its first peak cannot give is absent, with the reason
    for k in ("peak_force_nd", "n_peaks", "restitution", "contact_time_nd", "classification"):
        assert b[k] is None and "until = first-peak" in b["absent"][k]
    assert b["until"] == "first-peak" and a["until"] == "rebound" and "absent" not in a


def test_until_and_a_duration_are_refused_together():
    with pytest.raises(SceneError) as e:
        simulate(make_scene(run__duration=0.01), until="first-peak")
    assert "run.duration" in str(e.value)


def test_a_first_peak_file_never_serves_the_rebound(tmp_path):
    text = open("scenes/fig2c_A10B4_3.0ms.toml").read()
    point = [{"velocity_nd": 1.5}]
    over = ["lattice.resolution=4", "analysis.smoothing=0.33"]
    r1 = sweep.execute(text, point, tmp_path, "u", over, workers=1, until="first-peak")[0]
    assert not r1["reused"] and r1["peak_force_nd"] is None and r1["first_peak_force_nd"] is not None
    r2 = sweep.execute(text, point, tmp_path, "u", over, workers=1)[0]          # the rebound: run again
    assert not r2["reused"] and r2["peak_force_nd"] is not None
    r3 = sweep.execute(text, point, tmp_path, "u", over, workers=1, until="first-peak")[0]   # served by it
    assert r3["reused"] and r3["first_peak_force_nd"] == r1["first_peak_force_nd"]
