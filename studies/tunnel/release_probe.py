"""Is the closed-form check's failure at zero support the release's rate? (issue 10, item 3)

Why. Released at the study's rate (12 s per unit lambda), no unsupported case of the
closed-form check (grc_check.py) comes to rest at zero support, and each reads 2.3-4.5
times the Mohr-Coulomb closed form's convergence. The reason given so far is the rock's
brittleness (results/tunnel/README.md). But the basic bolted case of the tunnel study,
released four times as slowly (48 s per unit lambda), settled where at 12 and 24 s its
crown caved: a wall that is unloaded faster than the broken ring can rearrange may be
carried past an equilibrium it would have found. This probe asks the closed-form check
itself, where the answer has a closed form to be read against.

Method. The closed-form check's 86 m case at seed 1 (grc_check.case_for: hydrostatic p0,
no gravity, the same stages, settling rule and budget), every parameter kept but the
release time per unit lambda, 48 s; beside the stored case at 12 s
(results/tunnel/cases/grc_ob86_s1.json). Measured: the mean wall convergence at each
stage over the closed form at the same support pressure, whether the last stage comes to
rest, the wall maximum and the cracked radius.

Run:  yade-double -n -j1 -x studies/tunnel/release_probe.py run
      yade-double -n -j1 -x studies/tunnel/release_probe.py collect
Outputs: results/tunnel/release_probe/<case>.json (with provenance; raw fields not
committed), results/tunnel/release_probe.csv.
"""
import dataclasses
import json
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402

OVERBURDEN_M, SEED = 86.0, 1
RELEASE_TIMES_S = (48.0,)
OUT = REPO / "results" / "tunnel" / "release_probe"


def case_for(release_time_s: float):
    sys.path.insert(0, str(REPO / "studies" / "tunnel"))
    from grc_check import case_for as grc_case  # the closed-form check's case, unchanged
    base = grc_case(OVERBURDEN_M, SEED)
    return base.replace(name=f"{base.name}_rel{release_time_s:g}",
                        control=dataclasses.replace(base.control,
                                                    release_time_per_unit_s=release_time_s))


def run():
    from yade_scripts.tunnel import study
    from yade_scripts.tunnel.run import run_case
    for release_time_s in RELEASE_TIMES_S:
        case = case_for(release_time_s)
        started = time.time()
        result = run_case(case, Progress(case.name))
        study.save_result(result, {"overburden_m": OVERBURDEN_M, "seed": SEED, "support": "none",
                                   "study": "release_probe", "release_time_s": release_time_s},
                          directory=OUT, raw_directory=OUT / "raw")
        print(f"{case.name}: {result.grc_points} ({time.time() - started:.0f} s)", flush=True)


def collect():
    from yade_scripts.rock.materials import load_material
    from yade_scripts.tunnel import readings, study
    rock = load_material("tunnel_rock")
    cases = [(12.0, study.CASES_DIR / f"grc_ob{OVERBURDEN_M:g}_s{SEED}.json")]
    cases += [(t, OUT / f"{case_for(t).name}.json") for t in RELEASE_TIMES_S]
    rows = []
    for release_time_s, f in cases:
        if not f.exists():
            continue
        data = json.loads(f.read_text())
        final = data["stages"]["support_and_release"]
        wall = study.case_wall(data)
        for pt in readings.against_closed_form(data, rock):
            rows.append({"release_time_s": release_time_s, **pt,
                         "final_settled": wall["settled"],
                         "final_wall_speed_m_per_s": final["final_wall_speed_m_per_s"],
                         "final_steps": final["final_equilibrium_steps"],
                         "wall_max_m": wall["max_wall_inward_m"],
                         "cracked_radius_m": data["summary"].get("cracked_radius_m"),
                         "wall_s": data["stages"]["total"]["wall_s"],
                         "git_revision": data["git_revision"]})
    t = pd.DataFrame(rows)
    write_csv(REPO / "results" / "tunnel" / "release_probe.csv", t)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args == ["run"]:
        run()
    elif args == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
