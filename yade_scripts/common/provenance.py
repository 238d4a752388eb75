"""Provenance of results: parameters, seed, git revision, YADE version, wall time, and the
inputs a result depends on, each with its content hash.

Inputs (``inputs``: repository path -> sha256, first 16 hex digits)
  * the study script and every module of the package the run imported;
  * the engine's sources (engines/include, engines/src, CMakeLists.txt) once the C++ law
    was imported;
  * every data file the run read (``note_input``: calibrated materials, fitted values,
    the paper's tables).
Packings (``packings``: spec key -> content hash) are noted by ``rock.specimen``.
``stale_reason`` (and ``tools/stale.py``) compares a result's recorded hashes with the
files as they are now; ``make`` runs a study only when it reports the result stale. (Writing results safely:
``atomic_write``.)
"""
from __future__ import annotations

import hashlib
import platform
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
ENGINE_SOURCES = ("engines/include", "engines/src", "engines/CMakeLists.txt")

_inputs: dict = {}
_packings: dict = {}


_revision_at_start: str | None = None


def git_revision() -> str:
    """The revision this process started from: HEAD, "-dirty" if tracked sources or data
    differed from it. Taken once, at the first call: a run that writes its own tracked
    outputs (data/materials/*.json, results/) must not call its later files dirty, and
    files under results/ are outputs, never inputs, so they never make a tree dirty."""
    global _revision_at_start
    if _revision_at_start is None:
        try:
            rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True,
                                 text=True, check=True).stdout.strip()
            dirty = subprocess.run(
                ["git", "status", "--porcelain", "--untracked-files=no", "--", ".",
                 ":(exclude)results"], cwd=REPO, capture_output=True, text=True).stdout.strip()
            _revision_at_start = rev + ("-dirty" if dirty else "")
        except (OSError, subprocess.CalledProcessError):
            return "unknown"
    return _revision_at_start


def yade_version() -> str:
    try:
        import yade.config
        return str(yade.config.version)
    except Exception:  # noqa: BLE001 - provenance must never stop a run
        return "unknown"


def file_hash(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def _relative(path) -> str | None:
    try:
        return str(Path(path).resolve().relative_to(REPO))
    except ValueError:
        return None


def note_input(path):
    """Record that this run read the file at path (a repository file; others are ignored)."""
    rel = _relative(path)
    if rel is not None and Path(path).is_file():
        _inputs[rel] = file_hash(path)


def note_packing(spec_key: str, content_hash: str):
    _packings[spec_key] = content_hash


def source_inputs() -> dict:
    """Hashes of the study script, the imported package modules and, if the C++ law was
    imported, the engine sources."""
    out = {}
    script = _relative(sys.argv[0]) if sys.argv and sys.argv[0] else None
    if script and (REPO / script).is_file():
        out[script] = file_hash(REPO / script)
    for name, module in list(sys.modules.items()):
        f = getattr(module, "__file__", None)
        if not f or not (name == "yade_scripts" or name.startswith("yade_scripts.")
                         or name.startswith("studies.")):
            continue
        rel = _relative(f)
        if rel is not None and rel.endswith(".py"):
            out[rel] = file_hash(REPO / rel)
    if "yade_scripts._pim" in sys.modules:
        for root in ENGINE_SOURCES:
            base = REPO / root
            files = [base] if base.is_file() else sorted(p for p in base.rglob("*") if p.is_file())
            for p in files:
                out[str(p.relative_to(REPO))] = file_hash(p)
    return out


def inputs() -> dict:
    return dict(sorted({**source_inputs(), **_inputs}.items()))


def provenance(parameters: dict, seed=None, wall_time_s: float | None = None) -> dict:
    return {"parameters": parameters, "seed": seed, "git_revision": git_revision(),
            "yade_version": yade_version(), "python": platform.python_version(),
            "host": platform.node(), "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "wall_time_s": wall_time_s, "inputs": inputs(), "packings": dict(_packings)}


def _provenance_block(data: dict) -> dict:
    """A result file's provenance (at its top level, or under 'provenance')."""
    if "inputs" in data or "git_revision" in data:
        return data
    return data.get("provenance", {})


def stale_reason(path) -> str | None:
    """Why the result at path (a JSON file with provenance) is stale, or None: missing,
    made from an uncommitted tree, no inputs recorded, or an input changed or gone."""
    import json
    path = Path(path)
    if not path.exists():
        return "missing"
    prov = _provenance_block(json.loads(path.read_text()))
    revision = str(prov.get("git_revision", "unknown"))
    if revision.endswith("-dirty") or revision == "unknown":
        return f"made from an uncommitted tree ({revision})"
    recorded = prov.get("inputs")
    if not recorded:
        return "records no inputs"
    for rel, digest in sorted(recorded.items()):
        f = REPO / rel
        if not f.is_file():
            return f"input {rel} is gone"
        if file_hash(f) != digest:
            return f"input {rel} changed"
    return None
