"""The resolution-ladder fit (gelparticles.errorbar) on synthetic data of each trend: it recovers a
known limit and order within its own bar, and its bar never covers less than its inputs."""
from pathlib import Path

import numpy as np
import pytest

from gelparticles.errorbar import crossings, fit, trend

RES = np.array([12, 16, 20, 24])
H = 1.0 / RES


@pytest.mark.parametrize("p", [1.0, 2.0, 3.0])
def test_monotone_ladder_recovers_the_limit_and_order(p):
    # phi = 7 + 40 h^p: the fit's extrapolation is the limit and its order is p (exact data)
    phi = 7.0 + 40.0 * H ** p
    b = fit(H, phi, RES)
    assert b["trend"] == "monotone"
    assert b["observed_order"] == pytest.approx(p, rel=1e-3)
    assert b["extrapolated"] == pytest.approx(7.0, abs=1e-6 * 40)
    assert abs(b["value"] - 7.0) <= b["uncertainty"]
    assert b["value"] == phi[-1] and b["resolutions"] == RES.tolist()      # the finest, resolution 24


def test_noisy_monotone_ladder_keeps_the_limit_in_its_bar():
    rng = np.random.default_rng(1)
    for _ in range(20):
        phi = 3.575 + 25.0 * H ** 1.7 + rng.normal(0, 0.004, len(H))
        b = fit(H, phi)
        assert abs(b["value"] - 3.575) <= b["uncertainty"]


def test_oscillatory_ladder_gets_the_wide_bar():
    # alternating increments: no order is trusted, U = 3 x the range, which holds the limit
    phi = 7.0 + 0.3 * (-1.0) ** np.arange(4) * H / H[0] * np.array([1.0, 1.3, 1.7, 2.2])
    b = fit(H, phi)
    assert b["trend"] == "oscillatory" and b["observed_order"] is None
    assert b["uncertainty"] == pytest.approx(3.0 * (phi.max() - phi.min()))
    assert abs(b["value"] - 7.0) <= b["uncertainty"]


def test_scattered_ladder_bar_covers_every_input():
    # the recorded constraint-ground F_m at V/Vc = 1.5, resolutions 8/10/12/16/20/24: increments
    # that change sign and size irregularly
    res = np.array([8, 10, 12, 16, 20, 24])
    phi = np.array([7.76, 7.72, 7.64, 7.36, 7.23, 7.26])
    b = fit(1.0 / res, phi, res)
    assert b["trend"] == "scattered"
    assert np.all(np.abs(phi - b["value"]) <= b["uncertainty"])


def test_two_resolutions_give_a_range():
    b = fit([1 / 12, 1 / 24], [3.92, 3.62])
    assert b["uncertainty"] == pytest.approx(3 * 0.30) and b["observed_order"] is None


def test_trend_labels():
    assert trend(H, 1 + H ** 2) == "monotone"
    assert trend(H, [1.0, 1.1, 1.05, 1.2]) == "oscillatory"
    # values listed with RES (coarsest first): increments that grow as h shrinks diverge
    assert trend(H, [1.0, 1.1, 1.15, 1.17]) == "monotone"
    assert trend(H, [1.0, 1.02, 1.07, 1.17]) == "scattered"


def test_a_non_monotone_sweep_reports_every_crossing():
    # one peak, two, one, two: two crossings up and one down, none picked silently
    v = [0.4, 0.6, 0.8, 1.0, 1.2]
    n = [1, 2, 1, 1, 2]
    assert crossings(v, n) == [(0.4, 0.6), (0.6, 0.8), (1.0, 1.2)]


@pytest.mark.slow
def test_run_error_bar_holds_a_finer_run(tmp_path):
    # a resolution 5 / 6 / 7 ladder at V/Vc = 0.05: its F_m bar (finest value +- U) holds the
    # resolution-10 run of the same scene and is at most 20 % of F_m; the ladder's files stay in a
    # folder beside the main result, and a second call resumes them. (Resolution 4 is below the
    # ladder: on the constraint ground its 268 particles land in rings that the 0.33 tau_c window
    # leaves as 17 maxima, F_m 0.132 against 0.102 at 10, so a 4 / 5 / 6 bar is 26 % wide.)
    import json
    import subprocess
    from conftest import CLI
    base = [*CLI, "run", "scenes/hertz_low_speed.toml"]
    p = subprocess.run([*base, "--error-bar", "--resolution", "5,6,7", "--workers", "2", "--out",
                        str(tmp_path / "h.h5"), "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    b = d["error_bar"]["peak_force_nd"]
    assert set(d["error_bar"]) == {"peak_force_nd", "first_peak_time_nd", "contact_time_nd", "restitution",
                                   "late_hill_prominence"}
    assert b["resolutions"] == [5, 6, 7] and b["uncertainty"] <= 0.2 * b["value"]
    assert sorted(d["n_peaks_by_resolution"]) == ["5", "6", "7"] or sorted(d["n_peaks_by_resolution"]) == [5, 6, 7]
    assert len(list((tmp_path / "h_ladder").glob("*.h5"))) == 3
    q = subprocess.run([*base, "--set", "lattice.resolution=10", "--out", str(tmp_path / "r10.h5"), "--json"],
                       capture_output=True, text=True)
    fine = json.loads(q.stdout)["peak_force_nd"]
    assert abs(fine - b["value"]) <= b["uncertainty"]
    again = json.loads(subprocess.run([*base, "--error-bar", "--resolution", "5,6,7", "--out", str(tmp_path / "h.h5"),
                                       "--json"], capture_output=True, text=True).stdout)
    assert all(r["reused"] for r in again["runs"])


@pytest.mark.slow
def test_sweep_find_critical_error_bar_command(tmp_path):
    # `sweep --find-critical --error-bar`: one bisection per rung (each bracket at most --bracket
    # wide, each rung's runs in its own folder), V* with an uncertainty that holds every rung's
    # bracket half-width, the rule and the reliability in the result; text mode names the rungs
    import json
    import subprocess
    from conftest import CLI
    base = [*CLI, "sweep", "scenes/fig2c_A10B4_3.0ms.toml", "--find-critical", "--error-bar", "--resolution", "3,4",
            "--velocity-ratio", "0.3,1.0,2.5", "--bracket", "0.3", "--workers", "2", "--out", str(tmp_path / "v")]
    p = subprocess.run([*base, "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["resolutions"] == [3, 4] and d["rule"] and d["reliability"] in ("converged", "indicative", "unvalidated")
    # the rungs run coarsest first and stop at the first without a bracket, which open_at names
    done = sorted(int(r) for r in d["by_resolution"])
    assert done == [3, 4] or (d["open_at"] == done[-1] and d["critical_velocity_nd"] is None)
    for r in done:
        b = d["by_resolution"][str(r)]
        if b["bracket_nd"]:
            assert b["bracket_nd"][1] - b["bracket_nd"][0] <= 0.3
        assert (tmp_path / "v" / f"res{r}").is_dir()
    if d["critical_velocity_nd"] is not None:
        assert d["critical_velocity_uncertainty_nd"] >= max(b["critical_velocity_uncertainty_nd"]
                                                           for b in d["by_resolution"].values())
    t = subprocess.run(base, capture_output=True, text=True)
    assert t.returncode == 0 and "resolutions 3, 4" in t.stdout and "resolution 3:" in t.stdout, t.stdout
    assert all(r["reused"] for r in json.loads(subprocess.run([*base, "--json"], capture_output=True,
                                                              text=True).stdout)["runs"])
    # a refused command leaves nothing behind: no folder, no sweep.json that would refuse the next sweep
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    bad = subprocess.run([*CLI, "sweep", str(Path("scenes/fig2c_A10B4_3.0ms.toml").resolve()), "--error-bar"],
                         capture_output=True, text=True, cwd=cwd)
    assert bad.returncode == 2 and "--error-bar" in bad.stderr and "\n" not in bad.stderr.strip()
    assert bad.stdout == "" and not any(cwd.iterdir())
