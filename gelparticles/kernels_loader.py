"""Access to the warp kernels (``kernels/``, installed as ``gelparticles.kernels``)."""
from __future__ import annotations

import warp as wp

# keep stdout clean (``--json`` prints one object there): no init banner, no per-module load lines
wp.config.quiet = True
if hasattr(wp, "LOG_WARNING"):
    wp.config.log_level = wp.LOG_WARNING

try:  # installed package: kernels/ is mapped to gelparticles.kernels
    from .kernels import get  # type: ignore  # noqa: F401
except ImportError:  # pragma: no cover - running from a source tree without install
    import importlib
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    get = importlib.import_module("kernels").get
