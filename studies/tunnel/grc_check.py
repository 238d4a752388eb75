"""Verification of the tunnel scene against the closed form a tunnel engineer checks first.

Method. The unsupported 20 m tunnel under hydrostatic stress: no gravity, the domain of the
tunnel study (200 m x 192 m, calibrated tunnel_rock, seeds 1-3) loaded on all four sides by
p0 = rho g z, z the depth of the tunnel centre at overburdens of 70, 86, 100 and 120 m
(K0 = 1), the tunnel at the domain's centre (yade_scripts/tunnel/ground.py). The stress is
released in stages (lambda = 0.2, 0.4, 0.6, 0.8, 0.9, 1), cycling to equilibrium at each
(yade_scripts/tunnel/run.py); each stage gives a point (support pressure (1 - lambda) p0,
mean inward displacement of the perimeter) of the ground reaction curve. The closed form
is the Mohr-Coulomb ground reaction curve of Salencon (1969) / Duncan Fama (1993) with
no dilation (yade_scripts/tunnel/closed_form.py), for the calibrated E, nu (converted to
plane strain), c and phi (data/materials/tunnel_rock.json).
Compared: the wall convergence at lambda = 1 (the mean over seeds and its standard
deviation), and the plastic radius against the DEM's cracked-zone radius
(yade_scripts/tunnel/measure.py).

Run: yade-batch -j2 studies/tunnel/grc_check.table studies/tunnel/grc_check.py, then
     yade-double -n -j1 -x studies/tunnel/grc_check.py collect
Outputs: results/tunnel/grc_check.csv (overburden, analytic_convergence_m, dem_mean_m,
dem_std_m, analytic_plastic_radius_m, dem_cracked_radius_m, ...), grc_check.png,
results/tunnel/cases/grc_*.json.
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance, stale_reason  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402
from yade_scripts.tunnel import closed_form, figures, study  # noqa: E402
from yade_scripts.tunnel.parameters import TunnelCase, TunnelGeometry  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

TABLE = REPO / "studies" / "tunnel" / "grc_check.table"


def case_for(overburden_m: float, seed: int) -> TunnelCase:
    base = TunnelCase(geometry=TunnelGeometry.paper(overburden_m=overburden_m, seed=seed),
                      bolts=None, gravity_m_per_s2=0.0,
                      name=f"grc_ob{overburden_m:g}_s{seed}")
    return base.replace(hydrostatic_stress_Pa=base.hydrostatic_for_overburden())


def run_one(overburden_m: float, seed: int, rerun=False):
    case = case_for(overburden_m, seed)
    reason = stale_reason(study.CASES_DIR / f"{case.name}.json")
    if reason is None and not rerun:
        print(f"{case.name}: stored and up to date, skipped", flush=True)
        return
    print(f"{case.name}: running ({reason or 'rerun asked'})", flush=True)
    started = time.time()
    result = run_case(case, Progress(case.name))
    study.save_result(result, {"overburden_m": overburden_m, "seed": seed,
                               "support": "none", "study": "grc_check"})
    print(f"{case.name}: {result.grc_points} ({time.time() - started:.0f} s)", flush=True)


def rows_of_table():
    import ast
    lines = [ln.split() for ln in TABLE.read_text().splitlines() if ln.strip()]
    return [{k: ast.literal_eval(v) for k, v in zip(lines[0], r)} for r in lines[1:]]


def collect():
    import numpy as np
    material = load_material("tunnel_rock")
    by_ob = {}
    for row in rows_of_table():
        data = study.load_result(case_for(row["overburden_m"], row["seed"]).name)
        if data is not None:
            by_ob.setdefault(row["overburden_m"], []).append(data)
    out, curves, points = [], {}, {}
    for ob, runs in sorted(by_ob.items()):
        case = case_for(ob, 1)
        p0 = case.hydrostatic_stress_Pa
        ground = closed_form.from_material(material, p0, case.geometry.radius_m)
        curves[ob] = ground.curve()
        finals = [r["grc_points"][-1] for r in runs]
        u = np.array([f["mean_inward_m"] for f in finals])
        cracked = np.array([r["summary"]["cracked_radius_m"] for r in runs])
        analytic = ground.convergence_m(0.0)
        out.append({"overburden": ob, "p0_Pa": p0, "analytic_convergence_m": analytic,
                    "dem_mean_m": float(u.mean()),
                    "dem_std_m": float(u.std(ddof=1)) if len(u) > 1 else float("nan"),
                    "dem_over_analytic": float(u.mean() / analytic),
                    "analytic_plastic_radius_m": ground.plastic_radius_m(0.0),
                    "dem_cracked_radius_m": float(cracked.mean()),
                    "analytic_critical_pressure_Pa": ground.critical_pressure_Pa,
                    "seeds": len(runs)})
        lams = sorted({p["lambda"] for r in runs for p in r["grc_points"]})
        pts = []
        for lam in lams:
            us = [p["mean_inward_m"] for r in runs for p in r["grc_points"] if p["lambda"] == lam]
            pts.append(((1 - lam) * p0, float(np.mean(us)),
                        float(np.std(us, ddof=1)) if len(us) > 1 else 0.0))
        points[ob] = pts
    write_csv(study.OUT / "grc_check.csv", out)
    write_json(study.OUT / "grc_check_provenance.json", provenance(
        {"material": material.achieved, "runs": sorted(
            r["name"] for rs in by_ob.values() for r in rs),
         "revisions": sorted({str(r.get("git_revision")) for rs in by_ob.values() for r in rs})}))
    figures.grc_figure(curves, points, study.OUT / "grc_check.png")
    for row in out:
        print(row)


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(overburden_m=86.0, seed=1, noTableOk=False)
        from yade.params import table as p
        run_one(float(p.overburden_m), int(p.seed))
        return
    if argv and argv[0] == "run":
        for row in rows_of_table():
            run_one(float(row["overburden_m"]), int(row["seed"]), rerun="--rerun" in argv)
        return
    collect()


if __name__ == "__main__":
    main(sys.argv[1:])
