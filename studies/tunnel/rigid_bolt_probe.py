"""The basic tunnel case with axially rigid bolts: the limit of the bolt stiffness cap
(issue 10, item 2).

Why. Table 2's bolt (8e13 N/m^3 bond stiffness on 0.3 m balls, 2.4e13 N/m per m of slab)
would need a time step about 5,000 times below the rock's, so the tunnel study caps the
bolt's contact stiffness and scales the balls' mass to run at the rock's step
(yade_scripts/tunnel/bolting.py). The bolt_stiffness study shows that the crown's
convergence keeps falling as the cap rises (5e9 to 1.5e11 N/m per m): the cap is not yet a
harmless means at any value tried. Table 2's bolt is 160 times stiffer than the largest
cap tried, so the paper's bolt behaves, axially, close to a rigid one. This probe runs that
limit: each bolt is one rigid body, so no stiffness limits the time step.

Method. The tunnel study's basic case at seed 1 (studies/tunnel/support.table: 7 bolts of
8 m, 86 m overburden, Table 2's interface, installed at lambda = 0.3), built and run by the
tunnel study's own code (yade_scripts/tunnel/run.run_case), with one change at
installation: after ``bolting.install`` lays and couples the bolts as in every case, the
balls of each bolt are made one YADE clump (rigid: the chain's bonds are erased, the
clump keeps the balls' scaled mass, so it weighs what the basic case's bolt weighs, and
a permanent force cancels its weight as bolting cancels the balls'). The PIM engine acts
on the balls as before; YADE sums their forces onto the clump. Read as the tunnel study
reads a case (release curve, wall). The bolts' axial force is not the chain bonds' here
(there are none): it is read from the interface forces on the balls, summed from the
bolt's inner end (the rigid bar's internal force, statically determinate).
The settling criterion's bolt ratio is computed over the balls, whose individual forces a
clump does not balance; so this case runs the full final budget (as every stored case did).

Run:     yade-double -n -j1 -x studies/tunnel/rigid_bolt_probe.py run [--quick]
collect: yade-double -n -j1 -x studies/tunnel/rigid_bolt_probe.py collect
Writes results/tunnel/rigid_bolt_probe/<case>.json (with provenance) and, with the
bolt_stiffness study's cases, results/tunnel/rigid_bolt_probe.csv.
"""
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.conventions import PLANAR_BLOCKED_DOFS  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.tunnel import bolting, study  # noqa: E402

OUT = REPO / "results" / "tunnel" / "rigid_bolt_probe"
TABLE = REPO / "studies" / "tunnel" / "support.table"
STIFFNESS_TABLE = REPO / "studies" / "tunnel" / "bolt_stiffness.table"
LAY_AND_COUPLE = bolting.install  # the tunnel study's installation, before this probe's change


def install_rigid(case, ground, opening, rock_ids):
    """bolting.install, then each bolt made one rigid clump of its balls."""
    from yade import O
    from yade import wrapper as w
    system = LAY_AND_COUPLE(case, ground, opening, rock_ids)
    clumps = []
    for bolt in system.bolts:
        ids = [int(i) for i in bolt.ball_ids]
        for a, b in zip(ids[:-1], ids[1:]):
            try:
                O.interactions.erase(a, b)
            except Exception:  # noqa: BLE001 - no bond there: nothing to erase
                pass
        for i in ids:
            O.forces.setPermF(i, (0.0, 0.0, 0.0))
        cid = O.bodies.clump(ids)
        O.bodies[cid].state.blockedDOFs = PLANAR_BLOCKED_DOFS
        clumps.append(cid)
    O.step()  # the force container grows to the new clump bodies at the start of a step
    gravity = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity
    for cid in clumps:
        m = O.bodies[cid].state.mass
        O.forces.setPermF(cid, (-m * gravity[0], -m * gravity[1], 0.0))
    system.clump_ids = clumps
    return system


def axial_force_from_interface(system, index: int) -> dict:
    """The rigid bar's internal axial force (N, tension positive) at each ball, from the
    interface forces on the balls summed from the inner end (pim.last_forces)."""
    from yade import O
    ids, forces = system.pim.last_forces[3], np.asarray(system.pim.last_forces[4])
    bolt = system.bolts[index]
    start = np.array(bolt.start_m)
    u = np.array(bolt.end_m) - start
    u = u / np.linalg.norm(u)
    where = {int(i): k for k, i in enumerate(ids)}
    along = np.array([np.asarray(forces[where[int(i)]])[:2] @ u for i in bolt.ball_ids])
    s = [float((np.array([O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]])
                - start) @ u) for i in bolt.ball_ids]
    # The section just beyond ball j carries the axial loads on balls 0..j (the wall end
    # first), with the opposite sign: tension where the inner part is pulled outwards.
    inner = np.cumsum(along)
    return {"s_m": s, "tension_N": [float(-x) for x in inner]}


def basic_row():
    return next(r for r in study.read_table(TABLE)
                if r["support"] == "bolts" and int(r["seed"]) == 1)


def run(quick: bool = False):
    """The basic case with rigid bolts; quick: the reduced tunnel of the tests
    (yade_scripts/tunnel/presets.py), written to a temporary directory (a smoke run)."""
    import tempfile
    from yade_scripts.tunnel import presets
    from yade_scripts.tunnel.run import run_case
    global OUT
    if quick:
        row = {"support": "bolts", "seed": 1, "study": "rigid_quick"}
        case = presets.quick_case("rigid_quick", bolts=presets.QUICK_BOLTS)
        OUT = Path(tempfile.mkdtemp(prefix="rigid_quick_"))
    else:
        row = basic_row()
        case = study.case_from_row(row)
        case = case.replace(name=f"rigid_{case.name}")
    holder = {}

    def install_and_keep(*a, **k):
        holder["system"] = install_rigid(*a, **k)
        return holder["system"]
    bolting.install = install_and_keep  # run_case calls bolting.install at installation
    try:
        started = time.time()
        result = run_case(case, Progress(case.name))
    finally:
        bolting.install = LAY_AND_COUPLE
    system = holder["system"]
    axial = [axial_force_from_interface(system, k) for k in range(len(system.bolts))]
    OUT.mkdir(parents=True, exist_ok=True)
    study.save_result(result, dict(row, bolts_model="rigid clump"), directory=OUT,
                      raw_directory=OUT / "raw")
    f = OUT / f"{case.name}.json"
    data = json.loads(f.read_text())
    data["rigid_bolt_axial"] = axial
    data["max_rigid_bolt_tension_N"] = max(max(a["tension_N"]) for a in axial)
    from yade_scripts.common.atomic_write import write_json
    write_json(f, data)
    print(f"{case.name}: {result.summary} ({time.time() - started:.0f} s); largest rigid "
          f"bolt tension {data['max_rigid_bolt_tension_N']:.4g} N; written to {f}", flush=True)


def _at(data, lam):
    return next(r for r in data["release_curve"] if r["lambda"] >= lam - 1e-9)


def collect():
    rows = []
    for row in study.read_table(STIFFNESS_TABLE):
        data = study.load_result(study.case_name(row))
        if data is not None:
            rows.append(("cap", float(row["bolt_stiffness_cap"]), float(row["bolt_mass_factor"]),
                         data))
    name = f"rigid_{study.case_name(basic_row())}"
    f = OUT / f"{name}.json"
    if f.exists():
        rows.append(("rigid", float("inf"), 1.0, json.loads(f.read_text())))
    out = []
    for model, cap, mass, data in rows:
        w = study.case_wall(data)
        out.append({"bolt_model": model, "cap_N_per_m_per_m": cap, "bolt_mass_factor": mass,
                    "crown_at_0.6_m": _at(data, 0.6)["crown_inward_m"],
                    "crown_at_0.9_m": _at(data, 0.9)["crown_inward_m"],
                    "crown_at_1_m": _at(data, 1.0)["crown_inward_m"],
                    "mean_at_1_m": _at(data, 1.0)["mean_inward_m"],
                    "final_wall_max_m": w["max_wall_inward_m"], "final_crown_wall_m": w["crown_wall_m"],
                    "dt_s": data["stages"]["total"]["dt_s"], "steps": data["stages"]["total"]["steps"],
                    "wall_s": data["stages"]["total"]["wall_s"], "git_revision": data["git_revision"]})
    t = pd.DataFrame(out).sort_values(["cap_N_per_m_per_m", "bolt_mass_factor"])
    write_csv(REPO / "results" / "tunnel" / "rigid_bolt_probe.csv", t)
    with pd.option_context("display.width", 220, "display.max_columns", 20):
        print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args in (["run"], ["run", "--quick"]):
        run(quick="--quick" in args)
    elif args == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
