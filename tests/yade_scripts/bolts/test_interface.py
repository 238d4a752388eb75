"""Interface parameters: units, validation, paper tables."""
import math

import pytest

from yade_scripts.bolts.interface import Corrections, InterfaceParameters


@pytest.mark.parametrize("field, value, unit", [
    ("normal_stiffness_N_per_m3", 0.0, "N/m\\^3"),
    ("normal_stiffness_N_per_m3", -1e8, "N/m\\^3"),
    ("shear_stiffness_N_per_m3", math.nan, "N/m\\^3"),
    ("friction_coefficient", -0.2, "\\(-\\)"),
    ("cohesion_Pa", -1.0, "Pa"),
    ("cohesion_Pa", math.inf, "Pa"),
    ("dilation_angle_deg", -1.0, "deg"),
    ("dilation_angle_deg", 90.0, "deg"),
    ("dilation_slip_limit_m", -1e-3, "m"),
])
def test_bad_interface_parameters_name_parameter_and_unit(field, value, unit):
    good = dict(normal_stiffness_N_per_m3=2e8, shear_stiffness_N_per_m3=9e7,
                friction_coefficient=0.83, cohesion_Pa=0.0)
    good[field] = value
    with pytest.raises(ValueError, match=f"{field}.*{unit}"):
        InterfaceParameters(**good)


def test_paper_tables_load_with_their_units():
    pull = InterfaceParameters.paper_lab("pullout")
    assert pull.normal_stiffness_N_per_m3 == pytest.approx(9.34e9)
    assert InterfaceParameters.paper_tunnel().shear_stiffness_N_per_m3 == pytest.approx(9e7)


def test_corrections_switch_off_one_by_one():
    """Each correction alone off: that switch, and only it, is off in the C++ law."""
    from dataclasses import fields
    names = [f.name for f in fields(Corrections)]
    assert Corrections().label == "all"
    assert Corrections.none().label == "none"
    for off in names:
        one = Corrections(**{off: False})
        engine = one.to_engine()
        for name in names:
            assert getattr(engine, name) is (name != off), (off, name)
        assert off not in one.label and all(n in one.label for n in names if n != off)


def test_dilation_slip_limit_reaches_the_engine():
    p = InterfaceParameters(2e8, 9e7, 0.83, dilation_angle_deg=2.0, dilation_slip_limit_m=3e-3)
    engine = p.to_engine()
    assert engine.dilation_slip_limit == 3e-3 and engine.dilation_angle_deg == 2.0
