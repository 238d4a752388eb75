"""Tunnel study with bolt systems (Weng et al., figures 10 to 16).

Conventions. 2D slab of spheres in z = 0, thickness t = the rock's mean particle
diameter (yade_scripts/common/conventions.py); angles from +x, counter-clockwise (crown 90
deg); inward displacement towards the tunnel centre, positive, measured from the
geostatic state; bolt forces are those of the slab's 2D bolt, in N
(yade_scripts/tunnel/parameters.py).

Method.
  Ground. A 200 m wide, 192 m deep domain (Table 2) of the calibrated sandstone
  (data/materials/tunnel_rock.json: E, nu, c, phi of the design report, c and phi over
  0-3 MPa of confinement), about 11,000 particles of 1.9 m mean diameter: the
  brief's reading of the paper's "11,000 balls of 1 m" (a dense packing of 11,000 disks in
  the domain needs a mean radius near 1 m). The particles' density makes the slab weigh
  2600 kg/m^3. Base fixed, sides on rollers, surface free.
  Stage 1, geostatic: gravity ramped on, cycled until the unbalanced-force ratio is below
  1e-3 and the vertical stress at mid-depth (from the contact forces) is within 5% of
  rho g h; K0 = sigma_h / sigma_v is measured, not imposed. One state per packing seed:
  a case run alone builds it (deterministic, so the same for every case of the seed);
  `make tunnel` builds it once per seed and forks every case of that seed from it
  (studies/tunnel/shared_ground.py).
  Stage 2, excavation: the 20 m circle, crown at the overburden below the settled surface;
  the particles inside removed and their loads on the perimeter particles replaced by
  forces released as (1 - lambda) while lambda goes from 0 at 12 s per unit, to
  lambda_install (0.3: bolts at the face, yade_scripts/tunnel/parameters.LAMBDA_INSTALL),
  then cycled until the unbalanced-force ratio is below 1e-2 (an unsupported case pauses
  at its row's lambda_install too, so that each bolted case has a reference on its path).
  Stage 3, bolts: 7 radial bolts, 8 m, 0.3 m balls (Table 2 body and interface), spread
  evenly over the crown and sidewalls from -15 to 195 deg whatever their number, laid from
  the wall into the rock, coupled by the PIM; a 2D bolt stands for a row of bolts at 1 m
  out-of-plane spacing (the paper's reading). Time step: each bolt is one rigid clump of
  its balls (Table 2's bolt is too stiff for any step near the rock's, and axially close to
  rigid), as light as its interface allows at the rock's step, weightless; the bolt mass
  study (factor 1/4 at half the step, 4) shows what the mass does, and the bolt stiffness
  study runs the chain of bonded balls with its stiffness capped (1/3, 1, 3, 9 times
  1.6e10 N/m per m) instead (yade_scripts/tunnel/bolting.py).
  Release to lambda = 1, then cycled until the section settles (the same criterion and
  budget for every case, yade_scripts/tunnel/settling.py): the rock mass's
  unbalanced-force ratio below 1e-3, the wall's speed (sector medians every 15 deg,
  detached grains left out, over 2.5 s) below 0.5 mm/s, and the bolts' ratio below
  1e-3; a case that has not settled after 25 s of simulated time (about 19,600
  steps unsupported, 24,100 bolted: the budget is in time, so the bolts' smaller time step
  does not cut it) is measured there and reported as still moving, with its wall speed.
Measured: inward displacement of the perimeter particles against angle (max, mean,
  crown, sidewalls), deformation pattern, cracks (tensile and shear), axial force and
  interface slip along every bolt, the stress release curve.
Studies (one yade-batch table each, studies/tunnel/<study>.table): support (none, basic),
  shallow (none, basic at 30 m overburden: a cover under which the ground may stand, to
  see the bolts act on a wall that settles),
  bolt length 6-14 m, number 7-13, overburden 70-120 m (bolted and unsupported),
  interface friction 0.5-1.83, normal stiffness 1e8-9e9 N/m^3, shear stiffness 1e7-9e7
  N/m^3, lambda_install 0-0.9; the time-step means: the bolt mass factor, and the
  bonded bolt's stiffness cap; the release rate (12 and 24 s per unit lambda: quasi-static?); the
  resolution (1.9 m and 1 m particles, about 11,000 and 44,000); the time step (0.25, 0.5
  and 0.8 of the scene's stable limit, unsupported and basic: is half the limit small
  enough, and would 0.8 do?). The basic and unsupported cases and each study's lowest and highest value
  run at seeds 1-3; the lambda_install study has an unsupported case paused at each
  lambda_install, the reference of the bolts installed there.

Run the tables: yade-double -n -j1 -x studies/tunnel/shared_ground.py length number ...
               (each seed's ground once, its cases forked from it; what `make tunnel` does)
one table:     yade-batch -j2 studies/tunnel/length.table studies/tunnel/tunnel.py
its cases in turn: yade-double -n -j1 -x studies/tunnel/tunnel.py run length [--vtk] [--rerun]
the ground of seeds (stage 1, before a batch): ... tunnel.py ground 1 2 3
collect:       yade-double -n -j1 -x studies/tunnel/tunnel.py collect
Outputs: results/tunnel/cases/<case>.json (each case), summary.csv, perimeter.csv (inward
displacement against angle, every case), <study>.png,
<case>_*.png for the basic and unsupported cases; results/tunnel/raw/ (not committed).
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance, stale_reason  # noqa: E402
from yade_scripts.tunnel import figures, study  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

TABLES = REPO / "studies" / "tunnel"
STUDIES = {
    # study: (table column it varies, unit, legend title)
    "support": ("support", "", "support"),
    "shallow": ("support", "", "support at 30 m overburden"),
    "length": ("length_m", "m", "bolt length"),
    "number": ("n_bolts", "-", "number of bolts"),
    "overburden": ("overburden_m", "m", "overburden"),
    "friction": ("mu", "-", "interface friction"),
    "normal_stiffness": ("kn", "N/m^3", "interface normal stiffness"),
    "shear_stiffness": ("ks", "N/m^3", "interface shear stiffness"),
    "lambda_install": ("lambda_install", "-", "release at installation"),
    "bolt_mass": ("bolt_mass_factor", "-", "bolt mass scaling factor"),
    "bolt_stiffness": ("bolt_stiffness_cap", "N/m per m", "bolt contact stiffness cap"),
    "release_rate": ("release_time_s", "s", "release time per unit lambda"),
    "resolution": ("mean_diameter_m", "m", "mean particle diameter (0: 1.9 m)"),
    "timestep": ("timestep_safety", "-", "time step over its stable limit"),
}
KEY_CASES = ("support", "shallow")
"""Studies whose cases get their own figures (deformation, cracks, bolts)."""


def run_row(row: dict, vtk=False, rerun=False):
    case = study.case_from_row(row)
    reason = stale_reason(study.CASES_DIR / f"{case.name}.json")
    if reason is None and not rerun:
        print(f"{case.name}: stored and up to date, skipped", flush=True)
        return
    print(f"{case.name}: running ({reason or 'rerun asked'})", flush=True)
    started = time.time()
    prefix = study.RAW_DIR / case.name if vtk else None
    result = run_case(case, Progress(case.name), vtk_prefix=prefix)
    study.save_result(result, row)
    print(f"{case.name}: {result.summary} ({time.time() - started:.0f} s)", flush=True)


def collect():
    """summary.csv and the figures, from every stored case the tables name."""
    import numpy as np
    rows, used, perimeter = [], [], {}
    for name, (column, unit, title) in STUDIES.items():
        table = TABLES / f"{name}.table"
        if not table.exists():
            continue
        series = {}
        for row in study.read_table(table):
            data = study.load_result(study.case_name(row))
            if data is None:
                continue
            used.append(data)
            rows.append(study.summary_row(name, data))
            perimeter[data["name"]] = study.perimeter_rows(data)
            # Bolted and unsupported rows of a study (e.g. its references): one series each.
            label = row["support"] if column != "support" else ""
            value = row[column]
            group = series.setdefault(label, {})
            group.setdefault(value, []).append(data)
        if series:
            figures.study_figure(name, title, unit, {
                label: [(v, sorted(ds, key=lambda d: d["summary"]["seed"]))
                        for v, ds in values.items()] for label, values in series.items()},
                study.OUT / f"{name}.png")
        if name in KEY_CASES:
            for values in series.values():
                for ds in values.values():
                    for d in ds:
                        if d["summary"]["seed"] == 1:
                            raw = study.RAW_DIR / f"{d['name']}.npz"
                            figures.case_figures(d, np.load(raw, allow_pickle=False)
                                                 if raw.exists() else None, study.OUT)
    import pandas as pd
    table = pd.DataFrame(rows)
    if table.empty:
        print("no stored tunnel cases")
        return
    table = table[study.SUMMARY_COLUMNS + [c for c in study.EXTRA_COLUMNS if c in table]]
    write_csv(study.OUT / "summary.csv", table)
    write_csv(study.OUT / "perimeter.csv", pd.DataFrame(
        [r for name in sorted(perimeter) for r in perimeter[name]]))
    write_json(study.OUT / "summary_provenance.json", provenance(
        {"cases": sorted({d["name"] for d in used}),
         "revisions": sorted({str(d.get("git_revision")) for d in used})}))
    print(table.to_string(index=False))


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(study="support", support="bolts", n_bolts=7, length_m=8.0,
                                  overburden_m=86.0, mu=0.83, kn=2e8, ks=9e7,
                                  lambda_install=0.3, seed=1, bolt_mass_factor=1.0,
                                  bolt_stiffness_cap=1.6e10, release_time_s=12.0,
                                  mean_diameter_m=0.0, bolt_model="rigid",
                                  **study.OPTIONAL_COLUMNS, noTableOk=False)
        from yade.params import table as p
        run_row({c: getattr(p, c) for c in [*study.COLUMNS, *study.OPTIONAL_COLUMNS]},
                vtk="--vtk" in argv)
        return
    if argv and argv[0] == "run":
        for row in study.read_table(TABLES / f"{argv[1]}.table"):
            run_row(row, vtk="--vtk" in argv, rerun="--rerun" in argv)
        return
    if argv and argv[0] == "ground":
        # Stage 1 of a packing seed, built and saved before a batch whose jobs share it.
        from yade_scripts.tunnel.ground import ground
        for seed in argv[1:] or ["1"]:
            row = dict(study.read_table(TABLES / "support.table")[0], seed=int(seed))
            g = ground(study.case_from_row(row), Progress(f"ground seed {seed}"))
            print(f"ground of seed {seed}:", {k: v for k, v in g.record.items()
                                               if k not in ("history", "profile")}, flush=True)
        return
    collect()


if __name__ == "__main__":
    main(sys.argv[1:])
