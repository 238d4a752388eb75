"""The closed form for a brittle rock: a circular tunnel under hydrostatic stress p0 in a
Mohr-Coulomb rock that yields at its peak strength (c, phi) and then carries only its
residual strength (c_r, phi_r) in the plastic zone (elastic-brittle-plastic; Brown, Bray,
Ladanyi & Hoek 1983).

Why it is here: ``closed_form`` is perfectly plastic, its yielded ring keeps c. A bonded
DEM rock does not: a broken bond leaves friction only (c_r = 0). In the plastic zone
sigma_theta = k_r sigma_r + sigma_cr and radial equilibrium give

  sigma_r(r) + s = (p_i + s) (r / R)^(k_r - 1),   s = sigma_cr / (k_r - 1),

and yield starts where sigma_r = p_cr (the peak strength's critical pressure, as in
``closed_form``), so

  R_p = R [(p_cr + s) / (p_i + s)]^(1 / (k_r - 1)),

which is the perfectly plastic radius when (c_r, phi_r) = (c, phi). With c_r = 0 (s = 0),
R_p grows without bound as p_i goes to 0: the unsupported tunnel has no equilibrium. Only
the plastic radius is given here (the wall's convergence depends on the flow rule in the
residual zone, which this module does not assume).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..common.validation import require_non_negative
from .closed_form import MohrCoulombGround


@dataclass(frozen=True)
class BrittlePlasticGround:
    """A peak ground (``closed_form.MohrCoulombGround``) and its residual strength:
    residual_cohesion_Pa (Pa), residual_friction_angle_deg (deg)."""
    peak: MohrCoulombGround
    residual_cohesion_Pa: float
    residual_friction_angle_deg: float

    def __post_init__(self):
        require_non_negative("residual_cohesion_Pa", self.residual_cohesion_Pa, "Pa")
        if not 0.0 < self.residual_friction_angle_deg < 90.0:
            raise ValueError("residual_friction_angle_deg must be in (0, 90) deg, got "
                             f"{self.residual_friction_angle_deg}")

    @property
    def residual(self) -> MohrCoulombGround:
        """The residual strength as a ground of its own: its k and sigma_cm are k_r and
        sigma_cr."""
        return dataclasses.replace(self.peak, cohesion_Pa=self.residual_cohesion_Pa,
                                   friction_angle_deg=self.residual_friction_angle_deg)

    @property
    def k_residual(self) -> float:
        return self.residual.k

    @property
    def _shift_Pa(self) -> float:
        """s = sigma_cr / (k_r - 1) (Pa)."""
        return self.residual.sigma_cm_Pa / (self.k_residual - 1.0)

    def plastic_radius_m(self, p_i_Pa: float) -> float:
        """Radius of the plastic zone at support pressure p_i (m): R when elastic, inf when
        the residual strength cannot hold the ring (c_r = 0 and p_i = 0)."""
        require_non_negative("p_i_Pa", p_i_Pa, "Pa")
        p_cr, r = self.peak.critical_pressure_Pa, self.peak.radius_m
        if p_i_Pa >= p_cr:
            return r
        s = self._shift_Pa
        if p_i_Pa + s <= 0.0:
            return math.inf
        return r * ((p_cr + s) / (p_i_Pa + s)) ** (1.0 / (self.k_residual - 1.0))

    def support_for_plastic_radius_Pa(self, plastic_radius_m: float) -> float:
        """The support pressure (Pa) that keeps the plastic zone within plastic_radius_m
        (m): the inverse of ``plastic_radius_m``; p_cr at the wall itself."""
        r = self.peak.radius_m
        if plastic_radius_m < r:
            raise ValueError(f"plastic_radius_m must be at least the tunnel radius {r} m, "
                             f"got {plastic_radius_m}")
        s = self._shift_Pa
        return (self.peak.critical_pressure_Pa + s) * (r / plastic_radius_m) ** (
            self.k_residual - 1.0) - s

    @property
    def stands_unsupported(self) -> bool:
        return math.isfinite(self.plastic_radius_m(0.0))
