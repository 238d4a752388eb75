"""Micro-parameter sensitivity of the laboratory tests (Weng et al. figures 7 and 9).

Method. From each test's fitted base case (studies/lab/back_analysis.py) one parameter at a
time is changed, the rest held:
  * pull-out (figure 7): interface friction, interface cohesion, interface shear
    stiffness, and a lateral confining stress on the block's sides (applied after the
    bolt is installed, so the concrete squeezes the interface);
  * direct shear (figure 9): bolt bond normal and shear strength, bolt bond normal
    stiffness, interface friction and interface normal stiffness.
The cases are the rows of studies/lab/pullout_sensitivity.table and
studies/lab/shear_sensitivity.table (columns test, parameter, value, as Python literals since
yade-batch evaluates them; a value 'x<f>' means f times the base case's value). The base value itself is the base run of studies/lab/pullout.py
or studies/lab/shear.py, shown on every panel.

Run one table in parallel (2 jobs):  yade-batch -j2 studies/lab/pullout_sensitivity.table \
    studies/lab/lab_sensitivity.py
or every missing case in turn:        yade-double -n -j1 -x studies/lab/lab_sensitivity.py run pullout
(add --rerun to rerun the stored cases too)
then collect:                         yade-double -n -j1 -x studies/lab/lab_sensitivity.py collect
Outputs: results/<test>/sensitivity/<parameter>=<value>.{json,csv} (runs),
results/<test>/sensitivity.csv and sensitivity.png; the runs' rows join summary.csv.
"""
import ast
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.lab import report as lab_report  # noqa: E402

from yade_scripts.lab import cases as lab_study  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402


def table_rows(test: str) -> list:
    """(test, parameter, value) rows of studies/lab/<test>_sensitivity.table."""
    path = REPO / "studies" / "lab" / f"{test}_sensitivity.table"
    lines = [ln.split() for ln in path.read_text().splitlines()
             if ln.strip() and not ln.startswith("#")]
    header, body = lines[0], lines[1:]
    # yade-batch evaluates each cell as Python: strings are quoted there.
    return [{k: str(ast.literal_eval(v)) for k, v in zip(header, row)} for row in body]


def resolve(case, parameter: str, value: str) -> float:
    """A table value: a number, or x<f> for f times the case's value."""
    if str(value).startswith("x"):
        base = lab_report.base_parameter_values(case)[parameter]
        return float(str(value)[1:]) * base
    return float(value)


def run_row(test: str, parameter: str, value: str):
    base = lab_study.base_case(test)
    v = resolve(base, parameter, value)
    case = lab_study.with_parameter(base, parameter, v)
    name = f"{parameter}={v:.4g}"
    started = time.time()
    result = lab_study.run(case)
    lab_study.save_run(lab_report.sensitivity_dir(test), name, case, result,
                       {"parameter": parameter, "value": v, "table_value": value})
    print(f"{test} {name}: {result.summary()} ({time.time() - started:.0f} s)", flush=True)


def collect():
    for test in lab_study.TESTS:
        rows = lab_report.collect_sensitivity(test)
        if rows:
            lab_report.write_summary(test, rows)


def run_arguments(argv: list) -> tuple:
    """(tests, rerun) of `run [TEST...] [--rerun]`: no test named means every test; an
    unknown test or flag is an error before any case runs."""
    flags = [a for a in argv if a.startswith("--")]
    unknown_flags = sorted(set(flags) - {"--rerun"})
    if unknown_flags:
        raise SystemExit(f"lab_sensitivity run: unknown option(s) {unknown_flags}; "
                         "the one option is --rerun (rerun stored cases too)")
    tests = [a for a in argv if not a.startswith("--")] or list(lab_study.TESTS)
    unknown = sorted(set(tests) - set(lab_study.TESTS))
    if unknown:
        raise SystemExit(f"lab_sensitivity run: unknown test(s) {unknown}; "
                         f"tests are {list(lab_study.TESTS)}")
    return tests, "--rerun" in flags


def main(argv):
    from yade import utils
    if utils.runningInBatch():
        utils.readParamsFromTable(test="pullout", parameter="interface_cohesion_Pa",
                                  value="x1", noTableOk=False)
        from yade.params import table as p  # where readParamsFromTable puts the row
        run_row(p.test, p.parameter, str(p.value))
        return
    if argv and argv[0] == "run":
        tests, rerun = run_arguments(argv[1:])
        for test in tests:
            base = lab_study.base_case(test)
            for row in table_rows(test):
                v = resolve(base, row["parameter"], row["value"])
                done = lab_report.sensitivity_dir(test) / f"{row['parameter']}={v:.4g}.json"
                if not done.exists() or rerun:
                    run_row(test, row["parameter"], row["value"])
    collect()


if __name__ == "__main__":
    main(sys.argv[1:])
