"""The final state's criterion: when a released tunnel counts as settled, the same for
every case.

Why a criterion of its own: the scene-wide unbalanced-force ratio (``common.equilibrium``)
averages over 11,000 particles, most of them far from the tunnel and at rest, so it passed
1e-3 while the crown was still coming down. Cycled 60,000 steps further, the unsupported
basic case's kinetic energy grew from 14 kJ to 771 kJ within 8,000 steps of the ratio
passing, and 30 perimeter particles fell (results/tunnel/equal_cycling.json). A tunnel
engineer calls a section stable when its wall stops moving, so the final state is read at
the wall:

  settled when, checked every ``check_every_steps``, all of
    * the rock mass's unbalanced-force ratio is at most ``max_unbalanced_ratio`` (-),
    * the wall's speed is at most ``max_wall_speed_m_per_s`` (m/s): the largest change,
      over the last ``window_s`` seconds, of the wall's convergence read at
      ``PROFILE_STEP_DEG`` intervals around it (``wall``'s sector medians, grains
      detached from the wall's geometry left out, so one falling grain does not keep a
      wall "moving"),
    * with bolts, the bolts' unbalanced-force ratio is at most ``max_unbalanced_ratio``
      (-), over the bodies that move them (``bolting.BoltSystem.moving_ids``: the rigid
      bolts' clumps, or the bonded balls; a bolt still accelerating carries no static
      axial force);
  or, at the end of the budget, not settled: the state is measured there and reported as
  still moving, with its wall speed. The budget is ``max_time_s`` of simulated time, the
  same for every case, so supported and unsupported cases that do not settle are compared
  after the same time of cycling. It was 20,000 steps until 2026-12-24: the bolts lower
  the time step (1.28e-3 to 1.04e-3 s; 2.6e-4 s at interface k_n 9e9), so a budget in
  steps gave every bolted case a fifth less time to settle than its unsupported
  reference, and a k_n 9e9 case three quarters less. ``max_steps`` bounds the steps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..common.validation import require_at_least, require_positive
from . import wall

PROFILE_STEP_DEG = 15.0
"""Spacing of the angles at which the wall's convergence is read for its speed (deg)."""


@dataclass(frozen=True)
class SettlingCriterion:
    """max_unbalanced_ratio (-); max_wall_speed_m_per_s (m/s); window_s (s): the interval
    the wall speed is measured over; max_time_s (s): the budget of simulated time (25 s
    is the 20,000 steps the unsupported cases had at 1.28e-3 s, rounded down);
    check_every_steps, min_steps (steps); max_steps (steps): a bound on the budget's
    steps (it is reached first only below a time step of max_time_s / max_steps)."""
    max_unbalanced_ratio: float = 1e-3
    max_wall_speed_m_per_s: float = 5e-4
    window_s: float = 2.5
    max_time_s: float = 25.0
    check_every_steps: int = 500
    min_steps: int = 2000
    max_steps: int = 150_000

    def __post_init__(self):
        require_positive("max_unbalanced_ratio", self.max_unbalanced_ratio, "(-)")
        require_positive("max_wall_speed_m_per_s", self.max_wall_speed_m_per_s, "m/s")
        require_positive("window_s", self.window_s, "s")
        require_positive("max_time_s", self.max_time_s, "s")
        require_at_least("check_every_steps", self.check_every_steps, 1, "(steps)")
        require_at_least("min_steps", self.min_steps, 0, "(steps)")
        require_at_least("max_steps", self.max_steps, 1, "(steps)")

    def budget_steps(self, dt_s: float) -> int:
        """The budget's steps at time step dt_s (s): max_time_s, at most max_steps. (The
        1e-9 keeps a ratio such as 25 / 1e-3 = 25000.000000000004 from adding a step.)"""
        require_positive("dt_s", dt_s, "s")
        return min(self.max_steps, max(1, math.ceil(self.max_time_s / dt_s - 1e-9)))


def wall_profile_m(angle_deg, inward_m, mean_diameter_m: float) -> np.ndarray:
    """The wall's convergence (m) at 0, PROFILE_STEP_DEG, ... deg: ``wall``'s sector
    medians, detached grains left out (``wall.geometric_detached``; NaN where a sector
    holds no wall)."""
    keep = ~wall.geometric_detached(angle_deg, inward_m, mean_diameter_m)
    return np.array([wall.sector_median_m(angle_deg, inward_m, keep, c)
                     for c in np.arange(0.0, 360.0, PROFILE_STEP_DEG)])


def wall_speed_m_per_s(history, window_s: float) -> float:
    """Largest speed (m/s) of the wall profile between the last record and the latest one
    at least window_s (s) before it; history: [(time_s, profile)]. NaN while the records
    do not span a window."""
    if not history:
        return math.nan
    t_now, p_now = history[-1]
    older = [(t, p) for t, p in history[:-1] if t <= t_now - window_s]
    if not older:
        return math.nan
    t_then, p_then = older[-1]
    change = np.abs(np.asarray(p_now) - np.asarray(p_then))
    if np.all(np.isnan(change)):
        return math.nan
    return float(np.nanmax(change) / (t_now - t_then))


def run_to_settled(criterion: SettlingCriterion, opening, mean_diameter_m: float, moving,
                   bolt_ids=None, watch=None, progress=None,
                   stage: str = "stage 3 final equilibrium") -> dict:
    """Cycle until the criterion holds or the budget ends (module docstring). moving:
    callable returning the rock mass's movable ids. Returns {'steps', 'budget_steps',
    'time_s', 'ratio', 'bolt_ratio', 'wall_speed_m_per_s', 'converged', 'history':
    [(steps, ratio, wall speed)]}."""
    from yade import O
    from ..common.equilibrium import unbalanced_force_ratio
    from . import excavation
    start, t_start, profiles, history = O.iter, O.time, [], []
    budget = criterion.budget_steps(O.dt)
    while True:
        O.run(min(criterion.check_every_steps, budget - (O.iter - start)), True)
        if watch is not None:
            watch.raise_if_tripped()
        done = O.iter - start
        ratio = unbalanced_force_ratio(moving)
        u = excavation.inward_displacement_m(opening)
        profiles.append((O.time, wall_profile_m(opening.perimeter_angles_deg(), u,
                                                mean_diameter_m)))
        speed = wall_speed_m_per_s(profiles, criterion.window_s)
        bolt_ratio = unbalanced_force_ratio(bolt_ids) if bolt_ids is not None else None
        history.append((done, ratio, speed))
        if progress is not None:
            progress.update(stage, done, budget,
                            f"unbalanced ratio {ratio:.2e}, wall speed {speed * 1e3:.3g} mm/s"
                            + (f", bolts {bolt_ratio:.2e}" if bolt_ratio is not None else ""))
        ok = (done >= criterion.min_steps and ratio <= criterion.max_unbalanced_ratio
              and speed <= criterion.max_wall_speed_m_per_s
              and (bolt_ratio is None or bolt_ratio <= criterion.max_unbalanced_ratio))
        if ok or done >= budget:
            return {"steps": done, "budget_steps": budget, "time_s": O.time - t_start,
                    "ratio": ratio, "bolt_ratio": bolt_ratio,
                    "wall_speed_m_per_s": speed, "converged": bool(ok), "history": history}
