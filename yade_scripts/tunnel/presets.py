"""The tunnel scene, reduced: the quick preset of ``make demo`` and of the tunnel tests.

An 80 m x 80 m domain of the calibrated tunnel_rock at 2 m particles (about 1,300), a 16 m
tunnel with its crown 24 m deep, 5 bolts of 5 m, and short stages. Every physical rule is
the full study's (``parameters``, ``run``): only the sizes and the equilibrium budgets are
smaller, so a run takes about a minute. The full scene is ``parameters.TunnelGeometry()``.
"""
from __future__ import annotations

from ..common.equilibrium import EquilibriumCriterion
from .parameters import BoltPattern, StageControl, TunnelCase, TunnelGeometry
from .settling import SettlingCriterion

QUICK_GEOMETRY = TunnelGeometry(domain_width_m=80.0, domain_depth_m=80.0,
                                tunnel_diameter_m=16.0, overburden_m=24.0,
                                mean_diameter_m=2.0, seed=1)
QUICK_CONTROL = StageControl(release_time_per_unit_s=8.0,
                             geostatic=EquilibriumCriterion(1e-3, 500, 2000, 40000),
                             stage_equilibrium=EquilibriumCriterion(1e-2, 500, 0, 10000),
                             final_equilibrium=SettlingCriterion(min_steps=1000, max_time_s=25.0))
QUICK_BOLTS = BoltPattern(count=5, length_m=5.0)


def quick_case(name: str = "reduced", **changes) -> TunnelCase:
    """The reduced tunnel, unsupported unless ``bolts=`` is given (TunnelCase fields)."""
    return TunnelCase(geometry=QUICK_GEOMETRY, control=QUICK_CONTROL, bolts=None,
                      name=name).replace(**changes)
