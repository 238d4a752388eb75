"""Stage 3: the bolt system, laid radially from the tunnel wall into the rock at a stated
release, coupled to the rock by the PIM engine.

  * Each bolt starts where the ray from the tunnel centre at its angle first meets rock
    (the wall as it stands at installation) plus the pattern's start offset, and runs
    radially for its length; its balls are laid over the rock (``bolts.body``), no rock
    particle is moved.
  * Body and interface are the pattern's, scaled to the row of bolts a 2D bolt stands
    for (``BoltPattern.row_factor``).
  * The bolt body (``BoltPattern.model``; why the default: ``parameters.BOLT_MODELS``).
    Table 2's bolt (8e13 N/m^3 bond stiffness on 0.3 m balls) would need a time step
    about 5,000 times below the rock's.
      - rigid (default): the balls of each bolt are one YADE clump, so no bolt stiffness
        limits the step. Only the interface springs that hold the clump to the rock do:
        its mass is the lightest they allow at the rock's step, m = K (dt / safety)^2
        with K the stiffest interface load its balls can get (the package's rule
        dt = safety sqrt(m / k), read for the clump; ``check_rigid_timestep``), times
        the pattern's bolt_density_factor (below 1 the clump sets a smaller step). The
        PIM acts on the balls; YADE sums their forces onto the clump. The balls' own
        degrees of freedom are blocked: a clump member is moved by its clump, and has no
        spring of its own to limit the step. The axial force along the bar is statically
        determinate: the interface's axial loads summed from the wall end.
      - bonded: the chain of bonded balls; its contact stiffness is capped
        (``BoltPattern.axial_stiffness_cap_N_per_m``, why: ``parameters``), and the balls'
        density is scaled (``bolt_density_scale``) by the smallest factor that lets the
        capped bolt run at the rock's P-wave step. The axial force is the bonds'.
  * The bolts are weightless: a permanent force cancels the (scaled) weight (a steel bar
    weighs a few kg per metre, nothing against the rock's loads; scaled, it would hang on
    the crown).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bolts.body import Bolt, bolt_bond_states
from ..bolts.pim_engine import PimInterface, install_bolt
from ..common.conventions import PLANAR_BLOCKED_DOFS
from ..common.guards import check_timestep, pwave_timestep_s, stable_timestep_s
from .parameters import BoltPattern, TunnelCase, bolt_fits


@dataclass
class BoltSystem:
    """The installed bolts: the PIM interface, the bolts in angle order, their angles
    (deg), the mass scaling used (bonded model; 1 for rigid bolts), and positions at
    installation for the slip; rigid bolts: the clump ids, per bolt."""
    pim: PimInterface
    bolts: list
    angles_deg: list
    density_scale: float
    lambda_install: float
    ball_xy0: list      # per bolt, (n, 2) at installation (m)
    rock_xy0: dict      # rock id -> (x, y) at installation (m)
    clump_ids: list | None = None

    @property
    def rigid(self) -> bool:
        return self.clump_ids is not None

    @property
    def moving_ids(self) -> np.ndarray:
        """The bodies that move the bolts (their balance is the bolts'): the clumps, or
        the bonded balls."""
        ids = self.clump_ids if self.rigid else [i for b in self.bolts for i in b.ball_ids]
        return np.array(ids, dtype=np.int64)

    def bolt_mass_kg(self, index: int) -> float:
        """The mass that moves bolt ``index`` (kg, in the slab): its clump's, or its balls'."""
        from yade import O
        ids = [self.clump_ids[index]] if self.rigid else self.bolts[index].ball_ids
        return float(sum(O.bodies[int(i)].state.mass for i in ids))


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
    rigid = pattern.model == "rigid"
    scale = 1.0 if rigid else bolt_density_scale(pattern, t, pwave_timestep_s())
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
    clump_ids = _make_rigid(pim, bolts, rock_ids, case.control.timestep_safety,
                            pattern.bolt_density_factor) if rigid else None
    if not rigid:
        O.dt = stable_timestep_s(pim, case.control.timestep_safety)
    check_timestep(O.dt, pim)
    if rigid:
        check_rigid_timestep(O.dt, pim, bolts, clump_ids, rock_ids)
    # YADE's force container grows to new bodies at the start of a step; setting a force
    # on them before it aborts the process. One step, then the weight is cancelled.
    O.step()
    gravity = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity
    for i in (clump_ids if rigid else [i for b in bolts for i in b.ball_ids]):
        m = O.bodies[int(i)].state.mass
        O.forces.setPermF(int(i), (-m * gravity[0], -m * gravity[1], 0.0))
    ball_xy0 = [np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]]
                          for i in b.ball_ids]) for b in bolts]
    rock_xy0 = {int(i): (O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1])
                for i in rock_ids}
    return BoltSystem(pim, bolts, angles, scale, opening.lam, ball_xy0, rock_xy0, clump_ids)


def _node_stiffness_N_per_m(pim: PimInterface, index: int, bolt: Bolt, rock_ids) -> float:
    """The stiffest interface load one ball of bolt ``index`` can get (N/m)."""
    from yade import O
    largest_rock_radius = max(O.bodies[int(i)].shape.radius for i in rock_ids)
    return float(pim.system.max_contact_stiffness_on_node(index, bolt.ball_spacing_m,
                                                         float(largest_rock_radius)))


def _make_rigid(pim: PimInterface, bolts: list, rock_ids, safety: float,
                mass_factor: float) -> list:
    """Each bolt one clump of its balls (the chain's bonds erased, the balls' own degrees
    of freedom blocked) at its interface-limited mass (module docstring); sets O.dt to
    the scene's stable step, and smaller if mass_factor < 1. Returns the clump ids."""
    from yade import O
    clumps = []
    for bolt in bolts:
        ids = [int(i) for i in bolt.ball_ids]
        for a, b in zip(ids[:-1], ids[1:]):
            if O.interactions.has(a, b):
                O.interactions.erase(a, b)
        cid = O.bodies.clump(ids)
        O.bodies[cid].state.blockedDOFs = PLANAR_BLOCKED_DOFS
        for i in ids:
            O.bodies[i].state.blockedDOFs = "xyzXYZ"
        clumps.append(cid)
    # The rock's step with the interface's springs on it; the blocked balls do not limit it.
    dt = stable_timestep_s(pim, safety)
    for index, (bolt, cid) in enumerate(zip(bolts, clumps)):
        stiffness = len(bolt.ball_ids) * _node_stiffness_N_per_m(pim, index, bolt, rock_ids)
        st = O.bodies[cid].state
        mass = mass_factor * stiffness * (dt / safety) ** 2
        st.inertia = st.inertia * (mass / st.mass)  # the same shape, scaled
        st.mass = mass
    O.dt = dt * min(1.0, math.sqrt(mass_factor))
    return clumps


def check_rigid_timestep(dt_s: float, pim: PimInterface, bolts: list, clump_ids: list,
                         rock_ids) -> None:
    """Raise ValueError if dt_s (s) exceeds a rigid bolt's limit sqrt(M / K) (its mass
    against the stiffest interface load its balls can get)."""
    from yade import O
    for index, (bolt, cid) in enumerate(zip(bolts, clump_ids)):
        stiffness = len(bolt.ball_ids) * _node_stiffness_N_per_m(pim, index, bolt, rock_ids)
        limit = math.sqrt(O.bodies[int(cid)].state.mass / stiffness)
        if dt_s > limit:
            raise ValueError(f"time step dt_s = {dt_s:.4g} s exceeds rigid bolt {index}'s "
                             f"stability limit {limit:.4g} s (its mass against its interface "
                             f"stiffness {stiffness:.4g} N/m)")


def axial_forces(system: BoltSystem, index: int) -> tuple:
    """(distance of each section between consecutive balls from the bolt's inner end (m),
    tension there (N, positive in tension)) along bolt ``index``. Bonded: the bonds' force
    (a broken bond carries 0). Rigid: the interface's loads along the bar on the balls
    between the wall end and the section, with the opposite sign (statics of the bar's
    wall-side part; the last step's interface forces)."""
    from yade import O
    bolt = system.bolts[index]
    start = np.array(bolt.start_m)
    if system.rigid:
        xy = np.array([[O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]]
                       for i in bolt.ball_ids])
        s = np.hypot(*(0.5 * (xy[:-1] + xy[1:]) - start).T)
        u = np.array(bolt.end_m) - start
        u = u / np.linalg.norm(u)
        along = np.zeros(len(bolt.ball_ids))
        if system.pim.last_forces is not None:
            ids, forces = system.pim.last_forces[3], np.asarray(system.pim.last_forces[4])
            where = {int(i): k for k, i in enumerate(ids)}
            along = np.array([forces[where[int(i)], :2] @ u if int(i) in where else 0.0
                              for i in bolt.ball_ids])
        return s, -np.cumsum(along)[:-1]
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


def broken_bonds(system: BoltSystem, index: int) -> int:
    """Broken bonds of bolt ``index`` (a rigid bolt has none to break)."""
    if system.rigid:
        return 0
    return sum(1 for _, _, intact in bolt_bond_states(system.bolts[index]) if not intact)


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
