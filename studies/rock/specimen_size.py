"""How big must a laboratory specimen be? UCS against specimen width (in mean particle
diameters), five packing seeds per width, at a fixed calibrated material.

Set-up: uniaxial compression (``labtests``, the calibration's peak definition) of width x
2 width specimens, widths 10, 20, 30, 40, 60 mean diameters, seeds 1-5, a calibrated
material (default ``concrete_shear``; ``--material=NAME``). Loading rate: the
calibration's steps to peak scaled with the width (``calibrate.steps_for_width``), because a stress
wave needs proportionally more steps to cross a wider specimen. ``--fixed-rate`` keeps the
calibration's budget at every width (how the first concrete_shear study was run).
Output: results/calibration/specimen_size[_NAME].csv (width_particles, seed, particles,
contacts, ucs_Pa, E_Pa, poissons_ratio, steps, wall_s, packing_iterations,
packing_iteration_cap), a .json summary and a .png. A packing not at rest within the
generator's cap is made again with RETRY_CAP_FACTOR times the cap (its row says so).

Read-out, per width: the mean UCS over the seeds and its standard error (std / sqrt(n)).
Two answers are given, because one packing's UCS scatters by ~10% at 20 diameters:
  * ``chosen_width_particles``: the smallest width whose mean UCS is within 2% of the
    mean at the largest width (the issue's criterion);
  * ``width_within_standard_error``: the smallest width whose mean differs from the
    largest width's by less than their combined standard error (a difference the seeds
    cannot resolve).
The calibration meets its uniaxial targets on the mean of three seeds, so the seed scatter
at the chosen width is what a calibration run has to average away.

Run: yade-double -n -j1 -x studies/rock/specimen_size.py [--material=NAME] [--fixed-rate]
     [widths...]
"""
import dataclasses
import math
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import provenance  # noqa: E402
from yade_scripts.rock import labtests  # noqa: E402
from yade_scripts.rock.calibration import CASES, OUT_DIR, start_params, steps_for_width  # noqa: E402,E501
from yade_scripts.rock.specimen import PackingNotConverged, generate_packing  # noqa: E402
from yade_scripts.rock.specimen_size import plot, size_summary  # noqa: E402

WIDTHS = [10, 20, 30, 40, 60]
SEEDS = [1, 2, 3, 4, 5]
FIXED_RATE = False


RETRY_CAP_FACTOR = 4
"""A packing not at rest within the generator's iteration cap is generated again with this
many times the cap (-): at 60 diameters wide (7,500 disks) one seed of the five stopped at
200,000 iterations with a mean overlap of 0.03% of the radius, below the 2% tolerance but
with one net force still above the rest criterion."""


def packing_at_rest(spec):
    """The spec's packing at rest, and the iteration cap it came to rest within (-); a
    second not-at-rest is the generator's error (it never returns such a packing)."""
    try:
        return generate_packing(spec), spec.max_iterations
    except PackingNotConverged as first:
        retry = dataclasses.replace(spec, max_iterations=RETRY_CAP_FACTOR * spec.max_iterations)
        print(f"{first}; again with max_iterations {retry.max_iterations}", flush=True)
        return generate_packing(retry), retry.max_iterations


def main(material, widths):
    case = CASES[material]
    cpm, source = start_params(case)
    suffix = "" if material == "concrete_shear" else f"_{material}"
    rows = []
    for wp in widths:
        for seed in SEEDS:
            packing, cap = packing_at_rest(labtests.lab_specimen(
                case.mean_diameter_m, case.size_ratio, width_particles=wp, seed=seed))
            steps = (case.steps_to_peak if FIXED_RATE else
                     steps_for_width(case.steps_to_peak, case.width_particles, wp))
            r = labtests.run_test(packing, cpm, labtests.quasi_static_loading(
                case.expected_peak_strain(), steps))
            rows.append(dict(width_particles=wp, seed=seed, steps_to_peak=steps,
                             particles=r.particles,
                             contacts=r.contacts, ucs_Pa=r.peak_stress_Pa,
                             E_Pa=r.youngs_modulus_Pa, poissons_ratio=r.poissons_ratio,
                             steps=r.steps, wall_s=r.wall_s,
                             packing_iterations=packing.iterations,
                             packing_iteration_cap=cap))
            print(rows[-1], flush=True)
    summary = dict(material=material, material_parameters_from=source,
                   rate=("calibration's steps to peak at every width" if FIXED_RATE else
                         "steps to peak scaled with the width"),
                   calibration_width_particles=case.width_particles,
                   calibration_steps_to_peak=case.steps_to_peak, seeds=SEEDS,
                   **size_summary(rows, widths))
    write_csv(OUT_DIR / f"specimen_size{suffix}.csv", rows)
    write_json(OUT_DIR / f"specimen_size{suffix}.json", dict(provenance(summary), rows=rows))
    plot(rows, summary, OUT_DIR / f"specimen_size{suffix}.png", SEEDS)
    print(summary)


if __name__ == "__main__":
    args = sys.argv[1:]
    name = next((a.split("=", 1)[1] for a in args if a.startswith("--material=")),
                "concrete_shear")
    FIXED_RATE = "--fixed-rate" in args
    main(name, [int(a) for a in args if not a.startswith("-")] or WIDTHS)
