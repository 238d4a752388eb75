"""The basic tunnel case at half the time step, the rigid bolt's mass kept (issue 10, item 2).

Why. The rigid bolt's mass is the lightest its interface allows at the scene's step
(yade_scripts/tunnel/bolting.py). Its check, the bolt_mass table's factor 1/4, needs half
the step for the lighter clump, so it changes the bolt's mass and the rock's step at once.
This run changes the step alone: the case's timestep_safety halved. The rigid bolt's mass
is m = K (dt / safety)^2 with dt = safety x the scene's limit, so it does not depend on the
safety: the bolts weigh what they weigh in the basic case, and the whole scene runs at
half its step. Against the basic case it is the time-step noise; against the bolt_mass
x1/4 case (same step, a quarter of the mass) it is the bolt mass alone.

Method. The support table's basic case, seed 1 (7 rigid bolts of 8 m, 86 m, lambda_install
0.3), built and run by the tunnel study's run_case with StageControl.timestep_safety
halved; the release rate is in simulated time, so the loading is the same. Read as the
tunnel study reads a case.

Run:  yade-double -n -j1 -x studies/tunnel/timestep_probe.py run
Writes results/tunnel/timestep_probe/<case>_safety<s>.json (the tunnel study's case format,
with provenance).
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.tunnel import study  # noqa: E402
from yade_scripts.tunnel.parameters import StageControl  # noqa: E402

OUT = REPO / "results" / "tunnel" / "timestep_probe"
SAFETY_FACTOR = 0.5


def basic_row() -> dict:
    return next(r for r in study.read_table(REPO / "studies" / "tunnel" / "support.table")
                if r["support"] == "bolts" and int(r["seed"]) == 1)


def run():
    from yade_scripts.tunnel.run import run_case
    row = basic_row()
    base = StageControl()
    control = dataclasses.replace(base, timestep_safety=SAFETY_FACTOR * base.timestep_safety)
    case = study.case_from_row(row, control=control)
    case = case.replace(name=f"{case.name}_safety{control.timestep_safety:g}")
    started = time.time()
    result = run_case(case, Progress(case.name))
    OUT.mkdir(parents=True, exist_ok=True)
    study.save_result(result, dict(row, timestep_safety=control.timestep_safety),
                      directory=OUT, raw_directory=OUT / "raw")
    print(f"{case.name}: {result.summary} ({time.time() - started:.0f} s)", flush=True)


if __name__ == "__main__":
    if sys.argv[1:] == ["run"]:
        run()
    else:
        raise SystemExit(__doc__)
