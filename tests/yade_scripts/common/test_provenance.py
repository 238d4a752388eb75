"""Provenance records what a result was made from; tools/stale.py's rule reads it."""
import json

from yade_scripts.common import provenance


def test_inputs_cover_the_package_and_data_read(tmp_path):
    from yade_scripts.rock.materials import load_material
    load_material("tunnel_rock")
    p = provenance.provenance({"x": 1})
    assert "data/materials/tunnel_rock.json" in p["inputs"]
    assert "yade_scripts/common/provenance.py" in p["inputs"]
    assert all(len(v) == 16 for v in p["inputs"].values())


def test_stale_reason_sees_a_changed_input(tmp_path, monkeypatch):
    repo = tmp_path
    (repo / "data").mkdir()
    f = repo / "data" / "in.txt"
    f.write_text("a")
    monkeypatch.setattr(provenance, "REPO", repo)
    result = repo / "r.json"
    result.write_text(json.dumps({"git_revision": "abc",
                                  "inputs": {"data/in.txt": provenance.file_hash(f)}}))
    assert provenance.stale_reason(result) is None
    f.write_text("b")
    assert "changed" in provenance.stale_reason(result)
    result.write_text(json.dumps({"git_revision": "abc-dirty", "inputs": {}}))
    assert "uncommitted" in provenance.stale_reason(result)
    assert provenance.stale_reason(repo / "missing.json") == "missing"


def test_revision_is_the_one_the_run_started_from(tmp_path, monkeypatch):
    """A run that rewrites its own tracked outputs stays clean; a changed source is dirty."""
    import subprocess
    repo = tmp_path
    (repo / "results").mkdir()
    (repo / "src.py").write_text("a = 1\n")
    (repo / "results" / "r.csv").write_text("x\n1\n")
    git = ["git", "-c", "user.email=t@t", "-c", "user.name=t"]
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    subprocess.run(git + ["add", "."], cwd=repo, check=True)
    subprocess.run(git + ["commit", "-qm", "init"], cwd=repo, check=True)
    monkeypatch.setattr(provenance, "REPO", repo)
    monkeypatch.setattr(provenance, "_revision_at_start", None)
    (repo / "results" / "r.csv").write_text("x\n2\n")  # an output rewritten: still clean
    clean = provenance.git_revision()
    assert len(clean) == 40 and not clean.endswith("-dirty")
    (repo / "src.py").write_text("a = 2\n")  # taken once: later edits do not change it
    assert provenance.git_revision() == clean
    monkeypatch.setattr(provenance, "_revision_at_start", None)
    assert provenance.git_revision() == clean + "-dirty"
