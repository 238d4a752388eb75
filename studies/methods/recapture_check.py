"""Why the PIM's pull-out peak falls at a finer resolution (results/methods/pareto.csv: at
d/1.5 the PIM gives 0.82-0.88 of its peak at d, at 3.3-3.5 mm instead of c / k_s = 4 mm):
is it surplus force recapture?

Method. The PIM's fitted pull-out (data/fitted/pullout.json, method (a), brittle cohesion),
seed 1, at d and d/1.5, with surplus force recapture off and every other correction on.
Nothing is refitted; the peak at d/1.5 over the peak at d is compared with the same ratio
with recapture on (the methods study's runs pim_r1_s1 and pim_r1.5_s1, the same case).
Recapture hands a slipping contact's excess over its strength to its neighbours; with a
brittle cohesion the neighbours then reach their strength earlier, so failure can run
along the bolt, more so with more contacts.

Run: yade-double -n -j1 -x studies/methods/recapture_check.py REFINEMENT   (one run)
     yade-double -n -j1 -x studies/methods/recapture_check.py collect
Writes results/methods/recapture_check/no_recapture_r<refinement>.{json,csv}, then
results/methods/recapture_check.csv.
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases as lab_cases  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402

OUT = REPO / "results" / "methods" / "recapture_check"
METHODS_RUNS = REPO / "results" / "methods" / "pullout_runs"


def run(refinement: float):
    if not refinement >= 1.0:
        raise ValueError(f"refinement (d over the run's mean diameter, -) must be >= 1, "
                         f"got {refinement}")
    case = lab_cases.base_case("pullout")
    case = case.replace(
        corrections=dataclasses.replace(case.corrections, surplus_force_recapture=False),
        mean_diameter_m=load_material(case.material).mean_diameter_m / refinement)
    result = lab_cases.run(case)
    name = f"no_recapture_r{refinement:g}"
    print(f"[{name}] {result.summary()}", flush=True)
    lab_cases.save_run(OUT, name, case, result, extra={"recapture": False,
                                                       "refinement": refinement})


def collect():
    runs = [(OUT, p.stem, False, None) for p in sorted(OUT.glob("*.json"))]
    runs += [(METHODS_RUNS, f"pim_r{r}_s1", True, float(r)) for r in ("1", "1.5")]
    rows = []
    for directory, name, recapture, refinement in runs:
        data, _ = lab_cases.read_run(directory, name)
        s = data["summary"]
        rows.append({"recapture": recapture,
                     "refinement": refinement or data["refinement"], "run": name,
                     "particles": s["particles"], "peak_kN_per_m": s["peak_kN_per_m"],
                     "disp_at_peak_mm": s["disp_at_peak_mm"],
                     "failure_mode": s["failure_mode"], "git_revision": data["git_revision"]})
    t = pd.DataFrame(rows).sort_values(["recapture", "refinement"])
    base = t[t.refinement == 1.0].set_index("recapture").peak_kN_per_m
    t["peak_over_peak_at_d"] = t.peak_kN_per_m / t.recapture.map(base)
    write_csv(REPO / "results" / "methods" / "recapture_check.csv", t)
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["collect"]:
        collect()
    elif len(args) == 1:
        run(float(args[0]))
    else:
        raise SystemExit(__doc__)
