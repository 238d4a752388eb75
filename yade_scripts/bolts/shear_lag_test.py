"""Progressive slip of an elastic bolt pulled out of an elastic bonded block, against the
shear-lag closed form of a fully grouted bolt (analysis/shear_lag.py: Farmer 1975, with the
elastic-perfectly plastic bond-slip of Li & Stillborg 1999): a scene and its run.

Scene (the slab convention of common/conventions.py: t = the mean particle diameter)
  * Block: a dense bonded packing [0, W] x [0, H], W = L + ``block_beyond_tip_m``, of CPM
    particles that never damage (``SHEAR_LAG_ROCK``, CpmMat.neverDamage, strengths far
    above the loads; twice as stiff as interface_shear.TEST_ROCK). Its face is x = 0.
  * Held far from the bolt: the particles of the bottom and top rows (reaching within half a
    mean diameter of y = 0 or y = H) have every degree of freedom fixed, nothing else; the
    bolt lies H/2 from them, so the block carries the interface shear to them as two
    layers in simple shear, and the face and the far end are free. The block's compliance
    is measured, not assumed (``block_compliance_ratio``: the rock's displacement at the
    head per interface slip there, about k_s (H/2) / G of a layer model): 0.3% of the
    interface's. It is small and left in; the head displacement is read relative to the
    rock at the head, which takes out most of it.
  * Bolt: a straight chain along y = H/2 from x = -``head_length_m`` to x = L, balls of the
    bolt diameter, bonded (body.py), bond force limits BOND_STRENGTH_FACTOR x the analytic
    peak (they never break), the axial stiffness EA = k_n d_b that makes beta L of the closed
    form ``beta_l`` (2 by default: a curved profile, neither uniform nor a boundary layer).
    The first two balls stand clear of the rock: the head ball takes no interface force
    (checked every step: ``head_ball_interface_force_N``), the force on it is the load.
    The balls other than the head move along the axis only (``bolt_lateral_fixed``): the
    closed form is a bar in tension, and a bolt free to move sideways moves off the
    contacts of one face, which then open (the law carries no shear over an open contact):
    at d = 0.2 m the peak fell to 0.16 of the analytic one. The bolt is undamped: under a
    steady pull YADE's local damping is a one-sided drag, not a damping of its ringing.
  * Interface (the PIM, pim_engine.py): friction 0, cohesion tau_max kept while slipping
    (cohesion_breaks_on_slip False), so elastic-perfectly plastic in shear whatever the
    normal stress, as the closed form; corrections as given. Seated closed
    (``seat_interface``): the law has no tension, and contacts laid at zero normal force
    open under the smallest disturbance, so each particle touching the bolt starts pressed
    on it by a closure of ``seating_closure_over_slip`` x tau_max / k_s (a normal stress of
    about 1 kPa with the defaults; with friction 0 it does not change the strength).
  * Pull: the head ball's velocity along -x, ramped over ``ramp_periods`` of the bolt's period
    on its interface (T0 = 2 pi sqrt(m' / (2 t k_s)), m' its mass per length) and then
    constant, so that the analytic peak displacement comes after ``periods_to_peak`` T0;
    the pull ends at ``pull_to_peak_factor`` x that displacement (lab/control.py).
    ``ShearLagTest.half_rate`` is the same test pulled twice as slowly.

Measured (from YADE's bodies and CohFrict bonds, never from the PIM's force bookkeeping;
each record the mean over its steps, the read-outs on running means over one period of the
bolt's slowest axial mode, ``ringing_period_s``: once the whole interface slips, nothing
damps the bolt's axial ringing, about 1% of the load, and those means remove it)
  * head load P: the force on the head ball along the pull (its bond's, which the driver
    balances), and the reaction of the held rows (minus the sum of their x forces);
  * head displacement u0: the bolt's displacement at x = 0 (between the ball centres)
    relative to the rock at the head (the mean displacement of the rock particles touching
    the bolt with centres within one mean diameter of the face); the bolt's displacement at
    x = 0 relative to the held rows, and the rock's, are kept too;
  * the axial force N of every bond, at its midpoint: N = -normalForce . (x2 - x1)/|x2 - x1|
    (CohFrict's normalForce acts on id2 and points back to id1 when the bond is stretched);
  * the interface shear stress per face between bond midpoints: -dN/dx / (2 t).

Read-outs (``summarize``), against GroutedBolt of the as-built EA, L, k_s, tau_max, t
  * head_stiffness_over_analytic: the slope of P over u0 between HEAD_FIT of the elastic
    limit (the lower of the analytic first-slip load and the load at the first slip of a
    contact), over EA beta tanh(beta L);
  * peak_over_analytic: the largest P over 2 t tau_max L;
  * axial_force_rms_error_over_peak: at each of PROFILE_LEVELS (one before slip starts, two
    after) the RMS over the embedded bonds of N_DEM - N_closed form(P_DEM, x), over
    2 t tau_max L; the largest of the three;
  * load_displacement_rms_error_over_peak: the RMS of P_DEM - P_closed form(u0_DEM) up to the
    peak, over 2 t tau_max L, and its largest (signed) value; peak_displacement_over_analytic:
    the displacement of the peak over the closed form's (where the whole length slips);
  * diagnostics that read the law's state, labelled so: the load at the first slip of a
    contact (first_slip_over_analytic), the interface area in contact over 2 L t
    (interface_coverage), the head stiffness of the bolt on springs k_s A at the contacts
    as laid, rock rigid (layout_head_stiffness_over_analytic: what the closed form becomes
    for this contact layout), the largest open and slipping area fractions, and how many
    contacts arrived or ended during the pull (recapture and redistribution
    act only on slipping, arriving and ending contacts).
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np

from ..analysis.shear_lag import GroutedBolt
from ..common import scene
from ..common.conventions import slab_thickness_m
from ..common.guards import EnergyWatch, check_timestep
from ..common.runners import python_runner
from ..common.validation import require_at_least, require_non_negative, require_positive
from ..lab.control import DisplacementControl, run_displacement_controlled
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from ..rock.materials import CpmParams
from ..rock.specimen import SpecimenSpec, generate_packing
from .body import BoltBodyParameters
from .interface import Corrections, InterfaceParameters
from .pim_engine import PimInterface, install_bolt

# Stiff, strong rock that never damages (CpmMat.neverDamage is set on the material too).
SHEAR_LAG_ROCK = CpmParams(young_Pa=1e10, ks_over_kn=0.3, friction_angle_deg=38.7,
                           sigma_t_Pa=50e6, eps_crack_onset=1e-3, rel_ductility=30.0,
                           density_kg_m3=2600.0)
HEAD_FIT = (0.1, 0.5)            # head stiffness fit: these fractions of the first-slip load
PROFILE_LEVELS = (("elastic", "first_slip", 0.5), ("slipping", "between", 0.5),
                  ("near_peak", "peak", 0.9))
"""Where the N(x) profiles are compared: (name, reference, fraction): 0.5 x the first-slip
load; half way from the first-slip load to the peak; 0.9 x the peak (analytic loads)."""
BOND_STRENGTH_FACTOR = 1000.0    # bolt bond force limits over the analytic peak load


@dataclass(frozen=True)
class ShearLagTest:
    """Inputs of one progressive-slip pull-out (SI units; module docstring).

    mean_diameter_m (m), seed (-), size_ratio (-): the rock packing; t = mean_diameter_m.
    embedded_length_m (m): L, from the block face to the bolt's far end.
    bolt_diameter_m (m), head_length_m (m): the bolt's balls; its free length out of the
        block (at least two ball diameters, so that the head ball touches no rock).
    beta_l (-): beta L of the closed form; sets EA = 2 t k_s L^2 / (beta L)^2.
    shear_stiffness_N_per_m3, normal_stiffness_N_per_m3, shear_strength_Pa: the
        interface's k_s, k_n and tau_max (its cohesion; friction 0).
    block_height_m (m), block_beyond_tip_m (m): the block's height (held at its top and
        bottom rows) and how far it reaches past the bolt's end.
    bolt_density_kg_per_m3: density of the bolt balls.
    periods_to_peak (-), ramp_periods (-), pull_to_peak_factor (-): the pull (module
        docstring); periods of the bolt on its interface, T0 = 2 pi sqrt(m' / (2 t k_s)).
    records_per_ringing_period: records per period of the bolt's slowest axial mode
        (``ringing_period_s``); each record is the mean over its steps, and the read-outs
        use running means over one such period (``smooth``).
    seating_closure_over_slip (-), seating_periods (-): the interface's closure at
        installation over tau_max / k_s, and the rest after it, in T0 (``seat_interface``).
    bolt_lateral_fixed: the bolt's balls move along its axis only (module docstring).
    rock: CPM parameters of the block (never damaging); damping: NewtonIntegrator's local
        damping (the rock's; the bolt is undamped); timestep_safety: O.dt over the limit.
    """
    mean_diameter_m: float = 0.2
    seed: int = 1
    corrections: Corrections = Corrections()
    size_ratio: float = 1.5
    embedded_length_m: float = 2.0
    bolt_diameter_m: float = 0.1
    head_length_m: float = 0.2
    beta_l: float = 2.0
    shear_stiffness_N_per_m3: float = 2e7
    normal_stiffness_N_per_m3: float = 1e8
    shear_strength_Pa: float = 2e4
    block_height_m: float = 1.2
    block_beyond_tip_m: float = 0.5
    rock: CpmParams = SHEAR_LAG_ROCK
    bolt_density_kg_per_m3: float = 2800.0
    periods_to_peak: float = 20.0
    ramp_periods: float = 2.0
    pull_to_peak_factor: float = 1.5
    records_per_ringing_period: int = 8
    seating_closure_over_slip: float = 0.01
    seating_periods: float = 3.0
    bolt_lateral_fixed: bool = True
    damping: float = 0.2
    timestep_safety: float = 0.5

    def __post_init__(self):
        for name, unit in (("mean_diameter_m", "m"), ("embedded_length_m", "m"),
                           ("bolt_diameter_m", "m"), ("beta_l", "(-)"),
                           ("shear_stiffness_N_per_m3", "N/m^3"),
                           ("normal_stiffness_N_per_m3", "N/m^3"),
                           ("shear_strength_Pa", "Pa"), ("block_height_m", "m"),
                           ("block_beyond_tip_m", "m"), ("bolt_density_kg_per_m3", "kg/m^3"),
                           ("periods_to_peak", "(-)"), ("timestep_safety", "(-)")):
            require_positive(name, getattr(self, name), unit)
        require_at_least("head_length_m", self.head_length_m, 2.0 * self.bolt_diameter_m, "m")
        require_at_least("pull_to_peak_factor", self.pull_to_peak_factor, 1.0, "(-)")
        require_non_negative("seating_closure_over_slip", self.seating_closure_over_slip, "(-)")
        require_non_negative("seating_periods", self.seating_periods, "(-)")
        require_at_least("ramp_periods", self.ramp_periods, 0.0, "(-)")
        require_at_least("records_per_ringing_period", self.records_per_ringing_period, 1,
                         "(-)")
        if not self.ramp_periods < self.periods_to_peak:
            raise ValueError(f"ramp_periods ({self.ramp_periods}) must be below periods_to_peak"
                             f" ({self.periods_to_peak})")
        if not self.block_height_m > 4.0 * self.mean_diameter_m + self.bolt_diameter_m:
            raise ValueError(f"block_height_m ({self.block_height_m} m) leaves no free rock "
                             "between the bolt and the held rows: at least 4 mean diameters "
                             "plus the bolt diameter")

    @property
    def seating_closure_m(self) -> float:
        """The interface's closure at installation (m): seating_closure_over_slip x the
        slip at first yield tau_max / k_s."""
        return (self.seating_closure_over_slip * self.shear_strength_Pa
                / self.shear_stiffness_N_per_m3)

    def replace(self, **changes) -> "ShearLagTest":
        return dataclasses.replace(self, **changes)

    def half_rate(self) -> "ShearLagTest":
        """The same test pulled at half the rate (twice the periods to the peak and ramp)."""
        return self.replace(periods_to_peak=2.0 * self.periods_to_peak,
                            ramp_periods=2.0 * self.ramp_periods)

    @property
    def slab_thickness_m(self) -> float:
        return slab_thickness_m(self.mean_diameter_m)

    @property
    def design_axial_stiffness_N(self) -> float:
        """EA (N) that gives beta_l: 2 t k_s L^2 / (beta L)^2."""
        return (2.0 * self.slab_thickness_m * self.shear_stiffness_N_per_m3
                * self.embedded_length_m ** 2 / self.beta_l ** 2)

    def interface(self) -> InterfaceParameters:
        return InterfaceParameters(normal_stiffness_N_per_m3=self.normal_stiffness_N_per_m3,
                                   shear_stiffness_N_per_m3=self.shear_stiffness_N_per_m3,
                                   friction_coefficient=0.0, cohesion_Pa=self.shear_strength_Pa,
                                   cohesion_breaks_on_slip=False)

    def body(self) -> BoltBodyParameters:
        """PFC2D bolt values (per 1 m of thickness) whose contact stiffness k_n makes
        k_n * d_b = EA in the slab (body.py's mapping; EA / t does not depend on t): the
        parallel bond carries all but a thousandth of it, shear stiffness 0.4 x normal,
        force limits BOND_STRENGTH_FACTOR x the analytic peak load."""
        d = self.bolt_diameter_m
        k_contact = self.design_axial_stiffness_N / d / self.slab_thickness_m  # N/m per m
        bond_share = 1.0 - 1e-3
        k_pb = bond_share * k_contact / d
        k_ball = 2.0 * (1.0 - bond_share) * k_contact
        peak_per_m = 2.0 * self.shear_strength_Pa * self.embedded_length_m  # N per m
        sigma = BOND_STRENGTH_FACTOR * peak_per_m / d
        return BoltBodyParameters(particle_normal_stiffness_N_per_m=k_ball,
                                  particle_shear_stiffness_N_per_m=0.4 * k_ball,
                                  bond_normal_stiffness_N_per_m3=k_pb,
                                  bond_shear_stiffness_N_per_m3=0.4 * k_pb,
                                  bond_normal_strength_Pa=sigma, bond_shear_strength_Pa=sigma,
                                  density_kg_per_m3=self.bolt_density_kg_per_m3)

    def closed_form(self, axial_stiffness_N: float | None = None) -> GroutedBolt:
        """The closed form of this test (of the as-built EA if given, else the design's)."""
        return GroutedBolt(axial_stiffness_N=axial_stiffness_N or self.design_axial_stiffness_N,
                           embedded_length_m=self.embedded_length_m,
                           shear_stiffness_N_per_m3=self.shear_stiffness_N_per_m3,
                           shear_strength_Pa=self.shear_strength_Pa,
                           slab_thickness_m=self.slab_thickness_m)


class _Means:
    """Per-step sums of the measured quantities, read as means over each record."""

    def __init__(self, parts):
        self.parts = parts
        self.head_interface = 0.0  # largest PIM force on the head ball over the run (N)
        self.reset()

    def reset(self):
        self.n = 0
        self.head = 0.0
        self.reaction = 0.0
        self.u_face = 0.0
        self.u_rock = 0.0
        self.bonds = np.zeros(len(self.parts["bond_pairs"]))

    def sample(self):
        from yade import O
        p = self.parts
        self.n += 1
        self.head += O.forces.f(p["head"])[0]
        self.reaction -= sum(O.forces.f(i)[0] for i in p["held"])
        self.u_face += _bolt_disp_at_face(p)
        self.u_rock += float(np.mean([p["x0"][i] - O.bodies[i].state.pos[0]
                                      for i in p["head_rock"]]))
        self.bonds += bond_axial_forces(p["bond_pairs"])
        last = p["pim"].last_forces
        if last is not None:  # the PIM's force on the head ball: zero by construction
            self.head_interface = max(self.head_interface, float(np.abs(last[4][0]).max()))

    def take(self) -> dict:
        n = max(self.n, 1)
        out = {"head_N": self.head / n, "reaction_N": self.reaction / n,
               "u_face_m": self.u_face / n, "u_rock_m": self.u_rock / n,
               "bonds_N": self.bonds / n, "samples": self.n}
        self.reset()
        return out


def bond_axial_forces(bond_pairs) -> np.ndarray:
    """Axial force (N, tension positive) in each bond (id1, id2) of a chain, from YADE's
    CohFrict interactions: normalForce acts on id2 and points back to id1 when stretched."""
    from yade import O
    out = np.empty(len(bond_pairs))
    for k, (a, b) in enumerate(bond_pairs):
        i = O.interactions[a, b]
        p1, p2 = O.bodies[i.id1].state.pos, O.bodies[i.id2].state.pos
        e = (p2 - p1) / (p2 - p1).norm()
        out[k] = -i.phys.normalForce.dot(e)
    return out


def _bolt_disp_at_face(parts) -> float:
    """Displacement (m) of the bolt along -x at x = 0, between the ball centres."""
    from yade import O
    j = parts["face_segment"]
    a, b = parts["bolt_ids"][j], parts["bolt_ids"][j + 1]
    w = parts["face_weight"]
    ua = parts["x0"][a] - O.bodies[a].state.pos[0]
    ub = parts["x0"][b] - O.bodies[b].state.pos[0]
    return (1.0 - w) * ua + w * ub


class _NoCracks:
    """The control loop reads cracks; this block never damages."""

    def snapshot(self):
        pass


def build(test: ShearLagTest) -> dict:
    """Build the scene (O.reset() first); returns a dict of its parts."""
    from yade import O
    O.reset()
    d, t = test.mean_diameter_m, test.slab_thickness_m
    width = test.embedded_length_m + test.block_beyond_tip_m
    height = test.block_height_m
    packing = generate_packing(SpecimenSpec(width_m=width, height_m=height, mean_diameter_m=d,
                                            size_ratio=test.size_ratio, seed=test.seed))
    rock = list(add_bonded_rock(packing, test.rock))
    O.bodies[rock[0]].material.neverDamage = True
    pim = PimInterface(test.interface(), t, test.corrections)
    watch = EnergyWatch(max_kinetic_energy_J=1e3, period=500)
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=test.damping, after_interactions=[pim.engine()],
                                     after_newton=[watch.engine()])
    y = 0.5 * height
    bolt = install_bolt(pim, (-test.head_length_m, y), (test.embedded_length_m, y),
                        test.bolt_diameter_m, test.body())
    bond_and_set_timestep(pim, test.timestep_safety)
    ids = list(bolt.ball_ids)
    for i in ids:
        O.bodies[i].state.isDamped = False
    head = ids[0]
    O.bodies[head].state.blockedDOFs = "xyzXYZ"
    xy = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in rock])
    radii = np.array([O.bodies[i].shape.radius for i in rock])
    bottom = [i for i, p, r in zip(rock, xy, radii) if p[1] - r < 0.5 * d]
    top = [i for i, p, r in zip(rock, xy, radii) if p[1] + r > height - 0.5 * d]
    held = bottom + top
    if test.bolt_lateral_fixed:
        for i in ids[1:]:
            O.bodies[i].state.blockedDOFs = "yzXYZ"
    for i in held:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    check_timestep(O.dt, pim)  # holding bodies leaves the checked step valid; checked again
    x0 = {i: float(O.bodies[i].state.pos[0]) for i in rock + ids}
    node_x = np.array([x0[i] for i in ids])
    # The face x = 0 lies between balls j and j + 1.
    j = int(np.searchsorted(node_x, 0.0)) - 1
    face_weight = (0.0 - node_x[j]) / (node_x[j + 1] - node_x[j])
    # The rock at the head: the particles touching the bolt (centre within bolt radius plus
    # own radius of the axis) with centres within one mean diameter of the face (or, if
    # there is none, the touching particle nearest the face).
    reach = bolt.radius_m + radii
    touching = [int(i) for i, p, r in zip(rock, xy, reach) if abs(p[1] - y) < r]
    head_rock = [i for i in touching if x0[i] < d]
    if not head_rock and touching:  # none that close: the touching particle nearest the face
        head_rock = [min(touching, key=lambda i: x0[i])]
    if not head_rock:
        raise ValueError("no rock particle touches the bolt: check bolt_diameter_m and the "
                         "block's size")
    bond_pairs = list(zip(ids[:-1], ids[1:]))
    midpoints = 0.5 * (node_x[:-1] + node_x[1:])
    spacing = float(np.mean(np.diff(node_x)))
    kn = test.body().contact_normal_stiffness_N_per_m(bolt.radius_m, t)
    parts = dict(pim=pim, bolt=bolt, bolt_ids=ids, head=head, rock=rock, held=held, x0=x0,
                 held_top=top, held_bottom=bottom,
                 radii=radii, watch=watch, bond_pairs=bond_pairs, bond_x_m=midpoints,
                 face_segment=j, face_weight=face_weight, head_rock=head_rock,
                 touching=touching, axial_stiffness_N=kn * spacing, spacing_m=spacing)
    return parts


def seat_interface(test: ShearLagTest, parts) -> dict:
    """Close the interface by seating_closure (m): before the interface's first step, each
    rock particle touching the bolt is moved away from the axis by it; the PIM takes that
    position as its zero-force state, and the bonded rock, 1000x stiffer than an interface
    contact, pulls the particle back: the contact is closed by the seating closure, under
    k_n times it. The scene then rests for seating_periods bolt periods (the head held).
    With friction 0 the normal force leaves the shear strength at tau_max; it only keeps
    every contact closed (the law carries no shear over an open contact). Returns the state
    after it: head force (N), largest |bond force| (N), fraction of the interface area
    carrying no normal force (a PIM diagnostic)."""
    from yade import O
    if parts["pim"].steps:
        raise ValueError("seat_interface must run before the interface's first step")
    y = 0.5 * test.block_height_m
    r_b = 0.5 * test.bolt_diameter_m
    for i in parts["touching"]:
        b = O.bodies[i]
        side = 1.0 if b.state.pos[1] >= y else -1.0
        b.state.pos = b.state.pos + (0.0, side * test.seating_closure_m, 0.0)
    period = bolt_period_s(test, parts)
    O.run(max(20, int(test.seating_periods * period / O.dt)), True)
    parts["watch"].raise_if_tripped()
    c = parts["pim"].contacts()
    area = c["area_m2"]
    open_area = float(area[c["normal_force_N"] <= 0].sum() / max(area.sum(), 1e-300))
    return {"head_N": float(O.forces.f(parts["head"])[0]),
            "largest_bond_N": float(np.abs(bond_axial_forces(parts["bond_pairs"])).max()),
            "open_area_fraction": open_area, "contacts": int(len(area)),
            "normal_stress_Pa": float(c["normal_force_N"].sum() / max(area.sum(), 1e-300))}


def bolt_period_s(test: ShearLagTest, parts) -> float:
    """T0 = 2 pi sqrt(m' / (2 t k_s)) (s): the bolt's mass per length on its interface."""
    from yade import O
    mass = np.mean([O.bodies[i].state.mass for i in parts["bolt_ids"]])
    per_length = mass / parts["spacing_m"]
    return 2.0 * math.pi * math.sqrt(per_length / (2.0 * test.slab_thickness_m
                                                   * test.shear_stiffness_N_per_m3))


def ringing_period_s(parts) -> float:
    """Period (s) of the slowest axial mode of the bolt with its head held and its interface
    slipping (no foundation): the chain of N free balls of mass m on bonds k_n,
    omega_1 = 2 sqrt(k_n / m) sin(pi / (2 (2 N + 1))). Its higher modes are odd multiples
    of it (to within the chain's dispersion): a mean over this period removes them all."""
    from yade import O
    free = parts["bolt_ids"][1:]
    mass = float(np.mean([O.bodies[i].state.mass for i in free]))
    k = parts["axial_stiffness_N"] / parts["spacing_m"]
    omega = 2.0 * math.sqrt(k / mass) * math.sin(math.pi / (2.0 * (2 * len(free) + 1)))
    return 2.0 * math.pi / omega


def layout_head_stiffness_N_per_m(test: ShearLagTest, parts) -> float:
    """Head stiffness (N/m) of the bolt's chain on springs k_s A of the interface contacts
    as they lie now (each on the two balls of its segment, by its position between them),
    the rock rigid: what the closed form becomes for this contact layout. A diagnostic: it
    reads the PIM's contact positions and areas."""
    c = parts["pim"].contacts()
    node_x = np.array([parts["x0"][i] for i in parts["bolt_ids"]])
    n = len(node_x)
    k_bond = parts["axial_stiffness_N"] / parts["spacing_m"]
    stiffness = np.zeros((n, n))
    for j in range(n - 1):
        stiffness[j:j + 2, j:j + 2] += k_bond * np.array([[1.0, -1.0], [-1.0, 1.0]])
    x = np.asarray(c["arc_length_m"]) - test.head_length_m
    for xc, area in zip(x, c["area_m2"]):
        j = min(max(int(np.searchsorted(node_x, xc)) - 1, 0), n - 2)
        xi = (xc - node_x[j]) / (node_x[j + 1] - node_x[j])
        w = np.zeros(n)
        w[j], w[j + 1] = 1.0 - xi, xi
        stiffness += test.shear_stiffness_N_per_m3 * area * np.outer(w, w)
    u = np.zeros(n)
    u[0] = 1.0
    u[1:] = np.linalg.solve(stiffness[1:, 1:], -stiffness[1:, 0])
    j, w = parts["face_segment"], parts["face_weight"]
    return float(stiffness[0] @ u / ((1.0 - w) * u[j] + w * u[j + 1]))


def run_shear_lag(test: ShearLagTest, verbose: bool = False) -> dict:
    """Build, seat, pull and measure one test; returns the records (each the mean over its
    steps), the curve smoothed over the bolt's ringing period (``smooth``), and the
    read-outs (``summarize``)."""
    from yade import O
    started = time.time()
    parts = build(test)
    seating = seat_interface(test, parts)
    if verbose:
        print("after seating", seating, flush=True)
    # Displacements from here on.
    parts["x0"] = {i: float(O.bodies[i].state.pos[0]) for i in parts["x0"]}
    c0 = parts["pim"].contacts()
    before = _contact_keys(c0)
    coverage = float(np.sum(c0["area_m2"]) / (2.0 * test.embedded_length_m
                                               * test.slab_thickness_m))
    cf = test.closed_form(parts["axial_stiffness_N"])
    layout_stiffness = layout_head_stiffness_N_per_m(test, parts)
    period = bolt_period_s(test, parts)
    ringing = ringing_period_s(parts)
    record_every = max(1, int(round(ringing / (test.records_per_ringing_period * O.dt))))
    u_peak = cf.head_displacement_m(0.999999 * cf.peak_load_N)
    velocity = u_peak / (test.periods_to_peak * period)
    ramp_steps = int(test.ramp_periods * period / O.dt)
    # The ramp loses half its duration of pull: the peak comes at periods_to_peak anyway.
    velocity *= test.periods_to_peak / (test.periods_to_peak - 0.5 * test.ramp_periods)
    means = _Means(parts)
    sampler = python_runner(means.sample, 1, "shear_lag_means")
    newton = next(k for k, e in enumerate(O.engines) if e.label == "newton")
    O.engines = O.engines[:newton + 1] + [sampler] + O.engines[newton + 1:]
    head = parts["head"]
    records = []
    first_slip = {"load_N": math.nan}

    def drive(v):
        O.bodies[head].state.vel = (-v, 0.0, 0.0)

    def measure():
        m = means.take()
        u0 = m["u_face_m"] - m["u_rock_m"]
        c = parts["pim"].contacts()   # diagnostics of the law's state only
        area = np.asarray(c["area_m2"])
        total = max(float(area.sum()), 1e-300)
        slipping = float(area[np.asarray(c["slipping"], bool)].sum() / total)
        opened = float(area[np.asarray(c["normal_force_N"]) <= 0.0].sum() / total)
        records.append((O.iter, O.time, u0, m["u_face_m"], m["u_rock_m"], m["head_N"],
                        m["reaction_N"], slipping, opened, m["bonds_N"]))
        if math.isnan(first_slip["load_N"]) and slipping > 0:
            first_slip["load_N"] = m["head_N"]
        if verbose and len(records) % 50 == 0:
            print(f"iter {O.iter} u0 {u0:.4g} m P {m['head_N']:.4g} N reaction "
                  f"{m['reaction_N']:.4g} N slipping {slipping:.3f} open {opened:.3f}",
                  flush=True)
        return m["head_N"], u0, None

    # No stop on a falling load: the pull ends at pull_to_peak_factor x the peak's
    # displacement (min_displacement_m keeps the control's fall rule from firing).
    control = DisplacementControl(velocity, ramp_steps, record_every, 10 ** 9,
                                  test.pull_to_peak_factor * u_peak, stop_fraction=0.5,
                                  past_peak_factor=1.0,
                                  min_displacement_m=test.pull_to_peak_factor * u_peak)
    try:
        run_displacement_controlled(control, drive=drive, measure=measure, cracks=_NoCracks(),
                                    watch=parts["watch"], label="shear_lag_pull")
    finally:
        O.engines = [e for e in O.engines if e.label != "shear_lag_means"]
    curve = {k: np.array([r[j] for r in records]) for j, k in enumerate(
        ("iter", "time_s", "head_disp_m", "bolt_disp_at_face_m", "rock_disp_at_head_m",
         "head_N", "reaction_N", "slipping_area_fraction", "open_area_fraction"))}
    curve["bond_forces_N"] = np.array([r[9] for r in records])
    after = _contact_keys(parts["pim"].contacts())
    result = {"curve": curve, "smoothed": smooth(curve, test.records_per_ringing_period),
              "bond_x_m": parts["bond_x_m"],
              "first_slip_N": first_slip["load_N"], "seating": seating,
              "interface_coverage": coverage, "contacts": len(before),
              "contacts_arrived": len(after - before), "contacts_ended": len(before - after),
              "layout_head_stiffness_over_analytic": layout_stiffness
              / cf.head_stiffness_N_per_m,
              "axial_stiffness_N": parts["axial_stiffness_N"],
              "design_axial_stiffness_N": test.design_axial_stiffness_N,
              "bolt_period_s": period, "ringing_period_s": ringing,
              "record_every_steps": record_every, "pull_velocity_m_per_s": velocity,
              "particles": len(parts["rock"]), "held_particles": len(parts["held"]),
              "head_rock_particles": len(parts["head_rock"]),
              "head_ball_interface_force_N": means.head_interface,
              "steps": O.iter, "dt_s": O.dt, "wall_s": time.time() - started,
              "python_s_per_step": parts["pim"].python_seconds_per_step()}
    result["summary"] = summarize(test, result)
    return result


def _contact_keys(contacts) -> set:
    return {(int(i), int(side)) for i, side in zip(contacts["rock_id"], contacts["side"])}


def smooth(curve: dict, window: int) -> dict:
    """Centred running means over `window` records (one ringing period of the bolt); the
    records of half a window at either end are dropped."""
    kernel = np.ones(int(window)) / int(window)
    out = {}
    for key, values in curve.items():
        v = np.asarray(values, float)
        if v.ndim == 1:
            out[key] = np.convolve(v, kernel, mode="valid")
        else:
            out[key] = np.stack([np.convolve(v[:, j], kernel, mode="valid")
                                 for j in range(v.shape[1])], axis=1)
    return out


def _first_at(load: np.ndarray, level: float) -> int | None:
    above = np.nonzero(load >= level)[0]
    return int(above[0]) if len(above) else None


def level_load_N(cf: GroutedBolt, reference: str, fraction: float) -> float:
    p1, pmax = cf.first_slip_load_N, cf.peak_load_N
    if reference == "first_slip":
        return fraction * p1
    if reference == "between":
        return p1 + fraction * (pmax - p1)
    return fraction * pmax


def profiles(test: ShearLagTest, result: dict) -> dict:
    """At each PROFILE_LEVELS, on the smoothed records: the first record at which the head
    load reaches the level, its load, N_DEM and N_closed form(load) at every bond, the
    per-face shear stress from dN/dx of each, and the RMS of N_DEM - N_closed form over the
    embedded bonds over the analytic peak. A level the DEM never reaches is compared at its
    largest load against the closed form at the level (a weak interface counts as the
    error it is)."""
    cf = test.closed_form(result["axial_stiffness_N"])
    sm = result["smoothed"]
    load = sm["head_N"]
    x = np.asarray(result["bond_x_m"])
    embedded = (x >= 0.0) & (x <= test.embedded_length_m)
    out = {}
    for name, reference, fraction in PROFILE_LEVELS:
        level = level_load_N(cf, reference, fraction)
        k = _first_at(load, level)
        reached = k is not None
        if not reached:
            k = int(np.argmax(load))
        p = float(load[k])
        n_dem = np.asarray(sm["bond_forces_N"][k])
        n_cf = np.asarray(cf.axial_force_N(min(p if reached else level,
                                                0.999999 * cf.peak_load_N), x))
        err = (n_dem - n_cf)[embedded]
        xs, tau = shear_stress_from_axial(x, n_dem, test.slab_thickness_m)
        _, tau_cf = shear_stress_from_axial(x, n_cf, test.slab_thickness_m)
        out[name] = {"level_N": level, "reached": reached, "record": k, "load_N": p,
                     "head_disp_m": float(sm["head_disp_m"][k]),
                     "x_m": x.tolist(), "axial_force_N": n_dem.tolist(),
                     "axial_force_closed_form_N": n_cf.tolist(),
                     "shear_stress_x_m": xs.tolist(), "shear_stress_Pa": tau.tolist(),
                     "shear_stress_closed_form_Pa": tau_cf.tolist(),
                     "rms_over_peak": float(np.sqrt(np.mean(err ** 2)) / cf.peak_load_N)}
    return out


def shear_stress_from_axial(x_m: np.ndarray, axial_N: np.ndarray, slab_thickness: float):
    """(x between bond midpoints, interface shear stress per face -dN/dx / (2 t) (Pa))."""
    x_m, axial_N = np.asarray(x_m), np.asarray(axial_N)
    return 0.5 * (x_m[:-1] + x_m[1:]), -np.diff(axial_N) / np.diff(x_m) / (2.0 * slab_thickness)


def summarize(test: ShearLagTest, result: dict) -> dict:
    """The read-outs of the module docstring, from the smoothed records of one run."""
    cf = test.closed_form(result["axial_stiffness_N"])
    sm = result["smoothed"]
    load, u0 = sm["head_N"], sm["head_disp_m"]
    # The elastic range: below the analytic first-slip load and below the load at which
    # the first contact slipped (the PIM's flag), whichever is lower.
    p1 = cf.first_slip_load_N
    first_slip = result["first_slip_N"]
    elastic_limit = min(p1, first_slip) if np.isfinite(first_slip) else p1
    peak_at = int(np.argmax(load))
    rising = np.arange(peak_at + 1)
    fit = rising[(load[rising] >= HEAD_FIT[0] * elastic_limit)
                 & (load[rising] <= HEAD_FIT[1] * elastic_limit)]
    if len(fit) >= 3:
        stiffness = float(np.polyfit(u0[fit], load[fit], 1)[0])
        # The block's compliance: the rock's displacement at the head per slip there.
        block = float(np.polyfit(u0[fit], sm["rock_disp_at_head_m"][fit], 1)[0])
        # The held rows' reaction against the head load (the balance of the two read-outs).
        reaction = float(np.polyfit(load[fit], sm["reaction_N"][fit], 1)[0])
    else:
        stiffness = block = reaction = math.nan
    prof = profiles(test, result)
    rms = [v["rms_over_peak"] for v in prof.values()]
    u_cf, p_cf = cf.curve(400)
    p_at_u = np.interp(u0[rising], u_cf, p_cf, right=cf.peak_load_N)
    deviation = (load[rising] - p_at_u) / cf.peak_load_N
    upper = load[rising] >= 0.3 * load[peak_at]
    balance = float(np.mean(sm["reaction_N"][rising][upper] - load[rising][upper])
                    / load[peak_at])
    return {"head_stiffness_over_analytic": stiffness / cf.head_stiffness_N_per_m,
            "peak_over_analytic": float(load[peak_at] / cf.peak_load_N),
            "axial_force_rms_error_over_peak": float(np.max(rms)),
            **{f"axial_force_rms_error_over_peak_{k}": v["rms_over_peak"]
               for k, v in prof.items()},
            "first_slip_over_analytic": float(first_slip / p1),
            "load_displacement_rms_error_over_peak": float(np.sqrt(np.mean(deviation ** 2))),
            "load_displacement_largest_error_over_peak": float(
                deviation[int(np.argmax(np.abs(deviation)))]),
            "peak_displacement_over_analytic": float(
                u0[peak_at] / cf.head_displacement_m(0.999999 * cf.peak_load_N)),
            "reaction_minus_head_over_peak": balance,
            "reaction_over_head_elastic": reaction,
            "block_compliance_ratio": block,
            "interface_coverage": result["interface_coverage"],
            "largest_open_area_fraction": float(np.max(result["curve"]["open_area_fraction"])),
            "contacts_arrived_or_ended": result["contacts_arrived"] + result["contacts_ended"],
            "layout_head_stiffness_over_analytic":
                result["layout_head_stiffness_over_analytic"],
            "axial_stiffness_over_design": result["axial_stiffness_N"]
            / result["design_axial_stiffness_N"],
            "beta_l": cf.beta * cf.embedded_length_m,
            "profiles": prof}
