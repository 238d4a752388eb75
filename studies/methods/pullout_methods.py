"""Speed against accuracy of the five bolt methods in the pull-out test (issue 12, item 2,
pull-out part; the methods are yade_scripts/bolts/methods.py).

Method.
1. Back analysis, once per method, at the test's base resolution (the calibrated
   concrete's mean diameter d, seed 1): the method's two free parameters
   (``METHODS[m].free_parameters["pullout"]``) are fitted to the lab's peak and
   displacement at peak (138 kN/m at 4 mm) by the same quasi-Newton search as the PIM's
   (yade_scripts/lab/back_analysis.py; acceptance 10% / 25%, aim at half). Every method
   starts from the PIM's fitted case (data/fitted/pullout.json) with each per-area
   interface value (c, k_n, k_s) divided by the method's installed bonded area over the
   interface's 2 L t (results/methods/method_checks.json), so that the same force per
   contact comes out; (c) also takes the JCFpm strength scale measured there. (a) is the
   PIM's own fit, not redone. Written to data/fitted/methods/pullout_<method>.json.
2. Accuracy under change, the fitted values kept: each method at d, d/1.5 and d/2.25 and
   packing seeds 1-3, no refit. Each run is stored in results/methods/pullout_runs/.
3. collect: results/methods/pareto.csv (one row per run: peak, displacement and pre-peak
   stiffness errors against the lab, wall time and ms per step) and pareto.png (error
   against wall time, mean of the seeds per method and resolution, the seeds' range as
   bars, the Pareto front of the means).

Accuracy measures. peak_error = P / 138 kN/m - 1 and disp_error = u_peak / 4 mm - 1 (the
fitted ones at d seed 1; the rest test the fit). stiffness_error: the slope of the load
curve between 10% and 50% of its peak (a least-squares line) over the lab's secant to
its peak, 138 kN/m / 4 mm, the one stiffness the targets give, minus 1. Cost: the run's
wall time to its stop (the load fallen to half its peak, or 10 mm), its steps, ms per step.

Run (each is one YADE process, one thread):
    yade-double -n -j1 -x studies/methods/pullout_methods.py fit METHOD
    yade-double -n -j1 -x studies/methods/pullout_methods.py run METHOD REFINEMENT SEED
    yade-double -n -j1 -x studies/methods/pullout_methods.py run-name METHOD_rREFINEMENT_sSEED
    yade-double -n -j1 -x studies/methods/pullout_methods.py collect
REFINEMENT is d over the run's mean diameter (1, 1.5, 2.25). `make methods` runs all.
"""
import dataclasses
import json
import math
import os
import re
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.bolts.methods import METHODS, BoltMethod, MethodOptions  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, note_input, provenance  # noqa: E402
from yade_scripts.lab import cases as lab_cases  # noqa: E402
from yade_scripts.lab.back_analysis import Target, broyden_fit  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402

OUT = REPO / "results" / "methods"
RUNS = OUT / "pullout_runs"
FIT_RUNS = OUT / "pullout_fit_runs"
FITTED = REPO / "data" / "fitted" / "methods"
CHECKS = OUT / "method_checks.json"
ACCEPT = {"peak_kN": 0.10, "disp_at_peak_mm": 0.25}
AIM = 0.5
REFINEMENTS = (1.0, 1.5, 2.25)
SEEDS = (1, 2, 3)
PER_AREA = ("cohesion_Pa", "normal_stiffness_N_per_m3", "shear_stiffness_N_per_m3")


def method_checks() -> dict:
    if not CHECKS.exists():
        raise FileNotFoundError(f"{CHECKS} is missing: run studies/bolts/method_checks.py")
    note_input(CHECKS)
    return json.loads(CHECKS.read_text())


def start_case(method: BoltMethod):
    """The PIM's fitted pull-out, carried over to `method` (module docstring, step 1)."""
    case = lab_cases.base_case("pullout").replace(method=method)
    if method is BoltMethod.PIM:
        return case
    checks = method_checks()
    ratio = {r["method"]: r["bonded_area_over_2Lt"]
             for r in checks["installed_interfaces"]}[method.value]
    interface = dataclasses.replace(case.interface, **{
        name: getattr(case.interface, name) / ratio for name in PER_AREA})
    options = case.method_options
    if method is BoltMethod.JCFPM_SMOOTH_JOINT:
        options = MethodOptions(jcfpm_strength_scale=checks["jcfpm_rock"]["strength_scale"])
    return case.replace(interface=interface, method_options=options)


def fitted_path(method: BoltMethod):
    return (lab_cases.fitted_path("pullout") if method is BoltMethod.PIM
            else FITTED / f"pullout_{method.value}.json")


def fitted_case(method: BoltMethod):
    """The method's back-analysed pull-out case (step 1's output)."""
    case = start_case(method)
    if method is BoltMethod.PIM:
        return case
    path = fitted_path(method)
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `pullout_methods.py fit "
                                f"{method.value}` first")
    note_input(path)
    for name, value in json.loads(path.read_text())["fitted"].items():
        case = lab_cases.with_parameter(case, name, value)
    return case


def fit(method: BoltMethod) -> dict:
    if method is BoltMethod.PIM:
        raise ValueError("method pim: its fit is the lab back analysis (make back-analysis)")
    return back_analyse("pullout", method, start_case(method), FIT_RUNS / method.value,
                        fitted_path(method))


def back_analyse(test: str, method: BoltMethod, case0, runs_dir, out_path,
                 record: dict | None = None) -> dict:
    """Fit the method's free parameters for `test` (METHODS[method].free_parameters) from
    case0 to the lab's peak and displacement (module docstring, step 1); each run is stored
    in runs_dir, the fit in out_path with `record` (extra keys, also in its provenance)."""
    started = time.time()
    peak_kN, disp_mm = lab_cases.lab_targets(test)
    targets = (Target("peak_kN", peak_kN, AIM * ACCEPT["peak_kN"]),
               Target("disp_at_peak_mm", disp_mm, AIM * ACCEPT["disp_at_peak_mm"]))
    names = METHODS[method].free_parameters[test]
    start = {n: _value(case0, n) for n in names}
    log = []

    def run(params):
        case = case0
        for name, value in params.items():
            case = lab_cases.with_parameter(case, name, value)
        result = lab_cases.run(case)
        print(f"[{method.value}] {params} -> {result.summary()}", flush=True)
        lab_cases.save_run(runs_dir, f"run{len(log)}", case, result)
        peak, disp = lab_cases.measured(result)
        return peak, max(disp, 1e-6)  # a peak at the first record: no displacement

    params, outputs, converged = broyden_fit(run, start, targets,
                                             METHODS[method].jacobian_guess[test],
                                             max_runs=6, log=log)
    errors = {"peak_kN": outputs[0] / peak_kN - 1, "disp_at_peak_mm": outputs[1] / disp_mm - 1}
    accepted = all(abs(errors[k]) <= ACCEPT[k] for k in ACCEPT)
    write_csv(runs_dir.parent / f"{method.value}.csv", pd.DataFrame(log))
    extra = dict(record or {})
    write_json(out_path, {
        "test": test, "method": method.value, "fitted": params, **extra,
        "achieved": {"peak_kN_per_m": outputs[0], "disp_at_peak_mm": outputs[1]},
        "targets": {"peak_kN_per_m": peak_kN, "disp_at_peak_mm": disp_mm},
        "rel_errors": errors, "accepted_within": ACCEPT, "accepted": accepted,
        "converged_within_aim": converged, "runs": len(log),
        **provenance({"targets": [t.__dict__ for t in targets], "start": start, **extra,
                      "start_case": lab_cases.case_parameters(case0)},
                     wall_time_s=time.time() - started)})
    return {"method": method.value, "fitted": params, "accepted": accepted,
            "errors": errors}


def _value(case, name):
    unit, (where, attr) = lab_cases.PARAMETERS[name]
    return float(getattr({"interface": case.interface, "body": case.body}[where], attr))


def base_diameter_m() -> float:
    return float(load_material("concrete_pullout").mean_diameter_m)


def run_name(method: BoltMethod, refinement: float, seed: int) -> str:
    return f"{method.value}_r{refinement:g}_s{seed}"


def run_one(method: BoltMethod, refinement: float, seed: int):
    if not refinement >= 1.0:
        raise ValueError(f"refinement (d over the run's mean diameter, -) must be >= 1, "
                         f"got {refinement}")
    case = fitted_case(method).replace(mean_diameter_m=base_diameter_m() / refinement,
                                       seed=int(seed))
    result = lab_cases.run(case)
    print(f"[{run_name(method, refinement, seed)}] {result.summary()}", flush=True)
    lab_cases.save_run(RUNS, run_name(method, refinement, seed), case, result,
                       extra={"method": method.value, "refinement": refinement})


def prepeak_stiffness_kN_per_mm(disp_mm, load_kN) -> float:
    """Least-squares slope of the load between 10% and 50% of its peak, before the peak."""
    k = int(np.argmax(load_kN))
    d, p = np.asarray(disp_mm[:k + 1]), np.asarray(load_kN[:k + 1])
    keep = (p >= 0.1 * p[-1]) & (p <= 0.5 * p[-1])
    if keep.sum() < 3:
        return float("nan")
    return float(np.polyfit(d[keep], p[keep], 1)[0])


def pareto_row(test: str, data: dict, curve, seed: int) -> dict:
    """One stored run of `test` (its JSON and its curve, disp mm and load kN/m) as a row
    of pareto.csv (module docstring: the accuracy measures)."""
    peak_kN, disp_mm = lab_cases.lab_targets(test)
    d, p = curve
    s = data["summary"]
    return {"method": data["method"], "test": test,
            "mean_diameter_m": data["parameters"]["mean_diameter_m"],
            "refinement": data["refinement"], "seed": seed, "particles": s["particles"],
            "peak_error": s["peak_kN_per_m"] / peak_kN - 1,
            "disp_error": s["disp_at_peak_mm"] / disp_mm - 1,
            "stiffness_error": prepeak_stiffness_kN_per_mm(d, p) / (peak_kN / disp_mm) - 1,
            "wall_s": s["wall_s"], "ms_per_step": 1e3 * s["wall_s"] / s["steps"],
            "steps": s["steps"], "failure_mode": s["failure_mode"],
            "git_revision": data["git_revision"]}


def collect():
    rows = []
    for path in sorted(RUNS.glob("*.json")):
        data, curve = lab_cases.read_run(RUNS, path.stem)
        rows.append(pareto_row("pullout", data, curve, data["seed"]))
    if not rows:
        raise FileNotFoundError(f"no runs in {RUNS}")
    table = pd.DataFrame(rows).sort_values(["method", "refinement", "seed"])
    figure(table)
    # The direct shear's runs (studies/methods/shear_methods.py) join the table.
    from studies.methods import shear_methods
    table = pd.concat([table, pd.DataFrame(shear_methods.pareto_rows())], ignore_index=True)
    write_csv(OUT / "pareto.csv", table)
    return table


ERROR_FLOOR_PERCENT = 0.1
"""The smallest error (%) the figure's log axis draws."""


def figure(table):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    markers = {1.0: "o", 1.5: "s", 2.25: "^"}
    means = []
    for ax, error in zip(axes, ("peak_error", "disp_error")):
        for i, (method, g) in enumerate(table.groupby("method", sort=False)):
            colour = f"C{i}"
            for r, gr in g.groupby("refinement"):
                # Errors span 0.1% to 1000%: a log axis, with anything under
                # ERROR_FLOOR_PERCENT drawn at it.
                e = (100 * gr[error].abs()).clip(lower=ERROR_FLOOR_PERCENT)
                w = gr["wall_s"] / 60
                ax.errorbar(w.mean(), e.mean(), yerr=[[e.mean() - e.min()], [e.max() - e.mean()]],
                            fmt=markers.get(r, "x"), color=colour, capsize=3,
                            label=f"{method} d/{r:g}" if ax is axes[0] else None)
                if error == "peak_error":
                    means.append((w.mean(), e.mean()))
        front = _pareto_front(means if error == "peak_error" else [
            (gr["wall_s"].mean() / 60,
             max(100 * gr[error].abs().mean(), ERROR_FLOOR_PERCENT))
            for _, gr in table.groupby(["method", "refinement"])])
        ax.plot(*zip(*front), "k--", lw=0.8, label="Pareto front" if ax is axes[0] else None)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time to the stop (min, one core)")
        ax.set_ylabel(f"|{error}| (%; under {ERROR_FLOOR_PERCENT:g}% drawn at it)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.suptitle("Pull-out: error against the lab (138 kN at 4 mm, read per m of thickness) "
                 "and cost, fitted at d, seed 1")
    fig.tight_layout()
    save_figure(fig, OUT / "pareto.png")


def _pareto_front(points):
    """The points no other point beats in both time and error, in time order."""
    points = sorted(points)
    front, best = [], math.inf
    for w, e in points:
        if e < best:
            front.append((w, e))
            best = e
    return front


def parse_run_name(name: str) -> tuple:
    """(method, refinement, seed) of a run name METHOD_rREFINEMENT_sSEED, as make names
    the run files (the pull-out's and the shear's)."""
    match = re.fullmatch(r"(.+)_r([0-9.]+)_s([0-9]+)", name)
    if not match:
        raise SystemExit(f"run name {name!r} is not METHOD_rREFINEMENT_sSEED")
    return BoltMethod.of(match[1]), float(match[2]), int(match[3])


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    command = argv[0]
    if command == "fit":
        print(fit(BoltMethod.of(argv[1])), flush=True)
    elif command == "run":
        run_one(BoltMethod.of(argv[1]), float(argv[2]), int(argv[3]))
    elif command == "run-name":  # a run_name, as make names the run files
        run_one(*parse_run_name(argv[1]))
    elif command == "collect":
        print(collect().to_string(), flush=True)
    else:
        raise SystemExit(f"unknown command {command!r}: fit, run or collect")


if __name__ == "__main__":
    main(sys.argv[1:])
