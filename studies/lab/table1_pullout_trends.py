"""The paper's figure 7 trends with the pull-out by its mechanism (issue 13 item 2): what
the fit of studies/lab/table1_pullout_fit.py did not fit.

Method. The fitted case (Table 1's interface, the bolt included, psi and s_d as fitted;
``lab.cases.mechanism_case``) at packing seed 1, one parameter changed at a time, psi and
s_d kept: interface friction 0.5 / 0.83 / 1.2; brittle interface cohesion 0 / 0.5 / 1 /
2 MPa (PFC's bonded smooth joint); lateral stress on the block's sides 0 / 1 / 2 / 4 MPa
(applied after the bolt is installed); interface shear stiffness x0.5 / x1 / x2. The rows
of studies/lab/table1_pullout_trends.table (a value 'x<f>' is f times the fitted case's;
the row 'fitted_case' reruns the fitted case itself, which should repeat the fit's seed-1
run to the last digit). Read from the boundary: the head load per metre of thickness
against the lab's 138 kN at 4 mm, the failure mode and the cracks.

Outputs (results/pullout/table1_fit/): trends/<parameter>=<value>.{json,csv} and
_cracks.csv per run, sensitivity.csv (peak against each parameter, the fitted case at its
own value marked ``base``), sensitivity.png, curves.png (the fit's seeds against the lab
point), cracks.png (the fitted case's crack map and that of the trend run with the most
cracks off the interface).

Run: yade-batch -j2 --job-threads=1 studies/lab/table1_pullout_trends.table \
         studies/lab/table1_pullout_trends.py
     or every missing row in turn, then collect:
     yade-double -n -j1 -x studies/lab/table1_pullout_trends.py [collect]
A run already stored is not repeated.
"""
import ast
import json
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402

OUT = REPO / "results" / "pullout" / "table1_fit"
RUNS, TRENDS = OUT / "runs", OUT / "trends"
TABLE = REPO / "studies" / "lab" / "table1_pullout_trends.table"
FITTED_CASE = "fitted_case"   # the trends' reference: the fitted case rerun at seed 1


def trend_rows() -> list:
    """(parameter, value) rows of the trends table."""
    lines = [ln.split() for ln in TABLE.read_text().splitlines()
             if ln.strip() and not ln.startswith("#")]
    # yade-batch evaluates each cell as Python: strings are quoted there.
    return [{k: str(ast.literal_eval(v)) for k, v in zip(lines[0], row)} for row in lines[1:]]


def run_row(parameter: str, value: str):
    """One row of the table (the fitted case, or one parameter changed); a stored run is
    not repeated."""
    base = cases.mechanism_case(seed=1)
    if parameter == FITTED_CASE:
        name, case, extra = FITTED_CASE, base, {}
    else:
        unit, (where, attr) = cases.PARAMETERS[parameter]
        v = (float(value[1:]) * getattr(base if where == "test" else getattr(base, where), attr)
             if value.startswith("x") else float(value))
        name = f"{parameter}={v:.4g}"
        case, extra = cases.with_parameter(base, parameter, v), {"parameter": parameter,
                                                                   "value": v}
    if not (TRENDS / f"{name}.json").exists():
        result = cases.run(case)
        cases.save_run(TRENDS, name, case, result, extra, with_cracks=True)
        print(name, cases.measured(result), result.failure_mode, flush=True)


def _value_of(d: dict, parameter: str) -> float:
    unit, (where, attr) = cases.PARAMETERS[parameter]
    p = d["parameters"]
    return float(p[where][attr] if where != "test" else p[attr])


def collect():
    """sensitivity.csv and the figures, from the stored runs: each parameter's runs and the
    fitted case at its own value (``base``)."""
    fit_data = json.loads((OUT / "fitted.json").read_text())
    base = json.loads((TRENDS / f"{FITTED_CASE}.json").read_text())
    fit_run, _ = cases.read_run(RUNS, f"{fit_data['best_run']}_s1")
    rows = []
    for path in sorted(TRENDS.glob("*.json")):
        d = json.loads(path.read_text())
        if "parameter" in d:
            rows.append({"parameter": d["parameter"], "value": d["value"], **_row(d),
                         "base": False})
    for parameter in dict.fromkeys(r["parameter"] for r in rows):
        rows.append({"parameter": parameter, "value": _value_of(base, parameter), **_row(base),
                     "base": True})
    table = pd.DataFrame(rows).sort_values(["parameter", "value"], kind="stable")
    write_csv(OUT / "sensitivity.csv", table)
    print(table.to_string(index=False))
    print("fitted case rerun at seed 1 against the fit's own run: peak",
          base["summary"]["peak_kN_per_m"], fit_run["summary"]["peak_kN_per_m"], flush=True)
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
    from yade_scripts.lab import report as lab_report
    ncol = 2
    nrow = -(-len(params) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(9.5, 3.4 * nrow), squeeze=False)
    for ax, name in zip(axes.flat, params):
        t = table[table.parameter == name]
        label, factor = lab_report.parameter_axis(name)
        ax.plot(t.value * factor, t.peak_kN_per_m, "o-", label="model (seed 1)")
        b = t[t.base]
        ax.plot(b.value * factor, b.peak_kN_per_m, "rs", label="fitted case")
        ax.axhline(peak, color="k", ls=":", lw=1, label=f"lab peak {peak:g} kN (per m)")
        change = t.peak_kN_per_m.max() / t.peak_kN_per_m.min() - 1
        ax.set(xlabel=label, ylabel="peak (kN per m of thickness)",
               title=f"peak {t.peak_kN_per_m.min():.0f}-{t.peak_kN_per_m.max():.0f} kN/m "
                     f"(+{100 * change:.0f}%)")
        ax.title.set_fontsize(9)
        ax.legend(fontsize=7)
    for ax in axes.flat[len(params):]:
        ax.set_visible(False)
    fig.suptitle("pull-out by dilation and inclusion: the peak against one parameter, the "
                 "others as fitted\n(the lab's 3D force is read per m of thickness, the "
                 "paper's PFC2D convention)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, OUT / "sensitivity.png")
    plt.close(fig)
    _crack_maps(table, plt)


def _crack_maps(table: pd.DataFrame, plt):
    """The fitted case's cracks and those of the trend run with the most cracks off the
    interface, on the block with its bearing plate."""
    from yade_scripts.lab import report as lab_report
    worst = table[~table.base].sort_values(["off_interface_cracks", "cracks"]).iloc[-1]
    worst_name = f"{worst.parameter}={worst.value:.4g}"
    case = cases.mechanism_case()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, name in zip(axes, (FITTED_CASE, worst_name)):
        cracks = cases.read_cracks(TRENDS / f"{name}_cracks.csv")
        d = json.loads((TRENDS / f"{name}.json").read_text())["summary"]
        what = ("the fitted case" if name == FITTED_CASE
                else lab_report.parameter_value_text(worst.parameter, worst.value))
        lab_report.plot_pullout_crack_map(
            ax, case, cracks,
            title=f"{what}: failure {d['failure_mode']}\n{len(cracks['kind'])} cracked bonds, "
                  f"{d['off_interface_cracks']} off the interface")
        ax.title.set_fontsize(10)
    fig.tight_layout()
    save_figure(fig, OUT / "cracks.png")
    plt.close(fig)


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(parameter=FITTED_CASE, value="", noTableOk=False)
        from yade.params import table as p  # where readParamsFromTable puts the row
        run_row(p.parameter, str(p.value))
        return
    if not argv or argv[0] != "collect":
        for row in trend_rows():
            run_row(row["parameter"], row["value"])
    collect()


if __name__ == "__main__":
    main(sys.argv[1:])
