"""Is the unsupported tunnel at rest when its final equilibrium criterion says so?

Why. The final equilibrium of a case (yade_scripts/tunnel/run.py) is the rock's mean
unbalanced-force ratio below 1e-3, and for a bolted case also the bolt balls'. The
unsupported basic case met it after 1,000 steps; the bolted basic case never met its bolt
check and cycled the full 60,000 steps, over which its wall came apart (28 of 33 perimeter
particles fell, cracked radius 44 m against 23 m). So the two were measured after different
cycling, and the comparison says nothing about the bolts unless the unsupported wall is at
rest after 1,000 steps.

Method. The unsupported basic case (86 m, seed 1, the study's every other setting) run with
its final stage cycled for the same 60,000 steps as the bolted case (the criterion's
min_steps raised to 60,000; nothing else changed). While it cycles, every 2,500 steps, the
scene's kinetic energy and the largest particle speed are recorded: a wall at rest has
both near zero, a progressive failure keeps them up.

Run:  yade-double -n -j1 -x studies/tunnel/equal_cycling.py      (about 70,000 steps)
Writes results/tunnel/cases/none_ob86_lam0.3_cyc60000_s1.json (the case, as every case)
and results/tunnel/equal_cycling.json (the kinetic-energy history and provenance).
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.atomic_write import write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import study  # noqa: E402
from yade_scripts.tunnel.parameters import StageControl  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

FINAL_STEPS = 60_000
"""The bolted basic case's final cycling (its max_steps, reached unconverged)."""
RECORD_EVERY_STEPS = 2_500
FINAL_STAGE = "stage 3 final equilibrium"


class RecordingProgress(Progress):
    """Progress that also records the kinetic energy (J) and the largest speed (m/s) of
    the scene every RECORD_EVERY_STEPS of the final stage."""

    def __init__(self, label):
        super().__init__(label)
        self.history = []

    def update(self, stage, done, total, note=""):
        if stage == FINAL_STAGE and (not self.history or
                                     done - self.history[-1]["steps"] >= RECORD_EVERY_STEPS):
            import numpy as np
            from yade import O, utils
            speeds = np.array([b.state.vel.norm() for b in O.bodies if b is not None])
            self.history.append({"steps": int(done), "kinetic_energy_J": utils.kineticEnergy(),
                                 "max_speed_m_per_s": float(speeds.max()),
                                 "speeds_over_1mm_per_s": int(np.sum(speeds > 1e-3))})
        return super().update(stage, done, total, note)


def main():
    started = time.time()
    row = dict(study.read_table(REPO / "studies" / "tunnel" / "support.table")[1])
    assert row["support"] == "none" and row["seed"] == 1, row
    base = StageControl()
    control = dataclasses.replace(base, final_equilibrium=dataclasses.replace(
        base.final_equilibrium, min_steps=FINAL_STEPS, max_steps=FINAL_STEPS))
    case = study.case_from_row(row, control=control)
    case = case.replace(name=case.name.replace("_s1", f"_cyc{FINAL_STEPS}_s1"))
    progress = RecordingProgress(case.name)
    result = run_case(case, progress)
    study.save_result(result, dict(row, final_steps=FINAL_STEPS))
    write_json(study.OUT / "equal_cycling.json", {
        "case": case.name, "history": progress.history,
        **provenance({"final_steps": FINAL_STEPS, "row": row}, seed=1,
                     wall_time_s=time.time() - started)})
    print(case.name, result.summary, flush=True)


if __name__ == "__main__":
    main()
