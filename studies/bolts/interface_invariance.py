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

Run alone (every case, then the table and figure):
    yade-double -n -x studies/bolts/interface_invariance.py [--quick]
or one case per job:
    yade-batch studies/bolts/interface_invariance.table studies/bolts/interface_invariance.py
then `yade-double -n -x studies/bolts/interface_invariance.py --collect`.
Writes results/interface/invariance.csv and invariance.png (raw per-run files in
results/interface/raw/, not committed).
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
from yade_scripts.bolts.interface_shear import InterfaceShearTest, run_interface_shear  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

OUT = REPO / "results" / "interface"
RAW = OUT / "raw"
DIAMETERS_M = (0.06, 0.15, 0.375)
SEEDS = (1, 2, 3)
COLUMNS = ["corrections", "mean_diameter_m", "seed", "particles", "ks_macro_over_input",
           "tau_peak_over_expected", "tau_at_2d_over_expected", "contact_length_over_width",
           "steps", "wall_s"]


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
        utils.readParamsFromTable(corrections="on", mean_diameter_m=0.375, seed=1,
                                  noTableOk=False)
        from yade.params import table as p  # where readParamsFromTable puts the row
        run_case(p.corrections, float(p.mean_diameter_m), int(p.seed))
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
