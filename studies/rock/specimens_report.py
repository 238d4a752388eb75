"""Particle counts of the paper's specimens from the packing generator, against the paper's.

Specimens: pull-out block 800 x 500 mm at the paper's nominal 10 mm and at the 8.6 mm used
here; tunnel domain 200 x 192 m at mean diameter 2 m (radius 1 m), 1.9 m (used here) and
1 m (the paper's stated diameter); the two shear blocks 100 x 50 mm at 4 mm (seeds 1, 2).
The packing procedure is ``yade_scripts/rock/specimen.py`` (target area fraction 0.84).
Output: results/calibration/specimens.csv (write-then-rename) and specimens.json
(provenance).

Run: python3 studies/rock/specimens_report.py [--fine]
The 1 m tunnel domain (about 40,000 particles: 40,073 by packing generator 2, which
stopped at its iteration cap) is tried only with --fine: on 2026-12-15 its
packing did not come to rest within the generator's 200,000 iterations (mean overlap
0.00066 of the mean radius at the cap, after 85 min; the generator raises
PackingNotConverged), as the pull-out block at d/2.25 (about 28,500 particles) did not
either; so the report lists the specimens that pack.
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # run from the repository root

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import provenance  # noqa: E402
from yade_scripts.rock.calibration import OUT_DIR  # noqa: E402
from yade_scripts.rock.specimen import SpecimenSpec, generate_packing  # noqa: E402

SPECIMENS = [
    # name, width m, height m, mean diameter m, seed, paper count
    ("pullout_block_nominal_10mm", 0.8, 0.5, 0.010, 1, 5680),
    ("pullout_block_8.6mm", 0.8, 0.5, 0.0086, 1, 5680),
    ("tunnel_domain_2m", 200.0, 192.0, 2.0, 1, 11000),
    ("tunnel_domain_1.9m", 200.0, 192.0, 1.9, 1, 11000),
    ("shear_block_upper_4mm", 0.1, 0.05, 0.004, 1, ""),
    ("shear_block_lower_4mm", 0.1, 0.05, 0.004, 2, ""),
    ("tunnel_domain_1m", 200.0, 192.0, 1.0, 1, 11000),
]


def main(fine):
    rows = []
    for name, w, h, d, seed, paper in SPECIMENS:
        if not fine and name == "tunnel_domain_1m":
            continue
        spec = SpecimenSpec(w, h, d, 1.66, seed=seed)
        t0 = time.time()
        # Uncached, so that the wall time is that of the generation.
        p = generate_packing(spec, use_cache=False)
        rows.append(dict(specimen=name, width_m=w, height_m=h, mean_diameter_m=d,
                         size_ratio=spec.size_ratio, seed=seed, particles=p.count,
                         paper_particles=paper, area_fraction=round(p.area_fraction, 4),
                         mean_coordination=round(float(p.coordination().mean()), 3),
                         floaters_removed=p.floaters_removed,
                         mean_overlap_ratio=round(p.mean_overlap_ratio, 5),
                         iterations=p.iterations, wall_s=round(time.time() - t0, 2)))
        print(rows[-1], flush=True)
    write_csv(OUT_DIR / "specimens.csv", rows)
    write_json(OUT_DIR / "specimens.json", dict(provenance({"specimens": SPECIMENS}), rows=rows))


main("--fine" in sys.argv)
