"""gelparticles: very soft gel balls hitting a rigid floor, as a bonded-particle lattice.

Reduced models (Hertz, affine) live in ``gelparticles.reduced``; scenes in ``gelparticles.scene``.
"""
__version__ = "0.1.0"

from .scene import Scene, SceneError  # noqa: E402

__all__ = ["Scene", "SceneError", "__version__"]
