"""Direct shear with Table 1's bolt bonds breaking as PFC's parallel bonds (issue 13, item 3,
second part; issue 12, item 3's bolt sheared to 30 mm, for the PIM).

Method. The direct shear scene and settings of studies/lab/shear.py (two 100 x 50 mm blocks
of the calibrated concrete, the 8 mm bolt across the joint, the upper box moved at 0.5 m/s,
up to 30 mm), in three cases:
  table1_force   Table 1's interface and bolt body, nothing fitted; the bolt's bonds break
                 by YADE's CohFrict rule (on force only), as in every earlier shear run;
  table1_moment  the same, the bonds breaking as PFC's parallel bonds
                 (bolts/bond_breakage.py: F_n/A + |M| R / I against 7e10 Pa, |F_s|/A
                 against 1.6e9 Pa; A = 2 R t, I = (2R)^3 t / 12);
  fitted_moment  the fitted base case (bond shear strength 4.47 MPa, interface k_n x2.79,
                 data/fitted/shear.json) with the parallel-bond rule: which criterion
                 breaks the fitted bolt, and where.
Read from the boundary: the fixed box's reaction per metre of thickness (peak, displacement
at peak, the load at the lab's 15 mm and at the end, the work done on the joint to the end,
J per m of thickness); from the bolt: every broken bond (the criterion that broke it, its
sigma / sigma_c and tau / tau_c at that step, its height over the shear plane, the box
displacement then), and at the end the largest sigma / sigma_c and tau / tau_c of the
intact bonds (the last step only: the rule is not tracked over the run) and where; from the
concrete: the cracks, and how many lie within 3 bolt diameters of where the bolt crosses
the shear plane (the crushing zone of lab/direct_shear.py).

Outputs (results/shear/table1_mechanisms/): <case>.json and .csv per run (the lab's run
format, plus "bolt": the breaks and the end utilisation), summary.csv, curves.png.

Run: yade-double -n -j1 -x studies/lab/table1_shear.py run CASE
     yade-double -n -j1 -x studies/lab/table1_shear.py collect
`make table1-shear` runs all (a stored run is kept unless tools/stale.py calls it stale).
"""
import json
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.common.runners import registry  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402
from yade_scripts.lab import report as lab_report  # noqa: E402
from yade_scripts.lab.direct_shear import CRUSH_ZONE_BOLT_DIAMETERS  # noqa: E402

OUT = REPO / "results" / "shear" / "table1_mechanisms"
CASES = ("table1_force", "table1_moment", "fitted_moment")
BREAKAGE_LABEL = "pb_breakage"   # ParallelBondBreakage's runner label in the scene


def shear_case(name: str):
    if name not in CASES:
        raise ValueError(f"case must be one of {CASES}, got {name!r}")
    if name == "table1_force":
        return cases.table1_case("shear")
    if name == "table1_moment":
        return cases.table1_case("shear").replace(bonds_break_on_moment=True)
    return cases.base_case("shear").replace(bonds_break_on_moment=True)


def bolt_record(case, result) -> dict:
    """The breaks the parallel-bond rule made (none for the force rule) and the end
    utilisation of the intact bonds; read from the scene left by the run."""
    from yade import O
    plane = result.shear_plane_y_m
    curve = result.curve
    out = {"breaks": [], "end_max_sigma_over_strength": None,
           "end_max_tau_over_strength": None, "end_max_sigma_height_mm": None}
    check = registry().get(BREAKAGE_LABEL)
    if check is None:   # CohFrict's own rule: only where the broken bonds are
        return out
    breakage = check.__self__
    sc, tc = breakage.normal_strength_Pa, breakage.shear_strength_Pa
    for it, a, b, mode, sigma, tau in breakage.broken:
        y = 0.5 * (O.bodies[a].state.pos[1] + O.bodies[b].state.pos[1])
        k = int(np.searchsorted(curve["iter"], it))
        out["breaks"].append({
            "iter": int(it), "mode": mode, "sigma_over_strength": sigma / sc,
            "tau_over_strength": tau / tc, "height_over_plane_mm": (y - plane) * 1e3,
            "box_displacement_mm": float(curve["displacement_m"][min(k, len(curve["iter"]) - 1)])
            * 1e3})
    intact = []   # (sigma / sigma_c, tau / tau_c, height over the plane mm) of each intact bond
    for bolt in breakage.bolts:
        for a, b in zip(bolt.ball_ids[:-1], bolt.ball_ids[1:]):
            try:
                inter = O.interactions[a, b]
            except IndexError:   # a broken bond whose balls parted: no interaction left
                continue
            if inter is None or not inter.isReal or inter.phys.cohesionBroken:
                continue
            sigma, tau = breakage.stresses(inter, bolt.radius_m)
            y = 0.5 * (O.bodies[a].state.pos[1] + O.bodies[b].state.pos[1])
            intact.append((sigma / sc, tau / tc, (y - plane) * 1e3))
    if intact:
        most_bent = max(intact)
        out.update(end_max_sigma_over_strength=most_bent[0],
                   end_max_sigma_height_mm=most_bent[2],
                   end_max_tau_over_strength=max(u[1] for u in intact))
    return out


def crack_counts(case, result) -> dict:
    c = result.cracks
    x, y = np.asarray(c["x_m"]), np.asarray(c["y_m"])
    axis_x = 0.5 * case.block_length_m
    zone = CRUSH_ZONE_BOLT_DIAMETERS * case.bolt_diameter_m
    near = np.hypot(x - axis_x, y - result.shear_plane_y_m) <= zone
    kinds = np.asarray(c["kind"], dtype=object)
    return {"cracks": int(len(x)), "cracks_near_bolt_at_plane": int(near.sum()),
            "tensile_near": int(np.sum(near & (kinds == "tensile"))),
            "crack_heights_over_plane_mm": sorted(round(float(v), 1)
                                                  for v in (y - result.shear_plane_y_m) * 1e3)}


def run_one(name: str):
    case = shear_case(name)
    result = cases.run(case)
    cases.save_run(OUT, name, case, result,
                   extra={"bolt": bolt_record(case, result), "concrete": crack_counts(case, result)})
    print(name, cases.measured(result), result.failure_mode, flush=True)


def load_at(disp_mm, load, at_mm) -> float:
    """The load at a displacement (linear between records; NaN beyond the curve)."""
    disp_mm, load = np.asarray(disp_mm), np.asarray(load)
    if len(disp_mm) == 0 or at_mm > disp_mm.max():
        return float("nan")
    return float(np.interp(at_mm, disp_mm, load))


def work_J_per_m(disp_mm, load_kN_per_m) -> float:
    """Work of the box on the joint to the end of the curve (J per m of thickness)."""
    d, p = np.asarray(disp_mm) * 1e-3, np.asarray(load_kN_per_m) * 1e3
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(d)))


def collect():
    rows = []
    curves = {}
    for name in CASES:
        if not (OUT / f"{name}.json").exists():
            continue
        data, (d, p) = cases.read_run(OUT, name)
        s, bolt, conc = data["summary"], data["bolt"], data["concrete"]
        first = bolt["breaks"][0] if bolt["breaks"] else {}
        curves[name] = (d, p)
        rows.append({"case": name, "peak_kN_per_m": s["peak_kN_per_m"],
                     "disp_at_peak_mm": s["disp_at_peak_mm"],
                     "load_at_15mm_kN_per_m": load_at(d, p, 15.0),
                     "end_displacement_mm": float(d[-1]), "end_load_kN_per_m": float(p[-1]),
                     "work_to_end_J_per_m": work_J_per_m(d, p),
                     "failure_mode": s["failure_mode"],
                     "broken_bolt_bonds": len(s.get("broken_bolt_bonds_y_mm", [])),
                     "first_break_mode": first.get("mode", ""),
                     "first_break_at_mm": first.get("box_displacement_mm", np.nan),
                     "first_break_height_over_plane_mm": first.get("height_over_plane_mm",
                                                                   np.nan),
                     "first_break_sigma_over_strength": first.get("sigma_over_strength", np.nan),
                     "first_break_tau_over_strength": first.get("tau_over_strength", np.nan),
                     "end_max_sigma_over_strength": bolt["end_max_sigma_over_strength"],
                     "end_max_tau_over_strength": bolt["end_max_tau_over_strength"],
                     "end_max_sigma_height_over_plane_mm": bolt["end_max_sigma_height_mm"],
                     "cracks": conc["cracks"],
                     "cracks_near_bolt_at_plane": conc["cracks_near_bolt_at_plane"],
                     "particles": s["particles"], "steps": s["steps"],
                     "wall_s": round(s["wall_s"], 1), "revision": data["git_revision"][:12]})
    if not rows:
        raise FileNotFoundError(f"no runs in {OUT}: run `table1_shear.py run CASE`")
    write_csv(OUT / "summary.csv", pd.DataFrame(rows))
    for r in rows:
        print(json.dumps(r, default=str))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for r in rows:
        # Cut where the load has fallen to half its peak (the bolt has broken; past it the
        # box's reaction rings until the test stops).
        d, p = curves[r["case"]]
        end = lab_report.index_after_failure(p) + 1
        cut = ", cut at half the peak after it breaks" if end < len(p) else ""
        ax.plot(d[:end], p[:end],
                label=f"{r['case']}: {r['failure_mode']}, {r['cracks']} cracks{cut}")
    peak, disp = cases.lab_targets("shear")
    ax.plot([disp], [peak], "k*", ms=12, label=lab_report.lab_peak_label((peak, disp)))
    ax.set(xlabel="shear displacement (mm)", ylabel="load (kN per m of thickness)",
           title="direct shear: bolt bonds breaking on force, or on force and moment")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, OUT / "curves.png")
    plt.close(fig)


def main(argv):
    if argv[:1] == ["run"] and len(argv) == 2:
        run_one(argv[1])
    elif argv[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
