"""Can the CPM concrete be as weak in tension as concrete is? (issue 13 item 4)

Why. Both calibrated concretes have UCS / tensile strength about 3.9 (results/calibration/
tests.csv); real concrete is near 10 (the issue's band: 8 to 12; ACI 318-19 19.2.4.3's
splitting tensile strength 0.56 sqrt(f'c) MPa gives 11 at 38 MPa). Before the calibration
gets a tension target, this measures how far CPM's contact parameters can move the ratio.

Method. concrete_pullout's calibrated CPM values (data/materials/concrete_pullout.json),
changed by the contact parameters that act on the two strengths differently (VARIANTS):
the tensile strain eps_crack_onset (the contact's tensile strength E eps_0), the cohesion
sigma_t (CPM's shear strength), the contact friction angle, the relative ductility of
the tension softening, and ks/kn. Each variant: a uniaxial compression and a direct
tension test (``rock.labtests``, the calibration's loading and peak rules) on packing
seeds 1-3 of a WIDTH-wide specimen (20 mean diameters: the calibration's 30 cost three
times more, and its UCS is 8% higher, results/calibration/specimen_size.csv; the ratio
is what is compared). E does not limit the ratio: CPM is homogeneous in young with
young * eps_0 kept (the calibration's E knob), and the strengths' level is the UCS knob
(sigma_t and eps_0 together), so a reachable ratio can be put at any E and UCS.

Run:    yade-double -n -j1 -x studies/rock/tension_ratio.py        (make tension-ratio)
Writes: results/calibration/tension_ratio.csv (variant, its changes, seed, ucs_Pa, E_Pa,
        poissons_ratio, tensile_strength_Pa, ucs_over_tensile), tension_ratio_summary.csv
        (means over the seeds), tension_ratio.png, tension_ratio_provenance.json.
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import provenance  # noqa: E402
from yade_scripts.rock import labtests  # noqa: E402
from yade_scripts.rock.calibration import CASES, OUT_DIR, start_params, steps_for_width  # noqa: E402,E501

MATERIAL = "concrete_pullout"
WIDTH = 20
SEEDS = (1, 2, 3)
RATIO_BAND = (8.0, 12.0)
"""The issue's UCS / T band for concrete (-)."""
VARIANTS = {
    # name: multipliers of sigma_t, eps_crack_onset, ks/kn; contact friction (deg, None:
    # the material's); rel_ductility (None: the material's)
    "calibrated": dict(),
    "eps0 x0.4": dict(eps0=0.4),
    "eps0 x0.4, sigma_t x2.5": dict(eps0=0.4, sigma_t=2.5),
    "+ friction 55 deg": dict(eps0=0.4, sigma_t=2.5, friction_deg=55.0),
    "+ ductility 60": dict(eps0=0.4, sigma_t=2.5, friction_deg=55.0, rel_ductility=60.0),
    "+ ks/kn x1.5": dict(eps0=0.4, sigma_t=2.5, friction_deg=55.0, rel_ductility=60.0,
                         ks_over_kn=1.5),
    "sigma_t x4, friction 70": dict(eps0=0.4, sigma_t=4.0, friction_deg=70.0,
                                    rel_ductility=60.0, ks_over_kn=1.5),
    "sigma_t x6, friction 70": dict(eps0=0.4, sigma_t=6.0, friction_deg=70.0,
                                    rel_ductility=60.0, ks_over_kn=1.5),
    "eps0 x0.25, sigma_t x4, friction 70": dict(eps0=0.25, sigma_t=4.0, friction_deg=70.0,
                                                rel_ductility=60.0, ks_over_kn=1.5),
    "ks/kn x2, sigma_t x4, friction 70": dict(eps0=0.4, sigma_t=4.0, friction_deg=70.0,
                                              rel_ductility=60.0, ks_over_kn=2.0),
}


def variant_params(cpm, change: dict):
    return cpm.replace(
        sigma_t_Pa=cpm.sigma_t_Pa * change.get("sigma_t", 1.0),
        eps_crack_onset=cpm.eps_crack_onset * change.get("eps0", 1.0),
        ks_over_kn=cpm.ks_over_kn * change.get("ks_over_kn", 1.0),
        friction_angle_deg=change.get("friction_deg") or cpm.friction_angle_deg,
        rel_ductility=change.get("rel_ductility") or cpm.rel_ductility)


def main():
    calibrated = CASES[MATERIAL]
    cpm0, source = start_params(calibrated)
    # The calibration's case at WIDTH: its loading rules, the step budget carried to the width.
    steps = steps_for_width(calibrated.steps_to_peak, calibrated.width_particles, WIDTH)
    case = dataclasses.replace(calibrated, width_particles=WIDTH, steps_to_peak=steps)
    packings = {s: case.packing(s) for s in SEEDS}
    rows = []
    for name, change in VARIANTS.items():
        cpm = variant_params(cpm0, change)
        for seed, packing in packings.items():
            ucs = labtests.run_test(packing, cpm, case.loading())
            ten = labtests.run_test(packing, cpm, case.tension_loading())
            rows.append(dict(variant=name, **{f"change_{k}": v for k, v in change.items()},
                             seed=seed, ucs_Pa=ucs.peak_stress_Pa, E_Pa=ucs.youngs_modulus_Pa,
                             poissons_ratio=ucs.poissons_ratio,
                             tensile_strength_Pa=ten.peak_stress_Pa,
                             ucs_over_tensile=ucs.peak_stress_Pa / ten.peak_stress_Pa))
            print(rows[-1], flush=True)
    table = pd.DataFrame(rows)
    summary = table.groupby("variant", sort=False).agg(
        ucs_Pa=("ucs_Pa", "mean"), E_Pa=("E_Pa", "mean"),
        poissons_ratio=("poissons_ratio", "mean"),
        tensile_strength_Pa=("tensile_strength_Pa", "mean"),
        ratio_mean=("ucs_over_tensile", "mean"), ratio_std=("ucs_over_tensile", "std"),
        ratio_min=("ucs_over_tensile", "min"), ratio_max=("ucs_over_tensile", "max"),
    ).reset_index()
    summary["in_band"] = summary["ratio_mean"].between(*RATIO_BAND)
    write_csv(OUT_DIR / "tension_ratio.csv", table)
    write_csv(OUT_DIR / "tension_ratio_summary.csv", summary)
    figure(summary)
    write_json(OUT_DIR / "tension_ratio_provenance.json", provenance(
        {"material": MATERIAL, "material_source": source, "width_particles": WIDTH,
         "seeds": list(SEEDS), "steps_to_peak": steps, "variants": VARIANTS,
         "ratio_band": list(RATIO_BAND)}))
    print(summary.to_string(index=False))


def figure(summary):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    y = np.arange(len(summary))
    ax.errorbar(summary["ratio_mean"], y, xerr=summary["ratio_std"], fmt="o", capsize=3,
                label="mean of seeds 1-3 (+- sd)")
    ax.axvspan(*RATIO_BAND, color="tab:green", alpha=0.15, label="concrete (issue: 8-12)")
    ax.set_yticks(y, summary["variant"])
    ax.invert_yaxis()
    ax.set_xlabel("UCS / direct tensile strength (-)")
    ax.set_title(f"CPM {MATERIAL}: how far contact parameters move UCS / T "
                 f"({WIDTH}-wide specimens)", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    save_figure(fig, OUT_DIR / "tension_ratio.png")
    plt.close(fig)


if __name__ == "__main__":
    main()
