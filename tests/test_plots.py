"""Plots that go into a draft: every panel labelled (mathtext), no legend over data, --units si on
every panel, the smoothed curve from first contact, the resolution and V* where a sweep is drawn.
The figure objects are inspected (gelparticles.plotting.last_figure), not the pixels."""
import numpy as np
import pytest

from conftest import make_scene
from gelparticles import plotting
from gelparticles.runner import simulate


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("plots")
    a = simulate(make_scene(lattice__resolution=3, impact__velocity_ratio=0.5, run__save_every=20), out=d / "a.h5")
    b = simulate(make_scene(lattice__resolution=3, impact__velocity_ratio=1.5), out=d / "b.h5")
    return d, a, b


def panels(fig):
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]


def check(fig):
    """Every data panel has both axis labels; no legend box covers a plotted point."""
    fig.canvas.draw()
    for ax in panels(fig):
        # a panel without its own y label shows no y tick labels either: its row's first panel
        # carries both (Fig. 2's side views)
        bare_y = not any(t.get_text() for t in ax.get_yticklabels())
        assert ax.get_xlabel().strip() and (ax.get_ylabel().strip() or bare_y), ax.get_title()
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            continue
        box = leg.get_window_extent()
        for other in panels(fig):
            if other is not ax:     # never over another panel
                assert not box.overlaps(other.get_window_extent()), f"legend over the panel {other.get_title()!r}"
            for coll in other.collections:      # scatter points (side views)
                off = coll.get_offsets()
                if len(off):
                    q = other.transData.transform(np.asarray(off))
                    assert not np.any((q[:, 0] > box.x0) & (q[:, 0] < box.x1) & (q[:, 1] > box.y0) & (q[:, 1] < box.y1))
            for line in other.get_lines():
                xy = line.get_xydata()
                xy = xy[np.all(np.isfinite(xy), axis=1)]
                if not len(xy):
                    continue
                p = other.transData.transform(xy)
                inside = (p[:, 0] > box.x0) & (p[:, 0] < box.x1) & (p[:, 1] > box.y0) & (p[:, 1] < box.y1)
                # points outside the axes are clipped (not drawn): only drawn points count
                ab = other.get_window_extent()
                drawn = (p[:, 0] >= ab.x0) & (p[:, 0] <= ab.x1) & (p[:, 1] >= ab.y0) & (p[:, 1] <= ab.y1)
                assert not np.any(inside & drawn), f"legend over data in {other.get_title()!r}"


def test_result_plot(runs, tmp_path):
    _, a, _ = runs
    a.plot(tmp_path / "r.png")
    fig = plotting.last_figure
    check(fig)
    ax = panels(fig)[0]
    assert "$" in ax.get_xlabel() and "$" in ax.get_ylabel()
    smoothed = [ln for ln in ax.get_lines() if "smoothed" in ln.get_label()][0]
    # from first contact, never before it, and only where the moving average's window is full
    half = 0.5 * a.scene.smoothing_nd
    x = smoothed.get_xdata()
    assert x.min() >= max(0.0, a.s[0] + half) and x.max() <= a.s[-1] - half


@pytest.mark.parametrize("units", ["nd", "si"])
def test_file_plot_every_panel_and_units(runs, tmp_path, units):
    _, a, _ = runs
    plotting.plot_file(a, tmp_path / "f.png", snapshots=True, units=units)
    fig = plotting.last_figure
    check(fig)
    time_axes = [ax for ax in panels(fig)[:3]]
    for ax in time_axes:
        assert ("ms" in ax.get_xlabel()) == (units == "si")


@pytest.mark.slow
def test_compare_models_and_sweep_plots(runs, tmp_path):
    d, a, b = runs
    from gelparticles.result import Result
    plotting.plot_compare(Result.load(d / "a.h5"), Result.load(d / "b.h5"), tmp_path / "c.png")
    check(plotting.last_figure)
    ax = panels(plotting.last_figure)[0]
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "A, raw" in labels and "B, raw" in labels           # the raw traces are in the legend
    assert "L2" in ax.get_title() and "F_m ratio" in ax.get_title()
    top = max(ln.get_ydata().max() for ln in ax.get_lines() if "smoothed" in ln.get_label())
    assert ax.get_ylim()[1] <= 1.36 * top                       # the smoothed curves set the range
    plotting.plot_models([0.3, 1.5], tmp_path / "m.png")
    check(plotting.last_figure)
    rows = [r.summary() for r in (a, b)]
    plotting.plot_sweep(rows, tmp_path / "s.png", "sweep", critical=(1.1, 0.02))
    fig = plotting.last_figure
    check(fig)
    ax = panels(fig)[0]
    assert "resolution 3" in ax.get_title()
    assert any("V^*" in ln.get_label() for ln in ax.get_lines())
    # one colour per class, the same in every plot
    for ln in ax.get_lines():
        for cls, (marker, color) in plotting.CLASS_STYLE.items():
            if ln.get_label() == f"simulation: {cls}":
                assert ln.get_marker() == marker


@pytest.mark.slow
def test_paper_figures(runs, tmp_path):
    d, a, b = runs
    from gelparticles import figures
    rows = [dict(r.summary(), file=str(d / n)) for r, n in ((a, "a.h5"), (b, "b.h5"))]
    figures.plot_fig3(rows, tmp_path / "f3.png")
    fig = plotting.last_figure
    check(fig)
    assert "resolution 3" in panels(fig)[0].get_title()
    figures.plot_fig5([d / "a.h5", d / "b.h5"], tmp_path / "f5.png")
    check(plotting.last_figure)
    figures.plot_energy(d / "a.h5", tmp_path / "e.png")
    check(plotting.last_figure)


def test_one_style_and_one_name_per_model_on_every_figure(runs, tmp_path):
    # every curve of a reduced model carries the model's one name (MODEL_STYLE, plus a note) and
    # its one colour and line style, whichever command drew it
    from gelparticles.sweep import execute
    d, a, b = runs
    figs = []
    a.plot(tmp_path / "r.png")
    figs.append(plotting.last_figure)
    plotting.plot_models([0.3, 1.5], tmp_path / "m.png")
    figs.append(plotting.last_figure)
    rows = [dict(a.summary(), velocity_nd=0.5), dict(b.summary(), velocity_nd=1.5)]
    plotting.plot_sweep(rows, tmp_path / "s.png", "sweep")
    figs.append(plotting.last_figure)
    seen = 0
    for fig in figs:
        for ax in fig.axes:
            for line in ax.get_lines():
                label = line.get_label()
                for model, st in plotting.MODEL_STYLE.items():
                    if model in ("raw", "smoothed"):
                        continue
                    if label.startswith(st["label"]):
                        seen += 1
                        assert line.get_linestyle() == {":": ":", "--": "--", "-.": "-."}[st["ls"]], label
                        assert line.get_color() == st["color"], label
                if label.lower().startswith(("hertz", "affine")):
                    assert any(label.startswith(st["label"]) for st in plotting.MODEL_STYLE.values()), label
    assert seen >= 6


def test_fig2_side_views_share_one_box_and_the_panels_are_lettered(runs, tmp_path):
    from gelparticles.figures import plot_fig2
    d, a, b = runs
    rows = [dict(a.summary(), file=str(d / "a.h5")), dict(b.summary(), file=str(d / "b.h5"))]
    plot_fig2(rows, tmp_path / "f2.png")
    fig = plotting.last_figure
    views = [ax for ax in panels(fig) if ax.get_xlabel() == "$x/R$"]
    assert len(views) == 3                                  # the run with a trajectory
    assert len({ax.get_xlim() for ax in views}) == 1 and len({ax.get_ylim() for ax in views}) == 1
    curves = [ax for ax in panels(fig) if ax not in views]
    assert [ax.get_title()[:3] for ax in curves] == ["(a)", "(b)"]
    assert "unvalidated" in fig._suptitle.get_text() and all("unvalidated" in ax.get_title() for ax in curves)
    # the raw curve starts at first contact, as the smoothed one does
    for ax in curves:
        for line in ax.get_lines():
            if line.get_label() == plotting.MODEL_STYLE["raw"]["label"]:
                assert line.get_xdata().min() >= 0.0


def titles(fig) -> str:
    """Every title of a figure (its suptitle and each panel's), as one text."""
    sup = fig._suptitle.get_text() if fig._suptitle is not None else ""
    return "\n".join([sup] + [ax.get_title() for ax in fig.axes])


@pytest.mark.slow
def test_every_drawing_names_its_resolution_and_reliability(runs, tmp_path):
    # every figure of simulations says in a title which resolution its runs have and the labels
    # they earned (plotting.runs_tag), and flags runs below the validated resolution as
    # unvalidated; the reduced-model figure says that it holds no simulation. Each is also checked
    # for labels and legends clear of the data (check) and one style per model.
    from gelparticles import figures
    from gelparticles.convergence import plot_work_precision
    from gelparticles.result import Result
    d, a, b = runs
    rows = [dict(r.summary(), file=str(d / n)) for r, n in ((a, "a.h5"), (b, "b.h5"))]
    study = {"scene": "toy", "velocity_nd": 0.5, "reference": {"resolution": 3, "material": "neo_hookean", "horizon": 2.0},
             "rows": [{"resolution": r["resolution"], "material": "neo_hookean", "horizon": 2.5, "safety": 0.7,
                       "wall_time_s": r["wall_time_s"], "force_l2_error": 0.1 * (k + 1), "peak_force_error": 0.05 * (k + 1),
                       "reliability": r["reliability"]} for k, r in enumerate(rows)],
             "reduced_models": [{"model": "hertz", "wall_time_s": 1e-3, "force_l2_error": 0.3, "peak_force_error": 0.2}]}
    draws = {
        "run --plot": lambda p: a.plot(p),
        "plot": lambda p: plotting.plot_file(a, p),
        "compare --plot": lambda p: plotting.plot_compare(Result.load(d / "a.h5"), Result.load(d / "b.h5"), p),
        "sweep --plot": lambda p: plotting.plot_sweep(rows, p, "sweep"),
        "convergence --plot": lambda p: plot_work_precision(study, p),
        "figures: fig2": lambda p: figures.plot_fig2(rows, p),
        "figures: fig3": lambda p: figures.plot_fig3(rows, p),
        "figures: fig5": lambda p: figures.plot_fig5([d / "a.h5", d / "b.h5"], p),
        "figures: energy": lambda p: figures.plot_energy(d / "a.h5", p),
    }
    for name, draw in draws.items():
        draw(tmp_path / "x.png")
        fig = plotting.last_figure
        text = titles(fig)
        assert "resolution 3" in text, (name, text)
        assert any(w in text for w in plotting.RELIABILITY_WORDS), (name, text)
        assert "unvalidated" in text and "resolution 3 < 12" in text, (name, text)
        check(fig)
        for ax in fig.axes:
            for line in ax.get_lines():
                for model, st in plotting.MODEL_STYLE.items():
                    if line.get_label().startswith(st["label"]) and model not in ("raw", "smoothed"):
                        assert (line.get_linestyle(), line.get_color()) == (st["ls"], st["color"]), (name, model)
    plotting.plot_models([0.3, 1.5], tmp_path / "m.png")
    fig = plotting.last_figure
    check(fig)
    assert "no simulation" in titles(fig)


def test_runs_tag_names_the_weakest_label_first():
    assert plotting.runs_tag([16, 12, 12], ["converged", "indicative"]) == "resolution 12, 16; indicative, converged"
    assert plotting.runs_tag([6], ["unvalidated"]).startswith("resolution 6; unvalidated [unvalidated: resolution 6 < 12")
    assert plotting.runs_tag([12], [None]) == "resolution 12; reliability unknown"


def shown_tick_labels(tmp_path, velocities, axis):
    """The labelled major ticks inside the range of ``axis`` ("x" or "y") of a sweep plot of F_m =
    3.6 (V/Vc)^1.8 at ``velocities``."""
    rows = [{"velocity_nd": v, "peak_force_nd": 3.6 * v ** 1.8, "classification": "single", "resolution": 12,
             "reliability": "indicative"} for v in velocities]
    plotting.plot_sweep(rows, tmp_path / "s.png", "sweep")
    fig = plotting.last_figure
    fig.canvas.draw()
    ax = panels(fig)[0]
    lo, hi = ax.get_xlim() if axis == "x" else ax.get_ylim()
    ticks = (ax.xaxis if axis == "x" else ax.yaxis).get_major_ticks()
    return [t.label1.get_text() for t in ticks if t.label1.get_text() and lo <= t.get_loc() <= hi]


def test_a_log_log_sweep_labels_several_ticks_on_each_axis(tmp_path):
    # F_m from 2.4 to 8.5 Fc over V/Vc 0.8-1.6, with the models down to 0.05: labels at 1, 2 and 5
    # of each decade (the default labels the decades alone: 0.1, 1, 10)
    shown = shown_tick_labels(tmp_path, (0.8, 1.0, 1.3, 1.6), "y")
    assert len(shown) >= 5, shown     # 1, 2 and 5 a decade


def test_a_wide_log_axis_labels_its_decades_only(tmp_path):
    # V/Vc 0.01-5 and F_m over four decades (Fig. 3's ranges): 1-2-5 labels would crowd there
    shown = shown_tick_labels(tmp_path, (0.01, 0.1, 1.0, 5.0), "x")
    assert len(shown) >= 3 and all(abs(np.log10(float(x)) - round(np.log10(float(x)))) < 1e-9 for x in shown), shown
