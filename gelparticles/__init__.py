"""gelparticles: very soft gel balls hitting a rigid floor, as a bonded-particle lattice.

Reduced models (Hertz, affine) live in ``gelparticles.reduced``; scenes in ``gelparticles.scene``.
"""
__version__ = "0.1.0"

from .scene import Scene, SceneError  # noqa: E402


def simulate(scene, progress: bool = False, out=None):
    """Run a scene (see gelparticles.result.simulate); returns a Result."""
    from .result import simulate as _simulate

    return _simulate(scene, progress=progress, out=out)


def load(path):
    """Read a result file written by ``simulate(..., out=...)`` or ``Result.save``."""
    from .result import Result

    return Result.load(path)


__all__ = ["Scene", "SceneError", "simulate", "load", "__version__"]
