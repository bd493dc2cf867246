"""Hertz impact of an elastic sphere on a rigid plane (paper Eqs. 1-5), nondimensional.

Eq. (1): F_H(Y) = 4E/(3(1-nu^2)) R^{1/2} Y^{3/2};  Eq. (2): U_H = 8E/(15(1-nu^2)) R^{1/2} Y^{5/2}.
Energy: M V^2 / 2 = U_H(Y_m) = M (dY/dt)^2 / 2 + U_H(Y)  (the paper's line before Eq. 3 drops the 1/2).
With y = Y/R, s = t/tau_c and M R / tau_c^2 = (4 pi / 3) Fc the 1-DOF motion is

    y'' = -(3 / (4 pi)) k y^{3/2},   k = 4 / (3 (1 - nu^2))    (k = 16/9 for nu = 1/2)

Closed forms at nu = 1/2 (consistent with Eq. 1):
    Y_m/R     = (15 pi/16)^{2/5} (V/Vc)^{4/5}                          (Eq. 3)
    F_m/Fc    = (16/9) (15 pi/16)^{3/5} (V/Vc)^{6/5}                   (Eq. 4, corrected)
    tau_m/tau_c = (15 pi/16)^{2/5} I (V/Vc)^{-1/5},  I = int_0^1 dz/sqrt(1 - z^{5/2})   (Eq. 5: 2.267)
Eq. (4) as printed lacks the factor k = 16/9; ``hertz_peak_force_printed`` keeps it for comparison
with the paper's Fig. 3.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import quad, solve_ivp

#: Bound of the small-strain range used for the validity flag: Y_m/R <= 0.2, i.e. a contact radius
#: a = sqrt(R Y_m) <= 0.45 R. Hertz assumes a << R; an independent FE solution agrees with the
#: consistent Eq. (4) within ~8 % at V/Vc = 0.05 (Y_m/R = 0.14). Above the bound (V/Vc > 0.078 for
#: nu = 1/2) the numbers are an extrapolation; at V/Vc = 1.5 Eq. (3) gives Y_m = 2.1 R.
HERTZ_MAX_INDENTATION = 0.2

#: I = int_0^1 dz / sqrt(1 - z^{5/2})
_I_TAU = quad(lambda z: 1.0 / math.sqrt(1.0 - z**2.5), 0.0, 1.0, limit=200)[0]


def _stiffness(nu: float) -> float:
    return 4.0 / (3.0 * (1.0 - nu**2))


def max_indentation(v: float, nu: float = 0.5) -> float:
    """Y_m/R from energy balance (v/Vc)^2 / 2 = (3/(4 pi)) (2/5) k y_m^{5/2}; Eq. (3) at nu = 1/2."""
    k = _stiffness(nu)
    return (5.0 * math.pi * v**2 / (3.0 * k)) ** 0.4


def peak_force(v: float, nu: float = 0.5) -> float:
    """F_m/Fc = k (Y_m/R)^{3/2}: Eq. (1) at Y_m of Eq. (3) (the consistent form of Eq. 4)."""
    return _stiffness(nu) * max_indentation(v, nu) ** 1.5


def hertz_peak_force_printed(v: float) -> float:
    """Eq. (4) exactly as printed: (15 pi/16)^{3/5} (V/Vc)^{6/5} (lacks the factor 16/9)."""
    return (15.0 * math.pi / 16.0) ** 0.6 * v**1.2


def deformation_time(v: float, nu: float = 0.5) -> float:
    """tau_m/tau_c = (Y_m/R)/(V/Vc) * int_0^1 dz/sqrt(1 - z^{5/2}) (Eq. 5)."""
    return max_indentation(v, nu) / v * _I_TAU


def tau_coefficient() -> float:
    """The coefficient of Eq. (5): (15 pi/16)^{2/5} I = 2.267 (printed 2.26)."""
    return (15.0 * math.pi / 16.0) ** 0.4 * _I_TAU


@dataclass
class HertzImpact:
    """One Hertz contact, nondimensional (s = t/tau_c, y = Y/R, force = F/Fc).

    Attributes:
        velocity_nd: V/Vc.
        poissons_ratio: nu used in Eq. (1).
        max_indentation_nd, peak_force_nd, deformation_time_nd, contact_time_nd: closed forms.
        valid: Y_m/R <= HERTZ_MAX_INDENTATION (small-strain range of Hertz theory).
        s, y, force_nd: the integrated 1-DOF motion, shape (n,), from first contact to separation.
    """

    velocity_nd: float
    poissons_ratio: float
    max_indentation_nd: float
    peak_force_nd: float
    deformation_time_nd: float
    contact_time_nd: float
    valid: bool
    s: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    force_nd: np.ndarray = field(repr=False)

    def summary(self) -> dict:
        return {
            "peak_force_nd": float(self.peak_force_nd),
            "max_indentation_nd": float(self.max_indentation_nd),
            "deformation_time_nd": float(self.deformation_time_nd),
            "contact_time_nd": float(self.contact_time_nd),
            "peak_force_printed_eq4_nd": float(hertz_peak_force_printed(self.velocity_nd)),
            "valid": bool(self.valid),
        }


def hertz_impact(v: float, nu: float = 0.5, n: int = 2001, rtol: float = 1e-10) -> HertzImpact:
    """Integrate y'' = -(3/(4 pi)) k max(y,0)^{3/2}, y(0) = 0, y'(0) = v until y returns to 0.

    The integration (DOP853, rtol ``rtol``) gives the full F(s) = k y^{3/2}; the closed forms are
    returned beside it (tests check they agree).
    """
    if not v > 0:
        raise ValueError(f"velocity_nd must be > 0, got {v}")
    k = _stiffness(nu)
    c = 3.0 / (4.0 * math.pi) * k

    def rhs(_s, u):
        return [u[1], -c * max(u[0], 0.0) ** 1.5]

    def back(_s, u):
        return u[0]

    back.terminal = True
    back.direction = -1
    t_guess = 4.0 * deformation_time(v, nu)
    sol = solve_ivp(rhs, (0.0, t_guess), [0.0, v], method="DOP853", rtol=rtol, atol=1e-14,
                    dense_output=True, events=back)
    s_end = float(sol.t_events[0][0]) if len(sol.t_events[0]) else float(sol.t[-1])
    s = np.linspace(0.0, s_end, n)
    y = np.maximum(sol.sol(s)[0], 0.0)
    ym = max_indentation(v, nu)
    return HertzImpact(
        velocity_nd=v, poissons_ratio=nu, max_indentation_nd=ym, peak_force_nd=peak_force(v, nu),
        deformation_time_nd=deformation_time(v, nu), contact_time_nd=2.0 * deformation_time(v, nu),
        valid=ym <= HERTZ_MAX_INDENTATION, s=s, y=y, force_nd=k * y**1.5,
    )
