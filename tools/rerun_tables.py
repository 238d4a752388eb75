"""Tables of tunnel cases to rerun, and the copy of a rerun's cases back (issue 10's rerun).

The shared-ground runner (studies/tunnel/shared_ground.py) takes study tables; a rerun of
a chosen set of stored cases needs their rows, which sit in several tables with two
headers (the timestep table adds a column). This writes one table per header with the
rows of the chosen cases, the longest predecessor first (two processes at a time finish
together more often), and after the run copies the new cases and their raw arrays from
the worktree that ran them into this repository.

    python3 tools/rerun_tables.py tables OUT_PREFIX CASE... | --reloaded | --stale
        writes OUT_PREFIX_<n>.table; --reloaded: every stored case whose ground was
        reloaded (O.load, which loses CPM's contact state); --stale: every stale case
        that a table names. Cases no table names (orphans) are listed and left out.
    python3 tools/rerun_tables.py copyback WORKTREE
        copies results/tunnel/cases/*.json that differ in WORKTREE's git status, and the
        raw/<case>.npz beside each, into this repository; prints each name.
"""
import glob
import json
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tools"))

from stale import reason_for  # noqa: E402  (tools/stale.py's word, as make's)
from yade_scripts.tunnel import study  # noqa: E402

TABLES = REPO / "studies" / "tunnel"


def table_lines() -> dict:
    """{case name: (header line, row line)}, the first table that names a case winning."""
    found = {}
    for path in sorted(TABLES.glob("*.table")):
        lines = [ln for ln in path.read_text().splitlines()
                 if ln.strip() and not ln.lstrip().startswith("#")]
        if lines[0].split()[:len(study.COLUMNS)] != study.COLUMNS:
            continue                            # not a case table (grc_check's own columns)
        for row, line in zip(study.read_table(path), lines[1:]):
            found.setdefault(study.case_name(row), (lines[0], line))
    return found


def stored(name: str) -> dict | None:
    path = study.CASES_DIR / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else None


def write_tables(prefix: str, names: list) -> None:
    rows = table_lines()
    orphans = [n for n in names if n not in rows]
    for n in orphans:
        print(f"no table names {n}: left out")
    wall = {n: (stored(n) or {}).get("stages", {}).get("total", {}).get("wall_s", 0.0)
            for n in names}
    by_header = {}
    for n in sorted((n for n in names if n in rows), key=lambda n: -wall[n]):
        by_header.setdefault(rows[n][0], []).append(rows[n][1])
    for i, (header, lines) in enumerate(by_header.items()):
        out = Path(f"{prefix}_{i}.table")
        out.write_text(header + "\n" + "\n".join(lines) + "\n")
        print(f"{out}: {len(lines)} case(s)")


def selected(argv: list) -> list:
    cases = sorted(glob.glob(str(study.CASES_DIR / "*.json")))
    if argv == ["--reloaded"]:
        return [Path(f).stem for f in cases
                if "loaded_from" in json.dumps(json.loads(Path(f).read_text()).get("ground"))]
    if argv == ["--stale"]:
        named = table_lines()
        return [Path(f).stem for f in cases if Path(f).stem in named and reason_for(Path(f))]
    if not argv or any(a.startswith("--") for a in argv):
        raise SystemExit(__doc__)
    return argv


def copy_back(worktree: Path) -> None:
    status = subprocess.run(["git", "-C", str(worktree), "status", "--porcelain",
                             "results/tunnel/cases"], capture_output=True, text=True,
                            check=True).stdout.splitlines()
    for line in status:
        rel = line[3:].strip()
        if not rel.endswith(".json"):
            continue
        name = Path(rel).stem
        shutil.copy2(worktree / rel, REPO / rel)
        raw = Path("results/tunnel/raw") / f"{name}.npz"
        if (worktree / raw).exists():
            shutil.copy2(worktree / raw, REPO / raw)
        print(name)


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "tables":
        write_tables(sys.argv[2], selected(sys.argv[3:]))
    elif len(sys.argv) == 3 and sys.argv[1] == "copyback":
        copy_back(Path(sys.argv[2]).resolve())
    else:
        raise SystemExit(__doc__)
