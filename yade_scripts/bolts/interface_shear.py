"""Interface direct-shear scenario: a bonded rock block pressed on a straight, fixed bolt and
sheared along it, to measure the interface's macroscopic stiffness and strength.

Set-up (all in the slab convention of conventions.py):
  * a fixed straight bolt along the x axis (centre line y = 0), longer than the block by
    the sliding distance, so the contact length stays the block's width;
  * a dense bonded block [0, W] x [r_b, r_b + H] of random particles laid on it, its bottom
    particles overlapping the bolt surface (contacts start at zero force);
  * a rigid platen: the top particles clumped, free in y, rotation blocked (so the block
    cannot tilt under the shear couple), loaded by the normal force sigma_n * W * t;
  * shear: the platen's x velocity ramps up to a slow rate until well past the peak, then
    to a faster one for the sliding phase (friction here is rate-independent; the ramps
    keep inertia small).
Measured every few steps: interface shear and normal stress, and the shear displacement
across the interface (area-weighted mean x displacement of the particles in contact; the
bolt does not move). Stresses are the sums of the interface forces on the rock over the
contact area L_c * t, where L_c is the length of bolt covered by the shadows [x - R, x + R]
of the particles touching it, gaps of up to two diameters (packing roughness) included: a
geometric measure of the packing, independent of the law's own areas. At coarse sizes the
block's corners are not resolved and L_c is a few percent short of W; the ratio is
reported (contact_length_over_width).
"""
from __future__ import annotations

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
from ..common.runners import run_until
from ..rock.materials import CpmParams
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from ..rock.specimen import SpecimenSpec, generate_packing
from ..common.validation import require_positive

# A stiff, strong rock that never damages: this scenario tests the interface, not the rock.
TEST_ROCK = CpmParams(young_Pa=5e9, ks_over_kn=0.3, friction_angle_deg=38.7, sigma_t_Pa=20e6,
                      eps_crack_onset=1e-3, rel_ductility=30.0, density_kg_m3=2600.0)


@dataclass(frozen=True)
class InterfaceShearTest:
    """Inputs of one interface direct-shear run (SI units)."""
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
    timestep_safety: float = 0.5

    def __post_init__(self):
        require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        require_positive("normal_stress_Pa", self.normal_stress_Pa, "Pa")

    @property
    def expected_peak_Pa(self) -> float:
        return (self.interface.friction_coefficient * self.normal_stress_Pa
                + self.interface.cohesion_Pa)


def _bonded_block(test: "InterfaceShearTest", base_y_m: float):
    """The block's packing as bonded, undamageable rock with its lowest point at base_y_m."""
    from yade import O
    pk = generate_packing(SpecimenSpec(width_m=test.block_width_m, height_m=test.block_height_m,
                                       mean_diameter_m=test.mean_diameter_m,
                                       size_ratio=test.size_ratio, seed=test.seed))
    base = float(np.min(pk.centres_m[:, 1] - pk.radii_m))
    ids = add_bonded_rock(pk, TEST_ROCK, offset_m=(0.0, base_y_m - base))
    O.bodies[ids[0]].material.neverDamage = True
    return ids, pk


def run_interface_shear(test: InterfaceShearTest, record_every: int = 50, verbose=False) -> dict:
    """Build and run one test; returns the curve (dict of arrays) and the summary numbers."""
    from yade import O
    started = time.time()
    O.reset()
    t = slab_thickness_m(test.mean_diameter_m)
    rb = 0.5 * test.bolt_diameter_m
    overlap = 0.25 * 0.5 * test.mean_diameter_m  # bottom particles start overlapping the bolt
    rock_ids, pk = _bonded_block(test, rb - overlap)
    pim = PimInterface(test.interface, t, test.corrections)
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(pk),
                                     after_interactions=[pim.engine()], damping=0.3)
    slide = test.shear_distance_in_diameters * test.mean_diameter_m
    bolt = install_bolt(pim, (-1.0, 0.0), (test.block_width_m + slide + 1.0, 0.0),
                        test.bolt_diameter_m, BoltBodyParameters.paper_tunnel())
    for i in bolt.ball_ids:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    # Platen: the particles within one max diameter of the top, clumped.
    ys = np.array([O.bodies[i].state.pos[1] for i in rock_ids])
    top = ys.max()
    platen_members = [i for i, y in zip(rock_ids, ys) if y > top - 0.75 * test.mean_diameter_m]
    platen = O.bodies.clump(platen_members)
    O.bodies[platen].state.blockedDOFs = "xzXYZ"
    O.bodies[platen].state.vel = (0, 0, 0)

    bond_and_set_timestep(pim, test.timestep_safety)

    # Period of the block on its interface spring: the time scale the loading must be slow
    # against (mass per area rho H over stiffness per area k_s).
    rho = TEST_ROCK.density_kg_m3
    period = 2 * math.pi * math.sqrt(rho * test.block_height_m
                                     / test.interface.shear_stiffness_N_per_m3)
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
    for k in range(20):
        O.forces.setPermF(platen, (0, -normal_force * (k + 1) / 20, 0))
        O.run(max(1, ramp // 20), True)
    O.run(steps(test.normal_load_periods * period), True)
    watch.raise_if_tripped()
    if verbose:
        from yade import utils
        c = pim.contacts()
        print("after normal load: iter", O.iter, "dt", O.dt, "sigma_n", c["normal_force_N"].sum() / area,
              "contacts", len(c["rock_id"]), "sumA/(W t)", c["area_m2"].sum() / area,
              "KE", utils.kineticEnergy(), flush=True)

    # 2. Shear. Reference positions at the start.
    x0 = {i: O.bodies[i].state.pos[0] for i in rock_ids}
    platen_x0 = O.bodies[platen].state.pos[0]
    rows = []

    def record():
        c = pim.contacts()
        ids = c["rock_id"]
        if len(ids) == 0:
            rows.append((O.iter, 0, 0, 0, 0, 0, 0))
            return
        dx = np.array([O.bodies[int(i)].state.pos[0] - x0[int(i)] for i in ids])
        radii = np.array([O.bodies[int(i)].shape.radius for i in ids])
        a = c["area_m2"]
        contact_area = contact_length_m(c["arc_length_m"], radii) * t
        rows.append((O.iter, O.bodies[platen].state.pos[0] - platen_x0,
                     float(np.sum(dx * a) / np.sum(a)) if a.sum() > 0 else float(dx.mean()),
                     float(-np.sum(c["shear_force_N"][:, 0]) / contact_area),
                     float(np.sum(c["normal_force_N"]) / contact_area), len(ids),
                     contact_area / area))

    def drive(v_from, v_to, until_disp):
        """Ramp the platen velocity over one period, then hold it until the interface has
        slipped until_disp (m)."""
        ramp_steps, first = steps(period), O.iter

        def control():
            frac = min(1.0, (O.iter - first) / ramp_steps)
            O.bodies[platen].state.vel = (v_from + (v_to - v_from) * frac, 0, 0)
            record()
            if verbose and len(rows) % 20 == 0:
                print(rows[-1], flush=True)
            return rows[-1][2] >= until_disp and frac >= 1.0

        run_until(control, record_every, max_steps=50 * steps(until_disp / v_to) + ramp_steps,
                  watch=watch)

    drive(0.0, v_slow, 3.0 * peak_disp)
    drive(v_slow, v_fast, slide)
    wall = time.time() - started
    curve = {k: np.array([r[j] for r in rows]) for j, k in enumerate(
        ("iter", "platen_disp_m", "shear_disp_m", "shear_stress_Pa", "normal_stress_Pa",
         "contacts", "contact_length_over_width"))}
    return {"curve": curve, "summary": summarize(test, curve), "particles": len(rock_ids),
            "steps": O.iter, "wall_s": wall, "dt_s": O.dt,
            "python_s_per_step": pim.python_seconds_per_step(), "packing": pk}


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


def summarize(test: InterfaceShearTest, curve: dict) -> dict:
    """Macroscopic shear stiffness (fit between 10% and 40% of the expected peak), peak
    stress, and stress after two mean diameters of slip, each over its expected value
    mu * sigma_n + c, with sigma_n the measured normal stress on the contact area."""
    tau, u = curve["shear_stress_Pa"], curve["shear_disp_m"]
    sigma_n = float(np.median(curve["normal_stress_Pa"]))
    expected = test.interface.friction_coefficient * sigma_n + test.interface.cohesion_Pa
    first_peak = int(np.argmax(tau >= 0.9 * tau.max())) if len(tau) else 0
    pre = slice(0, max(first_peak, 2))
    sel = (tau[pre] > 0.1 * expected) & (tau[pre] < 0.4 * expected)
    if sel.sum() >= 2:
        ks = np.polyfit(u[pre][sel], tau[pre][sel], 1)[0]
    else:  # too coarse a record: secant to the first point past 40%
        k = int(np.argmax(tau > 0.4 * expected))
        ks = tau[k] / u[k] if u[k] > 0 else float("nan")
    two_d = 2.0 * test.mean_diameter_m
    window = (u >= two_d) & (u <= two_d + 0.2 * test.mean_diameter_m)
    tau_2d = float(np.mean(tau[window])) if window.any() else float(tau[-1])
    return {"ks_macro_over_input": float(ks / test.interface.shear_stiffness_N_per_m3),
            "tau_peak_over_expected": float(tau.max() / expected),
            "tau_at_2d_over_expected": tau_2d / expected,
            "sigma_n_over_applied": sigma_n / test.normal_stress_Pa,
            "contact_length_over_width": float(np.median(curve["contact_length_over_width"]))}
