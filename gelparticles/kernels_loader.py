"""Access to the warp kernels (``kernels/`` at the top of the source tree, installed as
``gelparticles.kernels`` by the package mapping in pyproject.toml)."""
from __future__ import annotations

import warp as wp

# keep stdout clean (``--json`` prints one object there): no init banner, no per-module load lines
wp.config.quiet = True
if hasattr(wp, "LOG_WARNING"):
    wp.config.log_level = wp.LOG_WARNING

from .kernels import get  # noqa: E402,F401
from .kernels.observe import KINEMATIC_COLUMNS  # noqa: E402,F401
