"""The resolution-ladder fit (gelparticles.errorbar) on synthetic data of each trend: it recovers a
known limit and order within its own bar; close rungs are refused."""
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


def test_noisy_monotone_ladder_with_measured_noise_keeps_the_limit_in_its_bar():
    # 0.4 % noise on each rung, measured (as replicas at other seeds measure it): the bar holds the
    # limit in at least 19 of 20 draws (the estimator's benchmark: >= 97 % at p 1-3 from 3 rungs)
    rng = np.random.default_rng(1)
    held = 0
    for _ in range(20):
        phi = 3.575 + 25.0 * H ** 1.7 + rng.normal(0, 0.004, len(H))
        b = fit(H, phi, noise=0.004)
        held += abs(b["value"] - 3.575) <= b["uncertainty"]
    assert held >= 19


def test_oscillatory_ladder_is_fitted_and_holds_the_limit():
    phi = 7.0 + 0.3 * (-1.0) ** np.arange(4) * H / H[0] * np.array([1.0, 1.3, 1.7, 2.2])
    b = fit(H, phi)
    assert b["trend"] == "oscillatory"
    assert abs(b["value"] - 7.0) <= b["uncertainty"]


def test_two_resolutions_hold_a_first_order_ladder():
    # Roache with an assumed p = 1: U = 3 |phi_1 - phi_2| / (r - 1); a p = 1 ladder's finest error is
    # |phi_1 - phi_2| / (r - 1), a third of the bar, whatever the ratio
    for r1, r2 in ((12, 16), (16, 20), (20, 24), (12, 24)):
        h = np.array([1 / r1, 1 / r2])
        phi = 2.0 + 5.0 * h
        b = fit(h, phi)
        assert b["uncertainty"] == pytest.approx(3 * abs(phi[0] - phi[1]) / (r2 / r1 - 1))
        assert abs(b["value"] - 2.0) <= b["uncertainty"] and b["centre"] == "finest"


@pytest.mark.parametrize("p", [1.0, 2.0])
def test_uneven_ladders_are_monotone(p):
    res = np.array([12, 14, 16, 18, 20, 24])
    b = fit(1.0 / res, 1.0 + 30.0 * (1.0 / res) ** p, res)
    assert b["trend"] == "monotone" and b["observed_order"] == pytest.approx(p, rel=1e-3)
    assert b["safety_factor"] == 1.25


def test_a_fit_on_its_order_bound_is_a_failed_fit():
    # phi = 1 + c h^12: the free order would leave [0.1, 8]; it is not used, and the bar is the
    # fixed-order fits' with the poor safety factor, holding the limit
    res = np.array([12, 16, 20, 24])
    h = 1.0 / res
    b = fit(h, 1.0 + 0.05 * (h / h[-1]) ** 12, res)
    assert b["order_on_bound"] and b["observed_order"] is None and b["fit"] != "free"
    assert abs(b["value"] - 1.0) <= b["uncertainty"]


def test_close_or_repeated_rungs_are_refused():
    from gelparticles.errorbar import LadderError, check_ladder
    assert check_ladder([20, 12, 16]) == [12, 16, 20]
    for bad in ([12, 12, 16], [12, 13, 16]):
        with pytest.raises(LadderError) as e:
            check_ladder(bad)
        assert "resolutions 12 and" in str(e.value)


def test_synthetic_coverage_suite():
    # the estimator's benchmark in small (studies/estimator_benchmark.py runs 2 000 ladders a
    # class): exact ladders phi = 1 + c h^p, p 0.5-4, finest errors 0.5-8 %: every bar holds the
    # limit, and from three rungs at p 1-3 the median bar is at most 3x the true error
    rng = np.random.default_rng(7)
    ratios = []
    for p in (0.5, 1.0, 2.0, 3.0, 4.0):
        for n in (2, 3, 4, 6):
            for _ in range(10):
                res = np.array([12, 16, 20, 24, 28, 32][:n]) if rng.random() < 0.5 else \
                    np.array(sorted(rng.choice([10, 12, 14, 17, 20, 24, 29, 35], n, replace=False)))
                h = 1.0 / res
                err = np.exp(rng.uniform(np.log(0.005), np.log(0.08)))
                phi = 1.0 + err * (h / h.min()) ** p * rng.choice([-1, 1])
                b = fit(h, phi, res)
                assert abs(b["value"] - 1.0) <= b["uncertainty"], (p, res, phi)
                if n >= 3 and 1 <= p <= 3:
                    ratios.append(b["uncertainty"] / err)
    assert np.median(ratios) <= 3.0


def test_trend_labels():
    assert trend(H, 1 + H ** 2) == "monotone"
    assert trend(H, [1.0, 1.1, 1.05, 1.2]) == "oscillatory"
    # one sign of the increments per unit h, whatever their size: monotone
    assert trend(H, [1.0, 1.1, 1.15, 1.17]) == "monotone"
    assert trend(H, [1.0, 1.02, 1.07, 1.17]) == "monotone"
    assert trend(H, [1.0, 1.1, 1.12, 1.05]) == "scattered"
    # an increment within twice the noise of a difference is not a sign change
    assert trend(H, [1.0, 1.1, 1.101, 1.2], noise=0.002) == "monotone"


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


def test_a_repeated_rung_is_refused_in_one_line(tmp_path):
    from gelparticles import cli
    for argv in (["run", "hertz_low_speed", "--error-bar", "--resolution", "6,6,6"],
                 ["sweep", "fig2c", "--find-critical", "--error-bar", "--resolution", "4,4"]):
        assert cli.main(argv + ["--out", str(tmp_path / ("o.h5" if argv[0] == "run" else "o"))]) == 2
    assert not any(tmp_path.iterdir())


@pytest.mark.slow
def test_a_ladder_outside_the_studied_settings_is_unvalidated(tmp_path):
    # nu = 0.45 is not a studied setting: every rung is unvalidated at any resolution, so the
    # ladder is too, whatever its bar (it was "converged" with a bar of 0 on repeated rungs)
    import json
    import subprocess
    from conftest import CLI
    p = subprocess.run([*CLI, "run", "scenes/hertz_low_speed.toml", "--error-bar", "--resolution", "4,5",
                        "--set", "ball.poissons_ratio=0.45", "--out", str(tmp_path / "h.h5"), "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["reliability"] == "unvalidated" and "ball.poissons_ratio = 0.45" in d["reliability_note"]
    assert d["error_bar"]["peak_force_nd"]["fit"] == "two rungs"


def test_replica_noise_is_the_pooled_spread_of_the_mean():
    from gelparticles.sweep import replica_noise
    means, noise = replica_noise([[1.0, 1.2, 1.1], [2.0, 2.0, 2.3]])
    assert means == pytest.approx([1.1, 2.1])
    # pooled variance: (0.02 + 0.06) / (2 + 2) = 0.02; of a mean of 3: sqrt(0.02 / 3)
    assert noise == pytest.approx([np.sqrt(0.02 / 3)] * 2)
    assert replica_noise([[1.0], [2.0]])[1] == [0.0, 0.0]


@pytest.mark.slow
def test_replicas_run_each_rung_at_other_seeds(tmp_path, capsys):
    from gelparticles import cli
    out = tmp_path / "h.h5"
    argv = ["run", "hertz_low_speed", "--error-bar", "--resolution", "3,4", "--replicas", "2", "--out", str(out)]
    assert cli.main(argv) == 0
    text = capsys.readouterr().out
    assert "4 runs: resolutions 3, 4 x 2 replicas at lattice.seed 0-1" in text
    names = sorted(p.name for p in (tmp_path / "h_ladder").glob("*.h5"))
    assert names == [f"hertz_low_speed_v0.05_resolution{r}_seed{s}.h5" for r in (3, 4) for s in (0, 1)]
    # the cubic points have no seed; a count of 0 is refused by the parser
    assert cli.main(argv[:-2] + ["--set", 'lattice.points="cubic"', "--out", str(tmp_path / "c.h5")]) == 2
    assert "--replicas 2: lattice.points = 'cubic'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["run", "hertz_low_speed", "--error-bar", "--replicas", "0"])


def test_rungs_that_agree_within_their_noise_get_a_bar_of_the_noise_not_more():
    # Eca & Hoekstra switch to U = 3 sigma / Delta_M (...) where the fit's own standard deviation
    # reaches the data range Delta_M: the rungs show no trend. Measured noise larger than the range
    # (rungs that agree to within it, as V* on 16/20/24: 1.1193 / 1.1183 / 1.1173 with brackets
    # of +-0.019) enters through sigma and the extrapolation's standard error instead; a switch on
    # it made the bar grow without bound as the rungs agreed better (+-0.58 there; infinite for
    # equal rungs). The bar must still cover the noise.
    h = 0.025 / np.array([16, 20, 24])
    noise = [0.0111, 0.0096, 0.0096]
    for vals in ([1.1193, 1.1183, 1.1173], [1.117, 1.117, 1.117]):
        b = fit(h, vals, [16, 20, 24], noise=noise)
        assert np.isfinite(b["uncertainty"])
        assert noise[-1] <= b["uncertainty"] <= 0.2, (vals, b)


def test_three_rungs_outside_good_order_take_the_fixed_order_bar_capped_by_the_range():
    # Eca & Hoekstra (2014): an order outside [0.5, 2.1] fitted exactly on three rungs is not
    # trusted; the fixed-order fit of the smallest sigma gives U = min(1.25 eps + U_s, 1.25 Delta_M),
    # Delta_M = max |phi_i - phi_j|, and the free fit's 3 |eps| + sigma is kept where wider.
    res = np.array([12, 16, 20])
    h = 1.0 / res
    # exact p = 3: the free fit's bar, 3x the finest rung's error, is the wider
    err = 0.02
    b = fit(h, 1.0 + err * (h / h[-1]) ** 3, res)
    assert b["observed_order"] == pytest.approx(3.0, rel=1e-4)
    assert b["uncertainty"] == pytest.approx(3 * err, rel=1e-4) and b["fit"] == "free"
    # the recorded F_m ladder at V/Vc 1.0 on 12/16/20 (docs/data/ladder_study.json): the free
    # order 7.9 would give a bar of 0.4 % of F_m; the p = 2 fit's bar, under the range cap, holds
    # the FE continuum 3.575 (docs/data/pancake_round.json) 2.3 % below the finest rung
    phi = np.array([3.9226, 3.6804, 3.6571])
    b = fit(h, phi, res)
    assert b["observed_order"] > 2.1 and b["fit"] in ("p=1", "p=2")
    assert b["uncertainty"] <= 1.25 * (phi.max() - phi.min()) + 1e-12
    assert abs(b["value"] - 3.5746) <= b["uncertainty"]
    # an exact order-0.5 ladder sits on GOOD_ORDER's end to within the fit's accuracy: in
    for sign in (1.0, -1.0):
        b = fit(h, 1.0 + sign * 0.08 * (h / h[-1]) ** 0.5, res)
        assert b["safety_factor"] == 1.25 and b["fit"] == "free"


def test_even_three_rung_ladders_of_order_one_to_three_get_bars_at_most_three_errors():
    # the estimator benchmark's target (median U <= 3x the finest rung's true error, exact ladders,
    # p 1-3, >= 3 rungs) on the default ladder's spacing 16/20/24, order by order
    rng = np.random.default_rng(3)
    res = np.array([16, 20, 24])
    h = 1.0 / res
    for p in (1.0, 1.5, 2.0, 3.0):
        ratios = []
        for _ in range(40):
            err = np.exp(rng.uniform(np.log(0.005), np.log(0.08)))
            b = fit(h, 1.0 + rng.choice([-1, 1]) * err * (h / h[-1]) ** p, res)
            assert abs(b["value"] - 1.0) <= b["uncertainty"]
            ratios.append(b["uncertainty"] / err)
        assert np.median(ratios) <= 3.0 * (1 + 1e-6), p
