"""Pull-out by the paper's mechanism (issue 13 item 2): Table 1's interface as it is, the
resistance from normal stress that the interface's dilation builds against the rock.

Method. The pull-out scene of studies/lab/pullout.py (800 x 500 mm block of the calibrated
concrete, 10 mm bolt embedded 200 mm, pulled at its head at 0.5 m/s) with Table 1's
interface unchanged (mu 0.83, c = 0, k_n 9.34e9, k_s 7e8 N/m^3) and the bolt included
(``PullOutTest(included=True)``: the rock across the bolt is cut, so the rock presses on
the interface; bolts/inclusion.py). A slipping contact dilates by the angle psi over the
slip limit s_d and closes again over the next s_d, as a rib ridden over
(``InterfaceParameters.dilation_slip_limit_m``, engines/include/pim/contact_law.hpp):
without the end the load only rises (results/pullout/table1_mechanisms). psi and s_d are
the two values Table 1 leaves free (``lab.cases.table1_dilation_pullout``). They are
fitted by the automated back analysis (yade_scripts/lab/back_analysis.py) to the lab's
138 kN at 4 mm, on the mean of packing seeds 1-3, the three seeds of each run in parallel
processes. What was not fitted is the check: the seed spread, the curve after the peak,
the cracks, and the figure 7 trends (studies/lab/table1_pullout_trends.py).

Outputs (results/pullout/table1_fit/): fitted.json (psi, s_d, the mean and every seed
against the lab), back_analysis.csv (every run of the search), runs/run<k>_s<seed>.{json,
csv} (each run's summary and curve) and _cracks.csv (its cracked bonds at the end).

Run: yade-double -n -j1 -x studies/lab/table1_pullout_fit.py
     (internal: ... table1_pullout_fit.py one PSI_DEG SLIP_LIMIT_M SEED NAME)
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402
from yade_scripts.lab.back_analysis import fit_mean_of_seeds  # noqa: E402

OUT = REPO / "results" / "pullout" / "table1_fit"
RUNS = OUT / "runs"
SCRIPT = REPO / "studies" / "lab" / "table1_pullout_fit.py"
# Where the search starts: psi = 1 deg passed the lab's load near 4 mm without an end
# (table1_mechanisms); the peak then sits near s_d, a little below the head's 4 mm
# (the bolt's stretch and the block's give).
START = {"interface_dilation_angle_deg": 1.0, "interface_dilation_slip_limit_m": 3.0e-3}
# d log(peak, displacement) / d log(psi, s_d): the dilation's normal force, hence the peak,
# grows as tan(psi) s_d; the peak's displacement follows s_d and not psi.
JACOBIAN_GUESS = [[1.0, 1.0], [0.0, 0.8]]


def case_for(params: dict, seed: int = 1):
    case = cases.table1_dilation_pullout(params["interface_dilation_angle_deg"],
                                         params["interface_dilation_slip_limit_m"])
    return cases.with_packing_seed(case, seed)


def run_one(psi_deg: float, slip_limit_m: float, seed: int, name: str):
    """One run, stored in runs/ (called in its own process)."""
    params = {"interface_dilation_angle_deg": psi_deg,
              "interface_dilation_slip_limit_m": slip_limit_m}
    case = case_for(params, seed)
    result = cases.run(case)
    cases.save_run(RUNS, name, case, result, {"fit_parameters": params}, with_cracks=True)
    print(name, cases.measured(result), result.failure_mode, flush=True)


def run_seeds(params: dict, k: int) -> dict:
    """The fit's seeds of one run, all at once, each in its own YADE process (one Omega per
    process); their logs go to runs/<name>.log (not kept in git)."""
    jobs, measures = [], {}
    RUNS.mkdir(parents=True, exist_ok=True)
    for seed in cases.FIT_SEEDS:
        name = f"run{k}_s{seed}"
        cmd = ["yade-double", "-n", "-j1", "-x", str(SCRIPT), "one",
               repr(params["interface_dilation_angle_deg"]),
               repr(params["interface_dilation_slip_limit_m"]), str(seed), name]
        log = open(RUNS / f"{name}.log", "w")
        jobs.append(subprocess.Popen(cmd, cwd=REPO, stdout=log, stderr=subprocess.STDOUT))
    for seed, p in zip(cases.FIT_SEEDS, jobs):
        if p.wait() != 0:
            raise RuntimeError(f"run{k} seed {seed} failed: see {RUNS}/run{k}_s{seed}.log")
        data, _ = cases.read_run(RUNS, f"run{k}_s{seed}")
        s = data["summary"]
        measures[seed] = (s["peak_kN_per_m"], s["disp_at_peak_mm"])
    return measures


def fit():
    started = time.time()
    OUT.mkdir(parents=True, exist_ok=True)

    def measure_seeds(params, k):
        measures = run_seeds(params, k)
        print(f"run{k} {params} -> {measures}", flush=True)
        return measures

    found = fit_mean_of_seeds(measure_seeds, START, cases.lab_targets("pullout"),
                              JACOBIAN_GUESS, max_runs=6)
    write_csv(OUT / "back_analysis.csv", pd.DataFrame(found.log))
    write_json(OUT / "fitted.json", {
        "fitted": found.params, **found.record(),
        **provenance({"start": START, "targets": [t.__dict__ for t in found.targets],
                      "jacobian_guess": JACOBIAN_GUESS}, wall_time_s=time.time() - started)})
    print("fitted", found.params, found.outputs, found.rel_errors, flush=True)


def main(argv):
    if argv and argv[0] == "one":
        run_one(float(argv[1]), float(argv[2]), int(argv[3]), argv[4])
    elif not argv:
        fit()
    else:
        raise SystemExit(f"unknown arguments {argv!r}: none (the fit), or one ...")


if __name__ == "__main__":
    main(sys.argv[1:])
