"""Is a result stale? ``yade_scripts.common.provenance.stale_reason`` for each file given:
its recorded inputs (content hashes of the study, the package modules and engine sources
it ran, the data it read) against the files as they are now.

    python3 tools/stale.py RESULT.json [...]

Exit 0 when every result is up to date, 1 when one is stale, with the reason on stdout.
make runs a study only when this says its result is stale.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from yade_scripts.common.provenance import stale_reason  # noqa: E402


def main(paths) -> int:
    stale = 0
    for p in paths:
        reason = stale_reason(p)
        print(f"{p}: " + (f"stale, {reason}" if reason else "up to date"))
        stale |= reason is not None
    return int(stale)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
