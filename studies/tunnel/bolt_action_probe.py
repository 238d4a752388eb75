"""Which action of a bolt moves the reduced tunnel's wall: its axial grip, its transverse
push, or its bending stiffness? (issue 10: the bolts' effect on the reduced scene)

Why. On the reduced scene (reduced_collapse_probe.py) the rigid bolts of the default
model raised the crown's convergence at seed 2 by 22% at lambda 0.6 and doubled the
perimeter mean, against the unsupported case on the same ground. A bolt at rest takes
energy from the rock (measured: the interface did -40 kJ of work on the bodies at seed 2),
so this is not a bolt that pushes by itself; but a rigid clump is rigid in bending as
well as along its axis, and its interface acts across the bolt (the normal springs, in the
plane) as well as along it (the shear springs).

Method. The quick preset (yade_scripts/tunnel/presets.py), seeds 1-3, each case on its
ground built in its process, five bolt variants against no support:
  * rigid: the default (one clump per bolt, Table 2's interface);
  * rigid, transverse weak: the interface normal stiffness / 100, so the bolt barely
    pushes across its axis; 1 MPa of interface cohesion keeps its axial grip, which would
    otherwise go with the normal force (Mohr-Coulomb);
  * rigid, axial weak: the interface shear stiffness / 100 (the transverse push alone);
  * bonded: the chain of bonded balls (parameters.BOLT_MODELS), which bends;
  * none.
Read: the crown and perimeter mean at lambda 0.6, 0.9 and 1 (readings.release_at), the
cracks and the largest bolt force; each against none at the same seed.

Run:  yade-double -n -j1 -x studies/tunnel/bolt_action_probe.py [SEED ...]  (about 10 min a seed)
Writes results/tunnel/bolt_action_probe.csv and its _provenance.json (written, then
renamed; the seeds already in the CSV from the same revision are kept).
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, git_revision, provenance  # noqa: E402
from yade_scripts.tunnel.presets import QUICK_BOLTS, QUICK_GEOMETRY, quick_case  # noqa: E402
from yade_scripts.tunnel.readings import release_at  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

OUT = REPO / "results" / "tunnel"
CSV = OUT / "bolt_action_probe.csv"
LAMBDAS = (0.6, 0.9, 1.0)
WEAK = 100.0                 # the factor a weakened stiffness is divided by (-)
GRIP_COHESION_PA = 1e6       # keeps the axial grip of the transversely weak bolt (Pa)


def variants() -> dict:
    """Bolt variant name -> the BoltPattern (None: no support)."""
    i0 = QUICK_BOLTS.interface
    return {
        "none": None,
        "rigid": QUICK_BOLTS,
        "rigid_transverse_weak": dataclasses.replace(QUICK_BOLTS, interface=dataclasses.replace(
            i0, normal_stiffness_N_per_m3=i0.normal_stiffness_N_per_m3 / WEAK,
            cohesion_Pa=GRIP_COHESION_PA)),
        "rigid_axial_weak": dataclasses.replace(QUICK_BOLTS, interface=dataclasses.replace(
            i0, shear_stiffness_N_per_m3=i0.shear_stiffness_N_per_m3 / WEAK)),
        "bonded": dataclasses.replace(QUICK_BOLTS, model="bonded"),
    }


def run_one(seed: int, name: str, bolts) -> dict:
    from yade import O
    case = quick_case(name=f"bolt_action_{name}_s{seed}", bolts=bolts,
                      geometry=dataclasses.replace(QUICK_GEOMETRY, seed=seed))
    result = run_case(case, Progress(case.name))
    O.reset()
    curve = {"release_curve": result.release_curve, "name": case.name}
    row = {"seed": seed, "variant": name}
    for lam in LAMBDAS:
        r = release_at(curve, lam)
        row[f"crown_at_{lam:g}_m"] = r["crown_inward_m"]
        row[f"mean_at_{lam:g}_m"] = r["mean_inward_m"]
    row.update({"cracks": result.summary["cracks"],
                "max_bolt_force_N": result.summary.get("max_bolt_force_N", 0.0),
                "dt_s": result.stages["total"]["dt_s"],
                "wall_s": result.stages["total"]["wall_s"]})
    print(row, flush=True)
    return row


def against_none(rows: list) -> list:
    """Each row with its crown and mean relative to none at the same seed (-)."""
    ref = {r["seed"]: r for r in rows if r["variant"] == "none"}
    for r in rows:
        base = ref.get(r["seed"])
        for lam in LAMBDAS:
            for q in ("crown", "mean"):
                key = f"{q}_at_{lam:g}_m"
                r[f"{q}_change_at_{lam:g}"] = (r[key] / base[key] - 1.0) if base else float("nan")
    return rows


def main(seeds):
    started = time.time()
    kept = []
    if CSV.exists():
        old = pd.read_csv(CSV)
        if "git_revision" in old and (old["git_revision"] == git_revision()).all():
            kept = [r for r in old.to_dict("records") if int(r["seed"]) not in seeds]
    rows = [r for r in kept]
    for seed in seeds:
        rows += [dict(run_one(seed, name, bolts), git_revision=git_revision())
                 for name, bolts in variants().items()]
    rows = against_none(sorted(rows, key=lambda r: (r["seed"], list(variants()).index(r["variant"]))))
    write_csv(CSV, rows)
    write_json(OUT / "bolt_action_probe_provenance.json",
               provenance({"preset": "yade_scripts/tunnel/presets.py", "variants": list(variants()),
                           "weak_factor": WEAK, "grip_cohesion_Pa": GRIP_COHESION_PA,
                           "seeds": sorted({int(r["seed"]) for r in rows})},
                          wall_time_s=time.time() - started))


if __name__ == "__main__":
    main([int(s) for s in sys.argv[1:]] or [1, 2, 3])
