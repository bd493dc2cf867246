"""The ranges of the analysis settings that the recorded studies ran with, which a run's label
compares its own against (gelparticles/data/studied_ranges.json, read by gelparticles.result; a
copy in docs/data for the pages).

    python studies/studied_ranges.py

smoothing_nd: the moving-average windows in tau_c of the default (analysis.smoothing = 0.33) and of
the shipped scenes (scenes/*.toml: the Fig. 2 scenes' 2.4 ms), each run and recorded in
docs/data/shipped_scenes.json and docs/data/figures.json.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    from gelparticles.scene import Analysis, Scene
    windows = {"default analysis.smoothing": float(Analysis.model_fields["smoothing"].default)}
    for f in sorted((ROOT / "scenes").glob("*.toml")):
        windows[f.name] = float(Scene.from_toml(f).smoothing_nd)
    out = {"command": "python studies/studied_ranges.py",
           "smoothing_nd": [min(windows.values()), max(windows.values())], "smoothing_nd_sources": windows}
    for path in (ROOT / "gelparticles" / "data" / "studied_ranges.json", ROOT / "docs" / "data" / "studied_ranges.json"):
        path.write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out["smoothing_nd"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
