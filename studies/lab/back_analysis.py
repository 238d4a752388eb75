"""Back analysis of the laboratory tests (issue 4; the paper's method: the bolt and
interface parameters Table 1 leaves to back analysis are fitted to the lab results).

Method. For each test two micro-parameters (yade_scripts/lab_study.FITTED_PARAMETERS)
are fitted to the peak load and the displacement at peak of the lab test
(data/paper/lab_targets.csv; pull-out 138 kN at 4 mm, direct shear 40 kN at 15 mm, per
metre of thickness as the paper's PFC2D curves), by the quasi-Newton search of
yade_scripts/lab/back_analysis.py, on the full-size scene of each study, each run the mean
over packing seeds 1-3 (``lab_study.FIT_SEEDS``: one packing's fit does not hold on the
next, issue 13 item 6), whose spread the fitted file records. Acceptance: the
issue's bounds (peak within 10%, displacement within 25%; ``back_analysis.LAB_ACCEPTANCE``);
the search aims at half of them so the fitted case keeps a margin. A refit (after a change of the concrete or the
scene) starts from the stored fit, a first fit from the physics estimate.

Outputs
  data/fitted/<test>.json               fitted values (loaded by every lab study)
  results/<test>/back_analysis.csv      every run of the search
  results/<test>/back_analysis_runs/    each run's curve and summary, per seed (run<k>_s<seed>)
  results/lab/fitted_parameters.csv     fitted values beside Table 1

Run: yade-double -n -j1 -x studies/lab/back_analysis.py [pullout] [shear]
"""
import json
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.lab import cases as lab_study  # noqa: E402
from yade_scripts.lab.back_analysis import fit_mean_of_seeds  # noqa: E402
from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

# d log(peak, displacement) / d log(parameters): what the physics says before any run.
JACOBIAN_GUESS = {
    # peak ~ cohesion (both faces, all of L at once); u_peak ~ cohesion / shear stiffness
    "pullout": [[1.0, 0.0], [1.0, -1.0]],
    # peak ~ bond strength; u_peak ~ bond strength / interface normal stiffness
    "shear": [[0.0, 1.0], [-1.0, 1.0]],
}


def start_point(test: str):
    """The stored fit if there is one (a refit after a change of the scene or of the
    concrete then needs one run when the fit still holds), else the physics estimate
    (``lab_study.starting_values``); and which it is."""
    # Read directly, not by lab_study.load_fitted: the stored fit is only where the search
    # starts (recorded as the parameter "start"), and it is this search's own output, so it
    # must not be recorded as an input (every refit would make itself stale).
    path = lab_study.fitted_path(test)
    stored = json.loads(path.read_text())["fitted"] if path.exists() else {}
    if set(stored) == set(lab_study.FITTED_PARAMETERS[test]):
        return stored, str(lab_study.fitted_path(test).relative_to(REPO))
    return lab_study.starting_values(test), "lab_study.starting_values"


def fit(test: str) -> dict:
    started = time.time()

    def measure_seeds(params, k):
        """The k-th run on each of the fit's packing seeds, in turn."""
        measures = {}
        for seed in lab_study.FIT_SEEDS:
            case = lab_study.with_packing_seed(lab_study.base_case(test, fitted=params), seed)
            result = lab_study.run(case)
            print(f"[{test}] seed {seed} {params} -> {result.summary()}", flush=True)
            lab_study.save_run(REPO / "results" / test / "back_analysis_runs",
                               f"run{k}_s{seed}", case, result)
            measures[seed] = lab_study.measured(result)
        return measures

    start, started_from = start_point(test)
    found = fit_mean_of_seeds(measure_seeds, start, lab_study.lab_targets(test),
                              JACOBIAN_GUESS[test], max_runs=6)
    out = REPO / "results" / test
    write_csv(out / "back_analysis.csv", pd.DataFrame(found.log))
    write_json(lab_study.fitted_path(test), {
        "test": test, "fitted": found.params, **found.record(), "started_from": started_from,
        **provenance({"targets": [t.__dict__ for t in found.targets], "start": start},
                     wall_time_s=time.time() - started)})
    return {"test": test, "params": found.params, "accepted": found.accepted}


def fitted_table():
    """results/lab/fitted_parameters.csv: the fitted values beside Table 1."""
    rows = []
    for test in lab_study.TESTS:
        if not lab_study.fitted_path(test).exists():
            continue
        fitted = lab_study.load_fitted(test)
        table1 = lab_study.table1_case(test)
        for name, value in fitted.items():
            unit, (where, attr) = lab_study.PARAMETERS[name]
            source = {"interface": table1.interface, "body": table1.body}[where]
            rows.append({"test": test, "parameter": name, "unit": unit,
                         "table1": getattr(source, attr), "fitted": value,
                         "fitted_over_table1": value / getattr(source, attr)
                         if getattr(source, attr) else float("inf")})
    write_csv(REPO / "results" / "lab" / "fitted_parameters.csv", pd.DataFrame(rows))


def main(argv):
    tests = [a for a in argv if a in lab_study.TESTS] or list(lab_study.TESTS)
    for test in tests:
        print(fit(test), flush=True)
    fitted_table()


if __name__ == "__main__":
    main(sys.argv[1:])
