"""Progressive slip against the shear-lag closed form: does a bolt of bonded balls on the PIM
interface, pulled out of a bonded block, carry load along its length as a fully grouted bolt
does, before and after its interface starts to slip, whatever the particle size?

Method. An elastic bolt pulled out of an elastic bonded block (yade_scripts/bolts/
shear_lag_test.py): embedded length L = 2 m, bolt of 0.1 m balls whose bonds never break,
axial stiffness EA = t k_s L^2 / 2 (beta L = 2), in a block 2.5 m x 1.2 m of never-damaging
CPM rock held at its top and bottom rows only; interface k_s = 2e7 N/m^3, k_n = 1e8 N/m^3,
friction 0 and a cohesion tau_max = 20 kPa kept while slipping (elastic-perfectly plastic),
seated closed by a closure of 1% of tau_max / k_s; the bolt moves along its axis only.
The head is pulled out at a constant rate reaching the closed form's peak displacement
(3 tau_max / k_s) after 20 periods of the bolt on its interface, to 1.5 times it.
Three mean particle diameters 2x apart (0.2, 0.1, 0.05 m: L/d = 10, 20, 40; t = d), three
packing seeds each, and three sets of PIM corrections: all on; all off (the plain smooth
joint, areas pi min(R, r)^2); all on but surplus force recapture (``no_recapture``: once a
contact slips, its excess is lost, as the closed form's plastic interface does; with no
contact arriving or ending, which the runs check, normal redistribution has nothing to
act on, so this isolates recapture).

Measured per run from YADE's bodies and bonds (not from the law's bookkeeping): the head
load (the force on the pulled ball; the held rows' reaction as a check), the head
displacement relative to the rock at the head, and the axial force in every bond of the
bolt (CohFrict normalForce); the shear stress per face from dN/dx / (2 t). Against the
closed form (yade_scripts/analysis/shear_lag.py, GroutedBolt, of the as-built EA):
head stiffness (before any contact slips), peak load (2 t tau_max L), and the RMS error of
the axial force profile over the peak load at three loads (half the first-slip load, half
way from it to the peak, 0.9 of the peak; the largest of the three is tabled). Goal with
the corrections on: all three within 5% at every size.

Quasi-static check (``--rate-check``): the coarsest size, seed 1, corrections on, pulled at
half the rate; the peak must move by less than 1%.

Run (one YADE process, one core; the full table, coarse first, is about 30 min on a free
core, the finest size taking most of it):
    yade-double -n -j1 -x studies/bolts/shear_lag.py [--diameters 0.2,0.1] [--seeds 1]
        [--modes on,off] [--rate-check] [--rerun] [--collect]
Runs already in results/interface/raw/shear_lag/ are not repeated unless --rerun; every
call then collects what is there. Writes results/interface/shear_lag.csv (columns
corrections, mean_diameter_m, seed, head_stiffness_over_analytic, peak_over_analytic,
axial_force_rms_error_over_peak, then diagnostics), shear_lag.png (load-displacement and
N(x) and tau(x) profiles, DEM against the closed form; every run's ratios) and
shear_lag_provenance.json (every run's provenance, and the rate check). Raw per-run JSON
in results/interface/raw/shear_lag/ (not committed).
"""
import json
import math
import os
import sys
import time

# yade -x gives scripts its own launcher as __file__: the package is found from the
# working directory (the repository root) or PYTHONPATH.
sys.path.insert(0, os.getcwd())

import numpy as np  # noqa: E402

from yade_scripts.bolts.interface import Corrections  # noqa: E402
from yade_scripts.bolts.shear_lag_test import ShearLagTest, run_shear_lag  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

OUT = REPO / "results" / "interface"
RAW = OUT / "raw" / "shear_lag"
DIAMETERS_M = (0.2, 0.1, 0.05)
SEEDS = (1, 2, 3)
MODES = {"on": Corrections(), "off": Corrections.none(),
         "no_recapture": Corrections(surplus_force_recapture=False)}
RATE_CASE = ("on", 0.2, 1)
TOLERANCE = 0.05     # the goal
RATE_TOLERANCE = 0.01
COLUMNS = ["corrections", "mean_diameter_m", "seed", "head_stiffness_over_analytic",
           "peak_over_analytic", "axial_force_rms_error_over_peak",
           "axial_force_rms_error_over_peak_elastic", "axial_force_rms_error_over_peak_slipping",
           "axial_force_rms_error_over_peak_near_peak", "load_displacement_rms_error_over_peak",
           "load_displacement_largest_error_over_peak", "peak_displacement_over_analytic",
           "first_slip_over_analytic", "interface_coverage",
           "layout_head_stiffness_over_analytic", "block_compliance_ratio",
           "reaction_minus_head_over_peak", "largest_open_area_fraction",
           "contacts_arrived_or_ended", "particles", "steps", "wall_s"]


def case_name(mode: str, d: float, seed: int, rate: str = "full") -> str:
    return f"{mode}_d{d:g}_s{seed}" + ("" if rate == "full" else f"_{rate}_rate")


def make_test(mode: str, d: float, seed: int, rate: str = "full") -> ShearLagTest:
    test = ShearLagTest(mean_diameter_m=d, seed=seed, corrections=MODES[mode])
    return test.half_rate() if rate == "half" else test


def _plain(value):
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    return value


def run_case(mode: str, d: float, seed: int, rate: str = "full"):
    test = make_test(mode, d, seed, rate)
    r = run_shear_lag(test)
    summary = dict(r["summary"])
    prof = summary.pop("profiles")
    row = {"corrections": mode, "mean_diameter_m": d, "seed": seed, "rate": rate,
           **summary, "particles": r["particles"], "steps": r["steps"],
           "wall_s": round(r["wall_s"], 1)}
    cf = test.closed_form(r["axial_stiffness_N"])
    run_info = {k: r[k] for k in ("first_slip_N", "seating", "interface_coverage", "contacts",
                                  "contacts_arrived", "contacts_ended",
                                  "layout_head_stiffness_over_analytic", "axial_stiffness_N",
                                  "design_axial_stiffness_N", "bolt_period_s",
                                  "ringing_period_s", "record_every_steps",
                                  "pull_velocity_m_per_s", "held_particles",
                                  "head_rock_particles", "head_ball_interface_force_N",
                                  "dt_s", "python_s_per_step")}
    closed = {"first_slip_load_N": cf.first_slip_load_N, "peak_load_N": cf.peak_load_N,
              "head_stiffness_N_per_m": cf.head_stiffness_N_per_m, "beta_per_m": cf.beta,
              "peak_displacement_m": cf.head_displacement_m(0.999999 * cf.peak_load_N),
              "slip_at_first_yield_m": test.shear_strength_Pa / test.shear_stiffness_N_per_m3,
              "shear_strength_Pa": test.shear_strength_Pa,
              "embedded_length_m": test.embedded_length_m}
    data = {"row": row, "run": run_info, "closed_form": closed, "profiles": prof,
            "bond_x_m": r["bond_x_m"], "smoothed": r["smoothed"],
            "provenance": provenance({"test": repr(test), "mode": mode, "rate": rate},
                                     seed=seed, wall_time_s=r["wall_s"])}
    write_json(RAW / f"{case_name(mode, d, seed, rate)}.json", _plain(data))
    print({k: (round(v, 4) if isinstance(v, float) else v) for k, v in row.items()},
          flush=True)


def load_runs():
    return [json.loads(p.read_text()) for p in sorted(RAW.glob("*.json"))]


def rate_check(runs) -> dict | None:
    mode, d, seed = RATE_CASE
    pick = {r["row"]["rate"]: r["row"] for r in runs if r["row"]["corrections"] == mode
            and r["row"]["mean_diameter_m"] == d and r["row"]["seed"] == seed}
    if "full" not in pick or "half" not in pick:
        return None
    full, half = pick["full"], pick["half"]
    change = half["peak_over_analytic"] / full["peak_over_analytic"] - 1.0
    return {"case": case_name(mode, d, seed), "peak_change_at_half_rate": change,
            "head_stiffness_change_at_half_rate":
                half["head_stiffness_over_analytic"] / full["head_stiffness_over_analytic"] - 1,
            "axial_force_rms_error_full": full["axial_force_rms_error_over_peak"],
            "axial_force_rms_error_half": half["axial_force_rms_error_over_peak"],
            "tolerance": RATE_TOLERANCE, "passes": abs(change) < RATE_TOLERANCE,
            "wall_s_full": full["wall_s"], "wall_s_half": half["wall_s"]}


def collect():
    import pandas as pd
    runs = load_runs()
    if not runs:
        raise SystemExit("no runs in results/interface/raw/shear_lag: run the study first")
    table_runs = [r for r in runs if r["row"]["rate"] == "full"]
    order = {m: k for k, m in enumerate(MODES)}
    table = pd.DataFrame([r["row"] for r in table_runs])
    table = table.assign(_m=table.corrections.map(order)).sort_values(
        ["_m", "mean_diameter_m", "seed"], ascending=[True, False, True])[COLUMNS]
    write_text(OUT / "shear_lag.csv", table.to_csv(index=False, float_format="%.5g"))
    check = rate_check(runs)
    write_json(OUT / "shear_lag_provenance.json",
               _plain({"runs": {case_name(r["row"]["corrections"], r["row"]["mean_diameter_m"],
                                          r["row"]["seed"], r["row"]["rate"]): r["provenance"]
                                for r in runs},
                       "rate_check": check}))
    plot(table_runs, table)
    print(table[COLUMNS[:6] + ["wall_s"]].to_string(index=False))
    if check is not None:
        print("rate check:", {k: (round(v, 5) if isinstance(v, float) else v)
                              for k, v in check.items()})


def plot(runs, table):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    colors = {d: c for d, c in zip(DIAMETERS_M, ("tab:blue", "tab:orange", "tab:green"))}
    seed1 = [r for r in runs if r["row"]["seed"] == 1]
    # Scaled so that the closed form is one curve for every size (beta L is the same).
    for ax, mode, title in zip(axes[0], MODES, ("PIM corrections on",
                                                 "corrections off (smooth joint)",
                                                 "on, without surplus recapture")):
        drawn_cf = False
        for r in seed1:
            if r["row"]["corrections"] != mode:
                continue
            c = r["closed_form"]
            sm = r["smoothed"]
            u1 = c["slip_at_first_yield_m"]
            d = r["row"]["mean_diameter_m"]
            ax.plot(np.array(sm["head_disp_m"]) / u1, np.array(sm["head_N"]) / c["peak_load_N"],
                    color=colors.get(d, "k"), lw=1.2, label=f"DEM d = {d:g} m")
            if not drawn_cf:
                cf = _closed_form_of(r)
                u, p = cf.curve(200)
                u = np.append(u, [u[-1], 1.5 * c["peak_displacement_m"]])
                p = np.append(p, [cf.peak_load_N, cf.peak_load_N])
                ax.plot(u / u1, p / cf.peak_load_N, color="k", lw=1.0, ls="--",
                        label="closed form")
                drawn_cf = True
        ax.axvline(1.0, color="0.7", lw=0.5)
        ax.set(title=title, xlabel="head displacement / (tau_max / k_s)",
               ylabel="head load / (2 t tau_max L)", ylim=(0, 1.1), xlim=(0, 4.6))
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="lower right")
        else:
            ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center", color="0.5")
    # N(x) and tau(x) at the three loads, corrections on, seed 1, every size. The DEM's
    # shear stress is -dN/dx over spans of at least two mean diameters of bonds (over one
    # bond it is the particle-scale distribution of the contacts).
    for r in seed1:
        if r["row"]["corrections"] != "on":
            continue
        c, d = r["closed_form"], r["row"]["mean_diameter_m"]
        cf = _closed_form_of(r)
        t = r["row"]["mean_diameter_m"]
        x_cf = np.linspace(0.0, c["embedded_length_m"], 401)
        for name, prof in r["profiles"].items():
            x = np.array(prof["x_m"])
            n = np.array(prof["axial_force_N"])
            load = min(prof["load_N"] if prof["reached"] else prof["level_N"],
                       0.999999 * c["peak_load_N"])
            n_cf = cf.axial_force_N(load, x_cf)
            first = name == "elastic"
            axes[1, 0].plot(x, n / c["peak_load_N"], "o-", ms=3, lw=0.6,
                            color=colors.get(d, "k"), label=f"DEM d = {d:g} m" if first else None)
            axes[1, 0].plot(x_cf, n_cf / c["peak_load_N"], color="k", lw=0.8, ls="--",
                            label="closed form" if first and d == seed1_sizes(seed1)[0] else None)
            span = max(1, int(math.ceil(2.0 * d / float(np.mean(np.diff(x))) - 1e-9)))
            xs = 0.5 * (x[span:] + x[:-span])
            tau = -(n[span:] - n[:-span]) / (x[span:] - x[:-span]) / (2.0 * t)
            keep = (xs > 0.0) & (xs < c["embedded_length_m"])
            axes[1, 1].plot(xs[keep], tau[keep] / c["shear_strength_Pa"], ".-", ms=3, lw=0.8,
                            color=colors.get(d, "k"), label=f"DEM d = {d:g} m" if first else None)
            tau_cf = -np.gradient(n_cf, x_cf) / (2.0 * t)
            axes[1, 1].plot(x_cf, tau_cf / c["shear_strength_Pa"], color="k", lw=0.8, ls="--",
                            label="closed form" if first and d == seed1_sizes(seed1)[0] else None)
    axes[1, 0].set(title="axial force at 0.5 P1, half way to Pmax, 0.9 Pmax (on, seed 1)",
                   xlabel="x from the block face (m)", ylabel="N / (2 t tau_max L)",
                   xlim=(-0.15, 2.05), ylim=(0, 1.05))
    axes[1, 1].set(title="shear stress per face, -dN/dx / (2 t), over 2 diameters",
                   xlabel="x from the block face (m)", ylabel="tau / tau_max",
                   xlim=(-0.05, 2.05), ylim=(0.0, 1.4))
    for ax in axes[1, :2]:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    ax = axes[1, 2]
    cols = (("head_stiffness_over_analytic", "head stiffness", "o"),
            ("peak_over_analytic", "peak", "s"))
    offsets = {"on": -0.08, "no_recapture": 0.0, "off": 0.08}
    mode_colors = {"on": "tab:blue", "no_recapture": "tab:purple", "off": "tab:red"}
    for mode in MODES:
        sub = table[table.corrections == mode]
        if sub.empty:
            continue
        for k, (col, label, marker) in enumerate(cols):
            ax.scatter(np.log(sub.mean_diameter_m) + offsets[mode] + 0.025 * k, sub[col],
                       marker=marker, s=22, color=mode_colors[mode], label=f"{label} ({mode})")
        ax.scatter(np.log(sub.mean_diameter_m) + offsets[mode] + 0.05,
                   1.0 + sub["axial_force_rms_error_over_peak"], marker="^", s=22,
                   color=mode_colors[mode], facecolors="none",
                   label=f"1 + N(x) RMS error ({mode})")
    ax.axhspan(1 - TOLERANCE, 1 + TOLERANCE, color="0.9", zorder=0, label="within 5%")
    ax.set(xticks=np.log(DIAMETERS_M), xticklabels=[f"{d:g}" for d in DIAMETERS_M],
           xlabel="mean particle diameter (m)", ylabel="DEM / closed form", title="every run",
           ylim=(0.0, 1.5), xlim=(np.log(min(DIAMETERS_M)) - 0.3,
                                  np.log(max(DIAMETERS_M)) + 0.3))
    ax.legend(fontsize=6, ncol=2, loc="upper left")
    fig.tight_layout()
    save_figure(fig, OUT / "shear_lag.png")
    plt.close(fig)


def seed1_sizes(runs):
    """The particle sizes of these runs, coarse first."""
    return sorted({r["row"]["mean_diameter_m"] for r in runs}, reverse=True)


def _closed_form_of(run):
    """The run's closed form, rebuilt from its test's parameters."""
    row = run["row"]
    test = make_test(row["corrections"], row["mean_diameter_m"], row["seed"])
    return test.closed_form(run["run"]["axial_stiffness_N"])


def _arg_list(argv, name, cast, default):
    if name not in argv:
        return default
    return tuple(cast(v) for v in argv[argv.index(name) + 1].split(","))


def main(argv):
    if "--collect" not in argv:
        diameters = _arg_list(argv, "--diameters", float, DIAMETERS_M)
        seeds = _arg_list(argv, "--seeds", int, SEEDS)
        modes = _arg_list(argv, "--modes", str, tuple(MODES))
        for mode in modes:
            if mode not in MODES:
                raise SystemExit(f"--modes: unknown mode {mode!r} (known: {', '.join(MODES)})")
        cases = [(m, d, s, "full") for d in sorted(diameters, reverse=True)  # coarse first
                 for s in seeds for m in modes]
        if "--rate-check" in argv:
            cases.append((*RATE_CASE, "half"))
            if (*RATE_CASE, "full") not in cases:
                cases.insert(0, (*RATE_CASE, "full"))
        for mode, d, seed, rate in cases:
            if "--rerun" in argv or not (RAW / f"{case_name(mode, d, seed, rate)}.json").exists():
                run_case(mode, d, seed, rate)
    collect()


if __name__ == "__main__":
    started = time.time()
    main(sys.argv[1:])
    print(f"shear lag study: {time.time() - started:.0f} s")
