"""One run on several cores (run.threads, gelparticles.threads): a split launch gives the one-thread
sums; a given count is reproduced bit for bit, other counts agree within float rounding; the count
is recorded but stays out of the scene's identity; bad counts are refused in one line."""
import json
import os
import threading

import numpy as np
import pytest

from gelparticles.build import build
from gelparticles.provenance import provenance, same_provenance
from gelparticles.runner import simulate
from gelparticles.scene import Scene, SceneError
from gelparticles.threads import LaunchPool, available_cores, balanced_ranges

from conftest import make_scene

CORES = len(available_cores())
two_cores = pytest.mark.skipif(CORES < 2, reason="needs two cores")


def test_ranges_cover_every_particle_once_with_even_bonds():
    rng = np.random.default_rng(0)
    counts = rng.integers(0, 30, size=1000)
    offsets = np.concatenate([[0], np.cumsum(counts)])
    for n in (1, 2, 3, 7):
        r = balanced_ranges(offsets, n)
        assert r[0][0] == 0 and r[-1][1] == 1000 and all(a[1] == b[0] for a, b in zip(r, r[1:]))
        bonds = [offsets[b] - offsets[a] for a, b in r]
        # each range is within one particle's bonds (< 30) of an even share
        assert max(abs(b - offsets[-1] / n) for b in bonds) < 30
    # more threads than particles: empty ranges, still a cover
    r = balanced_ranges(np.array([0, 3, 5]), 4)
    assert r[0][0] == 0 and r[-1][1] == 2 and sum(b - a for a, b in r) == 2


def test_pool_runs_every_thread_and_passes_errors_on():
    seen = []
    with LaunchPool(3, cores=[None, None, None]) as pool:
        pool.run(lambda t: seen.append((t, threading.current_thread().name)))
        assert sorted(t for t, _ in seen) == [0, 1, 2]

        def fail(t):
            if t == 2:
                raise ValueError("from thread 2")
        with pytest.raises(ValueError, match="thread 2"):
            pool.run(fail)
        pool.run(lambda t: None)       # still usable after an error
    with pytest.raises(RuntimeError, match="closed"):
        pool.run(lambda t: None)


def _elastic_at(scene, u):
    """(f [N], energy [J]) of the elastic term alone at the reference positions plus u (N, 3) [m]."""
    import warp as wp
    sim = build(scene)
    m, st = sim.model, sim.state
    st.x.assign(wp.array(m.lattice.positions + u, dtype=sim.kernels.vec3))
    with sim.pool.pinned() if sim.pool is not None else _null():
        st.f.zero_()
        sim.elastic.apply(m, st)
        sim.elastic.update_energy(m, st)
        out = st.f.numpy().copy(), sim.elastic.energy.numpy().copy()
    sim.close()
    return out


class _null:
    def __enter__(self):
        return self

    def __exit__(self, *a):
        return False


@two_cores
@pytest.mark.parametrize("loop", ["pairs", "gather"])
def test_a_split_launch_is_the_one_thread_launch(loop):
    # the split launches add the same bond terms: the gather loop (each particle's own sum, in its
    # own order) bit for bit; the pair loop's private sums are added in another order, so f agrees
    # to float32 rounding: |df| <= a few eps (1.2e-7) of the sum of |terms|, here < 1e-5 of max |f|
    # for a 5 % random strain. The same count twice is bit-identical.
    sc = lambda n: make_scene(lattice__resolution=8, run__bond_loop=loop, run__threads=n)  # noqa: E731
    h = sc(1).lattice_spacing
    u = np.random.default_rng(1).normal(scale=0.05 * h, size=(build(sc(1)).model.count, 3))
    f1, e1 = _elastic_at(sc(1), u)
    f2, e2 = _elastic_at(sc(2), u)
    f2b, e2b = _elastic_at(sc(2), u)
    assert np.array_equal(f2, f2b) and np.array_equal(e2, e2b)
    if loop == "gather":
        assert np.array_equal(f1, f2) and np.array_equal(e1, e2)
    else:
        assert np.abs(f1 - f2).max() < 1e-5 * np.abs(f1).max()
        assert np.abs(e1 - e2).max() < 1e-5 * np.abs(e1).max()


@two_cores
def test_thread_counts_agree_on_the_impact():
    # a whole impact: the same count twice is bit-identical; one and two threads differ by the
    # rounding of a float32 sum, which the impact's contact chatter grows in the raw F(t) but which
    # stays far below the resolution's own error in F_m (0.3-1 % between rungs) and smoothed F(t)
    from gelparticles.analysis import relative_l2
    sc = lambda n: make_scene(lattice__resolution=8, impact__velocity_ratio=1.0, run__threads=n)  # noqa: E731
    r1, r2, r2b = simulate(sc(1)), simulate(sc(2)), simulate(sc(2))
    assert r1.status == r2.status == "completed"
    assert np.array_equal(r2.force, r2b.force) and np.array_equal(r2.t, r2b.t)
    assert r1.summary()["peak_force_nd"] == pytest.approx(r2.summary()["peak_force_nd"], rel=1e-4)
    s1, f1 = r1.smoothed_nd()
    s2, f2 = r2.smoothed_nd()
    assert relative_l2(s1, f1, s2, f2) < 2e-3
    assert r2.params["provenance_threads"] == 2 and r1.params["provenance_threads"] == 1


@pytest.mark.parametrize("value, words", [
    (0, "run.threads = 0: must be >= 1"),
    (CORES + 1, f"more than the {CORES} cores"),
])
def test_bad_thread_counts_refused_in_one_line(value, words):
    with pytest.raises(SceneError) as e:
        make_scene(run__threads=value)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_threads_on_cuda_refused():
    with pytest.raises(SceneError, match="run.threads = 2: CPU threads"):
        make_scene(run__threads=2, run__device="cuda")
    assert make_scene(run__device="cuda").threads == 1


def test_auto_threads_follow_the_cores_and_the_size():
    # 'auto': every core, but at most one per PARTICLES_PER_THREAD of the estimated particles
    assert make_scene(lattice__resolution=3).threads == 1
    assert make_scene(lattice__resolution=16).threads == min(CORES, 17)
    if hasattr(os, "sched_setaffinity") and CORES >= 2:
        mask = os.sched_getaffinity(0)
        try:
            os.sched_setaffinity(0, {min(mask)})       # a sweep's job given one core
            assert make_scene(lattice__resolution=16).threads == 1
        finally:
            os.sched_setaffinity(0, mask)


def test_thread_count_stays_out_of_the_identity():
    from gelparticles.cli.common import scene_hash
    from gelparticles.sweep import folder_identity
    a, b = make_scene(run__threads=1), make_scene(run__threads="auto")
    assert scene_hash(a) == scene_hash(b)
    assert "threads" not in json.dumps(a.identity_dict())
    text = 'name = "t"\n[ball]\ngel = "A10B4"\n[impact]\nvelocity_ratio = 1.0\n'
    assert folder_identity(text + "[run]\nthreads = 1\n") == folder_identity(text)
    pa, pb = provenance(a), dict(provenance(a), threads=7)
    assert pa["threads"] == 1 and same_provenance(pb, pa)
    assert not same_provenance(dict(pa, seed=pa["seed"] + 1), pa)


def test_threads_key_documented():
    assert "threads" in Scene.model_fields["run"].annotation.model_fields


def test_rest_spectrum_cached_bit_for_bit(tmp_path, monkeypatch):
    # the Lanczos solve of the rest frequency is cached beside the patch weights under a hash of
    # all it depends on: a second build reads the very value the first computed, another nu or
    # thread count is another entry
    from gelparticles import terms
    monkeypatch.setenv("GELPARTICLES_CACHE", str(tmp_path))
    calls = []
    real = terms._stable_frequency_sq
    monkeypatch.setattr(terms, "_stable_frequency_sq", lambda *a, **k: calls.append(1) or real(*a, **k))
    sc = make_scene(lattice__resolution=6, run__threads=1)
    a = build(sc).lam_bands
    assert len(calls) == 1 and len(list(tmp_path.glob("spectrum-*.json"))) == 1
    b = build(sc).lam_bands
    assert len(calls) == 1 and a == b
    build(make_scene(lattice__resolution=6, run__threads=1, ball__poissons_ratio=0.45))
    assert len(calls) == 2 and len(list(tmp_path.glob("spectrum-*.json"))) == 2
    if CORES >= 2:
        c = build(make_scene(lattice__resolution=6, run__threads=2)).lam_bands
        assert len(calls) == 3 and c[0] == pytest.approx(a[0], rel=1e-4)


@two_cores
@pytest.mark.skipif(not hasattr(os, "sched_setaffinity"), reason="affinity masks are Linux's")
def test_sweep_jobs_take_the_cores_free_at_their_start():
    # gelparticles.parallel: a job on a worker process runs confined to the cores it was given
    # (an even share of those free when it starts; all it asks for by an explicit run.threads),
    # so that run.threads = 'auto' there splits over exactly those
    from gelparticles.parallel import map_jobs, share_cores
    got = map_jobs(os.sched_getaffinity, [(0,)] * 3, workers=2, cost=[1.0, 3.0, 2.0])
    assert all(len(c) == 1 for c in got) and set().union(*got) <= set(available_cores())
    got = map_jobs(os.sched_getaffinity, [(0,)] * 2, workers=2, want=[2, None])
    assert [len(c) for c in got] == [2, 2]     # the first takes both; the second then finds both free
    assert map_jobs(os.sched_getaffinity, [(0,)] * 2, workers=1) == [os.sched_getaffinity(0)] * 2
    assert share_cores([0, 1, 2, 3], 2, None) == 2 and share_cores([0], 3, None) == 1 and share_cores([0, 1], 1, 2) == 2


def test_a_signal_waits_for_the_phase():
    # SIGTERM (and SIGINT) during a split launch's phase is taken once every thread has finished
    # it: no hand-over is lost to an exception raised in the middle (gelparticles.signals.deferred)
    import signal
    import time

    from gelparticles import signals
    old = signal.getsignal(signal.SIGTERM)
    signals.install()
    try:
        _signal_during_phase(signals)
    finally:
        signal.signal(signal.SIGTERM, old)


def _signal_during_phase(signals):
    import signal
    import time
    done = []
    with LaunchPool(2, cores=[None, None]) as pool:
        def phase(t):
            if t == 0:
                os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            done.append(t)
        with pytest.raises(signals.Terminated):
            pool.run(phase)
        assert sorted(done) == [0, 1]
        pool.run(lambda t: None)      # and the pool still works
    with pytest.raises(signals.Terminated):
        with signals.deferred():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.01)
            done.append("after the signal")
    assert done[-1] == "after the signal"


@pytest.mark.parametrize("threads", [1, 2])
def test_energy_in_the_force_pass_is_the_energy_pass(monkeypatch, threads):
    # on a sampled step the pair loop computes the energy in the force pass
    # (nh_force_energy_pairs): the same sums in the same order as the separate energy pass, so the
    # record is the same bit for bit, F(t) and energies alike
    if threads > CORES:
        pytest.skip("needs two cores")
    from gelparticles.terms import NeoHookeanTerm
    scene = make_scene(lattice__resolution=6, impact__velocity_ratio=1.2, run__threads=threads)
    a = simulate(scene)
    monkeypatch.setattr(NeoHookeanTerm, "fuses_energy", False)
    b = simulate(scene)
    assert np.array_equal(a.force, b.force) and np.array_equal(a.t, b.t)
    assert all(np.array_equal(a.energies[k], b.energies[k]) for k in a.energies)
    assert a.summary()["energy_error"] == b.summary()["energy_error"]
