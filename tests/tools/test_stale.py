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


def test_a_run_refuses_to_start_from_a_modified_tree(tmp_path, monkeypatch, capsys):
    import subprocess
    monkeypatch.setattr(provenance, "REPO", tmp_path)
    monkeypatch.delenv("ALLOW_DIRTY", raising=False)
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    (tmp_path / "data").mkdir()
    (tmp_path / "results").mkdir()
    (tmp_path / "data" / "fit.json").write_text("{}")
    (tmp_path / "results" / "r.json").write_text("{}")
    subprocess.run(["git", "add", "."], cwd=tmp_path, check=True)
    subprocess.run(git + ["commit", "-qm", "x"], cwd=tmp_path, check=True)
    assert stale.require_clean_tree() == 0
    (tmp_path / "results" / "r.json").write_text('{"new": 1}')  # outputs never count
    assert stale.require_clean_tree() == 0
    (tmp_path / "data" / "fit.json").write_text('{"fitted": 1}')  # a fit's new values do
    assert stale.require_clean_tree() == 1
    assert "data/fit.json" in capsys.readouterr().out
    monkeypatch.setenv("ALLOW_DIRTY", "1")
    assert stale.require_clean_tree() == 0


def test_an_input_rewritten_with_the_same_values_is_not_held_against_it(tmp_path, monkeypatch):
    import subprocess
    monkeypatch.setattr(provenance, "REPO", tmp_path)
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    (tmp_path / "data").mkdir()
    fit = tmp_path / "data" / "fit.json"

    def write_fit(value, revision):
        fit.write_text(json.dumps({"fitted": {"k_s": value}, "git_revision": revision,
                                   "date_utc": "2026-12-18T07:00:00Z", "inputs": {}}))
        subprocess.run(["git", "add", "."], cwd=tmp_path, check=True)
        subprocess.run(git + ["commit", "-qm", revision], cwd=tmp_path, check=True)

    code = tmp_path / "data" / "code.txt"
    code.write_text("x")
    write_fit(1.5e8, "first")
    run = tmp_path / "run.json"
    inputs = {"data/fit.json": provenance.file_hash(fit), "data/code.txt": provenance.file_hash(code)}
    _write(run, "abc", "2026-12-18T08:00:00Z", 10.0, inputs)
    assert stale.reason_for(run) is None
    # A refit with the same values: new provenance, new file hash, the same input.
    write_fit(1.5e8, "second")
    assert stale.reason_for(run) is None
    # A refit that moved a value by one digit is a changed input.
    write_fit(1.5000000000000002e8, "third")
    assert "data/fit.json changed" in stale.reason_for(run)
    # So is an input whose recorded version was never committed.
    _write(run, "abc", "2026-12-18T08:00:00Z", 10.0, dict(inputs, **{"data/fit.json": "0123456789abcdef"}))
    assert "data/fit.json changed" in stale.reason_for(run)


def test_a_module_changed_only_in_docstrings_and_comments_is_not_held_against_it(
        tmp_path, monkeypatch):
    import subprocess
    monkeypatch.setattr(provenance, "REPO", tmp_path)
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    (tmp_path / "pkg").mkdir()
    module = tmp_path / "pkg" / "law.py"
    other = tmp_path / "pkg" / "other.py"
    other.write_text("Y = 2\n")

    def commit(source):
        module.write_text(source)
        subprocess.run(["git", "add", "."], cwd=tmp_path, check=True)
        subprocess.run(git + ["commit", "-qm", "x"], cwd=tmp_path, check=True)

    commit('"""Old words."""\n\ndef force(k, u):\n    """k u."""\n    return k * u\n')
    run = tmp_path / "run.json"
    _write(run, "abc", "2026-12-18T08:00:00Z", 10.0,
           {"pkg/law.py": provenance.file_hash(module), "pkg/other.py": provenance.file_hash(other)})
    commit('"""New words."""\n\n\ndef force(k, u):  # Hooke\n    """Spring force (N)."""\n'
           '    return k * u\n')
    assert stale.reason_for(run) is None
    commit('def force(k, u):\n    return -k * u\n')  # a sign is code
    assert "pkg/law.py changed" in stale.reason_for(run)
