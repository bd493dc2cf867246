"""The force sensor (analysis.sensor_frequency / sensor_damping): a second-order system
y'' + 2 zeta w y' + w^2 y = w^2 F applied to F(t) before the smoothing, checked against its
analytic responses."""
import math

import numpy as np
import pytest

from conftest import make_scene
from gelparticles import analysis
from gelparticles.scene import SceneError


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.7])
def test_step_response_is_the_analytic_one(zeta):
    # unit step from rest: y = 1 - exp(-zeta w t) sin(w_d t + phi) / sqrt(1 - zeta^2),
    # w_d = w sqrt(1 - zeta^2), phi = arccos(zeta); lsim is exact for the linear interpolant of F,
    # whose first interval ramps 0 -> 1: to second order in dt that is the step delayed by dt/2
    w = 2 * math.pi * 50.0
    t = np.linspace(0.0, 0.2, 20001)
    f = np.ones_like(t)
    f[0] = 0.0
    tu, y = analysis.sensor(t, f, w, zeta)
    wd = w * math.sqrt(1 - zeta**2)
    d = tu - 0.5 * (t[1] - t[0])
    exact = np.where(d > 0, 1 - np.exp(-zeta * w * d) * np.sin(wd * d + math.acos(zeta)) / math.sqrt(1 - zeta**2), 0.0)
    inside = tu <= t[-1]
    assert np.max(np.abs(y[inside] - exact[inside])) < 1e-4
    assert tu[-1] > t[-1]          # the sensor keeps ringing after the record


def test_half_sine_response_is_the_analytic_one():
    # undamped sensor under F = sin(W t), 0 <= t <= T = pi/W (a half-sine pulse, the shape of a
    # Hertz impact): y = w^2/(w^2 - W^2) (sin W t - (W/w) sin w t) during the pulse, and after it
    # the free oscillation with the state at T (Duhamel); a slow sensor (w ~ W) lags and lowers the peak
    W = math.pi / 0.01
    for w in (3.0 * W, 1.5 * W):
        T = math.pi / W
        t = np.linspace(0.0, T, 40001)
        tu, y = analysis.sensor(t, np.sin(W * t), w, 0.0)
        during = tu <= T
        exact = w**2 / (w**2 - W**2) * (np.sin(W * tu) - (W / w) * np.sin(w * tu))
        assert np.max(np.abs(y[during] - exact[during])) < 1e-4
        yT = w**2 / (w**2 - W**2) * (math.sin(W * T) - (W / w) * math.sin(w * T))
        vT = w**2 / (w**2 - W**2) * (W * math.cos(W * T) - W * math.cos(w * T))
        after = tu > T
        free = yT * np.cos(w * (tu - T)) + vT / w * np.sin(w * (tu - T))
        assert np.max(np.abs(y[after] - free[after])) < 1e-3


def test_the_sensor_is_off_by_default_and_a_damping_without_it_is_refused():
    sc = make_scene()
    assert sc.analysis.sensor_frequency == 0 and sc.sensor_omega_nd == 0
    with pytest.raises(SceneError) as e:
        make_scene(analysis__sensor_damping=0.2)
    assert "analysis.sensor_damping" in str(e.value)
    with pytest.raises(SceneError):
        make_scene(analysis__sensor_frequency=-1.0)


def test_a_run_reports_the_sensor_and_the_contact_force():
    # the verdict is read off the sensor; the contact force's own figures stay in the summary.
    # A stiff sensor (10 kHz, far above the impact's ~100 Hz) reads the contact force: same peak
    # within 1 %; a soft one (200 Hz) lags and, lightly damped, overshoots or rings
    from gelparticles.runner import simulate
    base = dict(lattice__resolution=5, impact__velocity_ratio=0.3)
    stiff = simulate(make_scene(**base, analysis__sensor_frequency=1e4, analysis__sensor_damping=0.7)).summary()
    assert stiff["contact_force"]["peak_force_nd"] == pytest.approx(stiff["peak_force_nd"], rel=0.01)
    soft = simulate(make_scene(**base, analysis__sensor_frequency=200.0, analysis__sensor_damping=0.05)).summary()
    assert soft["contact_force"]["peak_force_nd"] == pytest.approx(stiff["contact_force"]["peak_force_nd"], rel=1e-9)
    assert abs(soft["peak_force_nd"] / soft["contact_force"]["peak_force_nd"] - 1) > 0.02
    assert soft["reliability"] == "unvalidated" and "analysis.sensor_frequency" in soft["reliability_note"]
