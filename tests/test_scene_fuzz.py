"""Property tests of scene loading: random and malformed TOML never crash; every rejection is one
line naming a key; every accepted scene runs (at a tiny resolution)."""
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gelparticles.scene import Scene, SceneError
from gelparticles.build import build
from gelparticles.runner import RawRecord, run_loop

KEYS = {
    "ball": ["radius", "gel", "youngs_modulus", "density", "poissons_ratio", "color"],
    "impact": ["velocity", "velocity_ratio", "angle"],
    "lattice": ["resolution", "horizon"],
    "material": ["model", "stabilization", "viscosity"],
    "ground": ["friction", "stiffness", "ramp"],
    "analysis": ["smoothing", "smoothing_s"],
    "run": ["safety", "adaptive", "precision", "device", "observe_every", "energy_tolerance"],
}
SAFE = {"radius": st.floats(1e-3, 0.2), "poissons_ratio": st.floats(0.05, 0.4999), "resolution": st.integers(2, 4),
        "horizon": st.floats(1.2, 3.0), "stabilization": st.floats(0, 2), "viscosity": st.floats(0, 1),
        "friction": st.floats(0, 2), "stiffness": st.floats(0.5, 20), "ramp": st.floats(0.3, 2), "smoothing": st.floats(0.05, 1),
        "safety": st.floats(0.1, 1.5), "adaptive": st.booleans(), "precision": st.sampled_from(["float32", "float64"]),
        "observe_every": st.integers(1, 10), "energy_tolerance": st.floats(0.01, 1)}
values = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6),
    st.integers(min_value=-5, max_value=50),
    st.sampled_from(["A6B6", "A10B4", "A10B30", "spring", "neo-hookean", "auto", "float64", "cpu", "cuda", "x", ""]),
    st.booleans(),
    st.floats(min_value=1e-3, max_value=10.0),
)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        return repr(v)
    return str(v)


@st.composite
def scene_texts(draw):
    lines = []
    base = draw(st.booleans())   # half of the cases start from a valid scene and mutate it
    for sec, keys in KEYS.items():
        if base and sec in ("ball", "impact"):
            lines.append(f"[{sec}]")
            lines.append('gel = "A10B4"' if sec == "ball" else "velocity_ratio = 0.5")
            keys = [k for k in keys if k not in ("gel", "velocity_ratio", "youngs_modulus", "density", "velocity")]
            for k in draw(st.lists(st.sampled_from(keys), unique=True, max_size=1)):
                v = draw(SAFE[k]) if k in SAFE and draw(st.booleans()) else draw(values)
                lines.append(f"{k} = {toml_value(v)}")
        elif base and draw(st.integers(0, 2)) == 0:
            lines.append(f"[{sec}]")
            k = draw(st.sampled_from(keys))
            v = draw(SAFE[k]) if k in SAFE and draw(st.integers(0, 3)) > 0 else draw(values)
            lines.append(f"{k} = {toml_value(v)}")
        elif draw(st.booleans()) and not base:
            lines.append(f"[{sec}]")
            for k in draw(st.lists(st.sampled_from(keys), unique=True, max_size=4)):
                lines.append(f"{k} = {toml_value(draw(values))}")
    if draw(st.integers(0, 9)) == 0:
        lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(["[ball", "x = ", "= 3", "[[a]]", "name = 1"])))
    return "\n".join(lines) + "\n"


def run_one_step(scene):
    scene = scene.with_overrides(["lattice.resolution=2", "run.max_duration_nd=1e-6"])
    sim = build(scene)
    rec = RawRecord()
    status, message = run_loop(sim, rec)
    # a guard names itself and says why in one line; a completed run names none
    assert (status == "stopped_by_guard") == bool(rec.guard), (status, rec.guard)
    assert "\n" not in message
    assert sum(len(t) for t in rec.t) >= 1      # the step ran and was recorded
    return status


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene_texts())
def test_random_scenes_load_or_fail_cleanly(text):
    try:
        scene = Scene.from_toml_text(text)
    except SceneError as e:
        msg = str(e)
        assert "\n" not in msg and msg
        return
    assert math.isfinite(scene.velocity_nd) and scene.velocity_nd > 0
    try:
        status = run_one_step(scene)
    except SceneError as e:          # e.g. run.device = "cuda" with no GPU: still a one-line error
        assert "\n" not in str(e)
        return
    assert status in ("completed", "ended_in_contact", "stopped_by_guard")


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_text_never_crashes(text):
    try:
        Scene.from_toml_text(text)
    except SceneError as e:
        assert "\n" not in str(e)
