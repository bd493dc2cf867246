"""The benchmark commands' inputs stay in step with the studies (speed itself is never asserted)."""
import json
from pathlib import Path

from gelparticles import bench

STUDY = Path(__file__).resolve().parent.parent / "docs" / "data" / "continuum_study.json"


def test_converged_resolution_is_the_studys():
    # the lowest resolution whose smoothed F(t) at V/Vc = 1.5 is within 2 % L2 of the finest run
    d = json.loads(STUDY.read_text())
    v15 = next(v for v in d["velocities"] if v["velocity_nd"] == 1.5)
    rows = [r for r in v15["rows"] if r["kind"] == "particle"]
    ok = [r["resolution"] for r in rows if r["l2_to_finest_particle"] <= 0.02]
    assert bench.CONVERGED_RESOLUTION_V15 == min(ok)


def test_profile_accounts_for_the_step():
    p = bench.profile_case(4, repeats=1, calls=2)
    names = [r["piece"] for r in p["pieces"]]
    assert "term neo-hookean: apply" in names and "term ground: apply" in names
    assert p["step_ms"] > 0 and 0.0 <= p["outside_share"] <= 1.0
    assert all(r["ms_per_step"] >= 0 for r in p["pieces"])
