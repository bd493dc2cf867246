"""Why each speed of the ladder study gets its label: the label and note that the study's settings
earn at each speed (gelparticles.result.settings_reliability; no run is made), with the resolved
Poisson's ratio that "auto" would give there.

    python studies/ladder_labels.py [--json docs/data/ladder_labels.json]

The ladder study (studies/ladder_study.py) pins nu = 0.499, as its continuum references do. "auto"
(the default) is max(0.499, the nu at which V/c_d = AUTO_MACH): where it exceeds 0.499 the pinned
value is a setting off the studied set, and the ladder is ``unvalidated`` whatever its bar.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", default=str(HERE.parent / "docs" / "data" / "ladder_labels.json"))
    a = ap.parse_args(argv)
    from gelparticles.result import settings_reliability
    from gelparticles.scene import AUTO_MACH, Scene
    from ladder_study import BASE, SCENE
    rows = []
    for v in (0.26, 0.8, 1.0, 1.5, 2.56):
        study = Scene.from_toml(SCENE, BASE + [f"impact.velocity_ratio={v}", "lattice.resolution=16"])
        auto = Scene.from_toml(SCENE, [f"impact.velocity_ratio={v}", "analysis.smoothing=0.33",
                                                "lattice.resolution=16"])
        label, note = settings_reliability(study)
        rows.append({"velocity_nd": v, "study_poissons_ratio": float(study.poissons_ratio),
                     "auto_poissons_ratio": float(auto.poissons_ratio), "label": label, "note": note,
                     "auto_label": settings_reliability(auto)[0]})
    out = {"command": "python studies/ladder_labels.py", "auto_mach": AUTO_MACH, "study_settings": BASE, "rows": rows}
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
