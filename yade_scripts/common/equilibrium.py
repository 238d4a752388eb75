"""Static equilibrium of a scene: the measure and the bounded run to it.

Unbalanced-force ratio (stated once): the mean over the bodies that can move of the norm of
their net force, gravity included (YADE's ``utils.unbalancedForce`` leaves gravity out,
so under gravity it never falls), over the mean norm of the contact forces of the real
interactions. A scene is in equilibrium when the ratio is below a stated tolerance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .validation import require_at_least, require_positive


def unbalanced_force_ratio(movable_ids=None) -> float:
    """The module's ratio (-). movable_ids: the bodies to average over (default: every
    body whose translations are not all blocked), or a callable returning them."""
    from yade import O
    from yade import wrapper as w
    newton = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator))
    g = newton.gravity
    if callable(movable_ids):
        movable_ids = movable_ids()
    if movable_ids is None:
        movable_ids = movable([b.id for b in O.bodies if b is not None])
    total = 0.0
    for i in movable_ids:
        i = int(i)
        b = O.bodies[i]
        f = O.forces.f(i) + b.state.mass * g
        blocked = b.state.blockedDOFs
        fx = 0.0 if "x" in blocked else f[0]
        fy = 0.0 if "y" in blocked else f[1]
        total += math.hypot(fx, fy)
    contact, n = 0.0, 0
    for inter in O.interactions:
        if inter.isReal:
            p = inter.phys
            contact += (p.normalForce + p.shearForce).norm()
            n += 1
    if n == 0 or contact == 0.0:
        return math.inf
    return (total / max(len(movable_ids), 1)) / (contact / n)


@dataclass(frozen=True)
class EquilibriumCriterion:
    """max_unbalanced_ratio (-): the ratio to reach; check_every_steps (-): how often it is
    measured; min_steps, max_steps (-): bounds of the run (max_steps reached first is an
    error, ``NotInEquilibrium``)."""
    max_unbalanced_ratio: float = 1e-3
    check_every_steps: int = 500
    min_steps: int = 0
    max_steps: int = 200_000

    def __post_init__(self):
        require_positive("max_unbalanced_ratio", self.max_unbalanced_ratio, "(-)")
        require_at_least("check_every_steps", self.check_every_steps, 1, "(steps)")
        require_at_least("min_steps", self.min_steps, 0, "(steps)")
        require_at_least("max_steps", self.max_steps, 1, "(steps)")


class NotInEquilibrium(RuntimeError):
    """A run reached its step limit before the equilibrium criterion held."""


def run_to_equilibrium(criterion: EquilibriumCriterion, *, movable_ids=None, extra_check=None,
                       watch=None, progress=None, stage: str = "equilibrium",
                       raise_if_not: bool = True) -> dict:
    """Run in chunks of check_every_steps until the ratio is below the criterion (and
    extra_check(), if given, returns True), within [min_steps, max_steps]. Returns
    {'steps', 'ratio', 'history': [(steps, ratio)]}; raises NotInEquilibrium at
    max_steps unless raise_if_not is False."""
    from yade import O
    start, history, ratio = O.iter, [], math.inf
    while True:
        O.run(criterion.check_every_steps, True)
        if watch is not None:
            watch.raise_if_tripped()
        done = O.iter - start
        ratio = unbalanced_force_ratio(movable_ids)
        history.append((done, ratio))
        if progress is not None:
            progress.update(stage, done, criterion.max_steps,
                            f"unbalanced force ratio {ratio:.2e} "
                            f"(to {criterion.max_unbalanced_ratio:g})")
        ok = ratio <= criterion.max_unbalanced_ratio and done >= criterion.min_steps
        if ok and (extra_check is None or extra_check()):
            return {"steps": done, "ratio": ratio, "history": history, "converged": True}
        if done >= criterion.max_steps:
            why = (f"unbalanced force ratio {ratio:.3g} above max_unbalanced_ratio "
                   f"{criterion.max_unbalanced_ratio:g} (-)" if not ok else
                   f"the stage's own check failed ({getattr(extra_check, 'why', '')})")
            if raise_if_not:
                raise NotInEquilibrium(f"{stage}: after {done} steps (max_steps "
                                       f"{criterion.max_steps}), {why}")
            return {"steps": done, "ratio": ratio, "history": history, "converged": False}


def movable(ids) -> np.ndarray:
    """The ids of ``ids`` whose x or y translation is free."""
    from yade import O
    return np.array([i for i in ids if not ("x" in O.bodies[int(i)].state.blockedDOFs
                                            and "y" in O.bodies[int(i)].state.blockedDOFs)],
                    dtype=np.int64)
