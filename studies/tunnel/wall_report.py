"""The tunnel cases' wall convergence, read over stretches of wall (after `tunnel.py collect`).

Method. Every stored case's perimeter (results/tunnel/perimeter.csv: the inward
displacement of each perimeter particle against angle, fallen particles marked) is read by
yade_scripts/tunnel/wall.py (``geometric_wall``): a particle standing out of its +-15 deg
stretch of wall by more than half a mean diameter (a grain dropped into the opening) is
detached, whatever its bonds (a crushed crown held by bolts is still the wall); the
wall's convergence at an angle is the median of its stretch; the maximum, crown, sidewall and invert values follow. The particle values the run measured
(summary.csv: max_inward_m, crown_inward_m, sector means) are kept beside them: where the
two differ, a detached grain decided the particle value.

Run:  /usr/bin/python3 studies/tunnel/wall_report.py     (seconds; no YADE)
Writes results/tunnel/wall.csv (study, case, seed, max_wall_inward_m, angle_of_max_deg,
crown_wall_m, sidewall_wall_m, invert_wall_m, mean_wall_m, detached, max_inward_m,
crown_inward_m) and wall_provenance.json.
"""
import json
import os
import sys
import time

sys.path.insert(0, os.getcwd())

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import study, wall  # noqa: E402

OUT = REPO / "results" / "tunnel"


def main():
    started = time.time()
    perimeter = pd.read_csv(OUT / "perimeter.csv")
    summary = pd.read_csv(OUT / "summary.csv")
    rows = []
    for case, p in perimeter.groupby("case", sort=False):
        d = study.case_mean_diameter_m(
            json.loads((OUT / "cases" / f"{case}.json").read_text()))
        w = wall.geometric_wall(p.angle_deg.to_numpy(), p.inward_m.to_numpy(), d)
        for r in summary[summary.case == case].itertuples():
            rows.append({"study": r.study, "case": case, "seed": r.seed,
                         **{k: v for k, v in w.items()},
                         "max_inward_m": r.max_inward_m, "crown_inward_m": r.crown_inward_m})
    write_csv(OUT / "wall.csv", rows)
    write_json(OUT / "wall_provenance.json", provenance(
        {"sector_half_width_deg": wall.SECTOR_HALF_WIDTH_DEG,
         "detached_diameters": wall.DETACHED_DIAMETERS, "cases": len(rows)},
        wall_time_s=time.time() - started))
    print(f"wall.csv: {len(rows)} rows", flush=True)


if __name__ == "__main__":
    main()
