"""Warp kernels of gelparticles, one file per physical term (inputs first, outputs last).

Every module here defines ``make(scalar, vec3, mat33) -> {name: kernel}``; ``get(scalar)`` builds
the kernels of all of them for one floating-point precision (``wp.float32`` or ``wp.float64``) and
caches them, so a new term's kernel file is found without being listed. The same kernels run on
the CPU and on CUDA devices. Installed as ``gelparticles.kernels`` (setuptools package-dir).
"""
from __future__ import annotations

import functools
import importlib
import pkgutil
from types import SimpleNamespace

import warp as wp

MODULES = sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))
_PACKAGE = __name__


@functools.lru_cache(maxsize=None)
def get(scalar=wp.float32) -> SimpleNamespace:
    """All kernels for precision ``scalar`` as a namespace (``.vec3``, ``.mat33`` types too)."""
    vec3 = wp.types.vector(3, scalar)
    mat33 = wp.types.matrix((3, 3), scalar)
    ns = SimpleNamespace(scalar=scalar, vec3=vec3, mat33=mat33)
    for name in MODULES:
        mod = importlib.import_module(f"{_PACKAGE}.{name}")
        for kname, k in mod.make(scalar, vec3, mat33).items():
            if hasattr(ns, kname):
                raise RuntimeError(f"kernel {kname!r} of kernels/{name}.py is defined twice")
            setattr(ns, kname, k)
    return ns
