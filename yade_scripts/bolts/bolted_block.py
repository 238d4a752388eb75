"""A bonded rock block with bolts: the scene the tests, the demo and the benchmark compose
from specimen, rock, bolt and its coupling to the rock. The coupling is the PIM engine by
default (bolts laid over the rock); ``method`` picks another of ``methods.BoltMethod``."""
from __future__ import annotations

from dataclasses import dataclass, field

from .body import BoltBodyParameters
from ..common.conventions import slab_thickness_m
from .interface import Corrections, InterfaceParameters
from .methods import BoltMethod, MethodOptions, build_scene
from ..rock.materials import CpmParams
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
    method: how the bolts are represented (``methods.BoltMethod`` or its name; default the
        PIM with its corrections, ``corrections``); method_options: the settings of the
        methods that have any (``methods.MethodOptions``).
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
    method: BoltMethod = BoltMethod.PIM
    method_options: MethodOptions = MethodOptions()

    def __post_init__(self):
        object.__setattr__(self, "method", BoltMethod.of(self.method))


def build_bolted_block(spec: BoltedBlock, after_newton=()):
    """Build the scene (O.reset() first); returns (coupling, bolts, rock_ids).

    Every input is validated (parameters, bolt coordinates) before the first step; the
    block is bonded, then O.dt is set to timestep_safety times the scene's stable limit,
    interface springs included, and checked. coupling is the PimInterface for the PIM
    methods (a), (b), else the method's coupling (``methods.build_scene``).
    """
    from yade import O
    O.reset()
    packing = generate_packing(SpecimenSpec(width_m=spec.width_m, height_m=spec.height_m,
                                            mean_diameter_m=spec.mean_diameter_m,
                                            size_ratio=spec.size_ratio, seed=spec.seed))
    return build_scene(spec.method, packing=packing, rock=spec.rock, bolts=spec.bolts,
                       bolt_diameter_m=spec.bolt_diameter_m, body=spec.body,
                       interface=spec.interface,
                       slab_thickness_m=slab_thickness_m(spec.mean_diameter_m),
                       corrections=spec.corrections, damping=spec.damping,
                       timestep_safety=spec.timestep_safety, after_newton=after_newton,
                       options=spec.method_options)
