"""How big must a laboratory specimen be? UCS against specimen width (in mean particle
diameters), five packing seeds per width, at a fixed calibrated material.

Set-up: uniaxial compression (``labtests``, the calibration's peak definition) of width x
2 width specimens, widths 10, 20, 30, 40, 60 mean diameters, seeds 1-5, a calibrated
material (default ``concrete_shear``; ``--material=NAME``). Loading rate: the
calibration's steps to peak scaled with the width (``calibrate.steps_for_width``), because a stress
wave needs proportionally more steps to cross a wider specimen. ``--fixed-rate`` keeps the
calibration's budget at every width (how the first concrete_shear study was run).
Output: results/calibration/specimen_size[_NAME].csv (width_particles, seed, particles,
contacts, ucs_Pa, E_Pa, poissons_ratio, steps, wall_s), a .json summary and a .png.

Read-out, per width: the mean UCS over the seeds and its standard error (std / sqrt(n)).
Two answers are given, because one packing's UCS scatters by ~10% at 20 diameters:
  * ``chosen_width_particles``: the smallest width whose mean UCS is within 2% of the
    mean at the largest width (the issue's criterion);
  * ``width_within_standard_error``: the smallest width whose mean differs from the
    largest width's by less than their combined standard error (a difference the seeds
    cannot resolve).
The calibration meets its uniaxial targets on the mean of three seeds, so the seed scatter
at the chosen width is what a calibration run has to average away.

Run: yade-double -n -j1 -x studies/specimen_size.py [--material=NAME] [--fixed-rate]
     [widths...]
"""
import math
import os
import sys

# Under yade-double -x, __file__ is yade's own path: the repository is found from argv[0]
# (the script) or, when imported, from this module.
_HERE = os.path.abspath(sys.argv[0] if __name__ == "__main__" else __file__)
sys.path.insert(0, os.path.dirname(os.path.dirname(_HERE)))

import numpy as np  # noqa: E402

from studies.calibrate import (CASES, OUT_DIR, provenance, start_params,  # noqa: E402
                               steps_for_width, write_csv)
from yade_scripts import labtests  # noqa: E402
from yade_scripts.specimen import generate_packing  # noqa: E402

WIDTHS = [10, 20, 30, 40, 60]
SEEDS = [1, 2, 3, 4, 5]
FIXED_RATE = False


def size_summary(rows, widths):
    """Mean UCS, standard error and relative difference to the largest width, and the two
    chosen widths (module docstring)."""
    stats = {}
    for wp in widths:
        v = np.array([r["ucs_Pa"] for r in rows if r["width_particles"] == wp])
        stats[wp] = (float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v))))
    ref, ref_se = stats[max(widths)]
    rel = {wp: m / ref - 1 for wp, (m, _) in stats.items()}
    within_se = [wp for wp, (m, se) in stats.items() if abs(m - ref) <= math.hypot(se, ref_se)]
    return dict(reference_width=max(widths),
                chosen_width_particles=min(wp for wp in widths if abs(rel[wp]) <= 0.02),
                width_within_standard_error=min(within_se),
                mean_ucs_Pa={str(k): m for k, (m, _) in stats.items()},
                standard_error_ucs_Pa={str(k): se for k, (_, se) in stats.items()},
                rel_diff_to_largest={str(k): v for k, v in rel.items()})


def main(material, widths):
    case = CASES[material]
    cpm, source = start_params(case)
    suffix = "" if material == "concrete_shear" else f"_{material}"
    rows = []
    for wp in widths:
        for seed in SEEDS:
            packing = generate_packing(labtests.lab_specimen(
                case.mean_diameter_m, case.size_ratio, width_particles=wp, seed=seed))
            steps = (case.steps_to_peak if FIXED_RATE else
                     steps_for_width(case.steps_to_peak, case.width_particles, wp))
            r = labtests.run_test(packing, cpm, labtests.quasi_static_loading(
                case.expected_peak_strain(), steps))
            rows.append(dict(width_particles=wp, seed=seed, steps_to_peak=steps,
                             particles=r.particles,
                             contacts=r.contacts, ucs_Pa=r.peak_stress_Pa,
                             E_Pa=r.youngs_modulus_Pa, poissons_ratio=r.poissons_ratio,
                             steps=r.steps, wall_s=r.wall_s))
            print(rows[-1], flush=True)
    summary = dict(material=material, material_parameters_from=source,
                   rate=("calibration's steps to peak at every width" if FIXED_RATE else
                         "steps to peak scaled with the width"),
                   calibration_width_particles=case.width_particles,
                   calibration_steps_to_peak=case.steps_to_peak, seeds=SEEDS,
                   **size_summary(rows, widths))
    write_csv(OUT_DIR / f"specimen_size{suffix}.csv", rows)
    provenance(OUT_DIR / f"specimen_size{suffix}.json", summary, rows)
    plot(rows, summary, OUT_DIR / f"specimen_size{suffix}.png")
    print(summary)


def plot(rows, summary, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    widths = [int(k) for k in summary["mean_ucs_Pa"]]
    means = np.array(list(summary["mean_ucs_Pa"].values())) / 1e6
    se = np.array(list(summary["standard_error_ucs_Pa"].values())) / 1e6
    ref = means[-1]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([r["width_particles"] for r in rows], [r["ucs_Pa"] / 1e6 for r in rows], "k.",
            alpha=0.5, label="one packing")
    ax.errorbar(widths, means, yerr=se, fmt="b-o", capsize=3,
                label=f"mean of {len(SEEDS)} seeds +- standard error")
    ax.axhspan(0.98 * ref, 1.02 * ref, color="0.9", label="+-2% of largest")
    ax.set_xlabel("specimen width (mean particle diameters)")
    ax.set_ylabel("UCS (MPa)")
    ax.set_title(summary["material"])
    ax.legend(fontsize=8)
    fig.tight_layout()
    tmp = path.with_name(f".{path.stem}.tmp.png")
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, path)


if __name__ == "__main__":
    args = sys.argv[1:]
    name = next((a.split("=", 1)[1] for a in args if a.startswith("--material=")),
                "concrete_shear")
    FIXED_RATE = "--fixed-rate" in args
    main(name, [int(a) for a in args if not a.startswith("-")] or WIDTHS)
