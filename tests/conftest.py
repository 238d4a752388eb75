"""Shared set-up: the repository and YADE's Python package on the path; scenes reset."""
import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
YADE_PY = "/usr/lib/x86_64-linux-gnu/yade-double/py"
for p in (str(REPO), YADE_PY):
    if p not in sys.path:
        sys.path.insert(0, p)
os.environ.setdefault("MPLBACKEND", "Agg")
# Imported from plain Python, YADE runs OpenMP on every core; on a busy two-core machine
# its spinning threads made a 3-particle step take 8 ms instead of 0.2 ms. Test scenes
# are small: one thread (as `yade-double -j1`). Must be set before yade is imported.
os.environ["OMP_NUM_THREADS"] = "1"

import importlib.util  # noqa: E402

import pytest  # noqa: E402


def _load_study_script(relative: str):
    """A study script (studies/...) as a module, for the tests of its own computations."""
    spec = importlib.util.spec_from_file_location(Path(relative).stem, REPO / relative)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def load_study():
    """load_study("studies/methods/pullout_methods.py"): the script as a module."""
    return _load_study_script


@pytest.fixture
def fresh_scene():
    """An empty YADE scene (O.reset()), for tests that build one."""
    from yade import O
    O.reset()
    yield O
    O.reset()
