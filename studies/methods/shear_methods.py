"""Speed against accuracy of the bolt methods in the direct shear test (issue 12, item 2,
shear part; the methods are yade_scripts/bolts/methods.py, the test lab/direct_shear.py).

Method, as the pull-out's (studies/methods/pullout_methods.py):
1. Back analysis, once per method, at the test's base resolution (concrete_shear's mean
   diameter d, packing seed 1): the method's two free parameters for the shear
   (``METHODS[m].free_parameters["shear"]``: the interface's normal stiffness and the
   bolt bonds' shear strength) are fitted to the lab's peak and displacement at peak
   (40 kN at 15 mm, per m of thickness) by the PIM's quasi-Newton search (acceptance
   10% / 25%, aim at half). Each method starts from the PIM's fitted shear case
   (data/fitted/shear.json) with each per-area interface value divided by the method's
   bolt-rock contact area over the PIM's, measured here on the built scene (20 steps, as
   studies/bolts/method_checks.py does for the pull-out) and stored with the fit, so that
   the same force per contact comes out.
   (a) is the PIM's own fit, not redone; (e) cannot bolt the joint (direct_shear.py).
   Written to data/fitted/methods/shear_<method>.json.
2. Accuracy under change, the fitted values kept: each method at d, d/1.5 and packing
   seeds 1-3, no refit (results/methods/shear_runs/).
3. collect: results/methods/shear_pareto.csv, the rows of pullout_methods' pareto.csv for
   this test (peak, displacement and pre-peak stiffness errors against the lab, wall time,
   ms per step); pullout_methods' collect appends them to pareto.csv.

Run (one YADE process, one thread each):
    yade-double -n -j1 -x studies/methods/shear_methods.py fit METHOD
    yade-double -n -j1 -x studies/methods/shear_methods.py run-name METHOD_rREFINEMENT_sSEED
    yade-double -n -j1 -x studies/methods/shear_methods.py collect
"""
import dataclasses
import json
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from studies.methods.pullout_methods import (PER_AREA, back_analyse, pareto_row,  # noqa: E402
                                             parse_run_name)
from yade_scripts.bolts.methods import BoltMethod  # noqa: E402
from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO, note_input  # noqa: E402
from yade_scripts.lab import cases as lab_cases  # noqa: E402
from yade_scripts.rock.materials import load_material  # noqa: E402

TEST = "shear"
OUT = REPO / "results" / "methods"
RUNS = OUT / "shear_runs"
FIT_RUNS = OUT / "shear_fit_runs"
FITTED = REPO / "data" / "fitted" / "methods"
REFINEMENTS = (1.0, 1.5)
SEEDS = (1, 2, 3)
SHEAR_METHODS = (BoltMethod.PIM, BoltMethod.PIM_PLAIN, BoltMethod.JCFPM_SMOOTH_JOINT,
                 BoltMethod.BONDED_ELEMENT)


def _require_shear_method(method: BoltMethod) -> BoltMethod:
    if method not in SHEAR_METHODS:
        raise ValueError(f"method {method.value!r} has no direct shear test; one of "
                         f"{[m.value for m in SHEAR_METHODS]}")
    return method


def installed_area_ratio(case) -> float:
    """The method's bolt-rock contact area over 2 L t along the whole bolt (-), on the
    case's scene after 20 steps (the PIM's contacts form at its first steps). Every contact
    counts, bonded or not: the shear's interface has no cohesion to bond with (Table 1)."""
    from yade import O
    from yade_scripts.lab import direct_shear
    parts = direct_shear.build(case)
    O.run(20, True)
    c = parts["pim"].contacts()
    length = 2 * case.block_height_m + case.shear_gap_m
    area = float(c["area_m2"].sum())
    O.reset()
    return area / (2 * length * parts["slab_thickness_m"])


def start_case(method: BoltMethod):
    """The PIM's fitted shear case carried over to `method` (module docstring, step 1), and
    the area ratio, the method's over the PIM's, it was scaled by."""
    base = lab_cases.base_case(TEST)
    case = base.replace(method=_require_shear_method(method))
    if method is BoltMethod.PIM:
        return case, 1.0
    ratio = installed_area_ratio(case) / installed_area_ratio(base)
    return _scaled(case, ratio), ratio


def _scaled(case, ratio):
    """The case with each per-area interface value over ratio."""
    interface = dataclasses.replace(case.interface, **{
        name: getattr(case.interface, name) / ratio for name in PER_AREA})
    return case.replace(interface=interface)


def fitted_path(method: BoltMethod):
    return (lab_cases.fitted_path(TEST) if method is BoltMethod.PIM
            else FITTED / f"{TEST}_{method.value}.json")


def fitted_case(method: BoltMethod):
    """The method's back-analysed shear case (step 1's output)."""
    if method is BoltMethod.PIM:
        return start_case(method)[0]
    path = fitted_path(method)
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `shear_methods.py fit "
                                f"{method.value}` first")
    note_input(path)
    stored = json.loads(path.read_text())
    case = _scaled(lab_cases.base_case(TEST).replace(method=method), stored["area_ratio"])
    for name, value in stored["fitted"].items():
        case = lab_cases.with_parameter(case, name, value)
    return case


def fit(method: BoltMethod) -> dict:
    if method is BoltMethod.PIM:
        raise ValueError("method pim: its fit is the lab back analysis (make back-analysis)")
    case0, ratio = start_case(method)
    return back_analyse(TEST, method, case0, FIT_RUNS / method.value, fitted_path(method),
                        record={"area_ratio": ratio})


def run_name(method: BoltMethod, refinement: float, seed: int) -> str:
    return f"{method.value}_r{refinement:g}_s{seed}"


def run_one(method: BoltMethod, refinement: float, seed: int):
    if not refinement >= 1.0:
        raise ValueError(f"refinement (d over the run's mean diameter, -) must be >= 1, "
                         f"got {refinement}")
    d = load_material(lab_cases.base_case(TEST).material).mean_diameter_m
    case = lab_cases.with_packing_seed(
        fitted_case(_require_shear_method(method)).replace(mean_diameter_m=d / refinement),
        int(seed))
    result = lab_cases.run(case)
    print(f"[{run_name(method, refinement, seed)}] {result.summary()}", flush=True)
    lab_cases.save_run(RUNS, run_name(method, refinement, seed), case, result,
                       # Not "seed": the run's provenance writes the case's own seed,
                       # which the shear's (lower, upper) seed pair is not.
                       extra={"method": method.value, "refinement": refinement,
                              "packing_seed": int(seed)})


def pareto_rows() -> list:
    """One row per stored shear run, in pullout_methods' pareto.csv columns."""
    rows = []
    for path in sorted(RUNS.glob("*.json")):
        data, curve = lab_cases.read_run(RUNS, path.stem)
        rows.append(pareto_row(TEST, data, curve, data["packing_seed"]))
    return rows


def collect():
    rows = pareto_rows()
    if not rows:
        raise FileNotFoundError(f"no runs in {RUNS}")
    table = pd.DataFrame(rows).sort_values(["method", "refinement", "seed"])
    write_csv(OUT / "shear_pareto.csv", table)
    return table


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    command = argv[0]
    if command == "fit":
        print(fit(BoltMethod.of(argv[1])), flush=True)
    elif command == "run-name":  # a run_name, as make names the run files
        run_one(*parse_run_name(argv[1]))
    elif command == "collect":
        print(collect().to_string(), flush=True)
    else:
        raise SystemExit(f"unknown command {command!r}: fit, run-name or collect")


if __name__ == "__main__":
    main(sys.argv[1:])
