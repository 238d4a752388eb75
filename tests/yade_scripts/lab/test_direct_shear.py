"""The direct shear test of a bolted joint, reduced (coarser concrete, a weaker bolt so
it breaks early): the physics the full study (make shear) rests on."""
import dataclasses

import numpy as np
import pytest

from yade_scripts.bolts.body import BoltBodyParameters
from yade_scripts.lab.direct_shear import DirectShearTest, run_direct_shear
from yade_scripts.bolts.interface import InterfaceParameters

BOND_SHEAR_STRENGTH_PA = 2e6
REDUCED = DirectShearTest(
    mean_diameter_m=0.006,
    body=dataclasses.replace(BoltBodyParameters.paper_lab("shear"),
                             bond_shear_strength_Pa=BOND_SHEAR_STRENGTH_PA),
    interface=dataclasses.replace(InterfaceParameters.paper_lab("shear"),
                                  normal_stiffness_N_per_m3=1e9))


@pytest.fixture(scope="module")
def result():
    from yade import O
    O.reset()
    r = run_direct_shear(REDUCED)
    O.reset()
    return r


def test_bolt_shears_off_at_the_joint_and_the_load_falls(result):
    c = result.curve
    k = int(np.argmax(c["shear_N"]))
    assert 0 < k < len(c["shear_N"]) - 1
    assert c["shear_N"][-1] < 0.6 * result.peak_N
    # A bond within two bolt diameters of the joint broke (the rule of 'bolt sheared').
    assert result.failure_mode.startswith("bolt sheared")
    # The bolt carries the joint's shear (no normal stress on the joint): the peak is of
    # the order of one bond's shear strength, tau A_pb = tau * 2R * t.
    bond = BOND_SHEAR_STRENGTH_PA * REDUCED.bolt_diameter_m * result.slab_thickness_m
    assert 0.5 * bond < result.peak_N < 2.0 * bond


def test_moving_box_balances_the_fixed_box_once_quasi_static(result):
    assert result.balance_error < 0.05


def test_bad_input_is_refused_before_anything_runs():
    with pytest.raises(ValueError, match="shear_velocity_m_per_s"):
        DirectShearTest(shear_velocity_m_per_s=-1.0)
    with pytest.raises(ValueError, match="seeds"):
        DirectShearTest(seeds=(1,))
    with pytest.raises(ValueError, match="crack_every_steps.*steps"):
        DirectShearTest(crack_every_steps=0)
