"""The specimen-size study's packing rule: a packing not at rest within the generator's cap
is made again with a larger cap, and only a second failure stops the study."""
import pytest

from yade_scripts.rock.specimen import PackingNotConverged, SpecimenSpec


@pytest.fixture(scope="module")
def study(load_study):
    return load_study("studies/rock/specimen_size.py")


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
