"""Reduced models against the paper's numbers and conservation laws."""
import math

import numpy as np
import pytest
from scipy.signal import find_peaks

from gelparticles.reduced import affine_impact, critical_state, hertz_impact, hertz_peak_force_printed
from gelparticles.reduced import affine as aff
from gelparticles.reduced import hertz


def test_hertz_tau_coefficient_eq5():
    # Eq. (5): tau_m/tau_c = (15 pi/16)^{2/5} int_0^1 dz/sqrt(1-z^{5/2}) = 2.267 (printed 2.26)
    assert hertz.tau_coefficient() == pytest.approx(2.267, abs=5e-4)
    for v in (0.01, 0.1, 1.0):
        assert hertz.deformation_time(v) == pytest.approx(2.267 * v ** -0.2, rel=3e-4)


def test_hertz_closed_forms_eq3_eq4():
    v = 0.2
    # Eq. (3)
    assert hertz.max_indentation(v) == pytest.approx((15 * math.pi / 16) ** 0.4 * v**0.8, rel=1e-12)
    # consistent Eq. (4) = Eq. (1) at Y_m = (16/9) x printed Eq. (4)
    assert hertz.peak_force(v) == pytest.approx(16 / 9 * hertz_peak_force_printed(v), rel=1e-12)


@pytest.mark.parametrize("v", [0.02, 0.3, 1.5])
def test_hertz_integrated_motion_matches_closed_forms(v):
    h = hertz_impact(v)
    # peak of the integrated F(t) = F_H(Y_m), Eqs. (1) and (3); grid of 2001 points: the max on
    # the grid is within (pi dt/T)^2-ish of the true max -> rel 1e-5
    k = 16 / 9
    assert h.force_nd.max() == pytest.approx(k * hertz.max_indentation(v) ** 1.5, rel=1e-5)
    assert h.y.max() == pytest.approx(hertz.max_indentation(v), rel=1e-5)
    # contact lasts 2 tau_m (elastic, time reversible)
    assert h.s[-1] == pytest.approx(2 * hertz.deformation_time(v), rel=1e-7)
    # energy: (y')^2/2 + (3/(4 pi)) (2/5) k y^{5/2} = v^2/2 (check at max indentation, y' = 0)
    assert 3 / (4 * math.pi) * 0.4 * k * h.y.max() ** 2.5 == pytest.approx(v**2 / 2, rel=2e-5)


def test_hertz_validity_flag():
    assert hertz_impact(0.05).valid
    assert not hertz_impact(1.5).valid
    # at V/Vc = 1.5 Eq. (3) gives Y_m = 2.1 R
    assert hertz_impact(1.5).max_indentation_nd == pytest.approx(2.13, abs=0.01)


def test_critical_state_paper_values():
    c = critical_state()
    assert c.alpha == pytest.approx(0.4975, abs=5e-5)   # printed 0.497
    assert c.velocity_nd == pytest.approx(0.650, abs=5e-4)
    # it is a root of 2 f g - g' = 0
    assert 2 * aff.f_coef(c.alpha) * aff.g_coef(c.alpha) - aff.dg_coef(c.alpha) == pytest.approx(0, abs=1e-12)


def test_dg_matches_finite_difference():
    a = np.linspace(0.1, 1.5, 30)
    eps = 1e-6
    fd = (aff.g_coef(a + eps) - aff.g_coef(a - eps)) / (2 * eps)
    np.testing.assert_allclose(aff.dg_coef(a), fd, rtol=1e-7, atol=1e-9)


def test_equation_of_motion_from_lagrangian():
    # Eq. (9)-(10) from L = m(a) a'^2/2 - U(a): f = m'/(2m), g = U'/m with m = 6/5 + a^-3/10
    a = np.linspace(0.1, 2.0, 25)
    m = 1.2 + a**-3 / 10
    dm = -0.3 * a**-4
    dU = (2 * a - 2 / a**2) / 6
    np.testing.assert_allclose(aff.f_coef(a), dm / (2 * m), rtol=1e-12)
    np.testing.assert_allclose(aff.g_coef(a), dU / m, rtol=1e-12)


@pytest.mark.parametrize("v", [0.3, 1.0, 3.0])
def test_affine_energy_conservation(v):
    a = affine_impact(v)
    total = a.k_alpha + a.k_beta + a.potential
    # K_alpha + K_beta + U = (V/Vc)^2/2 ; solver rtol 1e-11 -> drift well below 1e-8
    np.testing.assert_allclose(total, v**2 / 2, rtol=1e-8)


@pytest.mark.parametrize("v", [0.3, 1.5])
def test_affine_time_reversibility(v):
    a = affine_impact(v)
    # alpha(s) = alpha(T - s) and F(s) = F(T - s), T the contact time (Eq. 9 invariant under s -> -s)
    np.testing.assert_allclose(a.alpha, a.alpha[::-1], atol=1e-8)
    np.testing.assert_allclose(a.force_nd, a.force_nd[::-1], atol=1e-6 * a.force_nd.max())
    assert a.s_min == pytest.approx(a.contact_time_nd / 2, rel=1e-8)


def test_affine_initial_force_and_sign():
    v = 1.0
    a = affine_impact(v)
    # alpha'(0) = -sqrt(10/13) v (the ball moves down), F(0) = (4 pi/3)(3/26) alpha'(0)^2
    assert a.dalpha[0] == pytest.approx(-math.sqrt(10 / 13) * v)
    assert a.force_nd[0] == pytest.approx(4 * math.pi / 3 * 3 / 26 * 10 / 13 * v**2, rel=1e-9)
    assert a.alpha.min() < 1


def test_affine_pancake_alpha_min_at_3():
    assert affine_impact(3.0).alpha_min == pytest.approx(0.067, abs=5e-4)   # 1/15 of the height


def test_affine_one_peak_below_and_two_above_critical():
    vstar = critical_state().velocity_nd
    # exact count of local maxima of alpha'' (no prominence bar) just below / above V*
    def maxima(v):
        f = affine_impact(v, n=20001).force_nd
        return len(find_peaks(f)[0])
    assert maxima(vstar * 0.98) == 1
    assert maxima(vstar * 1.02) == 2
    # the project's peak rule (5 % prominence): single below 0.795, double above
    assert affine_impact(0.5).peaks.count == 1
    assert affine_impact(0.78).peaks.count == 1
    assert affine_impact(0.81).peaks.count == 2
    assert affine_impact(1.0).peaks.count == 2
    assert affine_impact(2.56).peaks.count == 2
    # the same rule with the 15 % bar (analysis.prominence = 0.15): the affine dip reaches 15 % of
    # the peak at V/Vc = 0.9175 (bisection on the rule), so single at 0.90, double at 0.94
    from gelparticles.analysis import find_force_peaks
    for v, n in ((0.90, 1), (0.94, 2)):
        a = affine_impact(v)
        assert find_force_peaks(a.s, a.force_nd, 0.15).count == n


def test_affine_peak_force_grows_faster_than_hertz_at_high_speed():
    # paper Fig. 3: above V/Vc ~ 1 the affine F_m exceeds the (printed) Hertz curve
    for v in (1.5, 3.0):
        assert affine_impact(v).peak_force_nd > hertz_peak_force_printed(v)


def test_affine_force_jumps_at_contact_and_take_off():
    # F = (4 pi/3) Fc alpha'' and, at alpha = 1, alpha'' = -f alpha'^2 with f = -3/26 (Eq. 10),
    # alpha'(0)^2 = (10/13) (V/Vc)^2 (Eq. 11): F(0) = (4 pi/3)(3/26)(10/13)(V/Vc)^2 = 0.372 (V/Vc)^2
    # Fc, and by time reversal the same at separation (what the plots' legend says of its curve)
    import math

    from gelparticles.reduced import affine_impact
    for v in (0.5, 0.877, 1.5):
        a = affine_impact(v)
        jump = 4 * math.pi / 3 * 3 / 26 * 10 / 13 * v ** 2
        assert a.force_nd[0] == pytest.approx(jump, rel=1e-6)
        assert a.force_nd[-1] == pytest.approx(jump, rel=1e-3)
