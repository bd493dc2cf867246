"""The scenes shipped with the package (``scenes/`` in the source tree, installed as
``gelparticles.scenes``): list them, and resolve a scene argument that is not a file to the shipped
scene whose name starts with it (``gelparticles run fig2c``)."""
from __future__ import annotations

import tomllib
from pathlib import Path

from .scene import SceneError


def scene_dir() -> Path:
    """The folder of the shipped scenes: the installed package data (gelparticles/scenes/), else
    the source tree's scenes/ (a source checkout or an editable install)."""
    here = Path(__file__).resolve().parent
    for d in (here / "scenes", here.parent / "scenes"):
        if d.is_dir() and any(d.glob("*.toml")):
            return d
    return here.parent / "scenes"


def shipped() -> list[dict]:
    """[{"name", "file", "description"}] of every shipped scene, by name."""
    out = []
    for p in sorted(scene_dir().glob("*.toml")):
        try:
            d = tomllib.loads(p.read_text())
        except (OSError, tomllib.TOMLDecodeError):
            continue
        out.append({"name": p.stem, "file": str(p), "description": str(d.get("description", ""))})
    return out


def resolve(arg: str) -> Path:
    """``arg`` if it is a file, else the one shipped scene whose name starts with it."""
    p = Path(arg)
    if p.exists():
        return p
    names = [s for s in shipped() if s["name"].startswith(p.stem if p.suffix == ".toml" else arg)]
    if len(names) == 1:
        return Path(names[0]["file"])
    if not names:
        raise SceneError(f"scene {arg!r}: no such file, and no shipped scene starts with it "
                         "(gelparticles scenes lists them)")
    raise SceneError(f"scene {arg!r}: more than one shipped scene starts with it: "
                     + ", ".join(s["name"] for s in names))
