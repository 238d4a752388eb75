"""Is the DEM rock's brittleness why no unsupported tunnel comes to rest? (issue 10, item 3)

Why. At zero support none of the closed-form check's cases (grc_check.py) comes to rest,
and they read 2.3-4.5 times the Mohr-Coulomb closed form's convergence. The tunnel README
gives a reason: the closed form's rock is perfectly plastic (it keeps its cohesion after
yield), the DEM's is brittle (a broken bond keeps friction only), and for a brittle ring
the closed form has no equilibrium at zero support. This probe tests that reason by
changing that one property and nothing else.

Method.
  The rock: tunnel_rock (data/materials/tunnel_rock.json) and a variant with CPM's
  rel_ductility (strain at full damage over eps_crack_onset) ten times larger, every other
  micro-parameter the same (data/materials/tunnel_rock_ductile10.json, written by
  ``derive``). The variant is not calibrated: what its peak is, is measured here.
  1. How brittle each rock is: the calibration's biaxial test (yade_scripts/rock/
     calibration.py, CASES["tunnel_rock"]: 30 diameters wide, seed 1, the rate of its
     confined tests), uniaxial and at sigma_3 = 1 MPa, run to 5 times the expected peak
     strain without the usual stop at 80% of the peak: the peak, and the residual stress at
     the end (the mean of the last 2% of the records) over the peak. Both tests use the
     confined tests' local damping (0.7), the uniaxial one too, which the calibration's own
     uniaxial test does not: so both rocks are compared in one protocol, and the uniaxial
     peak is not the calibration's UCS.
  2. The closed-form check's 86 m case at seed 1 (grc_check.case_for: hydrostatic p0, no
     gravity, release in stages, the same settling rule and budget) on the ductile rock:
     the mean wall convergence at each stage over the closed form of the calibrated
     tunnel_rock, whether it comes to rest, the cracked radius; beside the stored
     tunnel_rock case (results/tunnel/cases/grc_ob86_s1.json).

Run:  yade-double -n -j1 -x studies/tunnel/ductility_probe.py derive   (then commit the file)
      yade-double -n -j1 -x studies/tunnel/ductility_probe.py biaxial tunnel_rock|tunnel_rock_ductile10
      yade-double -n -j1 -x studies/tunnel/ductility_probe.py grc
      yade-double -n -j1 -x studies/tunnel/ductility_probe.py collect
Outputs: results/tunnel/ductility_probe/*.json (each run, with provenance),
results/tunnel/ductility_probe.csv.
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.rock.materials import load_material, save_material  # noqa: E402

BASE = "tunnel_rock"
DUCTILE = "tunnel_rock_ductile10"
DUCTILITY_FACTOR = 10.0
OUT = REPO / "results" / "tunnel" / "ductility_probe"
STRAIN_CAP_OVER_EXPECTED = 5.0   # the biaxial tests run this far past the expected peak
CONFINING_PA = (0.0, 1.0e6)
OVERBURDEN_M, SEED = 86.0, 1


def derive():
    """Write the ductile variant: tunnel_rock with rel_ductility x DUCTILITY_FACTOR."""
    base = load_material(BASE)
    variant = dataclasses.replace(
        base, name=DUCTILE,
        cpm=base.cpm.replace(rel_ductility=base.cpm.rel_ductility * DUCTILITY_FACTOR),
        achieved={},  # not calibrated: its strength is measured by this probe
        provenance={"derived_from": f"data/materials/{BASE}.json",
                    "change": f"cpm.rel_ductility x {DUCTILITY_FACTOR:g}",
                    "by": "studies/tunnel/ductility_probe.py derive",
                    "base_git_revision": base.provenance.get("git_revision")})
    path = save_material(variant)
    print(f"wrote {path}")


def biaxial(material_name: str):
    from yade_scripts.rock import labtests
    from yade_scripts.rock.calibration import CASES
    case = CASES[BASE]
    material = load_material(material_name)
    packing = case.packing(seed=SEED)
    rows = []
    started = time.time()
    for s3 in CONFINING_PA:
        loading = case.confined_loading(s3) if s3 > 0 else case.loading()
        loading = loading.replace(max_strain=STRAIN_CAP_OVER_EXPECTED * loading.expected_peak_strain,
                                  stop_fraction=0.01)
        if s3 == 0:
            loading = loading.replace(damping=case.confined_loading(CONFINING_PA[-1]).damping)
        t0 = time.time()
        r = labtests.run_test(packing, material.cpm, loading)
        tail = r.stress_axial_Pa[-max(3, len(r.stress_axial_Pa) // 50):]
        rows.append({"material": material_name, "sigma3_Pa": s3,
                     "peak_sigma1_Pa": r.peak_stress_Pa, "strain_at_peak": r.strain_at_peak,
                     "end_strain": float(r.strain_axial[-1]),
                     "residual_sigma1_Pa": float(np.mean(tail)),
                     "residual_over_peak": float(np.mean(tail)) / r.peak_stress_Pa,
                     "youngs_modulus_Pa": r.youngs_modulus_Pa, "steps": r.steps,
                     "wall_s": time.time() - t0})
        print(rows[-1], flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / f"biaxial_{material_name}.json",
               {"tests": rows, **provenance({"material": material_name, "seed": SEED,
                                             "strain_cap_over_expected":
                                                 STRAIN_CAP_OVER_EXPECTED},
                                            wall_time_s=time.time() - started)})


def grc():
    sys.path.insert(0, str(REPO / "studies" / "tunnel"))
    from grc_check import case_for  # the closed-form check's case, unchanged
    from yade_scripts.tunnel import study
    from yade_scripts.tunnel.run import run_case
    base = case_for(OVERBURDEN_M, SEED)
    case = base.replace(material=DUCTILE, name=f"{base.name}_{DUCTILE}")
    started = time.time()
    result = run_case(case, Progress(case.name))
    OUT.mkdir(parents=True, exist_ok=True)
    study.save_result(result, {"overburden_m": OVERBURDEN_M, "seed": SEED, "support": "none",
                               "study": "ductility_probe", "material": DUCTILE},
                      directory=OUT, raw_directory=OUT / "raw")
    print(f"{case.name}: {result.grc_points} ({time.time() - started:.0f} s)", flush=True)


def collect():
    import json
    from yade_scripts.tunnel import readings, study
    rock = load_material(BASE)
    rows = []
    for name in (BASE, DUCTILE):
        f = OUT / f"biaxial_{name}.json"
        if f.exists():
            for t in json.loads(f.read_text())["tests"]:
                rows.append({"part": "biaxial", "material": name,
                             "sigma3_MPa": t["sigma3_Pa"] / 1e6,
                             "peak_sigma1_MPa": t["peak_sigma1_Pa"] / 1e6,
                             "residual_over_peak": t["residual_over_peak"],
                             "end_strain_over_peak_strain": t["end_strain"] / t["strain_at_peak"]})
    cases = [(BASE, study.CASES_DIR / f"grc_ob{OVERBURDEN_M:g}_s{SEED}.json"),
             (DUCTILE, OUT / f"grc_ob{OVERBURDEN_M:g}_s{SEED}_{DUCTILE}.json")]
    for name, f in cases:
        if not f.exists():
            continue
        data = json.loads(f.read_text())
        sr = data["stages"]["support_and_release"]
        wall = study.case_wall(data)
        for pt in readings.against_closed_form(data, rock):
            rows.append({"part": "grc_86m", "material": name, **pt,
                         "final_converged": sr["final_converged"],
                         "final_wall_speed_m_per_s": sr["final_wall_speed_m_per_s"],
                         "cracked_radius_m": data["summary"].get("cracked_radius_m"),
                         "wall_max_m": wall["max_wall_inward_m"],
                         "git_revision": data["git_revision"]})
    t = pd.DataFrame(rows)
    write_csv(REPO / "results" / "tunnel" / "ductility_probe.csv", t)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args == ["derive"]:
        derive()
    elif args[:1] == ["biaxial"] and len(args) == 2:
        biaxial(args[1])
    elif args == ["grc"]:
        grc()
    elif args == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
