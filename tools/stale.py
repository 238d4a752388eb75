"""Is a result stale? ``yade_scripts.common.provenance.stale_reason`` for each file given:
its recorded inputs (content hashes of the study, the package modules and engine sources
it ran, the data it read) against the files as they are now. A file that gathers several
runs' provenance under "runs" (results/interface/*_provenance.json) is stale when any of
its runs is.

    python3 tools/stale.py RESULT.json [...]

Exit 0 when every result is up to date, 1 when one is stale, with the reason on stdout.
make runs a study only when this says its result is stale.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from yade_scripts.common.provenance import stale_reason  # noqa: E402


def reason_for(path):
    """stale_reason, run by run for a file of several runs' provenance."""
    import json
    import tempfile
    path = Path(path)
    if path.exists() and path.suffix != ".json":
        raise SystemExit(f"{path}: not a result file (a result's provenance is a .json file)")
    data = json.loads(path.read_text()) if path.exists() else None
    if not (isinstance(data, dict) and "runs" in data and "git_revision" not in data
            and "provenance" not in data):
        return stale_reason(path)
    runs = data["runs"]
    items = runs.items() if isinstance(runs, dict) else enumerate(runs)
    for name, run in items:
        with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
            json.dump(run, f)
            f.flush()
            reason = stale_reason(f.name)
        if reason:
            return f"run {name}: {reason}"
    return None


def main(paths) -> int:
    stale = 0
    for p in paths:
        reason = reason_for(p)
        print(f"{p}: " + (f"stale, {reason}" if reason else "up to date"))
        stale |= reason is not None
    return int(stale)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
