"""Access to the warp kernels (``kernels/`` at the top of the source tree, installed as
``gelparticles.kernels`` by the package mapping in pyproject.toml)."""
from __future__ import annotations

import warp as wp

# keep stdout clean (``--json`` prints one object there): no init banner, no per-module load lines
wp.config.quiet = True
if hasattr(wp, "LOG_WARNING"):
    wp.config.log_level = wp.LOG_WARNING

try:  # installed package: kernels/ is mapped to gelparticles.kernels
    from .kernels import get  # noqa: F401
    from .kernels.observe import KINEMATIC_COLUMNS  # noqa: F401
except ImportError:  # the source tree itself is on sys.path (python -m ... from the repository root)
    import importlib
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    get = importlib.import_module("kernels").get
    KINEMATIC_COLUMNS = importlib.import_module("kernels.observe").KINEMATIC_COLUMNS
