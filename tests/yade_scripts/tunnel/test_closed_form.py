"""The closed-form ground reaction curve: its limits and its continuity, against numbers
worked by hand (Hoek 1999's form of Duncan Fama 1993)."""
import math

import pytest

from yade_scripts.tunnel.closed_form import MohrCoulombGround, plane_strain


def ground(p0=2.45e6):
    return MohrCoulombGround(youngs_modulus_Pa=194e6, poissons_ratio=0.174, cohesion_Pa=100e3,
                             friction_angle_deg=35.0, p0_Pa=p0, radius_m=10.0)


def test_worked_example_at_86_m():
    g = ground()
    # sigma_cm = 2 c cos(phi) / (1 - sin(phi)) = 384.2 kPa; k = 3.690
    assert g.sigma_cm_Pa == pytest.approx(384.2e3, rel=1e-3)
    assert g.k == pytest.approx(3.690, rel=1e-3)
    # p_cr = (2 p0 - sigma_cm) / (1 + k) = 0.9628 MPa
    assert g.critical_pressure_Pa == pytest.approx(0.9628e6, rel=1e-3)
    # R_p / R = [2 (p0 (k - 1) + sigma_cm) / ((1 + k) sigma_cm)]^(1/(k - 1)) = 2.140
    assert g.plastic_radius_m(0.0) == pytest.approx(21.40, rel=2e-3)
    # u = R (1 + nu)/E [2 (1 - nu)(p0 - p_cr)(R_p/R)^2 - (1 - 2 nu) p0] = 0.584 m
    assert g.convergence_m(0.0) == pytest.approx(0.584, rel=5e-3)


def test_elastic_above_the_critical_pressure_and_continuous_at_it():
    g = ground()
    p = 1.5e6
    assert g.convergence_m(p) == pytest.approx(10.0 * 1.174 / 194e6 * (2.45e6 - p), rel=1e-12)
    assert g.plastic_radius_m(p) == 10.0
    p_cr = g.critical_pressure_Pa
    assert g.convergence_m(p_cr * (1 - 1e-9)) == pytest.approx(g.convergence_m(p_cr), rel=1e-6)
    # The curve falls monotonically with the support pressure.
    ps, us = g.curve(40)
    assert all(b >= a for a, b in zip(us[:-1], us[1:]))


def test_plane_strain_keeps_the_shear_modulus():
    e, nu = plane_strain(200e6, 0.21)
    assert nu == pytest.approx(0.21 / 1.21)
    assert e / (2 * (1 + nu)) == pytest.approx(200e6 / (2 * 1.21), rel=1e-12)


@pytest.mark.parametrize("field, value", [("youngs_modulus_Pa", 0.0), ("poissons_ratio", 0.5),
                                          ("friction_angle_deg", 90.0), ("p0_Pa", -1.0),
                                          ("radius_m", math.nan)])
def test_bad_input_names_the_parameter(field, value):
    kw = dict(youngs_modulus_Pa=194e6, poissons_ratio=0.174, cohesion_Pa=1e5,
              friction_angle_deg=35.0, p0_Pa=1e6, radius_m=10.0)
    kw[field] = value
    with pytest.raises(ValueError, match=field):
        MohrCoulombGround(**kw)
