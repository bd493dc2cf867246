"""Reduced models of the paper (numpy/scipy only): Hertz (Eqs. 1-5) and the affine model (Eqs. 6-12).

All quantities are nondimensional: lengths / R, speeds / Vc, forces / Fc = E R^2, times / tau_c.
"""
from .hertz import HertzImpact, hertz_impact, hertz_peak_force_printed, HERTZ_MAX_INDENTATION
from .affine import AffineImpact, affine_impact, critical_state, CriticalState

__all__ = [
    "HertzImpact", "hertz_impact", "hertz_peak_force_printed", "HERTZ_MAX_INDENTATION",
    "AffineImpact", "affine_impact", "critical_state", "CriticalState",
]
