"""Provenance of results: parameters, seed, git revision, YADE version, wall time.
(Writing them safely: ``atomic_write``.)"""
from __future__ import annotations

import platform
import subprocess
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def git_revision() -> str:
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=REPO, capture_output=True, text=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def yade_version() -> str:
    try:
        import yade.config
        return str(yade.config.version)
    except Exception:  # noqa: BLE001 - provenance must never stop a run
        return "unknown"


def provenance(parameters: dict, seed=None, wall_time_s: float | None = None) -> dict:
    return {"parameters": parameters, "seed": seed, "git_revision": git_revision(),
            "yade_version": yade_version(), "python": platform.python_version(),
            "host": platform.node(), "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "wall_time_s": wall_time_s}
