"""Is the tunnel's time step stable, and does the answer depend on it? (issue 10, items 2 and 7)

Why. Every tunnel case runs at half the scene's stable limit (``StageControl.timestep_safety``
0.5, the limit from every stiffness in the scene: the rock's P-wave step, the PIM
interface's, the rigid bolt's mass rule; ``common.guards``). Nothing has yet shown that
this step is small enough (the answer should not move when it is halved), nor how much
larger it could be (a case is 31,000-40,000 steps, and the 5-minute goal of item 7 needs
fewer). The reduced scene of ``make demo`` asks it cheaply. The ground's ramp takes one
simulated time at every step (``tunnel.ground.ramp_steps``: 4000 steps at the default,
8000 at half of it), so a change of step changes the step and nothing else. (The full
scene asks it too, in studies/tunnel/timestep.table; when the ramp was 4000 steps at
any step, half the step loaded in half the time, and at 86 m that ran away,
results/tunnel/README.md.)

Method.
  The reduced tunnel (``tunnel.presets``: 80 m domain of tunnel_rock at 2 m particles,
  16 m tunnel 24 m deep, 5 rigid bolts of 5 m, release at 8 s per unit lambda, in time),
  unsupported and bolted, seed 1, at safety 0.25, 0.5 (the study's), 0.8 and 0.95. Every
  other parameter is the preset's; the ground is rebuilt at each step (its cache key
  holds the safety). Measured: the crown's and the mean wall's inward displacement at
  lambda 0.6, 0.9 and 1 (the release curve, the same path at the same rate in time),
  the final wall maximum and state, the steps and the wall time; a run that the energy
  watch stops, or that does not reach a stage's equilibrium within its budget, is
  recorded as that failure with its step.
  The claim is checked against the 0.25 run (the smallest step): a step is good enough
  where its crown at lambda 1 is within 2% of it.

Run:  yade-double -n -j1 -x studies/tunnel/timestep_probe.py run [safety ...]
      yade-double -n -j1 -x studies/tunnel/timestep_probe.py collect
Outputs: results/tunnel/timestep_probe/<case>.json (each run, with provenance; raw fields
in results/tunnel/raw/, not committed), results/tunnel/timestep_probe.csv.
"""
import dataclasses
import json
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

SAFETIES = (0.25, 0.5, 0.8, 0.95)
REFERENCE_SAFETY = 0.25
LAMBDAS = (0.6, 0.9, 1.0)
OUT = REPO / "results" / "tunnel" / "timestep_probe"


def case_for(safety: float, bolted: bool):
    from yade_scripts.tunnel.presets import QUICK_BOLTS, QUICK_CONTROL, quick_case
    support = "bolts" if bolted else "none"
    return quick_case(name=f"reduced_{support}_safety{safety:g}",
                      control=dataclasses.replace(QUICK_CONTROL, timestep_safety=safety),
                      bolts=QUICK_BOLTS if bolted else None)


def run(safeties):
    """Each safety unsupported then bolted. A run that the energy watch stops, or whose
    stage does not reach its equilibrium within its budget, is stored as that failure
    (with its step); when the ground itself failed, the bolted case (the same ground) is
    stored with the same failure, not run again."""
    from yade import O
    from yade_scripts.common.equilibrium import NotInEquilibrium
    from yade_scripts.common.guards import RunawayError
    from yade_scripts.tunnel import study
    from yade_scripts.tunnel.run import run_case
    OUT.mkdir(parents=True, exist_ok=True)
    for safety in safeties:
        ground_failure = None
        for bolted in (False, True):
            case = case_for(safety, bolted)
            row = {"study": "timestep_probe", "support": "bolts" if bolted else "none",
                   "timestep_safety": safety, "seed": case.geometry.seed}
            started = time.time()
            failure, step = ground_failure, None
            if failure is None:
                try:
                    result = run_case(case, Progress(case.name))
                except (RunawayError, NotInEquilibrium) as e:
                    failure, step = f"{type(e).__name__}: {e}", int(O.iter)
                    if "stage 1" in str(e):
                        ground_failure = failure
            if failure is not None:
                write_json(OUT / f"{case.name}.json", {
                    "name": case.name, "row": row, "failure": failure, "iter": step,
                    **provenance(study._jsonable(dataclasses.asdict(case)),
                                 seed=case.geometry.seed, wall_time_s=time.time() - started)})
                print(f"{case.name}: failed at step {step}: {failure}", flush=True)
                O.reset()
                continue
            study.save_result(result, row, directory=OUT)
            O.reset()
            print(f"{case.name}: {result.summary} ({time.time() - started:.0f} s)", flush=True)


def collect():
    from yade_scripts.tunnel import readings, study
    rows = []
    for f in sorted(OUT.glob("*.json")):
        data = json.loads(f.read_text())
        row = {"case": data["name"], "support": data["row"]["support"],
               "timestep_safety": data["row"]["timestep_safety"],
               "git_revision": data.get("git_revision")}
        if "failure" in data:
            at = f" at step {data['iter']}" if data["iter"] is not None else ""
            rows.append({**row, "final_state": f"failed{at}: {data['failure']}"})
            continue
        for lam in LAMBDAS:
            r = readings.release_at(data, lam)
            row[f"crown_at_{lam:g}_m"] = r["crown_inward_m"]
            row[f"mean_at_{lam:g}_m"] = r["mean_inward_m"]
        wall = study.case_wall(data)
        final = data["stages"]["support_and_release"]
        row.update({"dt_s": data["stages"]["total"]["dt_s"],
                    "wall_max_m": wall["max_wall_inward_m"],
                    "final_state": "settled" if wall["settled"] else
                    f"moving, {1e3 * final['final_wall_speed_m_per_s']:.0f} mm/s",
                    "steps": data["stages"]["total"]["steps"],
                    "wall_s": data["stages"]["total"]["wall_s"]})
        rows.append(row)
    t = pd.DataFrame(rows)
    for support, group in t.groupby("support"):
        ref = group[group["timestep_safety"] == REFERENCE_SAFETY]
        if ref.empty or "crown_at_1_m" not in ref:
            continue
        for lam in LAMBDAS:
            c = f"crown_at_{lam:g}_m"
            t.loc[group.index, f"crown_at_{lam:g}_vs_reference"] = \
                group[c] / float(ref[c].iloc[0]) - 1.0
    t = t.sort_values(["support", "timestep_safety"])
    write_csv(REPO / "results" / "tunnel" / "timestep_probe.csv", t)
    write_json(REPO / "results" / "tunnel" / "timestep_probe_provenance.json",
               provenance({"cases": list(t["case"]), "reference_safety": REFERENCE_SAFETY}))
    with pd.option_context("display.width", 220, "display.max_columns", 30):
        print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["run"]:
        run([float(a) for a in args[1:]] or SAFETIES)
    elif args == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
