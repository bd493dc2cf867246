"""The affine (uniform, uniaxial, incompressible neo-Hookean) impact model, paper Eqs. (6)-(12).

Nondimensional (s = t/tau_c, energies / (M Vc^2)). With beta = alpha^{-1/2} (Eq. 7) the
Lagrangian (6) becomes L = m(alpha) alpha'^2 / 2 - U(alpha) with

    m(alpha) = 6/5 + alpha^{-3}/10,     U(alpha) = (alpha^2 + 2/alpha - 3) / 6,

and Euler-Lagrange gives Eq. (9): alpha'' + f alpha'^2 + g = 0 with f = m_alpha/(2m) and g = U_alpha/m,
which are Eq. (10): f = -3/(2 alpha (12 alpha^3 + 1)), g = 10 (alpha^4 - alpha)/(3 (12 alpha^3 + 1)).

Initial conditions (Eq. 11, sign corrected: the ball moves down):
    alpha(0) = 1,  alpha'(0) = -sqrt(10/13) V/Vc.
Contact force F = M R alpha_tt = (4 pi/3) Fc alpha''. At alpha = 1, g = 0 so alpha'' = -f alpha'^2 > 0:
the affine F jumps to (4 pi/3)(3/26) alpha'(0)^2 at contact and back from it at separation.

Energies: K_alpha = (6/10) alpha'^2, K_beta = (2/10) beta'^2 = alpha^{-3} alpha'^2 / 20, U as above;
K_alpha + K_beta + U = (V/Vc)^2 / 2 along the solution.

Critical state (after Eq. 12): conditions alpha' = alpha''' = alpha'''' = 0 at s* (Eq. 12 as printed,
alpha' = alpha'' = alpha''' = 0, contradicts the derivation under it) give 2 f g - dg/dalpha = 0 for
alpha*, and energy conservation (V*/Vc)^2 / 2 = U(alpha*), i.e. V*/Vc = sqrt((a^2 + 2/a - 3)/3).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..analysis import Peaks, find_force_peaks

FORCE_FACTOR = 4.0 * math.pi / 3.0  # F/Fc = (4 pi/3) alpha''


def f_coef(a):
    """f(alpha) of Eq. (10)."""
    return -3.0 / (2.0 * a * (12.0 * a**3 + 1.0))


def g_coef(a):
    """g(alpha) of Eq. (10)."""
    return 10.0 * (a**4 - a) / (3.0 * (12.0 * a**3 + 1.0))


def dg_coef(a):
    """dg/dalpha (analytic)."""
    den = 12.0 * a**3 + 1.0
    return 10.0 / 3.0 * ((4.0 * a**3 - 1.0) * den - (a**4 - a) * 36.0 * a**2) / den**2


def potential(a):
    """U(alpha)/(M Vc^2) = (alpha^2 + 2/alpha - 3)/6, the potential term of Eq. (6)."""
    return (a**2 + 2.0 / a - 3.0) / 6.0


def alpha_accel(a, ap):
    """alpha'' from Eq. (9)."""
    return -f_coef(a) * ap**2 - g_coef(a)


@dataclass(frozen=True)
class CriticalState:
    """alpha* and V*/Vc of the affine model (root of 2 f g - g' = 0 and energy relation)."""

    alpha: float
    velocity_nd: float


def critical_state(xtol: float = 1e-14) -> CriticalState:
    """Solve 2 f(a) g(a) - g'(a) = 0 on (0.2, 0.9) by Brent's method, then V*/Vc from U(a*)."""
    h = lambda a: 2.0 * f_coef(a) * g_coef(a) - dg_coef(a)  # noqa: E731
    a = brentq(h, 0.2, 0.9, xtol=xtol)
    return CriticalState(alpha=a, velocity_nd=math.sqrt(2.0 * potential(a)))


@dataclass
class AffineImpact:
    """One affine-model contact from alpha = 1 back to alpha = 1.

    Arrays have shape (n,) on a uniform grid s in [0, contact_time_nd]:
        s (tau_c), alpha, dalpha (alpha'), force_nd (F/Fc = (4 pi/3) alpha''),
        k_alpha, k_beta, potential (energies / (M Vc^2)).
    """

    velocity_nd: float
    rtol: float
    contact_time_nd: float
    s_min: float
    alpha_min: float
    s: np.ndarray = field(repr=False)
    alpha: np.ndarray = field(repr=False)
    dalpha: np.ndarray = field(repr=False)
    force_nd: np.ndarray = field(repr=False)
    k_alpha: np.ndarray = field(repr=False)
    k_beta: np.ndarray = field(repr=False)
    potential: np.ndarray = field(repr=False)

    @property
    def peaks(self) -> Peaks:
        """Peaks of F(s) by the project's peak rule (analysis.find_force_peaks)."""
        return find_force_peaks(self.s, self.force_nd)

    @property
    def peak_force_nd(self) -> float:
        return float(self.force_nd.max())

    def summary(self) -> dict:
        p = self.peaks
        return {
            "peak_force_nd": self.peak_force_nd,
            "n_peaks": p.count,
            "peak_times_nd": [float(x) for x in p.times],
            "contact_time_nd": float(self.contact_time_nd),
            "alpha_min": float(self.alpha_min),
        }


def affine_impact(v: float, n: int = 4001, rtol: float = 1e-11) -> AffineImpact:
    """Integrate Eq. (9) from alpha = 1, alpha' = -sqrt(10/13) v until alpha returns to 1.

    DOP853 with relative tolerance ``rtol`` (absolute 1e-13); the solution is sampled on ``n``
    uniform points. The minimum is located by the event alpha' = 0.
    """
    if not v > 0:
        raise ValueError(f"velocity_nd must be > 0, got {v}")

    def rhs(_s, u):
        return [u[1], alpha_accel(u[0], u[1])]

    def leave(_s, u):
        return u[0] - 1.0

    leave.terminal = True
    leave.direction = 1

    def turn(_s, u):
        return u[1]

    turn.direction = 1
    ap0 = -math.sqrt(10.0 / 13.0) * v
    sol = solve_ivp(rhs, (0.0, 200.0), [1.0, ap0], method="DOP853", rtol=rtol, atol=1e-13,
                    dense_output=True, events=[leave, turn])
    if not len(sol.t_events[0]):
        raise RuntimeError(f"affine model did not leave the ground for V/Vc = {v}")
    s_end = float(sol.t_events[0][0])
    s_min = float(sol.t_events[1][0])
    s = np.linspace(0.0, s_end, n)
    a, ap = sol.sol(s)
    app = alpha_accel(a, ap)
    return AffineImpact(
        velocity_nd=v, rtol=rtol, contact_time_nd=s_end, s_min=s_min,
        alpha_min=float(sol.sol(s_min)[0]), s=s, alpha=a, dalpha=ap, force_nd=FORCE_FACTOR * app,
        k_alpha=0.6 * ap**2, k_beta=ap**2 / (20.0 * a**3), potential=potential(a),
    )
