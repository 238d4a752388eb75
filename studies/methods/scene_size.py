"""Model no more than a scene needs: how small can the pull-out block be (issue 12, item 4,
pull-out part)?

Method. The fitted base pull-out case (studies/lab/pullout.py: the calibrated concrete, the
10 mm PIM bolt embedded 200 mm at the block's centre line, pulled at its head; the bearing
plate holds the top surface beyond 250 mm of the bolt, the base row is fixed, the sides are
free) on blocks cut down around the bolt, every other value kept (no refit):
    full   800 x 500 mm (the lab's block)
    w600   600 x 500 mm: the plate's bearing strips 50 mm wide instead of 150 mm
    h350   800 x 350 mm: the fixed base 150 mm below the bolt's tip instead of 300 mm
    w600_h350, w540_h300: both cut (the smallest keeps 20 mm of plate and 100 mm below the tip)
The lab block is unconfined, so a reduced block's boundary stress on its new faces is the
full block's far-field stress, zero: the cut faces stay free, and the test is whether the
pull's own stress field, bolt to plate and base, fits inside the smaller block. Each block
is packed afresh by the same generator (the seed gives a different packing in each
domain), so every domain runs at packing seeds 1-3 and is compared on the mean of the
seeds, with the seeds' standard error beside it.

Read from the boundary: the head load per metre of thickness (peak, displacement at peak,
the pre-peak stiffness between 10% and 50% of the peak, as the methods study reads it),
the failure mode and crack count, the particles, steps and wall time. A reduced block
holds when its mean peak and mean displacement at peak are within 3% of the full block's
(ACCEPT); the smallest that holds is the answer, and what it saves is its particles and
wall time over the full block's. Wall times are one core each with other jobs on the
other core, so they show the trend, not a benchmark (make bench measures cost).

Outputs (results/methods/scene_size/): <domain>_s<seed>.json and .csv per run (the lab's
run format), and results/methods/scene_size.csv (one row per run) and
scene_size_summary.csv (one row per domain: means, standard errors, changes against the
full block, whether it holds), scene_size.png.

Run: yade-double -n -j1 -x studies/methods/scene_size.py run DOMAIN SEED
     yade-double -n -j1 -x studies/methods/scene_size.py run-name DOMAIN_sSEED
     yade-double -n -j1 -x studies/methods/scene_size.py collect
`make methods-scene-size` runs all (a stored run is kept unless tools/stale.py calls it
stale).
"""
import math
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from studies.methods.pullout_methods import prepeak_stiffness_kN_per_mm  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases as lab_cases  # noqa: E402

OUT = REPO / "results" / "methods"
RUNS = OUT / "scene_size"
# domain: (block width m, block height m), the full (lab) block first
DOMAINS = {"full": (0.8, 0.5), "w600": (0.6, 0.5), "h350": (0.8, 0.35),
           "w600_h350": (0.6, 0.35), "w540_h300": (0.54, 0.3)}
SEEDS = (1, 2, 3)
ACCEPT = 0.03   # a reduced block's mean peak and displacement at peak within 3% of the full's
# measure (column of a run): the name of its change against the full block
MEASURES = {"peak_kN_per_m": "peak", "disp_at_peak_mm": "disp_at_peak",
            "prepeak_stiffness_kN_per_m_per_mm": "prepeak_stiffness"}


def run_name(domain: str, seed: int) -> str:
    return f"{domain}_s{seed}"


def domain_case(domain: str, seed: int):
    """The fitted base case on the domain's block, at packing seed `seed`."""
    if domain not in DOMAINS:
        raise ValueError(f"domain must be one of {sorted(DOMAINS)}, got {domain!r}")
    if int(seed) < 1:
        raise ValueError(f"seed (packing seed, -) must be a positive integer, got {seed!r}")
    width, height = DOMAINS[domain]
    return lab_cases.base_case("pullout").replace(width_m=width, height_m=height,
                                                  seed=int(seed))


def run_one(domain: str, seed: int):
    case = domain_case(domain, seed)
    result = lab_cases.run(case)
    lab_cases.save_run(RUNS, run_name(domain, seed), case, result,
                       extra={"domain": domain})
    print(run_name(domain, seed), lab_cases.measured(result), result.failure_mode, flush=True)


def run_rows() -> pd.DataFrame:
    rows = []
    for path in sorted(RUNS.glob("*.json")):
        data, (d, p) = lab_cases.read_run(RUNS, path.stem)
        s, par = data["summary"], data["parameters"]
        rows.append({"domain": data["domain"], "width_m": par["width_m"],
                     "height_m": par["height_m"], "seed": data["seed"],
                     "particles": s["particles"], "peak_kN_per_m": s["peak_kN_per_m"],
                     "disp_at_peak_mm": s["disp_at_peak_mm"],
                     "prepeak_stiffness_kN_per_m_per_mm": prepeak_stiffness_kN_per_mm(d, p),
                     "failure_mode": s["failure_mode"], "cracks": s["cracks"],
                     "steps": s["steps"], "wall_s": s["wall_s"],
                     "ms_per_step": 1e3 * s["wall_s"] / s["steps"],
                     "git_revision": data["git_revision"]})
    return pd.DataFrame(rows)


def domain_summary(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per domain: means over the seeds, their standard errors, the changes against
    the full block's means, and whether the domain holds (ACCEPT on peak and displacement)."""
    stats = {}
    for domain, g in runs.groupby("domain"):
        row = {"domain": domain, "width_m": g.width_m.iloc[0], "height_m": g.height_m.iloc[0],
               "seeds": len(g), "particles": g.particles.mean(), "wall_s": g.wall_s.mean(),
               "failure_modes": " ".join(sorted(set(g.failure_mode)))}
        for m in MEASURES:
            row[m] = g[m].mean()
            row[m + "_se"] = g[m].std(ddof=1) / math.sqrt(len(g)) if len(g) > 1 else math.nan
        stats[domain] = row
    if "full" not in stats:
        raise ValueError("no run of the full block stored: it is the reference")
    full = stats["full"]
    out = []
    for domain in DOMAINS:
        if domain not in stats:
            continue
        row = stats[domain]
        for m, name in MEASURES.items():
            row[name + "_change"] = row[m] / full[m] - 1
        row["particles_over_full"] = row["particles"] / full["particles"]
        row["wall_over_full"] = row["wall_s"] / full["wall_s"]
        row["holds"] = bool(abs(row["peak_change"]) <= ACCEPT
                            and abs(row["disp_at_peak_change"]) <= ACCEPT)
        out.append(row)
    return pd.DataFrame(out)


def smallest_that_holds(summary: pd.DataFrame):
    """The domain with the fewest particles among those that hold (None if none does)."""
    held = summary[summary.holds & (summary.domain != "full")]
    return None if held.empty else held.sort_values("particles").iloc[0]


def figure(runs: pd.DataFrame, summary: pd.DataFrame):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    full = summary[summary.domain == "full"].iloc[0]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, m, label in ((axes[0], "peak_kN_per_m", "peak (kN per m of thickness)"),
                         (axes[1], "disp_at_peak_mm", "displacement at peak (mm)")):
        ax.axhspan(full[m] * (1 - ACCEPT), full[m] * (1 + ACCEPT), color="0.9",
                   label=f"full block's mean +-{ACCEPT:.0%}")
        for _, r in summary.iterrows():
            g = runs[runs.domain == r.domain]
            ax.plot(g.particles, g[m], "o", ms=3, color="0.5")
            ax.errorbar(r.particles, r[m], yerr=r[m + "_se"], fmt="s", capsize=3,
                        label=f"{r.domain} ({r.width_m * 1e3:.0f} x {r.height_m * 1e3:.0f} mm)")
        ax.set(xlabel="particles", ylabel=label)
    axes[0].legend(fontsize=7)
    fig.suptitle("pull-out on reduced blocks, fitted values kept: seeds (dots), mean +- "
                 "standard error (squares)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, OUT / "scene_size.png")
    plt.close(fig)


def collect():
    runs = run_rows()
    if runs.empty:
        raise FileNotFoundError(f"no runs in {RUNS}: run `scene_size.py run DOMAIN SEED`")
    summary = domain_summary(runs)
    write_csv(OUT / "scene_size.csv", runs)
    write_csv(OUT / "scene_size_summary.csv", summary)
    figure(runs, summary)
    print(summary.to_string())
    best = smallest_that_holds(summary)
    print("smallest block that holds:", None if best is None else best.domain)


def main(argv):
    if argv[:1] == ["run"] and len(argv) == 3:
        run_one(argv[1], int(argv[2]))
    elif argv[:1] == ["run-name"] and len(argv) == 2:   # DOMAIN_sSEED, as make names a run
        domain, seed = argv[1].rsplit("_s", 1)
        run_one(domain, int(seed))
    elif argv[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
