"""Stage 1: the ground at rest before the tunnel, one state per packing seed, the same for
every case of that seed (the overburden moves the tunnel within the same domain).

Geostatic ground (``TunnelCase.hydrostatic_stress_Pa`` None)
  * The domain [0, W] x [0, H] of calibrated rock (``rock.bonding``: bonded at rest, so
    the ground starts stress-free), particle density so that the slab weighs what the
    rock does (``parameters``); the base row fixed, the side columns on rollers (x
    blocked), the surface free.
  * Gravity is ramped on over a fixed time (``ramp_steps``; a sudden load would ring and overshoot
    the static stress), then the ground is cycled with local damping until the
    unbalanced-force ratio (``common.equilibrium``) is below the geostatic criterion and
    the vertical stress at mid-depth, the contact forces across a horizontal line over the
    central half of the width (``analysis.stress.line_stress_Pa``), is within
    geostatic_stress_tolerance of rho g h. (A Love-Weber band average read 2-7% high
    near the fixed base of a 60 m domain, where the base and the roller columns share the
    load unevenly; the traction across a line is what carries the weight.)
  * Measured: K0 = sigma_h / sigma_v in bands at several depths, and the settled surface.
Hydrostatic ground (the closed-form check)
  * No gravity; the left and bottom sides on rollers, a flexible membrane of constant
    forces on the right and top sides, p0 times the bin length times t on the outermost
    particle of each bin one mean diameter long (as ``rock.labtests`` confines its
    specimens), ramped on, then cycled to equilibrium: p0 in both directions (K0 = 1);
    the tunnel sits at the domain's centre.
Built in every case's own process, not saved and reloaded. YADE's ``O.save`` / ``O.load``
(Debian's 2023.02a) does not keep CPM's contact state: after a reload every CpmPhys has
lost its shear strain epsT, its plastic strains, its damage (kappaD, omega) and holds
garbage in relResidualStrength (measured on the tunnel's ground: the median bond shear
force fell from 4.5e5 to 9 N), and Python cannot set them back (read-only). The reloaded
ground is then far from equilibrium: the unbalanced-force ratio jumped from 9e-5 to 0.63
at the first step, and with nothing else changed the particles over the crown fell
0.25 m within 5,000 steps (studies/tunnel/ground_creep_probe.py). Until 2026-12-24
(GROUND_VERSION 1) every case started from such a reload, so every stored case before
that counts this fall in its convergence. Building costs one ground per case (9,000
steps at the default step: 230-238 s beside another case), and ``ground_key`` still names the ground
in each case's record.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from dataclasses import dataclass

import numpy as np

from ..analysis.stress import line_stress_Pa
from ..common import scene
from ..common.conventions import PLANAR_BLOCKED_DOFS, slab_thickness_m
from ..common.equilibrium import movable, run_to_equilibrium
from ..common.guards import EnergyWatch
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from ..rock.materials import load_material
from ..rock.specimen import SpecimenSpec, generate_packing
from .parameters import StageControl, TunnelCase

GROUND_VERSION = 2
"""The ground's procedure, in its key (``ground_key``): 2 builds it in every case's process
(module docstring); 1 saved it once per seed and reloaded it."""
GRAVITY_RAMP_STEPS = 4000
"""Steps over which gravity (or the hydrostatic stress) is ramped on at the default time
step (``StageControl().timestep_safety``): about two periods of the domain's fundamental
vertical mode (4 H / c_p = 2.6 s for 192 m of tunnel_rock; 4000 steps of 1.27e-3 s)."""
RAMP_INCREMENTS = 20


def ramp_steps(timestep_safety: float) -> int:
    """Steps of the ramp at this safety factor (-): GRAVITY_RAMP_STEPS at the default, more
    at a smaller step, so that the ramp takes the same simulated time (the step is the
    safety times the scene's stable limit) and a time-step check changes the step only.
    (Fixed in steps, half the step loaded in half the time, and at 86 m that ran away.)
    A multiple of RAMP_INCREMENTS."""
    if not (isinstance(timestep_safety, (int, float)) and timestep_safety > 0.0):
        raise ValueError(f"timestep_safety must be > 0 (-), got {timestep_safety!r}")
    per = GRAVITY_RAMP_STEPS * StageControl().timestep_safety / timestep_safety
    return RAMP_INCREMENTS * max(1, round(per / RAMP_INCREMENTS))


@dataclass
class Ground:
    """The ground in O: rock body ids, its slab thickness, where its surface is, and what
    stage 1 measured."""
    rock_ids: np.ndarray
    slab_thickness_m: float
    mean_diameter_m: float
    particle_density_kg_m3: float
    surface_y_m: float
    packing_hash: str
    membrane: list            # (id, fx, fy) of the hydrostatic membrane forces (N), or []
    record: dict              # stage 1 measurements (steps, ratio, K0, stresses, wall_s)


def _packing(case: TunnelCase):
    material = load_material(case.material)
    g = case.geometry
    d = g.mean_diameter_m or material.mean_diameter_m
    return material, generate_packing(SpecimenSpec(
        width_m=g.domain_width_m, height_m=g.domain_depth_m, mean_diameter_m=d,
        size_ratio=material.size_ratio, seed=g.seed))


def ground_key(case: TunnelCase) -> str:
    """Hash of everything the ground depends on (not the overburden, not the bolts)."""
    material, packing = _packing(case)
    c = case.control
    payload = {"version": GROUND_VERSION, "packing": packing.spec.key(),
               "cpm": dataclasses.asdict(material.cpm),
               "bulk_density": case.bulk_density_kg_m3, "gravity": case.gravity_m_per_s2,
               "hydrostatic": case.hydrostatic_stress_Pa, "damping": c.damping,
               "safety": c.timestep_safety, "geostatic": dataclasses.asdict(c.geostatic),
               "stress_tolerance": c.geostatic_stress_tolerance,
               "ramp": ramp_steps(c.timestep_safety)}
    text = json.dumps(payload, sort_keys=True, default=float)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def particle_density(packing, bulk_density_kg_m3: float, thickness_m: float) -> float:
    """Sphere density (kg/m^3) that gives the slab the rock's bulk density."""
    solid = float(np.sum(4.0 / 3.0 * math.pi * packing.radii_m ** 3))
    return bulk_density_kg_m3 * packing.spec.width_m * packing.spec.height_m * thickness_m / solid


def _surface_y(ids, mean_diameter: float) -> float:
    """Mean top of the particles of the top layer (m)."""
    from yade import O
    tops = np.array([O.bodies[int(i)].state.pos[1] + O.bodies[int(i)].shape.radius
                     for i in ids])
    return float(np.mean(tops[tops > tops.max() - mean_diameter]))


def _membrane(ids, width, height, mean_diameter):
    """(id, unit inward normal, bin length) of the outermost particle of each bin of the
    right and top sides (m); the left and bottom sides are rollers (``roller_sides``)."""
    from yade import O
    xy = np.array([[O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]] for i in ids])
    r = np.array([O.bodies[int(i)].shape.radius for i in ids])
    out = []
    for axis, length in ((1, height), (0, width)):   # bins along y for the sides, x for top/bottom
        n = max(1, int(round(length / mean_diameter)))
        bins = np.minimum((xy[:, axis] / length * n).astype(int), n - 1)
        other = 1 - axis
        for k in range(n):
            members = np.flatnonzero(bins == k)
            if not members.size:
                continue
            low = members[np.argmin(xy[members, other] - r[members])]
            high = members[np.argmax(xy[members, other] + r[members])]
            inward = np.zeros(2)
            inward[other] = 1.0
            out.append((int(ids[high]), -inward, length / n))
    return out


def roller_sides(ids, mean_diameter):
    """Hydrostatic ground: the left column on x-rollers, the bottom row on y-rollers; the
    membrane loads the opposite sides. Without them nothing would hold the domain, and
    any residual of the membrane's forces or moment would drive it off as a rigid body.
    Their distance from the tunnel (ten radii) keeps their influence on it near 1%."""
    from yade import O
    for i in ids:
        st = O.bodies[int(i)].state
        p, r = st.pos, O.bodies[int(i)].shape.radius
        left, bottom = p[0] - r < 0.5 * mean_diameter, p[1] - r < 0.5 * mean_diameter
        if left and bottom:
            st.blockedDOFs = "xyzXYZ"
        elif left:
            st.blockedDOFs = "x" + PLANAR_BLOCKED_DOFS
        elif bottom:
            st.blockedDOFs = "y" + PLANAR_BLOCKED_DOFS


def _stresses(y, surface_y, width, thickness, mean_diameter):
    """(sigma_v, sigma_h) at depth surface_y - y (Pa): sigma_v across the horizontal line
    over the central half of the width, sigma_h across the vertical centre line over
    +-2 mean diameters of y (``analysis.stress.line_stress_Pa``)."""
    sv = line_stress_Pa(1, y, (0.25 * width, 0.75 * width), thickness)
    sh = line_stress_Pa(0, 0.5 * width, (y - 2 * mean_diameter, y + 2 * mean_diameter),
                        thickness)
    return sv, sh


def _k0_profile(surface_y, width, thickness, mean_diameter, bulk_density, gravity):
    """sigma_v, sigma_h, K0 and rho g h at 1/4, 1/2 and 3/4 of the depth."""
    rows = []
    for frac in (0.25, 0.5, 0.75):
        y = surface_y * (1.0 - frac)
        sv, sh = _stresses(y, surface_y, width, thickness, mean_diameter)
        rows.append({"depth_m": surface_y - y, "sigma_v_Pa": sv, "sigma_h_Pa": sh,
                     "K0": sh / sv, "rho_g_h_Pa": bulk_density * gravity * (surface_y - y)})
    return rows


def build(case: TunnelCase, progress=None) -> Ground:
    """Build stage 1 from the packing and bring it to rest (module docstring)."""
    from yade import O
    started = time.time()
    material, packing = _packing(case)
    g = case.geometry
    d = packing.mean_diameter_m
    t = slab_thickness_m(d)
    rho = particle_density(packing, case.bulk_density_kg_m3, t)
    O.reset()
    ids = np.asarray(add_bonded_rock(packing, material.cpm.replace(density_kg_m3=rho)))
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=case.control.damping)
    W, H = g.domain_width_m, g.domain_depth_m
    hydro = case.hydrostatic_stress_Pa
    for i in ids:
        st = O.bodies[int(i)].state
        p, r = st.pos, O.bodies[int(i)].shape.radius
        if hydro is None:
            if p[1] - r < 0.5 * d:
                st.blockedDOFs = "xyzXYZ"         # the base
            elif p[0] - r < 0.5 * d or p[0] + r > W - 0.5 * d:
                st.blockedDOFs = "x" + PLANAR_BLOCKED_DOFS   # rollers
    bond_and_set_timestep(None, case.control.timestep_safety)
    watch = EnergyWatch(max_kinetic_energy_J=_energy_bound(packing, rho, t), period=500,
                        label="ground_watch")
    O.engines = O.engines + [watch.engine()]
    newton = next(e for e in O.engines if e.label == "newton")
    membrane = _membrane(ids, W, H, d) if hydro is not None else []
    if hydro is not None:
        roller_sides(ids, d)
    n_ramp = ramp_steps(case.control.timestep_safety)
    for k in range(1, RAMP_INCREMENTS + 1):
        share = k / RAMP_INCREMENTS
        if hydro is None:
            newton.gravity = (0.0, -case.gravity_m_per_s2 * share, 0.0)
        else:
            corner = {}
            for i, inward, length in membrane:
                f = share * hydro * length * t
                fx, fy = corner.get(i, (0.0, 0.0))
                corner[i] = (fx + f * inward[0], fy + f * inward[1])
            for i, (fx, fy) in corner.items():
                O.forces.setPermF(i, (fx, fy, 0.0))
        O.run(n_ramp // RAMP_INCREMENTS, True)
        watch.raise_if_tripped()
        if progress is not None:
            progress.update("stage 1 ramp", k * n_ramp // RAMP_INCREMENTS, n_ramp)
    forces = {}
    for i, inward, length in membrane:   # a corner particle may carry two sides' forces
        f = hydro * length * t
        fx, fy = forces.get(i, (0.0, 0.0))
        forces[i] = (fx + f * inward[0], fy + f * inward[1])
    membrane_forces = [(i, fx, fy) for i, (fx, fy) in sorted(forces.items())]
    moving = movable(ids)

    def stress_ok():
        if hydro is not None:
            return True
        surface = _surface_y(ids, d)
        sv, _ = _stresses(0.5 * surface, surface, W, t, d)
        expected = case.bulk_density_kg_m3 * case.gravity_m_per_s2 * 0.5 * surface
        ratio = sv / expected
        stress_ok.why = (f"sigma_v at mid-depth {sv:.4g} Pa is {ratio:.4f} of rho g h, "
                         f"geostatic_stress_tolerance {case.control.geostatic_stress_tolerance}")
        return abs(ratio - 1.0) <= case.control.geostatic_stress_tolerance

    eq = run_to_equilibrium(case.control.geostatic, movable_ids=moving, extra_check=stress_ok,
                            watch=watch, progress=progress, stage="stage 1 equilibrium")
    O.engines = [e for e in O.engines if e.label != "ground_watch"]
    surface = _surface_y(ids, d) if hydro is None else H
    record = {"steps": n_ramp + eq["steps"], "unbalanced_ratio": eq["ratio"],
              "history": eq["history"], "particles": int(len(ids)), "dt_s": O.dt,
              "particle_density_kg_m3": rho, "surface_y_m": surface,
              "packing_hash": packing.content_hash(), "wall_s": time.time() - started,
              "hydrostatic_stress_Pa": hydro}
    if hydro is None:
        record["profile"] = _k0_profile(surface, W, t, d, case.bulk_density_kg_m3,
                                        case.gravity_m_per_s2)
        mid = record["profile"][1]
        record["K0_mid_depth"] = mid["K0"]
        record["sigma_v_mid_over_rho_g_h"] = mid["sigma_v_Pa"] / mid["rho_g_h_Pa"]
    else:
        sv = line_stress_Pa(1, 0.5 * H, (0.25 * W, 0.75 * W), t)
        sh = line_stress_Pa(0, 0.5 * W, (0.25 * H, 0.75 * H), t)
        record["sigma_xx_Pa"], record["sigma_yy_Pa"] = sh, sv
    return Ground(ids, t, d, rho, surface, packing.content_hash(), membrane_forces, record)


def _energy_bound(packing, density, thickness) -> float:
    """Kinetic energy bound (J): the whole domain moving at 1 m/s, far beyond any
    quasi-static state."""
    mass = float(np.sum(4.0 / 3.0 * math.pi * packing.radii_m ** 3)) * density
    return 0.5 * mass * 1.0 ** 2


def ground(case: TunnelCase, progress=None) -> Ground:
    """Stage 1 in O, built in this process for every case (module docstring: why not a
    saved state). The build is deterministic, so every case of a packing seed starts
    from the same ground, bit for bit."""
    g = build(case, progress)
    g.record = dict(g.record, key=ground_key(case))
    return g
