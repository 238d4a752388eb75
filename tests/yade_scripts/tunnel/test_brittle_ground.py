"""The brittle-plastic plastic radius: the perfectly plastic one when the residual strength
is the peak, no equilibrium without support when the residual has no cohesion, and a
number worked by hand."""
import math

import pytest

from yade_scripts.tunnel.brittle_ground import BrittlePlasticGround
from yade_scripts.tunnel.closed_form import MohrCoulombGround


def peak(p0=2.45e6):
    return MohrCoulombGround(youngs_modulus_Pa=194e6, poissons_ratio=0.174, cohesion_Pa=100e3,
                             friction_angle_deg=35.0, p0_Pa=p0, radius_m=10.0)


@pytest.mark.parametrize("p_i", [0.0, 0.2e6, 0.5e6, 0.9e6])
def test_residual_equal_to_peak_is_the_perfectly_plastic_radius(p_i):
    g = peak()
    b = BrittlePlasticGround(g, residual_cohesion_Pa=100e3, residual_friction_angle_deg=35.0)
    assert b.plastic_radius_m(p_i) == pytest.approx(g.plastic_radius_m(p_i), rel=1e-12)


def test_no_residual_cohesion_has_no_equilibrium_without_support():
    b = BrittlePlasticGround(peak(), residual_cohesion_Pa=0.0, residual_friction_angle_deg=35.0)
    assert not b.stands_unsupported and math.isinf(b.plastic_radius_m(0.0))
    # worked by hand: R_p = R (p_cr / p_i)^(1/(k - 1)), p_cr = 0.9628 MPa, k = 3.690,
    # p_i = 0.245 MPa (lambda = 0.9 at 86 m): 10 m x 3.930^0.3717 = 16.63 m
    assert b.plastic_radius_m(0.245e6) == pytest.approx(16.63, rel=2e-3)
    # elastic at and above p_cr, as the peak ground
    assert b.plastic_radius_m(1.0e6) == 10.0
    # the inverse: the support that keeps the plastic zone within 16.63 m
    assert b.support_for_plastic_radius_Pa(16.63) == pytest.approx(0.245e6, rel=5e-3)
    # a brittle ring yields further than a perfectly plastic one at the same support
    assert b.plastic_radius_m(0.245e6) > peak().plastic_radius_m(0.245e6)


def test_bad_input_names_the_parameter_and_unit():
    with pytest.raises(ValueError, match="residual_cohesion_Pa.*Pa"):
        BrittlePlasticGround(peak(), residual_cohesion_Pa=-1.0, residual_friction_angle_deg=35.0)
    with pytest.raises(ValueError, match="residual_friction_angle_deg.*deg"):
        BrittlePlasticGround(peak(), residual_cohesion_Pa=0.0, residual_friction_angle_deg=0.0)
    b = BrittlePlasticGround(peak(), residual_cohesion_Pa=0.0, residual_friction_angle_deg=35.0)
    with pytest.raises(ValueError, match="plastic_radius_m.*m"):
        b.support_for_plastic_radius_Pa(5.0)
