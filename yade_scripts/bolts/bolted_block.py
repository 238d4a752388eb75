"""A bonded rock block with bolts laid over it: the scene the tests, the demo and the
benchmark compose from specimen, rock, bolt and PIM engine."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..common import scene
from .body import BoltBodyParameters
from ..common.conventions import slab_thickness_m
from .interface import Corrections, InterfaceParameters
from ..rock.materials import CpmParams
from .pim_engine import PimInterface, install_bolt
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from ..rock.specimen import SpecimenSpec, generate_packing

# A generic sandstone-like bonded rock for scenes that are not about the rock itself;
# studies of real materials load calibrated ones (materials.load_material).
GENERIC_ROCK = CpmParams(young_Pa=2e9, ks_over_kn=0.3, friction_angle_deg=30.0,
                         sigma_t_Pa=2e6, eps_crack_onset=5e-4, rel_ductility=10.0,
                         density_kg_m3=2600.0)


@dataclass(frozen=True)
class BoltedBlock:
    """A rectangular bonded block [0, width] x [0, height] (m) with straight bolts.

    rock: CpmParams, or a calibrated material (materials.CalibratedMaterial).
    bolts: ((x0, y0), (x1, y1)) end points of each bolt (m).
    """
    width_m: float = 10.0
    height_m: float = 6.0
    mean_diameter_m: float = 0.5
    size_ratio: float = 1.5
    seed: int = 1
    rock: CpmParams = GENERIC_ROCK
    bolts: tuple = (((1.0, 3.0), (9.0, 3.0)),)
    bolt_diameter_m: float = 0.3
    body: BoltBodyParameters = field(default_factory=BoltBodyParameters.paper_tunnel)
    interface: InterfaceParameters = field(default_factory=InterfaceParameters.paper_tunnel)
    corrections: Corrections = Corrections()
    damping: float = 0.2
    timestep_safety: float = 0.5


def build_bolted_block(spec: BoltedBlock, after_newton=()):
    """Build the scene (O.reset() first); returns (pim, bolts, rock_ids).

    Every input is validated (parameters, bolt coordinates) before the first step; the
    block is bonded, then O.dt is set to timestep_safety times the scene's stable limit,
    interface springs included, and checked.
    """
    from yade import O
    O.reset()
    packing = generate_packing(SpecimenSpec(width_m=spec.width_m, height_m=spec.height_m,
                                            mean_diameter_m=spec.mean_diameter_m,
                                            size_ratio=spec.size_ratio, seed=spec.seed))
    rock_ids = add_bonded_rock(packing, spec.rock)
    pim = PimInterface(spec.interface, slab_thickness_m(spec.mean_diameter_m),
                       spec.corrections)
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=spec.damping, after_interactions=[pim.engine()],
                                     after_newton=list(after_newton))
    bolts = [install_bolt(pim, start, end, spec.bolt_diameter_m, spec.body)
             for start, end in spec.bolts]
    bond_and_set_timestep(pim, spec.timestep_safety)
    return pim, bolts, rock_ids
