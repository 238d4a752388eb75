"""Bolt bonds that break as PFC's parallel bonds do: on the combined normal force and
bending moment, not on the force alone.

YADE's CohFrict bonds break when the normal force exceeds the normal adhesion or the
shear force the shear adhesion: the bending moment never breaks them (``body`` module
docstring). PFC's parallel bond (Potyondy & Cundall 2004) compares, on the bond's cross
section of area A and second moment I (here the slab's: A = 2 R t, I = (2R)^3 t / 12),

    sigma = F_n / A + |M| R / I   against the normal strength sigma_c (F_n: tension +)
    tau   = |F_s| / A             against the shear strength tau_c.

``ParallelBondBreakage`` applies that rule to the bonds of the bolts it watches, every
``every_steps`` steps (a PyRunner after the contact laws), breaking a bond by clearing its
adhesions and marking it broken, exactly what CohFrict does when it breaks one itself (the
bond becomes a frictional contact; ``body.bolt_bond_states`` sees it broken). The bolt
body's own CohFrict adhesions must then be out of the way (``unbreakable_by_force``), so
that only this rule breaks the bonds.
"""
from __future__ import annotations

import dataclasses

from ..common.runners import python_runner
from ..common.validation import require_at_least, require_positive


def unbreakable_by_force(body):
    """The bolt body with CohFrict's force limits raised far beyond any load (x1e6), the
    PFC strengths kept for ``ParallelBondBreakage`` in ``strengths``: (body to lay, the
    normal and shear strength in Pa)."""
    return (dataclasses.replace(body, bond_normal_strength_Pa=1e6 * body.bond_normal_strength_Pa,
                                bond_shear_strength_Pa=1e6 * body.bond_shear_strength_Pa),
            body.bond_normal_strength_Pa, body.bond_shear_strength_Pa)


class ParallelBondBreakage:
    """Watches the bonds of ``bolts`` (``body.Bolt``); sigma_c, tau_c in Pa."""

    def __init__(self, bolts, normal_strength_Pa: float, shear_strength_Pa: float,
                 slab_thickness_m: float, every_steps: int = 1, label: str = "pb_breakage"):
        self.bolts = list(bolts)
        self.normal_strength_Pa = require_positive("normal_strength_Pa", normal_strength_Pa, "Pa")
        self.shear_strength_Pa = require_positive("shear_strength_Pa", shear_strength_Pa, "Pa")
        self.slab_thickness_m = require_positive("slab_thickness_m", slab_thickness_m, "m")
        self.every_steps = int(require_at_least("every_steps", every_steps, 1, "(steps)"))
        self.label = label
        self.broken = []   # (iter, ball a, ball b, 'bending+tension' or 'shear', sigma, tau)

    def engine(self):
        """The PyRunner to place after the InteractionLoop (after the PIM engine too)."""
        return python_runner(self.check, self.every_steps, self.label)

    def stresses(self, inter, radius_m: float) -> tuple:
        """(sigma, tau) of one bond (Pa): the module's formulas."""
        from yade import O
        t = self.slab_thickness_m
        area = 2.0 * radius_m * t
        inertia = (2.0 * radius_m) ** 3 * t / 12.0
        p1, p2 = O.bodies[inter.id1].state.pos, O.bodies[inter.id2].state.pos
        n12 = (p2 - p1) / (p2 - p1).norm()
        tension = -inter.phys.normalForce.dot(n12)   # normalForce acts on id2
        moment = inter.phys.moment_bending.norm()
        return (tension / area + moment * radius_m / inertia,
                inter.phys.shearForce.norm() / area)

    def check(self):
        from yade import O
        for bolt in self.bolts:
            for a, b in zip(bolt.ball_ids[:-1], bolt.ball_ids[1:]):
                try:
                    inter = O.interactions[a, b]
                except IndexError:
                    continue
                if inter is None or not inter.isReal or inter.phys.cohesionBroken:
                    continue
                sigma, tau = self.stresses(inter, bolt.radius_m)
                mode = ("bending+tension" if sigma >= self.normal_strength_Pa else
                        "shear" if tau >= self.shear_strength_Pa else None)
                if mode is None:
                    continue
                inter.phys.cohesionBroken = True
                inter.phys.normalAdhesion = 0.0
                inter.phys.shearAdhesion = 0.0
                self.broken.append((O.iter, a, b, mode, sigma, tau))


def cantilever_breaking_load_N(normal_strength_Pa: float, radius_m: float, slab_thickness_m: float,
                               arm_m: float) -> float:
    """Tip load (N) at which a cantilever's root bond reaches sigma_c in pure bending:
    F arm R / I = sigma_c."""
    inertia = (2.0 * radius_m) ** 3 * slab_thickness_m / 12.0
    return normal_strength_Pa * inertia / (radius_m * arm_m)
