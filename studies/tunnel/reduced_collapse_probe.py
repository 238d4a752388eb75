"""Does the reduced tunnel's crown hold at full release, and does it depend on the bolts or
on the packing? (issue 10, item 9: the three reduced-scene checks that fail since the
ground is built in process)

Why. make demo (seed 1) reads a bolted crown that fell 12.8 m in the final settling while
the unsupported crown held at 0.085 m; the tests read the bolted crown at lambda = 1 0.080
m against the unsupported 0.078 m. If the reduced scene is at the edge of collapse at full
release, whether a crown holds is the packing's lottery and not the bolts' effect, and a
test of the bolts' effect on this scene tests the lottery.

Method. The quick preset (yade_scripts/tunnel/presets.py: 80 m domain, 2 m particles, a
16 m tunnel 24 m deep, five 5 m bolts at lambda = 0.3), unsupported and bolted, at packing
seeds 1-3, each on its ground built in the process (tunnel/ground.py). Read: the crown and
perimeter mean along the release at lambda 0.3, 0.6, 0.9 and 1 (readings.release_at), and
the final state's wall (wall.geometric_wall: its maximum, crown, detached grains) and the
steps the final settling took.

Run:  yade-double -n -j1 -x studies/tunnel/reduced_collapse_probe.py   (about 6 minutes)
Writes results/tunnel/reduced_collapse_probe.csv and its _provenance.json (written, then
renamed).
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import wall  # noqa: E402
from yade_scripts.tunnel.presets import QUICK_BOLTS, QUICK_GEOMETRY, quick_case  # noqa: E402
from yade_scripts.tunnel.readings import release_at  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

OUT = REPO / "results" / "tunnel"
SEEDS = (1, 2, 3)
LAMBDAS = (0.3, 0.6, 0.9, 1.0)
SUPPORTS = {"none": None, "bolts": QUICK_BOLTS}


def run_one(seed: int, support: str) -> dict:
    from yade import O
    case = quick_case(name=f"reduced_{support}_s{seed}", bolts=SUPPORTS[support],
                      geometry=dataclasses.replace(QUICK_GEOMETRY, seed=seed))
    result = run_case(case, Progress(case.name))
    O.reset()
    p = result.perimeter
    w = wall.geometric_wall(p["angle_deg"], p["inward_m"], case.geometry.mean_diameter_m)
    row = {"seed": seed, "support": support}
    for lam in LAMBDAS:
        r = release_at({"release_curve": result.release_curve, "name": case.name}, lam)
        row[f"crown_at_{lam:g}_m"] = r["crown_inward_m"]
        row[f"mean_at_{lam:g}_m"] = r["mean_inward_m"]
    final = result.stages["support_and_release"]
    row.update({"final_wall_max_m": w["max_wall_inward_m"], "final_crown_wall_m": w["crown_wall_m"],
                "detached": w["detached"], "final_settling_steps": final["final_equilibrium_steps"],
                "final_converged": final["final_converged"],
                "max_bolt_force_N": result.summary.get("max_bolt_force_N", 0.0),
                "wall_s": result.stages["total"]["wall_s"]})
    print(row, flush=True)
    return row


def main():
    started = time.time()
    rows = [run_one(seed, support) for seed in SEEDS for support in SUPPORTS]
    write_csv(OUT / "reduced_collapse_probe.csv", rows)
    write_json(OUT / "reduced_collapse_probe_provenance.json",
               provenance({"preset": "yade_scripts/tunnel/presets.py", "seeds": list(SEEDS),
                           "lambdas": list(LAMBDAS)}, wall_time_s=time.time() - started))


if __name__ == "__main__":
    main()
