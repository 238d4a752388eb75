"""Does a ground settled for the same simulated time remove the time step's effect?
(issue 10, item 2: the time step on the full scene)

Why. At a quarter of the stable step the basic case's crown reads 12.6 / 19.9 / 23.3%
above the study's half step at lambda 0.6 / 0.9 / 1 (step_ground_probe.csv), and most of
it follows the ground: the 0.5 step on the ground built at 0.25 already reads +9.6 / +7.0
/ +2.8% (+112% at lambda 0.1), where half the step on the 0.5 ground reads -0.1 / +0.9 /
-2.1%. The ground's gravity ramp is defined in time (``tunnel.ground.ramp_steps``) but its
settling after the ramp is checked in steps: ``StageControl.geostatic`` runs at least
5,000 steps, checking every 1,000, and both grounds stop at that minimum, so the 0.25
ground settled 8.3 s against 11.5 s (unbalanced-force ratio 4.1e-4 against 9.3e-5). The
release pause's criterion (``stage_equilibrium``) is checked in steps too.

Method. The basic case of seed 1 (support.table's row, everything else as in
studies/tunnel/tunnel.py) at 0.25 of the stable step, with every criterion that counts
steps scaled by 0.5 / 0.25 = 2 (the geostatic stage's minimum, check interval and
limit; the release pause's check interval and limit), so that each runs the simulated
time it runs at the study's step; the final settling is in time already. Compared, record
for record along the release, with the study's case at 0.5 (support.table, seed 1) and
with the 0.25 case whose criteria count steps (timestep.table). If the ground's settling
time is the cause, this run lands within a few percent of the 0.5 case. No tunnel code
changes: the criteria are the case's own parameters (``TunnelCase.control``).

Run:     yade-double -n -j1 -x studies/tunnel/settle_time_probe.py run SUPPORT
         (SUPPORT: bolts or none)
collect: yade-double -n -j1 -x studies/tunnel/settle_time_probe.py collect
Writes results/tunnel/settle_time_probe/<name>.json (raw fields in results/tunnel/raw/,
not committed), then results/tunnel/settle_time_probe.csv (per run: how long the ground
settled, its ratio and stress, and the crown and perimeter mean at lambda 0.1 to 1 against
the 0.5 case).
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.tunnel import study  # noqa: E402
from yade_scripts.tunnel.parameters import StageControl  # noqa: E402
from yade_scripts.tunnel.readings import release_against  # noqa: E402

OUT = REPO / "results" / "tunnel"
CASES = OUT / "settle_time_probe"
STUDY_SAFETY = StageControl().timestep_safety     # 0.5, the studies' step
PROBE_SAFETY = 0.25
LAMBDAS = (0.1, 0.3, 0.6, 0.9, 1.0)
PREFIX = "settle_in_time"


def basic_row(support: str, safety: float) -> dict:
    """support.table's row of seed 1 for this support at this safety factor (-)."""
    row = next(r for r in study.read_table(REPO / "studies" / "tunnel" / "support.table")
               if r["support"] == support and int(r["seed"]) == 1)
    if safety == STUDY_SAFETY:
        return row
    return dict(row, study="timestep", timestep_safety=float(safety))


def criteria_in_time(control: StageControl, factor: float) -> StageControl:
    """The control with every criterion that counts steps scaled by factor (-): the same
    simulated time at a step 1 / factor as long."""
    def scaled(c):
        return dataclasses.replace(
            c, check_every_steps=round(c.check_every_steps * factor),
            min_steps=round(c.min_steps * factor), max_steps=round(c.max_steps * factor))
    return dataclasses.replace(control, geostatic=scaled(control.geostatic),
                               stage_equilibrium=scaled(control.stage_equilibrium))


def run(support: str):
    from yade_scripts.tunnel.run import run_case
    if support not in ("bolts", "none"):
        raise ValueError(f"SUPPORT must be bolts or none, got {support!r}")
    row = basic_row(support, PROBE_SAFETY)
    case = study.case_from_row(row)
    case = dataclasses.replace(
        case, name=f"{PREFIX}_{case.name}",
        control=criteria_in_time(case.control, STUDY_SAFETY / PROBE_SAFETY))
    result = run_case(case, Progress(case.name))
    data = study.save_result(result, dict(row, study="settle_time_probe",
                                          criteria_scaled_by=STUDY_SAFETY / PROBE_SAFETY),
                             directory=CASES)
    print(f"{case.name}: ground {data['ground'].get('key')}; {result.summary}", flush=True)


def ground_settling(data: dict) -> dict:
    """How long the case's ground settled (s, steps x dt), to what ratio and stress."""
    g = data["ground"]
    return {"ground_steps": g.get("steps"), "ground_settled_s": g["steps"] * g["dt_s"],
            "ground_unbalanced_ratio": g.get("unbalanced_ratio"),
            "ground_sigma_v_mid_over_rho_g_h": g.get("sigma_v_mid_over_rho_g_h"),
            "ground_K0_mid_depth": g.get("K0_mid_depth")}


def collect():
    out = []
    for support in ("bolts", "none"):
        ref = study.load_result(study.case_name(basic_row(support, STUDY_SAFETY)))
        in_steps = study.load_result(study.case_name(basic_row(support, PROBE_SAFETY)))
        in_time = study.load_result(f"{PREFIX}_{study.case_name(basic_row(support, PROBE_SAFETY))}",
                                    directory=CASES)
        for label, safety, data in (("study", STUDY_SAFETY, ref),
                                    ("criteria in steps", PROBE_SAFETY, in_steps),
                                    ("criteria in time", PROBE_SAFETY, in_time)):
            if data is None:
                continue
            rec = {"support": support, "step_safety": safety, "criteria": label,
                   "case": data["name"], "dt_s": data["summary"].get("dt_s"),
                   "git_revision": str(data.get("git_revision"))[:7]}
            rec.update(ground_settling(data))
            rec.update(release_against(data, ref, LAMBDAS))
            rec["wall_s"] = data["stages"]["total"]["wall_s"]
            out.append(rec)
    t = pd.DataFrame(out)
    write_csv(OUT / "settle_time_probe.csv", t)
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["run"] and len(args) == 2:
        run(args[1])
    elif args[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
