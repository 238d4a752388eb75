"""PIM corrections, one at a time: what error does each remove?

Method. Three verification cases, each run with all five corrections on, with each one alone
switched off (the others on), and with all off (the plain smooth joint); seed 1:
  * boundary_shear: the interface direct-shear test read from the boundary
    (yade_scripts/bolts/interface_shear.py: platen force over W t, applied normal stress,
    platen displacement; 0 deg), d = 0.15 m. The block's stiffness comes from one "half"
    block-compliance run (corrections on: the same for every variant, as in
    interface_invariance.py --boundary) and the corrections-on test.
    Metrics: peak_over_expected, after_2d_over_expected, ks_over_input (targets 1).
  * shear_lag: an elastic bolt pulled out of a stiff elastic block against the grouted-bolt
    closed form (yade_scripts/bolts/shear_lag_test.py), d = 0.1 m. Metrics:
    head_stiffness_over_analytic, peak_over_analytic, peak_displacement_over_analytic
    (targets 1), axial_force_rms_error_over_peak, load_displacement_rms_error_over_peak
    (targets 0).
  * nonuniform: a block under a linearly varying normal load slid three diameters across a
    joint of the bolt, contacts ending on one bar and arriving on the other
    (yade_scripts/bolts/nonuniform_load.py), d = 0.15 m. Metrics (the rock side: the
    interface forces from the block's own bonds, against the block's equilibrium):
    static_normal_rms_error_rock, sliding_normal_rms_error_rock,
    sliding_shear_rms_error_rock, sliding_moment_error_over_profile_moment,
    slide_shear_fluctuation (targets 0), sliding_arrival_bin_normal_over_expected_rock,
    sliding_strength_over_expected, peak_over_expected (targets 1).
For each metric: error = |value - target|; error_removed = error with the correction off
minus error with all on: what the correction removes (negative: the correction adds error).
A noise floor per metric: the error's change when the all-on run is repeated at a 10%
smaller time step (timestep_safety 0.45 instead of 0.5), a perturbation with no physical
content. A correction's effect is "measurable" where |error_removed| exceeds both
MEASURABLE_FLOOR and twice the noise floor.

Writes results/interface/ablation.csv (columns case, mean_diameter_m, corrections_off,
metric, target, value, error_all_on, error_this_off, error_removed, noise_floor,
measurable, wall_s; corrections_off is "none" for the all-on run, a correction's name, or
"all"), results/interface/ablation_summary.md (README-ready text: per correction, where it
matters and by how much, or that it has no measurable effect), and
results/interface/ablation_provenance.json. Raw per-run JSON in
results/interface/raw/ablation/ (not committed); runs already there are kept unless
--rerun.

Run (one core; estimated at about 30 min on a machine with one free core: 9 boundary runs
of about 1 min, 8 shear-lag runs of about 0.5 min, 8 non-uniform runs of about 1.5-2 min,
and the three noise runs; the wall time of every run is in the table):
    yade-double -n -j1 -x studies/bolts/ablation.py [--cases boundary_shear,shear_lag,nonuniform]
        [--variants none,area_equalization,...,all] [--no-noise] [--rerun] [--collect]
    --quick: the same table at coarse sizes (d = 0.375, 0.2, 0.3 m; about 10 min), written
        to results/interface/ablation_quick.csv and ablation_quick_summary.md (raw in
        raw/ablation_quick/): a smoke test of the study, not its result.
    A subset (--cases, --variants) collects what is in raw/; the summary lists the runs
    missing from the table.
"""
import json
import math
import os
import sys
import time
from dataclasses import fields

# yade -x gives scripts its own launcher as __file__: the package is found from the
# working directory (the repository root) or PYTHONPATH.
sys.path.insert(0, os.getcwd())

import numpy as np  # noqa: E402

from yade_scripts.bolts.interface import Corrections  # noqa: E402
from yade_scripts.common.atomic_write import write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

OUT = REPO / "results" / "interface"
CORRECTIONS = tuple(f.name for f in fields(Corrections))
VARIANTS = ("none",) + CORRECTIONS + ("all",)
NOISE_VARIANT = "noise"          # all on, timestep_safety NOISE_TIMESTEP_SAFETY
NOISE_TIMESTEP_SAFETY = 0.45
MEASURABLE_FLOOR = 0.005         # |error_removed| below this is not an effect
SEED = 1
SIZES = {"full": {"boundary_shear": 0.15, "shear_lag": 0.1, "nonuniform": 0.15},
         "quick": {"boundary_shear": 0.375, "shear_lag": 0.2, "nonuniform": 0.3}}
METRICS = {
    "boundary_shear": (("peak_over_expected", 1.0), ("after_2d_over_expected", 1.0),
                       ("ks_over_input", 1.0)),
    "shear_lag": (("head_stiffness_over_analytic", 1.0), ("peak_over_analytic", 1.0),
                  ("peak_displacement_over_analytic", 1.0),
                  ("axial_force_rms_error_over_peak", 0.0),
                  ("load_displacement_rms_error_over_peak", 0.0)),
    "nonuniform": (("static_normal_rms_error_rock", 0.0),
                   ("sliding_normal_rms_error_rock", 0.0),
                   ("sliding_shear_rms_error_rock", 0.0),
                   ("sliding_arrival_bin_normal_over_expected_rock", 1.0),
                   ("sliding_moment_error_over_profile_moment", 0.0),
                   ("sliding_strength_over_expected", 1.0),
                   ("peak_over_expected", 1.0),
                   ("slide_shear_fluctuation", 0.0)),
}
CASES = tuple(METRICS)
COLUMNS = ["case", "mean_diameter_m", "corrections_off", "metric", "target", "value",
           "error_all_on", "error_this_off", "error_removed", "noise_floor", "measurable",
           "wall_s"]


def corrections_for(variant: str) -> Corrections:
    if variant in ("none", NOISE_VARIANT):
        return Corrections()
    if variant == "all":
        return Corrections.none()
    if variant not in CORRECTIONS:
        raise ValueError(f"unknown variant {variant!r} (known: {', '.join(VARIANTS)})")
    return Corrections(**{variant: False})


def timestep_safety_for(variant: str) -> float:
    return NOISE_TIMESTEP_SAFETY if variant == NOISE_VARIANT else 0.5


def raw_dir(mode: str):
    return OUT / "raw" / ("ablation" if mode == "full" else "ablation_quick")


def raw_path(mode: str, case: str, variant: str):
    return raw_dir(mode) / f"{case}_{variant}.json"


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


# ---- one run of each case ---------------------------------------------------------------
def _boundary_test(d: float, variant: str, block_run: str = ""):
    from yade_scripts.bolts.interface_shear import InterfaceShearTest
    test = InterfaceShearTest(mean_diameter_m=d, seed=SEED, corrections=corrections_for(variant),
                              timestep_safety=timestep_safety_for(variant))
    return test.for_block_compliance(block_run) if block_run else test


def run_boundary_shear(d: float, variant: str) -> dict:
    from yade_scripts.bolts.interface_shear import run_interface_shear
    test = _boundary_test(d, variant)
    r = run_interface_shear(test)
    return {"test": repr(test), "boundary": r["boundary"], "law": r["summary"],
            "particles": r["particles"], "steps": r["steps"], "wall_s": r["wall_s"]}


def run_boundary_block(d: float) -> dict:
    """The "half" block-compliance run (corrections on), shared by every variant."""
    from yade_scripts.bolts.interface_shear import run_interface_shear
    test = _boundary_test(d, "none", block_run="half")
    r = run_interface_shear(test)
    return {"test": repr(test), "boundary": r["boundary"], "particles": r["particles"],
            "steps": r["steps"], "wall_s": r["wall_s"]}


def run_shear_lag(d: float, variant: str) -> dict:
    from yade_scripts.bolts.shear_lag_test import ShearLagTest, run_shear_lag as run
    test = ShearLagTest(mean_diameter_m=d, seed=SEED, corrections=corrections_for(variant),
                        timestep_safety=timestep_safety_for(variant))
    r = run(test)
    summary = dict(r["summary"])
    summary.pop("profiles", None)
    return {"test": repr(test), "metrics": summary, "particles": r["particles"],
            "contacts_arrived": r["contacts_arrived"], "contacts_ended": r["contacts_ended"],
            "steps": r["steps"], "wall_s": r["wall_s"]}


def run_nonuniform(d: float, variant: str) -> dict:
    from yade_scripts.bolts.nonuniform_load import NonuniformLoadTest, run_nonuniform_load
    test = NonuniformLoadTest(mean_diameter_m=d, seed=SEED, corrections=corrections_for(variant),
                              timestep_safety=timestep_safety_for(variant))
    r = run_nonuniform_load(test)
    summary = dict(r["summary"])
    profiles = summary.pop("profiles")
    return {"test": repr(test), "metrics": summary, "profiles": profiles,
            "bin_centres_m": r["bin_centres_m"], "footprint_over_width": r["footprint_over_width"],
            "particles": r["particles"], "steps": r["steps"], "wall_s": r["wall_s"]}


RUNNERS = {"boundary_shear": run_boundary_shear, "shear_lag": run_shear_lag,
           "nonuniform": run_nonuniform}


def run_one(mode: str, case: str, variant: str):
    d = SIZES[mode][case]
    started = time.time()
    data = RUNNERS[case](d, variant) if variant != "block_half" else run_boundary_block(d)
    data.update({"case": case, "variant": variant, "mean_diameter_m": d, "mode": mode})
    data["provenance"] = provenance({"case": case, "variant": variant, "mean_diameter_m": d,
                                     "test": data["test"]}, seed=SEED,
                                    wall_time_s=time.time() - started)
    write_json(raw_path(mode, case, variant), _plain(data))
    print(f"{case} {variant}: {time.time() - started:.0f} s", flush=True)


# ---- the table ----------------------------------------------------------------------------
def _load(mode: str) -> dict:
    return {(r["case"], r["variant"]): r for r in
            (json.loads(p.read_text()) for p in sorted(raw_dir(mode).glob("*.json")))}


def metric_values(runs: dict, case: str, variant: str) -> dict | None:
    """{metric: value} of one run, None if it is missing (boundary_shear: the ratios, with
    the block's stiffness from the half run and the all-on test)."""
    r = runs.get((case, variant))
    if r is None:
        return None
    if case != "boundary_shear":
        return {m: r["metrics"].get(m, math.nan) for m, _ in METRICS[case]}
    from yade_scripts.bolts.interface_shear import (block_stiffness_Pa_per_m, boundary_ratios)
    block, on = runs.get((case, "block_half")), runs.get((case, "none"))
    k_block = None
    if block is not None and on is not None:
        k_block = block_stiffness_Pa_per_m("half", block["boundary"]["platen_stiffness_Pa_per_m"],
                                           on["boundary"]["platen_stiffness_Pa_per_m"])
    test = _boundary_test(r["mean_diameter_m"], variant)
    return boundary_ratios(test, r["boundary"], k_block)


def table_rows(runs: dict) -> list:
    rows = []
    for case in CASES:
        on = metric_values(runs, case, "none")
        noise = metric_values(runs, case, NOISE_VARIANT)
        for variant in VARIANTS:
            values = metric_values(runs, case, variant)
            if values is None:
                continue
            r = runs[(case, variant)]
            for metric, target in METRICS[case]:
                value = values[metric]
                err_on = abs(on[metric] - target) if on else math.nan
                err = abs(value - target)
                noise_floor = abs(abs(noise[metric] - target) - err_on) if noise and on \
                    else math.nan
                removed = err - err_on
                threshold = max(MEASURABLE_FLOOR, 2.0 * noise_floor if noise_floor == noise_floor
                                else 0.0)
                rows.append({"case": case, "mean_diameter_m": r["mean_diameter_m"],
                             "corrections_off": variant, "metric": metric, "target": target,
                             "value": value, "error_all_on": err_on, "error_this_off": err,
                             "error_removed": removed if variant != "none" else 0.0,
                             "noise_floor": noise_floor,
                             "measurable": bool(variant != "none" and abs(removed) > threshold),
                             "wall_s": round(r["wall_s"], 1)})
    return rows


def summary_text(rows: list, mode: str, runs: dict) -> str:
    """README-ready text: per correction, its measurable effects, largest first."""
    sizes = SIZES[mode]
    lines = [f"## What each PIM correction removes (ablation{' - reduced sizes' if mode == 'quick' else ''})",
             "",
             "Each correction switched off alone (the others on), seed 1; error = |value - "
             "target|, *removed* = error with it off - error with all on (negative: the "
             "correction adds error). An effect counts where |removed| > "
             f"{MEASURABLE_FLOOR:g} and > twice the metric's noise floor (the all-on run at a "
             "10% smaller time step). Cases: boundary_shear (interface direct shear read at "
             f"the boundary, d = {sizes['boundary_shear']:g} m), shear_lag (pull-out against "
             f"the grouted-bolt closed form, d = {sizes['shear_lag']:g} m), nonuniform "
             "(linearly varying normal load, slid across a joint of the bolt, "
             f"d = {sizes['nonuniform']:g} m). Table: `results/interface/"
             f"{'ablation' if mode == 'full' else 'ablation_quick'}.csv`.", "",
             "| correction off | measurable effects (case: metric, error on -> off) | verdict |",
             "|---|---|---|"]
    by_variant = {}
    for r in rows:
        by_variant.setdefault(r["corrections_off"], []).append(r)
    silent = []
    for variant in CORRECTIONS + ("all",):
        entries = by_variant.get(variant, [])
        if not entries:
            continue
        effects = sorted((r for r in entries if r["measurable"]),
                         key=lambda r: -abs(r["error_removed"]))
        text = "; ".join(f"{r['case']}: {r['metric']} {r['error_all_on']:.3g} -> "
                         f"{r['error_this_off']:.3g}" for r in effects) or "none"
        helps = [r for r in effects if r["error_removed"] > 0]
        hurts = [r for r in effects if r["error_removed"] < 0]
        if not effects:
            verdict = "no measurable effect in any case"
            silent.append(variant)
        elif helps and not hurts:
            best = helps[0]
            verdict = (f"removes up to {best['error_removed']:.3g} "
                       f"({best['case']}: {best['metric']})")
        elif hurts and not helps:
            verdict = (f"adds error: up to {-hurts[0]['error_removed']:.3g} "
                       f"({hurts[0]['case']}: {hurts[0]['metric']})")
        else:
            verdict = (f"removes up to {helps[0]['error_removed']:.3g} ({helps[0]['case']}: "
                       f"{helps[0]['metric']}); adds up to {-hurts[0]['error_removed']:.3g} "
                       f"({hurts[0]['case']}: {hurts[0]['metric']})")
        lines.append(f"| {variant} | {text} | {verdict} |")
    lines.append("")
    if silent:
        lines.append("No measurable effect in any case: " + ", ".join(silent) + ".")
    else:
        lines.append("Every correction has a measurable effect in at least one case.")
    missing = [f"{c}/{v}" for c in CASES for v in VARIANTS + (NOISE_VARIANT,)
               if (c, v) not in runs]
    if ("boundary_shear", "block_half") not in runs:
        missing.append("boundary_shear/block_half")
    if missing:
        lines.append("")
        lines.append("Not run (missing from the table): " + ", ".join(missing) + ".")
    total = sum(r["wall_s"] for r in runs.values())
    lines += ["", f"Wall time of the runs: {total / 60:.1f} min on one core."]
    return "\n".join(lines) + "\n"


def collect(mode: str):
    import pandas as pd
    runs = _load(mode)
    if not runs:
        raise SystemExit(f"no runs in {raw_dir(mode)}: run the study first")
    rows = table_rows(runs)
    name = "ablation" if mode == "full" else "ablation_quick"
    table = pd.DataFrame(rows, columns=COLUMNS)
    write_text(OUT / f"{name}.csv", table.to_csv(index=False, float_format="%.5g"))
    write_text(OUT / f"{name}_summary.md", summary_text(rows, mode, runs))
    write_json(OUT / f"{name}_provenance.json",
               {"runs": {f"{c}_{v}": r["provenance"] for (c, v), r in sorted(runs.items())},
                "measurable_floor": MEASURABLE_FLOOR,
                "noise_timestep_safety": NOISE_TIMESTEP_SAFETY})
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(table[table.corrections_off != "none"][
            ["case", "corrections_off", "metric", "value", "error_all_on", "error_this_off",
             "error_removed", "noise_floor", "measurable"]].to_string(index=False))
    print(summary_text(rows, mode, runs))


def _arg_list(argv, name, default):
    if name not in argv:
        return default
    return tuple(argv[argv.index(name) + 1].split(","))


def main(argv):
    mode = "quick" if "--quick" in argv else "full"
    if "--collect" not in argv:
        cases = _arg_list(argv, "--cases", CASES)
        variants = _arg_list(argv, "--variants", VARIANTS)
        for c in cases:
            if c not in CASES:
                raise SystemExit(f"--cases: unknown case {c!r} (known: {', '.join(CASES)})")
        for v in variants:
            corrections_for(v)
        if "--no-noise" not in argv and NOISE_VARIANT not in variants:
            variants = variants + (NOISE_VARIANT,)
        todo = []
        for case in cases:
            if case == "boundary_shear":
                todo.append((case, "block_half"))
            todo += [(case, v) for v in variants]
        for case, variant in todo:
            if "--rerun" in argv or not raw_path(mode, case, variant).exists():
                run_one(mode, case, variant)
    collect(mode)


if __name__ == "__main__":
    started = time.time()
    main(sys.argv[1:])
    print(f"ablation study: {time.time() - started:.0f} s")
