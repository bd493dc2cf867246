"""What made a result: package version, source commit, point generator and seed.

Every result file stores this record (``/parameters`` attributes ``provenance_*`` and the summary's
``provenance``); a sweep reuses a stored run only when its record matches the current one, so a run
made by other code or on another point set is never taken for a new one.
"""
from __future__ import annotations

import functools
import subprocess
from pathlib import Path

from ._version import __version__


def _installed_commit() -> str:
    """The commit recorded when the package was built (setup.py writes gelparticles/_commit.py);
    'unknown' for a build from a tree without git or a copy without the record."""
    try:
        from ._commit import COMMIT
        return COMMIT or "unknown"
    except ImportError:
        return "unknown"


@functools.lru_cache(maxsize=1)
def source_commit() -> str:
    """The git commit of the code the package runs: of the source tree when it runs from a git
    checkout ('<sha>', '<sha>-dirty' when the tree has uncommitted changes), else the commit
    recorded at install time, or 'unknown' (a build from a source tarball without git)."""
    here = Path(__file__).resolve().parent.parent
    if not (here / ".git").exists():
        return _installed_commit()
    try:
        sha = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True,
                             text=True, timeout=10)
        if sha.returncode != 0:
            return _installed_commit()
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no",
                                "--", "gelparticles", "kernels"], capture_output=True, text=True, timeout=10)
        return sha.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return _installed_commit()


#: what identifies the code and point set of a run (compared by ``same_provenance``)
IDENTITY = ("package_version", "git_commit", "points", "seed")


def provenance(scene) -> dict:
    """{"package_version", "git_commit", "points", "seed", "threads"} of a run of ``scene``: the
    IDENTITY keys and the CPU threads its launches were split over (recorded, not compared: a count
    changes F(t) by float rounding only)."""
    return {"package_version": __version__, "git_commit": source_commit(),
            "points": scene.lattice.points, "seed": int(scene.lattice.seed), "threads": int(scene.threads)}


def same_provenance(stored: dict | None, current: dict) -> bool:
    """True if a stored record names the same package version, commit, point generator and seed
    (IDENTITY) as ``current``. A file without a record never matches. (Uncommitted changes are marked but not told
    apart: two runs from one dirty tree of the same commit match.)"""
    return bool(stored) and all(stored.get(k) == current.get(k) for k in IDENTITY)
