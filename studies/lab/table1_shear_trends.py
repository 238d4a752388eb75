"""The paper's figure 9 trends with the direct shear's bolt bonds breaking as PFC's parallel
bonds (issue 13 item 8): the shear sensitivity again, on the new breakage rule.

Method. The fitted case on the parallel-bond rule (studies/lab/table1_shear.py's
fitted_moment: bond shear strength 4.47 MPa, interface k_n x2.79, data/fitted/shear.json;
the bolt's bonds break on F_n/A + |M| R / I against the normal strength or |F_s|/A against
the shear strength), one parameter changed at a time, the rest held: the rows of
studies/lab/shear_sensitivity.table, the same parameters and values as the force rule's
sensitivity (studies/lab/lab_sensitivity.py; 'x<f>' is f times the fitted case's value):
bolt bond normal and shear strength, bolt bond normal stiffness, interface friction and
interface normal stiffness. Packing seed 1. Read from the boundary (the fixed box's
reaction per metre of thickness: peak, displacement at peak), from the bolt (which rule
broke the first bond, and where) and from the concrete (cracks). The force rule's runs
(results/shear/sensitivity.csv) are drawn beside them as the labelled comparison.

Outputs (results/shear/table1_mechanisms/): trends/<parameter>=<value>.{json,csv} per run,
sensitivity.csv (every run and the fitted case, ``base``), sensitivity.png.

Run: yade-batch -j2 --job-threads=1 studies/lab/shear_sensitivity.table \
         studies/lab/table1_shear_trends.py
     or every row in turn, then collect (a stored run is not repeated):
     yade-double -n -j1 -x studies/lab/table1_shear_trends.py [collect]
`make table1-shear-trends` runs the stale rows and collects.
"""
import json
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402
from yade_scripts.lab import report as lab_report  # noqa: E402

sys.path.insert(0, str(REPO / "studies" / "lab"))
import lab_sensitivity  # noqa: E402  (the force rule's table and its 'x<f>' values)
import table1_shear  # noqa: E402  (the fitted case on the parallel-bond rule, its records)

OUT = table1_shear.OUT
TRENDS = OUT / "trends"
BASE = "fitted_moment"
TEST = "shear"


def base_case():
    return table1_shear.shear_case(BASE)


def run_name(parameter: str, value: str) -> tuple:
    """(stored name, value in the parameter's unit) of a table row."""
    v = lab_sensitivity.resolve(base_case(), parameter, value)
    return f"{parameter}={v:.4g}", v


def run_row(parameter: str, value: str):
    name, v = run_name(parameter, value)
    if (TRENDS / f"{name}.json").exists():
        print(name, "stored; not repeated")
        return
    case = cases.with_parameter(base_case(), parameter, v)
    result = cases.run(case)
    cases.save_run(TRENDS, name, case, result,
                   {"parameter": parameter, "value": v, "table_value": value,
                    "bolt": table1_shear.bolt_record(case, result),
                    "concrete": table1_shear.crack_counts(case, result)})
    print(name, cases.measured(result), result.failure_mode, flush=True)


def _row(d: dict) -> dict:
    s, bolt = d["summary"], d["bolt"]
    first = bolt["breaks"][0] if bolt["breaks"] else {}
    return {"peak_kN_per_m": s["peak_kN_per_m"], "disp_at_peak_mm": s["disp_at_peak_mm"],
            "failure_mode": s["failure_mode"], "first_break_mode": first.get("mode", ""),
            "first_break_height_over_plane_mm": first.get("height_over_plane_mm"),
            "first_break_sigma_over_strength": first.get("sigma_over_strength"),
            "cracks": d["concrete"]["cracks"], "steps": s["steps"],
            "wall_s": round(s["wall_s"], 1), "revision": d["git_revision"][:12]}


def collect():
    base = json.loads((OUT / f"{BASE}.json").read_text())
    base_values = lab_report.base_parameter_values(base_case())
    rows = []
    for path in sorted(TRENDS.glob("*.json")):
        d = json.loads(path.read_text())
        rows.append({"parameter": d["parameter"], "value": d["value"], **_row(d), "base": False})
    for parameter in dict.fromkeys(r["parameter"] for r in rows):
        rows.append({"parameter": parameter, "value": base_values[parameter], **_row(base),
                     "base": True})
    if not rows:
        raise FileNotFoundError(f"no runs in {TRENDS}: run table1_shear_trends.py first")
    table = pd.DataFrame(rows).sort_values(["parameter", "value"], kind="stable")
    write_csv(OUT / "sensitivity.csv", table)
    print(table.to_string(index=False))
    _figure(table)


def _figure(table: pd.DataFrame):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    force_rule = pd.read_csv(REPO / "results" / "shear" / "sensitivity.csv")
    force_base = json.loads((REPO / "results" / "shear" / "runs" / "base.json").read_text())
    force_base_values = lab_report.base_parameter_values(cases.base_case(TEST))
    peak, _ = cases.lab_targets(TEST)
    params = list(dict.fromkeys(table.parameter))
    ncol = 2
    nrow = -(-len(params) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(9.5, 3.4 * nrow), squeeze=False)
    for ax, name in zip(axes.flat, params):
        t = table[table.parameter == name]
        label, factor = lab_report.parameter_axis(name)
        ax.plot(t.value * factor, t.peak_kN_per_m, "o-", label="force and moment (parallel bond)")
        b = t[t.base]
        ax.plot(b.value * factor, b.peak_kN_per_m, "rs", label="fitted case, parallel bond")
        f = force_rule[force_rule.parameter == name]
        fv = pd.concat([f.value, pd.Series([force_base_values[name]])]) * factor
        fp = pd.concat([f.peak_kN_per_m, pd.Series([force_base["summary"]["peak_kN_per_m"]])])
        order = fv.argsort().to_numpy()
        ax.plot(fv.to_numpy()[order], fp.to_numpy()[order], "^--", mfc="none", color="0.45",
                label="force only (CohFrict; the earlier fit)")
        ax.axhline(peak, color="k", ls=":", lw=1, label=f"lab peak {peak:g} kN (per m)")
        modes = ", ".join(sorted(set(t.failure_mode)))
        ax.set(xlabel=label, ylabel="peak (kN per m of thickness)",
               title=f"peak {t.peak_kN_per_m.min():.0f}-{t.peak_kN_per_m.max():.0f} kN/m; "
                     f"{modes}; {int(t.cracks.max())} cracks at most")
        ax.title.set_fontsize(9)
        ax.legend(fontsize=6)
    for ax in axes.flat[len(params):]:
        ax.set_visible(False)
    fig.suptitle("direct shear, bolt bonds breaking as parallel bonds: the peak against one "
                 "parameter, the others as fitted\n(the lab's 3D force is read per m of "
                 "thickness, the paper's PFC2D convention)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, OUT / "sensitivity.png")
    plt.close(fig)


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(test=TEST, parameter="bond_shear_strength_Pa", value="x1",
                                  noTableOk=False)
        from yade.params import table as p  # where readParamsFromTable puts the row
        if p.test != TEST:
            raise ValueError(f"table1_shear_trends runs the shear table; got test {p.test!r}")
        run_row(p.parameter, str(p.value))
        return
    if not argv or argv[0] != "collect":
        for row in lab_sensitivity.table_rows(TEST):
            run_row(row["parameter"], row["value"])
    collect()


if __name__ == "__main__":
    main(sys.argv[1:])
