"""Writing results without ever clobbering good ones: every file is written to a temporary
file in its directory and renamed over the target, so a failed or interrupted run leaves
the previous file (or none), never a half-written one. The one place this is done.

``write_together`` writes several files as one unit: every temporary file is complete
before the first rename, so an error while preparing any of them replaces none (used
where files must agree, e.g. a calibrated material and its report tables).
"""
from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _temporary(path: Path) -> str:
    """A temporary file beside path, with the permissions a plain open() would give it
    (mkstemp makes it private, 0600)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())
    return tmp


def _write_then_rename(path, write):
    """write(tmp_path) fills the temporary file; then it replaces path."""
    path = Path(path)
    tmp = _temporary(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def write_text(path, text: str):
    def write(tmp):
        with open(tmp, "w") as f:
            f.write(text)
    return _write_then_rename(path, write)


def json_text(data) -> str:
    return json.dumps(data, indent=2, sort_keys=True, default=str) + "\n"


def write_json(path, data):
    return write_text(path, json_text(data))


def csv_text(rows) -> str:
    """CSV of a pandas DataFrame, or of a list of dicts (columns in order of appearance)."""
    if hasattr(rows, "to_csv"):
        return rows.to_csv(index=False)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=keys)
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def write_csv(path, rows):
    """A DataFrame or a list of dicts as CSV; nothing is written for no rows."""
    if not hasattr(rows, "to_csv") and not rows:
        return None
    return write_text(path, csv_text(rows))


def save_figure(fig, path, dpi: int = 120):
    """A matplotlib figure as PNG (the format is given, the temporary name has none)."""
    return _write_then_rename(path, lambda tmp: fig.savefig(tmp, dpi=dpi, format="png"))


def save_npz(path, **arrays):
    import numpy as np

    def write(tmp):
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)
    return _write_then_rename(path, write)


def write_together(texts: dict):
    """Write {path: text} as one unit: all temporary files first, then the renames in
    the given order (put the file other tools read first, e.g. a material, last)."""
    staged = []
    try:
        for path, text in texts.items():
            path = Path(path)
            tmp = _temporary(path)
            staged.append((tmp, path))
            with open(tmp, "w") as f:
                f.write(text)
    except BaseException:
        for tmp, _ in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise
    for tmp, path in staged:
        os.replace(tmp, path)
    return [p for _, p in staged]
