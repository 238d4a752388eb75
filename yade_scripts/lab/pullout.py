"""The pull-out test (Collins et al. 1989; Weng et al. figures 6 and 7) as a YADE scene.

Set-up
  * The bolt is represented by ``method`` (``bolts.methods.BoltMethod``; default the PIM
    with its corrections, the model of this package); the rest of the test is the same for
    every method.
  * A block of bonded concrete (a calibrated material, data/materials) of width x height,
    its top face at y = height. A bolt of the bolt diameter, laid vertically at the centre
    from the embedment depth below the top face to head_length_m above it.
  * Reaction boundary: the base row is fixed (a rigid floor), and the top row beyond
    plate_clear_radius_m from the bolt is held vertically (a bearing plate that leaves
    the cone free to form); both are free laterally only where stated (base: fixed).
  * Optional lateral confinement: a constant stress on the left and right faces, applied
    after the bolt is installed and held while the block settles, then during the pull.
  * The bolt's top ball is pulled up at pull_velocity_m_per_s, reached over ramp_steps
    (strengthened zone, which has no ball: the zone's head particles).

Measured
  * pull force: the interface's resistance (minus the sum along the pull of the PIM forces
    on the bolt; for the other methods, of every force from outside the bolt on its
    bodies), which the concrete carries; also the force on the pulled ball (it rings
    with the stiff bolt's axial vibration) and the supports' reaction, for the balance;
  * head displacement; cracks (cracks.py); interface contacts and their slip along the bolt;
    the bolt's bonds.
  * Forces are in the slab (N); results also give them per metre of thickness (the PFC2D
    unit of the paper's curves, conventions.force_per_unit_thickness).

Failure mode rule (``failure_mode``), from crack and slip data at the end of the run:
  * steel: a bond of the bolt broke;
  * cone: a cone of concrete: at least CONE_MIN_CRACKS cracks off the interface (farther
    than bolt radius + 1.5 mean diameters from the axis) within the embedment, reaching the
    top face (within 2 mean diameters of it);
  * bond: the interface failed (contacts slipping or debonded) over at least
    BOND_FAILED_FRACTION of the embedded length;
  * cone-bond when both hold; 'none' when neither (no failure reached).
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..analysis import force_balance
from ..bolts.body import BoltBodyParameters
from ..bolts.bolted_block import BoltedBlock, build_bolted_block
from ..bolts.inclusion import include
from ..bolts import methods
from ..bolts.methods import BoltMethod, MethodOptions
from ..common.guards import EnergyWatch, check_timestep
from ..bolts.interface import Corrections, InterfaceParameters
from .result import LabResult
from ..rock.materials import load_material
from .control import DisplacementControl, run_displacement_controlled
from ..common.validation import require_non_negative, require_positive

CONE_MIN_CRACKS = 10
"""Cracks off the interface that make a cone (-)."""
BOND_FAILED_FRACTION = 0.5
"""Fraction of the embedded interface that must have failed for a bond failure (-)."""


@dataclass(frozen=True)
class PullOutTest:
    """Inputs of one pull-out test (SI units, in the slab unless stated).

    material: name of the calibrated concrete (data/materials/<name>.json); its particle
        size is used unless mean_diameter_m is given (m).
    interface, body: the PIM interface and bolt body micro-parameters (PFC2D values).
    bolt_density_scale (-): mass scaling of the bolt balls (1 = none).
    pull_velocity_m_per_s (m/s), ramp_steps (-): the pull and how fast it is reached.
    max_displacement_m (m): the pull stops here at the latest, or once the force has
        fallen below stop_fraction (-) of its peak after it.
    confining_stress_Pa (Pa): lateral stress on the block's sides (0: none).
    included: the bolt fills its hole (``bolts.inclusion``: the rock is cut across the
        bolt, so lateral stress presses on the interface); False: laid over the rock.
        The interface's dilation angle (``InterfaceParameters.dilation_angle_deg``) is the
        other source of normal stress on it. Only for methods with bolt balls laid over
        the rock (the bonded-element bolt has its hole already, the zone has no body).
    method: the bolt representation (``bolts.methods.BoltMethod`` or its name);
        method_options: its settings (``bolts.methods.MethodOptions``).
    """
    material: str = "concrete_pullout"
    width_m: float = 0.8
    height_m: float = 0.5
    mean_diameter_m: float | None = None
    seed: int = 1
    bolt_diameter_m: float = 0.010
    embedment_m: float = 0.200
    head_length_m: float = 0.020
    interface: InterfaceParameters = field(
        default_factory=lambda: InterfaceParameters.paper_lab("pullout"))
    body: BoltBodyParameters = field(default_factory=lambda: BoltBodyParameters.paper_lab(
        "pullout"))
    corrections: Corrections = Corrections()
    bolt_density_scale: float = 1.0
    plate_clear_radius_m: float = 0.25
    confining_stress_Pa: float = 0.0
    pull_velocity_m_per_s: float = 0.1
    ramp_steps: int = 2000
    max_displacement_m: float = 0.010
    stop_fraction: float = 0.5
    damping: float = 0.2
    timestep_safety: float = 0.5
    record_every_steps: int = 100
    crack_every_steps: int = 2000
    included: bool = False
    method: BoltMethod = BoltMethod.PIM
    method_options: MethodOptions = MethodOptions()

    def __post_init__(self):
        object.__setattr__(self, "method", BoltMethod.of(self.method))
        if self.included and self.method in (BoltMethod.BONDED_ELEMENT,
                                             BoltMethod.STRENGTHENED_ZONE):
            raise ValueError(f"included=True needs a bolt laid over the rock; method "
                             f"{self.method.value!r} has none")
        for name, unit in (("width_m", "m"), ("height_m", "m"), ("bolt_diameter_m", "m"),
                           ("embedment_m", "m"), ("bolt_density_scale", "(-)"),
                           ("plate_clear_radius_m", "m"), ("pull_velocity_m_per_s", "m/s"),
                           ("max_displacement_m", "m"), ("stop_fraction", "(-)"),
                           ("timestep_safety", "(-)")):
            require_positive(name, getattr(self, name), unit)
        require_non_negative("head_length_m", self.head_length_m, "m")
        require_non_negative("confining_stress_Pa", self.confining_stress_Pa, "Pa")
        require_non_negative("damping", self.damping, "(-)")
        if self.mean_diameter_m is not None:
            require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        if not self.embedment_m < self.height_m:
            raise ValueError(f"embedment_m ({self.embedment_m} m) must be below the block's "
                             f"height_m ({self.height_m} m)")
        self.control()  # ramp_steps, record_every_steps, crack_every_steps (steps)
        if not self.plate_clear_radius_m < 0.5 * self.width_m:
            raise ValueError(f"plate_clear_radius_m ({self.plate_clear_radius_m} m) leaves no "
                             f"bearing plate on a block {self.width_m} m wide")

    def replace(self, **changes) -> "PullOutTest":
        return dataclasses.replace(self, **changes)

    def control(self) -> DisplacementControl:
        """The pull: the head at pull_velocity_m_per_s; stops after the peak once the load
        is below stop_fraction of it beyond 1.2 times the peak's displacement."""
        return DisplacementControl(self.pull_velocity_m_per_s, self.ramp_steps,
                                   self.record_every_steps, self.crack_every_steps,
                                   self.max_displacement_m, self.stop_fraction, 1.2)


@dataclass
class PullOutResult(LabResult):
    """curve: iter, time_s, displacement_m, pull_N, head_force_N, reaction_N."""
    contacts: dict       # interface contacts at the end, with slip_m
    bolt_bonds_broken: int
    failed_interface_fraction: float
    off_interface_cracks: int
    head_balance_error: float  # force_balance.gap_of_means, head force and reaction (-)
    rock_displacement_profile: dict

    def details(self) -> dict:
        return {"failed_interface_fraction": self.failed_interface_fraction,
                "off_interface_cracks": self.off_interface_cracks,
                "bolt_bonds_broken": self.bolt_bonds_broken,
                "head_balance_error": self.head_balance_error}


def held_boundaries(test: PullOutTest) -> list:
    """[((x0, y0), (x1, y1), label)] (m) of what holds the block, as ``build`` holds it: the
    bearing plate on the top face beyond plate_clear_radius_m of the bolt, and the fixed
    base. For figures (``lab.report.plot_block_crack_map``)."""
    w, h, x = test.width_m, test.height_m, 0.5 * test.width_m
    clear = test.plate_clear_radius_m
    return [((0.0, h), (x - clear, h), "bearing plate"), ((x + clear, h), (w, h), "bearing plate"),
            ((0.0, 0.0), (w, 0.0), "fixed base")]


def build(test: PullOutTest):
    """Build the scene (O.reset() first); returns a dict of its parts."""
    from yade import O
    material = load_material(test.material)
    d = test.mean_diameter_m or material.mean_diameter_m
    x = 0.5 * test.width_m
    top = test.height_m
    watch = EnergyWatch(max_kinetic_energy_J=1e3, period=500)
    pim, (bolt,), rock = build_bolted_block(BoltedBlock(
        width_m=test.width_m, height_m=top, mean_diameter_m=d,
        size_ratio=material.size_ratio, seed=test.seed, rock=material,
        bolts=(((x, top - test.embedment_m), (x, top + test.head_length_m)),),
        bolt_diameter_m=test.bolt_diameter_m,
        body=test.body.with_density_scale(test.bolt_density_scale),
        interface=test.interface, corrections=test.corrections, damping=test.damping,
        timestep_safety=test.timestep_safety, method=test.method,
        method_options=test.method_options), after_newton=[watch.engine()])
    rock = list(rock)
    t = pim.slab_thickness_m
    cracks = methods.crack_recorder(pim, rock)
    xy = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in rock])
    radii = np.array([O.bodies[i].shape.radius for i in rock])
    base = [i for i, p, r in zip(rock, xy, radii) if p[1] - r < 0.5 * d]
    plate = [i for i, p, r in zip(rock, xy, radii)
             if p[1] + r > top - 0.5 * d and abs(p[0] - x) >= test.plate_clear_radius_m]
    for i in base:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    for i in plate:  # held vertically, free to move sideways
        O.bodies[i].state.blockedDOFs = "yzXY"
    # YADE's local damping opposes each body's velocity with a share of its unbalanced
    # force: on a bolt moving steadily while it rings axially that is a one-sided drag,
    # which the pulled end would carry on top of the rock's resistance. The bolt is
    # undamped; the concrete keeps the damping.
    for i in bolt.ball_ids:
        O.bodies[i].state.isDamped = False
    inclusion = include(bolt) if test.included else None
    heads = methods.head_ids(pim, bolt)
    head = heads[0]
    for i in heads:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    bolt_y0 = np.array([O.bodies[i].state.pos[1] for i in bolt.ball_ids])
    # Holding the head (a bolt ball like the others) leaves the checked time step valid.
    check_timestep(O.dt, pim)
    sides = []
    if test.confining_stress_Pa > 0:
        for i, p, r in zip(rock, xy, radii):
            if p[0] - r < 0.5 * d:
                sides.append((i, +1.0, 2.0 * r))
            elif p[0] + r > test.width_m - 0.5 * d:
                sides.append((i, -1.0, 2.0 * r))
    # The area the interface failure is measured on: the embedded interface's, 2 L t, for
    # the PIM (its contact areas sum to it); the installed contacts' own areas otherwise.
    interface_area = (2.0 * test.embedment_m * t if test.method.uses_pim
                      else pim.installed_area_m2(0, test.embedment_m))
    return dict(pim=pim, bolt=bolt, rock=rock, xy0=xy, radii=radii, base=base, plate=plate,
                head=head, heads=heads, cracks=cracks, interface_area_m2=interface_area,
                watch=watch, slab_thickness_m=t, mean_diameter_m=d, sides=sides, axis_x_m=x,
                bolt_y0=bolt_y0, inclusion=inclusion)


def _confine(parts, test: PullOutTest):
    """Apply the lateral stress in 20 increments and let the block settle under it."""
    from yade import O
    t = parts["slab_thickness_m"]
    for k in range(1, 21):
        for i, sign, length in parts["sides"]:
            O.forces.setPermF(i, (sign * k / 20 * test.confining_stress_Pa * length * t, 0, 0))
        O.run(200, True)
    O.run(4000, True)
    parts["watch"].raise_if_tripped()


def run_pullout(test: PullOutTest) -> PullOutResult:
    """Build, confine (if asked), pull, and measure one pull-out test."""
    from yade import O
    started = time.time()
    parts = build(test)
    if test.confining_stress_Pa > 0:
        _confine(parts, test)
    pim, bolt, head = parts["pim"], parts["bolt"], parts["head"]
    heads = parts["heads"]
    held = parts["base"] + parts["plate"]
    y0 = O.bodies[head].state.pos[1]

    def drive(v):
        for i in heads:
            O.bodies[i].state.vel = (0.0, v, 0.0)

    def interface_resistance():
        if not test.method.uses_pim:
            return float(pim.resistance_N(bolt)[1])
        f_node = pim.last_forces[4] if pim.last_forces is not None else np.zeros((1, 2))
        return -float(f_node[:, 1].sum())

    def measure():
        pull = interface_resistance()
        reaction = sum(O.forces.f(i)[1] for i in held)
        disp = O.bodies[head].state.pos[1] - y0
        head_force = sum(-O.forces.f(i)[1] for i in heads)
        return pull, disp, (O.iter, O.time, disp, pull, head_force, reaction)

    rows = run_displacement_controlled(test.control(), drive=drive, measure=measure,
                                       cracks=parts["cracks"], watch=parts["watch"])
    parts["cracks"].snapshot()
    data = np.array(rows)
    curve = {k: data[:, j] for j, k in enumerate(
        ("iter", "time_s", "displacement_m", "pull_N", "head_force_N", "reaction_N"))}
    k = int(np.argmax(curve["pull_N"]))
    peak = float(curve["pull_N"][k])
    cracks = parts["cracks"].cracks()
    contacts = _contacts_with_slip(parts)
    broken = methods.broken_bolt_bonds(pim, bolt)
    mode, failed_fraction, off = failure_mode(test, parts, cracks, contacts, broken)
    return PullOutResult(
        curve=curve, peak_N=peak, displacement_at_peak_m=float(curve["displacement_m"][k]),
        slab_thickness_m=parts["slab_thickness_m"], cracks=cracks, contacts=contacts,
        bolt_bonds_broken=broken, failure_mode=mode, failed_interface_fraction=failed_fraction,
        off_interface_cracks=off,
        balance_error=force_balance.mean_gap(curve["pull_N"], curve["reaction_N"]),
        # The head force rings with the bolt's axial vibration: its mean is the load.
        head_balance_error=force_balance.gap_of_means(curve["pull_N"], curve["head_force_N"],
                                                      curve["reaction_N"]),
        rock_displacement_profile=_rock_displacement_profile(parts, test),
        particles=len(parts["rock"]), steps=O.iter, dt_s=O.dt, wall_s=time.time() - started)


def _contacts_with_slip(parts) -> dict:
    """The interface contacts now, with the slip of the bolt over the rock along the pull
    (m): bolt displacement at the contact minus the rock particle's displacement."""
    from yade import O
    c = dict(parts["pim"].contacts())
    rock_index = {int(i): k for k, i in enumerate(parts["rock"])}
    ids = parts["bolt"].ball_ids
    node_y0 = parts["bolt_y0"]
    node_disp = np.array([O.bodies[i].state.pos[1] for i in ids]) - node_y0
    slip = np.zeros(len(c["rock_id"]))
    for j, rid in enumerate(c["rock_id"]):
        k = rock_index[int(rid)]
        y_rock0 = parts["xy0"][k, 1]
        u_rock = O.bodies[int(rid)].state.pos[1] - y_rock0
        slip[j] = float(np.interp(y_rock0, node_y0, node_disp)) - u_rock
    c["slip_m"] = slip
    return c


def _rock_displacement_profile(parts, test: PullOutTest, bins: int = 12) -> dict:
    """Vertical rock displacement (m) against distance from the bolt axis (m), for the
    particles at mid-embedment depth (within one embedment/4 of it): the jump at the bolt
    radius is the interface slip, the slope beyond it the concrete's shear strain."""
    from yade import O
    xy0 = parts["xy0"]
    mid = test.height_m - 0.5 * test.embedment_m
    sel = np.nonzero(np.abs(xy0[:, 1] - mid) < 0.25 * test.embedment_m)[0]
    dist = np.abs(xy0[sel, 0] - parts["axis_x_m"])
    uy = np.array([O.bodies[parts["rock"][k]].state.pos[1] - xy0[k, 1] for k in sel])
    edges = np.linspace(0.0, 0.5 * test.width_m, bins + 1)
    which = np.digitize(dist, edges) - 1
    mean = np.array([uy[which == b].mean() if np.any(which == b) else np.nan
                     for b in range(bins)])
    bolt_uy = float(np.mean([O.bodies[i].state.pos[1] for i in parts["bolt"].ball_ids]
                            - parts["bolt_y0"]))
    return {"distance_m": 0.5 * (edges[:-1] + edges[1:]), "rock_uy_m": mean,
            "bolt_uy_m": bolt_uy}


def failure_mode(test: PullOutTest, parts, cracks, contacts, bolt_bonds_broken):
    """(mode, failed interface fraction, cracks off the interface): the module's rule."""
    if bolt_bonds_broken:
        return "steel", math.nan, 0
    d = parts["mean_diameter_m"]
    top = test.height_m
    r_bolt = 0.5 * test.bolt_diameter_m
    x, y = cracks["x_m"], cracks["y_m"]
    off = (np.abs(x - parts["axis_x_m"]) > r_bolt + 1.5 * d) & (y > top - test.embedment_m)
    n_off = int(off.sum())
    cone = n_off >= CONE_MIN_CRACKS and bool(np.any(y[off] > top - 2.0 * d))
    embedded = contacts["arc_length_m"] <= test.embedment_m
    area = contacts["area_m2"][embedded]
    failed = (~contacts["bonded"][embedded].astype(bool)) | contacts["slipping"][embedded].astype(bool)
    total = parts["interface_area_m2"]  # both faces
    fraction = float(area[failed].sum() / total) if total > 0 else 0.0
    # An interface whose contacts have all left it has failed completely.
    fraction = max(fraction, 1.0 - float(area.sum() / total))
    bond_failed = fraction >= BOND_FAILED_FRACTION
    if cone and bond_failed:
        return "cone-bond", fraction, n_off
    if cone:
        return "cone", fraction, n_off
    if bond_failed:
        return "bond", fraction, n_off
    return "none", fraction, n_off
