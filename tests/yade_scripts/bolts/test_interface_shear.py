"""The PIM's claim, reduced: an interface direct-shear test in YADE gives the input
stiffness and strength at two particle sizes 2.5x apart with the corrections on, and does
not with them off (the full study is `make interface`)."""
import pytest

from yade_scripts.bolts.interface import Corrections
from yade_scripts.bolts.interface_shear import InterfaceShearTest, run_interface_shear

TOLERANCE = 0.05  # the bound on macro / input


@pytest.mark.parametrize("mean_diameter_m", [0.375, 0.15])
def test_corrections_on_give_input_stiffness_and_strength(fresh_scene, mean_diameter_m):
    result = run_interface_shear(InterfaceShearTest(mean_diameter_m=mean_diameter_m, seed=1))
    s = result["summary"]
    assert s["ks_macro_over_input"] == pytest.approx(1.0, abs=TOLERANCE)
    assert s["tau_peak_over_expected"] == pytest.approx(1.0, abs=TOLERANCE)
    # No interlocking and no lost contacts after two diameters of slip.
    assert s["tau_at_2d_over_expected"] == pytest.approx(1.0, abs=TOLERANCE)
    # The measured normal stress is the applied one over the contact area.
    assert s["sigma_n_over_applied"] * s["contact_length_over_width"] == pytest.approx(1.0,
                                                                                      abs=0.01)


def test_plain_smooth_joint_misses_the_input_at_coarse_size(fresh_scene):
    s = run_interface_shear(InterfaceShearTest(mean_diameter_m=0.375, seed=1,
                                               corrections=Corrections.none()))["summary"]
    # Areas pi min(R, r_bolt)^2 sum to a fraction of the interface: softer and weaker.
    assert s["ks_macro_over_input"] < 1.0 - TOLERANCE
    assert s["tau_peak_over_expected"] < 1.0 - TOLERANCE
