"""The bolt methods in the basic tunnel case (issue 12, item 2's tunnel part).

Method. The tunnel study's basic case (studies/tunnel/support.table, bolted row: 7 bolts of
8 m at 86 m overburden, Table 2's interface, installed at lambda = 0.3, seed 1) with the
bolts represented by another method, everything else the same: same saved ground, same
release, same settling criterion (studies/tunnel/tunnel.py). Compared with the tunnel
study's own basic case, method (a), and its unsupported case: the maximum inward
displacement of the wall at the final state (read from the wall's geometry, as the tunnel
study reads it: ``tunnel.study.case_wall``; the perimeter particles' own maximum leaves out
the grains that fell, so it reads small where a crown caved), the crown's inward displacement along the
release at lambda = 0.9 (where the tunnel study reads its trends: the final states
scatter by a seed spread of +-0.85 m), and the wall time.

Methods run here: (b) pim_plain, the PIM with every correction off (BoltPattern.corrections
= Corrections.none()). Not run: (d) and (e). The methods module builds them around the
bonding step (rock removed, or the zone's materials set, before the rock is bonded);
the tunnel installs its bolts into ground that is already bonded, stressed and partly
released (lambda_install), which those builders cannot do. (c) needs the whole scene on
JCFpm (bolts/methods.py), a different rock from the calibrated CPM tunnel rock.

Run:     yade-double -n -j1 -x studies/methods/tunnel_methods.py run pim_plain
collect: yade-double -n -j1 -x studies/methods/tunnel_methods.py collect
Writes results/methods/tunnel/<name>.json (raw fields in results/methods/tunnel/raw/, not
committed), then results/methods/tunnel.csv.
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.bolts.interface import Corrections  # noqa: E402
from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.tunnel import study  # noqa: E402
from yade_scripts.tunnel.readings import release_at  # noqa: E402

OUT = REPO / "results" / "methods"
CASES = OUT / "tunnel"
TUNNEL_TABLE = REPO / "studies" / "tunnel" / "support.table"
METHODS = {"pim_plain": Corrections.none()}
"""method -> the BoltPattern corrections that give it in the tunnel's PIM engine."""


def basic_rows() -> dict:
    """The support table's seed-1 rows: 'bolts' (the basic case) and 'none'."""
    rows = [r for r in study.read_table(TUNNEL_TABLE) if int(r["seed"]) == 1]
    return {r["support"]: r for r in rows}


def run(method: str):
    from yade_scripts.tunnel.run import run_case
    if method not in METHODS:
        raise ValueError(f"method must be one of {sorted(METHODS)} in the tunnel, got "
                         f"{method!r} (module docstring: why (d), (e), (c) are not)")
    row = basic_rows()["bolts"]
    case = study.case_from_row(row)
    case = dataclasses.replace(case, name=f"{method}_{case.name}", bolts=dataclasses.replace(
        case.bolts, corrections=METHODS[method]))
    started = time.time()
    result = run_case(case, Progress(case.name))
    study.save_result(result, dict(row, method=method), directory=CASES,
                      raw_directory=CASES / "raw")
    print(f"{case.name}: {result.summary} ({time.time() - started:.0f} s)", flush=True)


def collect():
    rows = basic_rows()
    found = [("pim", study.load_result(study.case_name(rows["bolts"]))),
             ("none", study.load_result(study.case_name(rows["none"])))]
    found += [(m, study.load_result(f"{m}_{study.case_name(rows['bolts'])}", directory=CASES))
              for m in METHODS]
    out = []
    for method, data in found:
        if data is None:
            continue
        w = study.case_wall(data)
        out.append({"method": method, "case": data["name"],
                    "max_wall_inward_m": w["max_wall_inward_m"],
                    "angle_of_max_deg": w["angle_of_max_deg"],
                    "crown_wall_m": w["crown_wall_m"],
                    "crown_inward_at_lambda_0.9_m": release_at(data, 0.9)["crown_inward_m"],
                    "final_settled": data["stages"]["support_and_release"]["final_converged"],
                    "wall_s": data["stages"]["total"]["wall_s"],
                    "steps": data["stages"]["total"]["steps"],
                    "git_revision": data["git_revision"]})
    t = pd.DataFrame(out)
    none = t.set_index("method").loc["none"] if (t.method == "none").any() else None
    if none is not None:
        t["crown_0.9_vs_unsupported"] = (t["crown_inward_at_lambda_0.9_m"]
                                         / none["crown_inward_at_lambda_0.9_m"] - 1)
    write_csv(OUT / "tunnel.csv", t)
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["run"] and len(args) == 2:
        run(args[1])
    elif args[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
