"""Pull-out with Table 1's interface (mu 0.83, c 0, Table 1's k_n and k_s): does a normal
stress from the rock, made by the two mechanisms of issue 13, give the bolt its resistance?

Method. The fitted base case's scene and settings (studies/lab/pullout.py: 800 x 500 mm
block of the calibrated concrete, the 10 mm bolt embedded 200 mm, pulled at its head), but
the interface is Table 1's, with no cohesion and nothing back-analysed, plus
  * inclusion (``PullOutTest(included=True)``, bolts/inclusion.py): the rock-rock bonds and
    contacts across the bolt are cancelled, so the rock presses on the bolt's interface;
  * dilatancy (``InterfaceParameters.dilation_angle_deg`` = psi): while a contact slips, its
    normal force grows by k_n A tan(psi) per unit slide, as PFC's smooth joint dilates.
A scan of psi (the one value Table 1 leaves free) at no lateral stress, then lateral
stress at one psi. Read from the boundary: the head load per metre of thickness
(the same measure as the lab targets, 138 kN at 4 mm), the cracks in the concrete.

Outputs (results/pullout/table1_mechanisms/): <case>.json, <case>.csv, <case>_cracks.csv
per run (summary, provenance, curve, the cracked bonds at the end), summary.csv (every run
found there), curves.png (every run against the lab target) and cracks.png (the crack map
of the run with the most cracks).

Run: yade-double -n -j1 -x studies/lab/table1_mechanisms.py [--psi 0,1,10]
     [--included 1] [--confining-MPa 0] [--collect]
A run already stored is not repeated.
"""
import dataclasses
import json
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402
from yade_scripts.lab import report as lab_report  # noqa: E402

OUT = REPO / "results" / "pullout" / "table1_mechanisms"


def case_name(psi_deg: float, included: bool, confining_MPa: float) -> str:
    return f"psi{psi_deg:g}_{'included' if included else 'laid'}_conf{confining_MPa:g}MPa"


def table1_case(psi_deg: float, included: bool, confining_MPa: float):
    """Table 1's pull-out with c = 0 (as Table 1), dilation psi, inclusion, lateral stress."""
    case = cases.table1_case("pullout")
    interface = dataclasses.replace(case.interface, cohesion_Pa=0.0,
                                    cohesion_breaks_on_slip=False,
                                    dilation_angle_deg=float(psi_deg))
    return case.replace(interface=interface, included=bool(included),
                        confining_stress_Pa=confining_MPa * 1e6)


def collect():
    rows = []
    for path in sorted(OUT.glob("psi*.json")):
        d = json.loads(path.read_text())
        s, p = d["summary"], d["parameters"]
        rows.append({"case": d["name"], "dilation_angle_deg": p["interface"]["dilation_angle_deg"],
                     "included": p["included"], "confining_stress_Pa": p["confining_stress_Pa"],
                     "peak_kN_per_m": s["peak_kN_per_m"], "disp_at_peak_mm": s["disp_at_peak_mm"],
                     "failure_mode": s["failure_mode"], "cracks": s["cracks"],
                     "off_interface_cracks": s["off_interface_cracks"],
                     "particles": s["particles"], "steps": s["steps"],
                     "wall_s": round(s["wall_s"], 1), "revision": d["git_revision"][:12]})
    if rows:
        write_csv(OUT / "summary.csv", rows)
        for r in rows:
            print(r)
        figures(rows)
    return rows


def figures(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in rows:
        _, (disp, load) = cases.read_run(OUT, r["case"])
        ax.plot(disp, load, label=r["case"])
    peak, disp = cases.lab_targets("pullout")
    ax.plot([disp], [peak], "k*", ms=12, label="lab (Collins et al. 1989)")
    ax.set(xlabel="head displacement (mm)", ylabel="load (kN per m of thickness)",
           title="pull-out, Table 1 interface (c = 0): inclusion, dilatancy psi")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, OUT / "curves.png")
    plt.close(fig)
    worst = max(rows, key=lambda r: r["cracks"])
    path = OUT / f"{worst['case']}_cracks.csv"
    if worst["cracks"] and path.exists():
        cracks = cases.read_cracks(path)
        fig, ax = plt.subplots(figsize=(7, 4.6))
        lab_report.plot_pullout_crack_map(
            ax, cases.table1_case("pullout"), cracks,
            title=f"{worst['case']}: {len(cracks['kind'])} cracked bonds at the end")
        fig.tight_layout()
        save_figure(fig, OUT / "cracks.png")
        plt.close(fig)


def main(argv):
    def arg(name, default):
        return argv[argv.index(name) + 1] if name in argv else default
    if "--collect" not in argv:
        psis = [float(v) for v in arg("--psi", "0,1,10").split(",")]
        included = bool(int(arg("--included", "1")))
        confining = [float(v) for v in arg("--confining-MPa", "0").split(",")]
        for conf in confining:
            for psi in psis:
                name = case_name(psi, included, conf)
                if (OUT / f"{name}.json").exists():
                    continue
                case = table1_case(psi, included, conf)
                result = cases.run(case)
                cases.save_run(OUT, name, case, result, with_cracks=True)
                print(name, cases.measured(result), result.failure_mode, flush=True)
    collect()


if __name__ == "__main__":
    main(sys.argv[1:])
