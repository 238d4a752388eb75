"""The bolt body: a chain of bonded balls laid over the rock.

The bolt is a straight chain of balls of the bolt's diameter, bonded to their neighbours
with YADE's cohesive-frictional law with moment transfer (CohFrictMat,
Ig2_Sphere_Sphere_ScGeom6D, Law2_ScGeom6D_CohFrictPhys_CohesionMoment), which stands for
PFC's parallel bonds. It is laid on top of the rock: no rock particle is removed or moved,
and bolt-rock pairs never become YADE interactions (``scene.BOLT_GROUP``); the PIM engine
(pim_engine.py) alone couples them.

Mapping of the paper's PFC2D bolt parameters (disks of 1 m thickness) onto the slab of
thickness t (conventions.py), for balls of radius R:

* contact stiffness (N/m):   k_n = (k_n,ball / 2) * t / 1 m + k_n,pb * A_pb,  A_pb = 2 R t
  (two ball springs in series, as in PFC's linear model, plus the parallel bond); likewise k_s.
  CohFrict makes k_n = E R and k_s = nu E R for equal balls: E = k_n / R, nu = k_s / k_n.
* bond strengths: tensile force limit sigma_c * A_pb, shear force limit tau_c * A_pb.
  CohFrict's adhesions are C * R^2, so C_n = sigma_c A_pb / R^2, C_s = tau_c A_pb / R^2.
* bending stiffness: k_n,pb * I with I = (2R)^3 t / 12; CohFrict's k_r = alpha_r k_s R^2.
* bending strength: CohFrict has no moment-breaking criterion (PFC's sigma = F/A + M R/I);
  bending stays elastic and a bond breaks on its tensile or shear force (brittle, as the
  paper's bolt). This is a known difference, stated here once.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..common.conventions import PLANAR_BLOCKED_DOFS, UNIT_THICKNESS_M
from ..common.paper_data import lab_parameters, tunnel_parameters
from ..common.scene import BOLT_GROUP
from ..common.validation import require_point, require_positive


@dataclass(frozen=True)
class BoltBodyParameters:
    """The six bolt body micro-parameters of the paper (PFC2D values) and the density.

    particle_normal_stiffness_N_per_m, particle_shear_stiffness_N_per_m: ball stiffnesses
        of PFC2D's linear model (N/m, for a 1 m thick disk).
    bond_normal_stiffness_N_per_m3, bond_shear_stiffness_N_per_m3: parallel bond
        stiffness per area (N/m^3).
    bond_normal_strength_Pa, bond_shear_strength_Pa: parallel bond strengths (Pa).
    density_kg_per_m3: density of the balls (kg/m^3).
    """

    particle_normal_stiffness_N_per_m: float
    particle_shear_stiffness_N_per_m: float
    bond_normal_stiffness_N_per_m3: float
    bond_shear_stiffness_N_per_m3: float
    bond_normal_strength_Pa: float
    bond_shear_strength_Pa: float
    density_kg_per_m3: float = 2800.0

    def __post_init__(self):
        for name, unit in (("particle_normal_stiffness_N_per_m", "N/m"),
                           ("particle_shear_stiffness_N_per_m", "N/m"),
                           ("bond_normal_stiffness_N_per_m3", "N/m^3"),
                           ("bond_shear_stiffness_N_per_m3", "N/m^3"),
                           ("bond_normal_strength_Pa", "Pa"),
                           ("bond_shear_strength_Pa", "Pa"),
                           ("density_kg_per_m3", "kg/m^3")):
            require_positive(f"bolt body {name}", getattr(self, name), unit)

    @classmethod
    def from_table(cls, v: dict) -> "BoltBodyParameters":
        b = "bolt_body"
        return cls(particle_normal_stiffness_N_per_m=v[(b, "particle_normal_stiffness")],
                   particle_shear_stiffness_N_per_m=v[(b, "particle_shear_stiffness")],
                   bond_normal_stiffness_N_per_m3=v[(b, "parallel_bond_normal_stiffness")],
                   bond_shear_stiffness_N_per_m3=v[(b, "parallel_bond_shear_stiffness")],
                   bond_normal_strength_Pa=v[(b, "parallel_bond_normal_strength")],
                   bond_shear_strength_Pa=v[(b, "parallel_bond_shear_strength")],
                   density_kg_per_m3=v[(b, "density")])

    @classmethod
    def paper_lab(cls, test: str) -> "BoltBodyParameters":
        return cls.from_table(lab_parameters(test))

    @classmethod
    def paper_tunnel(cls) -> "BoltBodyParameters":
        return cls.from_table(tunnel_parameters())

    def with_density_scale(self, scale: float) -> "BoltBodyParameters":
        """Mass scaling (-): the same body with its density times scale (1 = none)."""
        require_positive("bolt density scale", scale, "(-)")
        return self if scale == 1.0 else dataclasses.replace(
            self, density_kg_per_m3=self.density_kg_per_m3 * scale)

    # --- derived quantities of the YADE bond between two balls of radius R in a slab t ---
    def bond_area_m2(self, radius_m: float, slab_thickness_m: float) -> float:
        return 2.0 * radius_m * slab_thickness_m

    def contact_normal_stiffness_N_per_m(self, radius_m, slab_thickness_m) -> float:
        return (0.5 * self.particle_normal_stiffness_N_per_m * slab_thickness_m / UNIT_THICKNESS_M
                + self.bond_normal_stiffness_N_per_m3 * self.bond_area_m2(radius_m,
                                                                            slab_thickness_m))

    def contact_shear_stiffness_N_per_m(self, radius_m, slab_thickness_m) -> float:
        return (0.5 * self.particle_shear_stiffness_N_per_m * slab_thickness_m / UNIT_THICKNESS_M
                + self.bond_shear_stiffness_N_per_m3 * self.bond_area_m2(radius_m,
                                                                           slab_thickness_m))

    def derived(self, radius_m: float, slab_thickness_m: float) -> dict:
        """The YADE values these six PFC2D values become for balls of radius_m in a slab of
        slab_thickness_m (SI units; the mapping of the module docstring)."""
        r, t = radius_m, slab_thickness_m
        kn = self.contact_normal_stiffness_N_per_m(r, t)
        ks = self.contact_shear_stiffness_N_per_m(r, t)
        area = self.bond_area_m2(r, t)
        inertia = (2.0 * r) ** 3 * t / 12.0
        mass = self.density_kg_per_m3 * 4.0 / 3.0 * math.pi * r ** 3
        return {"contact_normal_stiffness_N_per_m": kn, "contact_shear_stiffness_N_per_m": ks,
                "cohfrict_young_Pa": kn / r, "cohfrict_poisson": ks / kn,
                "bond_area_m2": area, "bond_tensile_force_N": self.bond_normal_strength_Pa * area,
                "bond_shear_force_N": self.bond_shear_strength_Pa * area,
                "bending_stiffness_N_m_per_rad": self.bond_normal_stiffness_N_per_m3 * inertia,
                "axial_stiffness_EA_N": kn * 2.0 * r, "ball_mass_kg": mass,
                "timestep_limit_s": math.sqrt(mass / kn),
                "pwave_timestep_s": r / math.sqrt((kn / r) / self.density_kg_per_m3)}

    def describe(self, radius_m: float, slab_thickness_m: float) -> str:
        """The derived YADE values, one per line with its unit and where it comes from."""
        d = self.derived(radius_m, slab_thickness_m)
        r, t = radius_m, slab_thickness_m
        lines = [f"bolt body, balls of radius {r:g} m in a slab {t:g} m thick (CohFrict):",
                 f"  contact normal stiffness  {d['contact_normal_stiffness_N_per_m']:.4g} N/m"
                 "  (k_n,ball / 2 * t / 1 m + k_n,pb * 2 R t)",
                 f"  contact shear stiffness   {d['contact_shear_stiffness_N_per_m']:.4g} N/m",
                 f"  CohFrictMat young         {d['cohfrict_young_Pa']:.4g} Pa (k_n / R), "
                 f"poisson {d['cohfrict_poisson']:.4g} (k_s / k_n)",
                 f"  axial stiffness EA        {d['axial_stiffness_EA_N']:.4g} N (k_n * 2 R)",
                 f"  bond tensile force limit  {d['bond_tensile_force_N']:.4g} N "
                 "(sigma_c * 2 R t)",
                 f"  bond shear force limit    {d['bond_shear_force_N']:.4g} N (tau_c * 2 R t)",
                 f"  bending stiffness         {d['bending_stiffness_N_m_per_rad']:.4g} N m/rad"
                 " (k_n,pb * (2R)^3 t / 12)",
                 f"  ball mass                 {d['ball_mass_kg']:.4g} kg",
                 f"  time step limit           {d['timestep_limit_s']:.4g} s (sqrt(m / k_n)); "
                 f"P-wave {d['pwave_timestep_s']:.4g} s"]
        return "\n".join(lines)

    @classmethod
    def from_steel(cls, bar_diameter_m: float, *, youngs_modulus_Pa: float = 200e9,
                   yield_strength_Pa: float = 420e6, out_of_plane_spacing_m: float = 1.0,
                   ball_diameter_m: float = 0.3, poissons_ratio: float = 0.3,
                   density_kg_per_m3: float = 7850.0) -> "BoltBodyParameters":
        """A bolt body (PFC2D values, per 1 m of thickness) of steel bars of bar_diameter_m
        every out_of_plane_spacing_m along the tunnel, for 2D balls of ball_diameter_m:
        axial stiffness E A_s / s, tensile and shear force limits f_y A_s / s and
        f_y A_s / (s sqrt 3) (von Mises), the bars' mass per length; the ball springs carry
        a thousandth of the stiffness (the bond carries the rest, as PFC's parallel bond)."""
        for name, value, unit in (("bar_diameter_m", bar_diameter_m, "m"),
                                  ("youngs_modulus_Pa", youngs_modulus_Pa, "Pa"),
                                  ("yield_strength_Pa", yield_strength_Pa, "Pa"),
                                  ("out_of_plane_spacing_m", out_of_plane_spacing_m, "m"),
                                  ("ball_diameter_m", ball_diameter_m, "m"),
                                  ("density_kg_per_m3", density_kg_per_m3, "kg/m^3")):
            require_positive(f"steel bolt {name}", value, unit)
        area_per_m = math.pi * bar_diameter_m ** 2 / 4.0 / out_of_plane_spacing_m  # m^2/m
        d = ball_diameter_m
        k_contact = youngs_modulus_Pa * area_per_m * UNIT_THICKNESS_M / d  # N/m, 1 m thick
        bond_share = 1.0 - 1e-3
        k_pb = bond_share * k_contact / (d * UNIT_THICKNESS_M)               # over A = d * 1 m
        k_ball = 2.0 * (1.0 - bond_share) * k_contact                        # two in series
        shear = 1.0 / (2.0 * (1.0 + poissons_ratio))
        sigma = yield_strength_Pa * area_per_m / d
        r = 0.5 * d
        ball_density = density_kg_per_m3 * area_per_m * UNIT_THICKNESS_M * d / (
            4.0 / 3.0 * math.pi * r ** 3)
        return cls(particle_normal_stiffness_N_per_m=k_ball,
                   particle_shear_stiffness_N_per_m=shear * k_ball,
                   bond_normal_stiffness_N_per_m3=k_pb, bond_shear_stiffness_N_per_m3=shear * k_pb,
                   bond_normal_strength_Pa=sigma, bond_shear_strength_Pa=sigma / math.sqrt(3.0),
                   density_kg_per_m3=ball_density)

    def cohfrict_material(self, radius_m: float, slab_thickness_m: float):
        """The CohFrictMat that reproduces these bonds between balls of this radius."""
        from yade import wrapper as w
        kn = self.contact_normal_stiffness_N_per_m(radius_m, slab_thickness_m)
        ks = self.contact_shear_stiffness_N_per_m(radius_m, slab_thickness_m)
        area = self.bond_area_m2(radius_m, slab_thickness_m)
        inertia = (2.0 * radius_m) ** 3 * slab_thickness_m / 12.0
        return w.CohFrictMat(
            young=kn / radius_m, poisson=ks / kn, density=self.density_kg_per_m3,
            frictionAngle=math.atan(0.5), isCohesive=True, fragile=True,
            normalCohesion=self.bond_normal_strength_Pa * area / radius_m ** 2,
            shearCohesion=self.bond_shear_strength_Pa * area / radius_m ** 2,
            momentRotationLaw=True, etaRoll=-1.0, etaTwist=-1.0,
            alphaKr=self.bond_normal_stiffness_N_per_m3 * inertia / (ks * radius_m ** 2),
            alphaKtw=0.0, label="bolt_body")


@dataclass
class Bolt:
    """A bolt in the scene: its ball ids (start to end), radius and axis end points."""

    ball_ids: list
    radius_m: float
    start_m: tuple
    end_m: tuple
    body: BoltBodyParameters

    @property
    def length_m(self) -> float:
        return float(np.hypot(self.end_m[0] - self.start_m[0], self.end_m[1] - self.start_m[1]))

    @property
    def ball_spacing_m(self) -> float:
        return (self.length_m - 2.0 * self.radius_m) / (len(self.ball_ids) - 1)


def rock_extent():
    """(xmin, ymin, xmax, ymax) of the sphere bodies in the scene (m), bolts excluded."""
    from yade import O
    from yade import wrapper as w
    lo = np.array([np.inf, np.inf])
    hi = -lo
    for b in O.bodies:
        if b is None or not isinstance(b.shape, w.Sphere) or b.groupMask & BOLT_GROUP:
            continue
        p = np.array([b.state.pos[0], b.state.pos[1]])
        lo = np.minimum(lo, p - b.shape.radius)
        hi = np.maximum(hi, p + b.shape.radius)
    return (*lo, *hi)


def lay_bolt_balls(start_m, end_m, diameter_m: float, body: BoltBodyParameters,
                   slab_thickness_m: float) -> Bolt:
    """Create the bonded ball chain of one bolt from start to end (m), in the x-y plane.

    The balls have the bolt's diameter, at ``ball_centres``. Bonds are created at once,
    at zero force.
    """
    from yade import O, utils

    start = require_point("bolt start_m", start_m)[:2]
    end = require_point("bolt end_m", end_m)[:2]
    diameter = require_positive("bolt diameter_m", diameter_m, "m")
    radius = 0.5 * diameter
    length = math.hypot(end[0] - start[0], end[1] - start[1])
    if not length > diameter:
        raise ValueError(f"bolt length must exceed its diameter ({diameter} m): the bolt from "
                         f"{start} to {end} is {length} m long")
    # A bolt may stick out of the rock (a bolt head, a free length), but one that misses
    # the rock entirely is a mistake in its coordinates.
    xmin, ymin, xmax, ymax = rock_extent()
    along = np.linspace(0.0, 1.0, 200)[:, None]
    pts = np.array(start) + along * (np.array(end) - np.array(start))
    inside = ((pts[:, 0] >= xmin - radius) & (pts[:, 0] <= xmax + radius)
              & (pts[:, 1] >= ymin - radius) & (pts[:, 1] <= ymax + radius))
    if not inside.any():
        raise ValueError(f"bolt from start_m {start} to end_m {end} (m) lies outside the rock "
                         f"[{xmin:.4g}, {xmax:.4g}] x [{ymin:.4g}, {ymax:.4g}] m")
    centres = ball_centres(start, end, diameter)
    _refuse_overlap_with_other_bolts(centres, radius)
    material = body.cohfrict_material(radius, slab_thickness_m)
    O.materials.append(material)
    ids = []
    for c in centres:
        b = utils.sphere((float(c[0]), float(c[1]), 0.0), radius, material=material,
                         color=(0.8, 0.1, 0.1))
        b.groupMask = BOLT_GROUP
        b.state.blockedDOFs = PLANAR_BLOCKED_DOFS
        ids.append(O.bodies.append(b))
    _bond_chain(ids)
    return Bolt(ids, radius, tuple(start), tuple(end), body)


def ball_centres(start_m, end_m, diameter_m: float) -> np.ndarray:
    """Centres (n, 2) of a bolt's balls from start to end (m): the axis length over the
    diameter, rounded down (at least 2), evenly spaced from start + R to end - R. The one
    rule for a bolt's ball count, for every bolt method. Rounded down, neighbours touch or
    leave a small gap, never overlap: a broken fragile bond leaves a plain frictional
    contact that would push overlapping balls apart violently."""
    start, end = np.asarray(start_m[:2], float), np.asarray(end_m[:2], float)
    length = float(np.hypot(*(end - start)))
    radius = 0.5 * diameter_m
    count = max(2, int(math.floor(length / diameter_m + 1e-9)))
    t = (end - start) / length
    first, last = start + radius * t, end - radius * t
    return first + (last - first) * (np.arange(count)[:, None] / (count - 1))


def _refuse_overlap_with_other_bolts(centres, radius):
    """Balls of two bolts laid through each other would push apart at once: refuse."""
    from yade import O
    from yade import wrapper as w
    for b in O.bodies:
        if b is None or not isinstance(b.shape, w.Sphere) or not b.groupMask & BOLT_GROUP:
            continue
        p = np.array([b.state.pos[0], b.state.pos[1]])
        gap = np.hypot(*(centres - p).T) - (radius + b.shape.radius)
        if np.any(gap < 0):
            raise ValueError(f"bolt crosses or touches another bolt at ({p[0]:.4g}, {p[1]:.4g}) m:"
                             " bolts must not overlap (check start_m / end_m)")


def _bond_chain(ids):
    """Bond consecutive balls, at zero force in the laid position."""
    from yade import O, utils
    for a, b in zip(ids[:-1], ids[1:]):
        inter = utils.createInteraction(a, b)
        phys, geom = inter.phys, inter.geom
        ma = O.bodies[a].material
        r = O.bodies[a].shape.radius
        phys.cohesionBroken = False
        phys.initCohesion = False
        phys.normalAdhesion = ma.normalCohesion * r * r
        phys.shearAdhesion = ma.shearCohesion * r * r
        phys.unp = geom.penetrationDepth  # laid overlapping or touching: zero initial force
        phys.fragile = True
        phys.momentRotationLaw = True


def bolt_bond_states(bolt: Bolt):
    """Per bond of the chain: (ball a, ball b, intact?) in order along the bolt."""
    from yade import O
    out = []
    for a, b in zip(bolt.ball_ids[:-1], bolt.ball_ids[1:]):
        try:
            i = O.interactions[a, b]
        except IndexError:  # a broken fragile bond's interaction is removed
            i = None
        intact = bool(i is not None and i.isReal and not i.phys.cohesionBroken)
        out.append((a, b, intact))
    return out
