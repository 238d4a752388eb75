"""Stage 3: the bolt system, laid radially from the tunnel wall into the rock at a stated
release, coupled to the rock by the PIM engine.

  * Each bolt starts where the ray from the tunnel centre at its angle first meets rock
    (the wall as it stands at installation) plus the pattern's start offset, and runs
    radially for its length; its balls are laid over the rock (``bolts.body``), no rock
    particle is moved.
  * Body and interface are the pattern's, scaled to the row of bolts a 2D bolt stands
    for (``BoltPattern.row_factor``).
  * Time step (the means, stated): Table 2's bolt (8e13 N/m^3 bond stiffness on 0.3 m
    balls) would need a step about 5,000 times below the rock's. Two means together:
    the bolt's contact stiffness is capped (``BoltPattern.axial_stiffness_cap_N_per_m``,
    why: ``parameters.BOLT_STIFFNESS_CAP_N_PER_M``), and the bolt balls' density is scaled
    (``bolt_density_scale``) by the smallest factor that lets the capped bolt run at the
    rock's P-wave step. The checks that they do not change the answer are the studies
    bolt_stiffness (cap x1/3, x3) and bolt_mass (scale x1/4, x4). The bolts are
    weightless: a permanent force cancels the scaled weight (a steel bar weighs a few kg
    per metre, nothing against the rock's loads; scaled, it would hang on the crown).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bolts.body import Bolt, bolt_bond_states
from ..bolts.pim_engine import PimInterface, install_bolt
from ..common.guards import check_timestep, pwave_timestep_s, stable_timestep_s
from .parameters import BoltPattern, TunnelCase, bolt_fits


@dataclass
class BoltSystem:
    """The installed bolts: the PIM interface, the bolts in angle order, their angles
    (deg), the mass scaling used, and positions at installation for the slip."""
    pim: PimInterface
    bolts: list
    angles_deg: list
    density_scale: float
    lambda_install: float
    ball_xy0: list      # per bolt, (n, 2) at installation (m)
    rock_xy0: dict      # rock id -> (x, y) at installation (m)


def wall_radius_m(centre, angle_deg: float, rock_ids) -> float:
    """Distance from the centre to the first rock surface along the ray at angle_deg (m)."""
    from yade import O
    u = np.array([math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))])
    best = math.inf
    c = np.asarray(centre)
    for i in rock_ids:
        b = O.bodies[int(i)]
        d = np.array([b.state.pos[0], b.state.pos[1]]) - c
        along = float(d @ u)
        off = abs(float(d[0] * u[1] - d[1] * u[0]))
        r = b.shape.radius
        if along > 0 and off < r:
            best = min(best, along - math.sqrt(r * r - off * off))
    if not math.isfinite(best):
        raise ValueError(f"no rock along the bolt direction {angle_deg:.1f} deg")
    return best


def bolt_density_scale(pattern: BoltPattern, slab_thickness_m: float,
                       rock_pwave_dt_s: float) -> float:
    """The smallest bolt density factor S (-, >= 1) whose P-wave step r sqrt(rho S / E)
    is the rock's (E: the CohFrict modulus of the scaled body's contact stiffness), times
    the pattern's bolt_density_factor; or the pattern's explicit scale."""
    if pattern.bolt_density_scale is not None:
        return float(pattern.bolt_density_scale)
    body = pattern.body_in_slab(slab_thickness_m)
    r = 0.5 * pattern.bolt_diameter_m
    young = body.contact_normal_stiffness_N_per_m(r, slab_thickness_m) / r
    dt_bolt = r * math.sqrt(body.density_kg_per_m3 / young)
    return pattern.bolt_density_factor * max(1.0, (rock_pwave_dt_s / dt_bolt) ** 2)


def install(case: TunnelCase, ground, opening, rock_ids) -> BoltSystem:
    """Lay the pattern's bolts and couple them (module docstring); sets O.dt."""
    from yade import O
    from yade import wrapper as w
    pattern = case.bolts
    bolt_fits(pattern, case.geometry, opening.centre,
              ground.surface_y_m if case.hydrostatic_stress_Pa is None
              else case.geometry.domain_depth_m)
    t = ground.slab_thickness_m
    scale = bolt_density_scale(pattern, t, pwave_timestep_s())
    body = pattern.body_in_slab(t).with_density_scale(scale)
    pim = PimInterface(pattern.scaled_interface(), t, pattern.corrections)
    engines = list(O.engines)
    k = next(j for j, e in enumerate(engines) if isinstance(e, w.NewtonIntegrator))
    O.engines = engines[:k] + [pim.engine()] + engines[k:]
    c = np.asarray(opening.centre)
    bolts, angles = [], pattern.angles_deg()
    for a in angles:
        u = np.array([math.cos(math.radians(a)), math.sin(math.radians(a))])
        r0 = wall_radius_m(opening.centre, a, rock_ids) + pattern.start_offset_m
        start = c + r0 * u
        end = start + pattern.length_m * u
        bolts.append(install_bolt(pim, tuple(start), tuple(end), pattern.bolt_diameter_m, body))
    O.dt = stable_timestep_s(pim, case.control.timestep_safety)
    check_timestep(O.dt, pim)
    # YADE's force container grows to new bodies at the start of a step; setting a force
    # on them before it aborts the process. One step, then the weight is cancelled.
    O.step()
    gravity = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity
    for bolt in bolts:
        for i in bolt.ball_ids:
            m = O.bodies[i].state.mass
            O.forces.setPermF(i, (-m * gravity[0], -m * gravity[1], 0.0))
    ball_xy0 = [np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]]
                          for i in b.ball_ids]) for b in bolts]
    rock_xy0 = {int(i): (O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1])
                for i in rock_ids}
    return BoltSystem(pim, bolts, angles, scale, opening.lam, ball_xy0, rock_xy0)


def axial_forces(bolt: Bolt) -> tuple:
    """(distance of each bond from the bolt's inner end (m), tension (N, positive in
    tension)) along the bolt; a broken bond carries 0."""
    from yade import O
    start = np.array(bolt.start_m)
    s, tension = [], []
    for a, b, intact in bolt_bond_states(bolt):
        pa, pb = O.bodies[a].state.pos, O.bodies[b].state.pos
        mid = 0.5 * np.array([pa[0] + pb[0], pa[1] + pb[1]])
        s.append(float(np.hypot(*(mid - start))))
        if not intact:
            tension.append(0.0)
            continue
        inter = O.interactions[a, b]
        p1, p2 = O.bodies[inter.id1].state.pos, O.bodies[inter.id2].state.pos
        n12 = (p2 - p1) / (p2 - p1).norm()
        # normalForce acts on id2: pointing back to id1 when the bond is stretched.
        tension.append(float(-inter.phys.normalForce.dot(n12)))
    return np.array(s), np.array(tension)


def interface_slip(system: BoltSystem, index: int) -> dict:
    """Per interface contact of bolt ``index``: distance from the inner end (m) and slip
    of the bolt over the rock along the bolt since installation (m, positive: the bolt
    moved outwards relative to the rock)."""
    from yade import O
    bolt = system.bolts[index]
    c = system.pim.contacts()
    mine = np.asarray(c["bolt"]) == index
    u = np.array(bolt.end_m) - np.array(bolt.start_m)
    u = u / np.linalg.norm(u)
    xy0 = system.ball_xy0[index]
    now = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in bolt.ball_ids])
    ball_s0 = (xy0 - np.array(bolt.start_m)) @ u
    ball_u = (now - xy0) @ u
    s_out, slip = [], []
    for rid in np.asarray(c["rock_id"])[mine]:
        p0 = np.array(system.rock_xy0.get(int(rid), (np.nan, np.nan)))
        if not np.all(np.isfinite(p0)):
            continue
        p = O.bodies[int(rid)].state.pos
        s0 = float((p0 - np.array(bolt.start_m)) @ u)
        rock_u = float((np.array([p[0], p[1]]) - p0) @ u)
        s_out.append(s0)
        slip.append(float(np.interp(s0, ball_s0, ball_u)) - rock_u)
    return {"s_m": np.array(s_out), "slip_m": np.array(slip)}
