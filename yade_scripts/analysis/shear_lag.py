"""The closed form of a fully grouted bolt pulled out of rigid rock (shear lag; Farmer
1975), with progressive slip on an elastic-perfectly plastic interface (the bond-slip model
of Li & Stillborg 1999 with no softening), in the 2D slab of ``common.conventions``.

The bolt: axial stiffness EA (N, in the slab), embedded length L (m) from the loaded head
(x = 0) to the free end (x = L). The interface, on both faces of the slab's bolt: shear
stress k_s u (Pa) for a slip u (m), capped at tau_max (Pa); per unit length of bolt it
carries 2 t tau. With beta = sqrt(2 t k_s / EA):

  elastic (P below the first slip):
    N(x) = P sinh(beta (L - x)) / sinh(beta L)          axial force
    tau(x) = P beta cosh(beta (L - x)) / (2 t sinh(beta L))
    u0 = P / (EA beta tanh(beta L))                      head slip; stiffness P / u0
    first slip at the head when tau(0) = tau_max: P_1 = 2 t tau_max tanh(beta L) / beta
  slipped over 0 <= x < a (tau = tau_max there), elastic beyond:
    N(x) = N_a - 2 t tau_max (x - a) ... for x < a: N(x) = P - 2 t tau_max x
    N_a = 2 t tau_max tanh(beta (L - a)) / beta           the elastic part at its limit
    P = N_a + 2 t tau_max a
    u0 = u_a + (P a - t tau_max a^2) / EA,  u_a = tau_max / k_s
  the largest load, once the whole length slips: P_max = 2 t tau_max L.
Rigid rock: the block's own compliance is left out here; the scene makes it small.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..common.validation import require_positive


@dataclass(frozen=True)
class GroutedBolt:
    """EA (N), L (m), k_s (N/m^3), tau_max (Pa), slab thickness t (m)."""
    axial_stiffness_N: float
    embedded_length_m: float
    shear_stiffness_N_per_m3: float
    shear_strength_Pa: float
    slab_thickness_m: float

    def __post_init__(self):
        require_positive("axial_stiffness_N", self.axial_stiffness_N, "N")
        require_positive("embedded_length_m", self.embedded_length_m, "m")
        require_positive("shear_stiffness_N_per_m3", self.shear_stiffness_N_per_m3, "N/m^3")
        require_positive("shear_strength_Pa", self.shear_strength_Pa, "Pa")
        require_positive("slab_thickness_m", self.slab_thickness_m, "m")

    @property
    def beta(self) -> float:
        """(1/m) sqrt(2 t k_s / EA)."""
        return math.sqrt(2.0 * self.slab_thickness_m * self.shear_stiffness_N_per_m3
                         / self.axial_stiffness_N)

    @property
    def head_stiffness_N_per_m(self) -> float:
        b, L = self.beta, self.embedded_length_m
        return self.axial_stiffness_N * b * math.tanh(b * L)

    @property
    def first_slip_load_N(self) -> float:
        b, L = self.beta, self.embedded_length_m
        return 2.0 * self.slab_thickness_m * self.shear_strength_Pa * math.tanh(b * L) / b

    @property
    def peak_load_N(self) -> float:
        return 2.0 * self.slab_thickness_m * self.shear_strength_Pa * self.embedded_length_m

    def _elastic_limit_N(self, remaining_m: float) -> float:
        """Largest load an elastic stretch of this length carries (its loaded end at
        tau_max)."""
        b = self.beta
        return 2.0 * self.slab_thickness_m * self.shear_strength_Pa * math.tanh(b * remaining_m) / b

    def slipped_length_m(self, load_N: float) -> float:
        """a: the length from the head over which the interface slips at load P (m)."""
        if load_N <= self.first_slip_load_N:
            return 0.0
        if load_N >= self.peak_load_N:
            return self.embedded_length_m
        q = 2.0 * self.slab_thickness_m * self.shear_strength_Pa
        lo, hi = 0.0, self.embedded_length_m
        for _ in range(200):   # P(a) = q a + N_a(L - a) rises with a: bisection
            mid = 0.5 * (lo + hi)
            if q * mid + self._elastic_limit_N(self.embedded_length_m - mid) < load_N:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def axial_force_N(self, load_N: float, x_m) -> np.ndarray:
        """N(x) at head load P (N) for x from the head (m)."""
        x = np.asarray(x_m, float)
        b, L = self.beta, self.embedded_length_m
        q = 2.0 * self.slab_thickness_m * self.shear_strength_Pa
        a = self.slipped_length_m(load_N)
        if a <= 0.0:
            return load_N * np.sinh(b * (L - x)) / math.sinh(b * L)
        n_a = load_N - q * a
        rest = L - a
        elastic = n_a * np.sinh(b * (L - x)) / math.sinh(b * rest) if rest > 0 else 0.0 * x
        return np.where(x < a, load_N - q * x, elastic)

    def head_displacement_m(self, load_N: float) -> float:
        """u0: the head's slip relative to the rock at head load P (m)."""
        a = self.slipped_length_m(load_N)
        if a <= 0.0:
            return load_N / self.head_stiffness_N_per_m
        tau, ks = self.shear_strength_Pa, self.shear_stiffness_N_per_m3
        q = 2.0 * self.slab_thickness_m * tau
        stretch = (load_N * a - 0.5 * q * a * a) / self.axial_stiffness_N
        return tau / ks + stretch

    def curve(self, points: int = 80) -> tuple:
        """(head displacement m, load N) up to 99.9% of the peak."""
        loads = np.linspace(0.0, 0.999 * self.peak_load_N, points)
        return np.array([self.head_displacement_m(p) for p in loads]), loads
