"""Markdown tables of the recorded studies (docs/data/*.json) for README.md.

Usage: python studies/tables.py > docs/tables.md
"""
import json
import math
import os

from gelparticles.paper import EXPERIMENT_CROSSOVER_ND, EXPERIMENT_SECOND_PEAK_ND

D = "docs/data"


def load(name):
    p = os.path.join(D, name)
    if not os.path.exists(p) or os.path.getsize(p) == 0:
        return None
    with open(p) as fh:
        return json.load(fh)


def f(x, fmt="{:.3g}"):
    return "—" if x is None else fmt.format(x)


def convergence(name):
    d = load(name)
    if not d:
        return
    print(f"\n**V/Vc = {d['velocity_nd']:g}** (scene `{d['scene']}`, reference: {d['reference']['method']} "
          f"resolution {d['reference']['resolution']}; observed order of the peak-force error "
          f"{f(d['observed_order'], '{:.2f}')})\n")
    print("| material | horizon | resolution | particles | steps | wall time [s] | F_m/Fc | t_c/tau_c | peaks | err F_m | err t_c | err L2(F) | err L2(raw F) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        print(f"| {r['material']} | {r['horizon']:g} | {r['resolution']} | {r['particles']} | {r['steps']} | "
              f"{r['wall_time_s']:.3g} | {r['peak_force_nd']:.4g} | {r['contact_time_nd']:.4g} | {r['n_peaks']} | "
              f"{r['peak_force_error']:.2e} | {r['contact_time_error']:.2e} | {r['force_l2_error']:.2e} | "
              f"{f(r.get('raw_force_l2_error'), '{:.2e}')} |")
    for m in d["reduced_models"]:
        print(f"| {m['model']} model | | | | | {m['wall_time_s']:.2g} | | | | {m['peak_force_error']:.2e} | "
              f"{m['contact_time_error']:.2e} | {m['force_l2_error']:.2e} | |")


def nu_study():
    d = load("nu_study_res10.json")
    if not d:
        return
    print("\n| nu | V/Vc | V/c_d | F_m/Fc | peaks (smoothed) | t_c/tau_c | min J | steps | wall [s] | status |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in d:
        print(f"| {r['nu']} | {r['velocity_nd']} | {r['velocity_over_wave_speed']:.3f} | {r['peak_force_nd']:.4g} | "
              f"{', '.join(f'{x:.3g}' for x in r['peak_forces_nd'])} | {r['contact_time_nd']:.3g} | {r['min_J']:.3f} | "
              f"{r['steps']} | {r['wall_time_s']:.3g} | {r['status']} |")


def stability():
    d = load("stability.json")
    if not d:
        return
    print("\n| nu | E [Pa] | V/Vc | V/c_d | res | safety | adaptive | ground | status | energy error | penetration/R | min J | steps | message |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        ground = "constraint" if r.get("contact") == "constraint" else r["ground_stiffness"]
        print(f"| {r['nu']} | {r['youngs_modulus']:.0e} | {r['velocity_nd']} | {f(r['velocity_over_wave_speed'])} | "
              f"{r['resolution']} | {r['safety']} | {r['adaptive']} | {ground} | {r['status']} | "
              f"{f(r['energy_error'], '{:.2e}')} | {f(r['max_penetration_nd'], '{:.2e}')} | {f(r['min_J'], '{:.3f}')} | "
              f"{r['steps']} | {r['message'][:60]} |")


#: the recorded stability matrices: (file, what it is, the command beside it)
STABILITY_MATRICES = (
    ("stability.json", "default (constraint, global bound), resolution 3", "gelparticles stability"),
    ("stability_barrier.json", "barrier, resolution 3", "gelparticles stability --contact barrier"),
    ("stability_measured.json", "constraint, measured bound, resolution 3", "gelparticles stability --step-bound measured"),
    ("stability_res6.json", "default, resolution 6", "gelparticles stability --resolution 6"),
    ("stability_barrier_res6.json", "barrier, resolution 6", "gelparticles stability --resolution 6 --contact barrier"),
    ("stability_res6_measured.json", "constraint, measured bound, resolution 6",
     "gelparticles stability --resolution 6 --step-bound measured"),
)


def _case(r):
    return (r["nu"], r["youngs_modulus"], r["velocity_nd"], r["safety"], r["adaptive"],
            "auto" if r.get("contact") == "constraint" else r["ground_stiffness"])


def stability_compare():
    """Every recorded matrix: how many cases ran, and each case's status side by side."""
    mats = [(name, what, cmd, load(name)) for name, what, cmd in STABILITY_MATRICES]
    mats = [m for m in mats if m[3]]
    if not mats:
        return
    print("| matrix | command | `ok` |")
    print("|---|---|---|")
    for name, what, cmd, d in mats:
        ok = sum(r["status"] == "ok" for r in d["rows"])
        print(f"| {what} ({name}) | `{cmd} --workers 1 --json` | {ok} of {len(d['rows'])} |")
    cases = []
    for *_, d in mats:
        for r in d["rows"]:
            if _case(r) not in cases:
                cases.append(_case(r))
    print()
    print("| nu | E [Pa] | V/Vc | safety | adaptive | ground [E] | " + " | ".join(w for _, w, _, _ in mats) + " |")
    print("|---|---|---|---|---|---|" + "---|" * len(mats))
    for c in cases:
        cells = []
        for *_, d in mats:
            r = next((r for r in d["rows"] if _case(r) == c), None)
            cells.append("—" if r is None else (f"ok {r['energy_error']:.1e}" if r["status"] == "ok" else r["status"]))
        print(f"| {c[0]} | {c[1]:.0e} | {c[2]} | {c[3]} | {c[4]} | {c[5]} | " + " | ".join(cells) + " |")


def bench():
    d = load("bench.json")
    if not d:
        return
    print("\n| particles | bonds | force: particle-steps/s | force: bond-visits/s | step: particle-steps/s | step time [ms] | peak memory [MB] |")
    print("|---|---|---|---|---|---|---|")
    for c in d["cases"]:
        print(f"| {c['particles']} | {c['bonds']} | {c['force_particle_steps_per_s']:.3g} | {c['force_bond_visits_per_s']:.3g} | "
              f"{c['step_particle_steps_per_s']:.3g} | {1e3 * c['step_time_min_s']:.3g} | {c['peak_memory_mb']:.0f} |")
    lm = d.get("lammps")
    if lm and "cases" in lm:
        print("\n| atoms | LAMMPS peri/lps particle-steps/s | gelparticles step particle-steps/s | ratio gelparticles/LAMMPS |")
        print("|---|---|---|---|")
        for c in lm["cases"]:
            if "error" in c:
                print(f"| res {c['resolution']} | error: {c['error']} | | |")
                continue
            print(f"| {c['particles']} | {c['step_particle_steps_per_s']:.3g} | {c['gelparticles_step_particle_steps_per_s']:.3g} | "
                  f"{c['speed_ratio_gelparticles_over_lammps']:.3g} |")
    elif lm:
        print(f"\nLAMMPS: {lm}")


def tta():
    """What an answer with its bar costs (bench --time-to-answer): the wall time and the bar's width
    (the values themselves are the studies' on the other pages: one value per quantity)."""
    d = load("time_to_answer.json")
    if not d or "ladder" not in d:
        return
    rungs = ", ".join(str(r) for r in d["ladder"])
    print("| | wall [s] | width of the answer's bar |")
    print("|---|---|---|")
    if d.get("error_bar_wall_s") is not None:
        print(f"| (a) `run --error-bar`, V/Vc = 1.5, resolutions {rungs} | {d['error_bar_wall_s']:.0f} | "
              f"F_m +- {d['peak_force_uncertainty_nd']:.2f} Fc ({100 * d['peak_force_uncertainty_fraction']:.1f} %, "
              f"{d['peak_force_trend']}) |")
    u = d["critical_velocity_uncertainty_nd"]
    print(f"| (b) `sweep --find-critical --error-bar` ({d.get('critical_velocity_rule', '')}), resolutions {rungs}, "
          f"{d['critical_velocity_runs']} runs | {d['critical_velocity_wall_s']:.0f} | "
          + (f"V*/Vc +- {u:.3f}" if u is not None else f"not bracketed at resolution {d['critical_velocity_open_at']}")
          + " |")


#: recorded files whose wall time was taken with other work sharing the cores: their times are not
#: shown as a cost (the answer itself is unaffected)
SHARED_CORES = {"critical_ladder_late_hill_replicas2_l16-20-24.json"}
#: the timed answers recorded after time_to_answer.json: (file, what it is)
TIMED_ANSWERS = [("first_peak_answer_v1.5.json", "first peak"), ("first_peak_answer_v1.5_l20-24-27.json", "first peak"),
                 ("critical_ladder_late_hill_l16-20-24.json", "V*"),
                 ("critical_ladder_late_hill_l16-20-24_b0.015.json", "V*"),
                 ("critical_ladder_late_hill_l20-24-27.json", "V*")]


def _by_rung(name: str, d: dict) -> str:
    """A V* ladder's rungs in words: the late-hill crossings where the re-fit read them
    (ladders_refit.json), else the brackets' centres as recorded."""
    rf = {r["file"]: r for r in (load("ladders_refit.json") or {}).get("critical_velocity", [])}.get(name, {})
    if rf.get("rung_value") == "crossing":
        return "crossings: " + "; ".join(
            f"{v:.3f} at {r}" + (" (seeds: " + ", ".join(f"{x:.3f}" for x in xs) + ")" if len(xs) > 1 else "")
            for r, v, xs in zip(rf["ladder"], rf["crossings"], rf["crossing_values"]))
    return "; ".join(f"{b['critical_velocity_nd']:.3f} at {r}" if b.get("critical_velocity_nd") is not None
                     else f"none at {r}" for r, b in d["by_resolution"].items())


def crossing_study():
    """Each rung's V* from the late hill's depth (studies/crossing_study.py)."""
    d = load("crossing_study.json")
    if not d:
        return
    w = f"{d['window_nd']:g}"
    print("The same lattice bisected twice (brackets 0.04 and 0.015, seed 0):\n")
    print("| resolution | bracket centres | change | crossings | change | the crossings' standard deviations |")
    print("|---|---|---|---|---|---|")
    for t in d["twice"]:
        print(f"| {t['resolution']} | {t['bracket_centres_nd'][0]:.4f} / {t['bracket_centres_nd'][1]:.4f} | "
              f"{t['bracket_centre_change_nd']:+.4f} | {t['crossings_nd'][0]:.4f} / {t['crossings_nd'][1]:.4f} | "
              f"{t['crossing_change_nd']:+.4f} | {t['crossing_pooled_sd_nd'][0]:.4f} / {t['crossing_pooled_sd_nd'][1]:.4f} |")
    if d.get("same_lattice"):
        print("\nEvery distinct bisection of the same lattice (seed 0) at a resolution, from whatever starts its ladder "
              "gave it (the same speeds are the same runs, counted once):\n")
        print("| resolution | bisections | crossings | their range | bracket centres' range | largest standard deviation |")
        print("|---|---|---|---|---|---|")
        for t in d["same_lattice"]:
            print(f"| {t['resolution']} | {len(t['bisections'])} | "
                  + " / ".join(f"{b['crossing_nd']:.4f}" for b in t["bisections"])
                  + f" | {t['crossing_range_nd']:.4f} | {t['bracket_centre_range_nd']:.4f} | {t['largest_sd_nd']:.4f} |")
    print("\nEvery rung of every recorded late-hill ladder, the crossing at each window (V/Vc beyond the bracket; "
          f"the package's is {w}), the runs it is fitted to in brackets:\n")
    ws = d["windows_nd"]
    print("| ladder | resolution | seed | bracket | " + " | ".join(f"crossing, window {x:g}" for x in ws)
          + " | standard deviation (pooled) | depth's slope per V/Vc | depth's residual sd |")
    print("|---|---|---|---|" + "---|" * len(ws) + "---|---|---|")
    for lad in d["ladders"]:
        for r in lad["rungs"]:
            cells = [f"{r['crossing_nd'][f'{x:g}']:.4f} ({r['crossing_runs'][f'{x:g}']})"
                     if r["crossing_nd"][f"{x:g}"] is not None else "—" for x in ws]
            print(f"| {lad['file']} | {r['resolution']} | {'—' if r['seed'] is None else r['seed']} | "
                  f"{r['bracket_nd'][0]:.4f}-{r['bracket_nd'][1]:.4f} | " + " | ".join(cells)
                  + f" | {f(r['crossing_pooled_sd_nd'], '{:.4f}')} | {f(r['slope_per_v'], '{:.2f}')} | "
                  f"{f(r.get('depth_residual_sd'), '{:.4f}')} |")


def answers():
    """Answers with their bars and what they cost (studies/first_peak_answer.py, studies/timed_json.py),
    two workers on two otherwise idle cores, every run afresh."""
    print("| answer | ladder | wall [s] | value +- U | U | holds | file |")
    print("|---|---|---|---|---|---|---|")
    for name, what in TIMED_ANSWERS:
        d = load(name)
        if not d:
            continue
        if what == "first peak":
            ref = d["reference"]
            holds = (f"the resolution-{ref['resolution']} run's {ref['first_peak_force_nd']:.3f} Fc: "
                     + ("yes" if d["holds_reference"] else "**no**"))
            rungs = ", ".join(str(r) for r in d["ladder"]) + f" (x {d['replicas']} seeds)"
            print(f"| `run --error-bar --until first-peak`, V/Vc = {d['velocity_nd']:g} | {rungs} | {d['wall_s']:.0f} | "
                  f"{d['first_peak_force_nd']:.3f} +- {d['uncertainty']:.3f} Fc ({d['fit']}, {d['trend']}) | "
                  f"{100 * d['uncertainty_fraction']:.1f} % | {holds} | {name} |")
        else:
            v, u = d.get("critical_velocity_nd"), d.get("critical_velocity_uncertainty_nd")
            rf = {r["file"]: r for r in (load("ladders_refit.json") or {}).get("critical_velocity", [])}.get(name, {})
            if rf.get("value") is not None:     # the recorded rungs with the current estimator
                v, u = rf["value"], rf["uncertainty"]
            by = _by_rung(name, d)
            trend = rf.get("trend") or d["trend"]
            answer = f"{v:.3f} +- {u:.3f} ({trend}; {by}) | {u:.3f}" if v is not None else \
                f"not bracketed at resolution {d.get('open_at')} ({by}) | —"
            cmd = d.get("command", "").split()
            extra = f" --bracket {cmd[cmd.index('--bracket') + 1]}" if "--bracket" in cmd else ""
            print(f"| `sweep --find-critical --error-bar --rule late-hill{extra}` ({len(d.get('runs', []))} runs) | "
                  f"{', '.join(str(r) for r in d['resolutions'])}"
                  + (f" (x {d['replicas']} seeds)" if d.get("replicas", 1) > 1 else "")
                  + f" | {d['wall_s']:.0f} | {answer} | — | {name} |")


def contact():
    d = load("contact_study.json")
    if not d:
        return
    print("\n| resolution | contact | stiffness [E] | L2 to resolution 16 | ripple rms | ripple period [tau_c] | [h/Vc] | peaks | F_m/Fc | energy change | restitution | steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in d:
        k = "—" if r["contact"] == "constraint" else f"{r['ground_stiffness']:.4g}"
        print(f"| {r['resolution']} | {r['contact']} | {k} | {r['l2_to_reference']:.3f} | {r['ripple_rms_rel']:.3f} | "
              f"{r['period_tau_c']:.3f} | {r['period_h_over_Vc']:.1f} | {r['peaks']} | {r['f_max_nd']:.3f} | "
              f"{r['energy_change']:.1e} | {r['restitution']:.3f} | {r['steps']} | {r['wall_s']:.3g} |")


def critical(name="critical_res12.json"):
    d = load(name)
    if not d:
        return
    print(f"\n`{name}`: critical V*/Vc (simulation): {f(d['critical_velocity_nd'], '{:.3f}')} +- "
          f"{f(d['critical_velocity_uncertainty_nd'], '{:.3f}')}; first shoulder: {f(d['shoulder_velocity_nd'], '{:.3f}')}; "
          f"affine: {d['affine_critical_velocity_nd']:.3f}; experiment: shoulder "
          f"{EXPERIMENT_CROSSOVER_ND[0]}-{EXPERIMENT_CROSSOVER_ND[1]}, second peak {EXPERIMENT_SECOND_PEAK_ND}\n")
    print("| V/Vc | class | peaks | smoothed peak forces F/Fc | peak times t/tau_c | wall [s] |")
    print("|---|---|---|---|---|---|")
    for r in d["runs"]:
        print(f"| {r['velocity_nd']:.4g} | {r['classification']} | {r['n_peaks']} | "
              f"{', '.join(f'{x:.3g}' for x in r['peak_forces_nd'])} | {', '.join(f'{x:.3g}' for x in r['peak_times_nd'])} | "
              f"{r['wall_time_s']:.3g} |")


def orientation():
    rows = (load("orientation_v0.15.json") or []) + (load("orientation_v0.8.json") or [])
    if not rows:
        return
    print("\n| V/Vc | resolution | lattice.rotation [deg] | ripple rms | peaks (5 % bar) | F_m/Fc | steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        rot = r["variant"].split("lattice.rotation=")[1] if "lattice.rotation=" in r["variant"] else "[0, 0, 0]"
        print(f"| {r['velocity_nd']:g} | {r['resolution']} | {rot} | {r['ripple_rms_rel']:.3f} | {r['peaks']} | "
              f"{r['f_max_nd']:.3f} | {r['steps']} | {r['wall_s']:.3g} |")


def late_hill():
    d = load("late_hill.json")
    if not d:
        return
    seen, rows = set(), []
    for r in d:
        k = (r["resolution"], r["damping"], round(r["velocity_nd"], 4))
        if k not in seen:
            seen.add(k)
            rows.append(r)
    print("\n| resolution | ground damping | V/Vc | late hill (fraction of max F) | at s = t/tau_c |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['resolution']} | {r['damping']:g} | {r['velocity_nd']:.3g} | {r['late_hill_prominence']:.3f} | "
              f"{f(r['late_hill_time_nd'], '{:.2f}')} |")


def figures():
    d = load("figures.json")
    if not d:
        return
    ov = ", ".join(f"`{o}`" for o in d.get("overrides", [])) or "none"
    print(f"\nFig. 3 sweep (A10B4, resolution {d['resolution']}, smoothing 0.33 tau_c; overrides: {ov}):\n")
    print("| V/Vc | F_m/Fc simulation (first peak) | largest peak | peaks | class | Hertz (Eq. 1 at Eq. 3) | affine | wall [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for r in d["sweep"]:
        print(f"| {r['velocity_nd']:.3g} | {f(r['sim_first_peak_nd'], '{:.4g}')} | {r['sim_peak_force_nd']:.4g} | "
              f"{r['sim_n_peaks']} | {r['classification']} | {r['hertz_peak_force_nd']:.4g} | "
              f"{r['affine_peak_force_nd']:.4g} | {r['wall_time_s']:.3g} |")


def asymmetry():
    d = load("asymmetry_res12.json")
    if not d:
        return
    print("\n| scene | V/Vc | ground / damping | peaks (5 % bar) | peak forces F/Fc | peak times t/tau_c | last/first | late hill (at s) | restitution | t_c/tau_c |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in d:
        print(f"| {r['scene']} | {r['velocity_nd']:.3g} | {r['case']} | {r['n_peaks']} | "
              f"{', '.join(f'{x:.3g}' for x in r['peak_forces_nd'])} | {', '.join(f'{x:.3g}' for x in r['peak_times_nd'])} | "
              f"{f(r['second_over_first'])} | {f(r.get('late_hill_prominence'), '{:.3f}')} ({f(r.get('late_hill_time_nd'), '{:.2f}')}) | "
              f"{r['restitution']:.3f} | {r['contact_time_nd']:.3g} |")


def continuum():
    d = load("continuum_study.json")
    if not d:
        return
    print("| V/Vc | run | nu | L2 to FE (finest) | L2 to particle res 24 | F_m/Fc | at s | peaks (5 % bar) | class | steps | wall [s] | energy error |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for blk in d["velocities"]:
        v = blk["velocity_nd"]
        for r in blk["rows"]:
            tag = f"FE {r['cells']} cells" if r["kind"] == "fe" else f"particles, res {r['resolution']}"
            nu = f(r.get("poissons_ratio"), "{:.5g}") if r["kind"] != "fe" else "0.499"
            print(f"| {v:.3g} | {tag} | {nu} | {f(r['l2_to_fe'], '{:.3f}')} | {f(r['l2_to_finest_particle'], '{:.3f}')} | "
                  f"{r['f_max_nd']:.3f} | {r['t_max_nd']:.2f} | {r['n_peaks']} | {r['classification']} | {r['steps']} | "
                  f"{r['wall_s']:.3g} | {f(r['energy_error'], '{:.1e}')} |")
        if blk.get("fe_failed_cells"):
            print(f"| {v:.3g} | FE {', '.join(map(str, blk['fe_failed_cells']))} cells | — | mesh tangled in the pancake (no reference) | | | | | | | | |")
    print("\n| V/Vc | set (resolution 12) | runs | worst L2 to the mean | median | peaks (5 % bar) |")
    print("|---|---|---|---|---|---|")
    for blk in d["velocities"]:
        for name, st in blk["sets"].items():
            print(f"| {blk['velocity_nd']:.3g} | {name} | {st['count']} | {st['worst_l2_to_mean']:.3f} | "
                  f"{st['median_l2_to_mean']:.3f} | {', '.join(map(str, st['n_peaks']))} |")


def contact_layer():
    """Barrier against constraint ground by resolution, scored against the FE reference."""
    blocks = [(name, load(f"contact_layer_{name}.json")) for name in ("barrier", "constraint")]
    if not all(d for _, d in blocks):
        return
    print("| ground.contact | run | L2 to FE (finest) | best time shift [tau_c] | L2 after it | L2 to res 24 (same contact) | "
          "F_m/Fc | peaks (5 % bar) | restitution | energy error | steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, d in blocks:
        for r in d["velocities"][0]["rows"]:
            tag = f"FE {r['cells']} cells" if r["kind"] == "fe" else f"particles, res {r['resolution']}"
            if r["kind"] == "fe" and name != "barrier":
                continue
            shift = f(r.get("time_shift_to_fe_nd"), "{:+.3f}")
            cont = "—" if r["kind"] == "fe" else name
            print(f"| {cont} | {tag} | {f(r['l2_to_fe'], '{:.3f}')} | {shift} | {f(r.get('l2_to_fe_shifted'), '{:.3f}')} | "
                  f"{'—' if r['kind'] == 'fe' else f(r['l2_to_finest_particle'], '{:.3f}')} | {r['f_max_nd']:.3f} | "
                  f"{r['n_peaks']} | {f(r['restitution'], '{:.3f}')} | {f(r['energy_error'], '{:.1e}')} | {r['steps']} | "
                  f"{r['wall_s']:.3g} |")


def variants():
    """Discretisation variants at one resolution against the FE reference and the finest particle run
    (V/Vc = 0.8, then the subset run at 0.26)."""
    for k, name in enumerate(("variants_v0.8.json", "variants_v0.26.json")):
        d = load(name)
        if d:
            if k:
                print()
            print(f"V/Vc = {d['velocity_nd']:g} (`docs/data/{name}`):")
            print()
            variants_table(d)


def variants_table(d):
    w = d["windows_nd"]
    heads = " | ".join(f"s {a:g}-{b:g}" if b < 90 and a > -1 else (f"s < {b:g}" if a <= -1 else f"s > {a:g}") for a, b in w)
    print(f"| variant (resolution {d['resolution']}) | change | L2 to FE {d['fe_cells']} cells | {heads} | mean error 1 < s < 3 [Fc] | "
          f"best shift [tau_c] | L2 after it | L2 to res {d['reference_resolution']} | impulse lead by s = 1 | peaks | restitution | "
          "energy error | energy the ground took | steps |")
    print("|---|---|---|" + "---|" * len(w) + "---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        if "error" in r:
            print(f"| {r['variant']} | {r['change']} | failed: {' '.join(r['error'])} |" + " |" * (len(w) + 11))
            continue
        print(f"| {r['variant']} | {r['change']} | {r['l2_to_fe']:.3f} | " + " | ".join(f"{x:.3f}" for x in r["l2_to_fe_windows"]) +
              f" | {r['mean_error_1_3']:+.3f} | {f(r['time_shift_to_fe_nd'], '{:+.3f}')} | {f(r['l2_to_fe_shifted'], '{:.3f}')} | "
              f"{r['l2_to_ref']:.3f} | {f(r.get('impulse_lead'), '{:+.3f}')} | {f(r['n_peaks'], '{}')} | {r['restitution']:.3f} | {f(r['energy_error'], '{:.1e}')} | {f(r.get('energy_dissipated_fraction'), '{:.1e}')} | "
              f"{r['steps']} |")


def peaks():
    """The 5 % rule's verdict, the rule-free late-hill depth, F_m and the ground's loss on the default
    ground at resolutions 12, 16 and 24 (every recorded run of the default at those resolutions)."""
    cols = {12: ["peaks_res12_sweep.json", "critical_res12.json"], 16: ["critical_res16.json"],
            24: ["peaks_res24_sweep.json", "peaks_constraint_res24_sweep.json"]}
    by = {}
    for res, names in cols.items():
        for n in names:
            for r in (load(n) or {}).get("runs", []):
                by.setdefault(res, {}).setdefault(round(r["velocity_nd"], 4), r)
    if not by:
        return

    def cells(r):
        if r is None:
            return "— | — | —"
        return (f"{r['n_peaks']} ({r['classification']}) | {r['late_hill_prominence']:.3f} | "
                f"{r['peak_force_nd']:.3g}, " + (f"{100 * r['energy_dissipated_fraction']:.1f} %"
                                                 if r.get("energy_dissipated_fraction") is not None else "—"))
    res = sorted(by)
    print("| V/Vc | " + " | ".join(f"res {x}: peaks (class) | late hill | F_m/Fc, energy taken" for x in res) + " |")
    print("|---|" + "---|---|---|" * len(res))
    for v in sorted(set().union(*[set(by[x]) for x in res])):
        print(f"| {v:.4g} | " + " | ".join(cells(by[x].get(v)) for x in res) + " |")


def callgrind():
    """Instructions per kernel launch (studies/callgrind_kernels.py)."""
    d = load("callgrind_kernels.json")
    if not d:
        return
    r0 = d["rows"][0]
    print(f"Resolution {d['resolution']} ({r0['particles']} particles, {r0['bonds']} bonds), {d['launches']} launches a kernel; "
          f"two baselines of the same process differ by {d['baseline_repeat_difference']:.3g} instructions "
          f"({d['baseline_repeat_difference'] / d['launches']:.3g} a launch).")
    print()
    print("| bond loop | kernel | instructions per launch | per particle | per bond (unordered pair) |")
    print("|---|---|---|---|---|")
    for r in d["rows"]:
        print(f"| {r['bond_loop']} | {r['kernel']} | {r['instructions_per_launch']:.3g} | {r['instructions_per_particle']:.4g} | "
              f"{r['instructions_per_bond']:.4g} |")
    step = next((r for r in d["rows"] if r["kernel"] == "whole step"), None)
    if step and step.get("force_share"):
        print()
        print(f"A whole step (`--step`: every term, the stiffening every 4 steps, the step control and the Python "
              f"launches; the observables, which the run loop samples, are not in it) takes {step['instructions_per_launch']:.3g} instructions; the force kernels are "
              f"{100 * step['force_share']:.0f} % of them.")


def fe_first_peak():
    """The linear FE at the first peak in the pancake (studies/fe_first_peak.py)."""
    d = load("fe_first_peak.json")
    if not d:
        return
    print("| V/Vc | cells | step (safety) | penalty [E/h] | F_m/Fc | at s | s_inverted | min nodal J | energy error | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        ok = r["energy_error"] == r["energy_error"] and r["first_peak_force_nd"] < 1e3
        fm = f"{r['first_peak_force_nd']:.4g}" if ok else "— (non-finite)"
        at = f"{r['first_peak_time_nd']:.2f}" if ok else ""
        mj = f"{r['min_J_node']:.2f}" if r["min_J_node"] > 0 else "< 0"
        ee = f"{r['energy_error']:.1e}" if ok and r["energy_error"] < 1e3 else "—"
        print(f"| {r['velocity_ratio']:g} | {r['cells']} | {r['safety']:g} | {r['penalty']:g} | {fm} | {at} | "
              f"{f(r['s_inverted'], '{:.2f}')} | {mj} | {ee} | {r['wall_s']:.0f} |")


def pancake_round():
    """The contact candidates against the continuum at the first peak (studies/pancake_round.py)."""
    d = load("pancake_round.json")
    if not d:
        return
    fe = d.get("fe_reference_v0.8")
    if fe:
        fp = [r for r in (load("fe_first_peak.json") or {}).get("rows", []) if r["velocity_ratio"] == 1.0]
        f10 = max(fp, key=lambda r: r["cells"]) if fp else None
        inv = (f", an element inverted at s = {fe['s_inverted']:.3g} before it" if not fe.get("first_peak_valid", True)
               else "")
        print(f"FE reference at V/Vc = 0.8: {fe['cells']} cells, first peak {fe['first_peak_force_nd']:.4g} Fc{inv}, "
              f"energy error {fe['energy_error']:.1e}"
              + (f"; at 1.0: {f10['first_peak_force_nd']:.4g} Fc, {f10['cells']} cells"
                 + (f", an element inverted at s = {f10['s_inverted']:.3g} before it"
                    if not f10.get("first_peak_before_inversion", True) else "")
                 + " (`docs/data/fe_first_peak.json`)" if f10 else "") + ".\n")
    print("| V/Vc | ground | resolution | F_m/Fc | F_m error | L2 to FE | ripple rms | peaks | energy error | energy taken | impulse - (1 + e) | steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        print(f"| {r['velocity_nd']:g} | {r['ground']} | {r['resolution']} | {r['first_peak_force_nd']:.4g} | "
              f"{f(r.get('first_peak_error'), '{:+.1%}')} | {f(r.get('l2_to_fe'), '{:.3f}')} | "
              f"{f(r.get('ripple_rms'), '{:.3f}')} | {r['n_peaks']} | {r['energy_error']:.1e} | "
              f"{r['energy_dissipated_fraction']:.3f} | {r['impulse_nd'] - 1 - r['restitution']:+.1e} | {r['steps']} | "
              f"{r['wall_s']:.3g} |")


def ladder_study():
    """run --error-bar at several speeds, against the continuum where it exists (studies/ladder_study.py)."""
    d = load("ladder_study.json")
    if not d:
        return
    refit = {(r["velocity_nd"], tuple(r["ladder"])): r for r in (load("ladders_refit.json") or {}).get("peak_force", [])}
    print("| V/Vc | ladder | F_m by resolution [Fc] | F_m +- U [Fc] (fit) | U / F_m | recorded U / F_m | trend (free order) | extrapolated | continuum | holds it | finest error | peaks | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        if "error" in r:
            print(f"| {r['velocity_nd']:g} | {', '.join(map(str, r['ladder']))} | error: {r['error'][:80]} |" + " |" * 10)
            continue
        vals = " / ".join(f"{v:.3f}" for _, v in sorted(r["values_by_resolution"].items(), key=lambda kv: int(kv[0])))
        b = refit.get((r["velocity_nd"], tuple(r["ladder"])))
        if b is None:
            continue
        order = f" ({b['observed_order']:.2g})" if b["observed_order"] is not None else ""
        ref = r.get("reference_nd")
        print(f"| {r['velocity_nd']:g} | {', '.join(map(str, r['ladder']))} | {vals} | {b['value']:.3f} +- "
              f"{b['uncertainty']:.3f} ({b['fit']}) | {100 * b['uncertainty_fraction']:.1f} % | "
              f"{100 * r['uncertainty_fraction']:.1f} % | {b['trend']}{order} | "
              f"{b['extrapolated']:.3f} | {f(ref, '{:.3f}')}"
              + (f" (caveat: {b['reference_caveat']})" if b.get("reference_caveat") else "")
              + f" | {('yes' if b['holds_reference'] else '**no**') if b.get('holds_reference') is not None else '—'} | "
              f"{f(b.get('finest_error'), '{:+.1%}')} | "
              + ", ".join(f"{n}" for _, n in sorted(r["n_peaks_by_resolution"].items(), key=lambda kv: int(kv[0])))
              + f" | {r['wall_s']:.0f} |")


def ladder_choice():
    """Every candidate ladder fitted on the ladder study's rungs (studies/ladder_choice.py)."""
    d = load("ladder_choice.json")
    if not d:
        return
    print("| ladder | U / F_m at V/Vc " + " / ".join(f"{r['velocity_nd']:g}" for r in d["candidates"][0]["rows"])
          + " | median | largest | holds every continuum | CPU [s] | wall on 2 cores [s] |")
    print("|---|---|---|---|---|---|---|")
    for c in d["candidates"]:
        print(f"| {', '.join(map(str, c['ladder']))} | "
              + " / ".join(f"{100 * r['uncertainty_fraction']:.1f} %" for r in c["rows"])
              + f" | {100 * c['median_uncertainty_fraction']:.1f} % | {100 * c['max_uncertainty_fraction']:.1f} % | "
              f"{'yes' if c['holds_every_reference'] else '**no**'} | {c['cpu_s']:.0f} | {c['wall_two_cores_s']:.0f} |")
    print(f"\nThe choice ({d['rule']}): **{', '.join(map(str, d['choice']))}**.")


def seed_spread():
    """The lattice's seed-to-seed noise (bash studies/seed_spread.sh)."""
    d = load("seed_spread_v1.0.json")
    if not d:
        return
    b = d["error_bar"]["peak_force_nd"]
    print("| resolution | F_m at lattice.seed 0-3 [Fc] | mean | standard deviation | of the mean | peaks |")
    print("|---|---|---|---|---|---|")
    sd = []
    for r, vals in zip(b["resolutions"], b["replica_values"]):
        m = sum(vals) / len(vals)
        s = math.sqrt(sum((x - m) ** 2 for x in vals) / (len(vals) - 1))
        sd.append(s)
        print(f"| {r} | {' / '.join(f'{x:.4f}' for x in vals)} | {m:.4f} | {s:.4f} ({100 * s / m:.2f} %) | "
              f"{s / math.sqrt(len(vals)):.4f} | {d['n_peaks_by_resolution'].get(str(r))} |")
    print(f"\nThe ladder with the measured noise (pooled over the rungs: {b['noise'][0]:.4f} Fc for a mean of "
          f"{b['replicas']}): F_m = **{b['value']:.3f} +- {b['uncertainty']:.3f}** Fc ({100 * b['uncertainty'] / b['value']:.1f} %; "
          f"fit {b['fit']}, free order {b['observed_order']:.2g}, safety factor {b['safety_factor']:g}); "
          f"{d['reliability']}: {d['reliability_note']}.")
    c = load("seed_spread_critical_res12.json")
    if c:
        vs = ", ".join(f"{r['critical_velocity_nd']:.3f} (seed {r['seed']}, bracket {r['bracket_nd'][0]:.3f}-{r['bracket_nd'][1]:.3f})"
                       if r["critical_velocity_nd"] is not None else f"not bracketed (seed {r['seed']})" for r in c["rows"])
        print(f"\nV*/Vc at resolution 12 ({c['rule']} rule) by seed: {vs}; mean {c['mean']:.3f}, standard deviation "
              + (f"{c['stdev']:.3f}" if c.get("stdev") is not None else "—") + ".")


def graph_chunks():
    """Chunks replayed as graphs against launch by launch (studies/graph_chunks.py)."""
    d = load("graph_chunks.json")
    if not d:
        return
    print("| resolution | particles | steps | launch by launch: wall min / median [s] | graph: wall min / median [s] | ratio of the minima |")
    print("|---|---|---|---|---|---|")
    for r in d["rows"]:
        a, b = r["launches"], r["graph"]
        print(f"| {r['resolution']} | {r['particles']} | {r['steps']} | {a['wall_min_s']:.2f} / {a['wall_median_s']:.2f} | "
              f"{b['wall_min_s']:.2f} / {b['wall_median_s']:.2f} | {r['speedup_wall_min']:.2f} |")


def estimator_benchmark():
    """The estimator on synthetic ladders (studies/estimator_benchmark.py): coverage and median U over
    the true error, by noise class and order, for each number of rungs (even and uneven pooled)."""
    d = load("estimator_benchmark.json")
    if not d:
        return
    rungs = sorted({r["rungs"] for r in d["classes"]})
    print(f"{d['classes'][0]['ladders']} ladders a class, seed {d['seed']}; each cell: coverage / median U over the "
          "true error, the even and uneven ladders' classes side by side (even | uneven).\n")
    print("| noise | order | " + " | ".join(f"{n} rungs" for n in rungs) + " |")
    print("|---|---|" + "---|" * len(rungs))
    for noise in ("none", "replicas", "blind"):
        for p in sorted({r["order"] for r in d["classes"]}):
            cells = []
            for n in rungs:
                rs = [r for r in d["classes"] if r["noise"] == noise and r["order"] == p and r["rungs"] == n]
                cells.append(" \\| ".join(f"{r['coverage']:.3f} / {r['median_u_over_error']:.2g}"
                                           for r in sorted(rs, key=lambda r: r["spacing"])))
            print(f"| {noise} | {p:g} | " + " | ".join(cells) + " |")
    print()
    for k, v in d["targets"].items():
        print(f"* {k}: coverage {v['min_coverage']:.3f} at least ({v['mean_coverage']:.3f} on average over "
              f"{v['classes']} classes), median U / error {v['max_median_u_over_error']:.2g} at most")


def critical_ladder(name="critical_ladder.json"):
    """V* with its discretisation error (sweep --find-critical --error-bar)."""
    d = load(name)
    if not d:
        return
    print(f"`{name}` (rule: {d.get('rule')}):\n")
    cv = d.get("critical_velocity_nd")
    rf = {r["file"]: r for r in (load("ladders_refit.json") or {}).get("critical_velocity", [])}.get(name, {})
    if cv is not None and rf.get("value") is not None:
        order = f", free order {rf['observed_order']:.2g}" if rf.get("observed_order") is not None else ""
        crossing = rf.get("rung_value") == "crossing"
        print(f"V*/Vc = **{rf['value']:.3f} +- {rf['uncertainty']:.3f}** (centred on the finest rung's "
              f"{'late-hill crossing' if crossing else 'bracket'}; "
              f"extrapolated {rf['extrapolated']:.3f}, {rf['trend']}{order}, fit {rf['fit']}; the bar: "
              + (f"the fit's, with the rungs' noise {', '.join(f'{x:.4f}' for x in rf['noise'][::-1])} (the crossings' "
                 "standard deviations" + (", with the seeds' spread" if rf.get("replicas", 1) > 1 else "") + "); "
                 if crossing else
                 f"{rf['discretisation_uncertainty']:.3f} discretisation + {rf['bracket_half_width']:.3f} half-bracket; ")
              + f"re-fitted from the recorded rungs with the current estimator, ladders_refit.json; as recorded: "
              f"{cv:.3f} +- {d['critical_velocity_uncertainty_nd']:.3f}, {d['reliability']})\n")
    elif cv is not None:
        order = f", observed order {d['observed_order']:.2g}" if d.get("observed_order") is not None else ""
        print(f"V*/Vc = **{cv:.3f} +- {d['critical_velocity_uncertainty_nd']:.3f}** (finest rung; extrapolated "
              f"{d['extrapolated_nd']:.3f}, {d['trend']}{order}; the bar: {d['discretisation_uncertainty_nd']:.3f} "
              f"discretisation + {d['bracket_half_width_nd']:.3f} half-bracket); {d['reliability']}: "
              f"{d['reliability_note']}\n")
    else:
        print(f"V*/Vc not bracketed at resolution {d.get('open_at')}; {d.get('reliability')}: {d.get('reliability_note')}\n")
    cross = {}
    if rf.get("rung_value") == "crossing":
        cross = {str(r): xs for r, xs in zip(rf["ladder"], rf["crossing_values"])}
    print("| resolution | V*/Vc (bracket centre) | late hill's crossing | bracket | runs | every change of the verdict | "
          "monotone in V/Vc |")
    print("|---|---|---|---|---|---|---|")
    for r, b in d["by_resolution"].items():
        n = sum(1 for x in d["runs"] if int(x["resolution"]) == int(r))
        br = b.get("bracket_nd")
        seeds = (" (seeds: " + ", ".join(f"{v:.3f}" if v is not None else "—" for v in b["replica_values"]) + ")"
                 if b.get("replica_values") else "")
        cr = ", ".join(f"{x:.4f}" for x in cross[r]) if r in cross else "—"
        print(f"| {r} | {f(b.get('critical_velocity_nd'), '{:.3f}')}{seeds} | {cr} | "
              + (f"{br[0]:.3f}-{br[1]:.3f}" if br else "—") + f" | {n} | "
              + ("; ".join(f"{a:.3f}-{c:.3f}" for a, c in b.get("crossings_nd", [])) or "—")
              + f" | {'yes' if b.get('monotone_in_velocity') else 'no'} |")


def pancake_v3():
    """The run at V/Vc = 3, resolution 12, against the affine model."""
    d = load("pancake_v3_res12.json")
    if not d:
        return
    from gelparticles.reduced import affine_impact
    a = affine_impact(d["velocity_nd"])
    pf = d["peak_forces_nd"]
    ratio = f"{pf[-1] / pf[0]:.2f}" if len(pf) >= 2 else "—"
    print("| | F_m/Fc | second / first peak | alpha_min | peaks | energy taken | status |")
    print("|---|---|---|---|---|---|---|")
    print(f"| simulation, resolution {d['resolution']} | {d['peak_force_nd']:.3g} | {ratio} | {d['alpha_min']:.3f} | "
          f"{d['n_peaks']} | {100 * d.get('energy_dissipated_fraction', 0.0):.1f} % | {d['status']} |")
    print(f"| affine model | {a.peak_force_nd:.3g} | 1 (symmetric) | {float(min(a.alpha)):.3f} | 2 | — | — |")


def shipped():
    """The four Fig. 2 scenes as shipped, and Fig. 2(c) by resolution."""
    d = load("shipped_scenes.json")
    if not d:
        return
    print("| scene | resolution | V/Vc | peaks | class | peak forces F/Fc | late hill | reliability | energy taken |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"] + d.get("fig2c_by_resolution", []):
        print(f"| {r['scene']} | {r['resolution']} | {r['velocity_nd']:.3g} | {r['n_peaks']} | {r['classification']} | "
              f"{', '.join(f'{x:.3g}' for x in r['peak_forces_nd'])} | {r['late_hill_prominence']:.3f} | "
              f"{r['reliability']} | " + (f"{100 * r['energy_dissipated_fraction']:.1f} %" if r.get("energy_dissipated_fraction") is not None else "—") + " |")


#: the measured bound's runs against the global bound (studies/measured_bound.py), in the page's order
MEASURED_BOUND = ["measured_bound_c16_v1.5.json", "measured_bound_c10_v2.56.json", "measured_bound_c12_v0.8.json",
                  "measured_bound_c14_v0.88.json", "measured_bound_c14_v0.88_warm.json",
                  "measured_bound_b16_v1.5.json", "measured_bound_b10_v2.56.json"]


def measured_bound():
    """Each recorded run on the measured bound against the same run on the global one."""
    print("| V/Vc, resolution, ground, start | steps global -> measured | wall [s] global -> measured | energy error "
          "global / measured | status (measured) | L2 of F(t) to the global run | peaks global / measured | file |")
    print("|---|---|---|---|---|---|---|---|")
    for name in MEASURED_BOUND:
        d = load(name)
        if not d:
            continue
        g, m = d["rows"]
        start = "warm" if d.get("mix", 0.0) == 0.0 else f"mixed {d['mix']:g}"
        l2 = m.get("l2_to_global")
        print(f"| {d['velocity_ratio']:.3g}, {d['resolution']}, {d['contact']}, {start} | {g['steps']} -> {m['steps']} "
              f"({-100 * d['step_reduction']:+.0f} %) | {g['wall_time_s']:.1f} -> {m['wall_time_s']:.1f} | "
              f"{g['energy_error']:.2g} / {m['energy_error']:.2g} | {m['status']} | "
              f"{f'{100 * l2:.2f} %' if l2 is not None else '—'} | {g['n_peaks']} / {m['n_peaks']} | {name} |")


def measured_trace(name="measured_bound_c14_v0.88.json"):
    """The measured bound's estimates against ARPACK through the resolution-14 V/Vc 0.88 run."""
    d = load(name)
    if not d:
        return
    g, m = d["rows"]
    start = "a pure warm start" if d.get("mix", 0.0) == 0.0 else f"the start mixed {d['mix']:g} with the random vector"
    print(f"`{name}` ({start}). Global bound: {g['status']}, {g['steps']} steps, energy error {g['energy_error']:.1e}. "
          f"Measured bound: {m['status']} after {m['steps']} steps, energy error {m['energy_error']:.2g}.")
    if not d.get("trace"):
        return
    print()
    print("| s = t/tau_c | 2 x Rayleigh quotient [1/s^2] | ARPACK [1/s^2] | ratio | stiffening bound [1/s^2] | stiffening |")
    print("|---|---|---|---|---|---|")
    for r in d["trace"]:
        print(f"| {r['s']:.2f} | {r['estimate_per_s2']:.3g} | {r['arpack_per_s2']:.3g} | {r['estimate_over_arpack']:.2f} | "
              f"{r['stiffening_bound_per_s2']:.3g} | {r['stiffening']:.2f} |")
    print(f"\nThe smallest ratio: {min(r['estimate_over_arpack'] for r in d['trace']):.2f}.")


def step_bound_ladder():
    """The measured bound on the ladder study's runs (studies/step_bound_ladder.py)."""
    d = load("step_bound_ladder.json")
    if not d:
        return
    print("| V/Vc | resolution | steps global -> measured | energy error global / measured | status | L2 of F(t) to the "
          "global run | F_m change | peaks global / measured |")
    print("|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        g, m = r["global"], r["measured"]
        l2 = r["l2_to_global"]
        fm = r["peak_force_change"]
        print(f"| {r['velocity_nd']:g} | {r['resolution']} | {g['steps']} -> {m['steps']} ({100 * (r['step_ratio'] - 1):+.0f} %) | "
              f"{g['energy_error']:.2g} / {m['energy_error']:.2g} | {m['status']} | "
              f"{f'{100 * l2:.2f} %' if l2 is not None else '—'} | {f'{100 * fm:+.2f} %' if fm is not None else '—'} | "
              f"{g['n_peaks']} / {m['n_peaks']} |")
    l2s = [r["l2_to_global"] for r in d["rows"] if r["l2_to_global"] is not None]
    if l2s:
        print(f"\nLargest L2: {100 * max(l2s):.2f} %; fewest steps saved: "
              f"{100 * (1 - max(r['step_ratio'] for r in d['rows'])):.0f} %; most: {100 * (1 - min(r['step_ratio'] for r in d['rows'])):.0f} %.")


def layer_stiffness():
    """The outer layer's stiffness spectrum (studies/layer_stiffness.py)."""
    d = load("layer_stiffness.json")
    if not d:
        return
    print("| resolution | layer particles | mean diagonal k [E h] | lambda_max [E h] | lambda_min [E h] | condition | Jacobi sweeps to 1e-3 | CG iterations to 1e-3 |")
    print("|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        print(f"| {r['resolution']} | {r['layer_particles']} | {r['k_mean_Eh']:.3g} | {r['lambda_max_Eh']:.3g} | "
              f"{r['lambda_min_Eh']:.3g} | {r['condition']:.0f} | {r['jacobi_sweeps_to_1e-3']} | {r['cg_iterations_to_1e-3']} |")


def _near(rows, v, key="velocity_nd"):
    return min(rows, key=lambda r: abs(r[key] - v))


def headline():
    """The README's headline table: every figure read from docs/data, each row with its source."""
    print("| result | value | source (docs/data, command) |")
    print("|---|---|---|")
    ladders = [(n, load(n), cmd) for n, cmd in (("critical_ladder.json", "critical_ladder"),
                                                 ("critical_ladder_late_hill.json", "critical_ladder_late_hill"),
                                                 ("critical_ladder_late_hill_replicas2.json",
                                                  "critical_ladder_late_hill_replicas"),
                                                 ("critical_ladder_l16-20-24.json", "critical_ladder_default"),
                                                 ("critical_ladder_late_hill_l16-20-24.json",
                                                  "critical_ladder_late_hill_default"),
                                                 ("critical_ladder_late_hill_replicas2_l16-20-24.json",
                                                  "critical_ladder_late_hill_replicas_default"),
                                                 ("critical_ladder_late_hill_l16-20-24_b0.015.json",
                                                  "critical_ladder_late_hill_fine_default"),
                                                 ("critical_ladder_late_hill_l20-24-27.json",
                                                  "critical_ladder_late_hill_fine_rungs"))]
    ladders = [(n, d, cmd) for n, d, cmd in ladders if d]
    refit = {r["file"]: r for r in (load("ladders_refit.json") or {}).get("critical_velocity", [])}
    for n, lad, cmd in ladders:
        by = _by_rung(n, lad)
        rf = refit.get(n, {})
        if rf.get("value") is not None:      # the recorded rungs, re-fitted with the current estimator
            head = (f"{rf['value']:.3f} +- {rf['uncertainty']:.3f} (fit {rf['fit']}, re-fitted from the recorded rungs: "
                    "ladders_refit.json, `python studies/refit_ladders.py`)")
        else:
            head = (f"{lad['critical_velocity_nd']:.3f} +- {lad['critical_velocity_uncertainty_nd']:.3f}"
                    if lad.get("critical_velocity_nd") is not None else f"not bracketed at resolution {lad.get('open_at')}")
        reps = f", {lad['replicas']} lattice seeds a rung" if lad.get("replicas", 1) > 1 else ""
        reps += f", resolutions {', '.join(str(r) for r in lad['resolutions'])}" if lad.get("resolutions") else ""
        if lad.get("wall_s") and n not in SHARED_CORES:
            head += f", in {lad['wall_s'] / 60:.1f} min on {lad['cores']} cores"
        print(f"| transition V*/Vc with its discretisation error (two peaks: {lad['rule']}{reps}) | {head} "
              f"({lad['reliability']}; by resolution: {by}); affine model 0.65; experiment: a shoulder from "
              f"{EXPERIMENT_CROSSOVER_ND[0]}, distinct at {EXPERIMENT_CROSSOVER_ND[1]}, a secondary peak at "
              f"{EXPERIMENT_SECOND_PEAK_ND} | {n}: `bash studies/run_all.sh {cmd}` |")
    cause_maps = [(n, load(n)) for n in ("map_friction.json", "map_adhesion.json", "map_gent.json", "map_loss.json",
                                          "map_sensor.json")]
    cause_maps = [(n, d) for n, d in cause_maps if d]
    if cause_maps:
        parts, ref = [], None
        for n, d in cause_maps:
            vals = [(r["critical_velocity_nd"], r["value"]) for r in d["rows"] if r["critical_velocity_nd"] is not None]
            ref = ref if ref is not None else d["rows"][0]["critical_velocity_nd"]
            lo, hi = min(vals), max(vals)
            opens = [(r["value"], r.get("open") or _open_side(r, d["rule"])) for r in d["rows"]
                     if r["critical_velocity_nd"] is None]
            extra = "".join(f", {'above' if o[0] == 'above' else 'below'} {o[1]:g} at {v}" for v, o in opens if o[1])
            parts.append(f"{d['factor']} {lo[0]:.2f} ({lo[1]}) to {hi[0]:.2f} ({hi[1]}){extra}")
        print(f"| what moves V*/Vc (resolution 12, the late-hill rule, ±0.02; frictionless elastic {ref:.2f}) | "
              + "; ".join(parts) + " | " + ", ".join(n for n, _ in cause_maps)
              + ": `bash studies/run_all.sh map_friction map_adhesion map_gent map_loss map_sensor`, docs/physics.md |")
    c12 = load("critical_res12.json")
    if not ladders and c12:
        print(f"| transition V*/Vc (5 % rule, bisection at resolution 12) | {c12['critical_velocity_nd']:.3f} +- "
              f"{c12['critical_velocity_uncertainty_nd']:.3f}, the bisection bracket alone (affine model 0.65, "
              f"experiment {EXPERIMENT_CROSSOVER_ND[0]}-{EXPERIMENT_CROSSOVER_ND[1]}) | critical_res12.json: "
              "`bash studies/run_all.sh critical_res12` |")
    fig = load("figures.json")
    if fig:
        sw = fig["sweep"]
        lo = [_near(sw, v) for v in (0.26, 0.77)]
        hi = [_near(sw, v) for v in (1.74, 2.28)]
        print(f"| F_m against Hertz (Eq. 1 at Eq. 3), V/Vc = {lo[0]['velocity_nd']:.2f} / {lo[1]['velocity_nd']:.2f}, "
              f"resolution {fig['resolution']} | {lo[0]['sim_peak_force_nd']:.3f} / {lo[1]['sim_peak_force_nd']:.2f} against "
              f"{lo[0]['hertz_peak_force_nd']:.3f} / {lo[1]['hertz_peak_force_nd']:.2f} Fc | figures.json: "
              "`bash studies/run_all.sh figures` |")
        print(f"| F_m against the affine model, V/Vc = {hi[0]['velocity_nd']:.2f} / {hi[1]['velocity_nd']:.2f} | "
              f"{hi[0]['sim_peak_force_nd']:.1f} / {hi[1]['sim_peak_force_nd']:.1f} against "
              f"{hi[0]['affine_peak_force_nd']:.1f} / {hi[1]['affine_peak_force_nd']:.1f} Fc | figures.json |")
    var = load("variants_v0.26.json")
    pr = load("pancake_round.json")
    if var and pr:
        c = next(r for r in var["rows"] if r["variant"] == "constraint")
        rows = [r for r in pr["rows"] if r["ground"] == "constraint (default)"]
        if rows:
            at08 = {r["resolution"]: r for r in rows if r["velocity_nd"] == 0.8}
            at10 = {r["resolution"]: r for r in rows if r["velocity_nd"] == 1.0}
            res = sorted(at08)
            print("| accuracy against run time: smoothed F(t) against the continuum (FE) | V/Vc = 0.26, resolution 12: "
                  f"{100 * c['l2_to_fe']:.1f} % L2; V/Vc = 0.8, resolution " + " / ".join(map(str, res)) + ": "
                  + " / ".join(f"{100 * at08[r]['l2_to_fe']:.1f}" for r in res) + " % L2 in "
                  + " / ".join(f"{at08[r]['wall_s']:.0f}" for r in res) + " s a run | variants_v0.26.json, "
                  "pancake_round.json: `python studies/pancake_round.py --workers 2 --json docs/data/pancake_round.json` |")
            bar = {r["resolution"]: r for r in pr["rows"] if r["ground"] == "barrier" and r["velocity_nd"] == 1.0}
            ref10 = at10[min(at10)].get("reference_first_peak_nd")
            fp = (load("fe_first_peak.json") or {}).get("rows", [])
            at1 = [r for r in fp if r["velocity_ratio"] == 1.0]
            fine = max(at1, key=lambda r: r["cells"]) if at1 else None
            caveat = ""
            if fine:
                prev = [r for r in at1 if r["cells"] < fine["cells"] and math.isfinite(r["first_peak_force_nd"])]
                coarse = max(r["cells"] for r in prev) if prev else None
                conv = min(abs(r["first_peak_force_nd"] - fine["first_peak_force_nd"]) for r in prev
                           if r["cells"] == coarse) / fine["first_peak_force_nd"] if prev else float("nan")
                caveat = f", {coarse} to {fine['cells']} cells within {100 * conv:.1f} %"
                if not fine.get("first_peak_before_inversion", True):
                    caveat += (f"; an element inverts at s = {fine['s_inverted']:.3g}, before that peak at "
                               f"{fine['first_peak_time_nd']:.3g}, so it is the mesh's, not a clean continuum value")
            print(f"| first peak at V/Vc = 1.0 against the continuum (FE, {ref10:.3f} Fc "
                  f"at V/Vc = 1.0{caveat}) | resolution " + " / ".join(map(str, sorted(at10))) + ": "
                  + " / ".join(f"{100 * at10[r]['first_peak_error']:+.1f}" for r in sorted(at10)) + " % (barrier "
                  + " / ".join(f"{100 * bar[r]['first_peak_error']:+.1f}" for r in sorted(bar)) + " %), the "
                  f"landings taking {100 * min(r['energy_dissipated_fraction'] for r in rows):.1f}-"
                  f"{100 * max(r['energy_dissipated_fraction'] for r in rows):.1f} % of the impact energy; no "
                  "reference at 1.5 and 2.56 | pancake_round.json, fe_first_peak.json |")
    ss = load("seed_spread_v1.0.json")
    if ss:
        b = ss["error_bar"]["peak_force_nd"]
        fp = [r for r in (load("fe_first_peak.json") or {}).get("rows", []) if r["velocity_ratio"] == 1.0]
        ref = max(fp, key=lambda r: r["cells"])["first_peak_force_nd"] if fp else float("nan")
        print(f"| F_m at V/Vc = 1.0 with its error bar: `run --error-bar --resolution 12,16,20,24 --replicas 4` "
              f"(the lattice's seed-to-seed noise measured) | {b['value']:.3f} +- {b['uncertainty']:.3f} Fc "
              f"({100 * b['uncertainty'] / b['value']:.1f} %, {ss['reliability']}: {ss['reliability_note']}); the FE "
              f"first peak {ref:.3f} Fc | seed_spread_v1.0.json, fe_first_peak.json: `bash studies/seed_spread.sh` |")
    ori = load("orientation_constraint_res12.json")
    if ori:
        w = [v["sets"][k]["worst_l2_to_mean"] for v in ori["velocities"] for k in ("orientation", "seed")]
        flips = [f"{sum(1 for n in v['sets']['orientation']['n_peaks'] if n != min(v['sets']['orientation']['n_peaks']))} "
                 f"of {v['sets']['orientation']['count']} orientations count {max(v['sets']['orientation']['n_peaks'])} "
                 f"peaks at V/Vc = {v['velocity_nd']:g}" for v in ori["velocities"]
                 if len(set(v["sets"]["orientation"]["n_peaks"])) > 1]
        print(f"| dependence on orientation and seed (resolution 12, worst of 8 / 4 against the mean, V/Vc = "
              + ", ".join(f"{v['velocity_nd']:g}" for v in ori["velocities"]) + f") | {100 * min(w):.2f}-{100 * max(w):.2f} % L2"
              + (f"; {'; '.join(flips)}" if flips else "") + " | orientation_constraint_res12.json |")
    b = load("bench.json")
    if b:
        mid = sorted(b["cases"], key=lambda r: r["particles"])[len(b["cases"]) // 2]
        lm = {c["particles"]: c for c in (b.get("lammps") or {}).get("cases", []) if "error" not in c}
        ratio = (f", {lm[mid['particles']]['speed_ratio_gelparticles_over_lammps']:.1f}x LAMMPS peri/lps"
                 if mid["particles"] in lm else "")
        print(f"| speed (one core, {mid['precision']}, {mid['particles']} particles) | "
              f"{mid['step_particle_steps_per_s'] / 1e6:.1f} M particle-steps/s{ratio} | bench.json: "
              "`gelparticles bench --vs-lammps --json` |")
    ab = load("ab_vs_main_res16.json")
    if ab and isinstance(ab["rows"][0].get("tree"), list):
        r = ab["rows"][0]
        many = [t for t in r["tree"] if str(t["threads"]) not in ("1", "default")]
        if many:
            t = many[-1]
            print(f"| one run on {t['threads']} cores (resolution {ab['resolution']}, V/Vc = {r['velocity_nd']}, "
                  f"a whole impact with its build) | {t['wall_min_s']:.1f} s against {r['base']['wall_min_s']:.1f} s "
                  f"for main at {ab['base']} on one core ({t['wall_ratio_tree_over_base']:.2f}x); F_m within {abs(t['peak_force_rel_to_base']):.0e}, "
                  f"smoothed F(t) within {100 * t['smoothed_force_l2_to_base']:.2f} % L2 | ab_vs_main_res16.json: "
                  f"`{ab['command']}` |")
    lc = load("ladder_choice.json")
    if lc and lc.get("choice"):
        c = next(c for c in lc["candidates"] if c["ladder"] == lc["choice"])
        refs = [r for r in c["rows"] if r["holds_reference"] is not None]
        print(f"| F_m with its error bar on the default ladder ({', '.join(map(str, c['ladder']))}; "
              "`run --error-bar`, A10B4, nu 0.499) | "
              + "; ".join(f"V/Vc {r['velocity_nd']:g}: {r['value']:.3f} Fc +- {100 * r['uncertainty_fraction']:.1f} %"
                          for r in c["rows"])
              + "; the bar holds the FE continuum at V/Vc " + ", ".join(f"{r['velocity_nd']:g}" for r in refs) + ": "
              + ("yes, every one" if all(r["holds_reference"] for r in refs) else "**not every one**")
              + f" (median bar {100 * c['median_uncertainty_fraction']:.1f} % against "
              + ", ".join(f"{100 * o['median_uncertainty_fraction']:.1f} % for {','.join(map(str, o['ladder']))}"
                          for o in lc["candidates"] if o["ladder"] != c["ladder"] and len(o["ladder"]) == 3)
              + ") | ladder_choice.json, ladder_study.json: `bash studies/run_all.sh ladder` |")
    # the same answers on the default ladder, from the studies that timed them
    ls, rf = load("ladder_study.json"), load("ladders_refit.json")
    fp, vs = load("first_peak_answer_v1.5.json"), load("critical_ladder_late_hill_l16-20-24.json")
    timed_default = False
    if ls and rf and fp and vs:
        from gelparticles.errorbar import DEFAULT_LADDER
        lad = [int(x) for x in DEFAULT_LADDER.split(",")]
        row = next((r for r in ls["rows"] if r["velocity_nd"] == 1.5 and r["ladder"] == lad), None)
        bar = next((r for r in rf["peak_force"] if r["velocity_nd"] == 1.5 and r["ladder"] == lad), None)
        cv = next((r for r in rf["critical_velocity"] if r["file"] == "critical_ladder_late_hill_l16-20-24.json"), None)
        if row and bar and cv and fp["ladder"] == lad:
            timed_default = True
            print(f"| time to an answer with its error bar on the default ladder ({DEFAULT_LADDER}, 2 cores) | "
                  f"F_m at V/Vc = 1.5 with a +-{100 * bar['uncertainty_fraction']:.1f} % bar in {row['wall_s']:.0f} s; "
                  f"its first peak alone (`--until first-peak`, {fp['replicas']} seeds a rung) +-"
                  f"{100 * fp['uncertainty_fraction']:.1f} % in {fp['wall_s']:.0f} s; V*/Vc (late-hill rule) +-"
                  f"{cv['uncertainty']:.3f} in {vs['wall_s'] / 60:.1f} min | ladder_study.json, ladders_refit.json, "
                  "first_peak_answer_v1.5.json, critical_ladder_late_hill_l16-20-24.json: `bash studies/run_all.sh "
                  f"ladder critical_ladder_late_hill_default`, `{fp['command']}` |")
    t = load("time_to_answer.json")
    if t and "ladder" in t and not timed_default:     # the bench's own record, where the studies' is missing
        rungs = ", ".join(str(r) for r in t["ladder"])
        u = t["critical_velocity_uncertainty_nd"]
        print(f"| time to an answer with its error bar ({t['workers']} cores, resolutions {rungs}) | "
              + (f"F_m at V/Vc = 1.5 with a +-{100 * t['peak_force_uncertainty_fraction']:.0f} % bar in "
                 f"{t['error_bar_wall_s']:.0f} s; " if t.get("error_bar_wall_s") else "")
              + (f"V*/Vc (late-hill rule) with a +-{u:.2f} bar in {t['critical_velocity_wall_s'] / 60:.1f} min"
                 if u is not None else f"V*/Vc not bracketed at resolution {t['critical_velocity_open_at']}")
              + f" | time_to_answer.json: `gelparticles bench --time-to-answer --ladder {','.join(map(str, t['ladder']))} --json` |")
    mb = load("measured_bound_c16_v1.5.json")
    fail = load("measured_bound_c14_v0.88.json")
    if mb:
        g, m = mb["rows"]
        extra = ""
        if fail:
            fm = fail["rows"][1]
            extra = (f"; at V/Vc = {fail['velocity_ratio']:.2f}, resolution {fail['resolution']} it ends "
                     f"`{fm['status']}` with {100 * fail['step_reduction']:.0f} % fewer steps (energy error "
                     f"{fm['energy_error']:.2g}, {fail['rows'][0]['energy_error']:.2g} on the global bound); opt-in, not "
                     "the default")
        print(f"| fewer steps: `run.step_bound = \"measured\"` (the deformed ball's largest frequency, measured "
              f"during the run) | {100 * mb['step_reduction']:.0f} % fewer steps at V/Vc = {mb['velocity_ratio']}, "
              f"resolution {mb['resolution']} ({m['steps']} against {g['steps']}), F(t) within "
              f"{100 * m['l2_to_global']:.2f} % L2{extra} | measured_bound_c16_v1.5.json, measured_bound_c14_v0.88.json |")


#: the transition maps of docs/physics.md, in the page's order: (file, what the factor is)
MAPS = [("map_friction.json", "Coulomb friction mu (ground.friction; 2.0 sticks)"),
        ("map_gent.json", "Gent limit J_m (material.gent_limit; 1e6 is the neo-Hookean limit)"),
        ("map_loss.json", "flat loss tangent (material.loss_tangent)"),
        ("map_loss_reference.json", "frequency [Hz] at which E is the storage modulus, tan d = 0.07 (material.loss_reference)"),
        ("map_sensor.json", "force sensor's natural frequency [Hz] (analysis.sensor_frequency; 0 = none)"),
        ("map_sensor_damping.json", "force sensor's damping ratio at 400 Hz (analysis.sensor_damping)"),
        ("map_combo.json", "friction with tan d = 0.07 and a 800 Hz sensor"),
        ("map_bar.json", "the bar a late hill must clear (analysis.prominence; the eye's judgement of a second peak)"),
        ("map_bar_noslip.json", "the same bar on a no-slip ground (ground.friction = 2.0)"),
        ("map_bar_noslip_res16.json", "the bar on a no-slip ground at resolution 16"),
        ("map_bar_noslip_loss.json", "the bar on a no-slip ground with tan d = 0.07"),
        ("map_adhesion.json", "work of adhesion [J/m^2] (ground.adhesion)"),
        ("map_friction_res16.json", "Coulomb friction mu at resolution 16")]


def _open_side(row, rule):
    """("below", slowest) or ("above", fastest) of an open bracket, read off the row's curve (maps
    written before their rows said it)."""
    from gelparticles.sweep import has_two
    c = sorted(row["curve"], key=lambda q: q["velocity_nd"])
    if not c or (rule == "late-hill" and c[0].get("late_hill_prominence") is None):
        return ("?", None)
    return ("below", c[0]["velocity_nd"]) if has_two(c[0], rule) else ("above", c[-1]["velocity_nd"])


def maps():
    total_runs, total_s, n = 0, 0.0, 0
    for name, what in MAPS:
        d = load(name)
        if not d:
            continue
        n += 1
        total_runs += sum(r["runs"] for r in d["rows"])
        total_s += d["wall_s"]
        print(f"\n**{what}** (`{name}`, resolution {d['resolution']}, the {d['rule']} rule, brackets "
              f"<= {d['bracket']:g}; {sum(r['runs'] for r in d['rows'])} runs in {d['wall_s'] / 60:.0f} min on two "
              f"workers; `{d['command']}`)\n")
        kk = None
        if d["factor"] == "material.loss_reference":
            # V* as the Vc of the modulus at the impact's frequencies: E' ~ f^n, so moving the
            # reference from the first row's f_0 to f scales V* by (f_0 / f)^(n/2)
            import math
            tl = next(float(o.split("=")[1]) for o in d["overrides"] if o.startswith("material.loss_tangent="))
            n_kk = 2.0 / math.pi * math.atan(tl)
            f0, v0 = float(d["rows"][0]["value"]), d["rows"][0]["critical_velocity_nd"]
            kk = {r["value"]: v0 * (f0 / float(r["value"])) ** (n_kk / 2) for r in d["rows"]}
        print("| value | V*/Vc | runs | ground's energy take | F_m/Fc at the speeds run (V/Vc: F_m) |"
              + (" V* from the first row, scaled as sqrt(E'(f_0)/E'(f)) |" if kk else ""))
        print("|---|---|---|---|---|" + ("---|" if kk else ""))
        for r in d["rows"]:
            if r["critical_velocity_nd"] is not None:
                vs = f"{r['critical_velocity_nd']:.3f} +- {r['critical_velocity_uncertainty_nd']:.3f}"
            else:
                side, at = r.get("open") or _open_side(r, d["rule"])
                vs = f"{'< ' if side == 'below' else '> '}{at:g} (two peaks at every speed run)" if side == "below" \
                    else (f"> {at:g} (no second hill up to it)" if at is not None else "—")
            e = r.get("energy_dissipated_fraction_range")
            c = sorted(r["curve"], key=lambda q: q["velocity_nd"])
            fm = ", ".join(f"{q['velocity_nd']:.3g}: {q['peak_force_nd']:.3g}" for q in c if q["velocity_nd"] in
                           (0.5, 0.8, 1.1, 1.5, 2.0, 2.56))
            print(f"| {r['value']} | {vs} | {r['runs']} | "
                  + (f"{100 * e[0]:.1f}-{100 * e[1]:.1f} %" if e else "—") + f" | {fm} |"
                  + (f" {kk[r['value']]:.3f} |" if kk else ""))
    if n:
        print(f"\nAll {n} maps: {total_runs} runs (re-analysed ones included) in {total_s / 3600:.1f} h on two "
              "workers, the sum of the files' wall times.")


def physics_ranges():
    d = load("physics_ranges.json")
    if not d:
        return
    print(f"(`physics_ranges.json`: `{d['command']}`)\n")
    print("| figure | value |")
    print("|---|---|")
    print("| tau_c = R/Vc at R = 2.5 cm | " + ", ".join(f"{g} {v:.1f} ms" for g, v in d["tau_c_ms"].items()) + " |")
    print(f"| E R of A10B4 at R = 2.5 cm | {d['E_R_J_per_m2']['A10B4']:.0f} J/m^2 |")
    print("| I1 - 3 at a uniaxial break stretch | " + ", ".join(
        f"{v:.1f} at {float(k):g}" for k, v in d["I1_minus_3_at_break_stretch"].items()) + " |")
    fr = [r["frequency_hz"] for r in d["plate_frequency_hz"]]
    print(f"| a plate of {min(r['mass_kg'] for r in d['plate_frequency_hz']):g}-"
          f"{max(r['mass_kg'] for r in d['plate_frequency_hz']):g} kg on three cells of "
          f"{min(r['cell_stiffness_N_per_m'] for r in d['plate_frequency_hz']):.0e}-"
          f"{max(r['cell_stiffness_N_per_m'] for r in d['plate_frequency_hz']):.0e} N/m (assumed) | "
          f"{min(fr):.0f}-{max(fr):.0f} Hz |")
    print("| rise of E' a decade at a flat tan(delta) | " + ", ".join(
        f"{100 * v:.1f} % at {k}" for k, v in d["storage_rise_per_decade"].items()) + " |")
    print("| the Prony fit's largest departure from its tan(delta) over 1 Hz - 10 kHz | " + ", ".join(
        f"{100 * v:.2f} % at {k}" for k, v in d["prony_loss_tangent_max_departure"].items()) + " |")


def step_cost():
    d = load("step_cost.json")
    if not d:
        return
    print(f"(`step_cost.json`, resolution {d['resolution']}, {d['repeats']} x {d['steps']} steps, interleaved; "
          f"`{d['command']}`)\n")
    print("| case | active terms | ms a step (min / median) | against the scene's (min / median) |")
    print("|---|---|---|---|")
    for r in d["rows"]:
        print(f"| {r['case']} | {', '.join(r['active_terms'])} | {r['step_ms_min']:.2f} / {r['step_ms_median']:.2f} | "
              f"{r['ratio_of_min']:.2f} / {r.get('ratio_of_median', float('nan')):.2f} |")


def physics_facts():
    d = load("physics_facts.json")
    if not d:
        return
    print(f"\n(`physics_facts.json`, resolution {d['resolution']}; `{d['command']}`)\n")
    print("| setting | V/Vc | F_m/Fc | / Hertz | / affine | peaks (5 %) | late hill | floor between hills | "
          "t_peak / t_c | t_d/tau_c | t_c/tau_c | restitution | energy lost | ground's take |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        if r.get("status") != "completed":
            print(f"| {r['setting']} | {r['velocity_nd']:g} | {r.get('status')} |" + " |" * 11)
            continue
        print(f"| {r['setting']} | {r['velocity_nd']:g} | {r['peak_force_nd']:.3g} | "
              f"{r['peak_force_nd'] / r['hertz_peak_force_nd']:.2f} | {r['peak_force_nd'] / r['affine_peak_force_nd']:.2f} | "
              f"{r['n_peaks']} | {r['late_hill_prominence']:.3f} | {f(r.get('floor_between_hills'), '{:.2f}')} | "
              f"{f(r.get('peak_time_over_contact_time'), '{:.2f}')} | {r['deformation_time_nd']:.3g} | "
              f"{r['contact_time_nd']:.3g} | {r['restitution']:.3f} | {100 * r['energy_lost_fraction']:.1f} % | "
              f"{100 * r['energy_dissipated_fraction']:.1f} % |")


def profile():
    """Where a step's time goes (gelparticles bench --profile --json)."""
    d = load("profile.json")
    if not d:
        return
    print(f"{d['particles']} particles ({d['points']}, bond loop {d['bond_loop']}, {d['threads']} thread), a step of "
          f"{d['step_ms']:.2f} ms:\n")
    print("| piece | ms per call | calls per step | share of the step |")
    print("|---|---|---|---|")
    for r in d["pieces"]:
        print(f"| {r['piece']} | {r['ms_per_call']:.3f} | {r['calls_per_step']:.3g} | {100 * r['share']:.1f} % |")
    total = sum(r["share"] for r in d["pieces"])
    print(f"| outside the pieces (launches, Python) | | | {100 * d['outside_share']:.1f} % |")
    print(f"\nEach piece is timed alone, over repeated calls; together they add to {100 * total:.0f} % of the "
          "measured step" + (", more than the step: a piece repeated alone runs on caches that the step's "
                            "other pieces would have evicted, so the shares are upper bounds" if total > 1 else "") + ".")


def _repeated_lammps(name, what):
    """Per size, the spread over the repeated commands of a studies/repeat_json.py bench file: LAMMPS
    peri/lps's and gelparticles' particle-steps per second, and their ratio (min-max)."""
    d = load(name)
    if not d:
        return
    runs = [r["lammps"] for r in d["runs"] if "cases" in r.get("lammps", {})]
    if not runs:
        print(f"LAMMPS: {d['runs'][0].get('lammps')}")
        return
    print(f"`{d['command']}`, {d['times']} times:\n")
    print(f"| points | atoms | LAMMPS peri/lps particle-steps/s | {what} | ratio gelparticles/LAMMPS |")
    print("|---|---|---|---|---|")

    def span(vals, fmt):
        return f"{fmt.format(min(vals))}-{fmt.format(max(vals))}"
    for i, c in enumerate(runs[0]["cases"]):
        rows = [r["cases"][i] for r in runs]
        print(f"| {c['points']} | {c['particles']} | {span([r['step_particle_steps_per_s'] for r in rows], '{:.3g}')} | "
              f"{span([r['gelparticles_step_particle_steps_per_s'] for r in rows], '{:.3g}')} | "
              f"{span([r['speed_ratio_gelparticles_over_lammps'] for r in rows], '{:.2f}')} |")


def bench_shells():
    """The bare step on the shells' points beside LAMMPS on the same points (bench --points shells --vs-lammps)."""
    _repeated_lammps("bench_shells.json", "gelparticles bare step particle-steps/s")


def bench_impact_lammps():
    """Whole default impacts on one thread beside LAMMPS's bare step on their points (bench --impact --vs-lammps)."""
    _repeated_lammps("bench_impact_lammps.json", "gelparticles whole impact, 1 thread: particle-steps/s")


def bench_impact():
    """Whole default impacts on one and two threads (gelparticles bench --impact --json)."""
    d = load("bench_impact.json")
    if not d:
        return
    print("| resolution | particles | bonds | steps | threads | stepping: particle-steps/s | build [s] | whole run [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for r in d["impact"]:
        print(f"| {r['resolution']} | {r['particles']} | {r['bonds']} | {r['steps']} | {r['threads']} | "
              f"{r['particle_steps_per_s']:.3g} | {r['build_s']:.2f} | {r['wall_s']:.2f} |")


def scaling_model():
    """The V* ladder's bisection replayed on more cores (studies/scaling_model.py): a model."""
    d = load("scaling_model.json")
    if not d:
        return
    print("| ladder (brackets) | cores | runs | waves | modelled wall [s] | recorded wall [s] | half brackets at 16 / 20 / 24 |")
    print("|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        rec = (f"{r['recorded_wall_s']:.0f} ({r['recorded_runs']} runs"
               + (", the same speeds" if r.get("same_speeds_as_recorded") else "") + ")") \
            if r["cores"] == r["recorded_cores"] else "—"
        hb = " / ".join(f"{v:.4f}" for v in r["by_resolution"].values())
        print(f"| {r['ladder']} ({r['bracket']:g}) | {r['cores']} | {r['runs']} | {r['waves']} | "
              f"{r['modelled_wall_s']:.0f} | {rec} | {hb} |")


def dask_sweep():
    """The same sweep locally and on a local Dask cluster (studies/dask_sweep.py)."""
    d = load("dask_sweep.json")
    if not d:
        return
    k = len(d["layouts"][0].get("walls_s", [0]))
    print(f"Resolution {d['resolution']}, V/Vc {', '.join(f'{v:g}' for v in d['velocities'])}, {d['cores']} cores"
          + (f", the min of {k} sweeps a layout" if k > 1 else "") + ":\n")
    print("| layout | Dask worker processes | run.threads | wall [s] | against local | largest F_m change |")
    print("|---|---|---|---|---|---|")
    names = {"local": "local processes (`--workers` = the cores)", "dask_2x1_threads1": "Dask, one process a core",
             "dask_1x1_auto": "Dask, one process", "dask_2x1_auto": "Dask, one process a core"}
    for r in d["layouts"]:
        print(f"| {names.get(r['layout'], r['layout'])} | {r['dask_workers'] or '-'} | {r['run_threads']} | "
              f"{r['wall_s']:.1f} | {r['wall_ratio_to_local']:.2f}x | {r['largest_peak_force_change_to_local']:.1e} |")
    lad = d.get("ladder")
    if lad:
        print(f"\n`{lad['command']}` (V/Vc = {lad['velocity_nd']:g}), {d['cores']} cores:\n")
        print("| layout | wall min / median [s] | F_m +- U [Fc] |")
        print("|---|---|---|")
        what = {"local": f"`--workers {d['cores']}`", "dask": f"`--scheduler`, a local cluster of {d['cores']} processes"}
        for r in lad["layouts"]:
            ws = sorted(r.get("walls_s", [r["wall_s"]]))
            print(f"| {what.get(r['layout'], r['layout'])} | {ws[0]:.1f} / {ws[len(ws) // 2]:.1f} | {r['peak_force_nd']:.4f} +- "
                  f"{r['peak_force_uncertainty_nd']:.4f} |")


def threads():
    """Whole runs on one thread and on two (studies/threads_study.py)."""
    d = load("threads.json")
    if not d:
        return
    counts = [c["threads"] for c in d["rows"][0]["counts"]]
    print("| resolution | particles | steps | build (cached) [s] | Lanczos solve [s] | "
          + " | ".join(f"{n} thread{'s' if n > 1 else ''}: wall min / median [s]" for n in counts)
          + " | wall ratio | F_m change | smoothed F(t) L2 | raw F(t) L2 | same bits |")
    print("|---|---|---|---|---|" + "---|" * len(counts) + "---|---|---|---|---|")
    for r in d["rows"]:
        cs = r["counts"]
        last = cs[-1]
        print(f"| {r['resolution']} | {r['particles']} | {r['steps']} | {r['build_s']:.2f} | {r['spectrum_solve_s']:.2f} | "
              + " | ".join(f"{c['wall_min_s']:.2f} / {c['wall_median_s']:.2f}" for c in cs)
              + f" | {last['wall_ratio_to_first']:.2f} | {last['peak_force_rel_to_first']:.1e} | "
              f"{100 * last['smoothed_force_l2_to_first']:.2f} % | {100 * last['raw_force_l2_to_first']:.2f} % | "
              f"{'yes' if all(c['same_bits'] for c in cs) else 'no'} |")


def ab_vs_main(name="ab_vs_main_res16.json"):
    """The tree against an older main on the same runs (studies/ab_vs_main.py)."""
    d = load(name)
    if not d or not isinstance(d["rows"][0].get("tree"), list):
        return
    print(f"Resolution {d['resolution']}, against main at {d['base']}:\n")
    print("| V/Vc | main: wall min / median [s] | threads | this tree: wall min / median [s] | wall ratio | "
          "F(t) bit-identical | smoothed F(t) L2 | raw F(t) L2 | F_m change |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in d["rows"]:
        b = r["base"]
        for t in r["tree"]:
            print(f"| {r['velocity_nd']} | {b['wall_min_s']:.2f} / {b['wall_median_s']:.2f} | {t['threads']} | "
                  f"{t['wall_min_s']:.2f} / {t['wall_median_s']:.2f} | {t['wall_ratio_tree_over_base']:.2f} | "
                  f"{'yes' if t['force_bit_identical'] else 'no'} | {100 * t['smoothed_force_l2_to_base']:.2f} % | "
                  f"{100 * t['raw_force_l2_to_base']:.2f} % | {t['peak_force_rel_to_base']:.1e} |")


if __name__ == "__main__":
    for title, fn in (("convergence", lambda: (convergence("convergence_v0.3.json"), convergence("convergence_v1.5.json"),
                                               convergence("convergence_horizon_material_v0.3.json"))),
                      ("nu", nu_study), ("stability", stability), ("stability_compare", stability_compare), ("bench", bench), ("contact", contact), ("orientation", orientation),
                      ("critical", lambda: [critical(n) for n in sorted(os.listdir(D)) if n.startswith("critical_") and "ladder" not in n]),
                      ("late_hill", late_hill), ("figures", figures), ("asymmetry", asymmetry),
                      ("continuum", continuum), ("contact_layer", contact_layer), ("variants", variants),
                      ("peaks", peaks), ("tta", tta), ("answers", answers), ("callgrind", callgrind),
                      ("fe_first_peak", fe_first_peak), ("pancake_round", pancake_round),
                      ("layer_stiffness", layer_stiffness), ("headline", headline),
                      ("measured_trace", lambda: (measured_trace(), print(), measured_trace("measured_bound_c14_v0.88_warm.json"))),
                      ("measured_bound", measured_bound), ("step_bound_ladder", step_bound_ladder),
                      ("ladder_study", ladder_study), ("ladder_choice", ladder_choice),
                      ("pancake_v3", pancake_v3), ("shipped", shipped), ("maps", maps),
                      ("physics_facts", physics_facts), ("step_cost", step_cost),
                      ("physics_ranges", physics_ranges), ("estimator_benchmark", estimator_benchmark),
                      ("graph_chunks", graph_chunks), ("seed_spread", seed_spread), ("threads", threads), ("profile", profile), ("bench_impact", bench_impact), ("bench_shells", bench_shells), ("bench_impact_lammps", bench_impact_lammps), ("dask_sweep", dask_sweep), ("scaling_model", scaling_model), ("crossing_study", crossing_study),
                      ("ab_vs_main", lambda: (ab_vs_main(), print(), ab_vs_main("ab_vs_main.json"))),
                      ("critical_ladder", lambda: (critical_ladder(), print(), critical_ladder("critical_ladder_late_hill.json"),
                                                   print(), critical_ladder("critical_ladder_late_hill_replicas2.json"),
                                                   print(), critical_ladder("critical_ladder_l16-20-24.json"),
                                                   print(), critical_ladder("critical_ladder_late_hill_l16-20-24.json"),
                                                   print(), critical_ladder("critical_ladder_late_hill_replicas2_l16-20-24.json"),
                                                   print(), critical_ladder("critical_ladder_late_hill_l16-20-24_b0.015.json"),
                                                   print(), critical_ladder("critical_ladder_late_hill_l20-24-27.json")))):
        print(f"\n<!-- {title} -->")
        fn()
