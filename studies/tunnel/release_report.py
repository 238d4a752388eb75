"""The release rate, bolted against unsupported (after the release_rate table has run).

Why. The release_rate table varies how long the release takes (s per unit lambda) on the
basic case, and, at 48 s, on the unsupported one too. The study figure of `tunnel.py
collect` (release_rate.png) draws one series per table and cannot tell the two supports
apart at one release time; this report draws them apart, along the whole release.

Method. Every stored case of studies/tunnel/release_rate.table and the support table's
cases of the same seeds (12 s per unit lambda): the crown's and the perimeter mean's
inward displacement against lambda (the release curve), bolted solid and unsupported
dashed, one colour per release time; and each case's final state (settled or moving, the
wall's maximum, `tunnel.study.case_wall`). The question it answers: along the release, and
at the end, does the slower release change what the bolts do?

Run:  /usr/bin/python3 studies/tunnel/release_report.py     (seconds; no YADE)
Writes results/tunnel/release_curves.png, release_curves_provenance.json and release_curves.csv (case, support, seed,
release_time_s, lambda, crown_inward_m, mean_inward_m, final_settled, wall_max_m,
git_revision: one row per record of each release curve).
"""
import os
import sys

sys.path.insert(0, os.getcwd())

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import study  # noqa: E402
from yade_scripts.tunnel.readings import stored_cases  # noqa: E402

OUT = REPO / "results" / "tunnel"
TABLES = REPO / "studies" / "tunnel"


def cases():
    """(row, stored case) of the release_rate table, and the support table's at its seeds."""
    rows = study.read_table(TABLES / "release_rate.table")
    seeds = {r["seed"] for r in rows}
    rows += [r for r in study.read_table(TABLES / "support.table") if r["seed"] in seeds]
    return stored_cases(rows)


def main():
    records = []
    for r, data in cases():
        w = study.case_wall(data)
        for p in data["release_curve"]:
            records.append({"case": data["name"], "support": r["support"], "seed": r["seed"],
                            "release_time_s": r["release_time_s"], "lambda": p["lambda"],
                            "crown_inward_m": p["crown_inward_m"],
                            "mean_inward_m": p["mean_inward_m"],
                            "final_settled": w["settled"], "wall_max_m": w["max_wall_inward_m"],
                            "git_revision": data.get("git_revision")})
    t = pd.DataFrame(records)
    if t.empty:
        print("no stored release_rate case")
        return
    write_csv(OUT / "release_curves.csv", t)
    write_json(OUT / "release_curves_provenance.json", provenance(
        {"cases": sorted(t.case.unique()),
         "revisions": sorted({str(x) for x in t.git_revision.unique()})}))
    seeds = sorted(t.seed.unique())
    times = sorted(t.release_time_s.unique())
    colours = dict(zip(times, plt.cm.viridis([i / max(1, len(times) - 1) for i in range(len(times))])))
    fig, axes = plt.subplots(2, len(seeds), figsize=(5.5 * len(seeds), 8), squeeze=False,
                             sharex=True)
    for j, seed in enumerate(seeds):
        groups = t[t.seed == seed].groupby(["support", "release_time_s", "case"], sort=False)
        for (support, rt, name), g in sorted(groups, key=lambda kv: (kv[0][0] != "bolts", kv[0][1])):
            end = g.iloc[-1]
            state = "settled" if end.final_settled else "moving"
            label = (f"{'bolted' if support == 'bolts' else 'unsupported'}, {rt:g} s: {state}, "
                     f"wall max {end.wall_max_m:.2f} m")
            style = "-" if support == "bolts" else "--"
            for i, col in enumerate(("crown_inward_m", "mean_inward_m")):
                axes[i][j].plot(g["lambda"], g[col], style, color=colours[rt], label=label)
        for i, what in enumerate(("crown", "perimeter mean")):
            ax = axes[i][j]
            ax.set_ylabel(f"{what} inward displacement (m)")
            ax.set_title(f"seed {seed}: {what} along the release")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, title="support, release time per unit lambda: final state")
        axes[1][j].set_xlabel("lambda (stress released)")
    fig.suptitle("Release rate: 86 m, 7 rigid bolts of 8 m installed at lambda 0.3, or none\n"
                 "(final state after the release: the settling rule within 20,000 steps)")
    fig.tight_layout()
    tmp = OUT / "release_curves.tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, OUT / "release_curves.png")
    ends = t.groupby("case").tail(1)[["case", "support", "seed", "release_time_s",
                                       "final_settled", "wall_max_m"]]
    print(ends.to_string(index=False))


if __name__ == "__main__":
    main()
