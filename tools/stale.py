"""Is a result stale? ``yade_scripts.common.provenance.stale_reason`` for each file given:
its recorded inputs (content hashes of the study, the package modules and engine sources
it ran, the data it read) against the files as they are now. A file that gathers several
runs' provenance under "runs" (results/interface/*_provenance.json) is stale when any of
its runs is.

An input that the run itself rewrote is not held against it: a calibration reads its
material file as the search's start and then writes the new one (and its provenance.json
lists that file too). Such an input is a result file whose own provenance has the same
revision and host and a date inside this run's window (date - wall time to date): it was
written after this run read it, so the recorded hash is of the file this run replaced.

Nor is a JSON input that was rewritten with the same values: a refit or recalibration
that reproduces its values to every digit writes a new provenance (revision, date, wall
time, input hashes) and with it a new file hash, although what its readers read is the
same. The committed version of the input whose hash the run recorded is found in git
history; when its content, its provenance keys left out, equals the current file's, that
input is not held against the run. In the same way, a Python module whose code is that of
the recorded version (the same syntax tree once docstrings are left out; comments and
layout never reach the tree) is not held against it: a docstring or comment changes no
result. An input whose recorded version is not in history is held against it as before.

    python3 tools/stale.py RESULT.json [...]
    python3 tools/stale.py --list-stale RESULT.json [...]
    python3 tools/stale.py --require-clean-tree

The second form exits 1, naming the files, when a tracked file outside results/ differs
from HEAD (a run started now would record "-dirty"); ALLOW_DIRTY=1 lets it pass.

Exit 0 when every result is up to date, 1 when one is stale, with the reason on stdout.
make runs a study only when this says its result is stale. --list-stale prints the stale
ones' paths only, one per line, and exits 0 (the Makefile's STALE_GATE).
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from yade_scripts.common.provenance import stale_reason  # noqa: E402


def _time(stamp):
    import calendar
    import time
    return calendar.timegm(time.strptime(stamp, "%Y-%m-%dT%H:%M:%SZ"))


def rewritten_by_the_run(prov: dict) -> set:
    """The recorded inputs this run wrote itself (see the module docstring)."""
    import json
    from yade_scripts.common.provenance import REPO, _provenance_block
    try:
        end = _time(prov["date_utc"])
        start = end - float(prov.get("wall_time_s") or 0.0) - 1.0
    except (KeyError, TypeError, ValueError):
        return set()
    out = set()
    for rel in prov.get("inputs") or {}:
        f = REPO / rel
        if f.suffix != ".json" or not f.is_file():
            continue
        try:
            other = _provenance_block(json.loads(f.read_text()))
            when = _time(other["date_utc"])
        except (ValueError, KeyError, TypeError, AttributeError):
            continue
        if (other.get("git_revision") == prov.get("git_revision")
                and other.get("host") == prov.get("host") and start <= when <= end + 1.0):
            out.add(rel)
    return out


PROVENANCE_KEYS = {"date_utc", "git_revision", "host", "inputs", "packings", "python",
                   "wall_time_s", "yade_version", "provenance"}


def _values(data):
    """A result file's content without its provenance (what a reader of the file uses)."""
    if not isinstance(data, dict):
        return data
    if "provenance" in data:
        return {k: v for k, v in data.items() if k != "provenance"}
    return {k: v for k, v in data.items() if k not in PROVENANCE_KEYS}


_BLOBS = {}


def _committed_blob(rel: str, recorded_hash: str):
    """The bytes of the committed version of rel whose file hash is recorded_hash, or None
    (not in history)."""
    import hashlib
    import subprocess
    from yade_scripts.common.provenance import REPO
    key = (str(REPO), rel, recorded_hash)
    if key not in _BLOBS:
        _BLOBS[key] = None
        log = subprocess.run(["git", "log", "--format=%H", "--", rel], cwd=REPO,
                             capture_output=True, text=True)
        for commit in log.stdout.split():
            blob = subprocess.run(["git", "show", f"{commit}:{rel}"], cwd=REPO,
                                  capture_output=True)
            if blob.returncode == 0 and \
                    hashlib.sha256(blob.stdout).hexdigest()[:16] == recorded_hash:
                _BLOBS[key] = blob.stdout
                break
    return _BLOBS[key]


def _code(source):
    """A module's syntax tree without its docstrings, as text, or None if it does not parse."""
    import ast
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError):
        return None
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(
                    getattr(body[0], "value", None), ast.Constant) and isinstance(
                    body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree)


def _same_content(rel: str, old: bytes, now: bytes) -> bool:
    """Do the recorded version (old) and the current file (now) give their readers the same
    content: JSON values without provenance, Python code without docstrings?"""
    import json
    if rel.endswith(".json"):
        try:
            return _values(json.loads(old)) == _values(json.loads(now))
        except ValueError:
            return False
    if rel.endswith(".py"):
        a, b = _code(old), _code(now)
        return a is not None and a == b
    return False


def rewritten_with_the_same_values(prov: dict) -> set:
    """The recorded inputs that changed on disk but not in what their readers use."""
    from yade_scripts.common.provenance import REPO, file_hash
    out = set()
    for rel, recorded in (prov.get("inputs") or {}).items():
        f = REPO / rel
        if f.suffix not in (".json", ".py") or not f.is_file() or file_hash(f) == recorded:
            continue
        old = _committed_blob(rel, recorded)
        if old is not None and _same_content(rel, old, f.read_bytes()):
            out.add(rel)
    return out


def _without_inputs_not_held(data: dict):
    """data with the inputs not held against the run removed (those the run rewrote
    itself, those rewritten since with the same values), or None if there are none."""
    from yade_scripts.common.provenance import _provenance_block
    prov = _provenance_block(data)
    own = rewritten_by_the_run(prov) | rewritten_with_the_same_values(prov)
    if not own:
        return None
    prov["inputs"] = {k: v for k, v in prov["inputs"].items() if k not in own}
    return data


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
        trimmed = _without_inputs_not_held(data) if isinstance(data, dict) else None
        if trimmed is None:
            return stale_reason(path)
        with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
            json.dump(trimmed, f)
            f.flush()
            return stale_reason(f.name)
    runs = data["runs"]
    items = runs.items() if isinstance(runs, dict) else enumerate(runs)
    for name, run in items:
        with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
            json.dump((_without_inputs_not_held(run) if isinstance(run, dict) else None) or run, f)
            f.flush()
            reason = stale_reason(f.name)
        if reason:
            return f"run {name}: {reason}"
    return None


def require_clean_tree() -> int:
    """0 if a run started now would record a clean revision (or ALLOW_DIRTY=1), else 1."""
    import os
    import subprocess
    from yade_scripts.common.provenance import REPO
    modified = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results"],
        cwd=REPO, capture_output=True, text=True).stdout.rstrip()
    if not modified or os.environ.get("ALLOW_DIRTY") == "1":
        return 0
    print("refusing to run: these tracked files differ from HEAD, so the run would record "
          "an uncommitted tree (-dirty). Commit them (a fit's data/fitted/*.json, a "
          "calibration's data/materials/*.json) and run again, or set ALLOW_DIRTY=1:\n"
          + modified)
    return 1


def main(paths) -> int:
    if paths == ["--require-clean-tree"]:
        return require_clean_tree()
    if paths[:1] == ["--list-stale"]:
        for p in paths[1:]:
            if reason_for(p):
                print(p)
        return 0
    stale = 0
    for p in paths:
        reason = reason_for(p)
        print(f"{p}: " + (f"stale, {reason}" if reason else "up to date"))
        stale |= reason is not None
    return int(stale)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
