"""Pull-out test of a bolt in concrete (Collins et al. 1989; Weng et al. figures 6, 7).

Method. An 800 x 500 mm block of the calibrated 38 MPa concrete (data/materials/
concrete_pullout.json: 5,647 particles of 8.6 mm mean diameter, the dense-packing reading
of the paper's 5,680 balls "of 10 mm"), a 10 mm bolt embedded 200 mm at the centre of the
top face, its head pulled at constant velocity (yade_scripts/lab/pullout.py: reaction on
a fixed base and a bearing plate beyond 250 mm of the bolt). Bolt and interface: Table 1
with the back-analysed interface cohesion and shear stiffness (data/fitted/pullout.json,
studies/lab/back_analysis.py). Table 1 values map to the slab as bolt.py states.

Quasi-static checks: the base case repeated at half the pull velocity and at half the bolt's
mass scaling; each must change the peak by less than 3% (quasi_static_checks.csv).

Seeds: the fit is to the mean of packing seeds 1-3 (studies/lab/back_analysis.py), so the
base case (seed 1, the figures' run) is repeated on seeds 2 and 3 (runs/base_s2, base_s3;
summary.csv), and their spread is reported beside the lab target.

Outputs (results/pullout/)
  summary.csv               case, peak_kN_per_m, disp_at_peak_mm, failure_mode, particles, steps,
                            wall_s (loads per metre of thickness, as the paper's curves)
  runs/base.csv, .json      force-displacement curve, summary and provenance
  curve.png                 load-displacement against the lab peak
  cracks.csv, cracks.png    crack map (tensile / shear)
  slip.csv, slip.png        interface slip along the bolt, both faces; rock displacement
                            against distance from the bolt (slip concentrates on the bolt)
  quasi_static_checks.csv

Run: yade-double -n -j1 -x studies/lab/pullout.py [--no-checks] [--no-seeds] | --figures
"""
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.lab import report as lab_report  # noqa: E402

from yade_scripts.lab import cases as lab_study  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402

TEST = "pullout"
OUT = lab_report.results_dir(TEST)


def main(argv):
    case = lab_study.base_case(TEST)
    if "--figures" in argv:  # redraw from the stored tables
        figures(case)
        return
    base = lab_study.run(case)
    print("base:", base.summary(), flush=True)
    lab_study.save_run(OUT / "runs", "base", case, base,
                       {"parameters_by_name": lab_report.base_parameter_values(case)})
    rows = [lab_study.summary_row("base", base)]
    if "--no-seeds" not in argv:  # the fit is to the mean of seeds 1-3; their spread
        rows += lab_study.run_other_seeds(case, OUT / "runs")
    write_tables(case, base)
    figures(case)
    if "--no-checks" not in argv:
        checks = {}
        for name, changed in (
                ("base_half_velocity", lab_study.with_parameter(
                    case, "velocity_m_per_s", 0.5 * case.pull_velocity_m_per_s)),
                ("base_half_mass_scaling", lab_study.with_parameter(
                    case, "bolt_density_scale", 0.5 * case.bolt_density_scale))):
            checks[name] = lab_study.run(changed)
            print(name, checks[name].summary(), flush=True)
            lab_study.save_run(OUT / "runs", name, changed, checks[name])
            rows.append(lab_study.summary_row(name, checks[name]))
        print(lab_report.rate_checks(TEST, base, checks))
    lab_report.write_summary(TEST, rows)


def write_tables(case, result):
    """The base run's crack, slip and rock-displacement tables (the figures' data)."""
    lab_study.write_cracks(OUT / "cracks.csv", result.cracks)
    c = result.contacts
    shear = np.hypot(*c["shear_force_N"].T) / np.maximum(c["area_m2"], 1e-30)
    slip = pd.DataFrame({"depth_mm": (case.embedment_m - c["arc_length_m"]) * 1e3,
                         "side": c["side"], "slip_mm": c["slip_m"] * 1e3,
                         "bonded": c["bonded"].astype(bool),
                         "slipping": c["slipping"].astype(bool),
                         "shear_stress_MPa": shear / 1e6}).sort_values(["side", "depth_mm"])
    write_csv(OUT / "slip.csv", slip)
    prof = result.rock_displacement_profile
    write_csv(OUT / "rock_displacement_profile.csv",
                     pd.DataFrame({"distance_from_axis_mm": prof["distance_m"] * 1e3,
                                   "rock_uy_mm": prof["rock_uy_m"] * 1e3,
                                   "bolt_uy_mm": prof["bolt_uy_m"] * 1e3}))


def figures(case):
    """curve.png, cracks.png, slip.png from the stored tables."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    summary, (disp, load) = lab_study.read_run(OUT / "runs", "base")
    s = summary["summary"]
    cr = pd.read_csv(OUT / "cracks.csv")
    fig, ax = plt.subplots(figsize=(5.5, 4))
    lab_report.plot_curves(ax, [("DEM (PIM)", disp, load)], target=lab_study.lab_targets(TEST),
                           title=f"pull-out: {s['particles']} particles, "
                                 f"{s['failure_mode']} failure, {len(cr)} cracked bonds")
    fig.tight_layout()
    save_figure(fig, OUT / "curve.png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.6))
    lab_report.plot_pullout_crack_map(
        ax, case, lab_study.read_cracks(OUT / "cracks.csv"),
        title=f"pull-out cracks at the end of the run ({len(cr)} cracked bonds)")
    fig.tight_layout()
    save_figure(fig, OUT / "cracks.png")
    plt.close(fig)

    slip = pd.read_csv(OUT / "slip.csv")
    prof = pd.read_csv(OUT / "rock_displacement_profile.csv")
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.8))
    # The slip is nearly uniform (the bolt is stiff), so it is drawn about its mean in
    # micrometres, with the mean in the label, rather than on an offset axis.
    mean_slip_mm = float(slip.slip_mm.mean())
    for side, marker in ((1, "o"), (-1, "x")):
        sub = slip[slip.side == side]
        a.plot((sub.slip_mm - mean_slip_mm) * 1e3, sub.depth_mm, marker, ms=4,
               label=f"face {'+x' if side > 0 else '-x'}")
    a.invert_yaxis()
    a.set(xlabel=f"slip of bolt over rock - mean slip {mean_slip_mm:.3f} mm (um)",
          ylabel="depth below top face (mm)",
          title="interface slip along the bolt (end of run)")
    a.legend(fontsize=7)
    ratio = np.abs(prof.rock_uy_mm) / prof.bolt_uy_mm
    b.semilogy(prof.distance_from_axis_mm, ratio, "o-")
    b.set(xlabel="distance from the bolt axis (mm)",
          ylabel="|rock displacement| / bolt displacement",
          title="rock at mid-embedment: slip is on the interface")
    fig.tight_layout()
    save_figure(fig, OUT / "slip.png")
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1:])
