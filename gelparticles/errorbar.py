"""Discretisation error bars from a resolution ladder: the same impact at several resolutions,
each quantity fitted against the spacing h = R / resolution.

The estimate is the least-squares procedure of Eca & Hoekstra (J. Comput. Phys. 262 (2014) 104):

* fits, each by least squares on all the rungs: phi = phi_0 + a h^p with p free (bounded to
  ORDER_BOUNDS = [0.1, 8]; a fit whose order sits on a bound has failed and is not used), p = 1,
  p = 2 and, from four rungs on, the two-term phi_0 + a_1 h + a_2 h^2. Each has a standard
  deviation sigma = sqrt(sum of squared residuals / (rungs - parameters)) (0 where it is exact);
  the one with the smallest sigma is chosen (the free fit first on a tie);
* the error of the finest value is eps = phi_1 - phi_0 of the chosen fit, and the bar
  U = F_s |eps| + sigma + |phi_1 - fit(h_1)|, centred on the finest value phi_1. F_s = 1.25 where
  the chosen fit's order lies in GOOD_ORDER = [0.5, 2.1] (the fixed orders 1, 2 and the 1 + 2 form
  do) and sigma < Delta_M, the data range (max phi - min phi) / (rungs - 1); F_s = 3 where the
  free order lies outside GOOD_ORDER. Where sigma >= Delta_M the scatter is as large as the trend:
  U = 3 sigma / Delta_M (|eps| + sigma + |phi_1 - fit(h_1)|);
* three rungs fit the free order exactly: where it lies outside GOOD_ORDER the fixed-order fit of
  the smallest sigma gives Eca & Hoekstra's U = min(1.25 |eps| + sigma + |phi_1 - fit(h_1)|,
  1.25 max|phi_i - phi_j|), and the free fit's 3 |eps| + sigma is kept where it is the wider;
* two rungs give no order: Roache's U = 3 |phi_1 - phi_2| / (r^p - 1), r = h_2 / h_1, with an
  assumed p = 1, centred on the finest value;
* ``noise`` (a rung's standard deviation measured by replicas at other lattice seeds, or a V*
  bracket's) is a floor under sigma, and an increment within twice the noise of a difference is
  not a sign change in the trend;
* the trend is read from the increments per unit h, the slopes (phi_{i+1} - phi_i) / (h_{i+1} -
  h_i) between neighbouring rungs: ``monotone`` (one sign), ``oscillatory`` (alternating signs) or
  ``scattered`` (anything else). It is reported, and the fit is made whatever it is;
* rungs outside the asymptotic range: where four or more rungs give a free order outside
  GOOD_ORDER (or a failed free fit) and the ladder without its coarsest rung gives one inside it
  (at least three rungs left), the coarsest rung is dropped (``dropped``) and the bar is the
  remaining ladder's.

The estimator's own coverage on synthetic ladders is docs/data/estimator_benchmark.json
(studies/estimator_benchmark.py, docs/convergence.md).
"""
from __future__ import annotations

import math

import numpy as np

#: the resolution ladder of ``run --error-bar`` and ``sweep --find-critical --error-bar``
#: (docs/convergence.md, "Error bars from a resolution ladder"): chosen by studies/ladder_choice.py
#: (docs/data/ladder_choice.json), the smallest median F_m bar over the ladder study's speeds among
#: the candidate ladders whose bars hold every continuum reference (5.5 % against 12,16,20's 8.4 %,
#: for 2.2x the CPU time)
DEFAULT_LADDER = "16,20,24"
#: the speeds ``sweep --find-critical`` starts from when none are given (V/Vc; the transition of
#: the continuum lies near 1.1, docs/reproducing.md)
CRITICAL_GRID_ND = (0.5, 0.8, 1.1, 1.5)
#: safety factors: a ladder in the asymptotic range, and one that is not
SAFETY_GOOD = 1.25
SAFETY_POOR = 3.0
#: observed orders taken as well-behaved (Eca & Hoekstra 2014)
GOOD_ORDER = (0.5, 2.1)
#: the free order's bounds; a fit that ends on one has failed
ORDER_BOUNDS = (0.1, 8.0)
#: neighbouring rungs closer than this ratio of resolutions are refused: their difference is the
#: lattice's noise, not the discretisation error
MIN_REFINEMENT_RATIO = 1.1


class LadderError(ValueError):
    """A ladder the estimator cannot use (one line naming the offending rungs)."""


def check_ladder(resolutions) -> list[int]:
    """The rungs sorted, or LadderError naming the first neighbouring pair closer than
    MIN_REFINEMENT_RATIO (repeated rungs included)."""
    res = sorted(int(r) for r in resolutions)
    for a, b in zip(res[:-1], res[1:]):
        if b < MIN_REFINEMENT_RATIO * a:
            raise LadderError(f"resolutions {a} and {b}: a refinement ratio of {b / a:.3g} < {MIN_REFINEMENT_RATIO} "
                              "between neighbouring rungs (give distinct rungs at least 10 % apart)")
    return res


def _sorted(h, phi, noise=None):
    h = np.asarray(h, dtype=float)
    phi = np.asarray(phi, dtype=float)
    order = np.argsort(h)
    nz = None
    if noise is not None:
        nz = np.broadcast_to(np.asarray(noise, dtype=float), h.shape)[order]
    return h[order], phi[order], nz


def trend(h, phi, noise=None) -> str:
    """``monotone``, ``oscillatory`` or ``scattered`` from the slopes of phi over h (finest first
    after sorting). With ``noise`` (per rung, standard deviations), an increment within twice the
    noise of the difference counts as no change."""
    h, phi, nz = _sorted(h, phi, noise)
    e = np.diff(phi)
    slope = e / np.diff(h)
    tol = 1e-12 * max(float(np.max(np.abs(phi))), 1e-300)
    if nz is not None:
        tol = np.maximum(tol, 2.0 * np.sqrt(nz[:-1] ** 2 + nz[1:] ** 2))
    s = np.where(np.abs(e) > tol, np.sign(slope), 0.0)
    s = s[s != 0]
    if len(s) <= 1 or np.all(s == s[0]):
        return "monotone"
    if np.all(s[:-1] * s[1:] < 0):
        return "oscillatory"
    return "scattered"


def _design(x, powers):
    return np.stack([np.ones_like(x)] + [x ** p for p in powers], axis=1)


def _linear_fit(x, y, powers):
    """phi_0 + sum a_k x^p_k by least squares: (coefficients, residuals)."""
    A = _design(x, powers)
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    return coef, A @ coef - y


def _phi0_gain(x, powers) -> float:
    """sqrt((A^T A)^-1_00): the standard error of the fitted phi_0 per unit standard deviation of
    the data (the fit's order held)."""
    A = _design(x, powers)
    try:
        return float(math.sqrt(max(np.linalg.inv(A.T @ A)[0, 0], 0.0)))
    except np.linalg.LinAlgError:
        return math.inf


def _ssr_by_order(x, y, orders):
    """The squared residuals of phi_0 + a x^p fitted by least squares, for each p of ``orders``
    (closed form of the two-parameter linear fit)."""
    X = x[None, :] ** np.asarray(orders, dtype=float)[:, None]
    Xc = X - X.mean(axis=1, keepdims=True)
    yc = y - y.mean()
    sxx = np.sum(Xc * Xc, axis=1)
    sxy = Xc @ yc
    with np.errstate(divide="ignore", invalid="ignore"):
        out = float(yc @ yc) - np.where(sxx > 0, sxy * sxy / sxx, 0.0)
    return np.maximum(out, 0.0)


def _free_fit(x, y):
    """phi_0 + a x^p with p free in ORDER_BOUNDS: (p, coefficients, residuals, on_bound). For a
    given p the fit is linear; p minimises the squared residuals on a grid, then by a bounded
    scalar search between the grid's neighbours of the best point."""
    from scipy.optimize import minimize_scalar

    lo, hi = ORDER_BOUNDS
    grid = np.geomspace(lo, hi, 161)
    vals = _ssr_by_order(x, y, grid)
    k = int(np.argmin(vals))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    best = minimize_scalar(lambda q: float(_ssr_by_order(x, y, [q])[0]), bounds=(a, b), method="bounded",
                           options={"xatol": 1e-10 * b})
    p = float(best.x) if best.fun <= vals[k] else float(grid[k])
    coef, r = _linear_fit(x, y, [p])
    on_bound = p <= lo * (1 + 1e-3) or p >= hi * (1 - 1e-3)
    return p, coef, r, on_bound


def _in_good(order) -> bool:
    """``order`` lies in GOOD_ORDER, to within the free fit's accuracy (a relative 1e-6: an exact
    order-0.5 ladder is fitted to 0.4999998-0.5000001)."""
    return GOOD_ORDER[0] * (1 - 1e-6) <= order <= GOOD_ORDER[1] * (1 + 1e-6)


def _well_behaved(order) -> bool:
    """A free order that was fitted (not on its bound) and lies in GOOD_ORDER."""
    return order is not None and _in_good(order)


def _sigma(r, n_par):
    n = len(r)
    return float(math.sqrt(np.sum(r ** 2) / (n - n_par))) if n > n_par else 0.0


def _estimate(h, phi, nz) -> dict:
    """Eca & Hoekstra's estimate on >= 3 rungs (sorted finest first)."""
    n = len(h)
    value = float(phi[0])
    scale = float(np.max(np.abs(phi - value))) or 1.0
    x = h / h[0]
    y = (phi - value) / scale            # finest h = 1, the spread 1: the fits are well scaled
    fits = []
    p, coef, r, on_bound = _free_fit(x, y)
    if not on_bound:
        fits.append({"fit": "free", "order": p, "phi0": coef[0], "sigma": _sigma(r, 3), "r1": r[0],
                     "gain": _phi0_gain(x, [p])})
    for name, powers in (("p=1", [1.0]), ("p=2", [2.0])):
        c, rr = _linear_fit(x, y, powers)
        fits.append({"fit": name, "order": powers[0], "phi0": c[0], "sigma": _sigma(rr, 2), "r1": rr[0],
                     "gain": _phi0_gain(x, powers)})
    if n >= 4:
        c, rr = _linear_fit(x, y, [1.0, 2.0])
        fits.append({"fit": "1+2", "order": None, "phi0": c[0], "sigma": _sigma(rr, 3), "r1": rr[0],
                     "gain": _phi0_gain(x, [1.0, 2.0])})
    floor = float(nz[0]) if nz is not None else 0.0
    delta_m = float(phi.max() - phi.min()) / (n - 1)

    def bar(f):
        sigma_fit = f["sigma"] * scale
        sigma = max(sigma_fit, floor)
        phi0 = value + scale * f["phi0"]
        eps = abs(value - phi0)
        resid1 = abs(f["r1"]) * scale
        order = f["order"]
        good = order is None or _in_good(order)
        # the extrapolation's own scatter: twice the standard error of phi_0 (the data's sigma,
        # measured or the fit's, through the fit; zero for an exact fit without measured noise)
        se = 2.0 * sigma * f["gain"]
        # Eca & Hoekstra's switch reads the fit's own standard deviation: rungs that scatter about
        # the fit by more than the data range show no trend. Measured noise larger than the range
        # (rungs that agree to within their noise) enters through sigma and se, not the switch,
        # where 3 sigma / delta_m would grow without bound as the rungs agree better.
        if sigma_fit >= delta_m and sigma_fit > 0:
            fs = 3.0 * sigma_fit / delta_m if delta_m > 0 else math.inf
            u = fs * (eps + sigma + resid1) + se
        else:
            fs = SAFETY_GOOD if good else SAFETY_POOR
            u = fs * eps + sigma + resid1 + se
        return {"u": u, "fs": fs, "sigma": sigma, "phi0": phi0, "se": se,
                "scattered": bool(sigma_fit >= delta_m and sigma_fit > 0)}

    def best(cands):
        if nz is None:
            # the smallest standard deviation; a tie (exact fits) goes to the first listed
            return min(cands, key=lambda f: (round(f["sigma"], 12), cands.index(f)))
        # with measured noise, every fit whose scatter the noise explains is as good as the best:
        # the widest of their bars is taken
        # (a free fit whose order lies outside GOOD_ORDER is not one of them: where the rungs agree
        # to within the noise its order is arbitrary, and its standard error with it)
        ok = [f for f in cands if f["sigma"] * scale <= 2.0 * floor
              and (f["fit"] != "free" or _in_good(f["order"]))] or \
             [min(cands, key=lambda f: (round(f["sigma"], 12), cands.index(f)))]
        return max(ok, key=lambda f: bar(f)["u"])
    chosen = best(fits)
    free = fits[0] if fits[0]["fit"] == "free" else None
    b = bar(chosen)
    capped = False
    if n == 3 and chosen is free and not _in_good(free["order"]):
        # three rungs fit the free order exactly, so nothing in the data backs an order outside
        # GOOD_ORDER. Eca & Hoekstra: the error is then the fixed-order fit's of the smallest
        # standard deviation, its bar U = min(1.25 eps_M + U_s, 1.25 Delta_M), Delta_M the largest
        # difference between the rungs (where that fit's scatter is below the data range). The
        # free fit's own bar (3 |eps| + sigma) is kept where it is the wider: an order below
        # GOOD_ORDER converges more slowly than either fixed order, and the range cap alone would
        # not hold its limit.
        fixed = best(fits[1:])
        bf = bar(fixed)
        # Eca & Hoekstra's U_s is the fit's sigma and its residual at the finest rung, counted
        # once: the extrapolation's standard error enters from measured noise only (the fixed
        # order's misfit to three exact rungs is not scatter)
        se_noise = 2.0 * floor * fixed["gain"]
        bf = dict(bf, u=bf["u"] - bf["se"] + se_noise, se=se_noise)
        cap = SAFETY_GOOD * float(phi.max() - phi.min())
        capped_fixed = not bf["scattered"] and bf["u"] > cap
        if capped_fixed:
            bf = dict(bf, u=cap)
        if bf["u"] > b["u"]:
            chosen, b, capped = fixed, bf, capped_fixed
    fs, u, sigma, phi0, se = b["fs"], b["u"], b["sigma"], b["phi0"], b["se"]
    order = chosen["order"]
    return {"extrapolated": float(phi0), "uncertainty": float(u), "fit": chosen["fit"],
            "observed_order": float(p) if not on_bound else None, "order_on_bound": bool(on_bound),
            "fit_order": order, "safety_factor": float(fs), "standard_deviation": float(sigma),
            "data_range": float(delta_m), "extrapolation_error": float(se),
            "range_cap": bool(capped)}


def fit(h, phi, resolutions=None, noise=None) -> dict:
    """The error bar of the finest value of ``phi`` over spacings ``h`` (any order, >= 2 values).
    ``noise``: a standard deviation per rung (or one for all), measured by replicas.

    Returns {"value" (the finest rung's, the bar's centre), "centre" ("finest"), "extrapolated"
    (phi_0 of the chosen fit), "uncertainty" (U, absolute, phi's unit), "observed_order" (the free
    fit's p; None with two rungs or a failed free fit), "fit" (which fit set the bar: "free",
    "p=1", "p=2", "1+2" or "two rungs"), "safety_factor", "standard_deviation", "data_range",
    "trend", "dropped" (resolutions left out as outside the asymptotic range), "range_cap" (the
    bar is 1.25 max|phi_i - phi_j|: three rungs, an order outside GOOD_ORDER), "resolutions"}."""
    h, phi, nz = _sorted(h, phi, noise)
    if len(h) < 2:
        raise ValueError("an error bar needs at least two resolutions")
    if not np.all(np.isfinite(phi)):
        raise ValueError("an error bar needs finite values at every resolution")
    if np.any(np.diff(h) <= 0):
        raise LadderError("an error bar needs distinct resolutions")
    res_sorted = None
    if resolutions is not None:
        res_sorted = sorted((int(r) for r in resolutions), reverse=True)     # finest (largest) first
    tr = trend(h, phi, nz)
    value = float(phi[0])
    dropped = []
    if len(h) == 2:
        r = h[1] / h[0]
        u = SAFETY_POOR * abs(phi[1] - phi[0]) / (r - 1.0)
        if nz is not None:
            u += 2.0 * float(np.sqrt(nz[0] ** 2 + nz[1] ** 2))
        est = {"extrapolated": float(phi[0] + (phi[0] - phi[1]) / (r - 1.0)), "uncertainty": float(u),
               "fit": "two rungs", "observed_order": None, "order_on_bound": False, "fit_order": 1.0,
               "safety_factor": SAFETY_POOR, "standard_deviation": 0.0,
               "data_range": float(abs(phi[1] - phi[0])), "range_cap": False}
    else:
        est = _estimate(h, phi, nz)
        if len(h) >= 4 and not _well_behaved(est["observed_order"]):
            inner = _estimate(h[:-1], phi[:-1], nz[:-1] if nz is not None else None)
            if _well_behaved(inner["observed_order"]):
                est = inner
                dropped = [res_sorted[-1]] if res_sorted is not None else [float(h[-1])]
                tr = trend(h[:-1], phi[:-1], nz[:-1] if nz is not None else None)
    out = {"value": value, "centre": "finest", **est,
           "trend": tr, "dropped": dropped,
           "resolutions": sorted(res_sorted) if res_sorted is not None else None}
    if nz is not None:
        out["noise"] = [float(v) for v in nz]
    return out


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
