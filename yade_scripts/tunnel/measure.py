"""What a tunnel case measures at its final state (conventions: ``parameters``).

  * perimeter: the inward displacement of every perimeter particle (those that carried
    the excavated particles' loads) against its angle; maximum, mean, crown (within
    WINDOW_DEG of 90 deg), sidewalls (of 0 and 180 deg) and invert (of 270 deg). A
    perimeter particle that is no longer bonded to the rock mass (the largest group of
    particles joined by intact bonds), alone or in a block, and has moved inwards by more
    than FALLEN_DISPLACEMENT_DIAMETERS mean diameters, fell into the opening: it is no longer the wall, and is counted
    (fallen_particles) and left out of these numbers;
  * the release curve: lambda against crown and mean inward displacement;
  * cracks formed after the excavation (``analysis.cracks``: tensile and shear), and
    the cracked-zone radius: the outermost ring, of a mean diameter's width and counted
    from the wall without a gap, in which at least CRACKED_RING_FRACTION of the bonds
    cracked;
  * every bolt: the axial force along it (N, in the slab's 2D bolt), the interface slip
    along it (m), and the net axial force the interface puts on it (N): a bolt with free
    ends is in static equilibrium only if that is near zero against its largest axial
    force;
  * the displacement field around the tunnel (for the deformation figure).
"""
from __future__ import annotations

import math

import numpy as np

from ..analysis.cracks import TENSILE_DAMAGE
from ..common.conventions import force_per_unit_thickness
from . import bolting, excavation

FALLEN_DISPLACEMENT_DIAMETERS = 0.25
"""A detached perimeter particle counts as fallen once it has moved this many mean
diameters inwards (a detached particle still in place is wedged in the wall)."""
WINDOW_DEG = 15.0
"""Half-width of the crown, sidewall and invert sectors (deg): about three perimeter
particles of the 1.9 m rock around a 20 m tunnel."""
CRACKED_RING_FRACTION = 0.10
FIELD_WINDOW_RADII = 4.0
"""The displacement field is kept within this many tunnel radii of the centre."""


def angle_window_mean(angles_deg, values, centre_deg, window_deg=WINDOW_DEG) -> float:
    d = (np.asarray(angles_deg) - centre_deg + 180.0) % 360.0 - 180.0
    sel = np.abs(d) <= window_deg
    return float(np.mean(np.asarray(values)[sel])) if sel.any() else float("nan")


def cracked_zone_radius_m(cracks: dict, bonds_xy: np.ndarray, centre, radius_m: float,
                          ring_m: float, fraction: float = CRACKED_RING_FRACTION) -> float:
    """The module's cracked-zone radius (m); the wall radius when the first ring is not
    cracked."""
    c = np.asarray(centre)
    r_bonds = np.hypot(*(bonds_xy - c).T)
    r_cracks = np.hypot(cracks["x_m"] - c[0], cracks["y_m"] - c[1]) if len(cracks["x_m"]) \
        else np.zeros(0)
    outer = radius_m
    edge = radius_m
    while True:
        n_b = np.count_nonzero((r_bonds >= edge) & (r_bonds < edge + ring_m))
        n_c = np.count_nonzero((r_cracks >= edge) & (r_cracks < edge + ring_m))
        if n_b == 0 or n_c < fraction * n_b:
            return outer
        edge += ring_m
        outer = edge


def rock_mass_mask(rock_ids) -> np.ndarray:
    """Whether each rock particle belongs to the rock mass: the largest group of particles
    joined by intact cohesive (CPM) bonds, damage below the tensile-crack threshold (CPM
    keeps a fully damaged bond as an interaction with omega near 1, carrying nothing)."""
    from yade import O
    from yade import wrapper as w
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    index = {int(i): k for k, i in enumerate(rock_ids)}
    a, b = [], []
    for inter in O.interactions:
        if inter.isReal and isinstance(inter.phys, w.CpmPhys) and inter.phys.isCohesive \
                and inter.phys.omega < TENSILE_DAMAGE:
            ka, kb = index.get(inter.id1), index.get(inter.id2)
            if ka is not None and kb is not None:
                a.append(ka)
                b.append(kb)
    n = len(rock_ids)
    _, label = connected_components(coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n)),
                                    directed=False)
    return label == np.bincount(label).argmax()


def in_rock_mass(ids, rock_ids) -> np.ndarray:
    """``rock_mass_mask`` for the bodies ``ids`` (a subset of rock_ids)."""
    mask = rock_mass_mask(rock_ids)
    index = {int(i): k for k, i in enumerate(rock_ids)}
    return np.array([mask[index[int(i)]] for i in ids], dtype=bool)


def interface_net_axial_N(system, index: int) -> float:
    """Sum over bolt ``index``'s balls of the interface's force along the bolt's chord
    (N, at the last step; positive outwards from the wall)."""
    if system.pim.last_forces is None:
        return 0.0
    node_ids, f_node = system.pim.last_forces[3], np.asarray(system.pim.last_forces[4])
    bolt = system.bolts[index]
    t = np.array(bolt.end_m, float) - np.array(bolt.start_m, float)
    t /= np.linalg.norm(t)
    mine = np.isin(node_ids, np.asarray(bolt.ball_ids))
    return float(np.sum(f_node[mine, :2] @ t))


def measure(case, ground, opening, system, cracks) -> dict:
    from yade import O
    u_all = excavation.inward_displacement_m(opening)
    a_all = opening.perimeter_angles_deg()
    fallen = (~in_rock_mass(opening.perimeter_ids, opening.rock_ids)) & \
        (u_all > FALLEN_DISPLACEMENT_DIAMETERS * ground.mean_diameter_m)
    u, a = u_all[~fallen], a_all[~fallen]
    order = np.argsort(a_all)
    perimeter = {"angle_deg": a_all[order], "inward_m": u_all[order],
                 "fallen": fallen[order]}
    crown = angle_window_mean(a, u, 90.0)
    sidewalls = np.nanmean([angle_window_mean(a, u, 0.0), angle_window_mean(a, u, 180.0)])
    invert = angle_window_mean(a, u, 270.0)
    new = cracks.cracks(since_baseline=True)
    radius_cracked = cracked_zone_radius_m(new, cracks.bond_midpoints(), opening.centre,
                                           opening.radius_m, ground.mean_diameter_m)
    bolts = []
    if system is not None:
        for k, (bolt, angle) in enumerate(zip(system.bolts, system.angles_deg)):
            s, tension = bolting.axial_forces(system, k)
            slip = bolting.interface_slip(system, k)
            bolts.append({"angle_deg": angle, "s_m": s, "tension_N": tension,
                          "interface_net_axial_N": interface_net_axial_N(system, k),
                          "slip_s_m": slip["s_m"], "slip_m": slip["slip_m"],
                          "max_tension_N": float(tension.max()) if tension.size else 0.0,
                          "broken_bonds": bolting.broken_bonds(system, k)})
    max_bolt = max((b["max_tension_N"] for b in bolts), default=0.0)
    c = np.asarray(opening.centre)
    now = np.array([[O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]]
                    for i in opening.rock_ids])
    near = np.hypot(*(opening.rock_xy0 - c).T) <= FIELD_WINDOW_RADII * opening.radius_m
    field = {"x0_m": opening.rock_xy0[near, 0], "y0_m": opening.rock_xy0[near, 1],
             "ux_m": now[near, 0] - opening.rock_xy0[near, 0],
             "uy_m": now[near, 1] - opening.rock_xy0[near, 1]}
    g = case.geometry
    pattern = case.bolts
    summary = {
        "support": "bolts" if pattern is not None else "none",
        "n_bolts": pattern.count if pattern is not None else 0,
        "length_m": pattern.length_m if pattern is not None else 0.0,
        "overburden_m": g.overburden_m,
        "mu": pattern.interface.friction_coefficient if pattern is not None else float("nan"),
        "kn": pattern.interface.normal_stiffness_N_per_m3 if pattern is not None else float("nan"),
        "ks": pattern.interface.shear_stiffness_N_per_m3 if pattern is not None else float("nan"),
        "lambda_install": pattern.lambda_install if pattern is not None else float("nan"),
        "seed": g.seed,
        # A perimeter that fell entirely leaves no wall to read: NaN, and the case is kept.
        "max_inward_m": float(np.max(u)) if u.size else float("nan"),
        "mean_inward_m": float(np.mean(u)) if u.size else float("nan"),
        "crown_inward_m": crown, "sidewall_inward_m": float(sidewalls),
        "invert_inward_m": invert,
        "max_bolt_force_N": max_bolt,
        "max_bolt_force_per_m_N": force_per_unit_thickness(max_bolt, ground.slab_thickness_m),
        "cracks": int(len(new["kind"])),
        "cracks_tensile": int(np.sum(new["kind"] == "tensile")),
        "cracks_shear": int(np.sum(new["kind"] == "shear")),
        "cracked_radius_m": radius_cracked,
        # The ring rule's evidence: cracked fraction of the bonds per ring of one mean
        # diameter from the wall (the radius above is where it first drops below
        # CRACKED_RING_FRACTION).
        "cracked_fraction_by_ring": [float(x) for x in ring_profile(
            new, cracks.bond_midpoints(), opening.centre, opening.radius_m,
            ground.mean_diameter_m, rings=15)["fraction"]],
        "particles": int(len(opening.rock_ids)),
        "perimeter_particles": int(len(opening.perimeter_ids)),
        "fallen_particles": int(fallen.sum()),
        "crown_fallen_particles": int(np.sum(fallen & (np.abs(((a_all - 90.0 + 180.0) % 360.0)
                                                              - 180.0) <= WINDOW_DEG))),
        "bolt_model": pattern.model if pattern is not None else "",
        "bolt_density_scale": system.density_scale if system is not None else float("nan"),
        "bolt_mass_kg": (float(np.mean([system.bolt_mass_kg(k)
                                        for k in range(len(system.bolts))]))
                         if system is not None else float("nan")),
        "out_of_plane_spacing_m": (pattern.out_of_plane_spacing_m if pattern is not None
                                   else float("nan")),
        "dt_s": O.dt,
    }
    release = [{"lambda": lam, "crown_inward_m": cr, "mean_inward_m": me, "iter": it}
               for lam, cr, me, it in opening.history]
    return {"summary": summary, "perimeter": perimeter, "release_curve": release,
            "bolts": bolts, "cracks": new, "field": field, "ground": ground.record}


def write_vtk(prefix, opening, system):
    """``prefix``_rock.vtk (particles: radius, displacement, mean bond damage) and
    ``prefix``_bolts.vtk (bolt polylines: axial force), legacy VTK for ParaView."""
    from yade import O
    from yade import wrapper as w
    from ..analysis.vtk import write_points, write_polylines
    ids = opening.rock_ids
    index = {int(i): k for k, i in enumerate(ids)}
    damage = np.zeros(len(ids))
    count = np.zeros(len(ids))
    for inter in O.interactions:
        if inter.isReal and isinstance(inter.phys, w.CpmPhys):
            for b in (inter.id1, inter.id2):
                k = index.get(b)
                if k is not None:
                    damage[k] += inter.phys.omega
                    count[k] += 1
    xy = np.array([[O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]] for i in ids])
    u = xy - opening.rock_xy0
    write_points(f"{prefix}_rock.vtk", xy, {
        "radius_m": np.array([O.bodies[int(i)].shape.radius for i in ids]),
        "displacement_m": np.hypot(*u.T), "ux_m": u[:, 0], "uy_m": u[:, 1],
        "damage": damage / np.maximum(count, 1)})
    if system is not None:
        lines, force = [], []
        for k, bolt in enumerate(system.bolts):
            pts = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]]
                            for i in bolt.ball_ids])
            _, t = bolting.axial_forces(system, k)
            lines.append(pts)
            # a ball's force: the mean of its bonds'
            per_ball = np.zeros(len(pts))
            per_ball[:-1] += 0.5 * t
            per_ball[1:] += 0.5 * t
            per_ball[0] *= 2.0
            per_ball[-1] *= 2.0
            force.append(per_ball)
        write_polylines(f"{prefix}_bolts.vtk", lines, {"axial_force_N": force})


def ring_profile(cracks: dict, bonds_xy, centre, radius_m, ring_m, rings: int = 30) -> dict:
    """Cracked fraction of the bonds per ring from the wall (for the crack figure)."""
    c = np.asarray(centre)
    r_b = np.hypot(*(bonds_xy - c).T)
    r_c = np.hypot(cracks["x_m"] - c[0], cracks["y_m"] - c[1]) if len(cracks["x_m"]) else \
        np.zeros(0)
    edges = radius_m + ring_m * np.arange(rings + 1)
    nb = np.histogram(r_b, edges)[0]
    nc = np.histogram(r_c, edges)[0]
    return {"r_m": 0.5 * (edges[:-1] + edges[1:]),
            "fraction": np.where(nb > 0, nc / np.maximum(nb, 1), math.nan)}
