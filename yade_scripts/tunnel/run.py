"""One tunnel case, stage by stage (the method of studies/tunnel/tunnel.py):

  1. the ground at rest (``ground``: geostatic under gravity, or hydrostatic), built here
     (or inherited from the process this one was forked from: studies/tunnel/
     shared_ground.py);
  2. the excavation (``excavation``) and the release from lambda = 0 to lambda_install,
     then cycling to the stage criterion (also without bolts, so that a supported and an
     unsupported case follow the same path);
  3. the bolts (``bolting``), if any, installed at lambda_install; the release to
     lambda = 1; cycling to the final criterion, the state that is measured
     (``measure``).
The equilibrium criteria are checked on the rock mass (``measure.rock_mass_mask``):
particles that broke away and fell into the opening are debris, not ground. The final
state's criterion (``settling``) adds the wall's speed and, once bolts are in, the bolts'
own balance, within one budget of simulated time for every case.
The hydrostatic check records the ground reaction curve: the release stops at each of
``GRC_LAMBDAS`` and cycles to the stage criterion, and the mean inward displacement there
is a point (support pressure (1 - lambda) p0, convergence) of the curve.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..analysis.cracks import CrackRecorder
from ..common.equilibrium import movable, run_to_equilibrium
from ..common.guards import EnergyWatch, check_timestep, stable_timestep_s
from ..common.progress import Progress
from . import bolting, excavation, ground as ground_stage, measure, settling
from .parameters import TunnelCase

GRC_LAMBDAS = (0.2, 0.4, 0.6, 0.8, 0.9)
"""Releases at which the closed-form check records a point of the ground reaction curve
before the final state at lambda = 1."""
CRACK_SNAPSHOT_EVERY_RECORDS = 10


@dataclass
class TunnelResult:
    """What a case measured (``measure``), with the cost of each stage."""
    case: TunnelCase
    summary: dict
    perimeter: dict
    release_curve: list
    bolts: list
    cracks: dict
    field: dict
    ground: dict
    stages: dict = field(default_factory=dict)
    grc_points: list = field(default_factory=list)


def run_case(case: TunnelCase, progress: Progress | None = None, vtk_prefix=None) -> TunnelResult:
    from yade import O
    started = time.time()
    progress = progress or Progress(case.name)
    ctl = case.control
    stages = {}

    t0 = time.time()
    g = ground_stage.ground(case, progress)
    stages["ground"] = {"steps": g.record["steps"], "wall_s": time.time() - t0}
    O.dt = stable_timestep_s(None, ctl.timestep_safety)
    check_timestep(O.dt)
    watch = EnergyWatch(max_kinetic_energy_J=_energy_bound_J(g), period=500,
                        label="tunnel_watch")
    O.engines = O.engines + [watch.engine()]
    cracks = CrackRecorder(g.rock_ids)
    cracks.snapshot()
    cracks.mark_baseline()

    t0, iter0 = time.time(), O.iter
    opening = excavation.excavate(case, g)
    cracks.forget(opening.removed_ids)
    rock_ids = opening.rock_ids
    movable_rock = movable(rock_ids)

    def moving():
        # The rock mass: debris that fell into the opening is not ground to equilibrate.
        return movable_rock[measure.in_rock_mass(movable_rock, rock_ids)]
    records = {"n": 0}

    def on_record():
        records["n"] += 1
        if records["n"] % CRACK_SNAPSHOT_EVERY_RECORDS == 0:
            cracks.snapshot()

    grc = []
    lam_pause = case.pause_lambda()   # at the bolts' installation, or the reference's
    stops = ([x for x in GRC_LAMBDAS] if case.hydrostatic_stress_Pa is not None else []) + \
        [lam_pause]
    for lam in sorted(set(x for x in stops if x < 1.0)):
        if lam > opening.lam:
            excavation.release(opening, lam, ctl.release_time_per_unit_s,
                               ctl.record_every_steps, watch, progress,
                               f"stage 2 release to {lam:g}", on_record)
        eq = run_to_equilibrium(ctl.stage_equilibrium, movable_ids=moving, watch=watch,
                                progress=progress, stage=f"stage 2 equilibrium at {lam:g}",
                                raise_if_not=False)
        if case.hydrostatic_stress_Pa is not None:
            grc.append(_grc_point(case, opening, eq))
        if case.bolts is not None and lam == lam_pause:
            break
    stages["excavation"] = {"steps": O.iter - iter0, "wall_s": time.time() - t0}

    system = None
    t0, iter0 = time.time(), O.iter
    if case.bolts is not None:
        system = bolting.install(case, g, opening, rock_ids)
    for lam in sorted(x for x in stops if opening.lam < x < 1.0):
        excavation.release(opening, lam, ctl.release_time_per_unit_s, ctl.record_every_steps,
                           watch, progress, f"stage 3 release to {lam:g}", on_record)
        eq = run_to_equilibrium(ctl.stage_equilibrium, movable_ids=moving, watch=watch,
                                progress=progress, stage=f"stage 3 equilibrium at {lam:g}",
                                raise_if_not=False)
        if case.hydrostatic_stress_Pa is not None:
            grc.append(_grc_point(case, opening, eq))
    excavation.release(opening, 1.0, ctl.release_time_per_unit_s, ctl.record_every_steps,
                       watch, progress, "stage 3 release to 1", on_record)
    bolt_ids = system.moving_ids if system is not None else None
    final = settling.run_to_settled(ctl.final_equilibrium, opening, g.mean_diameter_m, moving,
                                    bolt_ids=bolt_ids, watch=watch, progress=progress)
    if case.hydrostatic_stress_Pa is not None:
        grc.append(_grc_point(case, opening, final))
    stages["support_and_release"] = {"steps": O.iter - iter0, "wall_s": time.time() - t0,
                                     "final_unbalanced_ratio": final["ratio"],
                                     "final_converged": final["converged"],
                                     "final_bolt_unbalanced_ratio": final["bolt_ratio"],
                                     "final_wall_speed_m_per_s": final["wall_speed_m_per_s"],
                                     "final_equilibrium_steps": final["steps"],
                                     "final_budget_steps": final["budget_steps"],
                                     "final_time_s": final["time_s"],
                                     "final_history": final["history"],
                                     "perimeter_grains_loosened": [list(x) for x in
                                                                   opening.loosened]}
    cracks.snapshot()
    O.engines = [e for e in O.engines if e.label != "tunnel_watch"]
    result = measure.measure(case, g, opening, system, cracks)
    result_stages = dict(stages, total={"steps": sum(s["steps"] for s in stages.values()
                                                     if not s.get("loaded")),
                                        "wall_s": time.time() - started,
                                        "dt_s": O.dt})
    if vtk_prefix is not None:
        measure.write_vtk(vtk_prefix, opening, system)
    return TunnelResult(case=case, stages=result_stages, grc_points=grc, **result)


def _energy_bound_J(g) -> float:
    """Kinetic energy bound (J): all the rock moving at 1 m/s, far beyond any quasi-static
    state (a released tunnel wall moves at a few mm/s)."""
    from yade import O
    return 0.5 * sum(O.bodies[int(i)].state.mass for i in g.rock_ids) * 1.0 ** 2


def _grc_point(case: TunnelCase, opening, eq) -> dict:
    crown, mean = excavation.crown_and_mean_inward_m(opening)
    u = excavation.inward_displacement_m(opening)
    return {"lambda": opening.lam, "support_pressure_Pa": (1 - opening.lam) *
            case.hydrostatic_stress_Pa, "mean_inward_m": mean, "std_inward_m": float(np.std(u)),
            "crown_inward_m": crown, "unbalanced_ratio": eq["ratio"],
            "converged": eq["converged"]}
