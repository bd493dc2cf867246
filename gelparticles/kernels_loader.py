"""Access to the warp kernels (``kernels/`` at the top of the source tree, installed as
``gelparticles.kernels`` by the package mapping in pyproject.toml)."""
from __future__ import annotations

import os
import sys
import tempfile

import warp as wp

# keep stdout clean (``--json`` prints one object there): no init banner, no per-module load lines
wp.config.quiet = True
if hasattr(wp, "LOG_WARNING"):
    wp.config.log_level = wp.LOG_WARNING

#: what warp's native library prints at start-up on a machine without a CUDA driver (a CPU run
#: needs none); every other line it prints is passed on
_NO_DRIVER = "Could not find or load the NVIDIA CUDA driver"


def _init_without_driver_warning():
    """wp.init() with the native library's stderr read back, minus the no-driver line."""
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):   # stderr is not a file (captured): plain init
        wp.init()
        return
    with tempfile.TemporaryFile() as tmp:
        sys.stderr.flush()
        saved = os.dup(fd)
        os.dup2(tmp.fileno(), fd)
        try:
            wp.init()
        finally:
            os.dup2(saved, fd)
            os.close(saved)
        tmp.seek(0)
        text = tmp.read().decode(errors="replace")
    for line in text.splitlines():
        if line.strip() and _NO_DRIVER not in line:
            print(line, file=sys.stderr)


_init_without_driver_warning()

try:
    from .kernels import get  # noqa: E402,F401
    from .kernels.observe import KINEMATIC_COLUMNS  # noqa: E402,F401
except ModuleNotFoundError as err:   # the unmapped source folder was imported instead of the package
    raise ImportError(
        "gelparticles was imported from its source folder, where kernels/ is not yet gelparticles.kernels: "
        "install it (pip install . or pip install -e .) and run from another folder, or keep the folder off "
        "sys.path (python -P ...)") from err
