"""The methods' direct shear study (studies/methods/shear_methods.py): where each method's
fit starts, and which methods it takes."""
import pytest


@pytest.fixture(scope="module")
def study(load_study):
    return load_study("studies/methods/shear_methods.py")


def test_a_method_starts_from_the_pims_fit_over_its_measured_area(study):
    from yade_scripts.bolts.methods import BoltMethod
    base = study.lab_cases.base_case("shear")
    case, ratio = study.start_case(BoltMethod.BONDED_ELEMENT)
    # The bonded element's bonds cover about a third of the PIM's interface (measured:
    # 0.29 of 2 L t against the PIM's 0.998): its per-area values rise by the ratio.
    assert 0.2 < ratio < 0.5
    assert case.interface.normal_stiffness_N_per_m3 == pytest.approx(
        base.interface.normal_stiffness_N_per_m3 / ratio, rel=1e-12)
    assert case.body == base.body
    same, one = study.start_case(BoltMethod.PIM)
    assert one == 1.0 and same.interface == base.interface


def test_the_strengthened_zone_has_no_shear_study(study):
    from yade_scripts.bolts.methods import BoltMethod
    with pytest.raises(ValueError, match="strengthened_zone"):
        study.start_case(BoltMethod.STRENGTHENED_ZONE)
    with pytest.raises(ValueError, match="refinement"):
        study.run_one(BoltMethod.PIM, 0.5, 1)
