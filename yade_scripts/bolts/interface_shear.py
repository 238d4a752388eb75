"""Interface direct-shear scenario: a bonded rock block pressed on a straight, fixed bolt and
sheared along it, to measure the interface's macroscopic stiffness and strength.

Set-up (all in the slab convention of conventions.py), in the bolt's local axes (s along
the bolt, n across it; platen.BoltFrame), the whole scene turned by ``angle_deg`` about the
origin (a point of the bolt axis): the packing's coordinates are rotated exactly (angle 0
is the identity bit for bit), the bolt is laid along e_s, and everything measured is
projected on e_s, e_n:
  * a fixed straight bolt along e_s (centre line n = 0), longer than the block by the
    sliding distance, so the contact length stays the block's width;
  * a dense bonded block [0, W] x [r_b, r_b + H] of random particles laid on it, its bottom
    particles overlapping the bolt surface (contacts start at zero force);
  * a rigid platen: the top particles clumped and driven by platen.PlatenDrive: every DOF
    of the clump blocked and its velocity set each step, prescribed along e_s, integrated
    along e_n under the applied normal force sigma_n W t (damped as NewtonIntegrator damps,
    in the bolt's axes); it never rotates. YADE's blockedDOFs and clumps act per global
    axis, so an inclined platen cannot be held by them;
  * shear: the platen's velocity along e_s ramps (raised cosine, one period) to a slow rate
    until past the peak (3 expected peak slips, and the boundary stress levelled off), then
    to a 25x faster one to slide, and back to the slow rate on arriving at 2 d, held for
    residual_periods (friction here is rate-independent; NewtonIntegrator's local damping
    is not: on a block sliding fast it drags, by an amount that depends on the direction,
    about 1% at 0 deg and 2-2.5% at 30-60 deg at d = 0.375 m, so strength is read at
    the slow rate).

Boundary measures (``boundary_summary``; independent of the law's bookkeeping): shear
stress = the force the loading system applies to the platen along e_s (its mass times its
acceleration minus the block's force on it, the sum over the clump's members, which
NewtonIntegrator then puts on the clump body: O.forces.f(clump, sync=True)) over the nominal
area W t; normal stress = the applied normal force over W t; shear displacement = the
platen's displacement along e_s relative to the bolt. Records are means over the steps
between two records. Expected strength mu sigma_n + c, sigma_n as applied.
  * peak: the largest mean of the boundary stress over peak_smoothing_periods (half a
    period) in the slow phase: the block's own shear vibration (about 13 ms at d = 0.375 m,
    +-1% after the peak) is not the interface's strength; the largest single record is a
    diagnostic (peak_unsmoothed_over_expected);
  * after 2 d: the mean boundary stress over the slow residual phase at 2 d, after
    residual_settle_periods;
  * stiffness: the platen stiffness k_platen = slope of boundary stress over platen
    displacement between 10% and 60% of the expected peak (BOUNDARY_FIT_RANGE; over
    10-40%, the law diagnostics' range, the block's vibration moves it by 0.4% between
    angles at d = 0.375 m, over 10-60% by 0.05%), on the slow phase's records after its
    velocity ramp (during it the loading force includes the block's inertia).
    The platen displacement includes the block's own shear compliance, in series with the
    interface:
        1 / k_platen = 1 / k_interface + 1 / k_block   (per area, Pa/m)
    k_block comes from a block-compliance run of the same packing, angle and loading
    programme (``block_run``; corrections on, so one run serves the on and off tests),
    sheared to 70% of the expected peak and read the same way (``block_stiffness_Pa_per_m``),
    and k_interface = 1 / (1/k_platen - 1/k_block) (``interface_stiffness_in_series``):
      "half" (the study's method): the interface's k_s halved. Both runs have the block
      on a soft interface: 1/k_platen(half) = 2/k_interface + 1/k_block, so
      1/k_block = 2/k_platen(test) - 1/k_platen(half).
      "stiff": the issue's glue, k_s and c x 1000 (k_n as tested; a smaller time step).
      "held": the particles touching the bolt held in translation after the normal load.
    Measured at seed 1, 0 deg, k_block / k_s: d = 0.375 m: half 3.65, stiff 3.92, held 4.5,
    and 3.64 from the test's own particle displacements (platen minus the mean slip of the
    particles on the bolt; the diagnostic ks_contact_slip_over_input); d = 0.15 m: half
    3.40, stiff 3.54, particles 3.38. A glued base pins the block's bottom row to one
    displacement, stiffer than the soft interface's nearly uniform traction, and
    ks_over_input then reads 1.4-1.8% low; "half" has no such bias but is noisier (k_block
    is a difference of two compliances: to about 2%, ks_over_input to about 0.5%).

The interface areas of the corrected law sum to the length of bolt the block touches
(area equalization), so over the nominal W t the stiffness and the cohesion read short by
the fraction of W the block does not touch: ``block_footprint_m`` (the bolt length under
the particles that overlap it as laid, a geometric measure of the specimen) is reported as
footprint_over_width (0.93 at d = 0.375 m, seed 1: its bottom right corner sits higher).

Law diagnostics (``summarize``, kept as labelled diagnostics; close to identities, as they
use the law's own forces): interface shear and normal stress as the sums of the interface
forces on the rock over the contact area L_c * t, where L_c is the length of bolt covered by
the shadows [s - R, s + R] of the particles touching it, gaps of up to two diameters (packing
roughness) included; the shear displacement across the interface (area-weighted mean
e_s-displacement of the particles in contact; the bolt does not move). At coarse sizes the
block's corners are not resolved and L_c is a few percent short of W; the ratio is
reported (contact_length_over_width).

Residual dependence on the angle: NewtonIntegrator's local damping of the rock particles
acts on each global component of their acceleration (YADE's rule), which is not rotation
invariant; it acts on unbalanced forces only, and the programme above keeps them small
where anything is read.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np

from ..common import scene
from ..common.conventions import slab_thickness_m
from ..common.guards import EnergyWatch
from .interface import Corrections, InterfaceParameters
from .body import BoltBodyParameters
from .pim_engine import PimInterface, install_bolt
from .platen import BoltFrame, PlatenDrive
from ..common.runners import run_until
from ..rock.materials import CpmParams
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from ..rock.specimen import SpecimenSpec, generate_packing
from ..common.validation import require_finite, require_positive

# A stiff, strong rock that never damages: this scenario tests the interface, not the rock.
TEST_ROCK = CpmParams(young_Pa=5e9, ks_over_kn=0.3, friction_angle_deg=38.7, sigma_t_Pa=20e6,
                      eps_crack_onset=1e-3, rel_ductility=30.0, density_kg_m3=2600.0)
DAMPING = 0.3          # NewtonIntegrator's local damping, and the platen's normal motion's
BLOCK_RUNS = ("", "stiff", "held", "half")   # "" is the test itself (module docstring)
STIFF_GLUE_FACTOR = 1000.0   # "stiff" glue: interface shear stiffness and cohesion times this
# Platen speed of a block-compliance run over the test's slow speed: about the test's stress
# rate (the glued block is about five times stiffer than the test's platen stiffness).
BLOCK_RUN_SPEED_FACTOR = {"stiff": 0.2, "held": 0.2, "half": 1.0}
FIT_RANGE = (0.1, 0.4)       # law diagnostics: stiffness fit between these fractions of the
                             # expected peak
BOUNDARY_FIT_RANGE = (0.1, 0.6)   # boundary: a wider range averages the block's vibration
# The slow phase lasts until the platen has moved 3 expected peak slips and the boundary
# stress has levelled off (risen by at most PLATEAU_RISE of the expected peak over the last
# expected peak slip), and at most MAX_SLOW_PHASE_PEAK_DISPS expected peak slips.
PLATEAU_RISE = 0.01
MAX_SLOW_PHASE_PEAK_DISPS = 20.0

# Loading phases recorded with each row: each velocity ramp, then the velocity held.
SLOW_RAMP, SLOW, FAST_RAMP, FAST, SLOWDOWN, RESIDUAL = 0, 1, 2, 3, 4, 5


@dataclass(frozen=True)
class InterfaceShearTest:
    """Inputs of one interface direct-shear run (SI units).

    angle_deg: bolt direction (deg, counter-clockwise from global x); the block and the
        loading turn with it.
    block_run: "" the interface test; "stiff", "held" or "half" a block-compliance run of
        the same packing and angle (module docstring), sheared only to
        block_run_stop_fraction of the expected peak (above the stiffness fit range), at
        BLOCK_RUN_SPEED_FACTOR times the test's slow speed.
    """
    mean_diameter_m: float
    seed: int
    corrections: Corrections = Corrections()
    interface: InterfaceParameters = InterfaceParameters(2e8, 9e7, 0.83, 2e5)
    normal_stress_Pa: float = 0.5e6
    block_width_m: float = 6.0
    block_height_m: float = 2.5
    bolt_diameter_m: float = 0.2
    size_ratio: float = 1.5
    shear_distance_in_diameters: float = 2.4
    normal_load_periods: float = 1.0   # normal load ramp, then hold, each this many periods
    periods_to_peak: float = 3.0       # loading time to the expected peak, in block periods
    sliding_speedup: float = 25.0      # sliding-phase rate over the pre-peak rate
    residual_periods: float = 2.0      # back at the slow rate at 2 d, held this many periods
    residual_settle_periods: float = 0.5  # of which the first are not in the after-2d mean
    peak_smoothing_periods: float = 0.5   # boundary stress averaged over this for the peak
    timestep_safety: float = 0.5
    angle_deg: float = 0.0
    block_run: str = ""
    block_run_stop_fraction: float = 0.7

    def __post_init__(self):
        require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        require_positive("normal_stress_Pa", self.normal_stress_Pa, "Pa")
        require_finite("angle_deg", self.angle_deg, "deg")
        if self.block_run not in BLOCK_RUNS:
            raise ValueError(f"block_run must be one of {BLOCK_RUNS}, got {self.block_run!r}")
        if not BOUNDARY_FIT_RANGE[1] < self.block_run_stop_fraction <= 1.0:
            raise ValueError(f"block_run_stop_fraction must be in ({BOUNDARY_FIT_RANGE[1]}, 1]"
                             f" (-), got {self.block_run_stop_fraction!r}")

    @property
    def expected_peak_Pa(self) -> float:
        return (self.interface.friction_coefficient * self.normal_stress_Pa
                + self.interface.cohesion_Pa)

    @property
    def loading_period_s(self) -> float:
        """Period (s) of the block on its interface spring, 2 pi sqrt(rho H / k_s): the time
        scale the loading must be slow against, and of the block's slowest vibration."""
        return 2 * math.pi * math.sqrt(TEST_ROCK.density_kg_m3 * self.block_height_m
                                       / self.interface.shear_stiffness_N_per_m3)

    @property
    def frame(self) -> BoltFrame:
        """The bolt's axes; the pivot (the origin) is on the bolt axis."""
        return BoltFrame(self.angle_deg)

    def for_block_compliance(self, kind: str = "stiff") -> "InterfaceShearTest":
        """The block-compliance run of this test (module docstring): same packing, angle and
        loading programme, corrections on whatever the test's, so that one such run serves
        the corrections-on and -off tests of a packing and angle."""
        if kind not in BLOCK_RUNS[1:]:
            raise ValueError(f"kind must be one of {BLOCK_RUNS[1:]}, got {kind!r}")
        return dataclasses.replace(self, block_run=kind, corrections=Corrections())

    def law_interface(self) -> InterfaceParameters:
        """The interface the law is given: the test's; for the "stiff" glue the test's with
        k_s and c times STIFF_GLUE_FACTOR (k_n as tested); for "half", k_s halved."""
        i = self.interface
        if self.block_run == "stiff":
            f = STIFF_GLUE_FACTOR
            return dataclasses.replace(i, shear_stiffness_N_per_m3=f * i.shear_stiffness_N_per_m3,
                                       cohesion_Pa=f * self.expected_peak_Pa,
                                       cohesion_breaks_on_slip=False)
        if self.block_run == "half":
            return dataclasses.replace(i, shear_stiffness_N_per_m3=0.5 * i.shear_stiffness_N_per_m3)
        return i


def _bonded_block(test: "InterfaceShearTest", base_n_m: float, frame: BoltFrame):
    """The block's packing as bonded, undamageable rock with its lowest point at n = base_n_m
    in the bolt's axes, mapped to global coordinates by frame (an exact rotation)."""
    from yade import O
    pk = generate_packing(SpecimenSpec(width_m=test.block_width_m, height_m=test.block_height_m,
                                       mean_diameter_m=test.mean_diameter_m,
                                       size_ratio=test.size_ratio, seed=test.seed))
    base = float(np.min(pk.centres_m[:, 1] - pk.radii_m))
    local = pk.centres_m + np.array([0.0, base_n_m - base])
    placed = dataclasses.replace(pk, centres_m=frame.to_global(local))
    ids = add_bonded_rock(placed, TEST_ROCK)
    O.bodies[ids[0]].material.neverDamage = True
    return ids, pk


def run_interface_shear(test: InterfaceShearTest, record_every: int = 50, verbose=False) -> dict:
    """Build and run one test; returns the curve (dict of arrays), the law diagnostics
    ("summary", ``summarize``; empty for a block-compliance run) and the boundary measures
    ("boundary", ``boundary_summary``)."""
    from yade import O
    started = time.time()
    O.reset()
    frame = test.frame
    t = slab_thickness_m(test.mean_diameter_m)
    rb = 0.5 * test.bolt_diameter_m
    overlap = 0.25 * 0.5 * test.mean_diameter_m  # bottom particles start overlapping the bolt
    rock_ids, pk = _bonded_block(test, rb - overlap, frame)
    pim = PimInterface(test.law_interface(), t, test.corrections)
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(pk),
                                     after_interactions=[pim.engine()], damping=DAMPING)
    slide = test.shear_distance_in_diameters * test.mean_diameter_m
    bolt = install_bolt(pim, tuple(frame.to_global((-1.0, 0.0))),
                        tuple(frame.to_global((test.block_width_m + slide + 1.0, 0.0))),
                        test.bolt_diameter_m, BoltBodyParameters.paper_tunnel())
    for i in bolt.ball_ids:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    footprint = block_footprint_m(frame, rock_ids, rb)
    # Platen: the particles within 0.75 mean diameters of the top (in the bolt's axes),
    # clumped and driven.
    positions = np.array([O.bodies[i].state.pos for i in rock_ids])
    heights = frame.to_local(positions)[:, 1]
    platen_members = [i for i, n in zip(rock_ids, heights)
                      if n > heights.max() - 0.75 * test.mean_diameter_m]
    platen = O.bodies.clump(platen_members)
    drive = PlatenDrive(platen, frame, DAMPING, reference_ids=bolt.ball_ids)
    # The drive runs after every force is in (contact laws, PIM), just before Newton.
    newton = next(k for k, e in enumerate(O.engines) if e.label == "newton")
    O.engines = O.engines[:newton] + [drive.engine()] + O.engines[newton:]

    bond_and_set_timestep(pim, test.timestep_safety)

    # Period of the block on its interface spring: the time scale the loading must be slow
    # against (mass per area rho H over stiffness per area k_s). From the test's interface,
    # also for a glued run: the same loading programme.
    period = test.loading_period_s
    area = test.block_width_m * t
    normal_force = test.normal_stress_Pa * area
    block_mass = sum(O.bodies[i].state.mass for i in rock_ids)
    peak_disp = test.expected_peak_Pa / test.interface.shear_stiffness_N_per_m3
    v_slow = peak_disp / (test.periods_to_peak * period)
    v_fast = test.sliding_speedup * v_slow
    # Kinetic energy bound: the whole block at ten times the sliding speed.
    watch = EnergyWatch(max_kinetic_energy_J=0.5 * block_mass * (10 * v_fast) ** 2 + 1.0)
    O.engines = O.engines + [watch.engine()]

    def steps(seconds):
        return max(1, int(seconds / O.dt))

    # 1. Normal load: ramp, then hold.
    ramp = steps(test.normal_load_periods * period)
    drive.ramp_normal_force(0.0, normal_force, ramp)
    O.run(ramp, True)
    O.run(steps(test.normal_load_periods * period), True)
    watch.raise_if_tripped()
    held = []
    if test.block_run == "held":
        held = sorted({int(i) for i in pim.contacts()["rock_id"]})
        for i in held:
            state = O.bodies[i].state
            state.blockedDOFs = "xyzXY"
            state.vel = (0.0, 0.0, 0.0)
    if verbose:
        from yade import utils
        c = pim.contacts()
        print("after normal load: iter", O.iter, "dt", O.dt, "sigma_n", c["normal_force_N"].sum() / area,
              "contacts", len(c["rock_id"]), "sumA/(W t)", c["area_m2"].sum() / area,
              "KE", utils.kineticEnergy(), flush=True)

    # 2. Shear. Reference positions at the start.
    pos0 = {i: np.array(O.bodies[i].state.pos)[:2] for i in rock_ids}
    drive.take_means()
    disp0 = drive.displacement_m()
    rows = []
    phase = [SLOW_RAMP]

    def record():
        m = drive.take_means()
        boundary = (m["axial_disp_m"] - disp0[0], m["normal_disp_m"] - disp0[1],
                    m["axial_force_N"] / area, m["normal_force_N"] / area)
        c = pim.contacts()
        ids = c["rock_id"]
        if len(ids) == 0:
            rows.append((O.iter, O.time, phase[0], *boundary, 0, 0, 0, 0, 0))
            return
        ds = frame.along(np.array([np.array(O.bodies[int(i)].state.pos)[:2] - pos0[int(i)]
                                   for i in ids]))
        radii = np.array([O.bodies[int(i)].shape.radius for i in ids])
        a = c["area_m2"]
        contact_area = contact_length_m(c["arc_length_m"], radii) * t
        rows.append((O.iter, O.time, phase[0], *boundary,
                     float(np.sum(ds * a) / np.sum(a)) if a.sum() > 0 else float(ds.mean()),
                     float(-np.sum(frame.along(c["shear_force_N"])) / contact_area),
                     float(np.sum(c["normal_force_N"]) / contact_area), len(ids),
                     contact_area / area))

    def past_the_peak(span_m):
        """The boundary stress over the last span_m of platen travel is not above its mean
        over the span before by more than PLATEAU_RISE of the expected peak (a weaker
        interface, e.g. corrections off, peaks later than 3 expected peak slips)."""
        u = np.array([r[3] for r in rows])
        tau = np.array([r[5] for r in rows])
        last = tau[u > u[-1] - span_m]
        before = tau[(u <= u[-1] - span_m) & (u > u[-1] - 2.0 * span_m)]
        return bool(last.size and before.size
                    and last.mean() - before.mean() <= PLATEAU_RISE * test.expected_peak_Pa)

    def shear(v_from, v_to, ramp_phase, done, max_disp, hold_s=0.0):
        """Ramp the platen velocity over one period, then hold it until done(row) and for at
        least hold_s (s)."""
        drive.ramp_velocity(v_from, v_to, steps(period))
        phase[0] = ramp_phase
        held_since = []

        def control():
            record()
            if verbose and len(rows) % 20 == 0:
                print(rows[-1], flush=True)
            if drive.ramps_done():
                if not held_since:
                    held_since.append(O.time)
                phase[0] = ramp_phase + 1
                return done(rows[-1]) and O.time - held_since[0] >= hold_s
            return False

        run_until(control, record_every, max_steps=50 * steps(max_disp / v_to)
                  + steps(period + hold_s), watch=watch)

    if test.block_run:
        stop = test.block_run_stop_fraction * test.expected_peak_Pa
        shear(0.0, BLOCK_RUN_SPEED_FACTOR[test.block_run] * v_slow, SLOW_RAMP,
              lambda r: r[5] >= stop, 3.0 * peak_disp)
    else:
        # Past the peak slowly; slide fast; back to the slow rate on arriving at 2 d, so that
        # the after-2d stress is read at the peak's rate (NewtonIntegrator's local damping
        # drags on a block sliding fast, by an amount that depends on the direction).
        two_d = 2.0 * test.mean_diameter_m
        slowdown = 0.5 * (v_fast + v_slow) * period  # distance covered while slowing down
        shear(0.0, v_slow, SLOW_RAMP,
              lambda r: r[3] >= 3.0 * peak_disp and (
                  past_the_peak(peak_disp) or r[3] >= MAX_SLOW_PHASE_PEAK_DISPS * peak_disp),
              MAX_SLOW_PHASE_PEAK_DISPS * peak_disp)
        shear(v_slow, v_fast, FAST_RAMP, lambda r: r[3] >= two_d - slowdown, two_d)
        shear(v_fast, v_slow, SLOWDOWN, lambda r: r[3] >= two_d, slowdown,
              hold_s=test.residual_periods * period)
    wall = time.time() - started
    curve = {k: np.array([r[j] for r in rows]) for j, k in enumerate(
        ("iter", "time_s", "phase", "platen_disp_m", "platen_normal_disp_m",
         "boundary_shear_stress_Pa", "applied_normal_stress_Pa", "shear_disp_m", "shear_stress_Pa", "normal_stress_Pa",
         "contacts", "contact_length_over_width"))}
    return {"curve": curve, "summary": {} if test.block_run else summarize(test, curve),
            "boundary": boundary_summary(test, curve, footprint), "particles": len(rock_ids),
            "held_particles": len(held), "footprint_width_m": footprint,
            "steps": O.iter, "wall_s": wall, "dt_s": O.dt,
            "python_s_per_step": pim.python_seconds_per_step(), "packing": pk}


def block_footprint_m(frame: BoltFrame, rock_ids, bolt_radius_m: float) -> float:
    """Length (m) of bolt the block covers as laid, before any load: the shadows
    [s - R, s + R] of the rock particles that overlap the bolt, merged as in
    contact_length_m. A geometric measure of the specimen (its bottom face's contact with
    the bolt), not of the law: a diagnostic of how much of W the block touches."""
    from yade import O
    pos = np.array([O.bodies[i].state.pos for i in rock_ids])
    radii = np.array([O.bodies[i].shape.radius for i in rock_ids])
    local = frame.to_local(pos)
    touching = np.abs(local[:, 1]) < bolt_radius_m + radii
    if not touching.any():
        return 0.0
    return contact_length_m(local[touching, 0], radii[touching])


def contact_length_m(arc_length_m: np.ndarray, radius_m: np.ndarray) -> float:
    """Length (m) of bolt covered by the shadows [s - R, s + R] of the touching particles,
    gaps of up to two diameters between neighbouring shadows counted as covered."""
    order = np.argsort(arc_length_m)
    lo = arc_length_m[order] - radius_m[order]
    hi = arc_length_m[order] + radius_m[order]
    total, start, end = 0.0, lo[0], hi[0]
    for k in range(1, len(lo)):
        if lo[k] - end <= 2.0 * (radius_m[order][k] + radius_m[order][k - 1]):
            end = max(end, hi[k])
        else:
            total += end - start
            start, end = lo[k], hi[k]
    return total + end - start


def _elastic_slope(u: np.ndarray, tau: np.ndarray, expected: float,
                   usable: np.ndarray | None = None, fit_range=FIT_RANGE) -> float:
    """Slope (Pa/m) of tau over u between fit_range of expected, before tau first reaches 90%
    of its largest value, on the usable records only (all by default); with fewer than two
    records in range, the secant to the first usable record past the upper bound."""
    usable = np.ones(len(tau), bool) if usable is None else np.asarray(usable, bool)
    if not usable.any():
        return float("nan")
    first_peak = int(np.argmax(tau >= 0.9 * tau[usable].max())) if len(tau) else 0
    pre = np.zeros(len(tau), bool)
    pre[:max(first_peak, 2)] = True
    sel = pre & usable & (tau > fit_range[0] * expected) & (tau < fit_range[1] * expected)
    if sel.sum() >= 2:
        return float(np.polyfit(u[sel], tau[sel], 1)[0])
    past = usable & (tau > fit_range[1] * expected)
    if not past.any():
        return float("nan")
    k = int(np.argmax(past))
    return float(tau[k] / u[k]) if u[k] > 0 else float("nan")


def _after_two_diameters(test: InterfaceShearTest, u: np.ndarray, tau: np.ndarray) -> float:
    two_d = 2.0 * test.mean_diameter_m
    window = (u >= two_d) & (u <= two_d + 0.2 * test.mean_diameter_m)
    return float(np.mean(tau[window])) if window.any() else float(tau[-1])


def summarize(test: InterfaceShearTest, curve: dict) -> dict:
    """Law diagnostics: macroscopic shear stiffness (fit between 10% and 40% of the expected
    peak), peak stress, and stress after two mean diameters of slip, each over its expected
    value mu * sigma_n + c, with sigma_n the measured normal stress on the contact area; all
    from the interface law's own forces and the contact particles' displacements."""
    tau, u = curve["shear_stress_Pa"], curve["shear_disp_m"]
    sigma_n = float(np.median(curve["normal_stress_Pa"]))
    expected = test.interface.friction_coefficient * sigma_n + test.interface.cohesion_Pa
    ks = _elastic_slope(u, tau, expected)
    return {"ks_macro_over_input": float(ks / test.interface.shear_stiffness_N_per_m3),
            "tau_peak_over_expected": float(tau.max() / expected),
            "tau_at_2d_over_expected": _after_two_diameters(test, u, tau) / expected,
            "sigma_n_over_applied": sigma_n / test.normal_stress_Pa,
            "contact_length_over_width": float(np.median(curve["contact_length_over_width"]))}


def _moving_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Means of every n consecutive values (n >= 1; all of x if shorter)."""
    n = max(1, min(int(n), len(x)))
    c = np.cumsum(np.concatenate([[0.0], x]))
    return (c[n:] - c[:-n]) / n


def boundary_summary(test: InterfaceShearTest, curve: dict,
                     footprint_width_m: float | None = None) -> dict:
    """Boundary measures of one run (module docstring). For the test: peak and after-2d
    boundary stress over mu sigma_n,applied + c, and the platen stiffness (Pa/m); for a
    block-compliance run its platen stiffness (and, for a glue, that is the block's,
    block_stiffness_Pa_per_m).
    Peak: the largest mean of the boundary stress over peak_smoothing_periods (the
    block's vibrations are not the interface's strength) in the slow phase; after 2 d:
    the mean over the slow residual phase after its first residual_settle_periods."""
    tau, u = curve["boundary_shear_stress_Pa"], curve["platen_disp_m"]
    phase, time_s = curve["phase"], curve["time_s"]
    sigma_n = float(np.median(curve["applied_normal_stress_Pa"]))
    expected = test.interface.friction_coefficient * sigma_n + test.interface.cohesion_Pa
    k_platen = _elastic_slope(u, tau, expected, usable=phase == SLOW,
                              fit_range=BOUNDARY_FIT_RANGE)
    ks_input = test.interface.shear_stiffness_N_per_m3
    out = {"normal_stress_over_applied": sigma_n / test.normal_stress_Pa}
    if footprint_width_m is not None:
        out["footprint_over_width"] = footprint_width_m / test.block_width_m
    if test.block_run:
        out = {"platen_stiffness_Pa_per_m": k_platen, **out}
        if test.block_run in ("stiff", "held"):
            out["block_stiffness_Pa_per_m"] = k_platen
        return out
    period = test.loading_period_s
    slow = phase <= SLOW
    record_s = float(np.median(np.diff(time_s))) if len(time_s) > 1 else period
    smoothed = _moving_mean(tau[slow], round(test.peak_smoothing_periods * period / record_s))
    residual = phase == RESIDUAL
    if residual.any():
        start = time_s[residual][0] + test.residual_settle_periods * period
        residual &= time_s >= start
    after_2d = float(np.mean(tau[residual])) if residual.any() else float("nan")
    # Diagnostic, not a boundary measure: the boundary stress over the mean displacement of
    # the particles on the bolt (the interface's own slip, block compliance excluded).
    k_contacts = _elastic_slope(curve["shear_disp_m"], tau, expected, usable=phase == SLOW,
                                fit_range=BOUNDARY_FIT_RANGE)
    return {"peak_over_expected": float(smoothed.max() / expected),
            "after_2d_over_expected": after_2d / expected,
            "platen_stiffness_Pa_per_m": k_platen,
            "ks_platen_over_input": k_platen / ks_input,
            "ks_contact_slip_over_input": k_contacts / ks_input,
            "peak_unsmoothed_over_expected": float(tau[slow].max() / expected),
            "normal_disp_at_end_m": float(curve["platen_normal_disp_m"][-1]), **out}


def interface_stiffness_in_series(platen_stiffness: float, block_stiffness: float) -> float:
    """k_interface = 1 / (1/k_platen - 1/k_block) (per area, Pa/m): the interface spring in
    series with the block's; NaN unless k_block > k_platen > 0."""
    if not (block_stiffness > platen_stiffness > 0):
        return float("nan")
    return 1.0 / (1.0 / platen_stiffness - 1.0 / block_stiffness)


def block_stiffness_Pa_per_m(kind: str, block_run_platen_stiffness: float,
                             test_platen_stiffness: float | None = None) -> float:
    """The block's stiffness per area (Pa/m) from a block-compliance run of this kind: a
    glue's platen stiffness is the block's; from "half" (interface k_s halved, in series
    with the same block) 1/k_block = 2/k_platen(test) - 1/k_platen(half), which needs
    the platen stiffness of the corrections-on test with the full k_s."""
    if kind in ("stiff", "held"):
        return float(block_run_platen_stiffness)
    if kind == "half":
        if test_platen_stiffness is None:
            raise ValueError("a 'half' block run needs the corrections-on test's platen "
                             "stiffness (Pa/m)")
        compliance = 2.0 / test_platen_stiffness - 1.0 / block_run_platen_stiffness
        return 1.0 / compliance if compliance > 0 else float("nan")
    raise ValueError(f"kind must be one of {BLOCK_RUNS[1:]}, got {kind!r}")


def boundary_ratios(test: InterfaceShearTest, boundary: dict,
                    block_stiffness: float | None) -> dict:
    """The issue's three ratios from the boundary measures of a test and the block's
    stiffness (Pa/m, ``block_stiffness_Pa_per_m``): peak_over_expected,
    after_2d_over_expected, ks_over_input (the interface stiffness with the block's
    compliance taken out; NaN without a block stiffness)."""
    k_i = (interface_stiffness_in_series(boundary["platen_stiffness_Pa_per_m"], block_stiffness)
           if block_stiffness is not None else float("nan"))
    return {"peak_over_expected": boundary["peak_over_expected"],
            "after_2d_over_expected": boundary["after_2d_over_expected"],
            "ks_over_input": k_i / test.interface.shear_stiffness_N_per_m3}


def run_boundary_test(test: InterfaceShearTest, kind: str = "stiff", record_every: int = 50,
                      block_stiffness: float | None = None) -> dict:
    """The test and (unless the block's stiffness, Pa/m, is given) its block-compliance run
    of this kind ("half" also needs the corrections-on test: run here if the test is
    not it); returns the results ("test", "block_run"), block_stiffness_Pa_per_m and the
    ratios (``boundary_ratios``)."""
    result = run_interface_shear(test, record_every)
    block = None
    if block_stiffness is None:
        block = run_interface_shear(test.for_block_compliance(kind), record_every)
        reference = None
        if kind == "half":
            on = dataclasses.replace(test, corrections=Corrections())
            reference = (result if on == test else run_interface_shear(on, record_every))[
                "boundary"]["platen_stiffness_Pa_per_m"]
        block_stiffness = block_stiffness_Pa_per_m(
            kind, block["boundary"]["platen_stiffness_Pa_per_m"], reference)
    return {"test": result, "block_run": block, "block_stiffness_Pa_per_m": block_stiffness,
            "ratios": boundary_ratios(test, result["boundary"], block_stiffness)}
