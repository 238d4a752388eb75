"""Direct shear test of a bolted joint (Spang 1988; Weng et al. figures 8, 9).

Method. Two 100 x 50 mm blocks of the calibrated 40 MPa concrete (data/materials/
concrete_shear.json, 4 mm mean diameter), packed with different seeds and bonded apart so
the joint between them is unbonded; an 8 mm bolt vertical through both at their centre;
the upper block moved horizontally by a rigid box, the lower held
(yade_scripts/lab/direct_shear.py). Bolt and interface: Table 1 with the back-analysed
interface normal stiffness and bolt bond shear strength (data/fitted/shear.json,
studies/lab/back_analysis.py).

Quasi-static check: the base case at half the box velocity must change the peak by less
than 3% (quasi_static_checks.csv). No mass scaling is used here.

Seeds: the fit is to the mean of packing seeds 1-3 (studies/lab/back_analysis.py; seed k
packs the lower and upper blocks with 2k - 1 and 2k), so the base case (seed 1) is
repeated on seeds 2 and 3 (runs/base_s2, base_s3; summary.csv), and their spread is
reported beside the lab target.

Outputs (results/shear/)
  summary.csv               case, peak_kN_per_m, disp_at_peak_mm, failure_mode, particles, steps,
                            wall_s (loads per metre of thickness)
  runs/base.csv, .json      load-displacement curve, summary (with the broken bolt bonds'
                            heights) and provenance
  curve.png, cracks.png     load-displacement against the lab peak; crack map and the
                            bolt's broken bonds
  bolt_bonds.csv            every bond of the bolt: height, intact or broken

Run: yade-double -n -j1 -x studies/lab/shear.py [--no-checks] [--no-seeds]
"""
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.lab import report as lab_report  # noqa: E402

from yade_scripts.lab import cases as lab_study  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402

TEST = "shear"
OUT = lab_report.results_dir(TEST)


def main(argv):
    case = lab_study.base_case(TEST)
    base = lab_study.run(case)
    print("base:", base.summary(), flush=True)
    lab_study.save_run(OUT / "runs", "base", case, base,
                       {"parameters_by_name": lab_report.base_parameter_values(case)})
    rows = [lab_study.summary_row("base", base)]
    if "--no-seeds" not in argv:  # the fit is to the mean of seeds 1-3; their spread
        rows += lab_study.run_other_seeds(case, OUT / "runs")
    figures(case, base)
    if "--no-checks" not in argv:
        changed = lab_study.with_parameter(case, "velocity_m_per_s",
                                           0.5 * case.shear_velocity_m_per_s)
        half = lab_study.run(changed)
        print("half velocity:", half.summary(), flush=True)
        lab_study.save_run(OUT / "runs", "base_half_velocity", changed, half)
        rows.append(lab_study.summary_row("base_half_velocity", half))
        print(lab_report.rate_checks(TEST, base, {"base_half_velocity": half}))
    lab_report.write_summary(TEST, rows)


def figures(case, result):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    disp, load = lab_study.load_curve(result)
    # Cut where the load has fallen to half its peak: past it the bolt has broken and the
    # box's reaction rings (down to about -20 kN/m) until the test stops; that is not a
    # resistance and is not drawn.
    end = lab_report.index_after_failure(load) + 1
    fig, ax = plt.subplots(figsize=(5.5, 4))
    lab_report.plot_curves(ax, [("DEM (PIM)", disp[:end], load[:end])],
                           target=lab_study.lab_targets(TEST),
                           title=f"direct shear: {result.particles} particles, "
                                 f"{result.failure_mode}, {len(result.cracks['kind'])} cracks")
    if end < len(load):
        ax.annotate(f"bolt broken: cut at half the peak\n(test stops at {disp[-1]:.1f} mm)",
                    (disp[end - 1], load[end - 1]), xytext=(-110, -40),
                    textcoords="offset points", fontsize=7, arrowprops=dict(arrowstyle="->"))
    fig.tight_layout()
    save_figure(fig, OUT / "curve.png")
    plt.close(fig)

    x = 0.5 * case.block_length_m
    top = 2 * case.block_height_m + case.shear_gap_m
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    lab_report.plot_block_crack_map(ax, result.cracks, bolts=[((x, 0.0), (x, top))],
                   outline=(case.block_length_m, top),
                   title="direct shear: cracks, broken bolt bonds (x)")
    for y in result.broken_bonds_y_m:
        ax.plot([x * 1e3], [y * 1e3], "kx", ms=10, mew=2)
    ax.axhline(result.shear_plane_y_m * 1e3, color="0.5", ls=":", lw=1)
    ax.set(xlim=(0, case.block_length_m * 1e3), ylim=(0, top * 1e3))
    fig.tight_layout()
    save_figure(fig, OUT / "cracks.png")
    plt.close(fig)
    write_csv(OUT / "bolt_bonds.csv", pd.DataFrame(result.bolt_bonds))


if __name__ == "__main__":
    main(sys.argv[1:])
