"""Gels of the paper's Table I and the characteristic scales.

Scales (paper, after Eq. 5):
    Vc    = sqrt(E / rho)      [m/s]  characteristic velocity
    Fc    = E R^2              [N]    characteristic force
    tau_c = R / Vc             [s]    characteristic time

Table I gives E (real part of the complex modulus at 50 Hz) and Vc; the density follows as
rho = E / Vc^2 (about 1060 kg/m^3 for all four gels).
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Gel:
    """One acrylamide gel of Table I.

    Attributes:
        name: the paper's "AxBy" label.
        youngs_modulus: E [Pa].
        wave_speed: Vc = sqrt(E/rho) [m/s] as printed in Table I.
        loss_tangent: tan(delta) near 100 Hz where the paper states one (None otherwise).
    """

    name: str
    youngs_modulus: float
    wave_speed: float
    loss_tangent: float | None = None

    @property
    def density(self) -> float:
        """rho = E / Vc^2 [kg/m^3]."""
        return self.youngs_modulus / self.wave_speed**2


#: The four gels of Table I (E in Pa, Vc in m/s). tan(delta): "< 0.01 for A10B30", "~0.07 for A10B4".
GELS: dict[str, Gel] = {
    "A6B6": Gel("A6B6", 0.61e4, 2.40),
    "A10B4": Gel("A10B4", 1.24e4, 3.42, loss_tangent=0.07),
    "A10B15": Gel("A10B15", 3.88e4, 6.05),
    "A10B30": Gel("A10B30", 6.46e4, 7.81, loss_tangent=0.01),
}


@dataclass(frozen=True)
class Scales:
    """Characteristic scales of a ball of radius R [m], modulus E [Pa] and density rho [kg/m^3]."""

    radius: float
    youngs_modulus: float
    density: float

    @property
    def velocity(self) -> float:
        """Vc = sqrt(E/rho) [m/s]."""
        return math.sqrt(self.youngs_modulus / self.density)

    @property
    def force(self) -> float:
        """Fc = E R^2 [N]."""
        return self.youngs_modulus * self.radius**2

    @property
    def time(self) -> float:
        """tau_c = R / Vc [s]."""
        return self.radius / self.velocity

    @property
    def mass(self) -> float:
        """M = (4 pi / 3) rho R^3 [kg]."""
        return 4.0 / 3.0 * math.pi * self.density * self.radius**3

    @property
    def energy(self) -> float:
        """M Vc^2 [J] (energy unit of the nondimensional energies)."""
        return self.mass * self.velocity**2

    def as_dict(self) -> dict[str, float]:
        return {"Vc": self.velocity, "Fc": self.force, "tau_c": self.time, "M": self.mass}


def lame_parameters(youngs_modulus: float, poissons_ratio: float) -> tuple[float, float]:
    """(lambda, mu) [Pa] of an isotropic solid: mu = E/(2(1+nu)), lambda = E nu/((1+nu)(1-2nu))."""
    E, nu = youngs_modulus, poissons_ratio
    mu = E / (2.0 * (1.0 + nu))
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    return lam, mu


def wave_speeds(youngs_modulus: float, density: float, poissons_ratio: float) -> tuple[float, float]:
    """(c_d, c_s) [m/s]: dilatational sqrt((lambda+2mu)/rho) and shear sqrt(mu/rho) wave speeds."""
    lam, mu = lame_parameters(youngs_modulus, poissons_ratio)
    return math.sqrt((lam + 2.0 * mu) / density), math.sqrt(mu / density)
