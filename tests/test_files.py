"""Result files users open: API round trip, trajectories + XDMF, plots, interrupted runs."""
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest

from conftest import CLI, make_scene
from gelparticles.io import read_result
from gelparticles.result import SUMMARY_KEYS, Result
from gelparticles.runner import simulate


def _same(a, b):
    """Equal, with NaN equal to NaN (summaries carry NaN where a figure is undefined)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (np.isnan(a) and np.isnan(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return a == b


def test_api_save_load_roundtrip(tmp_path):
    # gravity and adhesion on: every energy column the run records must come back by name
    r = simulate(make_scene(lattice__resolution=3, run__save_every=40, gravity=9.8, ground__adhesion=0.05))
    p = r.save(tmp_path / "r.h5")
    back = Result.load(p)
    # the whole summary and the resolved scene survive the file
    s0, s1 = r.summary(), back.summary()
    assert s0.keys() == s1.keys()
    # the key list the CLI and the sweep rows use is the summary's own (nothing added or missing)
    assert list(SUMMARY_KEYS) == [k for k in s0 if k in SUMMARY_KEYS]
    assert set(s0) - set(SUMMARY_KEYS) <= {"provenance", "status_message", "guard"}
    assert [k for k in s0 if not _same(s0[k], s1[k])] == []
    assert np.isfinite(s1["max_penetration_nd"])
    assert back.scene.resolved() == r.scene.resolved()
    assert back.scene.to_dict() == r.scene.to_dict()
    np.testing.assert_array_equal(back.force, r.force)
    assert back.energies.keys() == r.energies.keys() == {"elastic_energy", "ground_dissipated_energy", "gravity_energy",
                                                         "adhesion_energy"}
    for k in r.energies:
        np.testing.assert_array_equal(back.energies[k], r.energies[k])
    np.testing.assert_array_equal(back.min_z, r.min_z)
    assert back.trajectory["position"].shape[1:] == (r.params["particles"], 3)


def test_guarded_run_roundtrip(tmp_path):
    # a run a guard stopped keeps its status, message and the guard's name through the file
    r = simulate(make_scene(lattice__resolution=4, run__safety=3.0, run__adaptive=False))
    assert r.status == "stopped_by_guard" and r.guard
    back = Result.load(r.save(tmp_path / "g.h5"))
    assert (back.status, back.status_message, back.guard) == (r.status, r.status_message, r.guard)
    assert back.summary()["guard"] == r.guard


@pytest.mark.slow
def test_xdmf_sidecar_names_existing_datasets(tmp_path):
    r = simulate(make_scene(lattice__resolution=3, run__save_every=30))
    p = r.save(tmp_path / "traj.h5")
    x = tmp_path / "traj.xdmf"
    assert x.exists()
    root = ET.parse(x).getroot()
    items = [d for d in root.iter("DataItem") if d.get("Format") == "HDF"]
    assert items
    with h5py.File(p) as f:
        assert "particles/ball/box" in f
        for d in items:
            fname, path = d.text.strip().split(":")
            assert (tmp_path / fname).exists()
            assert path.lstrip("/") in f
            assert tuple(int(v) for v in d.get("Dimensions").split()) == f[path].shape
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    assert len(grids) == len(r.trajectory["time"])
    assert all(g.find("Topology").get("TopologyType") == "Polyvertex" for g in grids)
    # gelparticles export writes the same for an existing file
    x.unlink()
    pr = subprocess.run([*CLI, "export", str(p), "--xdmf"], capture_output=True, text=True)
    assert pr.returncode == 0 and x.exists()


@pytest.mark.slow
def test_plot_command_draws_file(tmp_path):
    r = simulate(make_scene(lattice__resolution=3, run__save_every=30))
    p = r.save(tmp_path / "r.h5")
    out = tmp_path / "r.png"
    pr = subprocess.run([*CLI, "plot", str(p), "--snapshots", "--out", str(out)],
                        capture_output=True, text=True)
    assert pr.returncode == 0, pr.stderr
    assert out.stat().st_size > 10000
    # no trajectory -> one-line error, exit 2
    r2 = simulate(make_scene(lattice__resolution=3)).save(tmp_path / "n.h5")
    pr = subprocess.run([*CLI, "plot", str(r2), "--snapshots"], capture_output=True, text=True)
    assert pr.returncode == 2 and "run.save_every" in pr.stderr and "Traceback" not in pr.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig, status, threads", [(signal.SIGINT, 130, "auto"), (signal.SIGTERM, 143, "auto"),
                                                  (signal.SIGTERM, 143, 1)])
def test_a_signal_leaves_a_valid_file(tmp_path, sig, status, threads):
    # SIGTERM (a batch scheduler's, before its SIGKILL) keeps the file as Ctrl-C does, with the
    # launches split over threads (resolution 12: two where there are two cores; the signal is
    # taken at the end of a chunk) and on one thread (the chunk replayed as a graph)
    from gelparticles.lattice import build_lattice

    build_lattice(0.025, 12, 2.0, points="shells")   # the run's patch-test weights, cached: it builds fast
    out = tmp_path / "int.h5"
    cmd = [*CLI, "run", "scenes/fig2d_A6B6_6.0ms.toml", "--set", "lattice.resolution=12",
           "--set", "run.duration=1.0", "--set", f"run.threads={threads!r}".replace("'", '"'), "--out", str(out)]
    # the child takes SIGINT as a user's Ctrl-C even where the test runner was started with SIGINT
    # ignored (a background job of a non-interactive shell), which a child would inherit
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # wait until it is stepping: the run says so on stderr once the scene is built
    head = []
    while True:
        line = p.stderr.readline()
        assert line, "the run ended before it started stepping: " + "".join(head)
        head.append(line)
        if "running" in line:
            break
    time.sleep(1.0)     # some steps (the first chunk records them even when interrupted)
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=120)
    stderr = "".join(head) + stderr
    assert "Traceback" not in stderr
    # an interrupted run says so by its exit status, and its truncated record gets no verdict
    assert p.returncode == status
    assert "no verdict: interrupted at s = " in stdout and "verdict: " not in stdout.replace("no verdict: ", "")
    rf = read_result(out)
    assert rf.status == "interrupted" and sig.name in rf.status_message
    assert rf.summary["reliability"] == "unvalidated"
    # no figure of the partial record is given as a result: absent, with the reason, in the file,
    # on the terminal and in `info`
    for k in ("peak_force_nd", "n_peaks", "restitution", "classification", "contact_time_nd"):
        assert rf.summary[k] is None and "interrupted at s = " in rf.summary["absent"][k]
    assert "absent: peak_force_nd" in stdout and "restitution " not in stdout
    info = subprocess.run([*CLI, "info", str(out)], capture_output=True, text=True)
    assert info.returncode == 0 and "absent: peak_force_nd" in info.stdout and "restitution " not in info.stdout
    assert len(rf.observables["ground_force"]["time"]) > 0
    assert not list(tmp_path.glob(".*partial*"))


@pytest.mark.slow
def test_two_runs_same_folder_do_not_clobber(tmp_path):
    cmd = lambda name: [*CLI, "run", "scenes/fig2a_A10B30_2.0ms.toml",  # noqa: E731
                        "--set", "lattice.resolution=3", "--set", f'name="{name}"', "--out", str(tmp_path / f"{name}.h5"), "--json"]
    ps = [subprocess.Popen(cmd(n), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for n in ("a", "b")]
    for p in ps:
        p.communicate(timeout=300)
        assert p.returncode == 0
    assert read_result(tmp_path / "a.h5").status == "completed"
    assert read_result(tmp_path / "b.h5").status == "completed"


def test_crash_mid_write_leaves_no_complete_file(tmp_path):
    from gelparticles.io import ResultWriter, is_complete_result
    w = ResultWriter(tmp_path / "c.h5", {})
    w.append_series("x", [0], [0.0], [1.0], "1")
    # process dies here (no close): the target never appears
    w.file.close()
    assert not (tmp_path / "c.h5").exists()
    assert not is_complete_result(tmp_path / "c.h5")


def test_cuda_same_as_cpu_when_available():
    import warp as wp
    if not any(str(d).startswith("cuda") for d in wp.get_devices()):
        pytest.skip("no CUDA device (scripts/gpu_check.py is the prepared check)")
    a = simulate(make_scene(lattice__resolution=4))
    b = simulate(make_scene(lattice__resolution=4, run__device="cuda"))
    n = min(len(a.force), len(b.force))
    assert np.max(np.abs(a.force_nd[:n] - b.force_nd[:n])) < 1e-3 * a.force_nd.max()


def test_example_api_is_public():
    import gelparticles
    assert callable(gelparticles.simulate) and callable(gelparticles.load)
    s = gelparticles.Scene(ball={"gel": "A6B6"}, impact={"velocity": 6.0}, lattice={"resolution": 3})
    r = gelparticles.simulate(s)
    # the shells fill the ball with particles of volume ~h^3: N ~ (4/3) pi resolution^3 (113 at 3)
    n = r.summary()["particles"]
    assert 0.85 < n / (4.0 / 3.0 * np.pi * 3**3) < 1.15
    assert r.summary()["impulse_nd"] == pytest.approx(1 + r.summary()["restitution"], rel=1e-3)
