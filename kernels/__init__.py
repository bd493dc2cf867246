"""Warp kernels of gelparticles, one file per physical term (inputs first, outputs last).

Kernels are generated for one floating-point precision by ``get(scalar)`` (``wp.float32`` or
``wp.float64``) and cached; the same kernels run on the CPU and on CUDA devices.
Installed as ``gelparticles.kernels`` (setuptools package-dir).
"""
from __future__ import annotations

import functools
from types import SimpleNamespace

import warp as wp

from . import contact, integrate, neohookean, observe, spring, damping


@functools.lru_cache(maxsize=None)
def get(scalar=wp.float32) -> SimpleNamespace:
    """All kernels for precision ``scalar`` as a namespace (``.vec3``, ``.mat33`` types too)."""
    vec3 = wp.types.vector(3, scalar)
    mat33 = wp.types.matrix((3, 3), scalar)
    ns = SimpleNamespace(scalar=scalar, vec3=vec3, mat33=mat33)
    for mod in (neohookean, spring, contact, integrate, observe, damping):
        for name, k in mod.make(scalar, vec3, mat33).items():
            setattr(ns, name, k)
    return ns
