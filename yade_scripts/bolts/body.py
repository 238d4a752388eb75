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

    The balls have the bolt's diameter; their count is the axis length over the diameter,
    rounded down (at least 2), their centres evenly spaced from start + R to end - R, so
    neighbours touch or leave a gap below one diameter / (count - 1). Bonds are created at
    once, at zero force.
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
    # Neighbours touch or leave a small gap, never overlap: a broken fragile bond leaves a
    # plain frictional contact that would push overlapping balls apart violently.
    count = max(2, int(math.floor(length / diameter + 1e-9)))
    t = np.array([end[0] - start[0], end[1] - start[1]]) / length
    first = np.array(start) + radius * t
    last = np.array(end) - radius * t
    centres = first + (last - first) * (np.arange(count)[:, None] / (count - 1))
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
