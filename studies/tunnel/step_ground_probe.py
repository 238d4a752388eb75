"""Is it the step or the ground? (issue 10, item 2: the time step on the full scene)

Why. timestep.table runs the basic case at 0.25, 0.5 (the study's) and 0.8 of the scene's
stable step, each on a ground built at that step (the ground's cache key holds the
safety factor, ``tunnel.ground.ground_key``). At 0.25 the crown read 4.6-6.4% higher
along the release than at 0.5, from lambda 0.08 on, before any bolt is installed. A
ground built at another step is another ground: its gravity ramp is defined in time
(``ground.ramp_steps``), but its settling after the ramp is checked in steps, so the 0.25
ground settled for half the simulated time of the 0.5 one (unbalanced-force ratio 4e-4
against 9e-5; vertical stress at mid-depth 0.981 against 0.995 of rho g h). So the 0.25
row changes two things at once.

Method. The two missing corners of {ground built at 0.25, at 0.5} x {step 0.25, 0.5},
the basic case of seed 1 (support.table's bolted row, everything else as in
studies/tunnel/tunnel.py):
  * ``step0.25_ground0.5``: the 0.5 ground loaded, then excavation, bolts and release at
    0.25 of the stable step;
  * ``step0.5_ground0.25``: the 0.25 ground loaded, the rest at 0.5.
With timestep.table's two runs (step = ground = 0.25, and both 0.5) they separate the
step's effect from the ground's. The run builds the other step's ground (``tunnel.ground.
ground`` given the other case, for this process only; no tunnel code changes).

Runs before 2026-12-24 (GROUND_VERSION 1) reloaded saved grounds, which lost CPM's contact
state (``tunnel.ground``): what they measured was the reload's shock on two grounds.

Run:     yade-double -n -j1 -x studies/tunnel/step_ground_probe.py run STEP GROUND
         (STEP and GROUND: safety factors, 0.25 or 0.5)
collect: yade-double -n -j1 -x studies/tunnel/step_ground_probe.py collect
Writes results/tunnel/step_ground_probe/<name>.json (raw fields in
results/tunnel/raw/, not committed), then results/tunnel/step_ground_probe.csv (crown and
perimeter mean at lambda 0.1, 0.3, 0.6, 0.9 and 1, each run against the 0.5/0.5 case).
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.tunnel import ground as ground_stage, study  # noqa: E402
from yade_scripts.tunnel.readings import release_against  # noqa: E402

OUT = REPO / "results" / "tunnel"
CASES = OUT / "step_ground_probe"
SAFETIES = (0.25, 0.5)
LAMBDAS = (0.1, 0.3, 0.6, 0.9, 1.0)


def basic_row(safety: float) -> dict:
    """support.table's bolted row of seed 1 at this step's safety factor (-)."""
    row = next(r for r in study.read_table(REPO / "studies" / "tunnel" / "support.table")
               if r["support"] == "bolts" and int(r["seed"]) == 1)
    return dict(row, study="step_ground_probe", timestep_safety=float(safety))


def probe_name(step: float, ground: float) -> str:
    return f"step{step:g}_ground{ground:g}"


def run(step: float, ground: float):
    from yade_scripts.tunnel.run import run_case
    if step not in SAFETIES or ground not in SAFETIES or step == ground:
        raise ValueError(f"STEP and GROUND must be two different safety factors of "
                         f"{SAFETIES} (-), got {step} and {ground} (equal ones are "
                         "timestep.table's rows)")
    row = basic_row(step)
    case = study.case_from_row(row)
    other = study.case_from_row(basic_row(ground))
    built = ground_stage.ground
    ground_stage.ground = lambda _case, progress=None: built(other, progress)  # this process only
    case = dataclasses.replace(case, name=f"{probe_name(step, ground)}_{case.name}")
    result = run_case(case, Progress(case.name))
    data = study.save_result(result, dict(row, ground_safety=ground), directory=CASES)
    print(f"{case.name}: ground {data['ground'].get('key')}; {result.summary}", flush=True)


def collect():
    runs = {(s, s): study.load_result(study.case_name(basic_row(s))) for s in SAFETIES}
    for step in SAFETIES:
        for ground in SAFETIES:
            if step != ground:
                name = study.case_name(basic_row(step))
                runs[(step, ground)] = study.load_result(f"{probe_name(step, ground)}_{name}",
                                                         directory=CASES)
    ref = runs[(0.5, 0.5)]
    out = []
    for (step, ground), data in sorted(runs.items()):
        if data is None:
            continue
        rec = {"step_safety": step, "ground_safety": ground, "case": data["name"],
               "dt_s": data["summary"].get("dt_s"),
               "git_revision": str(data.get("git_revision"))[:7]}
        rec.update(release_against(data, ref, LAMBDAS))
        rec["wall_s"] = data["stages"]["total"]["wall_s"]
        out.append(rec)
    t = pd.DataFrame(out)
    write_csv(OUT / "step_ground_probe.csv", t)
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["run"] and len(args) == 3:
        run(float(args[1]), float(args[2]))
    elif args[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
