"""tools/stale.py: a run is not stale because it rewrote a file it had read (a calibration
reads its material as the start and writes the new one), and is stale for any other change."""
import importlib.util
import json
from pathlib import Path

from yade_scripts.common import provenance

spec = importlib.util.spec_from_file_location(
    "stale_tool", Path(__file__).resolve().parents[2] / "tools" / "stale.py")
stale = importlib.util.module_from_spec(spec)
spec.loader.exec_module(stale)


def _write(path, revision, date, wall, inputs):
    path.write_text(json.dumps({"name": "m", "provenance": {
        "git_revision": revision, "host": "vm", "date_utc": date, "wall_time_s": wall,
        "inputs": inputs}}))


def test_a_file_the_run_rewrote_is_not_held_against_it(tmp_path, monkeypatch):
    monkeypatch.setattr(provenance, "REPO", tmp_path)
    (tmp_path / "data").mkdir()
    code = tmp_path / "data" / "code.txt"
    code.write_text("x")
    material = tmp_path / "data" / "material.json"
    material.write_text("the start point")
    start_hash = provenance.file_hash(material)
    # The run read the old material (its hash) and wrote the new one, with this provenance.
    _write(material, "abc", "2026-12-18T07:24:01Z", 500.0,
           {"data/material.json": start_hash, "data/code.txt": provenance.file_hash(code)})
    assert stale.reason_for(material) is None
    # A later run's file at the same path (another date) is a changed input again.
    report = tmp_path / "data" / "report.json"
    _write(report, "abc", "2026-12-18T09:00:00Z", 10.0,
           {"data/material.json": start_hash})
    assert "changed" in stale.reason_for(report)
    # And the rule does not hide a change of anything else.
    code.write_text("y")
    assert "code.txt changed" in stale.reason_for(material)
