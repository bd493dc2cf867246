"""Lamb (1882): spheroidal vibration modes of a free, homogeneous, isotropic elastic sphere.

Displacement u = grad(phi) + curl curl(r psi) with phi = A j_l(k r) P_l(cos th),
psi = B j_l(q r) P_l(cos th), k = omega / c_d, q = omega / c_s. With u_r = U(r) P_l and
u_th = V(r) dP_l/dth:
    U = g' + l(l+1) f / r,   V = g / r + (r f)' / r,   g = A j_l(kr), f = B j_l(qr)
    sigma_rr  = -lambda k^2 g + 2 mu U'           (div u = lap phi = -k^2 phi)
    sigma_rth = mu (U / r + V' - V / r)
The free surface sigma_rr = sigma_rth = 0 at r = R gives a 2x2 linear system in (A, B); its
determinant vanishes at the mode frequencies. ``spheroidal_frequency`` returns the lowest root of
order l as omega R / c_s.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq
from scipy.special import spherical_jn


def _j(l, x):
    j = spherical_jn(l, x)
    jp = spherical_jn(l, x, derivative=True)
    jpp = -2.0 / x * jp - (1.0 - l * (l + 1) / x**2) * j   # spherical Bessel equation
    return j, jp, jpp


def _det(xi: float, l: int, nu: float) -> float:
    """Boundary determinant at xi = omega R / c_s (R = 1, c_s = 1, mu = 1)."""
    ratio = np.sqrt((1 - 2 * nu) / (2 * (1 - nu)))   # c_s / c_d
    q = xi
    k = xi * ratio
    lam = 2 * nu / (1 - 2 * nu)                      # lambda / mu
    L = l * (l + 1)
    r = 1.0
    # potential part g = j_l(k r)
    g, gp, gpp = _j(l, k * r)
    gp, gpp = k * gp, k * k * gpp
    # poloidal part f = j_l(q r)
    f, fp, fpp = _j(l, q * r)
    fp, fpp = q * fp, q * q * fpp
    # column A
    U_A, dU_A = gp, gpp
    V_A, dV_A = g / r, gp / r - g / r**2
    srr_A = -lam * k * k * g + 2 * dU_A
    srt_A = U_A / r + dV_A - V_A / r
    # column B: U = L f / r, V = (r f)'/r = f / r + f'
    U_B = L * f / r
    dU_B = L * (fp / r - f / r**2)
    V_B = f / r + fp
    dV_B = fp / r - f / r**2 + fpp
    srr_B = 2 * dU_B
    srt_B = U_B / r + dV_B - V_B / r
    return srr_A * srt_B - srr_B * srt_A


def spheroidal_frequency(l: int, nu: float, xi_max: float = 12.0, n: int = 4000) -> float:
    """Lowest omega R / c_s > 0 of the spheroidal modes of order l (l >= 1; l = 1 excludes the
    rigid translation at 0)."""
    if l < 1:
        raise ValueError("spheroidal_frequency: l >= 1 (the l = 0 breathing mode has its own equation)")
    xs = np.linspace(0.05, xi_max, n)
    d = np.array([_det(x, l, nu) for x in xs])
    for a, b, da, db in zip(xs[:-1], xs[1:], d[:-1], d[1:]):
        if np.sign(da) != np.sign(db):
            root = brentq(_det, a, b, args=(l, nu), xtol=1e-12)
            if l == 1 and root < 0.2:
                continue
            return float(root)
    raise RuntimeError("no root found")


def breathing_frequency(nu: float) -> float:
    """Lowest omega R / c_d of the l = 0 (breathing) mode of a free sphere (Lamb 1882).

    u = grad(A j_0(k r)), u_r = -A k j_1(k r); the free surface sigma_rr = (lambda + 2 mu) u_r' +
    2 lambda u_r / r = 0 at r = R becomes, with x = k R = omega R / c_d and j_1' = j_0 - 2 j_1 / x,
        (lambda / mu + 2) x j_0(x) - 4 j_1(x) = 0.
    Incompressible limit: x -> pi (the period -> 2 R / c_d)."""
    lam = 2 * nu / (1 - 2 * nu)                      # lambda / mu

    def eq(x):
        return (lam + 2.0) * x * spherical_jn(0, x) - 4.0 * spherical_jn(1, x)
    xs = np.linspace(0.5, 8.0, 2000)
    d = eq(xs)
    i = int(np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0][0])
    return float(brentq(eq, xs[i], xs[i + 1], xtol=1e-12))
