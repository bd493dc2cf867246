"""Discretisation error bars from a resolution ladder: the same impact at several resolutions,
each quantity fitted against the spacing h = R / resolution.

The estimate follows the least-squares procedure of Eca & Hoekstra (J. Comput. Phys. 262 (2014)
104) with the safety factors of the grid convergence index (Celik et al., J. Fluids Eng. 130
(2008) 078001):

* the ladder's increments e_i = phi(h_{i+1}) - phi(h_i) (coarser minus finer) set the trend:
  ``monotone`` (one sign, shrinking towards the finest), ``oscillatory`` (alternating signs) or
  ``scattered`` (anything else: growing increments, or signs that neither hold nor alternate);
* ``monotone``: phi = phi_0 + a h^p fitted by least squares (p free, bounded to [0.5, 4]); the
  uncertainty of the finest value is U = F_s |phi_1 - phi_0| + s, F_s = 1.25 where the observed
  order lies in [0.5, 2.1] (a well-behaved ladder) and 3 otherwise, s the fit's standard deviation;
* ``oscillatory`` and ``scattered``: no order is trusted; U = 3 Delta, Delta the range of the
  values (Eca & Hoekstra's data-range estimate with the larger safety factor), and the
  extrapolated value is the finest;
* in every case the bar phi_1 +- U covers all the ladder's values: it is never narrower than its
  own inputs' spread.

Two resolutions give only a range: U = 3 |phi_1 - phi_2|, trend from the one increment.
"""
from __future__ import annotations

import math

import numpy as np

#: the resolution ladder of ``run --error-bar`` and ``sweep --find-critical --error-bar``
#: (docs/convergence.md, "Error bars from a resolution ladder")
DEFAULT_LADDER = "12,16,20"
#: the speeds ``sweep --find-critical`` starts from when none are given (V/Vc; the transition of
#: the continuum lies near 1.1, docs/reproducing.md)
CRITICAL_GRID_ND = (0.5, 0.8, 1.1, 1.5)
#: GCI safety factors: a ladder in the asymptotic range, and one that is not
SAFETY_GOOD = 1.25
SAFETY_POOR = 3.0
#: observed orders taken as well-behaved (Eca & Hoekstra 2014)
GOOD_ORDER = (0.5, 2.1)
ORDER_BOUNDS = (0.5, 4.0)


def trend(h, phi) -> str:
    """``monotone``, ``oscillatory`` or ``scattered`` from the increments of phi over h (finest
    first after sorting)."""
    h, phi = _sorted(h, phi)
    e = np.diff(phi)
    if len(e) == 0 or np.all(e == 0):
        return "monotone"
    s = np.sign(e)
    if np.all(s == s[0]) and s[0] != 0:
        if len(e) == 1 or np.all(np.abs(e[:-1]) <= np.abs(e[1:]) * (1 + 1e-12)):
            return "monotone"      # |increments| grow with h: converging towards the finest
        return "scattered"
    if len(e) >= 2 and np.all(s[:-1] * s[1:] < 0):
        return "oscillatory"
    return "scattered"


def _sorted(h, phi):
    h = np.asarray(h, dtype=float)
    phi = np.asarray(phi, dtype=float)
    order = np.argsort(h)
    return h[order], phi[order]


def fit(h, phi, resolutions=None) -> dict:
    """The error bar of the finest value of ``phi`` over spacings ``h`` (any order, >= 2 values):
    {"value" (finest), "extrapolated", "uncertainty" (absolute, phi's unit), "observed_order"
    (None where not fitted), "trend", "resolutions"}."""
    from scipy.optimize import least_squares
    h, phi = _sorted(h, phi)
    if len(h) < 2:
        raise ValueError("an error bar needs at least two resolutions")
    if not np.all(np.isfinite(phi)):
        raise ValueError("an error bar needs finite values at every resolution")
    tr = trend(h, phi)
    value = float(phi[0])
    spread = float(phi.max() - phi.min())
    p_obs, phi0, sd = None, value, 0.0
    if tr == "monotone" and len(h) >= 3 and spread > 0:
        # phi = phi0 + a h^p, scaled so that the finest h is 1 and the range of phi is 1
        x = h / h[0]
        y = (phi - value) / spread

        def res(q):
            return q[0] + q[1] * x ** q[2] - y
        a0 = (y[1] - y[0]) / (x[1] - x[0])
        sol = least_squares(res, [0.0, a0 if a0 != 0 else 1.0, 1.0],
                            bounds=([-np.inf, -np.inf, ORDER_BOUNDS[0]], [np.inf, np.inf, ORDER_BOUNDS[1]]))
        c0, _, p_obs = (float(v) for v in sol.x)
        phi0 = value + spread * c0            # y(h = 0) = c0 in the scaled units
        n_dof = len(h) - 3
        sd = float(spread * math.sqrt(np.sum(sol.fun ** 2) / n_dof)) if n_dof > 0 else 0.0
        fs = SAFETY_GOOD if GOOD_ORDER[0] <= p_obs <= GOOD_ORDER[1] else SAFETY_POOR
        u = fs * abs(value - phi0) + sd
    else:       # two resolutions (a range, not an order), or increments that oscillate or scatter
        u = SAFETY_POOR * spread
    u = max(u, float(np.max(np.abs(phi - value))))   # never narrower than the inputs' spread
    return {"value": value, "extrapolated": float(phi0), "uncertainty": float(u),
            "observed_order": p_obs, "trend": tr,
            "resolutions": [int(r) for r in resolutions] if resolutions is not None else None}


def crossings(velocities, counts) -> list[tuple[float, float]]:
    """Every bracket (v_lo, v_hi) of consecutive speeds between which the peak count changes from
    one peak to more (or back): a count that is not monotone in V gives several."""
    v = np.asarray(velocities, dtype=float)
    c = np.asarray(counts)
    order = np.argsort(v)
    v, c = v[order], c[order]
    out = []
    for i in range(len(v) - 1):
        if (c[i] >= 2) != (c[i + 1] >= 2):
            out.append((float(v[i]), float(v[i + 1])))
    return out
