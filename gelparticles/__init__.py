"""gelparticles: very soft gel balls hitting a rigid floor, as a bonded-particle lattice.

Reduced models (Hertz, affine) live in ``gelparticles.reduced``; scenes in ``gelparticles.scene``.
``Result``, ``simulate`` and ``load`` load the solver on first use (PEP 562), so that importing the
package, or a light part of it such as the command line's parser, stays fast.
"""
from ._version import __version__
from .scene import Scene, SceneError  # noqa: E402


def load(path):
    """Read a result file written by ``simulate(..., out=...)`` or ``Result.save`` into a Result:
    SI arrays (``t`` (n,) [s] from first contact and ``force`` (n,) [N], one value a step; ``t_obs``
    (m,) [s] and the energies [J], z_cm [m], vz_cm [m/s], spreading_radius [m], min_J, one value
    an observation row), with nondimensional views (``s`` = t / tau_c, ``force_nd`` = F / (E R^2) on
    the step grid; ``smoothed_nd()`` on a uniform grid of its own). docs/commands.md, "Python API"."""
    from .result import Result
    return Result.load(path)


def __getattr__(name):
    if name == "Result":
        from .result import Result
        return Result
    if name == "simulate":
        from .runner import simulate
        return simulate
    raise AttributeError(f"module 'gelparticles' has no attribute {name!r}")


__all__ = ["Scene", "SceneError", "Result", "simulate", "load", "__version__"]


def __dir__():
    """The module's names with the ones it loads on first use (``Result``, ``simulate``)."""
    return sorted(set(globals()) | set(__all__))
