"""Bonded rock (or concrete) in a YADE scene, from a packing and CPM parameters.

Bonding procedure
  1. ``add_bonded_rock`` adds one CpmMat sphere per disk of the packing, centre at z = 0,
     planar (``conventions.PLANAR_BLOCKED_DOFS``), in ``scene.ROCK_GROUP``.
  2. The scene's engines are ``scene.planar_engines(interaction_radius_factor=
     bonding_radius_factor(packing))``: the first step then detects every pair whose gap
     is at most ``spec.bond_gap_ratio`` times the sum of radii, the same neighbourhood
     the packing generator used to remove floaters, so every particle gets >= 2 bonds.
  3. ``bond()`` runs that one step, while ``O.iter`` is below the Ip2's
     ``cohesiveThresholdIter`` (CPM makes contacts cohesive only then), and calls
     ``scene.reset_detection_radius()`` so later contacts form at touching distance,
     frictional and unbonded. ``bond_and_set_timestep`` runs it and then sets the scene's
     time step: the sequence every scene uses.
CPM takes each bond's reference distance at this step, so the bonded block is at rest.
"""
from __future__ import annotations

from ..common import conventions

from ..common import scene


def bonding_radius_factor(packing) -> float:
    """Interaction radius factor of the bonding step (-): 1 + the packing's bonding gap."""
    return 1.0 + packing.spec.bond_gap_ratio


def add_bonded_rock(packing, material, *, offset_m=(0.0, 0.0), color=(0.7, 0.6, 0.5)):
    """Add the packing's particles as CPM spheres; returns their body ids.

    packing: ``specimen.Packing``; centres in m, shifted by offset_m (m, 2D).
    material: ``materials.CpmParams`` (or a ``CalibratedMaterial``, whose cpm is used).
    Bonds form at the next step if the engines were built with bonding_radius_factor;
    call ``bond()`` for it.
    """
    from yade import O, utils
    cpm = getattr(material, "cpm", material)
    mat_id = O.materials.append(cpm.cpm_mat(label=""))
    ox, oy = float(offset_m[0]), float(offset_m[1])
    bodies = []
    for (x, y), r in zip(packing.centres_m, packing.radii_m):
        b = utils.sphere((float(x) + ox, float(y) + oy, 0.0), float(r), material=mat_id,
                         color=color)
        b.state.blockedDOFs = conventions.PLANAR_BLOCKED_DOFS
        b.groupMask = scene.ROCK_GROUP
        bodies.append(b)
    return O.bodies.append(bodies)


def bond_and_set_timestep(interface=None, safety: float = 0.5) -> dict:
    """The one sequence every scene uses once its bodies and engines are in place: the
    bonding step (at a negligible time step: nothing moves, CPM takes each bond's
    reference distance), then O.dt = safety times the scene's stable limit, interface
    springs included (``common.guards``), checked. Returns {'bonds', 'dt_s'}."""
    from yade import O
    from ..common.guards import check_timestep, stable_timestep_s
    O.dt = 1e-12
    bonds = bond()
    O.dt = stable_timestep_s(interface, safety)
    check_timestep(O.dt, interface)
    return {"bonds": bonds, "dt_s": O.dt}


def bond() -> int:
    """Run the bonding step and restore touching-distance detection; returns bond count.

    The engines must come from ``scene.planar_engines(interaction_radius_factor=
    bonding_radius_factor(packing))``.
    """
    from yade import O, wrapper as w
    threshold = min((f.cohesiveThresholdIter for e in O.engines
                     if isinstance(e, w.InteractionLoop) for f in e.physDispatcher.functors
                     if isinstance(f, w.Ip2_CpmMat_CpmMat_CpmPhys)), default=None)
    if threshold is None:
        raise ValueError("bond(): O.engines has no Ip2_CpmMat_CpmMat_CpmPhys; "
                         "build them with scene.planar_engines")
    if O.iter >= threshold:
        raise ValueError(f"bond() must run before iteration {threshold} (CPM's "
                         f"cohesiveThresholdIter), O.iter is {O.iter}")
    O.step()
    scene.reset_detection_radius()
    return sum(1 for i in O.interactions if i.isReal and isinstance(i.phys, w.CpmPhys)
               and i.phys.isCohesive)
