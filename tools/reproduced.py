"""Did a rerun reproduce its predecessor? Each stored tunnel case that differs from its
committed version (git, REV, default HEAD) is compared on what it measured, not on its
provenance or its wall time. A results table (.csv, e.g. results/interface/invariance.csv)
is compared cell by cell, rows matched by their key, its timing columns (TIMING_COLUMNS)
left out; rows that only one version has are counted.

    python3 tools/reproduced.py [--rev REV] [CASE_JSON | TABLE_CSV ...]

Why: a code change that keeps every earlier row's behaviour (e.g. 9931aa0) still stales
every case by the provenance rule; its rerun should then give the same numbers to the
last digit, and this says case by case whether it did. Prints one line per case:
"identical" (every measured field equal), or the fields that differ with the largest
relative difference among their numbers. Exit status 0 either way: a report, not a gate.
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CASES = REPO / "results" / "tunnel" / "cases"
MEASURED = ("summary", "perimeter", "release_curve", "bolts", "grc_points", "crack_counts")
"""Fields of a stored case that hold what it measured (``tunnel.study.save_result``)."""
TIMING = ("wall_s", "wall_time_s")
"""Keys left out wherever they are (the run's wall time, not its physics)."""
TIMING_COLUMNS = TIMING + ("ms_per_step", "seconds_per_step", "wall_min")
"""Columns of a results table left out: what the machine took, not what the model gave."""


def _numbers(x, path=""):
    """(path, value) of every leaf of a JSON value, wall times left out."""
    if isinstance(x, dict):
        for k, v in x.items():
            if k not in TIMING:
                yield from _numbers(v, f"{path}.{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _numbers(v, f"{path}[{i}]")
    else:
        yield path, x


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def compare(old: dict, new: dict) -> dict:
    """{field: largest relative difference (nan: not numbers, or a different shape)} for
    each measured field that differs; {} when all are equal. The stage step counts
    (``stages.*.steps``) count as measured: the same physics takes the same steps."""
    out = {}
    fields = [(f, old.get(f), new.get(f)) for f in MEASURED]
    fields += [(f"stages.{s}.steps", old["stages"].get(s, {}).get("steps"),
                new["stages"].get(s, {}).get("steps")) for s in new["stages"]]
    for name, a, b in fields:
        la, lb = list(_numbers(a)), list(_numbers(b))
        if [p for p, _ in la] != [p for p, _ in lb]:
            out[name] = float("nan")
            continue
        worst = _largest_difference((x, y) for (_, x), (_, y) in zip(la, lb))
        if worst != 0.0:
            out[name] = worst
    return out


def _largest_difference(pairs) -> float:
    """The largest relative difference over (old, new) pairs: 0 when all are equal, nan
    when a differing pair is not two numbers."""
    worst = 0.0
    for x, y in pairs:
        if _same(x, y):
            continue
        if isinstance(x, (int, float)) and isinstance(y, (int, float)):
            worst = max(worst, abs(x - y) / max(abs(x), abs(y), 1e-300))
        else:
            return float("nan")
    return worst


def _cell(text: str):
    try:
        return float(text)
    except ValueError:
        return text


KEY_COLUMNS = ("mean_diameter_m", "seed", "angle_deg")
"""Numeric columns that name a row (a run's size, packing, direction), not a result."""


def _row_keys(header, rows):
    """Each row's key: its cells in the text columns (those with a non-numeric cell in
    every row, e.g. corrections, case, metric) and in KEY_COLUMNS; None when two rows
    share a key (then rows are matched by position)."""
    text = [j for j, c in enumerate(header) if c not in TIMING_COLUMNS and rows and all(
        isinstance(_cell(r[j]), str) for r in rows)]
    cols = text + [j for j, c in enumerate(header) if c in KEY_COLUMNS]
    keys = [tuple(r[j] for j in cols) for r in rows]
    return keys if cols and len(set(keys)) == len(keys) else None


def compare_tables(old_text: str, new_text: str) -> dict:
    """{column: largest relative difference} over the cells of two CSV tables with the same
    header, rows matched by their key (``_row_keys``; by position when there is none),
    timing columns left out; "rows_removed" / "rows_added": how many rows only one table
    has; {"shape": nan} when the headers differ, or, without keys, the row counts; {} when
    every cell is equal."""
    import csv
    old, new = list(csv.reader(old_text.splitlines())), list(csv.reader(new_text.splitlines()))
    if not old or not new or old[0] != new[0]:
        return {"shape": float("nan")}
    header, old_rows, new_rows = old[0], old[1:], new[1:]
    out = {}
    old_keys, new_keys = _row_keys(header, old_rows), _row_keys(header, new_rows)
    if old_keys is not None and new_keys is not None:
        by_key = dict(zip(new_keys, new_rows))
        pairs = [(r, by_key[k]) for k, r in zip(old_keys, old_rows) if k in by_key]
        removed, added = len(set(old_keys) - set(new_keys)), len(set(new_keys) - set(old_keys))
        out.update({k: n for k, n in (("rows_removed", removed), ("rows_added", added)) if n})
    elif len(old_rows) == len(new_rows):
        pairs = list(zip(old_rows, new_rows))
    else:
        return {"shape": float("nan")}
    for j, column in enumerate(header):
        if column in TIMING_COLUMNS:
            continue
        worst = _largest_difference((_cell(a[j]), _cell(b[j])) for a, b in pairs)
        if worst != 0.0:
            out[column] = worst
    return out


def _committed_text(path: Path, rev: str) -> str | None:
    top = subprocess.run(["git", "-C", str(path.resolve().parent), "rev-parse",
                          "--show-toplevel"], capture_output=True, text=True, check=True)
    root = Path(top.stdout.strip())
    rel = path.resolve().relative_to(root)
    r = subprocess.run(["git", "-C", str(root), "show", f"{rev}:{rel}"], capture_output=True,
                       text=True)
    return r.stdout if r.returncode == 0 else None


def committed(path: Path, rev: str) -> dict | None:
    """The case file as committed at rev, in the checkout (or worktree) that holds it."""
    text = _committed_text(path, rev)
    return json.loads(text) if text is not None else None


def changed_cases(rev: str) -> list:
    r = subprocess.run(["git", "-C", str(REPO), "diff", "--name-only", rev, "--",
                        str(CASES.relative_to(REPO))], capture_output=True, text=True,
                       check=True)
    return [REPO / p for p in r.stdout.split() if p.endswith(".json")]


def main(argv) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", default="HEAD")
    ap.add_argument("cases", nargs="*", type=Path)
    args = ap.parse_args(argv)
    for path in args.cases or changed_cases(args.rev):
        if path.suffix == ".csv":
            old_text = _committed_text(path, args.rev)
            if old_text is None:
                print(f"{path.name}: new (no committed version at {args.rev})")
            elif old_text == path.read_text():
                print(f"{path.name}: unchanged since {args.rev}")
            else:
                diff = compare_tables(old_text, path.read_text())
                print(f"{path.name}: " + ("identical (timing columns aside)" if not diff else
                      "differs: " + ", ".join(f"{k} ({v:.2g})" for k, v in diff.items())))
            continue
        new = json.loads(path.read_text())
        if "stages" not in new:
            raise SystemExit(f"{path}: not a tunnel case file (no 'stages'); for a study's "
                             "results compare its table (.csv)")
        old = committed(path, args.rev)
        if old is None:
            print(f"{path.stem}: new (no committed version at {args.rev})")
            continue
        if old == new:  # the file as committed: nothing was rerun, nothing to compare
            print(f"{path.stem}: unchanged since {args.rev}")
            continue
        diff = compare(old, new)
        what = "identical" if not diff else "differs: " + ", ".join(
            f"{k} ({v:.2g})" for k, v in diff.items())
        print(f"{path.stem}: {what} ({str(old.get('git_revision'))[:7]} -> "
              f"{str(new.get('git_revision'))[:7]})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
