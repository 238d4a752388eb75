"""How fast is the saved ground still moving where the tunnel will be? (issue 10, item 2)

Why. Every tunnel case starts from its seed's geostatic state (``tunnel.ground``), which
passed the stated criterion: unbalanced-force ratio below 1e-3 and the vertical stress
at mid-depth within 5% of rho g h, checked every 1,000 steps after at least 5,000 after
the gravity ramp. The ground-settling probe (studies/tunnel/ground_settling_probe.py)
runs the basic case on that ground cycled 5,000 steps more, and its crown moved far less
along the release. The inward displacements are measured from the positions at the
excavation, so a ground that still settles adds its own downward motion to the crown's
convergence. This probe measures that motion with no excavation at all. Its first run (2026-12-24)
reloaded the saved ground as the cases then did (GROUND_VERSION 1) and found the reload's
shock: the crown particles fell 0.25 m in 5,000 steps; since then the ground is built in
each case's process (``tunnel.ground``), and this probe measures that ground.

Method. The study's ground of SEED (the basic case's, 0.5 of the stable step) made as a
case makes it, then cycled CHUNKS x 1,000 steps with nothing changed, recording after
each chunk: the mean displacement since then of the particles that will stand in the
tunnel's crown sector (radius 10-14 m from the tunnel centre at 86 m overburden, within
15 deg of the crown), in its two sidewall sectors and on the ground surface (top 2 m),
each resolved into x and y; the crown particles' mean downward speed over the chunk; the
unbalanced-force ratio; the kinetic energy; and the largest particle speed.

Run:     yade-double -n -j1 -x studies/tunnel/ground_creep_probe.py SEED [CHUNKS]
Writes results/tunnel/ground_creep_probe_s<SEED>.csv (and its provenance JSON).
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import ground as ground_stage, study  # noqa: E402
from yade_scripts.tunnel.excavation import tunnel_centre  # noqa: E402

OUT = REPO / "results" / "tunnel"
CHUNK_STEPS = 1000
RING_M = (10.0, 14.0)       # from the tunnel centre: the wall and the rock just behind it
SECTOR_HALF_DEG = 15.0
SURFACE_LAYER_M = 2.0


def sector(xy, centre, angle_deg):
    d = xy - np.asarray(centre)
    r = np.hypot(d[:, 0], d[:, 1])
    a = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    off = (a - angle_deg + 180.0) % 360.0 - 180.0
    return (r >= RING_M[0]) & (r <= RING_M[1]) & (np.abs(off) <= SECTOR_HALF_DEG)


def main(seed: int, chunks: int):
    from yade import O, utils
    if seed not in (1, 2, 3) or chunks <= 0:
        raise ValueError(f"SEED must be 1, 2 or 3 (-) and CHUNKS > 0 (-), got {seed}, {chunks}")
    started = time.time()
    row = next(r for r in study.read_table(REPO / "studies" / "tunnel" / "support.table")
               if r["support"] == "bolts" and int(r["seed"]) == seed)
    case = study.case_from_row(row)
    g = ground_stage.ground(case, Progress(f"creep_s{seed}"))
    ids = [int(i) for i in g.rock_ids]
    xy = lambda: np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in ids])
    xy0 = xy()
    centre = tunnel_centre(case, g.surface_y_m)
    groups = {"crown": sector(xy0, centre, 90.0), "left_wall": sector(xy0, centre, 180.0),
              "right_wall": sector(xy0, centre, 0.0),
              "surface": xy0[:, 1] >= xy0[:, 1].max() - SURFACE_LAYER_M}
    out, last_crown_y = [], 0.0
    for k in range(1, chunks + 1):
        O.run(CHUNK_STEPS, True)
        d = xy() - xy0
        rec = {"steps_after_ground": k * CHUNK_STEPS, "time_after_ground_s": k * CHUNK_STEPS * O.dt,
               "unbalanced_ratio": utils.unbalancedForce(), "kinetic_energy_J": utils.kineticEnergy(),
               "max_speed_m_per_s": max(O.bodies[i].state.vel.norm() for i in ids)}
        for name, mask in groups.items():
            rec[f"{name}_dx_m"] = float(d[mask, 0].mean())
            rec[f"{name}_dy_m"] = float(d[mask, 1].mean())
        crown_y = rec["crown_dy_m"]
        rec["crown_down_speed_m_per_s"] = -(crown_y - last_crown_y) / (CHUNK_STEPS * O.dt)
        last_crown_y = crown_y
        out.append(rec)
        print(f"after {k * CHUNK_STEPS} steps: crown dy {crown_y:.4f} m, "
              f"ratio {rec['unbalanced_ratio']:.2e}", flush=True)
    t = pd.DataFrame(out)
    name = f"ground_creep_probe_s{seed}"
    write_csv(OUT / f"{name}.csv", t)
    write_json(OUT / f"{name}_provenance.json", provenance(
        {"seed": seed, "chunks": chunks, "chunk_steps": CHUNK_STEPS, "dt_s": O.dt,
         "ground": g.record.get("key"), "centre_xy_m": list(centre),
         "particles_per_group": {k: int(v.sum()) for k, v in groups.items()}},
        seed=seed, wall_time_s=time.time() - started))
    print(t.to_string(index=False))


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) not in (1, 2):
        raise SystemExit(__doc__)
    main(int(args[0]), int(args[1]) if len(args) == 2 else 15)
