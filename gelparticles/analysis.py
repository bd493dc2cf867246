"""Analysis of a force history F(t): smoothing, peaks, contact time, classification.

One rule for peaks is used by every command (run, models, sweep, convergence):

* F(t) is first put on a uniform grid (linear interpolation, step = the smallest sample
  spacing, capped at 1/4000 of the record) and smoothed by a centred moving average of width
  ``window`` (the scene's ``analysis.smoothing``, in tau_c; F = 0 outside the record, which is
  true before and after contact).
* A *peak* is a local maximum of the smoothed curve whose topographic prominence
  (scipy.signal.find_peaks) is at least ``PEAK_PROMINENCE`` = 5 % of the largest value of the
  smoothed curve.  Peaks are returned in time order.

The 5 % bar is a resolution statement, not a fit to the paper: the smoothed F(t) of the particle
model keeps a ripple of 1-3 % of its peak at the resolutions this machine runs (contact of discrete
surface particles, dilatational reverberation), and a dip shallower than 5 % is not called a second
peak. The affine model's dip grows from zero at V*/Vc = 0.650 (0.6 % at 0.70, 2.5 % at 0.75,
5 % at 0.795, 9 % at 0.85), so by this rule the affine F(s) shows two peaks from V/Vc = 0.795 on;
the exact critical state is computed separately (reduced.critical_state). A dip between 0 and 5 %
is a flat top, and ``classify`` calls it ``single`` or ``shoulder``.
``classify`` adds the ``shoulder`` class (see its docstring).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import uniform_filter1d
from scipy.signal import find_peaks

#: Minimum prominence of a peak, as a fraction of the maximum of the smoothed F.
PEAK_PROMINENCE = 0.05
#: A shoulder: after the first peak the descending slope of the smoothed F falls to less than
#: this fraction of its steepest value, and rises again, without a second peak.
SHOULDER_SLOPE_FRACTION = 0.25


@dataclass(frozen=True)
class Peaks:
    """Peaks of a force curve: ``times`` and ``values`` in the units of the input, time order."""

    times: np.ndarray
    values: np.ndarray

    @property
    def count(self) -> int:
        return int(len(self.times))


def uniform_grid(t: np.ndarray, f: np.ndarray, max_points: int = 20000) -> tuple[np.ndarray, np.ndarray]:
    """Resample (t, f) onto a uniform grid (the smallest positive spacing, at most ``max_points``)."""
    t = np.asarray(t, dtype=float)
    f = np.asarray(f, dtype=float)
    if len(t) < 2:
        return t.copy(), f.copy()
    span = t[-1] - t[0]
    dts = np.diff(t)
    dts = dts[dts > 0]
    step = max(dts.min() if len(dts) else span, span / (max_points - 1))
    n = int(np.floor(span / step + 1e-9)) + 1
    tu = t[0] + step * np.arange(n)
    return tu, np.interp(tu, t, f)


def sensor(t: np.ndarray, f: np.ndarray, omega: float, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """What a force sensor of natural angular frequency ``omega`` (1/unit of t) and damping ratio
    ``zeta`` reads when the force f(t) acts on it: the second-order system
        y'' + 2 zeta omega y' + omega^2 y = omega^2 f,   y = y' = 0 before the record
    (a plate of mass m on load cells of stiffness k: omega^2 = k/m; unit static gain), solved
    exactly for the linear interpolant of f on a uniform grid (scipy.signal.lsim), and continued
    with f = 0 after the record for 5 decay times 1/(zeta omega) (at most 10 periods, at least the
    record's own step) so that the sensor's ringing is kept. Returns (t_uniform, y)."""
    from scipy.signal import lsim
    tu, fu = uniform_grid(t, f)
    if omega <= 0 or len(tu) < 2:
        return tu, fu
    step = tu[1] - tu[0]
    tail = 20.0 * np.pi / omega if zeta <= 0 else min(5.0 / (zeta * omega), 20.0 * np.pi / omega)
    n_tail = int(np.ceil(tail / step))
    t_all = tu[0] + step * np.arange(len(tu) + n_tail)
    u = np.concatenate([fu, np.zeros(n_tail)])
    _, y, _ = lsim(([omega**2], [1.0, 2.0 * zeta * omega, omega**2]), u, t_all - t_all[0], interp=True)
    return t_all, np.asarray(y, dtype=float)


def smooth(t: np.ndarray, f: np.ndarray, window: float) -> tuple[np.ndarray, np.ndarray]:
    """Centred moving average of width ``window`` (same unit as t) on a uniform grid.

    Returns (t_uniform, f_smoothed). Outside the record F is taken as 0 (before/after contact).
    """
    tu, fu = uniform_grid(t, f)
    if window <= 0 or len(tu) < 3:
        return tu, fu
    step = tu[1] - tu[0]
    size = max(1, int(round(window / step)))
    if size % 2 == 0:
        size += 1
    return tu, uniform_filter1d(fu, size=size, mode="constant", cval=0.0)


def find_force_peaks(t: np.ndarray, f: np.ndarray, prominence: float = PEAK_PROMINENCE) -> Peaks:
    """Peaks of an (already smoothed) curve by the project's prominence rule.

    A sample at either end of the record counts as a peak candidate too (the affine model's F is
    not zero at alpha = 1, and a curve may end while still rising): the curve is padded with a zero
    on each side, which is what F is outside the contact.
    """
    f = np.asarray(f, dtype=float)
    t = np.asarray(t, dtype=float)
    if len(f) == 0 or not np.isfinite(f).all() or f.max() <= 0:
        return Peaks(np.array([]), np.array([]))
    padded = np.concatenate([[0.0], f, [0.0]])
    idx, _ = find_peaks(padded, prominence=prominence * f.max())
    idx = idx - 1
    return Peaks(t[idx], f[idx])


def final_first_peak(t_u: np.ndarray, f_u: np.ndarray, window: float,
                     prominence: float = PEAK_PROMINENCE) -> tuple[float, float] | None:
    """(time, value) of the first peak of a smoothed record still being written, once it is final:
    on the part whose centred window is full (t <= t_end - window / 2), the first local maximum from
    which the curve has fallen by at least ``prominence`` of the largest value so far before
    rising above it again. None while no peak is final. Before it the curve starts from zero (no
    contact), so the drop after the maximum is its prominence; a later maximum higher than
    1 / prominence times that drop would raise the bar past it, which a record still being
    written cannot rule out (the figure is the first peak by the bar of the record so far)."""
    t_u = np.asarray(t_u, dtype=float)
    f_u = np.asarray(f_u, dtype=float)
    if len(t_u) < 3:
        return None
    keep = t_u <= t_u[-1] - 0.5 * window
    f = f_u[keep]
    if len(f) < 3 or not np.all(np.isfinite(f)) or f.max() <= 0:
        return None
    bar = prominence * f.max()
    local = np.nonzero((f[1:-1] >= f[:-2]) & (f[1:-1] > f[2:]))[0] + 1
    for i in local:
        higher = np.nonzero(f[i + 1:] > f[i])[0]
        end = i + 1 + (higher[0] if len(higher) else len(f) - i - 1)
        if f[i] - f[i:end].min() >= bar:
            return float(t_u[keep][i]), float(f[i])
    return None


def relative_l2(t_ref: np.ndarray, f_ref: np.ndarray, t: np.ndarray, f: np.ndarray) -> float:
    """||f - f_ref||_2 / ||f_ref||_2 on the reference grid t_ref (trapezoid rule; f interpolated
    onto it, 0 outside its record)."""
    g = np.interp(t_ref, t, f, left=0.0, right=0.0)
    return float(np.sqrt(np.trapezoid((g - f_ref) ** 2, t_ref) / np.trapezoid(np.asarray(f_ref) ** 2, t_ref)))


def best_time_shift(t_ref: np.ndarray, f_ref: np.ndarray, t: np.ndarray, f: np.ndarray,
                    span: float = 0.1, step: float = 0.005) -> tuple[float, float]:
    """(shift, L2): the shift ds in [-span, span] (grid ``step``, in the unit of t) that minimises
    ``relative_l2`` of f on the clock t + ds against f_ref, and that L2. ds > 0: f comes early."""
    l2, ds = min((relative_l2(t_ref, f_ref, np.asarray(t) + d, f), float(d))
                 for d in np.arange(-span, span + 0.5 * step, step))
    return ds, l2


def ripple_rms(t: np.ndarray, f: np.ndarray, window: float = 0.05, wide: float = 0.5,
               interval: tuple[float, float] = (0.2, 2.0)) -> float:
    """rms of f smoothed over ``window`` minus f smoothed over ``wide`` (moving averages, in the unit
    of t) on ``interval``: the ripple a short window shows and the paper's window hides (in f's unit)."""
    t1, f1 = smooth(t, f, window)
    t2, f2 = smooth(t, f, wide)
    m = (t1 > interval[0]) & (t1 < interval[1])
    return float(np.sqrt(np.mean((f1 - np.interp(t1, t2, f2))[m] ** 2)))


def contact_interval(t: np.ndarray, f: np.ndarray, threshold: float = 0.0) -> tuple[float, float]:
    """(first, last) time where F > threshold; (nan, nan) if never."""
    on = np.nonzero(np.asarray(f) > threshold)[0]
    if len(on) == 0:
        return float("nan"), float("nan")
    return float(t[on[0]]), float(t[on[-1]])


def classify(t: np.ndarray, f_smooth: np.ndarray, prominence: float = PEAK_PROMINENCE,
             slope_fraction: float = SHOULDER_SLOPE_FRACTION, window: float = 0.0) -> str:
    """Classify a smoothed F(t) as ``double``, ``shoulder`` or ``single``.

    * ``double``: two or more peaks by the peak rule (``find_force_peaks``).
    * ``shoulder``: one peak, and on the rising or on the falling branch (either side of the
      maximum) the steepness |dF/dt| has an interior local minimum below ``slope_fraction``
      (25 %) of that branch's steepest value while being at least that steep both before and
      after it: the curve nearly flattens, then climbs or falls steeply again. The slope is
      taken of the curve smoothed once more by the same moving average (``window``, in the unit
      of t): a derivative amplifies the ripple that one pass leaves.
    * ``single``: otherwise (a flat top with a dip below the peak bar is ``single``).
    """
    peaks = find_force_peaks(t, f_smooth, prominence)
    if peaks.count >= 2:
        return "double"
    t = np.asarray(t, dtype=float)
    f = np.asarray(f_smooth, dtype=float)
    if peaks.count == 0 or len(f) < 5:
        return "single"
    if window > 0 and len(t) > 2:
        step = t[1] - t[0]
        size = max(1, int(round(window / step)))
        size += size % 2 == 0
        f = uniform_filter1d(f, size=size, mode="constant", cval=0.0)
    i_max = int(np.argmax(f))
    slope = np.gradient(f, t)
    for branch in (slope[: i_max + 1][::-1], -slope[i_max:]):
        # branch: steepness walking away from the maximum
        if len(branch) < 3 or branch.max() <= 0:
            continue
        bar = slope_fraction * branch.max()
        before = np.maximum.accumulate(branch)
        after = np.maximum.accumulate(branch[::-1])[::-1]
        inner = branch[1:-1]
        is_min = (inner <= branch[:-2]) & (inner <= branch[2:])
        if np.any(is_min & (inner < bar) & (before[1:-1] >= bar) & (after[1:-1] >= bar)):
            return "shoulder"
    return "single"


#: the late hill is sought after this time [tau_c] (the affine second peak lies at s = 1.6-2.1
#: for V*/Vc < V/Vc <= 3; the lattice ripple's maxima sit on the plateau before it)
LATE_HILL_AFTER = 1.5


def late_hill(t: np.ndarray, f_smooth: np.ndarray, after: float = LATE_HILL_AFTER) -> tuple[float, float]:
    """(time, prominence) of the late hill of a smoothed F(t), a figure independent of the peak bar.

    For every local maximum k later than ``after`` (same unit as t): the depth of the dip that
    separates it from the largest value before it, d_k = min(F_k, max F[:k]) - min F[argmax F[:k]:k],
    as a fraction of max F; the late hill is the k with the largest d_k. For two equal hills (the
    affine model) d is the dip between them; for one hill it is ~0; for a ripple on the falling
    branch it is the ripple's own depth. (nan, 0.0) when there is no maximum after ``after``.
    The rebound peak of the double-peaked F grows out of zero as V rises; the bar of
    ``find_force_peaks`` sees it only once it clears the bar."""
    f = np.asarray(f_smooth, dtype=float)
    t = np.asarray(t, dtype=float)
    if len(f) < 3 or not np.isfinite(f).all() or f.max() <= 0:
        return float("nan"), 0.0
    idx, _ = find_peaks(np.concatenate([[0.0], f, [0.0]]))
    idx = idx - 1
    best_t, best_d = float("nan"), 0.0
    for i in idx[(t[idx] > after) & (idx > 0)]:
        j = int(np.argmax(f[:i]))
        d = (min(f[i], f[j]) - f[j:i + 1].min()) / f.max()
        if d > best_d:
            best_t, best_d = float(t[i]), float(d)
    return best_t, best_d
