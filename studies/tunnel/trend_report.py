"""The parametric studies along the release: what each bolt parameter does to the crown
before the final state, every seed shown, against what one case can resolve.

Why. The study figures of `tunnel.py collect` (<study>.png) plot the wall's maximum at
the final state. At 86 m the basic bolts are at the edge of stability, and whether a
crown comes to rest turns on changes as small as 1% of the bolt's mass (README, "The
rerun"), so a final state is a draw and its maximum is no trend. Along the release every
case passes the same stages on the same path and at the same rate; there the bolts'
effect is read as the crown's convergence against the unsupported case of the same
ground (overburden, seed, release rate).

Method. For every row of the parametric tables (length, number, overburden, friction,
normal_stiffness, shear_stiffness, lambda_install) whose case is stored: the crown's
inward displacement at lambda = 0.6, 0.9 and 1 (`tunnel.readings.release_at`) and its
change against the unsupported case with the same `readings.reference_key`: the same
overburden, seed, release rate and lambda at installation (the release pauses there for
the stage's equilibrium, and an unsupported row pauses at its own lambda_install:
lambda_install.table has one at each; a case whose reference is not stored reads nan, its
crown in release_trends.csv as measured), and on the same kind of ground: built in the
case's process, or (before 2026-12-24) a saved ground reloaded without CPM's contact state
(results/tunnel/README.md, top). The figures draw the built grounds' cases only; the
reloaded ones stay in the CSV, labelled. The bolt
model is each case's own record: rigid (the rerun's model) drawn filled, bonded (cases
from before the twelfth session's rerun, `tools/stale.py` calls them stale) hollow. What
one case can resolve: the basic case of seed 1 and its bolt mass x0.99 and x1.01
(bolt_mass.table), three runs that differ by nothing the crown should feel (the CSV's
`floor_run`); their range at each lambda is drawn as a grey band. The mass scaling's
own range (x1/4 to x4 of the bolt's mass, a choice of the method, which on the built
ground moves the crown by up to 7%: results/tunnel/README.md, `tunnel_means`) is drawn
as a hatched band: an effect inside it is within what the method's mass scaling alone
can change.

Run:  /usr/bin/python3 studies/tunnel/trend_report.py     (seconds; no YADE)
Writes results/tunnel/release_trends_lambda0.6.png, _lambda0.9.png and _lambda1.png,
release_trends.csv (study, case, value, seed, bolt_model, ground (built or reloaded), git_revision, crown_at_<lambda>_m, unsupported_crown_at_<lambda>_m,
crown_change_at_<lambda>: fraction, final_settled, wall_max_m, mass_scaling_run: a
bolt-mass run of seed 1 on a built ground, floor_run: one of them in FLOOR_MASS_FACTORS,
the noise floor) and
release_trends_provenance.json; release_pause_effect.csv: each unsupported case of lambda_install.table against
the one paused at 0.3 on the same ground (the place of the pause alone, same columns).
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
from yade_scripts.tunnel.parameters import LAMBDA_INSTALL  # noqa: E402
from yade_scripts.tunnel.readings import (bolt_model, reference_key, release_at,  # noqa: E402
                                          stored_cases)

OUT = REPO / "results" / "tunnel"
TABLES = REPO / "studies" / "tunnel"
LAMBDAS = (0.6, 0.9, 1.0)
FIGURE_LAMBDAS = (0.6, 0.9, 1.0)
"""0.6: before the rock around the crown fails, where one case resolves the crown to under
1%; 0.9: after, to a few per cent (the grey band); 1: the release's end, where on the
built grounds the bolts act most and the seeds differ most."""
STUDIES = (("length", "length_m", "bolt length (m)"), ("number", "n_bolts", "number of bolts"),
           ("overburden", "overburden_m", "overburden (m)"),
           ("friction", "mu", "interface friction coefficient (-)"),
           ("normal_stiffness", "kn", "interface normal stiffness (N/m^3)"),
           ("shear_stiffness", "ks", "interface shear stiffness (N/m^3)"),
           ("lambda_install", "lambda_install", "lambda at installation (-)"))
NOISE_TABLE = "bolt_mass"
FLOOR_MASS_FACTORS = (0.99, 1.0, 1.01)
"""The bolt-mass runs of the noise floor: a 1% change of the bolt's mass, which the crown
should not feel (x1/4 and x4 measurably reach it, so they are the mass scaling's range)."""
SEED_MARKERS = {1: "o", 2: "s", 3: "^"}


def noise_roles(study: str, seed: int, bolt_model: str, ground: str,
                bolt_mass_factor: float) -> tuple:
    """(mass_scaling_run, floor_run) of a case: a bolt-mass run of seed 1 with the rigid
    bolt on a built ground is the mass scaling's; of those, the ones of FLOOR_MASS_FACTORS
    are the noise floor (what one case resolves)."""
    mass_scaling = (study == NOISE_TABLE and seed == 1 and bolt_model == "rigid"
                    and ground == "built")
    floor = mass_scaling and any(abs(bolt_mass_factor - f) < 1e-9 for f in FLOOR_MASS_FACTORS)
    return bool(mass_scaling), bool(floor)


def ground_kind(data: dict) -> str:
    """'built' when the case's ground was built in memory for its run, in its own process
    or in the parent it was forked from (studies/tunnel/shared_ground.py; the same ground,
    number for number); its ground record then holds the ground's key (``tunnel.ground``
    GROUND_VERSION 2). Else 'reloaded' (a saved ground reloaded without CPM's contact
    state: results/tunnel/README.md, top)."""
    return "built" if "key" in (data.get("ground") or {}) else "reloaded"


def unsupported_cases() -> dict:
    """(ground kind, reference_key) -> the stored unsupported case, over every table: a
    bolted case is compared only with an unsupported one on the same kind of ground."""
    refs = {}
    for table in sorted(TABLES.glob("*.table")):
        if table.stem == "grc_check":
            continue
        for r, data in stored_cases([r for r in study.read_table(table) if r["support"] == "none"]):
            refs.setdefault((ground_kind(data), reference_key(r)), data)
    return refs


def reading(name: str, r: dict, data: dict, ref: dict | None) -> dict:
    w = study.case_wall(data)
    rec = {"study": name, "case": data["name"], "seed": int(r["seed"]),
           "bolt_model": bolt_model(data), "ground": ground_kind(data),
           "git_revision": str(data.get("git_revision"))[:7],
           "final_settled": w["settled"], "wall_max_m": w["max_wall_inward_m"]}
    for lam in LAMBDAS:
        crown = release_at(data, lam)["crown_inward_m"]
        base = release_at(ref, lam)["crown_inward_m"] if ref is not None else float("nan")
        rec[f"crown_at_{lam:g}_m"] = crown
        rec[f"unsupported_crown_at_{lam:g}_m"] = base
        rec[f"crown_change_at_{lam:g}"] = crown / base - 1.0
    return rec


def readings() -> pd.DataFrame:
    refs = unsupported_cases()
    records = []
    for name, column, _ in STUDIES + ((NOISE_TABLE, "bolt_mass_factor", ""),):
        for r, data in stored_cases(study.read_table(TABLES / f"{name}.table")):
            if r["support"] != "bolts":
                continue
            rec = reading(name, r, data, refs.get((ground_kind(data), reference_key(r))))
            rec["value"] = float(r[column])
            rec["mass_scaling_run"], rec["floor_run"] = noise_roles(
                name, rec["seed"], rec["bolt_model"], rec["ground"], rec["value"])
            records.append(rec)
    return pd.DataFrame(records)


def pause_effects(refs: dict) -> pd.DataFrame:
    """The place of the pause alone: each stored unsupported case of lambda_install.table
    against the unsupported case of the same ground paused at LAMBDA_INSTALL (0.3)."""
    records = []
    rows = [r for r in study.read_table(TABLES / "lambda_install.table") if r["support"] == "none"]
    for r, data in stored_cases(rows):
        base = refs.get((ground_kind(data), reference_key(dict(r, lambda_install=LAMBDA_INSTALL))))
        if base is None or base["name"] == data["name"]:
            continue
        rec = reading("pause", r, data, base)
        rec["value"] = float(r["lambda_install"])
        records.append(rec)
    return pd.DataFrame(records)


def draw(t: pd.DataFrame, lam: float):
    """The built grounds' cases only (those on reloaded grounds stay in the CSV)."""
    t = t[t.ground == "built"]
    col = f"crown_change_at_{lam:g}"
    noise = t[t.floor_run][col] * 100
    mass = t[t.mass_scaling_run][col] * 100
    fig, axes = plt.subplots(2, 4, figsize=(18, 8.5))
    for ax, (name, _, label) in zip(axes.flat, STUDIES):
        sub = t[t.study == name]
        for (seed, model), g in sub.groupby(["seed", "bolt_model"]):
            rigid = model == "rigid"
            ax.plot(g.value, 100 * g[col], SEED_MARKERS.get(seed, "x"), ms=7,
                    color=f"C{seed - 1}", mfc=f"C{seed - 1}" if rigid else "none",
                    label=f"seed {seed}, {model}")
        line = sub[(sub.seed == 1) & (sub.bolt_model == "rigid")].sort_values("value")
        ax.plot(line.value, 100 * line[col], "-", color="C0", lw=1)
        if len(noise) and name != "overburden":
            ax.axhspan(noise.min(), noise.max(), color="0.85", zorder=0)
        if len(mass) > len(noise) and name != "overburden":
            ax.axhspan(mass.min(), mass.max(), fill=False, hatch="//", ec="0.7", lw=0,
                       zorder=0)
        if name in ("normal_stiffness", "shear_stiffness"):
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel(f"crown at lambda {lam:g} vs unsupported (%)")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    info = axes.flat[-1]
    info.axis("off")
    band = (f"Grey band: the basic case of seed 1 and its\n"
            "bolt mass x0.99 and x1.01, range at\n"
            f"lambda {lam:g}: what one case can resolve\n"
            f"({noise.min():+.1f} to {noise.max():+.1f}%; n = {len(noise)}).\n"
            + (f"Hatched: bolt mass x1/4 to x4, the mass\n"
               f"scaling's range ({mass.min():+.1f} to {mass.max():+.1f}%).\n\n"
               if len(mass) > len(noise) else "\n")
            if len(noise) > 1 else
            "No grey band: the bolt-mass variants (what one\n"
            "case can resolve) have not run on built grounds.\n\n")
    info.text(0.0, 0.95, "Cases on built grounds only (built in memory\n"
              "for the case, or once per seed and forked;\n"
              "release_trends.csv keeps the reloaded\n"
              "grounds' cases, labelled).\n"
              "Filled: rigid bolt (the rerun's model).\n"
              "Hollow: bonded bolt.\n"
              "Line: seed 1, rigid.\n" + band +
              "Against the unsupported case of the same\n"
              "overburden, seed, release rate and lambda\n"
              "at installation (the release pauses there,\n"
              "with bolts or without).", va="top", fontsize=10)
    fig.suptitle(f"Along the release, lambda = {lam:g}: the crown's convergence with bolts "
                 "against without (86 m, 7 bolts of 8 m, mu 0.83, k_n 2e8, k_s 9e7, "
                 "installed at 0.3, unless varied)")
    fig.tight_layout()
    return fig


def main():
    t = readings()
    if t.empty:
        print("no stored parametric case")
        return
    t = t.sort_values(["study", "value", "seed"]).reset_index(drop=True)
    write_csv(OUT / "release_trends.csv", t)
    pauses = pause_effects(unsupported_cases())
    if not pauses.empty:
        write_csv(OUT / "release_pause_effect.csv", pauses.sort_values(["value", "seed"]))
    write_json(OUT / "release_trends_provenance.json", provenance(
        {"cases": sorted(t.case.unique()), "revisions": sorted(t.git_revision.unique())}))
    for lam in FIGURE_LAMBDAS:
        fig = draw(t, lam)
        tmp = OUT / f"release_trends_lambda{lam:g}.tmp.png"
        fig.savefig(tmp, dpi=100)
        plt.close(fig)
        os.replace(tmp, OUT / f"release_trends_lambda{lam:g}.png")
    cols = ["study", "value", "seed", "bolt_model"] + [f"crown_change_at_{x:g}" for x in LAMBDAS]
    with pd.option_context("display.width", 200):
        print(t[cols].to_string(index=False, float_format=lambda x: f"{x:.3g}"))


if __name__ == "__main__":
    main()
