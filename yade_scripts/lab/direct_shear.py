"""The direct shear test of a bolted joint (Spang 1988; Weng et al. figures 8 and 9).

Set-up
  * Two blocks of bonded concrete (a calibrated material), each block_length x
    block_height, one above the other, packed with different seeds and bonded separately:
    a gap of shear_gap_m between them keeps bonds from forming across the shear plane,
    which is then an unbonded, unloaded joint (as two cast blocks).
  * One bolt of the bolt diameter, vertical through both blocks at their centre, from the
    bottom face of the lower block to the top face of the upper block, represented by
    ``method`` (``bolts.methods.BoltMethod``; default the PIM). Every method but (e) works
    here; (e) strengthened_zone is refused: its bolt is the zone's rock bonds, and no rock
    bond crosses the unbonded joint, so its bolt would stop at the shear plane.
  * Shear box: the lower block's bottom row and side columns are fixed; the upper block's
    top row and side columns are moved horizontally (the side columns stop 1.5 mean
    diameters short of the joint, the gap of a shear box) at shear_velocity_m_per_s (reached
    over ramp_steps), as a rigid box.

Measured
  * shear load: the force carried across the joint to the fixed box (its reaction along
    x), in the slab (N) and per metre of thickness. The moving box's own force carries
    the upper block's high-frequency vibration (+-10 N in the slab at 0.5 m/s); its
    running mean is compared with the reaction for the balance.
  * shear displacement of the box; cracks; the bolt's bonds (which broke, where).

Failure mode rule (``failure_mode``):
  * 'bolt sheared' when a bond of the bolt within 2 bolt diameters of the shear plane
    broke, 'bolt broken' when one broke elsewhere;
  * 'concrete crushed' when at least CRUSH_MIN_CRACKS cracks lie within
    CRUSH_ZONE_BOLT_DIAMETERS bolt diameters of where the bolt crosses the shear plane;
  * joined with ' + ' when both hold; 'none' when neither.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from ..analysis import force_balance

from ..common import scene
from ..bolts import methods
from ..bolts.body import BoltBodyParameters, bolt_bond_states
from ..bolts.bond_breakage import ParallelBondBreakage, unbreakable_by_force
from ..common.conventions import slab_thickness_m
from ..analysis.cracks import CrackRecorder
from ..common.guards import EnergyWatch, check_timestep, stable_timestep_s
from ..bolts.interface import Corrections, InterfaceParameters
from ..bolts.methods import BoltMethod, MethodOptions
from .result import LabResult
from ..rock.materials import load_material
from ..bolts.pim_engine import PimInterface, install_bolt
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from .control import DisplacementControl, run_displacement_controlled
from ..rock.specimen import Packing, SpecimenSpec, generate_packing
from ..common.validation import require_at_least, require_non_negative, require_positive

CRUSH_MIN_CRACKS = 5
"""Cracks near the bolt at the shear plane that count as crushed concrete (-)."""
CRUSH_ZONE_BOLT_DIAMETERS = 3.0
"""Radius of that zone, in bolt diameters (-)."""


@dataclass(frozen=True)
class DirectShearTest:
    """Inputs of one direct shear test (SI units, forces in the slab).

    material: calibrated concrete (data/materials/<name>.json); its particle size is used
        unless mean_diameter_m (m) is given.
    seeds: packing seeds of the lower and upper block (-).
    bolt_density_scale (-): mass scaling of the bolt balls (1 = none).
    max_displacement_m (m): the shear stops here at the latest, or once the load has
        fallen below stop_fraction (-) of its peak after it, beyond min_displacement_m (m).
    ramp_steps (-): steps over which the box reaches its speed (the upper block's inertia
        must not load the bolt).
    steps_after_bolt_break (-): the test ends this many steps after a bolt bond breaks
        (the broken bolt's pieces are not separate bolts for the PIM).
    bonds_break_on_moment: the bolt's bonds break as PFC's parallel bonds, on the normal
        force with the bending moment (``bolts.bond_breakage``), instead of CohFrict's
        force-only rule.
    method: the bolt representation (``bolts.methods.BoltMethod`` or its name; not
        strengthened_zone, module docstring); method_options: its settings
        (``bolts.methods.MethodOptions``).
    """
    material: str = "concrete_shear"
    block_length_m: float = 0.100
    block_height_m: float = 0.050
    mean_diameter_m: float | None = None
    seeds: tuple = (1, 2)
    shear_gap_m: float = 2e-4
    bolt_diameter_m: float = 0.008
    interface: InterfaceParameters = field(
        default_factory=lambda: InterfaceParameters.paper_lab("shear"))
    body: BoltBodyParameters = field(default_factory=lambda: BoltBodyParameters.paper_lab(
        "shear"))
    corrections: Corrections = Corrections()
    bolt_density_scale: float = 1.0
    shear_velocity_m_per_s: float = 0.5
    ramp_steps: int = 20000
    min_displacement_m: float = 0.002
    steps_after_bolt_break: int = 4000
    max_displacement_m: float = 0.030
    stop_fraction: float = 0.5
    damping: float = 0.2
    timestep_safety: float = 0.5
    record_every_steps: int = 200
    crack_every_steps: int = 2000
    bonds_break_on_moment: bool = False
    method: BoltMethod = BoltMethod.PIM
    method_options: MethodOptions = MethodOptions()

    def __post_init__(self):
        object.__setattr__(self, "method", BoltMethod.of(self.method))
        if self.method is BoltMethod.STRENGTHENED_ZONE:
            raise ValueError("method 'strengthened_zone' cannot bolt a joint: its bolt is the "
                             "zone's rock bonds, and no rock bond crosses the unbonded shear "
                             "plane (module docstring)")
        for name, unit in (("block_length_m", "m"), ("block_height_m", "m"),
                           ("shear_gap_m", "m"), ("bolt_diameter_m", "m"),
                           ("bolt_density_scale", "(-)"), ("shear_velocity_m_per_s", "m/s"),
                           ("max_displacement_m", "m"), ("stop_fraction", "(-)"),
                           ("timestep_safety", "(-)")):
            require_positive(name, getattr(self, name), unit)
        require_non_negative("damping", self.damping, "(-)")
        if self.mean_diameter_m is not None:
            require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        self.control()  # ramp_steps, record_every_steps, crack_every_steps (steps)
        require_at_least("steps_after_bolt_break", self.steps_after_bolt_break, 0, "(steps)")
        if len(self.seeds) != 2:
            raise ValueError(f"seeds must give the lower and upper block's seed, got "
                             f"{self.seeds!r}")
        if not self.bolt_diameter_m < 0.5 * self.block_length_m:
            raise ValueError(f"bolt_diameter_m ({self.bolt_diameter_m} m) must be below half "
                             f"the block_length_m ({self.block_length_m} m)")

    def replace(self, **changes) -> "DirectShearTest":
        return dataclasses.replace(self, **changes)

    def control(self) -> DisplacementControl:
        """The shear: the upper box at shear_velocity_m_per_s; stops after the peak once
        the load is below stop_fraction of it beyond 1.1 times the peak's displacement and
        min_displacement_m, or steps_after_bolt_break after a bolt bond broke."""
        return DisplacementControl(self.shear_velocity_m_per_s, self.ramp_steps,
                                   self.record_every_steps, self.crack_every_steps,
                                   self.max_displacement_m, self.stop_fraction, 1.1,
                                   self.min_displacement_m)


@dataclass
class DirectShearResult(LabResult):
    """curve: iter, time_s, displacement_m, shear_N (fixed box), box_force_N."""
    broken_bonds_y_m: list  # height of each broken bolt bond (m)
    bolt_bonds: list        # every bond of the bolt: {'y_m', 'intact'}, bottom to top
    shear_plane_y_m: float

    def details(self) -> dict:
        return {"broken_bolt_bonds_y_mm": [round(y * 1e3, 2) for y in self.broken_bonds_y_m],
                "shear_plane_y_mm": self.shear_plane_y_m * 1e3}


def _block_packings(test: DirectShearTest, material, d):
    """The lower and upper block's packings; the upper one's offset (m)."""
    L, H = test.block_length_m, test.block_height_m
    packings = [generate_packing(SpecimenSpec(width_m=L, height_m=H, mean_diameter_m=d,
                                              size_ratio=material.size_ratio, seed=int(seed)))
                for seed in test.seeds]
    return packings, (0.0, H + test.shear_gap_m)


def _stacked(lower: Packing, upper: Packing, offset_m) -> Packing:
    """The two blocks as one packing (the lower first), for the methods' scene builder: the
    same particles at the same places (the offset added as add_bonded_rock adds it)."""
    spec = dataclasses.replace(lower.spec, height_m=lower.spec.height_m + offset_m[1])
    centres = np.vstack([lower.centres_m, upper.centres_m + np.asarray(offset_m, float)])
    return Packing(spec, centres, np.concatenate([lower.radii_m, upper.radii_m]),
                   max(lower.iterations, upper.iterations),
                   max(lower.mean_overlap_ratio, upper.mean_overlap_ratio),
                   max(lower.max_overlap_ratio, upper.max_overlap_ratio),
                   lower.floaters_removed + upper.floaters_removed)


def _scene_pim(test, material, d, t, watch):
    """(a), (b): the test's own sequence, as before methods reached it (bit for bit)."""
    from yade import O
    packings, offset = _block_packings(test, material, d)
    blocks = [list(add_bonded_rock(packings[0], material)),
              list(add_bonded_rock(packings[1], material, offset_m=offset))]
    corrections = test.corrections if test.method is BoltMethod.PIM else Corrections.none()
    pim = PimInterface(test.interface, t, corrections)
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packings[0]),
                                     damping=test.damping, after_interactions=[pim.engine()],
                                     after_newton=[watch.engine()])
    return pim, blocks


def _scene_other(test, material, d, t, watch, body, x, top):
    """(c), (d): the methods' scene builder on the two blocks stacked (it bonds and sets
    the time step; the caller holds the boxes and sets it again)."""
    packings, offset = _block_packings(test, material, d)
    coupling, (bolt,), rock = methods.build_scene(
        test.method, packing=_stacked(packings[0], packings[1], offset), rock=material,
        bolts=(((x, 0.0), (x, top)),), bolt_diameter_m=test.bolt_diameter_m, body=body,
        interface=test.interface, slab_thickness_m=t, corrections=test.corrections,
        damping=test.damping, timestep_safety=test.timestep_safety,
        after_newton=[watch.engine()], options=test.method_options)
    from yade import O
    plane = offset[1] - 0.5 * test.shear_gap_m
    blocks = [[i for i in rock if O.bodies[i].state.pos[1] < plane],
              [i for i in rock if O.bodies[i].state.pos[1] >= plane]]
    return coupling, bolt, blocks


def build(test: DirectShearTest):
    """Build the scene (O.reset() first); returns a dict of its parts."""
    from yade import O
    O.reset()
    material = load_material(test.material)
    d = test.mean_diameter_m or material.mean_diameter_m
    L, H = test.block_length_m, test.block_height_m
    plane = H + 0.5 * test.shear_gap_m
    top = 2 * H + test.shear_gap_m
    t = slab_thickness_m(d)
    watch = EnergyWatch(max_kinetic_energy_J=10.0, period=500)
    body = test.body.with_density_scale(test.bolt_density_scale)
    if test.bonds_break_on_moment:
        body, sigma_c, tau_c = unbreakable_by_force(body)
    x = 0.5 * L
    if test.method.uses_pim:
        pim, blocks = _scene_pim(test, material, d, t, watch)
        bolt = install_bolt(pim, (x, 0.0), (x, top), test.bolt_diameter_m, body)
    else:
        pim, bolt, blocks = _scene_other(test, material, d, t, watch, body, x, top)
    rock = blocks[0] + blocks[1]
    breakage = None
    if test.bonds_break_on_moment:
        breakage = ParallelBondBreakage([bolt], sigma_c, tau_c, t)
        O.engines = O.engines[:-1] + [breakage.engine()] + O.engines[-1:]

    def edge(ids, y_edge):
        out = []
        for i in ids:
            b = O.bodies[i]
            p, r = b.state.pos, b.shape.radius
            side = p[0] - r < 0.5 * d or p[0] + r > L - 0.5 * d
            # The box's sides stop short of the joint (a shear box's gap): particles of
            # the two boxes must not grind past each other at the shear plane.
            clear_of_joint = abs(p[1] - plane) > 1.5 * d
            if abs(p[1] - y_edge) < r + 0.5 * d - 1e-12 or (side and clear_of_joint):
                out.append(i)
        return out
    fixed = edge(blocks[0], 0.0)
    moving = edge(blocks[1], top)
    for i in fixed + moving:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    if test.method.uses_pim:
        bond_and_set_timestep(pim, test.timestep_safety)
    else:
        # Bonded by the builder; the boxes now held do not limit the step (guards).
        O.dt = stable_timestep_s(pim, test.timestep_safety)
        check_timestep(O.dt, pim)
    cracks = methods.crack_recorder(pim, rock)
    bolt_y0 = {i: O.bodies[i].state.pos[1] for i in bolt.ball_ids}
    return dict(pim=pim, bolt=bolt, rock=rock, fixed=fixed, bolt_y0=bolt_y0, moving=moving, cracks=cracks,
                watch=watch, slab_thickness_m=t, mean_diameter_m=d, shear_plane_y_m=plane,
                axis_x_m=x)


def run_direct_shear(test: DirectShearTest) -> DirectShearResult:
    """Build, shear and measure one direct shear test."""
    from yade import O
    started = time.time()
    parts = build(test)
    moving, fixed = parts["moving"], parts["fixed"]
    x0 = np.array([O.bodies[i].state.pos[0] for i in moving])
    state = {}

    def drive(v):
        for i in moving:
            O.bodies[i].state.vel = (v, 0.0, 0.0)

    def measure():
        box = -sum(O.forces.f(i)[0] for i in moving)
        load = sum(O.forces.f(i)[0] for i in fixed)
        disp = O.bodies[moving[0]].state.pos[0] - x0[0]
        return load, disp, (O.iter, O.time, disp, load, box)

    def bolt_broke_a_while_ago():
        # The PIM treats a bolt as one chain: a broken bolt's pieces are not modelled
        # apart, so the test ends shortly after the first bolt bond breaks.
        if state.get("broken_at") is None and not all(
                ok for *_, ok in bolt_bond_states(parts["bolt"])):
            state["broken_at"] = O.iter
        return state.get("broken_at") is not None and \
            O.iter - state["broken_at"] >= test.steps_after_bolt_break

    rows = run_displacement_controlled(test.control(), drive=drive, measure=measure,
                                       cracks=parts["cracks"], watch=parts["watch"],
                                       extra_stop=bolt_broke_a_while_ago)
    parts["cracks"].snapshot()
    data = np.array(rows)
    curve = {k: data[:, j] for j, k in enumerate(
        ("iter", "time_s", "displacement_m", "shear_N", "box_force_N"))}
    k = int(np.argmax(curve["shear_N"]))
    peak = float(curve["shear_N"][k])
    y0 = parts["bolt_y0"]
    bonds = [{"y_m": 0.5 * (y0[a] + y0[b]), "intact": intact}
             for a, b, intact in bolt_bond_states(parts["bolt"])]
    broken_y = [b["y_m"] for b in bonds if not b["intact"]]
    cracks = parts["cracks"].cracks()
    return DirectShearResult(
        curve=curve, peak_N=peak, displacement_at_peak_m=float(curve["displacement_m"][k]),
        slab_thickness_m=parts["slab_thickness_m"], cracks=cracks, broken_bonds_y_m=broken_y,
        bolt_bonds=bonds,
        shear_plane_y_m=parts["shear_plane_y_m"],
        failure_mode=failure_mode(test, parts, cracks, broken_y),
        # The moving box's force vibrates with the upper block: compare its mean.
        balance_error=force_balance.gap_of_means(curve["shear_N"], curve["box_force_N"],
                                                 curve["shear_N"], min_records=15),
        particles=len(parts["rock"]),
        steps=O.iter, dt_s=O.dt, wall_s=time.time() - started)


def failure_mode(test: DirectShearTest, parts, cracks, broken_y) -> str:
    """The module's rule, from the broken bolt bonds and the cracks."""
    plane = parts["shear_plane_y_m"]
    modes = []
    if broken_y:
        near = any(abs(y - plane) <= 2.0 * test.bolt_diameter_m for y in broken_y)
        modes.append("bolt sheared" if near else "bolt broken")
    zone = CRUSH_ZONE_BOLT_DIAMETERS * test.bolt_diameter_m
    n = int(np.sum(np.hypot(cracks["x_m"] - parts["axis_x_m"], cracks["y_m"] - plane) <= zone))
    if n >= CRUSH_MIN_CRACKS:
        modes.append("concrete crushed")
    return " + ".join(modes) if modes else "none"
