"""Lab cases: the packing seeds the back analysis fits the mean of, and their spread."""
import pytest

from yade_scripts.lab import cases


def test_each_seed_packs_its_own_blocks_and_seed_1_is_the_base_case():
    pull, shear = cases.table1_case("pullout"), cases.table1_case("shear")
    assert cases.with_packing_seed(pull, 1) == pull
    assert cases.with_packing_seed(shear, 1) == shear
    assert cases.with_packing_seed(pull, 3).seed == 3
    blocks = [b for k in cases.FIT_SEEDS for b in cases.with_packing_seed(shear, k).seeds]
    assert len(set(blocks)) == len(blocks)  # no block shared between two seeds


def test_a_bad_seed_is_refused_with_its_name():
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="packing seed"):
            cases.with_packing_seed(cases.table1_case("pullout"), bad)


def test_seed_spread_is_the_sample_statistics():
    s = cases.seed_spread([(130.0, 4.0), (140.0, 4.2), (150.0, 3.8)])
    assert s["peak_kN_per_m_mean"] == pytest.approx(140.0)
    assert s["peak_kN_per_m_std"] == pytest.approx(10.0)  # ddof = 1
    assert (s["peak_kN_per_m_min"], s["peak_kN_per_m_max"]) == (130.0, 150.0)
    assert s["disp_at_peak_mm_mean"] == pytest.approx(4.0)
