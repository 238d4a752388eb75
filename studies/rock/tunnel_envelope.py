"""Strength of the calibrated tunnel_rock at the tunnel's stresses (issue 10, item 1).

Why. The calibration fitted Mohr-Coulomb c and phi over 0-384 kPa of confinement; at 86 m
the rock around the tunnel carries about 2.2 MPa. This study measures the calibrated rock's
biaxial strength at sigma_3 = 0.5, 1, 2 and 3 MPa, on packing seeds 1-3, against the
target line sigma_1 = UCS + K_p sigma_3 of c = 100 kPa, phi = 35 deg.

Method. The calibration's biaxial test (``labtests.run_test``: smooth platens, a membrane of
constant forces, local damping 0.7, 30 mean diameters wide, twice as high), with the rate
set by the target: the expected peak strain is 1.5 (sigma_1,target - sigma_3) / E_target,
reached in 30,000 steps (the calibration's confined budget); the test runs to 2.5 times
that strain or until the window-averaged stress has fallen to 80% of its peak. Strength:
the window-averaged peak (``labtests.quasi_static_peak``). A test whose stress still rises
at the strain cap has no peak within it: its strength is the stress at the cap, flagged
``peaked = False``. Rate check: seed 1 at 3 MPa repeated at half the rate.

Outputs (results/calibration/)
  tunnel_envelope.csv        sigma3_Pa, target_sigma1_Pa, mean_sigma1_Pa, std_sigma1_Pa,
                             rel_error (mean over seeds 1-3 against the target line)
  tunnel_envelope_tests.csv  every test: seed, peak, strain at peak, peaked, cost
  tunnel_envelope.png        the target line, the calibration's points, these points
  tunnel_envelope.json       provenance
Raw per-test files: results/calibration/raw/envelope_*.json (not committed).

Run: yade-double -n -j1 -x studies/rock/tunnel_envelope.py [run SEED SIGMA3_PA | collect]
or   yade-batch -j2 studies/rock/tunnel_envelope.table studies/rock/tunnel_envelope.py, then collect.
"""
import json
import math
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.rock.calibration import CASES, CONFINED_DAMPING, OUT_DIR  # noqa: E402
from yade_scripts.rock import labtests  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402
from yade_scripts.common.provenance import provenance as make_provenance  # noqa: E402

SIGMA3_PA = (0.5e6, 1.0e6, 2.0e6, 3.0e6)
SEEDS = (1, 2, 3)
STEPS_TO_PEAK = 30000
STRAIN_CAP_OVER_EXPECTED = 2.5
RAW = OUT_DIR / "raw"
RATE_CHECK = (1, 3.0e6)  # (seed, sigma3) repeated at half the rate


def target_sigma1_Pa(sigma3_Pa, cohesion_Pa=100e3, friction_angle_deg=35.0):
    """The target Mohr-Coulomb line: sigma_1 = 2 c cos phi / (1 - sin phi) + K_p sigma_3."""
    s = math.sin(math.radians(friction_angle_deg))
    return (labtests.ucs_from_mohr_coulomb(cohesion_Pa, friction_angle_deg)
            + (1 + s) / (1 - s) * sigma3_Pa)


def loading(sigma3_Pa: float, rate_factor: float = 1.0) -> labtests.LoadingSpec:
    case = CASES["tunnel_rock"]
    young = case.targets["youngs_modulus"]
    expected = 1.5 * (target_sigma1_Pa(sigma3_Pa) - sigma3_Pa) / young
    return labtests.quasi_static_loading(expected, int(STEPS_TO_PEAK * rate_factor)).replace(
        confining_stress_Pa=sigma3_Pa, max_strain=STRAIN_CAP_OVER_EXPECTED * expected,
        damping=CONFINED_DAMPING)


def raw_name(seed, sigma3, rate_factor=1.0):
    return f"envelope_s{seed}_p{sigma3 / 1e6:g}MPa" + ("" if rate_factor == 1 else
                                                        f"_rate{rate_factor:g}")


def run_one(seed: int, sigma3: float, rate_factor: float = 1.0):
    case = CASES["tunnel_rock"]
    cpm = load_material("tunnel_rock").cpm
    packing = case.packing(seed)
    spec = loading(sigma3, rate_factor)
    r = labtests.run_test(packing, cpm, spec)
    # Peaked: the test stopped on softening before the strain cap.
    peaked = bool(r.strain_axial[-1] < 0.999 * spec.max_strain)
    row = dict(seed=seed, sigma3_Pa=sigma3, rate_factor=rate_factor,
               target_sigma1_Pa=target_sigma1_Pa(sigma3), peak_sigma1_Pa=r.peak_stress_Pa,
               raw_peak_sigma1_Pa=r.raw_peak_stress_Pa, strain_at_peak=r.strain_at_peak,
               final_strain=float(r.strain_axial[-1]), strain_cap=spec.max_strain,
               peaked=peaked, youngs_modulus_Pa=r.youngs_modulus_Pa, particles=r.particles,
               steps=r.steps, wall_s=r.wall_s, strain_per_step=spec.strain_per_step)
    keep = np.unique(np.linspace(0, len(r.strain_axial) - 1, 300).astype(int))
    write_json(RAW / f"{raw_name(seed, sigma3, rate_factor)}.json", {
        "row": row, "curve": {"strain_axial": r.strain_axial[keep].tolist(),
                              "stress_axial_Pa": r.stress_axial_Pa[keep].tolist()},
        **make_provenance({"loading": vars(spec)}, seed=seed, wall_time_s=r.wall_s)})
    print(row, flush=True)


def collect():
    runs = [json.loads(p.read_text()) for p in sorted(RAW.glob("envelope_*.json"))]
    rows = [r["row"] for r in runs]
    base = [r for r in rows if r["rate_factor"] == 1.0]
    table = []
    for s3 in SIGMA3_PA:
        v = np.array([r["peak_sigma1_Pa"] for r in base if r["sigma3_Pa"] == s3])
        if v.size == 0:
            continue
        target = target_sigma1_Pa(s3)
        table.append(dict(sigma3_Pa=s3, target_sigma1_Pa=target, mean_sigma1_Pa=v.mean(),
                          std_sigma1_Pa=v.std(ddof=1) if v.size > 1 else float("nan"),
                          rel_error=v.mean() / target - 1, seeds=v.size,
                          all_peaked=all(r["peaked"] for r in base if r["sigma3_Pa"] == s3)))
    write_csv(OUT_DIR / "tunnel_envelope.csv", table)
    write_csv(OUT_DIR / "tunnel_envelope_tests.csv", rows)
    write_json(OUT_DIR / "tunnel_envelope.json", make_provenance(
               {"sigma3_Pa": SIGMA3_PA, "seeds": SEEDS, "steps_to_peak": STEPS_TO_PEAK,
                "strain_cap_over_expected": STRAIN_CAP_OVER_EXPECTED,
                "runs": [{k: r[k] for k in ("git_revision", "date_utc", "wall_time_s")}
                         | {"name": raw_name(r["row"]["seed"], r["row"]["sigma3_Pa"],
                                             r["row"]["rate_factor"])} for r in runs]}))
    plot(table, runs)
    for row in table:
        print(row)


def plot(table, runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    s3 = np.linspace(0, 3.2e6, 50)
    a.plot(s3 / 1e6, target_sigma1_Pa(s3) / 1e6, "r--", label="target: c 100 kPa, phi 35 deg")
    for r in runs:
        row = r["row"]
        if row["rate_factor"] == 1.0:
            a.plot(row["sigma3_Pa"] / 1e6, row["peak_sigma1_Pa"] / 1e6,
                   "k." if row["peaked"] else "kx", alpha=0.6)
    if table:
        a.errorbar([t["sigma3_Pa"] / 1e6 for t in table],
                   [t["mean_sigma1_Pa"] / 1e6 for t in table],
                   yerr=[t["std_sigma1_Pa"] / 1e6 for t in table], fmt="bo", capsize=3,
                   label="DEM, mean of seeds 1-3 (x: no peak within the strain cap)")
    a.set(xlabel="sigma_3 (MPa)", ylabel="sigma_1 at peak (MPa)",
          title="tunnel_rock at the tunnel's stresses")
    a.legend(fontsize=7)
    for r in runs:
        row = r["row"]
        if row["seed"] == 1:
            c = r["curve"]
            b.plot(np.array(c["strain_axial"]) * 100, np.array(c["stress_axial_Pa"]) / 1e6,
                   label=f"{row['sigma3_Pa'] / 1e6:g} MPa"
                   + ("" if row["rate_factor"] == 1 else " half rate"))
    b.set(xlabel="axial strain (%)", ylabel="axial stress (MPa)", title="seed 1 curves")
    b.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, OUT_DIR / "tunnel_envelope.png")


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(seed=1, sigma3_Pa=0.5e6, rate_factor=1.0, noTableOk=False)
        from yade.params import table as p
        run_one(int(p.seed), float(p.sigma3_Pa), float(p.rate_factor))
        return
    if argv and argv[0] == "run":
        run_one(int(argv[1]), float(argv[2]), float(argv[3]) if len(argv) > 3 else 1.0)
        return
    if not argv or argv[0] != "collect":
        for s3 in SIGMA3_PA:
            for seed in SEEDS:
                if not (RAW / f"{raw_name(seed, s3)}.json").exists():
                    run_one(seed, s3)
        if not (RAW / f"{raw_name(*RATE_CHECK, 2.0)}.json").exists():
            run_one(*RATE_CHECK, 2.0)
    collect()


if __name__ == "__main__":
    started = time.time()
    main(sys.argv[1:])
    print(f"tunnel envelope: {time.time() - started:.0f} s")
