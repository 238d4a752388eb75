"""An included bolt: the bolt, not the rock, fills its hole.

A laid-over bolt (``body``) leaves the rock whole: rock particles on both sides of it stay
bonded to each other across it, so a lateral stress on the rock passes around the bolt
and its interface sees little of it. A grouted bar in a drilled hole is the other case:
the hole cut the rock, and lateral stress presses on the bar. ``Inclusion`` makes the
laid-over bolt that second case:
  * the rock particles within the bolt's reach (the bolt radius plus the largest rock
    diameter from its axis, between its first and last ball centres) are sorted by side;
  * every step (an engine after the InteractionLoop, before the NewtonIntegrator), every
    rock-rock interaction between the two sides, bond or contact, is cancelled: its force
    and the force's moments are taken off both bodies, so nothing passes across the bolt
    but through its interface. Erasing them does not do it (measured: YADE keeps an erased
    interaction whose bounding boxes still overlap as a potential one, and the
    InteractionLoop made all 15 crossing pairs of a test block real again within 10
    steps, collision masks that share no bit or not).
No particle is removed or moved: the "no rock removed" promise holds for the particles, not
for the bonds across the bolt, which are what a drilled hole removes. Not used by the
tunnel scene, where the bolts are laid over the rock as in the paper.
"""
from __future__ import annotations

import numpy as np

from ..common.runners import python_runner
from ..common.scene import is_rock_mask


class Inclusion:
    """The two sides of one bolt and the engine that cuts the rock across it."""

    def __init__(self, bolt, label: str = "inclusion"):
        from yade import O
        from yade import wrapper as w
        a0 = np.array([O.bodies[bolt.ball_ids[0]].state.pos[k] for k in (0, 1)])
        a1 = np.array([O.bodies[bolt.ball_ids[-1]].state.pos[k] for k in (0, 1)])
        length = float(np.linalg.norm(a1 - a0))
        t = (a1 - a0) / length
        normal = np.array([-t[1], t[0]])
        rock = [b for b in O.bodies if b is not None and isinstance(b.shape, w.Sphere)
                and is_rock_mask(b.groupMask)]
        reach = bolt.radius_m + 2.0 * max(b.shape.radius for b in rock)
        self.left, self.right = [], set()
        for b in rock:
            d = np.array([b.state.pos[0], b.state.pos[1]]) - a0
            along, lateral = float(d @ t), float(d @ normal)
            if 0.0 <= along <= length and abs(lateral) <= reach:
                (self.left.append(b.id) if lateral >= 0 else self.right.add(b.id))
        self.label = label
        self.cancelled_last_step = 0

    def engine(self):
        """The PyRunner, every step, after the InteractionLoop."""
        return python_runner(self.cut, 1, self.label)

    def cut(self):
        from yade import O
        n = 0
        for i in self.left:
            for inter in O.interactions.withBody(i):
                other = inter.id2 if inter.id1 == i else inter.id1
                if other not in self.right or not inter.isReal:
                    continue
                f = inter.phys.normalForce + inter.phys.shearForce   # on id2
                cp = inter.geom.contactPoint
                x1, x2 = O.bodies[inter.id1].state.pos, O.bodies[inter.id2].state.pos
                O.forces.addF(inter.id2, -f)
                O.forces.addF(inter.id1, f)
                O.forces.addT(inter.id2, -(cp - x2).cross(f))
                O.forces.addT(inter.id1, (cp - x1).cross(f))
                n += 1
        self.cancelled_last_step = n


def include(bolt):
    """An ``Inclusion`` of ``bolt`` (``body.Bolt``), its engine added after the
    InteractionLoop of O.engines; returns it."""
    from yade import O
    from yade import wrapper as w
    inclusion = Inclusion(bolt)
    engines = list(O.engines)
    k = next(j for j, e in enumerate(engines) if isinstance(e, w.InteractionLoop))
    O.engines = engines[:k + 1] + [inclusion.engine()] + engines[k + 1:]
    return inclusion
