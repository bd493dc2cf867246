"""The result of a run: F(t) raw and smoothed, peaks, energies, alpha(t), R_m(t), the summary.

SI arrays with nondimensional views; ``summary()`` is the dict printed by ``run --json``.
Times are measured from first contact (the first step with a non-zero ground force). A data
module: runs are made by gelparticles.runner (``simulate``), files by gelparticles.io.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import analysis
from .io import ResultWriter, read_result
from .io.xdmf import write_xdmf
from .plotting import plot_result
from .scene import Scene

#: contact time threshold: F > CONTACT_THRESHOLD x max(F) on the raw curve
CONTACT_THRESHOLD = 0.01
#: keys of ``Result.summary()`` that are per-run figures (the CLI's table and the sweep's rows), in
#: the summary's order; the summary adds ``provenance`` and, when set, ``status_message`` and ``guard``
SUMMARY_KEYS = ("status", "until", "velocity_nd", "first_peak_force_nd", "first_peak_time_nd", "peak_force_nd",
                "peak_force_raw_nd", "n_peaks", "peak_times_nd",
                "peak_forces_nd", "classification", "late_hill_time_nd", "late_hill_prominence",
                "late_hill_bar", "contact_time_nd", "deformation_time_nd", "restitution", "alpha_min", "spreading_radius_max_nd",
                "velocity_over_wave_speed", "impulse_nd", "energy_error", "energy_dissipated_fraction", "min_J", "max_penetration_nd",
                "particles", "bonds", "steps", "dt", "dt_initial", "resolution", "points", "poissons_ratio",
                "touch_time_nd", "reliability", "reliability_note", "checks_failed", "settings_reliability",
                "settings_note", "warnings", "wall_time_s")
#: the figures of a whole impact: a run that did not complete (interrupted, stopped by a guard,
#: ended in contact) gives none of them as a result. Each is null in the summary, and the summary's
#: ``absent`` {key: reason} says why: one format for the terminal, --json, the file and ``info``
WHOLE_IMPACT_KEYS = ("peak_force_nd", "peak_force_raw_nd", "n_peaks", "peak_times_nd", "peak_forces_nd",
                     "classification", "late_hill_time_nd", "late_hill_prominence", "contact_time_nd",
                     "deformation_time_nd", "restitution", "alpha_min", "spreading_radius_max_nd", "impulse_nd",
                     "energy_dissipated_fraction", "contact_force")


#: what a run is asked to give (``simulate(until=...)``, ``--until``): ``rebound``, the whole impact
#: until take-off (the default), or ``first-peak``, which stops once the first peak is final and
#: gives ``first_peak_force_nd`` and ``first_peak_time_nd`` alone (the whole-impact figures absent)
UNTIL = ("rebound", "first-peak")
#: the steps between the runner's looks at its record (gelparticles.build.CHUNK): the first-peak
#: stop is decided at these, so a full run finds the same record prefix for its first peak
STOP_CHECK_STEPS = 256


def first_peak_of_prefix(scene: Scene, t: np.ndarray, force: np.ndarray) -> tuple[float, float] | None:
    """(s, F/Fc) of the first peak of a record [t (n,) s from the run's start, force (n,) N] once it
    is final (analysis.final_first_peak on what the sensor reads, smoothed by the scene's window);
    None while it is not."""
    on = np.nonzero(force > 0)[0]
    if len(on) == 0:
        return None
    sc = scene.scales
    s = (t - t[on[0]]) / sc.time
    f = force / sc.force
    if scene.analysis.sensor_frequency > 0:
        s, f = analysis.sensor(s, f, scene.sensor_omega_nd, scene.analysis.sensor_damping)
    s_u, f_u = analysis.smooth(s, f, scene.smoothing_nd)
    return analysis.final_first_peak(s_u, f_u, scene.smoothing_nd, scene.analysis.prominence)


def absent_lines(summary: dict) -> list[str]:
    """The summary's absent figures as lines, one per reason: ``absent: k1, k2 (reason)``."""
    by_reason: dict[str, list[str]] = {}
    for k, why in (summary.get("absent") or {}).items():
        by_reason.setdefault(why, []).append(k)
    return [f"absent: {', '.join(keys)} ({why})" for why, keys in by_reason.items()]


#: the energy column of a term that dissipates and accounts for it (GroundConstraintTerm.energy_column,
#: the constraint ground): part of the total energy, so energy_error stays the integration error;
#: energy_dissipated_fraction reports it
DISSIPATED_COLUMN = "ground_dissipated_energy"
#: plausible ball radii [m]: outside them a run warns (a gel ball of the paper is 1-5 cm)
RADIUS_RANGE_M = (1e-3, 1.0)

#: keys a run may set freely and keep the studies' backing: the nondimensional answer is invariant
#: under them (the units and the case: tests/test_edges.py checks the scale invariance), they are
#: the orientation and seed of the point set (studied: docs/convergence.md, within 2.1 % L2 at
#: resolution 12), or they do not touch F(t) (how the run is carried out, the size guards, output)
FREE_KEYS = frozenset({
    "name", "description", "ball.radius", "ball.gel", "ball.youngs_modulus", "ball.density",
    "impact.velocity", "impact.velocity_ratio", "lattice.resolution", "lattice.seed", "lattice.rotation",
    "run.device", "run.bond_loop", "run.threads", "run.save_every", "run.max_particles", "run.max_steps"})
#: the smoothing keys: compared against the studied range of the window (STUDIED_SMOOTHING_ND), not
#: against one value
SMOOTHING_KEYS = ("analysis.smoothing", "analysis.smoothing_s")
_RANGES = json.loads((Path(__file__).resolve().parent / "data" / "studied_ranges.json").read_text())
#: the moving-average windows [tau_c] the studies ran with: the default 0.33 and the shipped scenes'
#: (the Fig. 2 scenes' 2.4 ms), gelparticles/data/studied_ranges.json (studies/studied_ranges.py)
STUDIED_SMOOTHING_ND = tuple(_RANGES["smoothing_nd"])
#: the guards (energy growth, penetration, non-finite values) look at the observation rows: a run
#: whose rows are further apart than this [tau_c] was not watched as the studies' runs were (every
#: 4 steps, 0.01-0.035 tau_c)
GUARD_REACH_ND = 0.1
#: the largest energy_error a run may show and keep the studies' backing: the default settings'
#: recorded runs stay below 1e-3 (9.4e-4 at most over V/Vc 0.2-2.0 at resolution 12,
#: docs/data/peaks_res12_sweep.json; 7.9e-4 at V/Vc 3.0, docs/data/pancake_v3_res12.json)
STUDIED_ENERGY_ERROR = 5e-3
#: settings studied beside the defaults (docs/contact.md, docs/speed.md), each with what the
#: studies found: a run with one of them (and the rest as studied) is at best "indicative"
STUDIED_VARIANTS = {
    ("ground.contact", "barrier"): ("ground.contact = barrier: conservative, but its contact layer rings and "
                                    "lifts the first peak (+11 % against the continuum at V/Vc = 1.0 and "
                                    "resolution 12, docs/data/pancake_round.json)"),
    ("run.step_bound", "measured"): ("run.step_bound = measured: the same peak counts and classes as the global "
                                     "bound on V/Vc = 0.2-2.0 at resolution 12, F(t) within 0.4 % L2, but a "
                                     "lower-bound estimate that let a resolution-14 run blow up after take-off "
                                     "(docs/data/measured_bound_c14_v0.88.json)"),
}
#: the barrier's own keys: compared only where the run uses the barrier
BARRIER_KEYS = ("ground.stiffness", "ground.ramp", "ground.damping")
#: resolution from which the studies compare the particle F(t) with the continuum and resolution 24
RELIABLE_RESOLUTION = 12
#: V/Vc range in which resolution 12 gives the continuum's F(t) and single peak -> "converged": at
#: 0.26 F(t) within 2.1 % L2 of the finite-element solution and F_m within 0.3 % of it
#: (docs/data/variants_v0.26.json, row "constraint"); at 0.05 F_m within 1 % of the Q2/P1 solution
#: (0.2 %: docs/data/q2p1_study.json against docs/data/figures.json); one peak at resolutions 12
#: and 24 at 0.2 (docs/data/peaks_res12_sweep.json, peaks_constraint_res24_sweep.json) and at every
#: speed of the Fig. 3 sweep up to 0.3 (figures.json)
CONVERGED_VELOCITY_ND = (0.05, 0.3)
#: V/Vc up to which the studies ran (peak table 0.2-2.0 at resolutions 12 and 24:
#: docs/data/peaks_res12_sweep.json, peaks_constraint_res24_sweep.json)
STUDIED_VELOCITY_ND = 2.0
#: late-hill depth (fraction of max F) above which both resolutions 12 and 24 show the second hill:
#: from V/Vc = 1.1-1.12 up both are >= 5 %, below it both <= 3.4 % (docs/data/peaks_res12_sweep.json,
#: critical_res12.json, peaks_res24_sweep.json, peaks_constraint_res24_sweep.json)
ROBUST_LATE_HILL = 0.05


def _settings(scene: Scene) -> dict:
    """Every scene key outside FREE_KEYS with its resolved value ("auto" replaced by what it
    means for this scene), so a value written out equals its "auto"."""
    d = scene.to_dict()
    out = {}
    for sec, val in d.items():
        items = val.items() if isinstance(val, dict) else [(None, val)]
        for k, v in items:
            key = f"{sec}.{k}" if k is not None else sec
            if key not in FREE_KEYS and key not in SMOOTHING_KEYS:
                out[key] = v
    out["ball.poissons_ratio"] = round(float(scene.poissons_ratio), 9)
    out["material.stabilization"] = float(scene.stabilization)
    out["ground.stiffness"] = round(float(scene.ground_stiffness), 9)
    return out


def studied_reference(scene: Scene, contact: str | None = None) -> Scene:
    """The scene the studies ran for this case: the same gel, size, speed and resolution, every
    other key at its default (``contact``: that ground instead of the default one)."""
    b = scene.ball
    ball = {"radius": b.radius} | ({"gel": b.gel} if b.gel else {"youngs_modulus": b.youngs_modulus,
                                                                 "density": b.density})
    return Scene.from_dict({"ball": ball, "impact": {"velocity_ratio": scene.velocity_nd},
                            "lattice": {"resolution": scene.lattice.resolution}}
                           | ({"ground": {"contact": contact}} if contact else {}))


def reliability(scene: Scene, classification: str, late_hill: float, status: str = "completed",
                stop_reason: str = "", checks: list[str] | None = None) -> tuple[str, str]:
    """(reliability, note) of a run's verdict, by the run itself and by what the convergence
    studies show (docs/convergence.md, docs/commands.md):

    * ``unvalidated``, first, for a run that did not complete (a guard stopped it, it was
      interrupted, or it ended with the ball on the ground): its record is not a whole impact, and
      the note says where it stopped;
    * ``converged``: the studied settings at resolution >= 12 and 0.05 <= V/Vc <= 0.3
      (``CONVERGED_VELOCITY_ND``, with the studies that support it), where F(t) is within 2.1 % L2
      of the continuum and every resolution gives one peak; ``indicative`` below 0.05, where no
      continuum solution was compared;
    * ``indicative``: the studied settings at resolution >= 12 and V/Vc <= 2.0 (the peak grid,
      docs/data/peaks_res12_sweep.json and peaks_res24_sweep.json): F_m is within a few % of the
      continuum, but the 5 % rule's peak count and shoulder/double split still depend on
      the resolution; a late hill deeper than 5 % of max F is seen at resolutions 12 and 24 alike;
    * ``indicative`` too where a setting of ``STUDIED_VARIANTS`` replaces its default, at
      resolution >= 12 and V/Vc <= 2.0, with what its study found as the note;
    * ``unvalidated``: a run that fails one of its own ``checks`` (Result.run_checks: the guards
      watched it, its energy error, finite figures, no warning that voids a figure, a
      classification), a lower resolution, any key off the studied set (compared by resolved
      value: an "auto" written out is the same setting; the note names the key), a smoothing
      window outside STUDIED_SMOOTHING_ND, or a speed outside the studied range.
    """
    if status != "completed":
        return "unvalidated", f"no verdict: the run {stop_reason or status}; its record is not a whole impact"
    if checks:
        return "unvalidated", "the run fails its checks: " + "; ".join(checks)
    mine, ref = _settings(scene), _settings(studied_reference(scene))
    if scene.ground.contact == "barrier":      # its own keys, against the barrier's defaults
        barrier = _settings(studied_reference(scene, contact="barrier"))
        ref.update({key: barrier[key] for key in BARRIER_KEYS})
    else:                                       # the barrier's keys mean nothing there (scene.py)
        for key in BARRIER_KEYS:
            mine.pop(key, None)
            ref.pop(key, None)
    changed, variants = [], []
    for key in sorted(set(mine) | set(ref)):
        v, r = mine.get(key), ref.get(key)
        if v == r or (isinstance(v, float) and isinstance(r, float) and math.isclose(v, r, rel_tol=1e-9)):
            continue
        if (key, v) in STUDIED_VARIANTS:
            variants.append(STUDIED_VARIANTS[(key, v)])
        else:
            changed.append(f"{key} = {v}")
    w = scene.smoothing_nd
    lo_w, hi_w = STUDIED_SMOOTHING_ND
    if not lo_w * (1 - 1e-9) <= w <= hi_w * (1 + 1e-9):
        key = "analysis.smoothing_s" if scene.analysis.smoothing_s is not None else "analysis.smoothing"
        changed.append(f"{key}: a window of {w:.3g} tau_c, outside the studied {lo_w:.3g}-{hi_w:.3g}")
    v = scene.velocity_nd
    res = scene.lattice.resolution
    if changed:
        return "unvalidated", "outside the studied settings (" + ", ".join(changed) + ")"
    if res < RELIABLE_RESOLUTION:
        return "unvalidated", (f"lattice.resolution = {res} < {RELIABLE_RESOLUTION}: the peak count there is "
                               "shaped by the discretisation")
    if v > STUDIED_VELOCITY_ND:
        return "unvalidated", f"V/Vc = {v:.3g} above the studied range (<= {STUDIED_VELOCITY_ND})"
    if variants:
        return "indicative", "; ".join(variants)
    lo, hi = CONVERGED_VELOCITY_ND
    if v < lo:
        return "indicative", (f"V/Vc = {v:.3g} below the slowest studied impact ({lo}): one peak, but F_m "
                              "not compared with a continuum solution there")
    if v <= hi:
        return "converged", (f"{lo} <= V/Vc <= {hi} at resolution >= {RELIABLE_RESOLUTION}: F(t) within "
                             "2.1 % L2 of the continuum")
    if late_hill >= ROBUST_LATE_HILL:
        return "indicative", (f"a late hill of >= {100 * ROBUST_LATE_HILL:.0f} % of max F is seen at resolutions 12 "
                              "and 24 alike; the peak count still depends on the resolution")
    return "indicative", ("the 5 % rule's peak count and shoulder/double split depend on the resolution here, "
                          f"and the late hill is below the {100 * ROBUST_LATE_HILL:.0f} % that resolutions 12 and 24 agree on")


def settings_reliability(scene: Scene, classification: str = "single", late_hill: float = 0.0) -> tuple[str, str]:
    """(label, note) a scene's settings and speed earn at resolution 12 or more, whatever its own
    resolution: what a ladder rung below 12 contributes to its ladder's label."""
    if scene.lattice.resolution < RELIABLE_RESOLUTION:
        scene = scene.with_overrides([f"lattice.resolution={RELIABLE_RESOLUTION}"])
    return reliability(scene, classification, late_hill)


@dataclass
class Result:
    """Arrays (SI):
        t (n,) [s], force (n,) [N], dt (n,) [s]: per step (t from first contact);
        t_obs (m,) [s]; k_vertical, k_lateral (m,) [J]; energies {column: (m,) [J]}: the energy of
        each term that stores one (elastic_energy, contact_energy, gravity_energy, ...);
        z_cm (m,) [m] mass-centre height above the ground; vz_cm (m,) [m/s];
        spreading_radius (m,) [m] (outermost particle centre from the axis + h/2); min_J (m,);
        min_z (m,) [m] lowest particle centre.
    """

    scene: Scene
    params: dict
    t: np.ndarray
    force: np.ndarray
    dt: np.ndarray
    steps: np.ndarray
    t_obs: np.ndarray
    step_obs: np.ndarray
    k_vertical: np.ndarray
    k_lateral: np.ndarray
    energies: dict
    z_cm: np.ndarray
    vz_cm: np.ndarray
    spreading_radius: np.ndarray
    min_J: np.ndarray
    status: str = "completed"
    status_message: str = ""
    wall_time_s: float = float("nan")
    min_z: np.ndarray | None = None
    guard: str = ""
    trajectory: dict | None = None
    """Optional: {"step" (k,), "time" (k,) [s], "position" (k, N, 3) [m], "velocity" (k, N, 3) [m/s],
    "J" (k, N)} saved every run.save_every steps."""
    saved_to: str = ""
    """The file ``simulate(out=...)`` wrote ("" if none)."""
    save_error: str = ""
    """Why ``simulate`` could not write its ``out`` (the result then went to ``saved_to``)."""

    @property
    def until(self) -> str:
        """What the run was asked to give (UNTIL): recorded in its parameters."""
        return str(self.params.get("until", "rebound"))

    def first_peak(self) -> tuple[float, float] | None:
        """(s, F/Fc) of the first peak, found as the run's first-peak stop finds it: at the first
        look (every STOP_CHECK_STEPS steps, and at the record's end) at which it is final, on the
        record up to that look. A run stopped by ``until = "first-peak"`` and the same run taken to
        its rebound give the same figure."""
        if getattr(self, "_first_peak", "unset") != "unset":
            return self._first_peak
        t_abs = self.t        # the clock's origin cancels: the prefix is measured from its first contact
        ends = [int(i) + 1 for i in np.nonzero(self.steps % STOP_CHECK_STEPS == 0)[0]] + [len(self.t)]
        out = None
        for n in ends:
            out = first_peak_of_prefix(self.scene, t_abs[:n], self.force[:n])
            if out is not None:
                break
        self._first_peak = out
        return out

    # ---- nondimensional views --------------------------------------------------------------
    @property
    def s(self) -> np.ndarray:
        return self.t / self.scene.scales.time

    @property
    def touch_time_nd(self) -> float:
        """s at which the undeformed sphere of radius R would touch the floor (from the initial
        centre height and V): the common time origin for comparing runs whose particles touch at
        slightly different heights. 0 for files that do not record it."""
        return float(self.params.get("touch_time", 0.0)) / self.scene.scales.time

    @property
    def provenance(self) -> dict:
        """What made this result (gelparticles.provenance): version, commit, points, seed, threads."""
        return {k[len("provenance_"):]: v for k, v in self.params.items() if k.startswith("provenance_")}

    @property
    def force_nd(self) -> np.ndarray:
        return self.force / self.scene.scales.force

    def energy(self, column: str) -> np.ndarray:
        """A term's energy [J] at the observation times (zeros if no term of the run stores it)."""
        return self.energies.get(column, np.zeros_like(self.k_vertical))

    @property
    def elastic(self) -> np.ndarray:
        return self.energy("elastic_energy")

    @property
    def contact(self) -> np.ndarray:
        return self.energy("contact_energy")

    @property
    def total_energy(self) -> np.ndarray:
        return self.k_vertical + self.k_lateral + sum(self.energies.values(), np.zeros_like(self.k_vertical))

    @property
    def alpha(self) -> np.ndarray:
        """alpha(t) = mass-centre height / R."""
        return self.z_cm / self.scene.ball.radius

    def sensed_nd(self) -> tuple[np.ndarray, np.ndarray]:
        """(s, F/Fc) as the scene's force sensor reads it (``analysis.sensor_frequency``, a
        second-order system, gelparticles.analysis.sensor), on a uniform grid; the contact force
        itself where there is no sensor."""
        if self.scene.analysis.sensor_frequency > 0:
            return analysis.sensor(self.s, self.force_nd, self.scene.sensor_omega_nd, self.scene.analysis.sensor_damping)
        return self.s, self.force_nd

    def smoothed_nd(self, contact: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(s, F/Fc) smoothed by the scene's moving average on a uniform grid: of what the sensor
        reads (the contact force where there is none), or of the contact force (``contact``)."""
        s, f = (self.s, self.force_nd) if contact else self.sensed_nd()
        return analysis.smooth(s, f, self.scene.smoothing_nd)

    def peaks_nd(self) -> analysis.Peaks:
        s, f = self.smoothed_nd()
        return analysis.find_force_peaks(s, f, self.scene.analysis.prominence)

    def classification(self) -> str:
        return analysis.classify(*self.smoothed_nd(), prominence=self.scene.analysis.prominence,
                                 window=self.scene.smoothing_nd)

    def impulse(self) -> float:
        """int F dt [N s] (trapezoid over the steps: exactly the impulse the kicks applied)."""
        if len(self.t) < 2:
            return 0.0
        if not np.all(np.isfinite(self.force)):     # a run the non-finite guard stopped
            return float("nan")
        return float(np.sum(0.5 * (self.force[1:] + self.force[:-1]) * np.diff(self.t)))

    def contact_time_nd(self) -> float:
        if len(self.force) == 0 or self.force.max() <= 0:
            return float("nan")
        t0, t1 = analysis.contact_interval(self.s, self.force_nd, CONTACT_THRESHOLD * self.force_nd.max())
        return t1 - t0

    def summary(self) -> dict:
        sc = self.scene.scales
        R = self.scene.ball.radius
        V = self.scene.velocity
        peaks = self.peaks_nd()
        s_sm, f_sm = self.smoothed_nd()
        has = len(self.force) > 0 and self.force.max() > 0
        lh = analysis.late_hill(s_sm, f_sm) if has else (float("nan"), 0.0)
        i_low = int(np.argmin(self.z_cm)) if len(self.z_cm) else 0
        e = self.total_energy
        e_ref = 0.5 * sc.mass * V**2
        # the energy the run started with (kinetic + m g z above the ground): the reference of
        # energy_error; files written before it was recorded fall back to the kinetic energy
        e_start = float(self.params.get("initial_energy", float("nan")))
        if not np.isfinite(e_start) or e_start <= 0:
            e_start = e_ref
        fp = self.first_peak()
        out = {
            "status": self.status,
            "until": self.until,
            "velocity_nd": self.scene.velocity_nd,
            "first_peak_force_nd": fp[1] if fp else None,
            "first_peak_time_nd": fp[0] if fp else None,
            "peak_force_nd": float(peaks.values.max()) if peaks.count else (float(f_sm.max()) if len(f_sm) else 0.0),
            "peak_force_raw_nd": float(self.force_nd.max()) if has else 0.0,
            "n_peaks": int(peaks.count),
            "peak_times_nd": [float(x) for x in peaks.times],
            "peak_forces_nd": [float(x) for x in peaks.values],
            "classification": analysis.classify(s_sm, f_sm, prominence=self.scene.analysis.prominence, window=self.scene.smoothing_nd) if has else "none",
            "late_hill_time_nd": lh[0],
            "late_hill_prominence": lh[1],
            # the bar a late hill must clear to count as the second hill (sweep --rule late-hill)
            "late_hill_bar": float(self.scene.analysis.prominence),
            "contact_time_nd": self.contact_time_nd(),
            "deformation_time_nd": float(self.t_obs[i_low] / sc.time) if len(self.t_obs) else float("nan"),
            "restitution": float(self.vz_cm[-1] / V) if len(self.vz_cm) else float("nan"),
            "alpha_min": float(self.alpha.min()) if len(self.z_cm) else float("nan"),
            "spreading_radius_max_nd": float(self.spreading_radius.max() / R) if len(self.z_cm) else float("nan"),
            "velocity_over_wave_speed": self.params["velocity_over_wave_speed"],
            "impulse_nd": self.impulse() / (sc.mass * V),
            "energy_error": float(np.max(np.abs(e - e_start)) / e_start) if len(e) else float("nan"),
            "energy_dissipated_fraction": (float(self.energies[DISSIPATED_COLUMN][-1] / e_ref)
                                           if len(self.energies.get(DISSIPATED_COLUMN, ())) else 0.0),
            "min_J": float(self.min_J.min()) if len(self.min_J) else float("nan"),
            "max_penetration_nd": (float(max(0.0, 0.5 * self.params["lattice_spacing"] - np.min(self.min_z)) / R)
                                   if self.min_z is not None and len(self.min_z) else float("nan")),
            "particles": int(self.params["particles"]),
            "bonds": int(self.params["bonds"]),
            "steps": int(len(self.t)),
            "dt": float(self.dt.min()) if len(self.dt) else float("nan"),
            # the step the run began with (the adaptive rule's first value, which the build's
            # estimate params["dt"] only approximates)
            "dt_initial": float(self.dt[0]) if len(self.dt) else float(self.params["dt"]),
            "resolution": int(self.scene.lattice.resolution),
            "points": self.scene.lattice.points,
            "poissons_ratio": float(self.scene.poissons_ratio),
            "touch_time_nd": self.touch_time_nd,
            "wall_time_s": float(self.wall_time_s),
            "provenance": self.provenance,
        }
        if self.scene.analysis.sensor_frequency > 0 and has:
            # the contact force's own figures beside the sensor's
            s_c, f_c = self.smoothed_nd(contact=True)
            pc = analysis.find_force_peaks(s_c, f_c, self.scene.analysis.prominence)
            out["contact_force"] = {"peak_force_nd": float(pc.values.max()) if pc.count else float(f_c.max()),
                                    "n_peaks": int(pc.count), "peak_times_nd": [float(x) for x in pc.times],
                                    "peak_forces_nd": [float(x) for x in pc.values],
                                    "classification": analysis.classify(s_c, f_c, prominence=self.scene.analysis.prominence,
                                                                        window=self.scene.smoothing_nd)}
        out["warnings"] = self.warnings(out["contact_time_nd"])
        checks = self.run_checks(out) if self.status == "completed" else []
        out["checks_failed"] = checks
        out["reliability"], out["reliability_note"] = reliability(self.scene, out["classification"],
                                                                  float(lh[1]), self.status, self.stop_reason(),
                                                                  checks)
        out["settings_reliability"], out["settings_note"] = settings_reliability(self.scene, out["classification"],
                                                                                 float(lh[1]))
        out = {k: out[k] for k in SUMMARY_KEYS if k in out} | {k: v for k, v in out.items() if k not in SUMMARY_KEYS}
        if self.status != "completed":
            why = f"{self.stop_reason()}: the record is not a whole impact"
            out["absent"] = {k: why for k in WHOLE_IMPACT_KEYS if k in out}
        elif self.until == "first-peak":
            why = "the run stopped at its first peak (until = first-peak): the record is not a whole impact"
            out["absent"] = {k: why for k in WHOLE_IMPACT_KEYS if k in out}
        if fp is None and len(self.t):
            out.setdefault("absent", {})
            why = ("no first peak is final in the record" if self.status == "completed"
                   else f"{self.stop_reason()}: no first peak is final in the record")
            out["absent"].update({"first_peak_force_nd": why, "first_peak_time_nd": why})
        for k in out.get("absent", {}):
            out[k] = None
        if self.status_message:
            out["status_message"] = self.status_message
        if self.guard:
            out["guard"] = self.guard
        return out

    def stop_reason(self) -> str:
        """Why a run that is not ``completed`` has no verdict, with the time it stopped (s = t/tau_c
        from first contact); "" for a completed run."""
        if self.status == "completed":
            return ""
        s_end = float(self.s[-1]) if len(self.t) else 0.0
        what = {"stopped_by_guard": f"stopped by the {self.guard or 'a'} guard",
                "interrupted": "interrupted", "ended_in_contact": "ended in contact"}.get(self.status, self.status)
        return f"{what} at s = {s_end:.3g}"

    def run_checks(self, summary: dict) -> list[str]:
        """What a completed run fails of its own checks (one line each; [] if none): the guards
        watched it (observation rows at most GUARD_REACH_ND tau_c apart), its energy_error within
        STUDIED_ENERGY_ERROR, every reported figure finite, no warning that voids a figure (the
        smoothing window's), a classification."""
        out = []
        tau = self.scene.scales.time
        if len(self.t_obs) == 0:
            out.append("no observation rows (run.observe_every above the run's steps): no guard ran")
        elif len(self.t):
            edges = np.concatenate([[self.t[0]], self.t_obs, [self.t[-1]]])
            gap = float(np.max(np.diff(edges))) / tau
            if gap > GUARD_REACH_ND:
                out.append(f"the guards looked every {gap:.3g} tau_c (> {GUARD_REACH_ND}: lower run.observe_every)")
        e = summary.get("energy_error")
        if e is not None and np.isfinite(e) and e > STUDIED_ENERGY_ERROR:
            out.append(f"energy_error = {e:.3g} above the {STUDIED_ENERGY_ERROR} the studies ran within")
        # every float figure finite; the late hill's time is NaN where there is no late hill
        skip = {"late_hill_time_nd"} if not summary.get("late_hill_prominence") else set()
        bad = [k for k in SUMMARY_KEYS if k not in skip and isinstance(summary.get(k), float)
               and not math.isfinite(summary[k])]
        bad += [k for k in ("peak_times_nd", "peak_forces_nd")
                if any(not math.isfinite(x) for x in summary.get(k) or [])]
        if bad:
            out.append("non-finite figures: " + ", ".join(bad))
        out += [text for text, voids in self._warning_items(summary.get("contact_time_nd", float("nan"))) if voids]
        if self.until == "rebound" and summary.get("classification") in (None, "none"):
            out.append("no classification (no ground force)")
        if self.until == "first-peak" and summary.get("first_peak_force_nd") is None:
            out.append("no first peak is final in the record")
        return out

    def warnings(self, contact_time_nd: float) -> list[str]:
        """One line for each plausibility check the run fails (the CLI prints them on stderr)."""
        return [text for text, _ in self._warning_items(contact_time_nd)]

    def _warning_items(self, contact_time_nd: float) -> list[tuple[str, bool]]:
        """(warning, whether it voids a figure of the summary)."""
        out = []
        w = self.scene.smoothing_nd
        # the whole contact's time (a run stopped at its first peak has none to compare with)
        if self.status == "completed" and self.until == "rebound" and np.isfinite(contact_time_nd) \
                and w > 0.5 * contact_time_nd:
            key = "analysis.smoothing_s" if self.scene.analysis.smoothing_s else "analysis.smoothing"
            out.append((f"{key}: the window ({w:.3g} tau_c) is longer than half the contact time "
                        f"({contact_time_nd:.3g} tau_c); the smoothed F(t) cannot show its peaks", True))
        R = self.scene.ball.radius
        if not RADIUS_RANGE_M[0] <= R <= RADIUS_RANGE_M[1]:
            out.append((f"ball.radius = {R:g} m is outside {RADIUS_RANGE_M[0] * 1e3:g} mm-{RADIUS_RANGE_M[1]:g} m "
                        "(the radius is in metres)", False))
        if self.status == "ended_in_contact":
            run = self.scene.run
            fix = ("lengthen run.duration or leave it unset" if run.duration else
                   f"raise run.max_duration_nd (now {run.max_duration_nd:g} tau_c)")
            out.append((f"the run ended while the ball was still on the ground (status ended_in_contact): {fix}",
                        False))
        return out

    # ---- files ------------------------------------------------------------------------------
    def save(self, path) -> Path:
        w = ResultWriter(path, self.params, self.scene.source_text, json.dumps(self.scene.to_dict()))
        write_into(w, self)
        final = w.close(self.status, self.status_message)
        if self.trajectory is not None and len(self.trajectory["time"]):
            write_xdmf(final)
        return final

    @classmethod
    def load(cls, path) -> "Result":
        rf = read_result(path)
        scene = Scene.from_dict(json.loads(rf.scene_json)) if rf.scene_json else Scene.from_toml_text(rf.scene_text)
        scene.source_text = rf.scene_text
        o = rf.observables
        g = lambda k: o[k]["value"] if k in o else np.zeros(0)  # noqa: E731
        return cls(scene=scene, params=rf.parameters, t=o["ground_force"]["time"], force=g("ground_force"),
                   dt=g("time_step"), steps=o["ground_force"]["step"], t_obs=o["alpha"]["time"],
                   step_obs=o["alpha"]["step"], k_vertical=g("kinetic_energy_vertical"),
                   k_lateral=g("kinetic_energy_lateral"),
                   energies={n: g(n) for n in str(rf.parameters.get("energy_columns", "")).split(",") if n},
                   z_cm=g("center_of_mass_height"), vz_cm=g("center_of_mass_velocity"),
                   spreading_radius=g("spreading_radius"), min_J=g("min_J"), min_z=g("min_height"),
                   status=rf.status, status_message=rf.status_message, guard=rf.summary.get("guard", ""),
                   wall_time_s=float(rf.summary.get("wall_time_s", float("nan"))), trajectory=rf.trajectory)

    def plot(self, path=None, ax=None, units: str = "nd"):
        """F(t) with the Hertz and affine predictions; units "nd" (t/tau_c, F/Fc) or "si" (ms, N)."""
        return plot_result(self, path, ax, units)


def write_into(w, res: Result):
    """Write the observables of ``res`` into an open ResultWriter."""
    w.write_series("ground_force", res.steps, res.t, res.force, "N")
    w.write_series("time_step", res.steps, res.t, res.dt, "s")
    so, to = res.step_obs, res.t_obs
    series = [("kinetic_energy_vertical", res.k_vertical, "J"), ("kinetic_energy_lateral", res.k_lateral, "J")]
    series += [(name, val, "J") for name, val in res.energies.items()]
    series += [("total_energy", res.total_energy, "J"), ("alpha", res.alpha, "1"),
               ("center_of_mass_height", res.z_cm, "m"), ("center_of_mass_velocity", res.vz_cm, "m/s"),
               ("spreading_radius", res.spreading_radius, "m"), ("min_J", res.min_J, "1")]
    if res.min_z is not None:
        series.append(("min_height", res.min_z, "m"))
    for name, val, unit in series:
        w.write_series(name, so, to, val, unit)
    tr = res.trajectory
    if tr is not None and len(tr["time"]):
        g = w.file.require_group("particles/ball")
        box = g.create_group("box")
        box.attrs["dimension"] = 3
        box.attrs["boundary"] = np.array([b"none", b"none", b"none"])
        for name, key, unit in (("position", "position", "m"), ("velocity", "velocity", "m/s"), ("J", "J", "1")):
            w.write_series(name, tr["step"], tr["time"], tr[key], unit, group="particles/ball")
    s = res.summary()
    w.set_summary(s)
