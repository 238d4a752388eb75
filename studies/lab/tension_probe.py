"""Do the lab tests' cracks depend on the concrete's tensile strength? (issue 13 item 4)

Why. The calibrated concretes have UCS / tensile strength 3.9; concrete has about 10.
CPM's contact parameters move the ratio to about 7 at most (studies/rock/tension_ratio.py),
so the calibration has no tension target. The issue asks for one only if a test's cracks
depend on it: this measures whether they do.

Method. One variant of each concrete, its tensile strength about halved with its UCS and
E nearly kept: tension_ratio's variant VARIANT (eps_0 x0.4, sigma_t x6, contact friction
70 deg, rel_ductility 60, ks/kn x1.5), measured there on concrete_pullout at 20 mean
diameters wide, seeds 1-3: T 9.54 -> 4.79 MPa (-50%), UCS 36.6 -> 32.2 MPa (-12%), E
28.2 -> 30.7 GPa (+9%), nu 0.22 -> 0.27. The same multipliers are applied to
concrete_shear (not measured there). Derived, not calibrated:
data/materials/<concrete>_tension_half.json (``derive``). Each case runs on the
calibrated concrete and on its variant, nothing else changed, at packing seed 1:
  pullout_psi10   Table 1's pull-out with the bolt included and psi = 10 deg, no lateral
                  stress (studies/lab/table1_mechanisms.py's psi10_included_conf0MPa): the
                  one lab run that cracks the concrete off the interface (cone-bond);
  pullout_fitted  the pull-out by its mechanism as fitted (psi 0.91 deg over s_d 3.57 mm,
                  ``lab.cases.mechanism_case``): 28 cracks, none off the interface;
  shear_fitted    the fitted direct shear (``lab.cases.base_case("shear")``): no cracks.
Read from the boundary (the head load, or the fixed box's reaction, per metre of
thickness: peak, displacement at peak) and from the concrete (cracked bonds at the end,
how many off the bolt's interface, the failure mode).

Run:    yade-double -n -j1 -x studies/lab/tension_probe.py derive
        yade-double -n -j1 -x studies/lab/tension_probe.py run CASE_MATERIAL
                (e.g. pullout_psi10_tension_half; MATERIAL: calibrated | tension_half)
        yade-double -n -j1 -x studies/lab/tension_probe.py collect
`make lab-tension-probe` runs all of it.
Writes: results/lab/tension_probe/<case>_<material>.{json,csv}, _cracks.csv per run,
        summary.csv, cracks.png (the crack maps of pullout_psi10 on both concretes).
"""
import dataclasses
import json
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402
from yade_scripts.rock.materials import load_material, material_path, save_material  # noqa: E402

sys.path.insert(0, str(REPO / "studies" / "rock"))
from tension_ratio import VARIANTS, variant_params  # noqa: E402  (the variant: one place)

OUT = REPO / "results" / "lab" / "tension_probe"
VARIANT = "sigma_t x6, friction 70"
SUFFIX = "_tension_half"
CASES = ("pullout_psi10", "pullout_fitted", "shear_fitted")
MATERIALS = ("calibrated", "tension_half")


def variant_name(concrete: str) -> str:
    return concrete + SUFFIX


def derive():
    """Write each concrete's variant (data/materials/<concrete>_tension_half.json)."""
    for concrete in ("concrete_pullout", "concrete_shear"):
        base = load_material(concrete)
        variant = dataclasses.replace(
            base, name=variant_name(concrete), cpm=variant_params(base.cpm, VARIANTS[VARIANT]),
            achieved={},  # not calibrated: what the change does is in tension_ratio.csv
            provenance={"derived_from": f"data/materials/{concrete}.json",
                        "change": f"studies/rock/tension_ratio.py variant {VARIANT!r}: "
                                  f"{VARIANTS[VARIANT]}",
                        "by": "studies/lab/tension_probe.py derive",
                        "base_git_revision": base.provenance.get("git_revision")})
        print("wrote", save_material(variant))


def probe_case(name: str, material: str):
    """The lab case ``name`` on the calibrated concrete or on its variant."""
    if name not in CASES:
        raise ValueError(f"CASE must be one of {CASES}, got {name!r}")
    if material not in MATERIALS:
        raise ValueError(f"MATERIAL must be one of {MATERIALS}, got {material!r}")
    if name == "pullout_psi10":
        case = cases.table1_case("pullout")
        interface = dataclasses.replace(case.interface, cohesion_Pa=0.0,
                                        cohesion_breaks_on_slip=False, dilation_angle_deg=10.0)
        case = case.replace(interface=interface, included=True, confining_stress_Pa=0.0)
    elif name == "pullout_fitted":
        case = cases.mechanism_case(seed=1)
    else:
        case = cases.base_case("shear")
    if material == "tension_half":
        if not material_path(variant_name(case.material)).exists():
            raise FileNotFoundError(f"{material_path(variant_name(case.material))} is missing:"
                                    " run `tension_probe.py derive` first")
        case = case.replace(material=variant_name(case.material))
    return case


def split_label(label: str) -> tuple:
    """(case, material) of a run's label <case>_<material>."""
    for material in MATERIALS:
        if label.endswith("_" + material):
            return label[:-len(material) - 1], material
    raise ValueError(f"a run is CASE_MATERIAL with CASE in {CASES} and MATERIAL in "
                     f"{MATERIALS}, got {label!r}")


def runaway_record(case, label: str, error) -> dict:
    """What the scene holds when the kinetic-energy guard stopped a run: the step, the
    guard's reason, and the fastest bodies (where they are against the bolt, how fast)."""
    from yade import O
    from yade_scripts.common.provenance import provenance
    bodies = []
    for b in O.bodies:
        if b is None or b.shape is None or not hasattr(b.shape, "radius"):
            continue
        v = b.state.vel
        bodies.append((float(v.norm()), b.id, float(b.state.pos[0]), float(b.state.pos[1]),
                       float(0.5 * b.state.mass * v.squaredNorm())))
    bodies.sort(reverse=True)
    axis_x = 0.5 * case.width_m if hasattr(case, "width_m") else float("nan")
    fastest = [{"id": i, "speed_m_per_s": sp, "x_m": x, "y_m": y,
                "distance_from_bolt_axis_m": abs(x - axis_x), "kinetic_energy_J": ke}
               for sp, i, x, y, ke in bodies[:20]]
    return {"name": label, "runaway": str(error), "step": int(O.iter),
            "time_s": float(O.time), "kinetic_energy_J": float(sum(b[4] for b in bodies)),
            "kinetic_energy_of_the_20_fastest_J": float(sum(b[4] for b in bodies[:20])),
            "fastest": fastest,
            **provenance(cases.case_parameters(case), seed=getattr(case, "seed", None))}


def run(label: str):
    """Run one probe case and store it; a run the kinetic-energy guard stops is stored as
    <label>_runaway.json (what the scene held then) and the error raised again."""
    from yade_scripts.common.atomic_write import write_json
    from yade_scripts.common.guards import RunawayError
    name, material = split_label(label)
    case = probe_case(name, material)
    try:
        result = cases.run(case)
    except RunawayError as error:
        write_json(OUT / f"{label}_runaway.json", runaway_record(case, label, error))
        raise
    cases.save_run(OUT, label, case, result, {"case": name, "concrete": material},
                   with_cracks=True)
    print(label, cases.measured(result), result.failure_mode, flush=True)


def collect():
    rows = []
    for name in CASES:
        for material in MATERIALS:
            path = OUT / f"{name}_{material}.json"
            runaway = OUT / f"{name}_{material}_runaway.json"
            if not path.exists() and runaway.exists():
                r = json.loads(runaway.read_text())
                rows.append({"case": name, "concrete": material, "failure_mode":
                             f"runaway at step {r['step']}: {r['runaway']}",
                             "steps": r["step"], "revision": r["git_revision"][:12]})
                continue
            if not path.exists():
                continue
            d = json.loads(path.read_text())
            s = d["summary"]
            cracks = cases.read_cracks(OUT / f"{name}_{material}_cracks.csv")
            rows.append({"case": name, "concrete": material, "material": d["material"]["name"],
                         "peak_kN_per_m": s["peak_kN_per_m"],
                         "disp_at_peak_mm": s["disp_at_peak_mm"],
                         "failure_mode": s["failure_mode"], "cracks": s["cracks"],
                         "tensile_cracks": int(sum(k == "tensile" for k in cracks["kind"])),
                         "off_interface_cracks": s.get("off_interface_cracks"),
                         "steps": s["steps"], "wall_s": round(s["wall_s"], 1),
                         "revision": d["git_revision"][:12]})
    table = pd.DataFrame(rows)
    for name in CASES:       # each variant against its calibrated pair
        t = table[table.case == name].set_index("concrete")
        if set(MATERIALS) <= set(t.index):
            k = (table.case == name) & (table.concrete == "tension_half")
            table.loc[k, "peak_vs_calibrated"] = (t.loc["tension_half", "peak_kN_per_m"]
                                                  / t.loc["calibrated", "peak_kN_per_m"] - 1)
    write_csv(OUT / "summary.csv", table)
    print(table.to_string(index=False))
    _crack_maps()


def _crack_maps():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from yade_scripts.lab import report as lab_report
    present = [m for m in MATERIALS if (OUT / f"pullout_psi10_{m}.json").exists()]
    if not present:
        return
    fig, axes = plt.subplots(1, len(present), figsize=(6 * len(present), 4.8), squeeze=False)
    for ax, material in zip(axes.flat, present):
        label = f"pullout_psi10_{material}"
        s = json.loads((OUT / f"{label}.json").read_text())["summary"]
        cracks = cases.read_cracks(OUT / f"{label}_cracks.csv")
        lab_report.plot_pullout_crack_map(
            ax, probe_case("pullout_psi10", material), cracks,
            title=f"psi 10 deg, {material} concrete: failure {s['failure_mode']}\n"
                  f"{len(cracks['kind'])} cracked bonds, {s['off_interface_cracks']} off the "
                  f"interface; peak {s['peak_kN_per_m']:.0f} kN/m")
        ax.title.set_fontsize(10)
    fig.tight_layout()
    save_figure(fig, OUT / "cracks.png")
    plt.close(fig)


if __name__ == "__main__":
    args = sys.argv[1:]
    if args == ["derive"]:
        derive()
    elif args[:1] == ["run"] and len(args) == 2:
        run(args[1])
    elif args == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)
