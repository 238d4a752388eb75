"""The tension probe (studies/lab/tension_probe.py) runs each lab case on its calibrated
concrete and on a variant that differs in the tensile-strength knobs only: the variant on
disk is what tension_ratio's variant makes of the calibrated concrete, each pair differs
in the material and nothing else, and a bad case or material is refused before any step."""
import dataclasses

import pytest

from yade_scripts.rock.materials import load_material


@pytest.fixture(scope="module")
def probe(load_study):
    return load_study("studies/lab/tension_probe.py")


@pytest.mark.parametrize("concrete", ["concrete_pullout", "concrete_shear"])
def test_the_stored_variant_is_the_calibrated_concrete_changed_by_the_variant(probe, concrete):
    base, variant = load_material(concrete), load_material(probe.variant_name(concrete))
    assert variant.cpm == probe.variant_params(base.cpm, probe.VARIANTS[probe.VARIANT])
    # the strength knobs moved; stiffness and density did not
    assert variant.cpm.eps_crack_onset == pytest.approx(0.4 * base.cpm.eps_crack_onset)
    assert variant.cpm.young_Pa == base.cpm.young_Pa
    assert variant.cpm.density_kg_m3 == base.cpm.density_kg_m3
    assert variant.mean_diameter_m == base.mean_diameter_m


@pytest.mark.parametrize("name", ["pullout_psi10", "pullout_fitted", "shear_fitted"])
def test_each_pair_differs_in_the_material_only(probe, name):
    calibrated = probe.probe_case(name, "calibrated")
    half = probe.probe_case(name, "tension_half")
    assert half.material == probe.variant_name(calibrated.material)
    assert dataclasses.replace(half, material=calibrated.material) == calibrated


def test_the_psi10_case_is_table1_mechanisms_psi10_run(probe, load_study):
    mechanisms = load_study("studies/lab/table1_mechanisms.py")
    assert probe.probe_case("pullout_psi10", "calibrated") == mechanisms.table1_case(10.0, True, 0.0)


def test_bad_labels_are_refused(probe):
    with pytest.raises(ValueError, match="CASE must be one of"):
        probe.probe_case("pullout_psi5", "calibrated")
    with pytest.raises(ValueError, match="MATERIAL must be one of"):
        probe.probe_case("pullout_psi10", "weak")
    with pytest.raises(ValueError, match="CASE_MATERIAL"):
        probe.split_label("pullout_psi10")
    assert probe.split_label("shear_fitted_tension_half") == ("shear_fitted", "tension_half")
