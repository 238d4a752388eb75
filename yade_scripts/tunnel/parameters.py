"""Inputs of a tunnel case, in SI units, validated before any step runs.

Conventions (stated once here, used by every tunnel module)
  * The domain is [0, W] x [0, H] (m) of the 2D slab (``common.conventions``), the ground
    surface on top, gravity along -y. Angles around the tunnel are measured from +x,
    counter-clockwise (deg): sidewalls at 0 and 180, crown at 90, invert at 270.
  * Overburden: from the ground surface (as settled under gravity) to the crown.
  * Inward displacement: towards the tunnel centre, positive (m), measured from the
    geostatic state (the ground's settlement under its weight is not counted).
  * Particle density: the rock's bulk density (Table 2, 2600 kg/m^3) divided by the
    fraction of the slab the spheres fill, so that the slab weighs what the rock weighs
    (PFC practice for ball density: rock density over 1 - porosity).
  * Bolt forces are those in the slab's 2D bolt (N); a 2D bolt stands for a row of bolts
    along the tunnel (``BoltPattern.out_of_plane_spacing_m``).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from ..bolts.body import BoltBodyParameters
from ..bolts.interface import Corrections, InterfaceParameters
from ..common.conventions import UNIT_THICKNESS_M
from ..common.equilibrium import EquilibriumCriterion
from ..common.paper_data import tunnel_parameters
from ..common.validation import require_at_least, require_non_negative, require_positive
from .settling import SettlingCriterion

BOLT_ARC_DEG = (-15.0, 195.0)
"""The arc the bolts are spread over, evenly, whatever their number (deg): the crown and
both sidewalls down to 15 deg below the springline, not the invert (the paper's basic
system: crown and sidewalls). An odd number of bolts puts one at the crown."""

LAMBDA_INSTALL = 0.3
"""Default stress release at bolt installation (-). Why: bolts are installed at the face.
In the convergence-confinement method the release at a section is its share of the final
wall displacement; Panet's (1995) longitudinal profile, lambda(x) = 0.25 + 0.75 (1 -
(0.75 / (0.75 + x/R))^2), gives 0.25 at the face and 0.31 at 0.3 m behind it (R = 10 m).
The study of lambda_install = 0, 0.3, 0.6, 0.9 shows what the choice does."""


BOLT_STIFFNESS_CAP_N_PER_M = 1.6e10
"""Default cap of the bolt's ball-to-ball contact stiffness, per metre of slab thickness
(N/m per m; in the slab: times t), the time-step means (``bolting`` module docstring).
Table 2's bolt (8e13 N/m^3 on 0.3 m balls: 2.4e13 N/m per m of thickness) is about 5,000
times too stiff for the rock's step; scaled to it by mass alone, each bolt ball would
weigh 1e9 kg and the bolts' sliding on their interface springs would take about 10 s a
swing, as long as the whole release: the crown of a reduced tunnel then moved more with
bolts than without. Capped at 1.6e10 N/m per m (3e10 N/m in the 1.9 m slab; EA about 9e9
N, still 20 times a 25 mm steel bar per metre), each 0.3 m ball weighs about 8e5 kg (about
50 rock particles) and the bolts swing in 0.4 s. The bolt stiffness study (cap x1/3, x3) shows what the cap does."""


BOLT_MODELS = ("rigid", "bonded")
"""How a bolt's body is modelled (``BoltPattern.model``; ``bolting`` module docstring).
rigid (the default): each bolt one rigid clump of its balls, as light as its interface
allows at the rock's time step. bonded: the chain of bonded balls, its contact stiffness
capped (BOLT_STIFFNESS_CAP_N_PER_M) and its balls' mass scaled to run at the rock's step.
Why rigid: Table 2's bolt is about 1,500 times stiffer axially than the cap; in the
bonded model the crown kept moving as the cap rose, and the trend was the mass that comes
with it (at one mass, x3 the cap moved the crown by 1.3%), which a rigid bolt at its
interface-limited mass does not carry (results/tunnel/README.md, "The bolt's stiffness,
its mass, and the rigid limit")."""


def _table2(group: str, name: str) -> float:
    return tunnel_parameters()[(group, name)]


@dataclass(frozen=True)
class TunnelGeometry:
    """The domain and the opening (m). mean_diameter_m None: the material's particle size."""
    domain_width_m: float = 200.0
    domain_depth_m: float = 192.0
    tunnel_diameter_m: float = 20.0
    overburden_m: float = 86.0
    mean_diameter_m: float | None = None
    seed: int = 1

    def __post_init__(self):
        for name in ("domain_width_m", "domain_depth_m", "tunnel_diameter_m"):
            require_positive(name, getattr(self, name), "m")
        require_non_negative("overburden_m", self.overburden_m, "m")
        if self.mean_diameter_m is not None:
            require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f"seed must be a non-negative integer (-), got {self.seed!r}")
        # The opening must leave rock around it: one tunnel diameter to each side and below.
        d = self.tunnel_diameter_m
        if self.domain_width_m < 3.0 * d:
            raise ValueError(f"domain_width_m ({self.domain_width_m} m) must be at least 3 "
                             f"tunnel diameters ({3 * d} m): the tunnel does not fit")
        if self.overburden_m + 2.0 * d > self.domain_depth_m:
            raise ValueError(
                f"overburden_m {self.overburden_m} m leaves less than one tunnel diameter "
                f"({d} m) of rock below the invert in a domain_depth_m of "
                f"{self.domain_depth_m} m: the tunnel does not fit")

    @property
    def radius_m(self) -> float:
        return 0.5 * self.tunnel_diameter_m

    @classmethod
    def paper(cls, **changes) -> "TunnelGeometry":
        """Table 2's domain, tunnel and basic overburden."""
        base = dict(domain_width_m=_table2("geometry", "domain_width"),
                    domain_depth_m=_table2("geometry", "domain_depth"),
                    tunnel_diameter_m=_table2("geometry", "tunnel_diameter"),
                    overburden_m=_table2("geometry", "overburden_basic"))
        base.update(changes)
        return cls(**base)


@dataclass(frozen=True)
class BoltPattern:
    """A bolt system: count radial bolts of length_m spread evenly over arc_deg (deg),
    installed at stress release lambda_install (-).

    out_of_plane_spacing_m (m): the spacing, along the tunnel, of the row of bolts a 2D
        bolt stands for. The bolt body's stiffnesses and strengths and the interface's
        stiffnesses and cohesion are per unit thickness of the PFC2D model (Table 2); a
        row at spacing s carries UNIT_THICKNESS_M / s of them, as 2D cable elements of
        continuum codes divide a bolt's properties by its spacing. Default 1 m: the paper's
        reading (one PFC2D bolt per unit thickness), factor 1.
    bolt_density_scale (-): mass scaling of the bolt balls; None picks the smallest that
        lets the bolt run at the rock's time step (``bolting.bolt_density_scale``), times
        bolt_density_factor (-) (the check that the scaling does not change the answer).
    start_offset_m (m): depth of a bolt's inner end behind the tunnel wall (0: at the
        wall; negative would start it inside the opening, which is refused).
    axial_stiffness_cap_N_per_m (N/m per m of slab thickness): the bonded model's
        time-step means (``bolting``): the bolt's ball-to-ball contact stiffness in the slab
        is capped at this value times the slab thickness, all four body stiffnesses scaled
        together (None: Table 2's as they are).
    model: "rigid" or "bonded" (BOLT_MODELS). bolt_density_scale and
        axial_stiffness_cap_N_per_m act on the bonded model only; bolt_density_factor on
        both: the rigid bolt's mass is that factor times the lightest its interface allows
        at the rock's step (below 1, the bolt sets a smaller step).
    """
    count: int = int(_table2("bolts_basic", "count"))
    length_m: float = _table2("bolts_basic", "length")
    arc_deg: tuple = BOLT_ARC_DEG
    lambda_install: float = LAMBDA_INSTALL
    bolt_diameter_m: float = _table2("bolt", "bolt_diameter")
    out_of_plane_spacing_m: float = UNIT_THICKNESS_M
    body: BoltBodyParameters = field(default_factory=BoltBodyParameters.paper_tunnel)
    interface: InterfaceParameters = field(default_factory=InterfaceParameters.paper_tunnel)
    corrections: Corrections = Corrections()
    bolt_density_scale: float | None = None
    bolt_density_factor: float = 1.0
    start_offset_m: float = 0.0
    axial_stiffness_cap_N_per_m: float | None = BOLT_STIFFNESS_CAP_N_PER_M
    model: str = BOLT_MODELS[0]

    def __post_init__(self):
        if self.model not in BOLT_MODELS:
            raise ValueError(f"model must be one of {BOLT_MODELS} (the bolt body), got "
                             f"{self.model!r}")
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 1:
            raise ValueError(f"count must be a positive integer (bolts), got {self.count!r}")
        require_positive("length_m", self.length_m, "m")
        require_positive("bolt_diameter_m", self.bolt_diameter_m, "m")
        require_positive("out_of_plane_spacing_m", self.out_of_plane_spacing_m, "m")
        lam = self.lambda_install
        if not (isinstance(lam, (int, float)) and 0.0 <= lam <= 1.0):
            raise ValueError(f"lambda_install must be in [0, 1] (-), got {lam!r}")
        if len(self.arc_deg) != 2 or not self.arc_deg[0] < self.arc_deg[1]:
            raise ValueError(f"arc_deg must be (start, end) with start < end (deg), got "
                             f"{self.arc_deg!r}")
        if self.bolt_density_scale is not None:
            require_positive("bolt_density_scale", self.bolt_density_scale, "(-)")
        require_positive("bolt_density_factor", self.bolt_density_factor, "(-)")
        if self.axial_stiffness_cap_N_per_m is not None:
            require_positive("axial_stiffness_cap_N_per_m", self.axial_stiffness_cap_N_per_m,
                             "N/m")
        if not (isinstance(self.start_offset_m, (int, float)) and self.start_offset_m >= 0):
            raise ValueError(f"start_offset_m must be >= 0 m (a negative value starts the bolt "
                             f"inside the opening), got {self.start_offset_m!r}")
        if self.length_m < 2.0 * self.bolt_diameter_m:
            raise ValueError(f"length_m ({self.length_m} m) must be at least two bolt "
                             f"diameters ({2 * self.bolt_diameter_m} m)")

    def angles_deg(self) -> list:
        """Bolt angles (deg): evenly over arc_deg, both ends included (one bolt: the crown)."""
        a0, a1 = self.arc_deg
        if self.count == 1:
            return [0.5 * (a0 + a1)]
        return [a0 + (a1 - a0) * k / (self.count - 1) for k in range(self.count)]

    @property
    def row_factor(self) -> float:
        """Share of the per-unit-thickness bolt a row at this spacing carries (-)."""
        return UNIT_THICKNESS_M / self.out_of_plane_spacing_m

    def scaled_body(self) -> BoltBodyParameters:
        """The body with stiffnesses and strengths times row_factor (density kept)."""
        f = self.row_factor
        b = self.body
        return dataclasses.replace(
            b, particle_normal_stiffness_N_per_m=f * b.particle_normal_stiffness_N_per_m,
            particle_shear_stiffness_N_per_m=f * b.particle_shear_stiffness_N_per_m,
            bond_normal_stiffness_N_per_m3=f * b.bond_normal_stiffness_N_per_m3,
            bond_shear_stiffness_N_per_m3=f * b.bond_shear_stiffness_N_per_m3,
            bond_normal_strength_Pa=f * b.bond_normal_strength_Pa,
            bond_shear_strength_Pa=f * b.bond_shear_strength_Pa)

    def body_in_slab(self, slab_thickness_m: float) -> BoltBodyParameters:
        """The row-scaled body with its stiffnesses capped (axial_stiffness_cap_N_per_m)
        for balls of the bolt's diameter in a slab of this thickness (m)."""
        b = self.scaled_body()
        if self.axial_stiffness_cap_N_per_m is None:
            return b
        k = b.contact_normal_stiffness_N_per_m(0.5 * self.bolt_diameter_m, slab_thickness_m)
        cap = self.axial_stiffness_cap_N_per_m * slab_thickness_m / UNIT_THICKNESS_M
        if k <= cap:
            return b
        f = cap / k
        return dataclasses.replace(
            b, particle_normal_stiffness_N_per_m=f * b.particle_normal_stiffness_N_per_m,
            particle_shear_stiffness_N_per_m=f * b.particle_shear_stiffness_N_per_m,
            bond_normal_stiffness_N_per_m3=f * b.bond_normal_stiffness_N_per_m3,
            bond_shear_stiffness_N_per_m3=f * b.bond_shear_stiffness_N_per_m3)

    def scaled_interface(self) -> InterfaceParameters:
        """The interface with stiffnesses and cohesion times row_factor (friction kept:
        the row's normal force is scaled with its stiffness)."""
        f = self.row_factor
        i = self.interface
        return dataclasses.replace(
            i, normal_stiffness_N_per_m3=f * i.normal_stiffness_N_per_m3,
            shear_stiffness_N_per_m3=f * i.shear_stiffness_N_per_m3,
            cohesion_Pa=f * i.cohesion_Pa)


@dataclass(frozen=True)
class StageControl:
    """How the stages run.

    damping (-): NewtonIntegrator local damping (PFC's default 0.7 for static problems).
    timestep_safety (-): O.dt over the scene's stable limit (``common.guards``).
    geostatic: equilibrium under gravity; also sigma_v at mid-depth within
        geostatic_stress_tolerance (-) of rho g h.
    release_time_per_unit_s (s): simulated time over which lambda would go from 0 to 1
        at the release's constant rate (each stage ramps its share at that rate); in time,
        not steps, so that a change of time step keeps the loading rate. 12 s is about
        five periods of the domain's fundamental vertical mode (2.6 s).
    stage_equilibrium: criterion after the release to lambda_install (before the bolts).
    final_equilibrium: criterion at lambda = 1, the state that is measured (``settling``:
        the rock mass's ratio, the wall's speed and the bolts' ratio, within a budget of
        simulated time that every case shares).
    record_every_steps (-): steps between records of the release curve.
    """
    damping: float = 0.7
    timestep_safety: float = 0.5
    geostatic: EquilibriumCriterion = EquilibriumCriterion(
        max_unbalanced_ratio=1e-3, check_every_steps=1000, min_steps=5000, max_steps=200_000)
    geostatic_stress_tolerance: float = 0.05
    release_time_per_unit_s: float = 12.0
    stage_equilibrium: EquilibriumCriterion = EquilibriumCriterion(
        max_unbalanced_ratio=1e-2, check_every_steps=500, max_steps=40_000)
    final_equilibrium: SettlingCriterion = SettlingCriterion()
    record_every_steps: int = 200

    def __post_init__(self):
        require_non_negative("damping", self.damping, "(-)")
        if self.damping >= 1.0:
            raise ValueError(f"damping must be < 1 (-), got {self.damping!r}")
        require_positive("timestep_safety", self.timestep_safety, "(-)")
        require_positive("geostatic_stress_tolerance", self.geostatic_stress_tolerance, "(-)")
        require_positive("release_time_per_unit_s", self.release_time_per_unit_s, "s")
        require_at_least("record_every_steps", self.record_every_steps, 1, "(steps)")


@dataclass(frozen=True)
class TunnelCase:
    """One tunnel case: the ground, the opening, the bolts (None: no support).

    material: calibrated rock (data/materials/<name>.json).
    bulk_density_kg_m3 (kg/m^3): the rock's density (Table 2).
    gravity_m_per_s2 (m/s^2).
    hydrostatic_stress_Pa (Pa): None for the geostatic ground under gravity; a value for
        the closed-form check: no gravity, this stress on all four sides (K0 = 1), the
        tunnel at the domain's centre.
    release_pause_lambda (-): where the release pauses and cycles to the stage criterion
        (``StageControl.stage_equilibrium``) before it goes on to lambda = 1. With bolts it
        is their lambda_install (None, or that value); without, None pauses at
        LAMBDA_INSTALL, and a value lets an unsupported case follow the path of a bolted
        case installed there, its like-for-like reference.
    """
    geometry: TunnelGeometry = field(default_factory=TunnelGeometry.paper)
    bolts: BoltPattern | None = field(default_factory=BoltPattern)
    material: str = "tunnel_rock"
    bulk_density_kg_m3: float = _table2("rock", "density")
    gravity_m_per_s2: float = 9.81
    hydrostatic_stress_Pa: float | None = None
    control: StageControl = StageControl()
    name: str = "case"
    release_pause_lambda: float | None = None

    def __post_init__(self):
        require_positive("bulk_density_kg_m3", self.bulk_density_kg_m3, "kg/m^3")
        require_non_negative("gravity_m_per_s2", self.gravity_m_per_s2, "m/s^2")
        if self.hydrostatic_stress_Pa is not None:
            require_positive("hydrostatic_stress_Pa", self.hydrostatic_stress_Pa, "Pa")
        if not self.name or any(c in self.name for c in "/ "):
            raise ValueError(f"name must be a file-name-safe word, got {self.name!r}")
        lam = self.release_pause_lambda
        if lam is not None:
            if not (isinstance(lam, (int, float)) and 0.0 <= lam <= 1.0):
                raise ValueError(f"release_pause_lambda must be in [0, 1] (-), got {lam!r}")
            if self.bolts is not None and lam != self.bolts.lambda_install:
                raise ValueError(f"release_pause_lambda ({lam} -) must be the bolts' "
                                 f"lambda_install ({self.bolts.lambda_install} -) or None: "
                                 f"a bolted case pauses where its bolts go in")

    def pause_lambda(self) -> float:
        """Where the release pauses (-): the bolts' installation, or release_pause_lambda,
        or LAMBDA_INSTALL."""
        if self.bolts is not None:
            return self.bolts.lambda_install
        return LAMBDA_INSTALL if self.release_pause_lambda is None else self.release_pause_lambda

    def replace(self, **changes) -> "TunnelCase":
        return dataclasses.replace(self, **changes)

    def centre_depth_m(self) -> float:
        """Depth of the tunnel centre below the ground surface (m)."""
        return self.geometry.overburden_m + self.geometry.radius_m

    def hydrostatic_for_overburden(self) -> float:
        """p0 = rho g z at the tunnel centre's depth (Pa): the closed-form check's stress."""
        return self.bulk_density_kg_m3 * 9.81 * self.centre_depth_m()


def bolt_fits(pattern: BoltPattern, geometry: TunnelGeometry, centre_xy,
              domain_top_m: float) -> None:
    """ValueError if a bolt of the pattern would leave the domain (m)."""
    r = geometry.radius_m + pattern.start_offset_m
    for a in pattern.angles_deg():
        u = (math.cos(math.radians(a)), math.sin(math.radians(a)))
        x = centre_xy[0] + (r + pattern.length_m) * u[0]
        y = centre_xy[1] + (r + pattern.length_m) * u[1]
        margin = 2.0 * pattern.bolt_diameter_m
        if not (margin <= x <= geometry.domain_width_m - margin and margin <= y <=
                domain_top_m - margin):
            raise ValueError(f"the bolt at {a:.1f} deg, length_m {pattern.length_m} m, leaves "
                             f"the domain (its end at ({x:.2f}, {y:.2f}) m)")
