"""The specimen-size study's packing rule: a packing not at rest within the generator's cap
is made again with a larger cap, and only a second failure stops the study."""
import importlib.util
import sys
from pathlib import Path

import pytest

from yade_scripts.rock.specimen import PackingNotConverged, SpecimenSpec

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def study():
    sys.path.insert(0, str(REPO))
    spec = importlib.util.spec_from_file_location("specimen_size_study",
                                                  REPO / "studies/rock/specimen_size.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_packing_not_at_rest_is_made_again_with_a_larger_cap(study, monkeypatch):
    spec = SpecimenSpec(width_m=1.0, height_m=2.0, mean_diameter_m=0.1, size_ratio=1.66,
                        seed=3, max_iterations=1000)
    caps = []

    def generate(s):
        caps.append(s.max_iterations)
        if s.max_iterations < 4000:
            raise PackingNotConverged("not at rest")
        return "packing"
    monkeypatch.setattr(study, "generate_packing", generate)
    assert study.packing_at_rest(spec) == ("packing", 4000)
    assert caps == [1000, 4000]

    def never(s):
        caps.append(s.max_iterations)
        raise PackingNotConverged("not at rest")
    monkeypatch.setattr(study, "generate_packing", never)
    caps.clear()
    with pytest.raises(PackingNotConverged):
        study.packing_at_rest(spec)
    assert caps == [1000, 4000]
