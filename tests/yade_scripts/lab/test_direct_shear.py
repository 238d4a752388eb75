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


@pytest.fixture(scope="module", params=["jcfpm_smooth_joint", "bonded_element"])
def by_method(request):
    """The reduced test with the bolt represented by another method (bolts.methods)."""
    from yade import O
    O.reset()
    r = run_direct_shear(REDUCED.replace(method=request.param))
    O.reset()
    return request.param, r


def test_every_bolt_method_shears_at_the_joint_and_balances(by_method):
    """(c) and (d) carry the joint's shear by the same bolt body: it shears off within
    two bolt diameters of the joint, at a load of the order of one bond's shear strength
    (measured: 0.99 (c) and 0.53 (d) of it, 1.21 for the PIM), and the boxes balance."""
    method, r = by_method
    assert r.failure_mode.startswith("bolt sheared"), method
    bond = BOND_SHEAR_STRENGTH_PA * REDUCED.bolt_diameter_m * r.slab_thickness_m
    assert 0.3 * bond < r.peak_N < 2.0 * bond, method
    c = r.curve
    assert c["shear_N"][-1] < 0.6 * r.peak_N
    assert r.balance_error < 0.10, method


def test_a_method_that_cannot_bolt_a_joint_is_refused():
    with pytest.raises(ValueError, match="strengthened_zone.*joint"):
        REDUCED.replace(method="strengthened_zone")
    with pytest.raises(ValueError):
        REDUCED.replace(method="no_such_method")
