"""Strength of the calibrated tunnel_rock at the tunnel's stresses (issue 10, item 1).

Why. At 86 m the rock around the tunnel carries about 2.2 MPa; the first calibration had
fitted Mohr-Coulomb over 0-384 kPa only, and measured at 0.5-3 MPa that material read
18-28% above the target line c = 100 kPa, phi = 35 deg
(results/calibration/tunnel_envelope_before_recalibration.csv: the protocol below, 30,000
steps to the expected peak, seeds 1-3). tunnel_rock was therefore recalibrated over
0-3 MPa (yade_scripts/rock/calibration.py, CASES["tunnel_rock"]): E, nu, the UCS and the
strength at 3 MPa searched, every mean point within 10% of the target line.

Method. The calibration's biaxial tests of the calibrated material at sigma_3 = 0.5, 1, 2
and 3 MPa on packing seeds 1-3 (results/calibration/tests.csv, written by make calibrate):
30 mean diameters wide, twice as high, smooth platens, a membrane of constant forces,
local damping 0.7, the expected peak strain 1.5 (sigma_1,target - sigma_3) / E_target
reached in 60,000 steps, the test run to 2.5 times that strain or until the stress has
fallen to 80% of its peak; strength = the window-averaged peak. The tests are
deterministic: these are the numbers a rerun gives. Their rate check (the mean of the
seeds at 3 MPa, at half the rate) is in rate_checks.csv.

Outputs (results/calibration/)
  tunnel_envelope.csv   sigma3_Pa, target_sigma1_Pa, mean_sigma1_Pa, std_sigma1_Pa,
                        rel_error (the mean over seeds 1-3 against the target line), seeds
  tunnel_envelope.png   the target line, every seed's peak, the means
  tunnel_envelope.json  provenance (and the material's protocol key the tests belong to)

Run: python3 studies/rock/tunnel_envelope.py  (make tunnel-envelope)
"""
import math
import os
import sys

sys.path.insert(0, os.getcwd())  # run from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import note_input, provenance  # noqa: E402
from yade_scripts.rock.calibration import CASES, OUT_DIR  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402

SIGMA3_PA = (0.5e6, 1.0e6, 2.0e6, 3.0e6)
SEEDS = (1, 2, 3)


def main():
    case = CASES["tunnel_rock"]
    material = load_material("tunnel_rock")
    key = material.provenance.get("parameters", {}).get("protocol_key")
    if key != case.protocol_key():
        raise SystemExit(f"data/materials/tunnel_rock.json was not made with the current "
                         f"calibration protocol ({key} != {case.protocol_key()}): run "
                         "make calibrate first")
    tests_csv = OUT_DIR / "tests.csv"
    note_input(tests_csv)
    tests = pd.read_csv(tests_csv)
    tests = tests[(tests.material == "tunnel_rock") & (tests.test == "compression")]
    rows, points = [], []
    for s3 in SIGMA3_PA:
        seed = pd.to_numeric(tests.seed, errors="coerce")
        sel = tests[np.isclose(tests.confining_stress_Pa.astype(float), s3) & seed.isin(SEEDS)]
        # One test per seed: the calibration's final evaluation (the rate checks at half
        # the rate are in rate_checks.csv, not here).
        sel = sel[np.isclose(sel.strain_per_step.astype(float),
                             case.confined_loading(s3).strain_per_step)]
        sel = sel.drop_duplicates("seed")
        if len(sel) != len(SEEDS):
            raise SystemExit(f"tests.csv has {len(sel)} tests at {s3:g} Pa, expected one per "
                             f"seed {SEEDS}: run make calibrate")
        peaks = sel.peak_stress_Pa.astype(float).to_numpy()
        target = case.target_sigma1_Pa(s3)
        rows.append(dict(sigma3_Pa=s3, target_sigma1_Pa=target, mean_sigma1_Pa=peaks.mean(),
                         std_sigma1_Pa=peaks.std(ddof=1), rel_error=peaks.mean() / target - 1,
                         seeds=len(peaks)))
        points += [(s3, p) for p in peaks]
    write_csv(OUT_DIR / "tunnel_envelope.csv", rows)
    write_json(OUT_DIR / "tunnel_envelope.json", provenance(
        {"sigma3_Pa": SIGMA3_PA, "seeds": SEEDS, "protocol_key": key,
         "material_revision": material.provenance.get("git_revision")}))
    plot(case, rows, points, material)
    for r in rows:
        print(r)


def plot(case, rows, points, material):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    s3 = np.linspace(0, 3.2e6, 50)
    ax.plot(s3 / 1e6, [case.target_sigma1_Pa(x) / 1e6 for x in s3], "r--",
            label="target: c 100 kPa, phi 35 deg")
    ax.fill_between(s3 / 1e6, [0.9 * case.target_sigma1_Pa(x) / 1e6 for x in s3],
                    [1.1 * case.target_sigma1_Pa(x) / 1e6 for x in s3], color="r", alpha=0.1,
                    label="+-10%")
    ax.plot([p[0] / 1e6 for p in points], [p[1] / 1e6 for p in points], "k.", alpha=0.5,
            label="one seed")
    ax.errorbar([r["sigma3_Pa"] / 1e6 for r in rows], [r["mean_sigma1_Pa"] / 1e6 for r in rows],
                yerr=[r["std_sigma1_Pa"] / 1e6 for r in rows], fmt="bo", capsize=3,
                label="DEM, mean of seeds 1-3 (+- std)")
    ucs = material.achieved.get("ucs")
    if ucs:
        ax.plot([0], [ucs / 1e6], "bs", label="DEM UCS, mean of seeds 1-3")
    a = material.achieved
    ax.set(xlabel="sigma_3 (MPa)", ylabel="sigma_1 at peak (MPa)",
           title=f"tunnel_rock: fit c {a['cohesion'] / 1e3:.0f} kPa, phi "
                 f"{a['friction_angle']:.1f} deg over 0-3 MPa")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, OUT_DIR / "tunnel_envelope.png")
    plt.close(fig)


if __name__ == "__main__":
    main()
