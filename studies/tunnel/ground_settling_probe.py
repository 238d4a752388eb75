"""Has the study's ground settled enough? (issue 10, item 2: stage 1's stated criterion)

Why. The step-ground probe (studies/tunnel/step_ground_probe.py) found that the ground,
not the time step, moves the crown's release: a ground that settled for half the
simulated time after its gravity ramp (built at half the step; the geostatic criterion
counts steps, ``StageControl.geostatic``: at least 5,000) read the crown 5-6% higher
along the release, with either step. Both grounds pass the criterion (unbalanced-force
ratio below 1e-3, vertical stress at mid-depth within 5% of rho g h). Whether the study's
ground is settled enough is then a question of its own: cycled longer, does the release
read the same?

Method. The study's basic case of seed 1 (support.table's bolted row, everything as
studies/tunnel/tunnel.py runs it) on its own ground cycled EXTRA_STEPS more steps at the
ground's own step before the excavation (5,000: twice its settling after the ramp).
The inward displacements are measured from the positions at the excavation, so the
extra settling itself is not counted; it changes the state the release starts from.
Compared with the study's case: the crown and the perimeter mean along the release.
The run makes the ground as every case does and cycles it inside ``tunnel.ground.ground``
for this process only (no tunnel code changes). Its first run (2026-12-24, GROUND_VERSION
1) reloaded the saved ground, which lost CPM's contact state (``tunnel.ground``): the
5,000 steps let the reload's shock die out, which is how that defect was found.

Run:     yade-double -n -j1 -x studies/tunnel/ground_settling_probe.py run EXTRA_STEPS
collect: yade-double -n -j1 -x studies/tunnel/ground_settling_probe.py collect
Writes results/tunnel/ground_settling_probe/<name>.json (raw fields in results/tunnel/raw/,
not committed), then results/tunnel/ground_settling_probe.csv.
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
CASES = OUT / "ground_settling_probe"
LAMBDAS = (0.1, 0.3, 0.6, 0.9, 1.0)
PREFIX = "settle"


def basic_row() -> dict:
    """support.table's bolted row of seed 1."""
    return next(r for r in study.read_table(REPO / "studies" / "tunnel" / "support.table")
                if r["support"] == "bolts" and int(r["seed"]) == 1)


def run(extra_steps: int):
    from yade import O
    from yade_scripts.tunnel.run import run_case
    if extra_steps <= 0:
        raise ValueError(f"EXTRA_STEPS must be a positive number of steps (-), got {extra_steps}")
    row = basic_row()
    case = study.case_from_row(row)
    loaded = ground_stage.ground

    def settled_longer(case, progress=None):
        g = loaded(case, progress)
        O.run(extra_steps, True)    # at the ground's own step
        g.record = dict(g.record, extra_settling_steps=extra_steps)
        return g
    ground_stage.ground = settled_longer   # this process only
    case = dataclasses.replace(case, name=f"{PREFIX}{extra_steps}_{case.name}")
    result = run_case(case, Progress(case.name))
    study.save_result(result, dict(row, extra_settling_steps=extra_steps), directory=CASES)
    print(f"{case.name}: {result.summary}", flush=True)


def collect():
    name = study.case_name(basic_row())
    ref = study.load_result(name)
    runs = [(0, ref)] + [(int(f.stem.split("_")[0][len(PREFIX):]),
                          study.load_result(f.stem, directory=CASES))
                         for f in sorted(CASES.glob(f"{PREFIX}*_{name}.json"))]
    out = []
    for extra, data in runs:
        rec = {"extra_settling_steps": extra, "case": data["name"],
               "git_revision": str(data.get("git_revision"))[:7]}
        rec.update(release_against(data, ref, LAMBDAS))
        w = study.case_wall(data)
        rec.update(final_settled=w["settled"], wall_max_m=w["max_wall_inward_m"],
                   wall_s=data["stages"]["total"]["wall_s"])
        out.append(rec)
    t = pd.DataFrame(out)
    write_csv(OUT / "ground_settling_probe.csv", t)
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["run"] and len(args) == 2:
        run(int(args[1]))
    elif args[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
