"""The changes that wait for a rerun (pending/README.md) still apply, in order, to the
code as it is: a change to main that breaks one shows here, not at the rerun."""
import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PATCHES = sorted((REPO / "pending").glob("*.patch"))


def touched(patch: Path) -> set:
    return set(re.findall(r"^diff --git a/(\S+) b/", patch.read_text(), flags=re.M))


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_pending_patches_apply_in_order(tmp_path):
    assert PATCHES, "pending/ holds no patch: update pending/README.md"
    for path in set().union(*(touched(p) for p in PATCHES)):
        source = REPO / path
        if source.exists():  # a patch may create a file
            (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, tmp_path / path)
    for patch in PATCHES:
        done = subprocess.run(["git", "apply", str(patch)], cwd=tmp_path,
                              capture_output=True, text=True)
        assert done.returncode == 0, f"{patch.name} no longer applies: {done.stderr}"
