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
the two values Table 1 leaves free. They are fitted by the automated back analysis
(yade_scripts/lab/back_analysis.py) to the lab's 138 kN at 4 mm, on the mean of packing
seeds 1-3 (the three seeds of each run in parallel processes).

What is not fitted is the check: the seed spread, the curve's shape after the peak, and the
paper's figure 7 trends with psi and s_d kept, one parameter changed at a time (friction
0.5 / 0.83 / 1.2; brittle cohesion 0 / 0.5 / 1 / 2 MPa; lateral stress 0 / 1 / 2 / 4 MPa;
k_s x0.5 / x1 / x2), on seed 1, the rows of studies/lab/table1_pullout_trends.table.

Outputs (results/pullout/table1_fit/): fitted.json (psi, s_d, the mean and every seed
against the lab), back_analysis.csv (every run of the search), runs/ (each run's curve and
summary), trends/ (the trend runs), sensitivity.csv and sensitivity.png (peak against each
parameter), curves.png (the fitted case's seeds against the lab point).

Run: yade-double -n -j1 -x studies/lab/table1_pullout_fit.py fit
     yade-batch -j2 --job-threads=1 studies/lab/table1_pullout_trends.table \
         studies/lab/table1_pullout_fit.py          (or: ... table1_pullout_fit.py trends)
     yade-double -n -j1 -x studies/lab/table1_pullout_fit.py collect
     (internal: ... table1_pullout_fit.py one PSI_DEG SLIP_LIMIT_M SEED NAME)
"""
import ast
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402
from yade_scripts.lab.back_analysis import Target, broyden_fit  # noqa: E402

OUT = REPO / "results" / "pullout" / "table1_fit"
RUNS, TRENDS = OUT / "runs", OUT / "trends"
TABLE = REPO / "studies" / "lab" / "table1_pullout_trends.table"
SCRIPT = REPO / "studies" / "lab" / "table1_pullout_fit.py"
ACCEPT = {"peak_kN": 0.10, "disp_at_peak_mm": 0.25}  # the bounds
AIM = 0.5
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
    """One run, stored as runs/<name>.json and .csv (called in its own process)."""
    params = {"interface_dilation_angle_deg": psi_deg,
              "interface_dilation_slip_limit_m": slip_limit_m}
    case = case_for(params, seed)
    result = cases.run(case)
    cases.save_run(RUNS, name, case, result, {"fit_parameters": params})
    print(name, cases.measured(result), result.failure_mode, flush=True)


def run_seeds(params: dict, k: int) -> dict:
    """The fit's seeds of one run, all at once, each in its own YADE process (one
    Omega per process); their logs go to runs/<name>.log (not kept in git)."""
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
    peak_kN, disp_mm = cases.lab_targets("pullout")
    targets = (Target("peak_kN", peak_kN, AIM * ACCEPT["peak_kN"]),
               Target("disp_at_peak_mm", disp_mm, AIM * ACCEPT["disp_at_peak_mm"]))
    log, by_seed = [], []

    def run(params):
        measures = run_seeds(params, len(log))
        print(f"run{len(log)} {params} -> {measures}", flush=True)
        by_seed.append(measures)
        spread = cases.seed_spread(list(measures.values()))
        return spread["peak_kN_per_m_mean"], spread["disp_at_peak_mm_mean"]

    params, outputs, converged = broyden_fit(run, START, targets, JACOBIAN_GUESS,
                                             max_runs=6, log=log)
    for row, measures in zip(log, by_seed):
        for seed, (p, d) in measures.items():
            row[f"peak_kN_per_m_s{seed}"], row[f"disp_at_peak_mm_s{seed}"] = p, d
    k_best, fitted_run = next((r["run"], m) for r, m in zip(log, by_seed)
                              if all(r[n] == v for n, v in params.items()))
    errors = {"peak_kN": outputs[0] / peak_kN - 1, "disp_at_peak_mm": outputs[1] / disp_mm - 1}
    write_csv(OUT / "back_analysis.csv", pd.DataFrame(log))
    write_json(OUT / "fitted.json", {
        "fitted": params, "best_run": f"run{k_best}",
        "achieved": {"peak_kN_per_m": outputs[0], "disp_at_peak_mm": outputs[1]},
        "achieved_by_seed": {str(s): {"peak_kN_per_m": p, "disp_at_peak_mm": d}
                             for s, (p, d) in fitted_run.items()},
        "seed_spread": cases.seed_spread(list(fitted_run.values())),
        "targets": {"peak_kN_per_m": peak_kN, "disp_at_peak_mm": disp_mm},
        "rel_errors": errors, "accepted_within": ACCEPT,
        "accepted": all(abs(errors[k]) <= ACCEPT[k] for k in ACCEPT),
        "converged_within_aim": converged, "runs": len(log),
        **provenance({"start": START, "targets": [t.__dict__ for t in targets],
                      "jacobian_guess": JACOBIAN_GUESS}, wall_time_s=time.time() - started)})
    print("fitted", params, outputs, errors, flush=True)


def fitted() -> dict:
    path = OUT / "fitted.json"
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run table1_pullout_fit.py fit first")
    return json.loads(path.read_text())["fitted"]


def trend_rows() -> list:
    """(parameter, value) rows of the trends table; 'x<f>' is f times the fitted case's."""
    lines = [ln.split() for ln in TABLE.read_text().splitlines()
             if ln.strip() and not ln.startswith("#")]
    return [{k: str(ast.literal_eval(v)) for k, v in zip(lines[0], row)} for row in lines[1:]]


def run_trend(parameter: str, value: str):
    base = case_for(fitted())
    if value.startswith("x"):
        unit, (where, attr) = cases.PARAMETERS[parameter]
        v = float(value[1:]) * getattr(getattr(base, where) if where != "test" else base, attr)
    else:
        v = float(value)
    case = cases.with_parameter(base, parameter, v)
    name = f"{parameter}={v:.4g}"
    if (TRENDS / f"{name}.json").exists():
        return
    result = cases.run(case)
    cases.save_run(TRENDS, name, case, result, {"parameter": parameter, "value": v})
    print(name, cases.measured(result), result.failure_mode, flush=True)


def collect():
    """sensitivity.csv and the figures, from the stored runs."""
    fit_data = json.loads((OUT / "fitted.json").read_text())
    base_name = f"{fit_data['best_run']}_s1"
    base, _ = cases.read_run(RUNS, base_name)
    rows = []
    for path in sorted(TRENDS.glob("*.json")):
        d = json.loads(path.read_text())
        rows.append({"parameter": d["parameter"], "value": d["value"], **_row(d)})
    for parameter, (unit, (where, attr)) in cases.PARAMETERS.items():
        if any(r["parameter"] == parameter for r in rows):  # the fitted case on each panel
            value = base["parameters"][where][attr] if where != "test" else \
                base["parameters"][attr]
            rows.append({"parameter": parameter, "value": value, **_row(base), "base": True})
    table = pd.DataFrame(rows).sort_values(["parameter", "value"])
    table["base"] = table.get("base", False).fillna(False).astype(bool)
    write_csv(OUT / "sensitivity.csv", table)
    print(table.to_string(index=False))
    _figures(fit_data, table)


def _row(d: dict) -> dict:
    s = d["summary"]
    return {"peak_kN_per_m": s["peak_kN_per_m"], "disp_at_peak_mm": s["disp_at_peak_mm"],
            "failure_mode": s["failure_mode"], "cracks": s["cracks"],
            "off_interface_cracks": s.get("off_interface_cracks"), "steps": s["steps"],
            "wall_s": round(s["wall_s"], 1), "revision": d["git_revision"][:12]}


def _figures(fit_data: dict, table: pd.DataFrame):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    peak, disp = cases.lab_targets("pullout")
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for seed in cases.FIT_SEEDS:
        _, (x, y) = cases.read_run(RUNS, f"{fit_data['best_run']}_s{seed}")
        ax.plot(x, y, label=f"seed {seed}")
    ax.plot([disp], [peak], "k*", ms=12,
            label="lab (3D force, compared per m of thickness, PFC2D convention)")
    f = fit_data["fitted"]
    ax.set(xlabel="head displacement (mm)", ylabel="load (kN per m of thickness)",
           title=f"pull-out, Table 1 interface, psi {f['interface_dilation_angle_deg']:.3g} deg "
                 f"over s_d {f['interface_dilation_slip_limit_m'] * 1e3:.3g} mm")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, OUT / "curves.png")
    plt.close(fig)
    params = list(dict.fromkeys(table.parameter))
    fig, axes = plt.subplots(1, len(params), figsize=(3.2 * len(params), 3.2), squeeze=False)
    for ax, name in zip(axes[0], params):
        t = table[table.parameter == name]
        ax.plot(t.value, t.peak_kN_per_m, "o-")
        b = t[t.base]
        ax.plot(b.value, b.peak_kN_per_m, "rs", label="fitted case")
        ax.axhline(peak, color="k", ls=":", lw=1, label="lab")
        ax.set(xlabel=f"{name} ({cases.PARAMETERS[name][0]})", ylabel="peak (kN per m)")
        ax.legend(fontsize=6)
    fig.suptitle("pull-out by dilation and inclusion, one parameter changed (seed 1)")
    fig.tight_layout()
    save_figure(fig, OUT / "sensitivity.png")
    plt.close(fig)


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(parameter="confining_stress_Pa", value="0",
                                  noTableOk=False)
        from yade.params import table as p
        run_trend(p.parameter, str(p.value))
        return
    command = argv[0] if argv else "collect"
    if command == "one":
        run_one(float(argv[1]), float(argv[2]), int(argv[3]), argv[4])
    elif command == "fit":
        fit()
    elif command == "trends":
        for row in trend_rows():
            run_trend(row["parameter"], row["value"])
        collect()
    elif command == "collect":
        collect()
    else:
        raise SystemExit(f"unknown command {command!r}: fit, trends, collect or one")


if __name__ == "__main__":
    main(sys.argv[1:])
