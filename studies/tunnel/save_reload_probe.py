"""Does a saved and reloaded ground keep CPM's contact state? (issue 10: why tunnel/ground.py
builds the ground in every case's process)

Why. Until GROUND_VERSION 2 every tunnel case loaded one ground per seed saved with
``O.save``. On the full scene the unbalanced-force ratio jumped from 9e-5 to 0.63 at the
first step after the reload, and the particles over the crown fell 0.25 m within 5,000
steps (ground_creep_probe.py). This probe shows the cause on the reduced ground, in one
process and with nothing else changed, so that it can be rerun on any YADE build.

Method. The quick preset's geostatic ground (yade_scripts/tunnel/presets.py, seed 1),
built in this process. Read every bonded rock contact's CpmPhys state (shear strain epsT,
plastic strains epsTPl and epsNPl, damage kappaD and omega, relResidualStrength) and
the shear force, and the unbalanced-force ratio after one step; then ``O.save`` to a temporary file,
``O.load`` it, read the same quantities on the same contacts, and step once more. A state
kept by the reload reads the same before and after (the ratio included, within one step's
change).

Run:  yade-double -n -j1 -x studies/tunnel/save_reload_probe.py   (about 20 s)
Writes results/tunnel/save_reload_probe.csv (one row per quantity: before, after, the
largest change) and its _provenance.json, each written then renamed.
"""
import os
import sys
import tempfile
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.equilibrium import movable, unbalanced_force_ratio  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import ground  # noqa: E402
from yade_scripts.tunnel.presets import quick_case  # noqa: E402

OUT = REPO / "results" / "tunnel"
SCALARS = ("epsN", "epsNPl", "kappaD", "omega", "relResidualStrength", "sigmaN")
VECTORS = ("epsT", "epsTPl", "sigmaT", "shearForce")


def contact_state():
    """{(id1, id2): {quantity: value}} of every bonded CPM contact, vectors as norms."""
    from yade import O
    state = {}
    for i in O.interactions:
        if not i.isReal or type(i.phys).__name__ != "CpmPhys" or not i.phys.isCohesive:
            continue
        rec = {q: float(getattr(i.phys, q)) for q in SCALARS}
        rec.update({q: float(getattr(i.phys, q).norm()) for q in VECTORS})
        state[(i.id1, i.id2)] = rec
    return state


def main():
    from yade import O
    started = time.time()
    case = quick_case(name="save_reload_probe")
    g = ground.ground(case)
    rock = movable(g.rock_ids)
    O.step()
    ratio_before = unbalanced_force_ratio(rock)
    before = contact_state()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "ground.yade.gz")
        O.save(path)
        O.load(path)
    after = contact_state()
    O.step()
    ratio_after = unbalanced_force_ratio(rock)
    common = sorted(set(before) & set(after))
    rows = [{"quantity": "unbalanced_force_ratio", "contacts": len(rock),
             "median_before": ratio_before, "median_after": ratio_after,
             "max_abs_change": abs(ratio_after - ratio_before),
             "contacts_changed": int(ratio_after > 2 * ratio_before)},
            {"quantity": "bonded_contacts", "contacts": len(common),
             "median_before": float(len(before)), "median_after": float(len(after)),
             "max_abs_change": float(abs(len(after) - len(before))),
             "contacts_changed": len(set(before) ^ set(after))}]
    for q in SCALARS + VECTORS:
        b = np.array([before[k][q] for k in common])
        a = np.array([after[k][q] for k in common])
        change = np.abs(a - b)
        scale = max(np.abs(b).max(), 1e-300)
        rows.append({"quantity": q, "contacts": len(common), "median_before": float(np.median(b)),
                     "median_after": float(np.median(a)), "max_abs_change": float(change.max()),
                     "contacts_changed": int(np.sum(change > 1e-9 * scale))})
    write_csv(OUT / "save_reload_probe.csv", rows)
    write_json(OUT / "save_reload_probe_provenance.json",
               provenance({"preset": "yade_scripts/tunnel/presets.py", "seed": 1},
                          seed=1, wall_time_s=time.time() - started))
    for r in rows:
        print(r, flush=True)


if __name__ == "__main__":
    main()
