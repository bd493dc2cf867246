"""Peak rule and classification on synthetic curves and on the affine model's curves."""
import numpy as np
import pytest

from gelparticles import analysis
from gelparticles.reduced import affine_impact


def bump(t, t0, w, a=1.0):
    return a * np.exp(-((t - t0) / w) ** 2)


T = np.linspace(0, 4, 4001)


def test_single_and_double_synthetic():
    assert analysis.find_force_peaks(T, bump(T, 2, 0.5)).count == 1
    f = bump(T, 1.3, 0.35) + bump(T, 2.7, 0.35, 0.8)
    p = analysis.find_force_peaks(T, f)
    assert p.count == 2
    assert p.times[0] < p.times[1]
    assert analysis.classify(T, f) == "double"


def test_prominence_bar():
    base = bump(T, 2, 0.6)
    # a wiggle of 2 % of the peak is not a peak
    small = base + 0.02 * np.sin(2 * np.pi * T / 0.2) * (T > 2.5) * (T < 3.3)
    assert analysis.find_force_peaks(T, small).count == 1
    dip = bump(T, 1.5, 0.4) + bump(T, 2.5, 0.4)   # clearly two
    assert analysis.find_force_peaks(T, dip).count == 2


def test_shoulder_synthetic():
    # a peak followed by a plateau-like shoulder, then the fall
    f = bump(T, 1.2, 0.35) + 0.45 * (np.tanh((2.6 - T) / 0.12) + 1) / 2 * (T > 1.2) \
        + 0.45 * (T <= 1.2) * bump(T, 1.2, 0.35) / bump(np.array([1.2]), 1.2, 0.35)
    f = analysis.smooth(T, f, 0.1)[1]
    assert analysis.find_force_peaks(T, f).count == 1
    assert analysis.classify(T, f) == "shoulder"
    assert analysis.classify(T, bump(T, 2, 0.5)) == "single"


def test_smoothing_preserves_area_and_uniform_grid():
    t = np.sort(np.concatenate([np.linspace(0, 4, 300), np.linspace(1, 2, 700)]))
    f = bump(t, 2, 0.5)
    tu, fs = analysis.smooth(t, f, 0.33)
    assert np.allclose(np.diff(tu), tu[1] - tu[0])
    # moving average conserves the integral (F = 0 outside the record) to the interpolation error
    assert np.trapezoid(fs, tu) == pytest.approx(np.trapezoid(f, t), rel=2e-3)


@pytest.mark.parametrize("v,expected", [(0.3, "single"), (0.6, "single"), (1.0, "double"), (2.56, "double")])
def test_classify_affine(v, expected):
    a = affine_impact(v)
    assert analysis.classify(a.s, a.force_nd) == expected


def test_contact_interval():
    f = np.where((T > 1) & (T < 3), 1.0, 0.0)
    t0, t1 = analysis.contact_interval(T, f)
    assert t0 == pytest.approx(1.0, abs=2e-3) and t1 == pytest.approx(3.0, abs=2e-3)


def test_ripple_is_not_a_shoulder():
    # a single hump with a 2 % ripple of period 0.5 (the particle model's residual ripple): the slope
    # of the twice-smoothed curve has no deep minimum -> single; a real plateau still is a shoulder
    t = np.linspace(0, 6, 6001)
    hump = np.sin(np.pi * t / 6) ** 2
    rippled = hump * (1 + 0.02 * np.sin(2 * np.pi * t / 0.5))
    ts, fs = analysis.smooth(t, rippled, 0.33)
    assert analysis.classify(ts, fs, window=0.33) == "single"
    # peak, fall, flatten at 45 % of the peak, fall again (the paper's Fig. 2(b) shape)
    shoulder = np.exp(-((t - 1.5) / 0.6) ** 2) + 0.45 * (0.5 * (1 + np.tanh((3.6 - t) / 0.15))) * (t > 1.5) \
        + 0.45 * (t <= 1.5)
    ts, fs = analysis.smooth(t, shoulder, 0.33)
    assert analysis.find_force_peaks(ts, fs).count == 1
    assert analysis.classify(ts, fs, window=0.33) == "shoulder"


def test_late_hill_is_the_dip_of_two_hills():
    from scipy.signal import find_peaks
    from gelparticles.analysis import late_hill
    from gelparticles.reduced import affine_impact
    # affine model (symmetric): the late hill's depth is the dip between its two equal peaks,
    # 1 - F(s_min)/F_max, computed here from the curve directly; zero below V* = 0.650
    for v in (0.7, 0.795, 0.85, 1.5):
        a = affine_impact(v)
        f = a.force_nd
        i1, i2 = np.sort(find_peaks(f)[0][:2])
        dip = 1 - f[i1:i2 + 1].min() / f.max()
        t, d = late_hill(a.s, f)
        assert d == pytest.approx(dip, rel=1e-6, abs=1e-9) and t == pytest.approx(a.s[i2])
    assert late_hill(affine_impact(0.6).s, affine_impact(0.6).force_nd)[1] == 0.0
    # synthetic: one hill -> 0 (also when its top is late); a second hill of height 0.5 over a
    # dip of ~0 -> 0.5; a ripple on the falling branch -> its own depth
    s = np.linspace(0, 4, 4001)
    g = lambda c, w: np.exp(-0.5 * ((s - c) / w) ** 2)   # noqa: E731
    assert late_hill(s, g(1.0, 0.3))[1] == 0.0 and late_hill(s, g(2.5, 0.5))[1] == 0.0
    t, d = late_hill(s, g(0.5, 0.2) + 0.5 * g(2.0, 0.2))
    assert t == pytest.approx(2.0, abs=1e-3) and d == pytest.approx(0.5, abs=2e-3)
    fall = np.clip(1 - s / 4, 0, None) + 0.02 * np.sin(2 * np.pi * s / 0.3)
    assert late_hill(s, fall)[1] < 0.05


def test_best_time_shift_finds_a_known_shift():
    # a pulse exp(-((t - 1)/0.2)^2) moved 0.03 earlier: the shift that undoes it is +0.03 (grid
    # 0.005), and the L2 after it is the interpolation error only (< 1e-3)
    from gelparticles.analysis import best_time_shift
    t = np.linspace(0, 3, 3001)
    ds, l2 = best_time_shift(t, np.exp(-((t - 1) / 0.2) ** 2), t, np.exp(-((t - 0.97) / 0.2) ** 2))
    assert ds == pytest.approx(0.03, abs=1e-9) and l2 < 1e-3


def test_ripple_rms_of_a_sine():
    # a sine of amplitude a and period 0.01 under a 0.05 window averages out; with a 0.001 window
    # it passes (rms a/sqrt(2)); a smooth ramp alone gives ~0 against the 0.5 window (the record
    # starts at t = -1, so neither window reaches its edge on 0.2 < t < 2)
    from gelparticles.analysis import ripple_rms
    t = np.linspace(-1, 3, 40001)
    base = 1 + 0.1 * t
    a = 0.2
    assert ripple_rms(t, base) < 1e-3
    assert ripple_rms(t, base + a * np.sin(2 * np.pi * t / 0.01), window=0.001) == pytest.approx(a / np.sqrt(2), rel=0.05)
    assert ripple_rms(t, base + a * np.sin(2 * np.pi * t / 0.01), window=0.05) < 0.01
