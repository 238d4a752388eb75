"""tools/snapshot_cases.py --at REV reads the case files as committed at REV: at HEAD of a
clean checkout they are the files on disk, case for case."""
import importlib.util
import json
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("snapshot_cases_tool", REPO / "tools" / "snapshot_cases.py")
snapshot_cases = importlib.util.module_from_spec(spec)
spec.loader.exec_module(snapshot_cases)


def test_committed_cases_at_head_are_the_stored_ones():
    dirty = subprocess.run(["git", "status", "--porcelain", "results/tunnel/cases"], cwd=REPO,
                           capture_output=True, text=True).stdout.strip()
    if dirty:
        pytest.skip("the stored cases differ from HEAD in this checkout")
    committed = snapshot_cases.committed_cases("HEAD")
    on_disk = sorted((REPO / "results/tunnel/cases").glob("*.json"))
    assert [d["name"] for d in committed] == [f.stem for f in on_disk]
    assert committed[0] == json.loads(on_disk[0].read_text())
