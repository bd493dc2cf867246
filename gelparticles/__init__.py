"""gelparticles: very soft gel balls hitting a rigid floor, as a bonded-particle lattice.

Reduced models (Hertz, affine) live in ``gelparticles.reduced``; scenes in ``gelparticles.scene``.
"""
from ._version import __version__

from .result import Result  # noqa: E402
from .runner import simulate  # noqa: E402
from .scene import Scene, SceneError  # noqa: E402


def load(path) -> Result:
    """Read a result file written by ``simulate(..., out=...)`` or ``Result.save``."""
    return Result.load(path)


__all__ = ["Scene", "SceneError", "Result", "simulate", "load", "__version__"]
