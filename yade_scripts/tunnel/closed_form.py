"""The closed form a tunnel engineer checks first: the ground reaction curve of a circular
tunnel in a Mohr-Coulomb rock under hydrostatic stress p0 (Salencon 1969; in the form of
Duncan Fama 1993 as given by Hoek 1999, "Support for very weak rock associated with
faults and shear zones"), with no dilation in the plastic zone.

  sigma_cm = 2 c cos(phi) / (1 - sin(phi)),  k = (1 + sin(phi)) / (1 - sin(phi))
  p_cr = (2 p0 - sigma_cm) / (1 + k)                      critical support pressure
  p_i >= p_cr (elastic):  u = R (1 + nu) / E (p0 - p_i)
  p_i <  p_cr (plastic):  R_p = R [2 (p0 (k - 1) + sigma_cm) / ((1 + k)((k - 1) p_i + sigma_cm))]^(1/(k - 1))
                          u = R (1 + nu) / E [2 (1 - nu)(p0 - p_cr)(R_p / R)^2 - (1 - 2 nu)(p0 - p_i)]

E and nu are plane-strain (3D) constants. The calibration measured the slab's in-plane
constants (E_2D, nu_2D) from biaxial tests; the plane-strain constants with the same
in-plane response are nu = nu_2D / (1 + nu_2D), E = E_2D (1 - nu^2) (``plane_strain``),
which keep the shear modulus E / (2 (1 + nu)) = E_2D / (2 (1 + nu_2D)).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..common.validation import require_non_negative, require_positive


def plane_strain(young_2d_Pa: float, poisson_2d: float) -> tuple:
    """(E, nu) of plane strain with the in-plane response of the 2D slab (E_2D, nu_2D)."""
    nu = poisson_2d / (1.0 + poisson_2d)
    return young_2d_Pa * (1.0 - nu * nu), nu


@dataclass(frozen=True)
class MohrCoulombGround:
    """Rock mass (SI): E (Pa), nu (-), c (Pa), phi (deg), plane strain; p0 (Pa); R (m)."""
    youngs_modulus_Pa: float
    poissons_ratio: float
    cohesion_Pa: float
    friction_angle_deg: float
    p0_Pa: float
    radius_m: float

    def __post_init__(self):
        require_positive("youngs_modulus_Pa", self.youngs_modulus_Pa, "Pa")
        if not 0.0 <= self.poissons_ratio < 0.5:
            raise ValueError(f"poissons_ratio must be in [0, 0.5) (-), got {self.poissons_ratio}")
        require_non_negative("cohesion_Pa", self.cohesion_Pa, "Pa")
        if not 0.0 < self.friction_angle_deg < 90.0:
            raise ValueError(f"friction_angle_deg must be in (0, 90) deg, got "
                             f"{self.friction_angle_deg}")
        require_positive("p0_Pa", self.p0_Pa, "Pa")
        require_positive("radius_m", self.radius_m, "m")

    @property
    def k(self) -> float:
        s = math.sin(math.radians(self.friction_angle_deg))
        return (1.0 + s) / (1.0 - s)

    @property
    def sigma_cm_Pa(self) -> float:
        phi = math.radians(self.friction_angle_deg)
        return 2.0 * self.cohesion_Pa * math.cos(phi) / (1.0 - math.sin(phi))

    @property
    def critical_pressure_Pa(self) -> float:
        return max(0.0, (2.0 * self.p0_Pa - self.sigma_cm_Pa) / (1.0 + self.k))

    def plastic_radius_m(self, p_i_Pa: float) -> float:
        """Radius of the plastic zone at support pressure p_i (m); R when elastic."""
        if p_i_Pa >= self.critical_pressure_Pa:
            return self.radius_m
        k, s = self.k, self.sigma_cm_Pa
        ratio = 2.0 * (self.p0_Pa * (k - 1.0) + s) / ((1.0 + k) * ((k - 1.0) * p_i_Pa + s))
        return self.radius_m * ratio ** (1.0 / (k - 1.0))

    def convergence_m(self, p_i_Pa: float) -> float:
        """Inward wall displacement at support pressure p_i (m)."""
        e, nu, r, p0 = self.youngs_modulus_Pa, self.poissons_ratio, self.radius_m, self.p0_Pa
        p_cr = self.critical_pressure_Pa
        if p_i_Pa >= p_cr:
            return r * (1.0 + nu) / e * (p0 - p_i_Pa)
        rp = self.plastic_radius_m(p_i_Pa)
        return r * (1.0 + nu) / e * (2.0 * (1.0 - nu) * (p0 - p_cr) * (rp / r) ** 2
                                     - (1.0 - 2.0 * nu) * (p0 - p_i_Pa))

    def curve(self, points: int = 60) -> tuple:
        """(support pressure Pa, convergence m) from p0 down to 0."""
        p = np.linspace(self.p0_Pa, 0.0, points)
        return p, np.array([self.convergence_m(x) for x in p])


def from_material(material, p0_Pa: float, radius_m: float) -> MohrCoulombGround:
    """The closed form for a calibrated material's achieved E, nu (2D, converted to plane
    strain), c and phi."""
    a = material.achieved
    e, nu = plane_strain(a["youngs_modulus"], a["poissons_ratio"])
    return MohrCoulombGround(e, nu, a["cohesion"], a["friction_angle"], p0_Pa, radius_m)
