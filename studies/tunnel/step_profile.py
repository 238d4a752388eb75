"""Where a tunnel case's time goes within one step (issue 10 item 7: the one-case-in-5-minutes
goal is missed; the tunnel README says which stages take the steps, this says what a step
costs and which engine spends it).

Method. The basic case's ground (saved state of a packing seed, as every case loads it),
excavated, at release lambda = 0.3 (where the bolts go in): STEPS steps timed with YADE's
engine timers (``O.timingEnabled``), unsupported; then the case's 7 PIM bolts installed
(``tunnel.bolting.install``, as the case does) and STEPS steps timed again. Nothing else
should run on the machine (the shares hold under load, the milliseconds do not; the
output records how many other YADE processes were running).

Run:    yade-double -n -j1 -x studies/tunnel/step_profile.py [SEED]     (default seed 1;
        the ground is built first if it is not saved, about 10 min)
Writes: results/tunnel/step_profile.csv (scene, engine, seconds_per_step, share, bodies,
        interactions, real_interactions, dt_s, steps) and step_profile_provenance.json.
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.guards import stable_timestep_s  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import bolting, excavation, study  # noqa: E402
from yade_scripts.tunnel import ground as ground_stage  # noqa: E402

STEPS = 1000
WARMUP_STEPS = 100
LAMBDA = 0.3
OUT = REPO / "results" / "tunnel"


def timed(scene: str, steps: int) -> list:
    """Rows (one per engine, then the step's total) of ``steps`` timed steps."""
    from yade import O
    O.run(WARMUP_STEPS, True)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    started = time.perf_counter()
    O.run(steps, True)
    elapsed = time.perf_counter() - started
    O.timingEnabled = False
    common = {"scene": scene, "bodies": len(O.bodies), "interactions": len(O.interactions),
              "real_interactions": sum(1 for i in O.interactions if i.isReal),
              "dt_s": O.dt, "steps": steps}
    rows = [dict(common, engine=e.label or type(e).__name__,
                 seconds_per_step=e.execTime * 1e-9 / steps,
                 share=e.execTime * 1e-9 / elapsed) for e in O.engines]
    rows.append(dict(common, engine="step (wall clock)", seconds_per_step=elapsed / steps,
                     share=1.0))
    return rows


def other_yade_processes() -> int:
    # YADE processes are python3 running /usr/bin/yade-double (shells that start them do not
    # count); this one is among them.
    out = subprocess.run(["pgrep", "-c", "-f", "python3[.0-9]* /usr/bin/yade-double"],
                         capture_output=True, text=True)
    return max(0, int(out.stdout.strip() or 0) - 1)


def main(seed: int):
    from yade import O
    row = next(r for r in study.read_table(REPO / "studies" / "tunnel" / "support.table")
               if r["support"] == "bolts" and int(r["seed"]) == seed)
    case = study.case_from_row(row)
    others = other_yade_processes()
    g = ground_stage.ground(case, Progress(f"ground seed {seed}"))
    O.dt = stable_timestep_s(None, case.control.timestep_safety)
    opening = excavation.excavate(case, g)
    opening.set_release(LAMBDA)
    rows = timed("unsupported", STEPS)
    bolting.install(case, g, opening, opening.rock_ids)
    rows += timed(f"{case.bolts.count} PIM bolts", STEPS)
    table = pd.DataFrame(rows)[["scene", "engine", "seconds_per_step", "share", "bodies",
                                "interactions", "real_interactions", "dt_s", "steps"]]
    write_csv(OUT / "step_profile.csv", table)
    write_json(OUT / "step_profile_provenance.json", provenance(
        {"case": case.name, "lambda": LAMBDA, "steps": STEPS, "warmup_steps": WARMUP_STEPS,
         "other_yade_processes_at_start": others}, seed=seed))
    print(table.to_string(index=False))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
