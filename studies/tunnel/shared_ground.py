"""The tunnel study's cases with each packing seed's ground built once and shared (issue 10,
item 7: the cost of a case, and the issue's "one geostatic state per packing seed, reused
by every case").

Method. The rows of the named study tables (studies/tunnel/<study>.table) become cases as
in studies/tunnel/tunnel.py; a case already stored and up to date is skipped, and a case
named by several tables (the basic case is in all of them) runs once. The cases are
grouped by their ground (``tunnel.ground.ground_key``: the packing, material, gravity,
damping and time step; not the overburden, which only moves the tunnel in the same domain,
and not the bolts). For each group, stage 1 is built once in this process, and each case
then runs from it in a child process forked from this one (``tunnel.fork_pool``): the child
inherits the ground in memory, CPM's contact state included, which ``O.save`` / ``O.load``
of Debian's YADE does not keep. The stages after the ground are those of every case
(``tunnel.run.run_case``), so a forked case is the case that builds its own ground, number
for number (results/tunnel/fork_ground_probe.csv on the quick preset; the reproduction
check below on the full scene).
Each stored case says that its ground was shared: ``stages.ground`` records the build's
wall time and how many cases shared it; the case's wall time is its own, after the ground.

Run: yade-double -n -j1 -x studies/tunnel/shared_ground.py [--jobs 2] [--rerun] STUDY...
     (STUDY: a table's name, e.g. friction, or a table's path; --jobs: processes at once,
     the build counting as one: the machine's cores)
     ... shared_ground.py --check-into DIR STUDY...: also run the named cases that are
     stored and up to date, into DIR (scratch), and compare each with the stored case of
     the same name, number for number (a reproduction check, on the grounds the stale
     cases share).
Writes results/tunnel/cases/<case>.json and raw/<case>.npz (study.save_result, write then
rename), children's logs in results/tunnel/raw/logs/; `tunnel.py collect` makes the
summary and figures as after a yade-batch run.
"""
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import stale_reason  # noqa: E402
from yade_scripts.tunnel import fork_pool, ground as ground_stage, study  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

TABLES = Path(study.REPO) / "studies" / "tunnel"
LOG_DIR = study.RAW_DIR / "logs"
COMPARED = ("summary", "perimeter", "release_curve", "bolts", "crack_counts")
"""What a reproduction check compares, number for number (wall times and dates differ)."""


def table_rows(names: list) -> list:
    """Every row of the named tables, each case once (the first row that names it)."""
    rows, seen = [], set()
    for name in names:
        path = Path(name) if name.endswith(".table") else TABLES / f"{name}.table"
        if not path.exists():
            raise ValueError(f"study table {path} does not exist (STUDY: a table's name "
                             f"in {TABLES}, or a path)")
        for row in study.read_table(path):
            case_name = study.case_name(row)
            if case_name not in seen:
                seen.add(case_name)
                rows.append(row)
    return rows


def build_ground(key, rows):
    """Stage 1 of these rows' packing seed, in this process; checked to be theirs."""
    from yade import O
    O.reset()
    # Known: the grouping generated every seed's packing, so a case's provenance
    # "packings" lists them all (informational; its own is its "packing_hash"). Clearing
    # the list here is left for the next change of this file, which stales its cases.
    cases = [study.case_from_row(r) for r in rows]
    built = ground_stage.ground(cases[0], Progress(f"shared ground {key[:8]}"))
    for c in cases:
        if ground_stage.ground_key(c) != built.record["key"]:
            raise ValueError(f"case {c.name} needs another ground than {cases[0].name}")
    built.record = dict(built.record, shared_by_cases=len(rows))
    return built


def run_forked(row, built, *, directory=None, build_wall_s=None):
    """One case from the inherited ground (in the child), stored like any case."""
    case = study.case_from_row(row)
    ground_stage.ground = lambda _case, progress=None: built   # this child only
    started = time.time()
    result = run_case(case, Progress(f"{case.name} (shared ground)"))
    result.stages["ground"] = dict(result.stages["ground"], shared=True,
                                   shared_by_cases=built.record["shared_by_cases"],
                                   shared_build_wall_s=build_wall_s)
    study.save_result(result, row, directory=directory,
                      raw_directory=(directory / "raw") if directory else None)
    print(f"{case.name}: {result.summary} ({time.time() - started:.0f} s)", flush=True)


def compare_with_stored(directory: Path, rows: list) -> list:
    """[(case, identical?, what differs)] of each case in directory against the stored one."""
    out = []
    for row in rows:
        name = study.case_name(row)
        new, old = study.load_result(name, directory), study.load_result(name)
        if new is None or old is None:
            out.append((name, False, "missing " + ("rerun" if new is None else "stored case")))
            continue
        differs = [k for k in COMPARED if json.dumps(new.get(k)) != json.dumps(old.get(k))]
        out.append((name, not differs, " ".join(differs)))
    return out


def main(argv):
    jobs, rerun, check_into, names = 2, False, None, []
    args = iter(argv)
    for a in args:
        if a == "--jobs":
            jobs = int(next(args))
        elif a == "--rerun":
            rerun = True
        elif a == "--check-into":
            check_into = Path(next(args))
        else:
            names.append(a)
    if not names:
        raise SystemExit(__doc__)
    rows = table_rows(names)
    stale = [rerun or stale_reason(study.CASES_DIR / f"{study.case_name(r)}.json") is not None
             for r in rows]
    todo = [r for r, s in zip(rows, stale) if s]
    checks = [r for r, s in zip(rows, stale) if not s] if check_into is not None else []
    print(f"{len(todo)} of {len(rows)} case(s) to run, {len(checks)} to reproduce", flush=True)
    LOG_DIR.mkdir(parents=True, exist_ok=True)
    if check_into is not None:
        (check_into / "raw").mkdir(parents=True, exist_ok=True)
    # An item: (row, where its case is written: None for results/tunnel/cases). The
    # reproductions first, so that a forked case that differs shows before the rest.
    items = [(r, check_into) for r in checks] + [(r, None) for r in todo]
    groups = fork_pool.group_items(
        items, key=lambda it: ground_stage.ground_key(study.case_from_row(it[0])))
    builds = {}

    def build(key, members):
        t0 = time.time()
        built = build_ground(key, [row for row, _ in members])
        builds[key] = time.time() - t0
        return built

    def run(item, built):
        row, directory = item
        run_forked(row, built, directory=directory, build_wall_s=builds[built.record["key"]])

    report = fork_pool.run_pool(groups, build, run, jobs=jobs,
                                label=lambda it: study.case_name(it[0]), log_dir=LOG_DIR)
    for name, same, differs in compare_with_stored(check_into, checks) if checks else []:
        print(f"{name}: {'identical to the stored case' if same else 'DIFFERS in ' + differs}",
              flush=True)
    if report.failed:
        raise SystemExit(f"{len(report.failed)} case(s) failed: "
                         + ", ".join(f"{o.label} (log {o.log})" for o in report.failed))


if __name__ == "__main__":
    main(sys.argv[1:])
