"""The pull-out test, reduced (coarse concrete, a smaller block, a shorter bolt): the
physics the full study (make pullout) rests on."""
import numpy as np
import pytest

from yade_scripts.bolts.interface import InterfaceParameters
from yade_scripts.lab.pullout import PullOutTest, run_pullout

COHESION_PA = 3.45e5
REDUCED = PullOutTest(width_m=0.40, height_m=0.30, mean_diameter_m=0.02, embedment_m=0.15,
                      plate_clear_radius_m=0.15, bolt_density_scale=12.0,
                      pull_velocity_m_per_s=0.5,
                      interface=InterfaceParameters(9.34e9, 8.6e7, 0.83, COHESION_PA, True))


@pytest.fixture(scope="module")
def result():
    from yade import O
    O.reset()
    r = run_pullout(REDUCED)
    O.reset()
    return r


def test_peak_exists_and_the_load_falls_after_it(result):
    c = result.curve
    k = int(np.argmax(c["pull_N"]))
    assert 0 < k < len(c["pull_N"]) - 1
    assert c["pull_N"][-1] < 0.5 * result.peak_N
    # Brittle cohesion on both faces of the embedded length: at most c L t each face.
    bound = 2.0 * COHESION_PA * REDUCED.embedment_m * result.slab_thickness_m
    assert 0.7 * bound < result.peak_N <= 1.01 * bound
    # The rigid-bolt estimate of the displacement at peak: c / k_s (concrete deforms little).
    expected = COHESION_PA / REDUCED.interface.shear_stiffness_N_per_m3
    assert result.displacement_at_peak_m == pytest.approx(expected, rel=0.15)
    assert result.failure_mode == "bond"


def test_pull_balances_the_supports_once_quasi_static(result):
    # Interface resistance at the bolt against the reactions of base and bearing plate.
    assert result.balance_error < 0.01
    # The force at the pulled end, averaged over its axial ringing, against the same.
    assert result.head_balance_error < 0.05


def test_slip_concentrates_on_the_interface(result):
    slip = result.contacts["slip_m"]
    embedded = result.contacts["arc_length_m"] <= REDUCED.embedment_m
    prof = result.rock_displacement_profile
    bolt = prof["bolt_uy_m"]
    assert np.median(slip[embedded]) > 0.9 * bolt  # the bolt moved past the rock
    rock = prof["rock_uy_m"][np.isfinite(prof["rock_uy_m"])]
    assert np.max(np.abs(rock)) < 0.05 * bolt   # the rock beside it barely moved


def test_bad_input_is_refused_before_anything_runs():
    with pytest.raises(ValueError, match="pull_velocity_m_per_s"):
        PullOutTest(pull_velocity_m_per_s=0.0)
    with pytest.raises(ValueError, match="embedment_m"):
        PullOutTest(embedment_m=0.6, height_m=0.5)
    with pytest.raises(ValueError, match="plate_clear_radius_m"):
        PullOutTest(plate_clear_radius_m=0.5, width_m=0.8)
    with pytest.raises(ValueError, match="confining_stress_Pa"):
        PullOutTest(confining_stress_Pa=-1e6)
    # Zero would divide the crack-snapshot period by zero deep in the run.
    with pytest.raises(ValueError, match="crack_every_steps.*steps"):
        PullOutTest(crack_every_steps=0)
    with pytest.raises(ValueError, match="record_every_steps"):
        PullOutTest(record_every_steps=0)
