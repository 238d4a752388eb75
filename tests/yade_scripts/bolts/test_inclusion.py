"""An included bolt carries the lateral stress through its interface; a laid-over one lets
it pass around, through the rock bonds across it."""
import numpy as np

from yade_scripts.bolts.bolted_block import BoltedBlock, build_bolted_block
from yade_scripts.bolts.inclusion import include
from yade_scripts.bolts.interface import InterfaceParameters


def interface_normal_stress(included: bool):
    from yade import O
    spec = BoltedBlock(width_m=6.0, height_m=6.0, mean_diameter_m=0.4, seed=2,
                       bolts=(((3.0, 0.5), (3.0, 5.5)),),
                       interface=InterfaceParameters(2e9, 9e8, 0.5, 0.0))
    pim, (bolt,), rock = build_bolted_block(spec)
    inclusion = include(bolt) if included else None
    for i in bolt.ball_ids:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    sigma, t, d = 1e6, pim.slab_thickness_m, spec.mean_diameter_m
    sides = []
    for i in rock:
        p, r = O.bodies[i].state.pos, O.bodies[i].shape.radius
        if p[0] - r < 0.5 * d:
            sides.append((i, 1.0, 2 * r))
        elif p[0] + r > spec.width_m - 0.5 * d:
            sides.append((i, -1.0, 2 * r))
        if p[1] - r < 0.5 * d:
            O.bodies[i].state.blockedDOFs = "xyzXYZ"
    for k in range(1, 21):
        for i, sign, length in sides:
            O.forces.setPermF(i, (sign * k / 20 * sigma * length * t, 0, 0))
        O.run(200, True)
    # The half-blocks ring slowly on their interface springs: the interface's normal
    # stress, over both faces of the embedded length, averaged over 10,000 steps.
    samples = []
    for _ in range(10):
        O.run(1000, True)
        samples.append(np.sum(pim.contacts()["normal_force_N"]) / (2 * 5.0 * t))
    stress = float(np.mean(samples))
    cancelled = inclusion.cancelled_last_step if inclusion else 0
    O.reset()
    return stress / sigma, cancelled


def test_included_bolt_carries_the_lateral_stress(fresh_scene):
    laid, _ = interface_normal_stress(False)
    included, cancelled = interface_normal_stress(True)
    assert cancelled > 5          # the rock across the bolt still touches: it is cut
    # Included, the interface carries a large share of the applied lateral stress (the
    # half-blocks still swing on their interface springs: 0.6-1.2 over 6,000-12,000 steps in
    # a scouting run); laid over, the rock carries most of it around the bolt.
    assert included > 0.4
    assert laid < 0.5 * included
