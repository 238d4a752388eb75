"""What a calibration writes: the material file and the report tables of one material,
written together (``atomic_write.write_together``: every table is complete before the
first rename, and the material file, which every study loads, is renamed last), so a
crash leaves either the previous material and tables or the new ones, never a mix.

Tables (results/calibration/, rows of other materials kept): materials.csv, tests.csv,
rate_checks.csv, seed_spread.csv, iterations.csv; figures <name>_*.png; provenance.json.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import time
from dataclasses import dataclass, field

from ..common.atomic_write import csv_text, write_json, write_together
from ..common.provenance import provenance as make_provenance
from . import labtests
from .calibration import (CASES, CONFINED_DAMPING, MAX_ITERATIONS, OUT_DIR, SPREAD_SEEDS,
                          STEPS_TO_PEAK, TOLERANCE, Case, Evaluation, calibrate, envelope_errors,
                          load_history,
                          report_tests, seed_spread, start_params)
from .calibration_figures import plot
from .materials import PROPERTY_UNITS, CalibratedMaterial, material_path, material_text

TABLES = ("materials.csv", "tests.csv", "rate_checks.csv", "seed_spread.csv", "iterations.csv")
REPORTED_PROPERTIES = ("ucs", "youngs_modulus", "poissons_ratio", "cohesion", "friction_angle",
                       "tensile_strength")


@dataclass
class MaterialCalibration:
    """Everything one material's calibration produced (``calibrate_material``)."""
    case: Case
    material: CalibratedMaterial
    props: dict
    tests: list
    checks: list
    evaluation: Evaluation
    tension: list
    spread_rows: list
    spread_tests: list
    log_rows: list
    search_wall_s: float
    spread_wall_s: float
    packings: list = field(default_factory=list)


def calibrate_material(case: Case, *, resume: bool = False, start_log_knobs=None,
                       max_iterations: int = MAX_ITERATIONS) -> MaterialCalibration:
    """The study's three steps for one material: the search, the report tests on the
    calibrated parameters, the seed spread; and the material record they make."""
    t0 = time.time()
    history, log_rows = [], []
    in_progress = OUT_DIR / f".{case.name}_iterations_in_progress.csv"
    if resume and in_progress.exists():
        history, old_rows = load_history(case, in_progress)
        log_rows.extend(old_rows)
    search_start = start_params(case)[1] + (f" with log knobs {start_log_knobs}"
                                             if start_log_knobs else "")
    cpm, ev, packings = calibrate(case, log_rows, history, start_log_knobs, max_iterations)
    packing = packings[0]
    search_wall = time.time() - t0
    props, tests, checks, ev, tension = report_tests(case, cpm, packings, ev)
    t_spread = time.time()
    spread_rows, spread_tests = seed_spread(case, cpm, ev)
    spread_wall = time.time() - t_spread
    achieved = {k: v for k, v in props.items() if k in PROPERTY_UNITS and math.isfinite(v)}
    material = CalibratedMaterial(
        name=case.name, cpm=cpm, mean_diameter_m=case.mean_diameter_m,
        size_ratio=case.size_ratio, targets=dict(case.targets), achieved=achieved,
        provenance=make_provenance(
            {"description": case.description, "specimen": vars(packing.spec),
             "particles": packing.count, "tolerance": TOLERANCE,
             "uniaxial_targets_met_on_mean_of_seeds": list(case.seeds),
             "search_started_from": search_start,
             "confined_damping": CONFINED_DAMPING,
             "youngs_modulus_source": ("ACI 318-19 19.2.2.1(b): 4700 sqrt(f'c) MPa"
                                       if "ucs" in case.targets else "design report"),
             "protocol_key": case.protocol_key(), "protocol": case.protocol(),
             "envelope_errors": {f"{s3:g}": e for s3, e in envelope_errors(case, ev).items()},
             "packing_hashes": {str(s): p.content_hash() for s, p in zip(case.seeds, packings)},
             "ucs_test_for_regression": dict(
                 tests[0].summary(), loading=dataclasses.asdict(tests[0].loading),
                 specimen=vars(packing.spec))},
            seed=case.seed, wall_time_s=time.time() - t0))
    return MaterialCalibration(case, material, props, tests, checks, ev, tension,
                               spread_rows, spread_tests, log_rows, search_wall, spread_wall,
                               packings)


def property_rows(r: MaterialCalibration) -> list:
    """materials.csv: target, achieved and relative error of every reported property."""
    case, rows = r.case, []
    for prop in REPORTED_PROPERTIES:
        target = case.targets.get(prop, float("nan"))
        if prop == "ucs" and "cohesion" in case.targets:
            target = labtests.ucs_from_mohr_coulomb(case.targets["cohesion"],
                                                    case.targets["friction_angle"])
        value = r.props[prop]
        rows.append(dict(material=case.name, property=prop, unit=PROPERTY_UNITS[prop],
                         target=target, achieved=value,
                         rel_error=value / target - 1 if math.isfinite(target) else ""))
    return rows


def test_rows(r: MaterialCalibration) -> list:
    """tests.csv: every test run for the report, with its seed and cost."""
    case, ev, packing = r.case, r.evaluation, r.packings[0]
    seeded = ([(case.seed, t) for t in r.tests]
              + [(s, t) for s, ts in list(ev.by_seed.items())[1:] for t in ts]
              + list(zip(case.seeds[1:], r.tension[1:])) + r.spread_tests)
    rows = [dict(material=case.name, test=t.loading.kind, seed=seed, **t.summary(),
                 specimen_width_m=packing.spec.width_m, specimen_height_m=packing.spec.height_m)
            for seed, t in seeded]
    rows.append(dict(material=case.name, test="calibration_search_total",
                     wall_s=r.search_wall_s, steps="", particles=packing.count))
    rows.append(dict(material=case.name, test="seed_spread_total", wall_s=r.spread_wall_s,
                     steps="", particles=packing.count))
    return rows


def rate_rows(r: MaterialCalibration) -> list:
    """rate_checks.csv: each check on the seed mean, then its seeds one by one."""
    rows = []
    for c in r.checks:
        rows.append(dict(material=r.case.name, **{k: v for k, v in c.items() if k != "checks"},
                         below_2_percent=c["rel_change"] < 0.02))
        for seed, one in zip(r.case.seeds, c["checks"] if c["packings"] > 1 else ()):
            rows.append(dict(material=r.case.name, seed=seed, **{
                k: v for k, v in one.items() if k not in ("half", "base")}))
    return rows


def merged(path, rows: list, names) -> list:
    """Rows of materials not recalibrated this run are kept from the previous file."""
    if not path.exists():
        return rows
    with open(path) as f:
        old = [row for row in csv.DictReader(f) if row.get("material") not in names]
    return old + rows


def write_material(r: MaterialCalibration, directory=OUT_DIR, materials_dir=None):
    """The material's tables and its material file, as one unit (module docstring); then
    its figures."""
    names = [r.case.name]
    new = {"materials.csv": property_rows(r), "tests.csv": test_rows(r),
           "rate_checks.csv": rate_rows(r), "seed_spread.csv": r.spread_rows,
           "iterations.csv": r.log_rows}
    texts = {directory / table: csv_text(merged(directory / table, new[table], names))
             for table in TABLES if new[table] or (directory / table).exists()}
    texts[material_path(r.case.name, materials_dir)] = material_text(r.material)  # last
    write_together(texts)
    (directory / f".{r.case.name}_iterations_in_progress.csv").unlink(missing_ok=True)
    plot(r.case, r.tests, r.props, r.evaluation)


def write_run_provenance(names, wall_s: float, directory=OUT_DIR):
    write_json(directory / "provenance.json", make_provenance(
        {"materials": list(names), "tolerance": TOLERANCE, "max_iterations": MAX_ITERATIONS,
         "steps_to_peak": STEPS_TO_PEAK,
         "width_particles": {n: CASES[n].width_particles for n in names},
         "confined_damping": CONFINED_DAMPING, "spread_seeds": list(SPREAD_SEEDS),
         "peak_window": labtests.LoadingSpec().peak_window}, seed=None, wall_time_s=wall_s))
