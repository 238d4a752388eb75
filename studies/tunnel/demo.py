"""Demo of the main job: a bolted tunnel against an unsupported one, on the quick preset.

Method. The tunnel study's scene and stages (studies/tunnel/tunnel.py), reduced
(yade_scripts/tunnel/presets.py): an 80 m x 80 m domain of the calibrated tunnel_rock at
2 m particles, gravity, fixed base, roller sides, free surface; a 16 m tunnel with its crown
24 m deep. Stage 1, geostatic equilibrium (built in each case's process); stage 2, the stress on the
opening released as (1 - lambda); stage 3, five 5 m radial bolts over the crown and
sidewalls installed at lambda = 0.3, then release to lambda = 1 and cycle to equilibrium.
The same ground is excavated twice: without support and with the bolts.

Measured: the inward displacement of the perimeter particles against angle, the wall's
convergence read over 30 deg stretches of wall (yade_scripts/tunnel/wall.py: its maximum,
crown and sidewalls, a detached grain left out) beside the largest particle value, the bolts' largest axial force, cracks, and the cost (steps, wall
time). The closed form's convergence of the same rock (Mohr-Coulomb ground reaction curve,
yade_scripts/tunnel/closed_form.py, at the tunnel centre's rho g z, no support) is drawn as
a scale, not as a check: the scene has gravity and K0 < 1 (the check is make grc-check).

Run:  yade-double -n -j1 -x studies/tunnel/demo.py     (make demo; about 2 minutes)
Writes results/demo/tunnel_demo.csv (one row per case), tunnel_demo.png (inward
displacement around the perimeter, both cases) and tunnel_demo.json (both cases'
summaries, bolts and provenance), each written then renamed.
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402
from yade_scripts.tunnel import closed_form, wall  # noqa: E402
from yade_scripts.tunnel.study import _jsonable  # noqa: E402
from yade_scripts.tunnel.presets import QUICK_BOLTS, quick_case  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

OUT = REPO / "results" / "demo"
CASES = {"unsupported": dict(bolts=None), "bolted": dict(bolts=QUICK_BOLTS)}


def main():
    from yade import O
    started = time.time()
    rows, details = [], {}
    for label, changes in CASES.items():
        case = quick_case(name=f"demo_{label}", **changes)
        t0 = time.time()
        result = run_case(case, Progress(case.name))
        O.reset()
        s = result.summary
        p = result.perimeter
        w = wall.geometric_wall(p["angle_deg"], p["inward_m"], case.geometry.mean_diameter_m)
        rows.append({"case": label, "particles": s["particles"],
                     "max_wall_inward_m": w["max_wall_inward_m"],
                     "crown_wall_m": w["crown_wall_m"], "sidewall_wall_m": w["sidewall_wall_m"],
                     "detached_perimeter_particles": w["detached"],
                     "max_inward_m": s["max_inward_m"], "mean_inward_m": s["mean_inward_m"],
                     "crown_inward_m": s["crown_inward_m"],
                     "sidewall_inward_m": s["sidewall_inward_m"],
                     "max_bolt_force_N": s.get("max_bolt_force_N", 0.0),
                     "cracks": s["cracks"], "steps": result.stages["total"]["steps"],
                     "wall_s": time.time() - t0})
        details[label] = _jsonable({"summary": s, "wall": w, "perimeter": p,
                                    "bolts": result.bolts, "stages": result.stages})
    case = quick_case()
    rock = load_material(case.material)
    closed = closed_form.from_material(rock, case.hydrostatic_for_overburden(),
                                       case.geometry.radius_m).convergence_m(0.0)
    figure(details, closed)
    write_csv(OUT / "tunnel_demo.csv", rows)
    write_json(OUT / "tunnel_demo.json", _jsonable({
        "cases": details, "rows": rows, "closed_form_convergence_m": closed,
        **provenance({"preset": "yade_scripts/tunnel/presets.py", "cases": list(CASES)},
                     seed=case.geometry.seed, wall_time_s=time.time() - started)}))
    for r in rows:
        print(f"{r['case']}: wall convergence max {1e3 * r['max_wall_inward_m']:.0f} mm "
              f"(largest particle {1e3 * r['max_inward_m']:.0f} mm), crown "
              f"{1e3 * r['crown_inward_m']:.0f} mm, largest bolt force "
              f"{r['max_bolt_force_N'] / 1e3:.0f} kN, {r['cracks']} cracks, "
              f"{r['wall_s']:.0f} s", flush=True)


def figure(details, closed_m):
    """Inward displacement against angle, both cases; the axis is the wall's scale, and a
    detached grain beyond it is drawn as a triangle at the top with its value."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8.0, 4.6))
    top = 1e3 * max(1.5 * max(d["wall"]["max_wall_inward_m"] for d in details.values()),
                    1.2 * closed_m)
    for n, ((label, d), colour) in enumerate(zip(details.items(), ("tab:blue", "tab:orange"))):
        p, w = d["perimeter"], d["wall"]
        order = sorted(range(len(p["angle_deg"])), key=lambda k: p["angle_deg"][k])
        a = [p["angle_deg"][k] for k in order]
        u = [1e3 * p["inward_m"][k] for k in order]
        ax.plot(a, [min(x, top) for x in u], ".-", ms=5, lw=0.8, color=colour,
                label=f"{label}: wall max {1e3 * w['max_wall_inward_m']:.0f} mm, crown "
                      f"{1e3 * w['crown_wall_m']:.0f} mm")
        for x, y in zip(a, u):
            if y > top:
                ax.plot(x, top, "^", color=colour, ms=8)
                ax.annotate(f"{y:.0f} mm (detached grain)", (x, top), xytext=(6, -12 - 11 * n),
                            textcoords="offset points", fontsize=7, color=colour)
    for b in details["bolted"]["bolts"]:
        ax.axvline(b["angle_deg"] % 360.0, color="0.7", lw=0.8, zorder=0)
    ax.axhline(1e3 * closed_m, color="k", ls="--", lw=0.8,
               label=f"Mohr-Coulomb closed form at the centre's p0, K0 = 1 ({1e3 * closed_m:.0f} mm; a scale)")
    ax.set(xlim=(0, 360), ylim=(None, top * 1.05), xticks=range(0, 361, 45),
           xlabel="angle from +x, counter-clockwise (deg; crown 90, sidewalls 0 and 180)",
           ylabel="inward displacement (mm)",
           title="Quick preset (80 m domain, 16 m tunnel, 2 m particles): perimeter particles;"
                 "\ngrey lines: the bolts' angles")
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, OUT / "tunnel_demo.png")


if __name__ == "__main__":
    main()
