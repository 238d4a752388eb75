"""Why the PIM's pull-out peak falls at a finer resolution (issue 12, results/methods/
pareto.csv: d/1.5 gives 0.82-0.88 of the peak at d): is it the brittle cohesion?

Method. The PIM's fitted pull-out (data/fitted/pullout.json, method (a)) run at d and d/1.5,
seed 1, once as fitted (cohesion lost where a contact slips, the pull-out's setting) and
once with the cohesion kept after slip (a perfectly plastic interface, shear strength
c A + mu F_n throughout). The values are not refitted: only the ratio of the peak at d/1.5
to the peak at d is compared. A brittle (strength-based, softening) rule has no length
scale, so its peak may follow the contact size, as a strength criterion's does in a
finite-element mesh; a plastic rule's peak is the strength times the area, which area
equalization keeps.

The brittle runs are the methods study's own (results/methods/pullout_runs/pim_r1_s1 and
pim_r1.5_s1: the same case), so only the plastic ones are run here.

Run: yade-double -n -j1 -x studies/methods/brittle_check.py plastic REFINEMENT   (one run)
     yade-double -n -j1 -x studies/methods/brittle_check.py collect
Writes results/methods/brittle_check/plastic_r<refinement>.{json,csv}, then
results/methods/brittle_check.csv.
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

OUT = REPO / "results" / "methods" / "brittle_check"
RULES = {"brittle": True, "plastic": False}
PLASTIC_STROKE_M = 0.006
"""A plastic interface holds its strength instead of dropping, so its run is stopped at
6 mm (1.5 times the lab's displacement at peak) rather than the pull-out's 10 mm (m)."""


def run(rule: str, refinement: float):
    if rule not in RULES:
        raise ValueError(f"rule must be one of {sorted(RULES)}, got {rule!r}")
    if not refinement >= 1.0:
        raise ValueError(f"refinement (d over the run's mean diameter, -) must be >= 1, "
                         f"got {refinement}")
    case = lab_cases.base_case("pullout")
    case = case.replace(
        interface=dataclasses.replace(case.interface, cohesion_breaks_on_slip=RULES[rule]),
        mean_diameter_m=load_material(case.material).mean_diameter_m / refinement,
        max_displacement_m=PLASTIC_STROKE_M if rule == "plastic" else case.max_displacement_m)
    result = lab_cases.run(case)
    name = f"{rule}_r{refinement:g}"
    print(f"[{name}] {result.summary()}", flush=True)
    lab_cases.save_run(OUT, name, case, result, extra={"rule": rule, "refinement": refinement})


def collect():
    rows = []
    runs = [(OUT, p.stem, None) for p in sorted(OUT.glob("*.json"))]
    methods_runs = REPO / "results" / "methods" / "pullout_runs"
    runs += [(methods_runs, f"pim_r{r}_s1", ("brittle", float(r))) for r in ("1", "1.5")
             if (methods_runs / f"pim_r{r}_s1.json").exists()]
    for directory, name, label in runs:
        data, _ = lab_cases.read_run(directory, name)
        s = data["summary"]
        rule, refinement = label or (data["rule"], data["refinement"])
        rows.append({"rule": rule, "refinement": refinement, "run": name,
                     "particles": s["particles"], "peak_kN_per_m": s["peak_kN_per_m"],
                     "disp_at_peak_mm": s["disp_at_peak_mm"],
                     "failure_mode": s["failure_mode"], "git_revision": data["git_revision"]})
    t = pd.DataFrame(rows).sort_values(["rule", "refinement"])
    base = t[t.refinement == 1.0].set_index("rule").peak_kN_per_m
    t["peak_over_peak_at_d"] = t.peak_kN_per_m / t.rule.map(base)
    write_csv(REPO / "results" / "methods" / "brittle_check.csv", t)
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["collect"]:
        collect()
    elif len(args) == 2:
        run(args[0], float(args[1]))
    else:
        raise SystemExit(__doc__)
