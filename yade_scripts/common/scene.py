"""Composition of a 2D YADE scene: collision groups and the engine list.

A scene is built by composing functions: a specimen adds rock bodies, ``install_bolt``
adds bolt bodies, and ``planar_engines`` returns the engine list that runs them.

Collision groups (``Body.groupMask``): two bodies are checked for contact by YADE only if
their masks share a bit. Rock and bolt bodies share none, so bolt-rock pairs never become
YADE interactions; the PIM engine alone handles them. Rock-rock pairs interact through
the bonded rock law (CPM), bolt-bolt pairs through the bolt body law (CohFrict bonds).
"""
from __future__ import annotations

ROCK_GROUP = 0b01
"""groupMask of rock (and concrete) particles."""
BOLT_GROUP = 0b10
"""groupMask of bolt balls."""
def is_rock_mask(mask: int) -> bool:
    """Whether a body of this groupMask is rock (never a bolt ball)."""
    return bool(mask) and not mask & BOLT_GROUP


def planar_engines(*, interaction_radius_factor: float = 1.0, damping: float = 0.2,
                   gravity=(0.0, 0.0, 0.0), after_interactions=(), after_newton=()):
    """The engine list of a 2D bonded scene with bolts.

    interaction_radius_factor (-): contact detection distance over the sum of radii; > 1
        only on the first step, to bond particles that are close but not touching.
    damping (-): YADE's local (non-viscous) damping of NewtonIntegrator.
    gravity (m/s^2): acceleration vector.
    after_interactions: engines run between InteractionLoop and NewtonIntegrator
        (the PIM engine goes here, so its forces join those of the contact laws).
    after_newton: engines run after the positions are updated (measurement, guards).
    """
    from yade import wrapper as w
    f = float(interaction_radius_factor)
    return [
        w.ForceResetter(),
        w.InsertionSortCollider([w.Bo1_Sphere_Aabb(aabbEnlargeFactor=f, label="aabb")],
                                label="collider"),
        w.InteractionLoop(
            # ScGeom6D serves both laws: CPM reads its ScGeom part, CohFrict its rotations.
            [w.Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=f, label="ig2")],
            [w.Ip2_CpmMat_CpmMat_CpmPhys(),
             w.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(
                                                          label="bolt_ip2")],
            [w.Law2_ScGeom_CpmPhys_Cpm(),
             w.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                          always_use_moment_law=True)],
            label="interactions"),
        *after_interactions,
        w.NewtonIntegrator(damping=damping, gravity=tuple(gravity), label="newton"),
        *after_newton,
    ]


def reset_detection_radius():
    """After the bonding step: detect new contacts at touching distance only."""
    from yade import O, wrapper as w
    for engine in O.engines:
        if isinstance(engine, w.InsertionSortCollider):
            for functor in engine.boundDispatcher.functors:
                functor.aabbEnlargeFactor = -1
        elif isinstance(engine, w.InteractionLoop):
            for functor in engine.geomDispatcher.functors:
                functor.interactionDetectionFactor = -1
