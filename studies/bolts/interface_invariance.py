"""PIM invariance study: is the bolt-rock interface's response set by its parameters alone,
whatever the particle size and arrangement?

Method. An interface direct-shear test (yade_scripts/bolts/interface_shear.py): a bonded block
6 m x 2.5 m pressed with sigma_n = 0.5 MPa on a fixed straight bolt and sheared along it,
interface k_n = 2e8 N/m^3, k_s = 9e7 N/m^3, mu = 0.83, c = 0.2 MPa (the tunnel's values
with a cohesion added, so that contact areas matter for strength too). Three mean particle
diameters 2.5x apart (0.06, 0.15, 0.375 m), three packing seeds each, the PIM corrections
all on and all off (the plain smooth-joint law with areas pi min(R1, R2)^2).

Measured per run: macroscopic shear stiffness over the input k_s, peak shear stress over
mu sigma_n + c, and the shear stress after a slip of two mean diameters over the same.

These are the law's own read-outs (forces the law books, over the contact length it
covers): close to identities, kept as labelled diagnostics.

Boundary table (``--boundary``; the issue's read-outs, yade_scripts/bolts/interface_shear.py
module docstring): shear stress = the force the loading system applies to the platen
along the bolt over W t, normal stress as applied, shear displacement = the platen's
along the bolt. Per packing (d, seed) and bolt direction angle_deg (BOUNDARY_GEOMETRIES:
every seed at 0 deg, seed 1 also at 30 and 60 deg), four runs: the test with the
corrections on and off, and two block-compliance runs ("half": the interface's k_s halved;
"stiff": the interface glued, k_s and c x 1000). The block's stiffness is taken from
"half" (1/k_block = 2/k_platen(on) - 1/k_platen(half)), the same for the on and off tests
of a packing and angle, and ks_over_input = 1 / (1/k_platen - 1/k_block) / k_s. Writes
results/interface/boundary.csv (exactly BOUNDARY_COLUMNS), boundary_diagnostics.csv (the
same rows with the uncorrected platen stiffness, the stiff glue's correction, the
specimen's footprint on the bolt and the law's own ratios, each column named for what it
is) and boundary_angles.csv (the spread of each ratio over the angles of one packing).

Run alone (every case, then the table and figure):
    yade-double -n -x studies/bolts/interface_invariance.py [--quick]
    yade-double -n -x studies/bolts/interface_invariance.py --boundary [--quick]
or one case per job (both studies are in the table, column `study`):
    yade-batch studies/bolts/interface_invariance.table studies/bolts/interface_invariance.py
then `yade-double -n -x studies/bolts/interface_invariance.py --collect` (law) and
`... --collect-boundary`. Writes results/interface/invariance.csv and invariance.png (raw
per-run files in results/interface/raw/, not committed), and the boundary tables (raw
files in results/interface/raw_boundary/).
"""
import json
import os
import sys
import time

# yade -x gives scripts its own launcher as __file__: the package is found from the
# working directory (the repository root, as `make` runs it) or PYTHONPATH.
sys.path.insert(0, os.getcwd())

import numpy as np  # noqa: E402

from yade_scripts.bolts.interface import Corrections  # noqa: E402
from yade_scripts.bolts.interface_shear import (  # noqa: E402
    InterfaceShearTest, block_stiffness_Pa_per_m, boundary_ratios, run_interface_shear)
from yade_scripts.common.atomic_write import save_figure, write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

OUT = REPO / "results" / "interface"
RAW = OUT / "raw"
DIAMETERS_M = (0.06, 0.15, 0.375)
SEEDS = (1, 2, 3)
COLUMNS = ["corrections", "mean_diameter_m", "seed", "particles", "ks_macro_over_input",
           "tau_peak_over_expected", "tau_at_2d_over_expected", "contact_length_over_width",
           "steps", "wall_s"]

# ---- boundary table -------------------------------------------------------------------
RAW_BOUNDARY = OUT / "raw_boundary"
BOUNDARY_ANGLES_DEG = (0.0, 30.0, 60.0)
BOUNDARY_RUNS = ("on", "off", "half", "stiff")  # the tests, then the block-compliance runs
BLOCK_METHOD = "half"                            # the block stiffness used in ks_over_input
BOUNDARY_COLUMNS = ["corrections", "mean_diameter_m", "seed", "angle_deg", "particles",
                    "peak_over_expected", "after_2d_over_expected", "ks_over_input"]
BOUNDARY_DIAGNOSTICS = [
    "ks_platen_over_input",               # platen stiffness / k_s: block compliance included
    "block_stiffness_over_input",         # k_block / k_s from BLOCK_METHOD
    "ks_over_input_stiff_glue",           # ks_over_input with k_block from the stiff glue
    "block_stiffness_stiff_glue_over_input",
    "ks_contact_slip_over_input",         # boundary stress over the contact particles' slip
    "footprint_over_width",               # bolt length the block touches as laid / W
    "peak_unsmoothed_over_expected",      # largest single record of the slow phase
    "law_ks_macro_over_input", "law_tau_peak_over_expected", "law_tau_at_2d_over_expected",
    "law_sigma_n_over_applied", "law_contact_length_over_width",
    "steps", "wall_s"]


def boundary_geometries(diameters=DIAMETERS_M, seeds=SEEDS, angles=BOUNDARY_ANGLES_DEG):
    """(d, seed, angle_deg) of the boundary table: every seed at the first angle, the first
    seed at every angle (the direction check)."""
    return [(d, seed, a) for d in diameters for seed in seeds for a in angles
            if a == angles[0] or seed == seeds[0]]


def boundary_case_name(run: str, d: float, seed: int, angle_deg: float) -> str:
    return f"{run}_d{d:g}_s{seed}_a{angle_deg:g}"


def boundary_test(run: str, d: float, seed: int, angle_deg: float) -> InterfaceShearTest:
    base = InterfaceShearTest(mean_diameter_m=d, seed=seed, angle_deg=angle_deg,
                              corrections=Corrections.none() if run == "off" else Corrections())
    return base if run in ("on", "off") else base.for_block_compliance(run)


def run_boundary_case(run: str, d: float, seed: int, angle_deg: float, raw_dir=None):
    """One run of the boundary table; its raw file holds what collect_boundary needs."""
    raw_dir = RAW_BOUNDARY if raw_dir is None else raw_dir
    test = boundary_test(run, d, seed, angle_deg)
    r = run_interface_shear(test)
    row = {"run": run, "mean_diameter_m": d, "seed": seed, "angle_deg": angle_deg,
           "particles": r["particles"], "boundary": r["boundary"], "law": r["summary"],
           "steps": r["steps"], "wall_s": round(r["wall_s"], 1)}
    curve = r["curve"]
    keep = np.unique(np.linspace(0, len(curve["iter"]) - 1, 600).astype(int))
    data = {"row": row, "curve": {k: v[keep].tolist() for k, v in curve.items()},
            "provenance": provenance({"test": repr(test)}, seed=seed, wall_time_s=r["wall_s"])}
    write_json(raw_dir / f"{boundary_case_name(run, d, seed, angle_deg)}.json", data)
    print({k: v for k, v in row.items() if k != "law"}, flush=True)


def boundary_rows(raw_rows: list) -> list:
    """The table's rows (BOUNDARY_COLUMNS + BOUNDARY_DIAGNOSTICS) from the raw rows of
    run_boundary_case: one per test (on, off), its block stiffness from the block runs of
    the same packing and angle. A test whose block runs are missing gets NaN stiffnesses."""
    nan = float("nan")
    by_key = {(r["run"], r["mean_diameter_m"], r["seed"], r["angle_deg"]): r for r in raw_rows}
    rows = []
    for (run, d, seed, angle), r in sorted(by_key.items(), key=lambda kv: (
            kv[0][0] != "on", kv[0][1], kv[0][2], kv[0][3])):
        if run not in ("on", "off"):
            continue
        test = boundary_test(run, d, seed, angle)
        on = by_key.get(("on", d, seed, angle))
        k_on = on["boundary"]["platen_stiffness_Pa_per_m"] if on else None
        k_block = {}
        for kind in ("half", "stiff"):
            b = by_key.get((kind, d, seed, angle))
            k_block[kind] = (block_stiffness_Pa_per_m(kind, b["boundary"][
                "platen_stiffness_Pa_per_m"], k_on) if b and (kind != "half" or k_on) else None)
        ks = test.interface.shear_stiffness_N_per_m3
        ratios = boundary_ratios(test, r["boundary"], k_block[BLOCK_METHOD])
        glue = boundary_ratios(test, r["boundary"], k_block["stiff"])
        law = r.get("law", {})
        b = r["boundary"]
        rows.append({
            "corrections": run, "mean_diameter_m": d, "seed": seed, "angle_deg": angle,
            "particles": r["particles"], **ratios,
            "ks_platen_over_input": b["ks_platen_over_input"],
            "block_stiffness_over_input": (k_block[BLOCK_METHOD] / ks
                                           if k_block[BLOCK_METHOD] else nan),
            "ks_over_input_stiff_glue": glue["ks_over_input"],
            "block_stiffness_stiff_glue_over_input": (k_block["stiff"] / ks
                                                      if k_block["stiff"] else nan),
            "ks_contact_slip_over_input": b.get("ks_contact_slip_over_input", nan),
            "footprint_over_width": b.get("footprint_over_width", nan),
            "peak_unsmoothed_over_expected": b.get("peak_unsmoothed_over_expected", nan),
            **{f"law_{k}": law.get(k, nan) for k in (
                "ks_macro_over_input", "tau_peak_over_expected", "tau_at_2d_over_expected",
                "sigma_n_over_applied", "contact_length_over_width")},
            "steps": r["steps"], "wall_s": r["wall_s"]})
    return rows


def angle_spread(table):
    """Per test and packing (corrections, d, seed) seen at more than one angle: the spread
    (max - min) over the angles of each ratio, and the largest |ratio / ratio at 0 - 1|."""
    out = []
    for (corr, d, seed), g in table.groupby(["corrections", "mean_diameter_m", "seed"],
                                            sort=False):
        if g.angle_deg.nunique() < 2:
            continue
        row = {"corrections": corr, "mean_diameter_m": d, "seed": seed,
               "angles_deg": " ".join(f"{a:g}" for a in sorted(g.angle_deg))}
        ref = g.sort_values("angle_deg").iloc[0]
        for col in ("peak_over_expected", "after_2d_over_expected", "ks_over_input"):
            row[f"{col}_spread"] = float(g[col].max() - g[col].min())
            row[f"{col}_max_rel_to_first_angle"] = float((g[col] / ref[col] - 1.0).abs().max())
        out.append(row)
    return out


def collect_boundary(raw_dir=None, out_dir=None):
    import pandas as pd
    raw_dir = RAW_BOUNDARY if raw_dir is None else raw_dir
    out_dir = OUT if out_dir is None else out_dir
    runs = [json.loads(p.read_text()) for p in sorted(raw_dir.glob("*.json"))]
    if not runs:
        raise SystemExit(f"no runs in {raw_dir}: run the boundary study first")
    rows = boundary_rows([r["row"] for r in runs])
    table = pd.DataFrame(rows, columns=BOUNDARY_COLUMNS + BOUNDARY_DIAGNOSTICS)
    write_text(out_dir / "boundary.csv",
               table[BOUNDARY_COLUMNS].to_csv(index=False, float_format="%.5g"))
    write_text(out_dir / "boundary_diagnostics.csv", table.to_csv(index=False,
                                                                   float_format="%.5g"))
    spread = pd.DataFrame(angle_spread(table))
    write_text(out_dir / "boundary_angles.csv", spread.to_csv(index=False, float_format="%.5g"))
    write_json(out_dir / "boundary_provenance.json", {"runs": [r["provenance"] for r in runs]})
    print(table[BOUNDARY_COLUMNS].to_string(index=False))
    if len(spread):
        print(spread.to_string(index=False))
    return table


def table_text() -> str:
    """The yade-batch table: the law study's rows, then the boundary study's."""
    lines = ["study corrections mean_diameter_m seed angle_deg"]
    for d in reversed(DIAMETERS_M):
        for seed in SEEDS:
            for corrections in ("on", "off"):
                lines.append(f"'law' '{corrections}' {d:g} {seed} 0")
    for d, seed, angle in sorted(boundary_geometries(), key=lambda g: (-g[0], g[1], g[2])):
        for run in BOUNDARY_RUNS:
            lines.append(f"'boundary' '{run}' {d:g} {seed} {angle:g}")
    return "\n".join(lines) + "\n"


def case_name(corrections: str, d: float, seed: int) -> str:
    return f"{corrections}_d{d:g}_s{seed}"


def run_case(corrections: str, d: float, seed: int):
    test = InterfaceShearTest(mean_diameter_m=d, seed=seed,
                              corrections=Corrections() if corrections == "on"
                              else Corrections.none())
    r = run_interface_shear(test)
    row = {"corrections": corrections, "mean_diameter_m": d, "seed": seed,
           "particles": r["particles"], **r["summary"], "steps": r["steps"],
           "wall_s": round(r["wall_s"], 1)}
    curve = r["curve"]
    keep = np.unique(np.linspace(0, len(curve["iter"]) - 1, 400).astype(int))
    data = {"row": row, "curve": {k: v[keep].tolist() for k, v in curve.items()},
            "provenance": provenance({"test": repr(test)}, seed=seed, wall_time_s=r["wall_s"])}
    write_json(RAW / f"{case_name(corrections, d, seed)}.json", data)
    print(row, flush=True)


def collect():
    import pandas as pd
    runs = [json.loads(p.read_text()) for p in sorted(RAW.glob("*.json"))]
    if not runs:
        raise SystemExit("no runs in results/interface/raw: run the study first")
    table = pd.DataFrame([r["row"] for r in runs])[COLUMNS].sort_values(
        ["corrections", "mean_diameter_m", "seed"], ascending=[False, True, True])
    write_text(OUT / "invariance.csv", table.to_csv(index=False, float_format="%.5g"))
    write_json(OUT / "invariance_provenance.json",
                      {"runs": [r["provenance"] for r in runs]})
    plot(runs, table)
    print(table.to_string(index=False))


def plot(runs, table):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    colors = {d: c for d, c in zip(DIAMETERS_M, ("tab:blue", "tab:orange", "tab:green"))}
    for r in runs:
        row, c = r["row"], r["curve"]
        d = row["mean_diameter_m"]
        expected = 0.83 * 0.5e6 * row.get("sigma_n_over_applied", 1.0) + 2e5
        axes[0 if row["corrections"] == "on" else 1].plot(
            np.array(c["shear_disp_m"]) / d, np.array(c["shear_stress_Pa"]) / expected,
            color=colors.get(d, "k"), lw=0.8, alpha=0.8,
            label=f"d = {d:g} m" if row["seed"] == 1 else None)
    for ax, title in zip(axes[:2], ("PIM corrections on", "corrections off (smooth joint)")):
        ax.set(title=title, xlabel="shear displacement / mean diameter",
               ylabel="tau / (mu sigma_n + c)", ylim=(0, 1.2))
        ax.axhline(1.0, color="k", lw=0.5, ls="--")
        ax.legend(fontsize=8)
    ax = axes[2]
    for i, (col, label) in enumerate((("ks_macro_over_input", "k_s macro / input"),
                                      ("tau_peak_over_expected", "peak / expected"),
                                      ("tau_at_2d_over_expected", "at 2d / expected"))):
        for j, mode in enumerate(("on", "off")):
            sub = table[table.corrections == mode]
            ax.scatter(np.log(sub.mean_diameter_m) + 0.06 * (i - 1), sub[col],
                       marker="o" if mode == "on" else "x", s=18,
                       color=("tab:blue", "tab:orange", "tab:green")[i],
                       label=f"{label} ({mode})")
    ax.axhspan(0.95, 1.05, color="0.9", zorder=0, label="within 5%")
    ax.set(xticks=np.log(DIAMETERS_M), xticklabels=[f"{d:g}" for d in DIAMETERS_M],
           xlabel="mean particle diameter (m)", ylabel="macro / input", title="every run")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save_figure(fig, OUT / "invariance.png")


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(study="law", corrections="on", mean_diameter_m=0.375, seed=1,
                                  angle_deg=0.0, noTableOk=False)
        from yade.params import table as p  # where readParamsFromTable puts the row
        if p.study == "boundary":
            run_boundary_case(p.corrections, float(p.mean_diameter_m), int(p.seed),
                              float(p.angle_deg))
        else:
            run_case(p.corrections, float(p.mean_diameter_m), int(p.seed))
        return
    if "--table" in argv:
        print(table_text(), end="")
        return
    if "--collect-boundary" in argv:
        collect_boundary()
        return
    if "--boundary" in argv:
        quick = "--quick" in argv
        geometries = boundary_geometries(DIAMETERS_M[1:] if quick else DIAMETERS_M,
                                         SEEDS[:1] if quick else SEEDS)
        for d, seed, angle in sorted(geometries, key=lambda g: (-g[0], g[1], g[2])):
            for run in BOUNDARY_RUNS:  # coarse first: early numbers
                if not (RAW_BOUNDARY / f"{boundary_case_name(run, d, seed, angle)}.json"
                        ).exists() or "--rerun" in argv:
                    run_boundary_case(run, d, seed, angle)
        collect_boundary()
        return
    if "--collect" not in argv:
        diameters = DIAMETERS_M[1:] if "--quick" in argv else DIAMETERS_M
        seeds = SEEDS[:1] if "--quick" in argv else SEEDS
        for d in reversed(diameters):  # coarse first: early numbers
            for seed in seeds:
                for corrections in ("on", "off"):
                    if not (RAW / f"{case_name(corrections, d, seed)}.json").exists() \
                            or "--rerun" in argv:
                        run_case(corrections, d, seed)
    collect()


if __name__ == "__main__":
    started = time.time()
    main(sys.argv[1:])
    print(f"interface invariance: {time.time() - started:.0f} s")
